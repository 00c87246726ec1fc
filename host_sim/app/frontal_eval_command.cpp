#include "host_sim/app/frontal_eval_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>

#include "host_sim/app/detector_options.hpp"
#include "host_sim/app/frontal_records.hpp"
#include "host_sim/app/shard_run.hpp"
#include "host_sim/app/shard_values.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/replay/progress_meter.hpp"
#include "host_sim/replay/replay.hpp"

namespace loom::host {

namespace {

struct ClipJob {
  int job = 0;  // its index in the run's clips
  int seed_slot = 0;
  FrontalClip clip;
  std::string dir;
  int frames = 0;  // captures written (not dropped)
  ClipScore score;
  std::string error;
};

std::string clip_name(const FrontalClip& clip) {
  char name[48];
  std::snprintf(name, sizeof name, "%s_%02d", to_string(clip.kind), clip.index);
  return name;
}

std::vector<ClipJob> plan_jobs(const FrontalEvalOptions& options, long long* frames) {
  std::vector<ClipJob> jobs;
  *frames = 0;
  for (int s = 0; s < options.seeds; ++s) {
    const int seed = options.first_seed + s;
    for (int k = 0; k < kFrontalClipKindCount; ++k) {
      for (int i = 0; i < options.clips_per_kind; ++i) {
        ClipJob job;
        job.job = int(jobs.size());
        job.seed_slot = s;
        job.clip = draw_frontal_clip(static_cast<FrontalClipKind>(k), i, std::uint64_t(seed), options.set);
        job.dir = options.out_dir + "/seed_" + std::to_string(seed) + "/" + clip_name(job.clip);
        for (std::uint8_t d : job.clip.scene.dropped) job.frames += d == 0 ? 1 : 0;
        *frames += job.frames;
        jobs.push_back(std::move(job));
      }
    }
  }
  return jobs;
}

// Render, replay through the firmware app, score; the frames go unless kept.
bool run_job(const FrontalEvalOptions& options, ClipJob* job) {
  if (!render_frontal_clip(job->clip, job->dir, &job->error)) return false;
  ReplayOptions replay;
  replay.recording_dir = job->dir;
  replay.out_dir = job->dir + "/replay";
  replay.frame_rate_hz = job->clip.scene.frame_rate_hz;
  replay.write_pictures = false;
  replay.detector = options.detector;
  replay.report = nullptr;
  replay.motion_enabled = options.motion_enabled;
  replay.telemetry_latency_error_s = options.telemetry_latency_error_s;
  ReplaySummary summary;
  if (!run_replay(replay, &summary, &job->error)) return false;
  std::vector<FrontalTruthRow> truth;
  std::vector<FlagRow> flags;
  if (!read_frontal_truth(job->dir + "/truth.csv", &truth, &job->error) ||
      !read_detection_flags(replay.out_dir + "/detections.csv", &flags, &job->error))
    return false;
  // The window of this clip's speed and frame rate (docs/frontal-validation.md, "The window").
  const TtcWindow window = alarm_window(options.alarm, truth_speed_mps(truth), 1.0 / job->clip.scene.frame_rate_hz,
                                        options.window_width_s, options.window);
  if (!score_frontal_clip(job->clip.kind, truth, flags, window, &job->score, &job->error)) return false;
  if (!options.keep_frames) {
    for (int i = 0; i < job->clip.scene.capture_count; ++i)
      ::unlink((job->dir + "/frame_" + std::to_string(i + 1) + ".pgm").c_str());
  }
  return true;
}

bool write_clips_csv(const std::string& path, const std::vector<const ClipJob*>& jobs, std::string* error) {
  return write_file(path, [&](std::FILE* f) {
    std::fprintf(f, "clip,kind,motion,frame_rate_hz,frames,dropped,start_ttc_s,first_flag_frame,first_flag_ttc_s,"
                    "outcome,flag_onsets,flagged_frames,window_latest_s,window_earliest_s\n");
    for (const ClipJob* job : jobs) {
      const FrontalTruth first = frontal_truth_at(job->clip, 0);
      std::fprintf(f, "%s,%s,%s,%g,%d,%d,%.3f,%lld,%.3f,%s,%d,%d,%.3f,%.3f\n", clip_name(job->clip).c_str(),
                   to_string(job->clip.kind), to_string(job->clip.motion), job->clip.scene.frame_rate_hz,
                   job->score.frames, job->clip.scene.capture_count - job->frames, first.ttc_s,
                   job->score.first_flag_frame, job->score.first_flag_ttc_s, to_string(job->score.outcome),
                   job->score.flag_onsets, job->score.flagged_frames, job->score.window.latest_s,
                   job->score.window.earliest_s);
    }
  }, error);
}

void print_seed(std::FILE* out, int seed, const FrontalFigures& f) {
  std::fprintf(out,
               "seed %d approach: %d clips, in_window %d (%.3f) early %d (%.3f) late %d never %d (missed %.3f), "
               "median true TTC at first flag %.2f s\n",
               seed, f.approaches, f.in_window, f.in_window_fraction(), f.early, f.early_fraction(), f.late, f.never,
               f.missed_fraction(), f.median_first_flag_ttc_s);
  std::fprintf(out, "seed %d passing: %d clips, %d frames, %d flags, %.3f flags per 1000 frames\n", seed,
               f.passing_clips, f.passing_frames, f.passing_flags, f.passing_flags_per_1000());
  std::fprintf(out, "seed %d nonapproach: %d clips, %d frames, %d flags, %.3f flags per 1000 frames\n", seed,
               f.nonapproach_clips, f.nonapproach_frames, f.nonapproach_flags, f.nonapproach_flags_per_1000());
}

}  // namespace

void print_frontal_eval_report(std::FILE* out, const FrontalEvalOptions& options, const FrontalEvalResult& r) {
  std::fprintf(out,
               "frontal-eval: %d seeds from %d, %d clips per kind, %dx%d at %g Hz (%.0f %% at %g Hz), textures %s\n",
               options.seeds, options.first_seed, options.clips_per_kind, options.set.width_px, options.set.height_px,
               options.set.frame_rate_hz, 100.0 * options.set.half_rate_share, 0.5 * options.set.frame_rate_hz,
               options.set.textures_dir.empty() ? "procedural" : options.set.textures_dir.c_str());
  std::fprintf(out,
               "window: first flag at a true TTC in [t_alarm(v), t_alarm(v) + %.2f s] of each clip's speed v "
               "(brake %.2f m/s^2, zone %.2f m, latency %.3f s + one frame; 1 m/s: [%.2f, %.2f] s, 5 m/s: "
               "[%.2f, %.2f] s at 30 Hz); earlier is early, later or never is missed; vehicle state %s\n",
               options.window_width_s, options.alarm.brake_decel_mps2, options.alarm.safety_zone_m,
               options.alarm.command_latency_s, alarm_time_s(options.alarm, 1.0, 1.0 / 30),
               alarm_time_s(options.alarm, 1.0, 1.0 / 30) + options.window_width_s,
               alarm_time_s(options.alarm, 5.0, 1.0 / 30), alarm_time_s(options.alarm, 5.0, 1.0 / 30) + options.window_width_s,
               options.detector.use_vehicle_state ? "used" : "ignored (--no-vehicle-state)");
  if (options.telemetry_latency_error_s != 0.0)
    std::fprintf(out, "telemetry latency mis-set by %+.0f ms (--latency-error-ms)\n", options.telemetry_latency_error_s * 1e3);
  for (std::size_t s = 0; s < r.per_seed.size(); ++s) print_seed(out, r.seeds[s], r.per_seed[s]);
  const FrontalSeedSummary& m = r.summary;
  std::fprintf(out,
               "mean over %d seeds: in_window %.3f early %.3f missed %.3f, median true TTC at first flag %.2f s, "
               "passing %.3f and nonapproach %.3f flags per 1000 frames\n",
               m.seeds, m.in_window, m.early, m.missed, m.median_ttc_s, m.passing_per_1000, m.nonapproach_per_1000);
  std::fprintf(out,
               "worst seed: in_window %.3f (seed %d), early %.3f (seed %d), missed %.3f (seed %d), "
               "passing %.3f per 1000 (seed %d), nonapproach %.3f per 1000 (seed %d)\n",
               m.worst_in_window, m.worst_in_window_seed, m.worst_early, m.worst_early_seed, m.worst_missed,
               m.worst_missed_seed, m.worst_passing_per_1000, m.worst_passing_seed, m.worst_nonapproach_per_1000,
               m.worst_nonapproach_seed);
  std::fprintf(out, "frames %lld in %.1f s (%.0f frames/s rendered and replayed, %d jobs)\n", r.frames, r.wall_s,
               r.wall_s > 0 ? static_cast<double>(r.frames) / r.wall_s : 0.0, options.jobs);
  if (!options.note.empty()) std::fprintf(out, "%s\n", options.note.c_str());
  std::fprintf(out, "%s\n", frontal_eval_line(m).c_str());
}

bool run_frontal_eval(const FrontalEvalOptions& options, FrontalEvalResult* result, std::FILE* report,
                      std::string* error) {
  if (options.seeds < 1 || options.clips_per_kind < 1 || options.out_dir.empty())
    return fail(error, "need --seeds >= 1, --clips-per-kind >= 1 and --out");
  const auto start = std::chrono::steady_clock::now();
  *result = FrontalEvalResult{};
  long long all_frames = 0;
  std::vector<ClipJob> jobs = plan_jobs(options, &all_frames);
  // The clips of this run's shard (all without --shard); the draws are the whole set's.
  const long long clips = static_cast<long long>(jobs.size());
  jobs.erase(std::remove_if(jobs.begin(), jobs.end(), [&](const ClipJob& j) { return !options.shard.owns(j.job, clips); }),
             jobs.end());
  ProgressMeter progress("frontal-eval", "clips", long(jobs.size()), stderr, options.progress, 0.0);
  run_jobs(int(jobs.size()), options.jobs, [&](int j) {
    ClipJob& job = jobs[std::size_t(j)];
    if (!run_job(options, &job) && job.error.empty()) job.error = "failed";
    if (!job.error.empty()) job.error = job.dir + ": " + job.error;
  }, &progress);
  std::vector<std::vector<const ClipJob*>> by_seed(static_cast<std::size_t>(options.seeds));
  std::vector<FrontalClipRecord> records;
  for (const ClipJob& job : jobs) {
    if (!job.error.empty()) return fail(error, job.error);
    records.push_back(FrontalClipRecord{job.job, job.seed_slot, job.frames, job.score});
    by_seed[static_cast<std::size_t>(job.seed_slot)].push_back(&job);
  }
  frontal_result_of(options, records, result);
  result->records = std::move(records);
  for (int s = 0; s < options.seeds; ++s) {
    const std::string path = options.out_dir + "/seed_" + std::to_string(options.first_seed + s) + "/clips.csv";
    if (!make_folders(options.out_dir + "/seed_" + std::to_string(options.first_seed + s), error) ||
        !write_clips_csv(path, by_seed[static_cast<std::size_t>(s)], error))
      return false;
  }
  result->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report != nullptr) print_frontal_eval_report(report, options, *result);
  return write_file(options.out_dir + "/frontal_eval.txt",
                    [&](std::FILE* f) { print_frontal_eval_report(f, options, *result); }, error);
}

namespace {

// README.md's command list.
constexpr OptionSpec kOwn[] = {
    int_option("--seeds", 1, 10000, "seeds", "seeds to render"),
    int_option("--seed", 0, 2147483647.0, "", "first seed"),
    text_option("--out", "the output folder"),
    int_option("--clips-per-kind", 1, 10000, "clips", "clips per kind and seed"),
    int_option("--width", 64, 1280, "px", "image width"),
    int_option("--height", 48, 960, "px", "image height"),
    real_option("--fps", 2, 1000, "Hz", "frame rate (half of the clips at half of it)"),
    text_option("--data", "the data folder"),
    int_option("--jobs", 1, 256, "jobs", "parallel jobs"),
    flag_option("--keep-frames", "keep the rendered frames"),
    flag_option("--no-progress", "no progress line"),
    flag_option("--with-motion", "run the moving-object tasks too"),
    real_option("--latency-error-ms", -500, 500, "ms", "the telemetry's latency mis-set by this much"),
    kShardOption,
};

// 0 when the command line can run, else its status (the reason said).
int read_options(const CliArgs& args, const char* default_data_dir, FrontalEvalOptions* options) {
  const std::string unknown = args.check({kOwn, kDetectorOptions});
  FrontalEvalOptions& o = *options;
  o.out_dir = args.get("--out", "");
  o.seeds = args.get_int("--seeds", o.seeds);
  o.first_seed = args.get_int("--seed", o.first_seed);
  o.clips_per_kind = args.get_int("--clips-per-kind", o.clips_per_kind);
  o.set.width_px = args.get_int("--width", o.set.width_px);
  o.set.height_px = args.get_int("--height", o.set.width_px * 3 / 4);
  o.set.frame_rate_hz = args.get_double("--fps", o.set.frame_rate_hz);
  o.jobs = args.get_int("--jobs", o.jobs);
  o.keep_frames = args.has("--keep-frames");
  o.motion_enabled = args.has("--with-motion");
  o.telemetry_latency_error_s = args.get_double("--latency-error-ms", 0.0) * 1e-3;
  o.progress = !args.has("--no-progress") && ::isatty(2) != 0;
  o.set.textures_dir = textures_dir_of(args, default_data_dir);
  std::string error;
  if (!unknown.empty()) error = unknown;
  else if (o.out_dir.empty()) error = "--out OUT is required";
  if (!error.empty() || !detector_config_from_args(args, &o.detector, &error))
    return command_error("frontal-eval", error, 2);
  return start_shard_run(args, "frontal-eval", o.out_dir, &o.shard);
}

// The run's clips: seeds x kinds x clips per kind.
long long clip_count(const FrontalEvalOptions& o) {
  return static_cast<long long>(o.seeds) * kFrontalClipKindCount * o.clips_per_kind;
}

// The clip (its job index) of a clips.csv row of seed slot `slot`: its name, KIND_II.
bool clip_row_job(const FrontalEvalOptions& o, int slot, const std::string& row, long long* job) {
  const std::string name = row.substr(0, row.find(','));
  const std::size_t underscore = name.rfind('_');
  long long index = -1;
  if (underscore == std::string::npos || !read_integer(name.substr(underscore + 1), &index) || index < 0 ||
      index >= o.clips_per_kind)
    return false;
  for (int k = 0; k < kFrontalClipKindCount; ++k)
    if (name.substr(0, underscore) == to_string(static_cast<FrontalClipKind>(k))) {
      *job = frontal_job_index(o, slot, static_cast<FrontalClipKind>(k), int(index));
      return true;
    }
  return false;
}

}  // namespace

int run_frontal_eval_command(const CliArgs& args, const char* default_data_dir) {
  FrontalEvalOptions o;
  if (const int status = read_options(args, default_data_dir, &o)) return status;
  const bool sharded = args.has(kShardOption.name);
  if (sharded) o.note = shard_note(o.shard, clip_count(o), "clips");
  std::string error;
  if (!claim_output_folder(o.out_dir, &error)) return command_error("frontal-eval", error, 1);
  FrontalEvalResult result;
  // A shard's records and manifest last, for merge.
  if (!run_frontal_eval(o, &result, stdout, &error) ||
      (sharded && !write_text_file(o.out_dir + "/" + kFrontalRecordsName, frontal_records_csv(result.records), &error)) ||
      !finish_shard_run(args, "frontal-eval", o.out_dir, o.shard,
                        ShardRunFacts{clip_count(o), o.set.textures_dir, o.jobs, {result.wall_s}}, &error))
    return command_error("frontal-eval", error, 1);
  return 0;
}

int merge_frontal_eval_shards(const std::vector<ShardFolder>& shards, const std::string& out_dir) {
  // The run's options from the shards' command line, the textures they used, the host's jobs summed.
  const StoredCommandLine line("frontal-eval", run_options(shards, out_dir));
  FrontalEvalOptions o;
  if (const int status = read_options(line.args(), "", &o)) return status;
  o.set.textures_dir = shards.front().manifest.textures;
  o.jobs = summed_jobs(shards);
  o.note = merge_note(shards, "the time and the frames per second");
  std::string records_csv, error;
  std::vector<FrontalClipRecord> records;
  if (!merge_shard_csv_text(csv_parts(shards, kFrontalRecordsName), clip_count(o), first_field_item, &records_csv,
                            &error) ||
      !read_frontal_records(records_csv, clip_count(o), &records, &error))
    return command_error("merge", error, 1);
  // Each seed's clips.csv by clip; the clips' folders copied.
  for (int s = 0; s < o.seeds; ++s) {
    const std::string name = "seed_" + std::to_string(o.first_seed + s) + "/clips.csv";
    const CsvRowItem job_of = [&o, s](const std::string& row, long long* job) { return clip_row_job(o, s, row, job); };
    if (!make_folders(out_dir + "/seed_" + std::to_string(o.first_seed + s), &error) ||
        !merge_shard_csvs(csv_parts(shards, name), clip_count(o), job_of, out_dir + "/" + name, &error))
      return command_error("merge", error, 1);
  }
  const auto handled = [](const std::string& p) {
    return p == "frontal_eval.txt" || p == kFrontalRecordsName ||
           (p.compare(0, 5, "seed_") == 0 && p.find('/') == p.rfind('/') && p.size() > 10 &&
            p.compare(p.size() - 10, 10, "/clips.csv") == 0);
  };
  if (!copy_unclaimed_files(shards, handled, out_dir, &error)) return command_error("merge", error, 1);
  FrontalEvalResult result;
  result.wall_s = longest_wall_s(shards).empty() ? 0.0 : longest_wall_s(shards).front();
  frontal_result_of(o, records, &result);
  if (!print_report(out_dir + "/frontal_eval.txt", [&](std::FILE* f) { print_frontal_eval_report(f, o, result); },
                    &error))
    return command_error("merge", error, 1);
  return 0;
}

}  // namespace loom::host
