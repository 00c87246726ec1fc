// See fault_campaign_command.hpp.
#include "host_sim/app/fault_campaign_command.hpp"

#include <cstdio>
#include <functional>

#include "host_sim/app/fault_records.hpp"
#include "host_sim/app/shard_run.hpp"
#include "host_sim/app/shard_values.hpp"
#include "host_sim/flight/fault_campaign.hpp"
#include "host_sim/flight/stacked_campaign.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/replay/progress_meter.hpp"

namespace loom::host {
namespace {

constexpr OptionSpec kOptions[] = {
    int_option("--injections", 1, 10000, "injections",
               "injections per fault kind (--stacked: flights per pair of kinds and per named triple)"),
    int_option("--seed", 0, 4294967295.0, "", "the campaign's seed (onsets, durations, render noise)"),
    flag_option("--stacked", "two or three faults at once: every pair of kinds and the named triples (docs/faults.md)"),
    int_option("--seeds", 1, 1000, "seeds", "--stacked: seeds S, S+1, ... flown one after another"),
    int_option("--jobs", 1, 256, "jobs", "parallel flights"),
    text_option("--out", "the output folder (summary.txt, injections.csv)"),
    text_option("--data", "the data folder (its textures)"),
    conflicting(text_option("--textures", "the textures folder"), "--data"),
    kShardOption,
};

// The command line, read: which campaign, its settings, where it writes.
struct FaultCommand {
  bool stacked = false;
  FaultCampaignSettings single;
  StackedCampaignSettings stacked_settings;
  std::string out_dir;
  ShardSpec shard;
};

// 0 when the command line can run, else its status (the reason said).
int read_command(const CliArgs& args, const std::string& default_data_dir, FaultCommand* c) {
  const std::string bad = args.check({kOptions});
  if (!bad.empty()) return command_error("fault-campaign", bad, 2);
  if (!args.has("--injections") || !args.has("--seed"))
    return command_error("fault-campaign", "--injections N (1 to 10000) and --seed S are required", 2);
  if (args.has("--seeds") && !args.has("--stacked"))
    return command_error("fault-campaign", "--seeds needs --stacked", 2);
  c->stacked = args.has("--stacked");
  c->single.injections_per_kind = args.get_int("--injections", c->single.injections_per_kind);
  c->single.seed = static_cast<std::uint32_t>(args.get_double("--seed", 1.0));
  c->single.jobs = args.get_int("--jobs", c->single.jobs);
  c->single.textures_dir = textures_dir_of(args, default_data_dir);
  StackedCampaignSettings& st = c->stacked_settings;
  st.flights_per_group = args.get_int("--injections", st.flights_per_group);
  st.seed = c->single.seed;
  st.seeds = args.get_int("--seeds", 1);
  st.jobs = c->single.jobs;
  st.textures_dir = c->single.textures_dir;
  c->out_dir = args.get("--out", "");
  return start_shard_run(args, "fault-campaign", c->out_dir, &c->shard);
}

// The run's flights over every seed: a flight's work item.
long long work_items(const FaultCommand& c) {
  return c.stacked ? static_cast<long long>(stacked_flights_per_seed(c.stacked_settings)) * c.stacked_settings.seeds
                   : fault_campaign_flights(c.single);
}
long long stacked_item(const FaultCommand& c, std::uint32_t seed, int index) {
  return static_cast<long long>(seed - c.stacked_settings.seed) * stacked_flights_per_seed(c.stacked_settings) + index;
}

// The table (after `note`, when not empty) on stdout and in
// out_dir/summary.txt; true when it passed. False in *written, with the
// reason, when the file could not be written.
bool print_table(const std::string& out_dir, const std::string& note, const std::function<bool(std::FILE*)>& table,
                 bool* written, std::string* error) {
  bool passed = true;
  const auto print = [&](std::FILE* out) {
    if (!note.empty()) std::fprintf(out, "%s\n", note.c_str());
    passed = table(out);
  };
  *written = print_report(out_dir.empty() ? "" : out_dir + "/summary.txt", print, error);
  return passed;
}

// The table, injections.csv, and a shard's records and manifest last; the
// flights that could not fly named on stderr. The command's exit status.
template <typename Record>
int report(const CliArgs& args, const FaultCommand& c, const std::vector<Record>& records,
           const std::function<bool(std::FILE*)>& table,
           bool (*write_csv)(const std::string&, const std::vector<Record>&, std::string*),
           const std::string& shard_records, const std::vector<double>& wall_s) {
  const bool sharded = args.has(kShardOption.name);
  std::string error;
  bool written = true;
  const bool passed =
      print_table(c.out_dir, sharded ? shard_note(c.shard, work_items(c), "flights") : "", table, &written, &error);
  for (const Record& r : records)
    if (!r.flew) std::fprintf(stderr, "loom_sim fault-campaign: a flight could not fly: %s\n", r.error.c_str());
  if (!written || (!c.out_dir.empty() && !write_csv(c.out_dir + "/injections.csv", records, &error)) ||
      (sharded && !write_text_file(c.out_dir + "/" + kFaultRecordsName, shard_records, &error)) ||
      !finish_shard_run(args, "fault-campaign", c.out_dir, c.shard,
                        ShardRunFacts{work_items(c), c.single.textures_dir, c.single.jobs, wall_s}, &error))
    return command_error("fault-campaign", error, 1);
  return passed ? 0 : 1;
}

// --stacked: the seeds one after another, the table over all of them
// (stacked_campaign.hpp); OUT/summary.txt and OUT/injections.csv.
int run_stacked(const CliArgs& args, FaultCommand* c) {
  StackedCampaignSettings& settings = c->stacked_settings;
  std::string error;
  if (!c->out_dir.empty() && !prepare_output_folder(c->out_dir, &error))
    return command_error("fault-campaign", error, 1);
  const ShardSpec shard = c->shard;
  settings.flies = [c, shard](std::uint32_t seed, int index) {
    return shard.owns(stacked_item(*c, seed, index), work_items(*c));
  };
  ProgressMeter progress("fault-campaign --stacked", "flights", long(shard.owned_of(work_items(*c))));
  settings.on_flight_done = [&progress]() { progress.step(); };
  std::vector<StackedFlightRecord> records;
  std::vector<StackedSeedRun> seeds;
  std::vector<double> wall_s;
  for (int s = 0; s < settings.seeds; ++s) {
    StackedSeedRun run;
    run.seed = settings.seed + std::uint32_t(s);
    run.wall_s = run_stacked_campaign_seed(settings, run.seed, &records);
    seeds.push_back(run);
    wall_s.push_back(run.wall_s);
  }
  progress.finish();
  return report<StackedFlightRecord>(
      args, *c, records, [&](std::FILE* out) { return print_stacked_campaign(settings, records, seeds, out); },
      write_stacked_campaign_csv, stacked_records_csv(records, settings.seed, stacked_flights_per_seed(settings)),
      wall_s);
}

int run_single(const CliArgs& args, FaultCommand* c) {
  std::string error;
  if (!c->out_dir.empty() && !claim_output_folder(c->out_dir, &error)) return command_error("fault-campaign", error, 1);
  const ShardSpec shard = c->shard;
  const long long flights = work_items(*c);
  c->single.flies = [shard, flights](int flight) { return shard.owns(flight, flights); };
  std::vector<FaultFlightRecord> records;
  const double wall_s = run_fault_campaign(c->single, &records);
  return report<FaultFlightRecord>(
      args, *c, records, [&](std::FILE* out) { return print_fault_campaign(c->single, records, wall_s, out); },
      write_fault_campaign_csv, fault_records_csv(records), {wall_s});
}

}  // namespace

int run_fault_campaign_command(const CliArgs& args, const std::string& default_data_dir) {
  FaultCommand c;
  if (const int status = read_command(args, default_data_dir, &c)) return status;
  return c.stacked ? run_stacked(args, &c) : run_single(args, &c);
}

int merge_fault_campaign_shards(const std::vector<ShardFolder>& shards, const std::string& out_dir) {
  // The run's settings from its options, as the shards read them; the host's jobs summed.
  const StoredCommandLine line("fault-campaign", run_options(shards, out_dir));
  FaultCommand c;
  if (const int status = read_command(line.args(), "", &c)) return status;
  c.single.jobs = c.stacked_settings.jobs = summed_jobs(shards);
  const long long items = shards.front().manifest.items;
  const std::vector<double> wall_s = longest_wall_s(shards);
  std::string records_csv, error;
  // injections.csv rows by flight (stacked: by seed, then flight).
  const CsvRowItem injection_item = [&c](const std::string& row, long long* item) {
    if (!c.stacked) return first_field_item(row, item);
    FieldReader f(row, 3);
    long long seed = 0, index = 0;
    if (!f.integer(&seed) || !f.integer(&index) || seed < c.stacked_settings.seed || index < 0) return false;
    *item = stacked_item(c, std::uint32_t(seed), int(index));
    return true;
  };
  if (!merge_shard_csv_text(csv_parts(shards, kFaultRecordsName), items, first_field_item, &records_csv, &error) ||
      !merge_shard_csvs(csv_parts(shards, "injections.csv"), items, injection_item, out_dir + "/injections.csv", &error) ||
      !copy_unclaimed_files(
          shards,
          [](const std::string& p) { return p == "summary.txt" || p == "injections.csv" || p == kFaultRecordsName; },
          out_dir, &error))
    return command_error("merge", error, 1);
  const std::string note =
      merge_note(shards, "wall_s (a seed's too), jobs, mean_flight_wall_s, max_flight_wall_s and "
                         "injections.csv's wall_s column");
  bool written = true, passed = true;
  if (c.stacked) {
    std::vector<StackedFlightRecord> records;
    std::vector<StackedSeedRun> seeds;
    for (int s = 0; s < c.stacked_settings.seeds; ++s)
      seeds.push_back(StackedSeedRun{c.stacked_settings.seed + std::uint32_t(s),
                                     std::size_t(s) < wall_s.size() ? wall_s[std::size_t(s)] : 0.0});
    if (!read_stacked_records(records_csv, items, &records, &error)) return command_error("merge", error, 1);
    passed = print_table(
        out_dir, note, [&](std::FILE* out) { return print_stacked_campaign(c.stacked_settings, records, seeds, out); },
        &written, &error);
  } else {
    std::vector<FaultFlightRecord> records;
    if (!read_fault_records(records_csv, items, &records, &error)) return command_error("merge", error, 1);
    passed = print_table(
        out_dir, note,
        [&](std::FILE* out) {
          return print_fault_campaign(c.single, records, wall_s.empty() ? 0.0 : wall_s.front(), out);
        },
        &written, &error);
  }
  if (!written) return command_error("merge", error, 1);
  return passed ? 0 : 1;  // as the run itself
}

}  // namespace loom::host
