// merge_campaign_shards (campaign_command.hpp): the campaign of its shards
// (docs/closed-loop.md, "Sharding and merging").
#include <cstdio>

#include "host_sim/app/campaign_command.hpp"
#include "host_sim/app/campaign_report.hpp"
#include "host_sim/replay/output_files.hpp"

namespace loom::host {
namespace {

constexpr const char* kPlotPrefix[2] = {"indoor_", "outdoor_"};

bool starts_with(const std::string& text, const std::string& prefix) { return text.compare(0, prefix.size(), prefix) == 0; }

// The plots and the scenario of each environment's plotted flight, from the
// shard that flew it (every shard plotted its own first one).
bool copy_plots(const std::vector<ShardFolder>& shards, const CampaignTotals& totals, const std::string& out_dir,
                std::string* error) {
  if (!make_folders(out_dir + "/flights", error)) return false;
  for (int e = 0; e < 2; ++e) {
    const PlottedFlight& p = totals.plotted[e];
    if (p.flight < 0) continue;
    for (const ShardFolder& s : shards) {
      if (!s.manifest.shard.owns(p.flight, s.manifest.items)) continue;
      for (const ShardFile& f : s.manifest.files)
        if ((starts_with(f.path, kPlotPrefix[e]) && f.path.find('/') == std::string::npos) ||
            f.path == "flights/" + p.name + ".scn")
          if (!copy_shard_file(s.dir, f.path, out_dir, error)) return false;
    }
  }
  return true;
}

}  // namespace

int merge_campaign_shards(const std::vector<ShardFolder>& shards, const std::string& out_dir) {
  CampaignTotals totals;
  std::string error;
  if (!sum_shard_totals(shards, kCampaignTotalsName, read_campaign_totals, &totals, &error))
    return command_error("merge", error, 1);
  const auto handled = [](const std::string& path) {
    return path == "flights.csv" || path == "obstacles.csv" || path == "summary.txt" || path == kCampaignTotalsName ||
           starts_with(path, "flights/") || starts_with(path, kPlotPrefix[0]) || starts_with(path, kPlotPrefix[1]);
  };
  if (!merge_indexed_csv(shards, "flights.csv", out_dir, &error) ||
      !merge_indexed_csv(shards, "obstacles.csv", out_dir, &error) || !copy_plots(shards, totals, out_dir, &error) ||
      !copy_unclaimed_files(shards, handled, out_dir, &error))
    return command_error("merge", error, 1);
  const ShardManifest& run = shards.front().manifest;
  const std::string note = merge_note(
      shards, "wall_s, jobs, simulated_fps, the render and app ms per frame and the firmware task table");
  const double wall_s = longest_wall_s(shards).empty() ? 0.0 : longest_wall_s(shards).front();
  if (!print_report(out_dir + "/summary.txt",
                    [&](std::FILE* out) {
                      print_campaign_summary(out, int(run.items), summed_jobs(shards), totals, wall_s, note);
                    },
                    &error))
    return command_error("merge", error, 1);
  return totals.errors == 0 ? 0 : 1;  // as the run itself
}

}  // namespace loom::host
