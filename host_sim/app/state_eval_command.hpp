// `loom_sim state-eval`: the obstacle state estimator
// (algo/tracking/obstacle_state_estimator.hpp, seed 001 section III.2)
// against the rendered truth of the intruder scenes
// (host_sim/render/intruder_scene.hpp), docs/obstacle-state.md.
//
// What it renders, matches and bins, and what it writes (OUT/state_eval.txt,
// OUT/state_errors.csv):
// docs/obstacle-state.md, "Measured error against rendered truth".
// Truth boxes, not the motion detector, go to the tracker: this isolates
// the estimator from detection misses and false boxes. Besides the errors:
// the consistency (NEES, NIS against their chi-square bands), the box
// noise against the truth's projection, and the objects' sizes.
#pragma once
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

// The vehicle's state the estimator is given is the trajectory's through the
// sensor-error model (docs/sensor-errors.md), found at each frame's capture
// time as the firmware finds it (host_sim/telemetry/frame_telemetry.hpp);
// --exact-telemetry gives it the truth instead (diagnostics).
// Options: --out OUT [--seeds N (5) --seed S (1) --sequences K (12) --frames F (90)
//   --width PX (320) --height PX --class drone|person|generic --no-expansion-cue --exact-telemetry --data DIR
//   --camera-speed-mps V (0.8: the intruder set's; the camera's forward speed is drawn in [0, V])
//   --speed-std-mps --accel-psd --size-m --size-log-std (the class prior), --size-noise (a fraction)
//   --bearing-noise (rad) (the EKF's measurement noise), --filtered-box --axis-aligned-box
//   --own-velocity-time-constant-s (the estimator's measurement and control): for sensitivity runs].
// 0 on success, 1 when a sequence cannot be drawn or written, 2 for bad options.
int run_state_eval_command(const CliArgs& args, const char* default_data_dir);

}  // namespace loom::host
