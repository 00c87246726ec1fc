// Runs the size-expansion detector over a rendered scene in memory and
// keeps, per frame, what the integration tests compare with the truth.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "algo/expansion/expansion_detector.hpp"
#include "host_sim/render/approach_scene.hpp"

namespace loom::test {

struct FrameOutcome {
  host::FrameTruth truth;
  bool evaluated = false;
  bool state = false;
  bool obstacle = false;
  bool hover = false;
  double ratio_c = 0;
  double ratio_mkp = 0;
  double ttc_s = -1;
  int interval_frames = 0;
  int kept = 0;
};

inline std::string textures_dir() { return std::string(LOOM_DATA_DIR) + "/textures"; }

inline std::vector<FrameOutcome> run_scene(const host::ApproachSpec& spec, const ExpansionDetectorConfig& config) {
  std::vector<FrameOutcome> out;
  host::ApproachScene scene;
  std::string error;
  if (!scene.init(spec, &error)) return out;
  const int w = spec.width_px, h = spec.height_px;
  std::vector<std::byte> memory(ExpansionDetector::arena_bytes_needed(config, w, h));
  ByteArena arena(memory.data(), memory.size());
  auto detector = std::make_unique<ExpansionDetector>();
  if (!detector->init(config, w, h, &arena)) return out;
  std::vector<std::uint8_t> pixels(std::size_t(w) * std::size_t(h));
  const MutableGreyImage image{pixels.data(), w, h, w};
  for (int i = 0; i < scene.frame_count(); ++i) {
    FrameOutcome o;
    if (!scene.render(i, image, &o.truth)) break;
    const ExpansionResult& r = detector->process(image.view(), o.truth.t_s, o.truth.frame);
    o.evaluated = r.skip == ExpansionSkip::kNone;
    o.state = r.state;
    o.obstacle = r.obstacle;
    o.hover = r.hover;
    o.ratio_c = r.ratio_c;
    o.ratio_mkp = r.ratio_mkp;
    o.ttc_s = r.ttc_s;
    o.interval_frames = r.interval_frames;
    o.kept = r.kept;
    out.push_back(o);
  }
  return out;
}

}  // namespace loom::test
