// `loom_sim intruders`: renders a set of moving-obstacle sequences with
// exact truth boxes (host_sim/render/intruder_scene.hpp) for the motion detector
// and tracker:
//   loom_sim intruders --out DIR [--sequences N] [--frames-per-sequence K] [--seed S]
//                      [--width W --height H] [--fps HZ] [--noise SIGMA] [--static] [--data DIR]
// writes DIR/seq_00, DIR/seq_01, ... each a recording folder (frame_N.pgm,
// timestamps.txt) with truth.csv (frame,x,y,w,h,id) and scene.txt.
// Defaults: 24 sequences of 90 frames (2160 frames, 3 s each at 30 Hz) at
// 320x240; --height defaults to 3/4 of --width. --static renders the same
// camera paths and backgrounds with no objects (truth.csv is its header only)
// for the false-track check.
#pragma once
#include "host_sim/app/cli_args.hpp"

namespace loom::host {

inline constexpr int kDefaultIntruderSequences = 24;

int run_intruders_command(const CliArgs& args, const char* default_data_dir);

}  // namespace loom::host
