// `loom_sim state-eval`: the obstacle state estimator
// (algo/tracking/obstacle_state_estimator.hpp, seed 001 section III.2)
// against the rendered truth of the intruder scenes
// (host_sim/render/intruder_scene.hpp), docs/obstacle-state.md.
//
// For each seed it draws and renders --sequences intruder sequences; every
// frame's truth boxes (the visible extents the renderer measures) go through
// the multi-target tracker (the firmware's configuration) as its detections,
// and its confirmed tracks, with the camera's true velocity and attitude,
// through the estimator. Truth boxes, not the motion detector: this
// isolates the estimator (and the tracker's smoothing) from detection
// misses and false boxes. Each reported state is matched to the truth
// object whose box its track's box overlaps most (IoU >= 0.3); the range
// error and the velocity error are then binned by the true range.
//
// The scene's world (x right, y down, z forward, the camera's axes at rest)
// is read as NED by (N, E, D) = (z, x, y); the camera's attitude becomes the
// vehicle's yaw, pitch and roll through the forward-looking mount.
//
// Writes OUT/state_errors.csv (one row per matched state and frame) and
// OUT/state_eval.txt (the tables printed).
#pragma once
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

// Options: --out OUT [--seeds N (5) --seed S (1) --sequences K (12) --frames F (90)
//   --width PX (320) --height PX --class drone|person|generic --no-expansion-cue --data DIR
//   --camera-speed-mps V (0.8: the intruder set's; the camera's forward speed is drawn in [0, V])
//   --speed-std-mps --accel-psd --size-m (the class prior), --size-noise --bearing-noise (the EKF's
//   measurement noise, rad): for sensitivity runs].
// 0 on success, 1 when a sequence cannot be drawn or written, 2 for bad options.
int run_state_eval_command(const CliArgs& args, const char* default_data_dir);

}  // namespace loom::host
