// See frontal_records.hpp.
#include "host_sim/app/frontal_records.hpp"

#include "host_sim/app/shard_csv_merge.hpp"
#include "host_sim/app/shard_values.hpp"

namespace loom::host {
namespace {

constexpr const char* kHeader =
    "job,seed_slot,frames,kind,score_frames,flagged_frames,flag_onsets,first_flag_frame,first_flag_ttc_s,"
    "window_earliest_s,window_latest_s,outcome";
constexpr std::size_t kFields = 12;

bool read_record(const std::string& row, FrontalClipRecord* r) {
  FieldReader f(row, kFields);
  int kind = 0, outcome = 0;
  ClipScore& s = r->score;
  f.integer(0, 1 << 30, &r->job);
  f.integer(0, 1 << 30, &r->seed_slot);
  f.integer(0, 1 << 30, &r->frames);
  f.integer(0, kFrontalClipKindCount - 1, &kind);
  f.integer(0, 1 << 30, &s.frames);
  f.integer(0, 1 << 30, &s.flagged_frames);
  f.integer(0, 1 << 30, &s.flag_onsets);
  f.integer(&s.first_flag_frame);
  f.real(&s.first_flag_ttc_s);
  f.real(&s.window.earliest_s);
  f.real(&s.window.latest_s);
  f.integer(0, int(ApproachOutcome::kNeverFlagged), &outcome);
  s.kind = static_cast<FrontalClipKind>(kind);
  s.outcome = static_cast<ApproachOutcome>(outcome);
  return f.ok();
}

}  // namespace

int frontal_job_index(const FrontalEvalOptions& options, int seed_slot, FrontalClipKind kind, int index) {
  return (seed_slot * kFrontalClipKindCount + int(kind)) * options.clips_per_kind + index;
}

void frontal_result_of(const FrontalEvalOptions& options, const std::vector<FrontalClipRecord>& records,
                       FrontalEvalResult* result) {
  const double wall_s = result->wall_s;
  *result = FrontalEvalResult{};
  result->wall_s = wall_s;
  result->clips.assign(static_cast<std::size_t>(options.seeds), {});
  for (const FrontalClipRecord& r : records) {
    result->clips[static_cast<std::size_t>(r.seed_slot)].push_back(r.score);
    result->frames += r.frames;
  }
  for (int s = 0; s < options.seeds; ++s) {
    result->seeds.push_back(options.first_seed + s);
    result->per_seed.push_back(frontal_figures(result->clips[static_cast<std::size_t>(s)]));
  }
  result->summary = summarise_seeds(result->per_seed, result->seeds);
}

std::string frontal_records_csv(const std::vector<FrontalClipRecord>& records) {
  std::string csv = std::string(kHeader) + "\n";
  for (const FrontalClipRecord& r : records) {
    const ClipScore& s = r.score;
    FieldWriter w;
    w.integer(r.job).integer(r.seed_slot).integer(r.frames).integer(int(s.kind)).integer(s.frames);
    w.integer(s.flagged_frames).integer(s.flag_onsets).integer(s.first_flag_frame).real(s.first_flag_ttc_s);
    w.real(s.window.earliest_s).real(s.window.latest_s).integer(int(s.outcome));
    csv += w.row() + "\n";
  }
  return csv;
}

bool read_frontal_records(const std::string& csv, long long jobs, std::vector<FrontalClipRecord>* records,
                          std::string* error) {
  return read_item_rows(csv, jobs, read_record, records, error);
}

}  // namespace loom::host
