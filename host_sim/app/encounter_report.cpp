// See encounter_report.hpp.
#include "host_sim/app/encounter_report.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/app_config.hpp"
#include "firmware/board_profiles.hpp"
#include "host_sim/app/shard_values.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/scoring/quantile.hpp"

namespace loom::host {

namespace {

// The plan row's budget of the board the flights run (AppConfig::board).
std::int64_t plan_budget_us() {
  const fw::BoardProfile& board = fw::board_profile(fw::AppConfig{}.board);
  return fw::task_row(board.rows, board.row_count, fw::TaskId::kPlan).budget_us;
}

}  // namespace

namespace {

constexpr const char* kTotalsMagic = "loom_sim_encounter_totals";
constexpr long long kTotalsFormat = 1;

double fraction(int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; }

// The counts in one fixed order, for the totals file and for adding.
std::vector<long long> counts_of(const EncounterTotals& z) {
  std::vector<long long> v;
  for (int r = 0; r < kEncounterRows; ++r)
    for (int p = 0; p < kEncounterPolicyCount; ++p) v.insert(v.end(), {z.flown[r][p], z.ok[r][p]});
  for (int p = 0; p < kEncounterPolicyCount; ++p) v.insert(v.end(), {z.plans[p], z.replans[p], z.reactive[p]});
  v.insert(v.end(), {z.overruns, z.plan_runs, z.errors});
  return v;
}

bool set_counts(const std::vector<long long>& v, EncounterTotals* z) {
  if (v.size() != counts_of(EncounterTotals{}).size()) return false;
  std::size_t i = 0;
  for (int r = 0; r < kEncounterRows; ++r)
    for (int p = 0; p < kEncounterPolicyCount; ++p) z->flown[r][p] = int(v[i++]), z->ok[r][p] = int(v[i++]);
  for (int p = 0; p < kEncounterPolicyCount; ++p) z->plans[p] = v[i++], z->replans[p] = v[i++], z->reactive[p] = v[i++];
  z->overruns = v[i++];
  z->plan_runs = v[i++];
  z->errors = int(v[i++]);
  return true;
}

void append(std::vector<double>* into, const std::vector<double>& from) { into->insert(into->end(), from.begin(), from.end()); }

}  // namespace

bool succeeded(const EncounterRun& r) {
  return r.ok && r.flight.end == FlightEnd::kGoalReached && !r.flight.safety_violated;
}

double path_overhead(const Scenario& s, const EncounterRun& r) {
  const NedPoint& g = s.waypoints_ned.back();
  const double dx = g.x_m - s.start_ned.x_m, dy = g.y_m - s.start_ned.y_m, dz = g.z_m - s.start_ned.z_m;
  return r.ok ? r.flight.path_length_m / std::sqrt(dx * dx + dy * dy + dz * dz) - 1.0 : 0.0;
}

std::uint32_t plan_overruns(const FlightResult& r) {
  for (const FlightResult::TaskTimes& t : r.tasks)
    if (std::string(t.name) == "plan") return t.stats.overruns;
  return 0;
}

void add_encounter(const EncounterRecord& rec, double safety_radius_m, EncounterTotals* z) {
  if (z->first_encounter < 0 || rec.encounter.index < z->first_encounter) {
    z->first_encounter = rec.encounter.index;
    z->safety_radius_m = safety_radius_m;
  }
  const int g = static_cast<int>(rec.encounter.geometry);
  for (int p = 0; p < kEncounterPolicyCount; ++p) {
    const EncounterRun& r = rec.runs[p];
    if (!r.ok) {
      ++z->errors;
      continue;
    }
    const FlightResult& f = r.flight;
    const int rows[] = {g, kEncounterStaticRow + (rec.encounter.static_obstacle ? 1 : 0),
                        kEncounterCountRow + std::clamp(rec.encounter.intruders, 1, 3) - 1, kEncounterAllRow};
    for (int row : rows) {
      ++z->flown[row][p];
      if (succeeded(r)) ++z->ok[row][p];
    }
    z->separation[p].push_back(f.min_separation_m);
    if (f.end == FlightEnd::kGoalReached) z->overhead[p].push_back(path_overhead(rec.encounter.scenario, r));
    z->plans[p] += f.planner_counters.plans;
    z->replans[p] += f.planner_counters.replans;
    z->reactive[p] += f.planner_counters.reactive_actions;
    if (kEncounterPolicies[p] == DecisionPolicy::kFull) {
      append(&z->plan_ms, f.plan_times_ms);
      z->overruns += plan_overruns(f);
      z->plan_runs += static_cast<long long>(f.plan_times_ms.size());
      z->max_nodes = std::max(z->max_nodes, f.max_tree_nodes_used);
      z->node_capacity = std::max(z->node_capacity, f.tree_node_capacity);
    }
  }
}

void add_totals(const EncounterTotals& from, EncounterTotals* into) {
  std::vector<long long> sum = counts_of(*into);
  const std::vector<long long> add = counts_of(from);
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += add[i];
  set_counts(sum, into);
  for (int p = 0; p < kEncounterPolicyCount; ++p) {
    append(&into->separation[p], from.separation[p]);
    append(&into->overhead[p], from.overhead[p]);
  }
  append(&into->plan_ms, from.plan_ms);
  into->max_nodes = std::max(into->max_nodes, from.max_nodes);
  into->node_capacity = std::max(into->node_capacity, from.node_capacity);
  if (from.first_encounter >= 0 && (into->first_encounter < 0 || from.first_encounter < into->first_encounter)) {
    into->first_encounter = from.first_encounter;
    into->safety_radius_m = from.safety_radius_m;
  }
}

void print_encounter_report(std::FILE* out, const EncounterReportHeader& h, const EncounterTotals& z) {
  std::fprintf(out, "encounters: %d, seed %u, %s, %d jobs, wall %.1f s, %d flights refused\n", h.flown, h.seed,
               h.pipeline, h.jobs, h.wall_s, z.errors);
  std::fprintf(out, "\nsuccess (goal in time, no collision, safety zone %.2f m kept against the true intruders)\n",
               z.safety_radius_m);
  std::fprintf(out, "%-18s %6s", "encounters", "flown");
  for (DecisionPolicy p : kEncounterPolicies) std::fprintf(out, " %15s", to_string(p));
  std::fprintf(out, "\n");
  const char* const kExtraRows[] = {"no_static_obstacle", "static_obstacle", "1_intruder", "2_intruders",
                                    "3_intruders", "all"};
  for (int g = 0; g < kEncounterRows; ++g) {
    const char* name = g < kEncounterGeometryCount ? to_string(static_cast<EncounterGeometry>(g))
                                                   : kExtraRows[g - kEncounterGeometryCount];
    std::fprintf(out, "%-18s %6d", name, z.flown[g][0]);
    for (int p = 0; p < kEncounterPolicyCount; ++p) std::fprintf(out, " %15.3f", fraction(z.ok[g][p], z.flown[g][p]));
    std::fprintf(out, "\n");
  }
  std::fprintf(out, "\n%-16s %12s %12s %12s %12s %10s %10s %10s\n", "policy", "min_sep_p5_m", "min_sep_p50_m",
               "overhead_p50", "overhead_p90", "plans", "replans", "react_steps");
  for (int p = 0; p < kEncounterPolicyCount; ++p) {
    const bool any = !z.separation[p].empty();
    const bool any_overhead = !z.overhead[p].empty();
    std::fprintf(out, "%-16s %12.2f %12.2f %12.3f %12.3f %10lld %10lld %10lld\n", to_string(kEncounterPolicies[p]),
                 any ? quantile_of(z.separation[p], 0.05) : 0.0, any ? quantile_of(z.separation[p], 0.5) : 0.0,
                 any_overhead ? quantile_of(z.overhead[p], 0.5) : 0.0,
                 any_overhead ? quantile_of(z.overhead[p], 0.9) : 0.0, z.plans[p], z.replans[p], z.reactive[p]);
  }
  const double p50 = z.plan_ms.empty() ? 0.0 : quantile_of(z.plan_ms, 0.5);
  const double p99 = z.plan_ms.empty() ? 0.0 : quantile_of(z.plan_ms, 0.99);
  const double pmax = z.plan_ms.empty() ? 0.0 : quantile_of(z.plan_ms, 1.0);
  std::fprintf(out, "\nplan task (full decision, host timer): %lld runs, p50 %.3f ms, p99 %.3f ms, max %.3f ms, "
               "%lld overruns of its %lld us budget; tree nodes used at most %d of %d\n",
               z.plan_runs, p50, p99, pmax, z.overruns,
               static_cast<long long>(plan_budget_us()), z.max_nodes, z.node_capacity);
  if (!h.note.empty()) std::fprintf(out, "%s\n", h.note.c_str());
  std::fprintf(out, "files: %s/encounters.csv, %s/encounter0_top.svg, %s/encounter0_side.svg\n", h.out_dir.c_str(),
               h.out_dir.c_str(), h.out_dir.c_str());
  const int all = kEncounterAllRow;
  std::fprintf(out, "encounters=%d success=%.3f straight=%.3f reactive_only=%.3f free_zone_only=%.3f "
               "plan_p50_ms=%.3f plan_p99_ms=%.3f\n",
               h.encounters, fraction(z.ok[all][3], z.flown[all][3]), fraction(z.ok[all][0], z.flown[all][0]),
               fraction(z.ok[all][1], z.flown[all][1]), fraction(z.ok[all][2], z.flown[all][2]), p50, p99);
}

bool write_encounter_totals(const std::string& path, const EncounterTotals& z, std::string* error) {
  ValueWriter w;
  w.integer(kTotalsMagic, kTotalsFormat);
  w.integers("counts", counts_of(z));
  for (int p = 0; p < kEncounterPolicyCount; ++p) {
    w.reals(std::string("separation_m_") + to_string(kEncounterPolicies[p]), z.separation[p]);
    w.reals(std::string("overhead_") + to_string(kEncounterPolicies[p]), z.overhead[p]);
  }
  w.reals("plan_ms", z.plan_ms);
  w.integer("max_nodes", z.max_nodes);
  w.integer("node_capacity", z.node_capacity);
  w.integer("first_encounter", z.first_encounter);
  w.real("safety_radius_m", z.safety_radius_m);
  return write_text_file(path, w.str(), error);
}

bool read_encounter_totals(const std::string& path, EncounterTotals* z, std::string* error) {
  *z = EncounterTotals{};
  ValueReader r;
  std::vector<long long> counts;
  if (!read_value_file(path, kTotalsMagic, kTotalsFormat, &r, error)) return false;
  if (!r.counts("counts", &counts, error)) return false;
  if (!set_counts(counts, z)) return r.refuse("'counts' does not hold the encounters' counts", error);
  for (int p = 0; p < kEncounterPolicyCount; ++p)
    if (!r.reals(std::string("separation_m_") + to_string(kEncounterPolicies[p]), &z->separation[p], error) ||
        !r.reals(std::string("overhead_") + to_string(kEncounterPolicies[p]), &z->overhead[p], error))
      return false;
  return r.reals("plan_ms", &z->plan_ms, error) && r.bounded("max_nodes", 0, 1 << 30, &z->max_nodes, error) &&
         r.bounded("node_capacity", 0, 1 << 30, &z->node_capacity, error) &&
         r.bounded("first_encounter", -1, 1 << 30, &z->first_encounter, error) &&
         r.real("safety_radius_m", &z->safety_radius_m, error);
}

}  // namespace loom::host
