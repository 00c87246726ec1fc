// `loom_sim motion-eval --recording DIR --out OUT`: replays DIR through
// the firmware app (its motion and track tasks write OUT/tracks.csv; each
// sequence of a set DIR/seq_* into OUT/seq_*), then scores the tracks
// against the recording's truth boxes (host_sim/scoring/track_score.hpp):
// OUT/motion_score.txt (a set's counts pooled, and OUT/seq_*/motion_score.txt)
// and the one-line summary on stdout. --score-only scores tracks already there.
// --frame-stride N replays and scores every N-th frame at its true time
// (a copy of the recording in OUT/strided, frames renumbered).
#pragma once

#include "host_sim/app/cli_args.hpp"

namespace loom::host {

// Options: --recording DIR --out OUT [--iou-threshold R] [--min-size-px PX] [--max-gap-frames N] [--frame-stride N] ...
int run_motion_eval_command(const CliArgs& args);

}  // namespace loom::host
