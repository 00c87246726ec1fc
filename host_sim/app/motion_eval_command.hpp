// `loom_sim motion-eval --recording DIR --out OUT`: scores a replay's
// tracks against the recording's truth boxes (host_sim/scoring/track_score.hpp).
//
// DIR is one recording (DIR/truth.csv; tracks from OUT/tracks.csv) or a
// set of them (DIR/seq_*/truth.csv; tracks from OUT/seq_*/tracks.csv, the
// counts pooled over the set). Writes OUT/motion_score.txt (and, for a
// set, OUT/seq_*/motion_score.txt) and prints the one-line summary.
//
// Today the tracks must already be there; the final command first replays
// DIR through the firmware app (which writes the tracks.csv files) and then
// calls run_motion_eval_scoring.
#pragma once
#include <string>

#include "host_sim/app/cli_args.hpp"
#include "host_sim/scoring/track_score.hpp"

namespace loom::host {

// 0 when scored, 1 when a file is missing or malformed (the reason on stderr).
int run_motion_eval_scoring(const std::string& recording_dir, const std::string& out_dir);
int run_motion_eval_scoring(const std::string& recording_dir, const std::string& out_dir,
                            const TrackScoreConfig& config);

// Options: --recording DIR --out OUT [--iou-threshold R] [--min-size-px PX] [--max-gap-frames N].
int run_motion_eval_command(const CliArgs& args);

}  // namespace loom::host
