// `loom_sim bench`: per-frame time of the size-expansion detector (median,
// p90, max, with keypoint counts) at 640x480 and 324x244, default mode and
// paper mode side by side in one run, each selectable feature type, their
// ratios, and each mode's score on the dev data when ../shared/data is there.
#pragma once
#include <string>

namespace loom::host {

struct BenchOptions {
  std::string data_dir;      // ../shared/data; textures and dev sequences
  int synthetic_frames = 90;
  double frame_rate_hz = 30.0;
};

// Prints the tables to stdout; returns a process exit code.
int run_bench(const BenchOptions& options);

}  // namespace loom::host
