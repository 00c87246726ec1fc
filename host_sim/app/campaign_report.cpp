// See campaign_report.hpp.
#include "host_sim/app/campaign_report.hpp"

#include <algorithm>
#include <cstring>

#include "firmware/board_profiles.hpp"
#include "host_sim/app/fly_command.hpp"
#include "host_sim/app/shard_values.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/scoring/quantile.hpp"

namespace loom::host {
namespace {

constexpr const char* kTotalsMagic = "loom_sim_campaign_totals";
constexpr long long kTotalsFormat = 1;

void add_task_times(const std::vector<FlightResult::TaskTimes>& from, std::vector<FlightResult::TaskTimes>* into) {
  if (into->empty()) {
    *into = from;
    return;
  }
  for (std::size_t k = 0; k < from.size() && k < into->size(); ++k) {
    fw::TaskStats& a = (*into)[k].stats;
    const fw::TaskStats& b = from[k].stats;
    a.max_time_us = std::max(a.max_time_us, b.max_time_us);
    a.runs += b.runs;
    a.total_time_us += b.total_time_us;
    a.overruns += b.overruns;
    a.skips += b.skips;
  }
}

void print_tally_row(std::FILE* out, const char* env, const char* cls, const char* motion, int situated, int detected) {
  std::fprintf(out, "%-8s %-9s %-12s %9d %9d %7d %8.1f%%\n", env, cls, motion, situated, detected, situated - detected,
               situated ? 100.0 * detected / situated : 0.0);
}

// Table 1; answers the textured obstacles situated and detected in all.
ClassTally print_table1(std::FILE* out, const CampaignTotals& totals) {
  const ObstacleClass classes[] = {ObstacleClass::kPeople, ObstacleClass::kObstacle, ObstacleClass::kPillar,
                                   ObstacleClass::kTree, ObstacleClass::kWall, ObstacleClass::kHanging};
  std::fprintf(out, "\nTable 1 (simulation): detection per class (textured obstacles)\n");
  std::fprintf(out, "%-8s %-9s %-12s %9s %9s %7s %9s\n", "env", "class", "motion", "situated", "detected", "failed",
               "accuracy");
  ClassTally total;
  for (int e = 0; e < 2; ++e) {
    int env_s = 0, env_d = 0;
    for (ObstacleClass c : classes) {
      for (int m = 0; m < 2; ++m) {
        const ClassTally& t = totals.tally[e][int(c)][m];
        if (t.situated == 0) continue;
        print_tally_row(out, e == 0 ? "indoor" : "outdoor", to_string(c), m ? "approaching" : "static", t.situated,
                        t.detected);
        env_s += t.situated;
        env_d += t.detected;
      }
    }
    if (env_s > 0) print_tally_row(out, e == 0 ? "indoor" : "outdoor", "all", "", env_s, env_d);
    total.situated += env_s;
    total.detected += env_d;
  }
  print_tally_row(out, "total", "", "", total.situated, total.detected);
  return total;
}

void print_untextured(std::FILE* out, const CampaignTotals& totals) {
  std::fprintf(out, "\nUntextured walls and pillars (the paper's Fig. 15 failure case), on their own:\n");
  for (int e = 0; e < 2; ++e) {
    const ClassTally& bare = totals.bare[e];
    if (bare.situated > 0)
      std::fprintf(out, "%-8s untextured situated=%d detected=%d failed=%d accuracy=%.1f%%\n",
                   e == 0 ? "indoor" : "outdoor", bare.situated, bare.detected, bare.situated - bare.detected,
                   100.0 * bare.detected / bare.situated);
  }
  std::fprintf(out, "test obstacles never in view (the flight ended before them): %d\n", totals.not_encountered);
}

void print_table3(std::FILE* out, const CampaignTotals& z) {
  std::fprintf(out, "\nTable 3 (simulation): avoidance\n%-10s %8s %8s %8s %9s\n", "scenario", "flights", "success",
               "failure", "accuracy");
  const auto row = [&](const char* scenario, int flights, int successes) {
    std::fprintf(out, "%-10s %8d %8d %8d %8.1f%%\n", scenario, flights, successes, flights - successes,
                 flights ? 100.0 * successes / flights : 0.0);
  };
  row("straight", z.straight_ok, z.straight_success);
  row("hover", z.hover_ok, z.hover_success);
  row("total", z.flights_ok, z.successes);
}

void print_distances(std::FILE* out, const std::vector<double>& distances) {
  std::vector<double> sorted = distances;
  std::sort(sorted.begin(), sorted.end());
  std::fprintf(out, "\nDetection distance (camera to surface at the first flag, textured obstacles, m):\n");
  if (sorted.empty()) return;
  auto pct = [&](double p) { return quantile_of_sorted(sorted, p); };
  std::fprintf(out, "min=%.2f p10=%.2f median=%.2f p90=%.2f max=%.2f\n", sorted.front(), pct(0.1), pct(0.5), pct(0.9),
               sorted.back());
  for (double lo = 0.0; lo < 6.0; lo += 0.5) {
    const auto n = std::count_if(sorted.begin(), sorted.end(), [&](double d) { return d >= lo && d < lo + 0.5; });
    std::fprintf(out, "  [%.1f, %.1f) m %5ld %s\n", lo, lo + 0.5, static_cast<long>(n),
                 std::string(std::size_t(60.0 * double(n) / double(sorted.size())), '#').c_str());
  }
}

// The counts in one fixed order, for the totals file.
std::vector<long long> counts_of(const CampaignTotals& z) {
  std::vector<long long> v = {z.flights_ok, z.successes, z.straight_ok, z.straight_success, z.hover_ok,
                              z.hover_success, z.frames, z.false_alarm_frames, z.errors, z.not_encountered};
  for (const auto& env : z.tally)
    for (const auto& cls : env)
      for (const ClassTally& t : cls) v.insert(v.end(), {t.situated, t.detected});
  for (const ClassTally& t : z.bare) v.insert(v.end(), {t.situated, t.detected});
  return v;
}

bool set_counts(const std::vector<long long>& v, CampaignTotals* z) {
  const std::size_t expected = counts_of(CampaignTotals{}).size();
  if (v.size() != expected) return false;
  std::size_t i = 0;
  for (int* c : {&z->flights_ok, &z->successes, &z->straight_ok, &z->straight_success, &z->hover_ok,
                 &z->hover_success, &z->frames, &z->false_alarm_frames, &z->errors, &z->not_encountered})
    *c = int(v[i++]);
  for (auto& env : z->tally)
    for (auto& cls : env)
      for (ClassTally& t : cls) t.situated = int(v[i++]), t.detected = int(v[i++]);
  for (ClassTally& t : z->bare) t.situated = int(v[i++]), t.detected = int(v[i++]);
  return true;
}

// "NAME BUDGET_US RUNS TOTAL_US MAX_US OVERRUNS SKIPS" of one task, the
// name one of the firmware's task table (its own string is kept).
bool read_task_line(const std::string& line, FlightResult::TaskTimes* t) {
  const std::vector<std::string> w = split_words(line);
  if (w.size() != 7) return false;
  t->name = nullptr;
  // Every board has the same tasks; the workstation's table names them.
  const fw::BoardProfile& board = fw::board_profile(fw::BoardId::kWorkstation);
  for (std::size_t i = 0; i < board.row_count; ++i)
    if (w[0] == board.rows[i].name) t->name = board.rows[i].name;
  long long n[6];
  for (int k = 0; k < 6; ++k)
    if (!read_integer(w[std::size_t(k) + 1], &n[k]) || n[k] < 0) return false;
  t->budget_us = n[0];
  t->stats.runs = std::uint32_t(n[1]);
  t->stats.total_time_us = n[2];
  t->stats.max_time_us = n[3];
  t->stats.overruns = std::uint32_t(n[4]);
  t->stats.skips = std::uint32_t(n[5]);
  return t->name != nullptr;
}

}  // namespace

void add_flight(const FlightResult& r, bool hover, CampaignTotals* totals) {
  CampaignTotals& z = *totals;
  ++z.flights_ok;
  z.successes += r.success ? 1 : 0;
  (hover ? z.hover_ok : z.straight_ok) += 1;
  (hover ? z.hover_success : z.straight_success) += r.success ? 1 : 0;
  z.frames += r.frames;
  z.false_alarm_frames += r.false_alarm_frames;
  z.render_s += r.render_wall_s;
  z.app_s += r.app_wall_s;
  add_task_times(r.tasks, &z.tasks);
}

void add_obstacle(const ObstacleOutcome& o, bool indoor, bool approaching, CampaignTotals* totals) {
  if (!o.test_obstacle) return;
  if (!o.encountered) {
    ++totals->not_encountered;
    return;
  }
  ClassTally& t = o.untextured ? totals->bare[indoor ? 0 : 1]
                               : totals->tally[indoor ? 0 : 1][int(o.obstacle_class)][approaching ? 1 : 0];
  ++t.situated;
  if (o.detected) {
    ++t.detected;
    if (!o.untextured) totals->distances.push_back(o.detection_distance_m);
  }
}

void add_totals(const CampaignTotals& from, CampaignTotals* into) {
  std::vector<long long> sum = counts_of(*into);
  const std::vector<long long> add = counts_of(from);
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += add[i];
  set_counts(sum, into);
  into->distances.insert(into->distances.end(), from.distances.begin(), from.distances.end());
  if (!from.tasks.empty()) add_task_times(from.tasks, &into->tasks);
  into->render_s += from.render_s;
  into->app_s += from.app_s;
  for (int e = 0; e < 2; ++e) {
    const PlottedFlight& p = from.plotted[e];
    PlottedFlight& q = into->plotted[e];
    if (p.flight >= 0 && (q.flight < 0 || p.flight < q.flight)) q = p;
  }
}

void print_campaign_summary(std::FILE* out, int flights, int jobs, const CampaignTotals& z, double wall,
                            const std::string& note) {
  const ClassTally total = print_table1(out, z);
  print_untextured(out, z);
  print_table3(out, z);
  print_distances(out, z.distances);
  std::fprintf(out, "\nFirmware tasks over the campaign (closed loop, host timer):\n");
  print_task_times(z.tasks, out, 10);
  if (!note.empty()) std::fprintf(out, "\n%s\n", note.c_str());
  std::fprintf(out, "\nflights=%d errors=%d frames=%d false_alarm_frames=%d wall_s=%.1f jobs=%d "
               "simulated_fps=%.1f (render %.1f ms/frame, app %.1f ms/frame)\n",
               flights, z.errors, z.frames, z.false_alarm_frames, wall, jobs, z.frames / std::max(wall, 1e-9),
               1e3 * z.render_s / std::max(z.frames, 1), 1e3 * z.app_s / std::max(z.frames, 1));
  std::fprintf(out, "detection_accuracy=%.4f avoidance_success=%.4f obstacles=%d flights=%d\n",
               total.situated ? double(total.detected) / total.situated : 0.0,
               z.flights_ok ? double(z.successes) / z.flights_ok : 0.0, total.situated, z.flights_ok);
}

bool write_campaign_totals(const std::string& path, const CampaignTotals& z, std::string* error) {
  ValueWriter w;
  w.integer(kTotalsMagic, kTotalsFormat);
  w.integers("counts", counts_of(z));
  w.reals("distances_m", z.distances);
  for (const FlightResult::TaskTimes& t : z.tasks) {
    const fw::TaskStats& s = t.stats;
    w.text("task", std::string(t.name) + " " + std::to_string(t.budget_us) + " " + std::to_string(s.runs) + " " +
                       std::to_string(s.total_time_us) + " " + std::to_string(s.max_time_us) + " " +
                       std::to_string(s.overruns) + " " + std::to_string(s.skips));
  }
  w.real("render_s", z.render_s);
  w.real("app_s", z.app_s);
  for (int e = 0; e < 2; ++e) {
    const std::string env = e == 0 ? "indoor" : "outdoor";
    w.integer("plotted_" + env, z.plotted[e].flight);
    if (!w.text("plotted_" + env + "_name", z.plotted[e].name))
      return fail(error, "cannot write " + path + ": a scenario name holds a newline");
  }
  return write_text_file(path, w.str(), error);
}

bool read_campaign_totals(const std::string& path, CampaignTotals* z, std::string* error) {
  *z = CampaignTotals{};
  ValueReader r;
  std::vector<long long> counts;
  if (!read_value_file(path, kTotalsMagic, kTotalsFormat, &r, error)) return false;
  if (!r.counts("counts", &counts, error) || !r.reals("distances_m", &z->distances, error) ||
      !r.real("render_s", &z->render_s, error) || !r.real("app_s", &z->app_s, error))
    return false;
  if (!set_counts(counts, z)) return r.refuse("'counts' does not hold the campaign's counts", error);
  for (const std::string& line : r.all("task")) {
    FlightResult::TaskTimes t;
    if (!read_task_line(line, &t)) return r.refuse("a 'task' line is not a firmware task's times: " + line, error);
    z->tasks.push_back(t);
  }
  for (int e = 0; e < 2; ++e) {
    const std::string env = e == 0 ? "indoor" : "outdoor";
    long long flight = -1;
    if (!r.integer("plotted_" + env, &flight, error) || !r.text("plotted_" + env + "_name", &z->plotted[e].name, error))
      return false;
    if (flight < -1 || flight > 2147483647) return r.refuse("plotted_" + env + " out of range", error);
    z->plotted[e].flight = int(flight);
  }
  return true;
}

}  // namespace loom::host
