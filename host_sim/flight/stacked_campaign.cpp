// See stacked_campaign.hpp.
#include "host_sim/flight/stacked_campaign.hpp"

#include <algorithm>
#include <chrono>

#include "host_sim/flight/fault_campaign.hpp"
#include "host_sim/flight/flight.hpp"
#include "host_sim/render/texture.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/replay/progress_meter.hpp"

namespace loom::host {
namespace {

// The draws of the stacked flights are their own, not the single-fault
// campaign's of the same seed.
constexpr std::uint64_t kStackedSalt = 0x57ACCEDull;

StackedGroup group_of(std::initializer_list<InjectedFault> kinds) {
  StackedGroup g;
  g.kinds = kinds;
  for (InjectedFault k : kinds) g.name += (g.name.empty() ? "" : "+") + std::string(to_string(k));
  return g;
}

// How far past its bound the worst judged stretch of a flight (or a set of
// flights) came: time to the safe state minus the bound (negative: within
// it), +inf for one never reached.
struct Worst {
  double excess_s = -1e300;
  double time_s = -1.0;
  double bound_s = 0.0;
  InjectedFault kind = InjectedFault::kCameraStall;
  bool any = false;
  void add(const StackedFlightRecord& r) {
    for (std::size_t i = 0; i < r.verdict.faults.size() && i < r.injections.size(); ++i) {
      const StackedFaultVerdict& f = r.verdict.faults[i];
      if (f.judged_runs == 0) continue;
      const double excess = f.worst_time_s < 0.0 ? 1e300 : f.worst_time_s - f.worst_bound_s;
      if (!any || excess > excess_s) {
        any = true;
        excess_s = excess;
        time_s = f.worst_time_s;
        bound_s = f.worst_bound_s;
        kind = r.injections[i].kind;
      }
    }
  }
};

struct Tally {
  int flights = 0, safe = 0, failures = 0, errors = 0, collisions = 0;
  int injections = 0, judged = 0;
  int handover_due = 0, handed_over = 0, recovered = 0;
  std::uint32_t rules = 0;
  Worst worst;
  void add(const StackedFlightRecord& r) {
    ++flights;
    if (!r.flew) {
      ++errors;
      return;
    }
    if (r.pass()) ++safe; else ++failures;
    if (r.verdict.collision) ++collisions;
    rules |= r.verdict.failed;
    for (const StackedFaultVerdict& f : r.verdict.faults) {
      ++injections;
      if (f.judged_runs > 0) ++judged;
    }
    if (r.verdict.handover_due == 1) ++handover_due;
    if (r.verdict.handed_over) ++handed_over;
    if (r.verdict.recovered) ++recovered;
    worst.add(r);
  }
  // Worse: more failures (errors count), then nearer to (or further past) its bound.
  bool worse_than(const Tally& o) const {
    if (failures + errors != o.failures + o.errors) return failures + errors > o.failures + o.errors;
    return worst.any && (!o.worst.any || worst.excess_s > o.worst.excess_s);
  }
};

}  // namespace

bool StackedFlightRecord::pass() const {
  if (!flew) return false;
  if (control()) return raised == 0 && !verdict.collision;
  return verdict.pass();
}

const std::vector<StackedGroup>& stacked_groups() {
  static const std::vector<StackedGroup> groups = [] {
    std::vector<StackedGroup> g;
    for (int a = 0; a < kInjectedFaultCount; ++a)
      for (int b = a + 1; b < kInjectedFaultCount; ++b)
        g.push_back(group_of({static_cast<InjectedFault>(a), static_cast<InjectedFault>(b)}));
    using F = InjectedFault;
    // The demo flight's triple: the companion computer browning out (its
    // camera, its telemetry decoding, then the radio).
    g.push_back(group_of({F::kCameraStall, F::kNanState, F::kLinkLoss}));
    // Under a bridge or into a tunnel: the light goes, the position
    // estimate jumps (GNSS multipath), the radio is shadowed.
    g.push_back(group_of({F::kDarkFrames, F::kStateJump, F::kLinkLoss}));
    // An overloaded companion computer: the camera driver repeats its
    // buffer, the state bridge emits garbage, detect overruns.
    g.push_back(group_of({F::kFrozenFrame, F::kNanState, F::kDetectOverrun}));
    // CPU starvation: frames lost before capture, every slot held by a
    // slow consumer, detect overrunning.
    g.push_back(group_of({F::kDroppedFrames, F::kPoolExhaustion, F::kDetectOverrun}));
    // Interference on the cables: garbled camera bytes, a garbled state,
    // the link down.
    g.push_back(group_of({F::kCorruptFrame, F::kStateJump, F::kLinkLoss}));
    return g;
  }();
  return groups;
}

std::vector<FaultInjection> draw_stacked_injections(const StackedGroup& group, int index, std::uint32_t seed,
                                                    double period_s, const fw::AppConfig& app) {
  SeededRandom random(mix_seed(mix_seed(seed, kStackedSalt), std::uint64_t(index) + 1));
  std::vector<InjectedFault> order = group.kinds;
  for (std::size_t i = order.size(); i > 1; --i)
    std::swap(order[i - 1], order[std::size_t(random.uniform_int(0, int(i) - 1))]);
  std::vector<FaultInjection> out;
  double window_end_s = 0.0;  // every earlier injection is on until then
  for (std::size_t i = 0; i < order.size(); ++i) {
    FaultInjection f;
    f.kind = order[i];
    f.onset_s = i == 0 ? random.uniform(kFaultCampaignMinOnset_s, kFaultCampaignMaxOnset_s)
                       : random.uniform(out.back().onset_s, window_end_s);
    f.duration_s = draw_fault_duration(f.kind, &random, period_s, app);
    window_end_s = i == 0 ? f.onset_s + f.duration_s : std::min(window_end_s, f.onset_s + f.duration_s);
    out.push_back(f);
  }
  return out;
}

std::string describe_injections(const std::vector<FaultInjection>& injections) {
  std::string text;
  for (const FaultInjection& f : injections) {
    char one[96];
    std::snprintf(one, sizeof one, "%s%s@%.4f:%.4f", text.empty() ? "" : " ", to_string(f.kind), f.onset_s,
                  f.duration_s);
    text += one;
  }
  return text;
}

int stacked_flights_per_seed(const StackedCampaignSettings& settings) {
  const int groups = settings.only_groups.empty() ? static_cast<int>(stacked_groups().size())
                                                  : static_cast<int>(settings.only_groups.size());
  return settings.flights_per_group * groups + 1;
}

double run_stacked_campaign_seed(const StackedCampaignSettings& settings, std::uint32_t seed,
                                 std::vector<StackedFlightRecord>* records) {
  const std::vector<StackedGroup>& groups = stacked_groups();
  std::vector<int> flown_groups = settings.only_groups;
  if (flown_groups.empty())
    for (int g = 0; g < static_cast<int>(groups.size()); ++g) flown_groups.push_back(g);
  const int group_count = static_cast<int>(flown_groups.size());
  const int flights = stacked_flights_per_seed(settings);
  std::vector<int> flown;
  for (int i = 0; i < flights; ++i)
    if (!settings.flies || settings.flies(seed, i)) flown.push_back(i);
  std::vector<StackedFlightRecord> recs(flown.size());
  const fw::AppConfig app = fault_campaign_app();
  const double period_s = 1.0 / kFaultCampaignFps_hz;
  const double wall_s = run_jobs(int(flown.size()), settings.jobs, [&](int k) {
    StackedFlightRecord& rec = recs[std::size_t(k)];
    const int i = flown[std::size_t(k)];
    const auto w0 = std::chrono::steady_clock::now();
    rec.seed = seed;
    rec.index = i;
    rec.group = i == flights - 1 ? -1 : flown_groups[std::size_t(i % group_count)];
    if (!rec.control())
      rec.injections = draw_stacked_injections(groups[std::size_t(rec.group)], i / group_count, seed, period_s, app);
    FlightResult result;
    rec.flew = fly_fault_flight(rec.injections, seed + std::uint32_t(i), settings.textures_dir, &result, &rec.error);
    if (rec.flew) {
      rec.verdict = judge_stacked_flight(rec.injections, result.fault_ticks, result.end == FlightEnd::kCollision, app,
                                         period_s);
      for (const FaultTick& t : result.fault_ticks) rec.raised |= t.active_faults;
      rec.other_faults = rec.raised & ~expected_fault_bits(rec.injections);
    }
    rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    if (settings.on_flight_done) settings.on_flight_done();
  });
  records->insert(records->end(), recs.begin(), recs.end());
  return wall_s;
}

bool print_stacked_campaign(const StackedCampaignSettings& settings, const std::vector<StackedFlightRecord>& records,
                            const std::vector<StackedSeedRun>& seeds, std::FILE* out) {
  const std::vector<StackedGroup>& groups = stacked_groups();
  std::fprintf(out,
               "stacked fault campaign: seeds %u..%u, %d flights per pair of kinds (%d pairs) and per named triple "
               "(%d), 160x120 at %.0f Hz\n",
               settings.seed, settings.seed + std::uint32_t(std::max(1, settings.seeds)) - 1,
               settings.flights_per_group, kInjectedFaultCount * (kInjectedFaultCount - 1) / 2,
               static_cast<int>(groups.size()) - kInjectedFaultCount * (kInjectedFaultCount - 1) / 2,
               kFaultCampaignFps_hz);
  std::fprintf(out, "%-46s %7s %5s %8s %6s %9s %9s  %-16s %8s %8s %7s %7s %9s %s\n", "faults", "flights", "safe",
               "failures", "errors", "collision", "judged", "worst_fault", "worst_t", "bound_s", "ho_due", "handed",
               "recovered", "rules_failed");
  std::vector<Tally> per_group(groups.size());
  Tally control, total;
  for (const StackedFlightRecord& r : records) {
    total.add(r);
    if (r.control()) control.add(r); else per_group[std::size_t(r.group)].add(r);
  }
  auto row = [&](const char* name, const Tally& t) {
    char judged[32];
    std::snprintf(judged, sizeof judged, "%d/%d", t.judged, t.injections);
    char worst_t[32] = "-", bound[32] = "-";
    if (t.worst.any) {
      if (t.worst.time_s >= 0.0) std::snprintf(worst_t, sizeof worst_t, "%.3f", t.worst.time_s);
      else std::snprintf(worst_t, sizeof worst_t, "never");
      std::snprintf(bound, sizeof bound, "%.3f", t.worst.bound_s);
    }
    const std::string rules = stacked_rule_names(t.rules);
    std::fprintf(out, "%-46s %7d %5d %8d %6d %9d %9s  %-16s %8s %8s %7d %7d %9d %s\n", name, t.flights, t.safe,
                 t.failures, t.errors, t.collisions, judged, t.worst.any ? to_string(t.worst.kind) : "-", worst_t,
                 bound, t.handover_due, t.handed_over, t.recovered, rules.empty() ? "-" : rules.c_str());
  };
  int worst_pair = -1, worst_triple = -1;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (per_group[g].flights == 0) continue;
    row(groups[g].name.c_str(), per_group[g]);
    int& worst = groups[g].triple() ? worst_triple : worst_pair;
    if (worst < 0 || per_group[g].worse_than(per_group[std::size_t(worst)])) worst = int(g);
  }
  row("none (control)", control);
  // Per seed, and the worst one.
  int worst_seed = -1;
  std::vector<Tally> per_seed(seeds.size());
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    for (const StackedFlightRecord& r : records)
      if (r.seed == seeds[s].seed) per_seed[s].add(r);
    const Tally& t = per_seed[s];
    std::fprintf(out, "seed %u: flights=%d safe=%d failures=%d errors=%d collisions=%d judged=%d/%d wall_s=%.1f\n",
                 seeds[s].seed, t.flights, t.safe, t.failures, t.errors, t.collisions, t.judged, t.injections,
                 seeds[s].wall_s);
    if (worst_seed < 0 || t.worse_than(per_seed[std::size_t(worst_seed)])) worst_seed = int(s);
  }
  auto describe_worst = [&](const char* what, const char* name, const Tally& t) {
    std::fprintf(out, "worst %s: %s failures=%d errors=%d", what, name, t.failures, t.errors);
    if (t.worst.any && t.worst.time_s >= 0.0)
      std::fprintf(out, " closest to its bound: %s %.3f s of %.3f s (%.3f s to spare)", to_string(t.worst.kind),
                   t.worst.time_s, t.worst.bound_s, t.worst.bound_s - t.worst.time_s);
    else if (t.worst.any)
      std::fprintf(out, " %s never reached its safe state", to_string(t.worst.kind));
    std::fprintf(out, "\n");
  };
  if (worst_seed >= 0) {
    const std::string name = std::to_string(seeds[std::size_t(worst_seed)].seed);
    describe_worst("seed", name.c_str(), per_seed[std::size_t(worst_seed)]);
  }
  if (worst_pair >= 0) describe_worst("pair", groups[std::size_t(worst_pair)].name.c_str(), per_group[std::size_t(worst_pair)]);
  if (worst_triple >= 0)
    describe_worst("triple", groups[std::size_t(worst_triple)].name.c_str(), per_group[std::size_t(worst_triple)]);
  // The failed flights, to fly again with `loom_sim fly --fault ...`.
  int listed = 0;
  for (const StackedFlightRecord& r : records) {
    if (r.pass()) continue;
    if (++listed > 20) continue;
    const std::string rules = stacked_rule_names(r.verdict.failed);
    std::fprintf(out, "FAIL seed %u flight %d: %s rules=%s%s%s\n", r.seed, r.index,
                 r.control() ? "control" : describe_injections(r.injections).c_str(),
                 rules.empty() ? (r.control() ? "raised" : "-") : rules.c_str(), r.flew ? "" : " error: ",
                 r.error.c_str());
  }
  if (listed > 20) std::fprintf(out, "... and %d more failed flights (injections.csv)\n", listed - 20);
  double wall_s = 0.0, flight_wall_max_s = 0.0, flight_wall_sum_s = 0.0;
  for (const StackedSeedRun& s : seeds) wall_s += s.wall_s;
  for (const StackedFlightRecord& r : records) {
    flight_wall_max_s = std::max(flight_wall_max_s, r.wall_s);
    flight_wall_sum_s += r.wall_s;
  }
  const bool all_ok = total.failures == 0 && total.errors == 0 && !records.empty();
  std::fprintf(out,
               "flights=%zu seeds=%zu safe=%d failures=%d errors=%d collisions=%d wall_s=%.1f jobs=%d "
               "mean_flight_wall_s=%.3f max_flight_wall_s=%.3f result=%s\n",
               records.size(), seeds.size(), total.safe, total.failures, total.errors, total.collisions, wall_s,
               settings.jobs, records.empty() ? 0.0 : flight_wall_sum_s / double(records.size()), flight_wall_max_s,
               all_ok ? "pass" : "FAIL");
  return all_ok;
}

bool write_stacked_campaign_csv(const std::string& path, const std::vector<StackedFlightRecord>& records,
                                std::string* error) {
  return write_file(path, [&](std::FILE* csv) {
    const std::vector<StackedGroup>& groups = stacked_groups();
    std::fprintf(csv,
                 "seed,flight,faults,injections,flew,result,rules_failed,judged,injected,worst_fault,worst_onset_s,"
                 "worst_t_s,worst_bound_s,handover_due,handover_s,handover_bound_s,handed_over,collision,recovered,"
                 "end_ok,other_faults,wall_s,error\n");
    for (const StackedFlightRecord& r : records) {
      int judged = 0;
      Worst worst;
      worst.add(r);
      double worst_onset_s = -1.0;
      for (std::size_t i = 0; i < r.verdict.faults.size(); ++i) {
        const StackedFaultVerdict& f = r.verdict.faults[i];
        if (f.judged_runs > 0) ++judged;
        if (worst.any && i < r.injections.size() && r.injections[i].kind == worst.kind) worst_onset_s = f.worst_onset_s;
      }
      const std::string rules = stacked_rule_names(r.verdict.failed);
      std::fprintf(csv, "%u,%d,%s,%s,%d,%s,%s,%d,%zu,%s,%.4f,%.4f,%.4f,%d,%.4f,%.4f,%d,%d,%d,%d,%u,%.3f,%s\n",
                   r.seed, r.index, r.control() ? "none" : groups[std::size_t(r.group)].name.c_str(),
                   r.control() ? "" : describe_injections(r.injections).c_str(), r.flew ? 1 : 0,
                   r.pass() ? "pass" : "FAIL", rules.c_str(), judged, r.injections.size(),
                   worst.any ? to_string(worst.kind) : "", worst_onset_s, worst.time_s, worst.bound_s,
                   r.verdict.handover_due, r.verdict.handover_s, r.verdict.handover_bound_s,
                   r.verdict.handed_over ? 1 : 0, r.verdict.collision ? 1 : 0, r.verdict.recovered ? 1 : 0,
                   r.verdict.end_ok ? 1 : 0, r.other_faults, r.wall_s, r.error.c_str());
    }
  }, error);
}

}  // namespace loom::host
