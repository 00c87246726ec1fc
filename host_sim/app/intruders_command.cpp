// See intruders_command.hpp.
#include "host_sim/app/intruders_command.hpp"

#include <chrono>
#include <cstdio>
#include <string>

#include "host_sim/render/intruder_scene.hpp"

namespace loom::host {

int run_intruders_command(const CliArgs& args, const char* default_data_dir) {
  static const char* const kKnown[] = {"--out",   "--sequences", "--frames-per-sequence", "--seed", "--width",
                                       "--height", "--fps",      "--noise", "--static", "--data", nullptr};
  const std::string unknown = args.first_unknown(kKnown);
  const std::string out = args.get("--out", "");
  if (!unknown.empty() || out.empty()) {
    std::fprintf(stderr, "loom_sim intruders: %s\n",
                 unknown.empty() ? "--out DIR is required" : ("unknown option " + unknown).c_str());
    return 2;
  }
  IntruderSetSpec spec;
  const std::string data_dir = args.get("--data", default_data_dir);
  spec.textures_dir = data_dir.empty() ? "" : data_dir + "/textures";
  spec.width_px = static_cast<int>(args.get_double("--width", spec.width_px));
  spec.height_px = static_cast<int>(args.get_double("--height", spec.width_px * 3 / 4));
  spec.fps = args.get_double("--fps", spec.fps);
  spec.frames = static_cast<int>(args.get_double("--frames-per-sequence", spec.frames));
  spec.noise_sigma = args.get_double("--noise", spec.noise_sigma);
  spec.seed = static_cast<std::uint32_t>(args.get_double("--seed", spec.seed));
  spec.with_objects = !args.has("--static");
  const int sequences = static_cast<int>(args.get_double("--sequences", kDefaultIntruderSequences));
  std::string error;
  if (sequences < 1 || sequences > 100) error = "--sequences must be 1 .. 100";
  if (error.empty()) validate(spec, &error);
  if (!error.empty()) {
    std::fprintf(stderr, "loom_sim intruders: %s\n", error.c_str());
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  int objects = 0;
  for (int i = 0; i < sequences; ++i) {
    IntruderSequence sequence;
    char name[32];
    std::snprintf(name, sizeof name, "/seq_%02d", i);
    if (!make_intruder_sequence(spec, i, &sequence, &error) ||
        !render_intruder_recording(sequence, out + name, &error)) {
      std::fprintf(stderr, "loom_sim intruders: sequence %d: %s\n", i, error.c_str());
      return 1;
    }
    objects += sequence.object_count;
  }
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int frames = sequences * spec.frames;
  std::printf("rendered %d sequences x %d frames (%dx%d, %s, %d objects) to %s in %.1f s (%.1f ms/frame)\n",
              sequences, spec.frames, spec.width_px, spec.height_px, spec.with_objects ? "moving objects" : "static",
              objects, out.c_str(), elapsed_s, 1000.0 * elapsed_s / frames);
  return 0;
}

}  // namespace loom::host
