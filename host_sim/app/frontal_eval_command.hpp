// `loom_sim frontal-eval`: the frontal detector on the rendered validation
// set (host_sim/render/frontal_clip.hpp, docs/frontal-validation.md). For
// each seed it renders the clips into OUT/seed_S/<kind>_<ii>/, replays each
// through the firmware app (host_sim/replay/replay.hpp, the one frame
// pipeline) with the given detector options, scores its detections.csv
// against the clip's truth.csv (host_sim/scoring/frontal_score.hpp) and
// prints the figures per seed, their mean and the worst seed.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "algo/expansion/expansion_detector_config.hpp"
#include "firmware/app_config.hpp"
#include "host_sim/app/cli_args.hpp"
#include "host_sim/app/shard_merge.hpp"
#include "host_sim/app/shard_spec.hpp"
#include "host_sim/render/frontal_clip.hpp"
#include "host_sim/scoring/frontal_score.hpp"

namespace loom::host {

struct FrontalEvalOptions {
  int seeds = 5;
  int first_seed = 1;
  int clips_per_kind = 6;
  std::string out_dir;
  FrontalSetConfig set;
  ExpansionDetectorConfig detector{};
  // The window of each approach: [t_alarm(v), t_alarm(v) + window_width_s]
  // at the clip's speed, the alarm time of the flight's vehicle
  // (fw::vehicle_alarm_config); `window` only for a clip without a speed.
  AlarmTimeConfig alarm = fw::vehicle_alarm_config(fw::AppConfig{});
  double window_width_s = 1.0;
  TtcWindow window;
  int jobs = 2;              // clips replayed at once, each with its own firmware app
  bool keep_frames = false;  // false: frame_N.pgm removed once the clip is scored (the seed renders them again)
  bool progress = false;     // a progress line on stderr
  // The moving-obstacle tasks cost a third of a replay and do not touch the
  // frontal result; --with-motion runs them (the flight configuration).
  bool motion_enabled = false;
  double telemetry_latency_error_s = 0.0;  // ReplayOptions::telemetry_latency_error_s
  // The clips this run renders and scores: shard K/N's block of the clips
  // in job order (seeds, then kinds, then clips; docs/closed-loop.md, "Sharding and merging").
  ShardSpec shard;
  std::string note;  // a line the report carries before its last (a shard's, a merge's); "" none
};

// What one clip adds to the figures (frontal_records.hpp).
struct FrontalClipRecord {
  int job = 0;        // the clip's index in the run: seeds, then kinds, then clips
  int seed_slot = 0;  // 0 for --seed S, 1 for S + 1, ...
  int frames = 0;     // captures written (not dropped)
  ClipScore score;
};

struct FrontalEvalResult {
  std::vector<int> seeds;
  std::vector<std::vector<ClipScore>> clips;  // per seed, in set order (kinds, then index)
  std::vector<FrontalFigures> per_seed;
  FrontalSeedSummary summary;
  long long frames = 0;  // frames replayed
  double wall_s = 0.0;
  std::vector<FrontalClipRecord> records;  // the clips run, in job order
};

// Renders, replays and scores every clip of options.shard; writes
// OUT/seed_S/clips.csv and OUT/frontal_eval.txt and prints the report to
// `report` (nullptr: none). False with a reason when a clip cannot be
// rendered, replayed or scored.
bool run_frontal_eval(const FrontalEvalOptions& options, FrontalEvalResult* result, std::FILE* report,
                      std::string* error);
// The report: the set, the window, each seed's figures, their mean and worst, the time, options.note, the last line.
void print_frontal_eval_report(std::FILE* out, const FrontalEvalOptions& options, const FrontalEvalResult& result);

int run_frontal_eval_command(const CliArgs& args, const char* default_data_dir);
// `loom_sim merge` of frontal-eval shards (`--shard K/N`, docs/closed-loop.md,
// "Sharding and merging"): each seed's clips.csv merged, the clips' folders
// copied, the report printed from the shards' records into frontal_eval.txt.
// 0, or 1 with the reason said when a file cannot be merged.
int merge_frontal_eval_shards(const std::vector<ShardFolder>& shards, const std::string& out_dir);

}  // namespace loom::host
