// The frontal evaluation's per-clip records (`loom_sim frontal-eval`,
// docs/frontal-validation.md): what each clip adds to the figures, and the
// result made from them in clip order, for the run itself and for the
// merge of its shards (docs/closed-loop.md, "Sharding and merging"), which
// reads them back from OUT/shard_records.csv exactly (a double as %.17g).
#pragma once
#include <string>
#include <vector>

#include "host_sim/app/frontal_eval_command.hpp"

namespace loom::host {

inline constexpr const char* kFrontalRecordsName = "shard_records.csv";

// The clip's job index from its seed slot, kind and index in its kind.
int frontal_job_index(const FrontalEvalOptions& options, int seed_slot, FrontalClipKind kind, int index);

// The result's clips, per-seed figures, summary and frames from the
// records of every clip run (in job order); its wall time left as it is.
void frontal_result_of(const FrontalEvalOptions& options, const std::vector<FrontalClipRecord>& records,
                       FrontalEvalResult* result);

// The shard's file: a header, one row per clip, the job index first.
std::string frontal_records_csv(const std::vector<FrontalClipRecord>& records);
// Merged rows back (every job 0..jobs-1 once, in order); false naming the row.
bool read_frontal_records(const std::string& csv, long long jobs, std::vector<FrontalClipRecord>* records,
                          std::string* error);

}  // namespace loom::host
