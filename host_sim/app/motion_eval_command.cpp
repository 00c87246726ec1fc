// See motion_eval_command.hpp.
#include "host_sim/app/motion_eval_command.hpp"

#include "hal/sim/recorded_camera.hpp"
#include "hal/sim/text_file.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/replay/replay.hpp"
#include "host_sim/scoring/track_score.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

namespace loom::host {
namespace {

bool is_file(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

// seq_* sub-folders of dir that hold a truth.csv, sorted by name.
std::vector<std::string> sequence_folders(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* listing = ::opendir(dir.c_str())) {
    while (const dirent* entry = ::readdir(listing)) {
      if (std::strncmp(entry->d_name, "seq_", 4) == 0 && is_file(dir + "/" + entry->d_name + "/truth.csv")) {
        names.emplace_back(entry->d_name);
      }
    }
    ::closedir(listing);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string number(double value) {
  if (std::isnan(value)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", value);
  return text;
}

// motion_score.txt: the settings, the summary line, then every number as "key = value".
std::string score_text(const std::string& recording, const std::string& tracks, const TrackScoreConfig& config,
                       const TrackScore& s, const std::string& per_sequence) {
  char settings[256];
  std::snprintf(settings, sizeof settings, "iou_threshold = %g\nmin_size_px = %g\nmax_gap_frames = %d\n",
                config.iou_threshold, config.min_size_px, config.max_gap_frames);
  std::string text = "# loom_sim motion-eval: tracks scored against truth boxes (host_sim/scoring/track_score.hpp)\n";
  text += "recording = " + recording + "\ntracks = " + tracks + "\n" + settings;
  text += per_sequence;
  text += "summary = " + summary_line(s) + "\n";
  for (const TrackScoreField& f : kTrackScoreFields) {
    const std::string value = f.count != nullptr ? std::to_string(s.*f.count) : number(s.*f.ratio);
    text += std::string(f.name) + " = " + value + "\n";
    if (f.count == &TrackScore::sequences) text += s.truth_has_ids ? "truth_has_ids = 1\n" : "truth_has_ids = 0\n";
  }
  return text;
}

// Scores one recording; false with a message on stderr.
bool score_one(const std::string& recording, const std::string& out, const TrackScoreConfig& config, TrackScore* score) {
  const std::string tracks = out + "/tracks.csv";
  if (!is_file(tracks)) {
    std::fprintf(stderr, "loom_sim motion-eval: no %s (the replay writes it; run it first)\n", tracks.c_str());
    return false;
  }
  std::string error;
  if (!score_tracks_files(recording + "/truth.csv", tracks, config, score, &error)) {
    std::fprintf(stderr, "loom_sim motion-eval: %s\n", error.c_str());
    return false;
  }
  return true;
}

// Scores one recording (DIR/truth.csv against OUT/tracks.csv) or each
// sequence of a set (DIR/seq_*/truth.csv against OUT/seq_*/tracks.csv, the
// counts pooled): OUT/motion_score.txt (and OUT/seq_*/motion_score.txt),
// the summary line on stdout. 0, or 1 with the reason on stderr.
int score_recording(const std::string& recording_dir, const std::string& out_dir, const TrackScoreConfig& config) {
  const bool one = is_file(recording_dir + "/truth.csv");
  const std::vector<std::string> names = one ? std::vector<std::string>{""} : sequence_folders(recording_dir);
  if (names.empty())
    return command_error("motion-eval", recording_dir + " has neither truth.csv nor seq_*/truth.csv", 1);
  TrackScore total;
  std::string per_sequence, error;
  for (const std::string& name : names) {
    TrackScore score;
    const std::string recording = one ? recording_dir : recording_dir + "/" + name;
    const std::string out = one ? out_dir : out_dir + "/" + name;
    if (!score_one(recording, out, config, &score)) return 1;
    if (!one) std::printf("%s: %s\n", name.c_str(), summary_line(score).c_str());
    per_sequence += one ? "" : "sequence " + name + " = " + summary_line(score) + "\n";
    if (!write_text_file(out + "/motion_score.txt", score_text(recording, out + "/tracks.csv", config, score, ""),
                         &error))
      return command_error("motion-eval", error, 1);
    accumulate(score, &total);
  }
  if (!one) std::printf("all: ");
  print(total);
  if (!one && !write_text_file(out_dir + "/motion_score.txt",
                               score_text(recording_dir, out_dir + "/seq_*/tracks.csv", config, total, per_sequence),
                               &error))
    return command_error("motion-eval", error, 1);
  return 0;
}


// --frame-stride N: a copy of the recording `from` in `to` that holds
// every N-th frame (the first, N + 1-th, ...), renumbered 0, 1, 2 ... so
// that the camera sees no lost frames, each at its true capture time
// (timestamps.txt, or (N - N_first) / fps without one): the motion task's
// view of a 30 Hz camera when it runs on every N-th frame. The frames are
// symbolic links; truth.csv keeps the rows of the kept frames (renumbered),
// labels.txt and taken.txt their tokens, telemetry.csv is linked as it is
// (its states are served by time). False with the reason in *error.
bool write_strided_recording(const std::string& from, const std::string& to, int stride, double fps,
                             std::string* error) {
  hal::sim::RecordedCamera camera;
  hal::sim::RecordedCameraConfig camera_config;
  camera_config.frame_rate_hz = fps;
  const hal::sim::RecordingOpenResult opened = camera.open(from.c_str(), camera_config);
  if (!camera.is_open()) {
    *error = from + ": cannot open the recording (" + opened.message + ")";
    return false;
  }
  if (::mkdir(to.c_str(), 0755) != 0) {
    *error = "cannot create " + to + ": " + std::strerror(errno);
    return false;
  }
  char* real = ::realpath(from.c_str(), nullptr);
  const std::string source = real != nullptr ? std::string(real) : from;
  std::free(real);
  std::vector<long long> kept_ids;  // the N of each kept frame, in its new order
  std::string times;
  for (std::size_t i = 0; i < camera.frame_count(); i += std::size_t(stride)) {
    const long long id = static_cast<long long>(camera.frame_id(i));
    const std::string link = to + "/frame_" + std::to_string(kept_ids.size()) + ".pgm";
    // The name as the folder spells it is not kept by the camera; frame_N.pgm
    // is tried first, then the zero-padded names the format allows.
    std::string target = source + "/frame_" + std::to_string(id) + ".pgm";
    for (int width = 2; width <= 18 && ::access(target.c_str(), R_OK) != 0; ++width) {
      char name[64];
      std::snprintf(name, sizeof name, "/frame_%0*lld.pgm", width, id);
      target = source + name;
    }
    if (::symlink(target.c_str(), link.c_str()) != 0) {
      *error = "cannot link " + link + ": " + std::strerror(errno);
      return false;
    }
    char t[48];
    std::snprintf(t, sizeof t, "%.6f\n", double(camera.frame_timestamp_us(i)) * 1e-6);
    times += t;
    kept_ids.push_back(id);
  }
  if (!write_text_file(to + "/timestamps.txt", times, error)) return false;
  // One token per frame (labels.txt, taken.txt): the kept frames' tokens.
  std::string text, problem;
  for (const char* name : {"labels.txt", "taken.txt"}) {
    const hal::sim::TextFile got = hal::sim::read_text_file(from + "/" + name, &text, &problem);
    if (got == hal::sim::TextFile::kBad) {
      *error = problem;
      return false;
    }
    if (got == hal::sim::TextFile::kAbsent) continue;
    std::istringstream tokens(text);
    std::string token, kept;
    for (std::size_t i = 0; tokens >> token; ++i)
      if (i % std::size_t(stride) == 0) kept += token + "\n";
    if (!write_text_file(to + "/" + name, kept, error)) return false;
  }
  if (is_file(from + "/telemetry.csv") &&
      ::symlink((source + "/telemetry.csv").c_str(), (to + "/telemetry.csv").c_str()) != 0) {
    *error = "cannot link " + to + "/telemetry.csv: " + std::strerror(errno);
    return false;
  }
  // truth.csv: the header, then the rows of kept frames with their new number.
  const hal::sim::TextFile got = hal::sim::read_text_file(from + "/truth.csv", &text, &problem);
  if (got == hal::sim::TextFile::kBad) {
    *error = problem;
    return false;
  }
  if (got == hal::sim::TextFile::kAbsent) return true;
  std::istringstream lines(text);
  std::string line, truth;
  for (bool header = true; std::getline(lines, line); header = false) {
    if (header) {
      truth += line + "\n";
      continue;
    }
    const std::size_t comma = line.find(',');
    if (comma == std::string::npos) continue;
    char* end = nullptr;
    const long long frame = std::strtoll(line.c_str(), &end, 10);
    if (end != line.c_str() + comma) continue;
    const auto at = std::find(kept_ids.begin(), kept_ids.end(), frame);
    if (at == kept_ids.end()) continue;
    truth += std::to_string(at - kept_ids.begin()) + line.substr(comma) + "\n";
  }
  return write_text_file(to + "/truth.csv", truth, error);
}

}  // namespace

int run_motion_eval_command(const CliArgs& args) {
  // README.md's command list; the detector switches: docs/moving-obstacles.md, "Scores over seeds".
  static constexpr OptionSpec kOptions[] = {
      text_option("--recording", "the recording folder or set"),
      text_option("--out", "the output folder"),
      real_option("--iou-threshold", 0.001, 1, "", "IoU for a match"),
      real_option("--min-size-px", 0, 10000, "px", "smallest scored box"),
      int_option("--max-gap-frames", 1, 100000, "frames", "longest gap in a track"),
      real_option("--fps", 1, 1000, "Hz", "the recording's frame rate"),
      // The motion task on every N-th frame of the camera (a timetable that
      // runs it at a fraction of the frame rate), each at its true time.
      int_option("--frame-stride", 1, 100, "frames", "replay every N-th frame"),
      // Without a replay the replay's settings would be ignored.
      conflicting(flag_option("--score-only", "score OUT/tracks.csv without a replay"),
                  "--fps --frame-stride --two-interval --lk-min-window-px --max-corners --lk-max-level --no-lk-prediction "
                  "--moving-lk-predicted-level --difference-sigmas --ego --ego-derotated-level "
                  "--epipolar-below-threshold"),
      int_option("--two-interval", 0, 1, "", "two-interval difference, 0 or 1"),
      int_option("--lk-min-window-px", 3, 255, "px", "smallest LK window"),
      int_option("--max-corners", 1, 100000, "corners", "background corners"),
      int_option("--lk-max-level", 0, 16, "levels", "pyramid levels above the base"),
      // It turns the moving-point prediction off, whatever its level.
      conflicting(flag_option("--no-lk-prediction", "LK from the unmoved points over every level"),
                  "--moving-lk-predicted-level --ego-derotated-level"),
      int_option("--moving-lk-predicted-level", -1, 16, "levels", "predicted LK levels, -1: off"),
      real_option("--difference-sigmas", 0, 100, "sigmas", "difference noise threshold"),
      int_option("--ego", 0, 1, "", "the ego-motion rules (derotated starts, epipolar test), 0 or 1"),
      int_option("--ego-derotated-level", -1, 16, "levels", "derotated LK levels, -1: off"),
      int_option("--epipolar-below-threshold", 0, 1, "", "keep points across their epipolar line under T, 0 or 1"),
  };
  const std::string unknown = args.check({kOptions});
  const std::string recording = args.get("--recording", "");
  const std::string out = args.get("--out", "");
  TrackScoreConfig config;
  config.iou_threshold = args.get_double("--iou-threshold", config.iou_threshold);
  config.min_size_px = args.get_double("--min-size-px", config.min_size_px);
  config.max_gap_frames = args.get_int("--max-gap-frames", config.max_gap_frames);
  if (!unknown.empty()) return command_error("motion-eval", unknown, 2);
  if (recording.empty() || out.empty()) return command_error("motion-eval", "needs --recording DIR --out OUT", 2);
  std::string claim_error;
  if (!claim_output_folder(out, &claim_error)) return command_error("motion-eval", claim_error, 1);
  // --frame-stride N: the replay and the scores on OUT/strided, every N-th
  // frame of each sequence (write_strided_recording).
  const int stride = args.get_int("--frame-stride", 1);
  std::string source = recording;
  if (stride > 1) {
    source = out + "/strided";
    std::vector<std::string> names = sequence_folders(recording);
    const bool set = !names.empty();
    std::string error;
    if (set && ::mkdir(source.c_str(), 0755) != 0)
      return command_error("motion-eval", "cannot create " + source + ": " + std::strerror(errno), 1);
    if (!set) names.emplace_back("");
    for (const std::string& name : names) {
      const std::string from = set ? recording + "/" + name : recording;
      const std::string to = set ? source + "/" + name : source;
      if (!write_strided_recording(from, to, stride, args.get_double("--fps", 30.0), &error))
        return command_error("motion-eval", error, 1);
    }
  }
  // The replay through the firmware app (its motion and tracking tasks
  // write OUT/tracks.csv), one per sequence of a set, then the scores.
  if (!args.has("--score-only")) {
    std::vector<std::string> sequences = sequence_folders(source);
    const bool is_set = !sequences.empty();
    if (!is_set) sequences.emplace_back("");
    double detect_sum = 0, motion_sum = 0, motion_p90_max = 0;
    for (const std::string& seq : sequences) {
      ReplayOptions options;
      options.recording_dir = is_set ? source + "/" + seq : source;
      options.out_dir = is_set ? out + "/" + seq : out;
      options.write_pictures = false;
      options.report = nullptr;
      options.frame_rate_hz = args.get_double("--fps", options.frame_rate_hz);
      // Detector switches for scoring one change at a time (docs/moving-obstacles.md,
      // "Scores over seeds"): --two-interval 0|1, --lk-min-window-px N (15: one 15 px window),
      // --max-corners N (background corners), --lk-max-level L (pyramid levels above the base),
      // --no-lk-prediction (LK from the unmoved points over every level, the seed's search).
      options.motion.two_interval_difference =
          args.get_double("--two-interval", options.motion.two_interval_difference ? 1 : 0) != 0;
      options.motion.moving_lk_min_window_px =
          args.get_int("--lk-min-window-px", options.motion.moving_lk_min_window_px);
      options.motion.max_corners = args.get_int("--max-corners", options.motion.max_corners);
      options.motion.lk_max_level = args.get_int("--lk-max-level", options.motion.lk_max_level);
      options.motion.moving_lk_predicted_max_level = args.get_int(
          "--moving-lk-predicted-level", options.motion.moving_lk_predicted_max_level);
      options.motion.difference_noise_sigmas =
          args.get_double("--difference-sigmas", options.motion.difference_noise_sigmas);
      // The ego-motion rules (docs/moving-obstacles.md, "Ego-motion rules"):
      // --ego 0 ignores the frames' camera states (the image-only detector).
      const bool ego = args.get_int("--ego", 1) != 0;
      options.motion.ego_derotated_starts = options.motion.ego_derotated_starts && ego;
      options.motion.epipolar_test = options.motion.epipolar_test && ego;
      options.motion.ego_derotated_max_level =
          args.get_int("--ego-derotated-level", options.motion.ego_derotated_max_level);
      options.motion.epipolar_below_threshold =
          args.get_int("--epipolar-below-threshold", options.motion.epipolar_below_threshold ? 1 : 0) != 0;
      if (args.has("--no-lk-prediction")) {
        options.motion.lk_predicted_max_level = -1;
        options.motion.moving_lk_predicted_max_level = -1;
        options.motion.ego_derotated_max_level = -1;
      }
      ReplaySummary summary;
      std::string error;
      if (!run_replay(options, &summary, &error)) {
        std::fprintf(stderr, "loom_sim motion-eval: replay of %s: %s\n", options.recording_dir.c_str(), error.c_str());
        return 1;
      }
      detect_sum += summary.detect_median_ms;
      motion_sum += summary.motion_track_median_ms;
      motion_p90_max = std::max(motion_p90_max, summary.motion_track_p90_ms);
    }
    const double n = double(sequences.size());
    std::printf("replayed %zu sequence(s): frontal detect median %.2f ms; motion+track median %.2f ms, p90 up to %.2f ms "
                "(per sequence, averaged)\n",
                sequences.size(), detect_sum / n, motion_sum / n, motion_p90_max);
  }
  return score_recording(source, out, config);
}

}  // namespace loom::host
