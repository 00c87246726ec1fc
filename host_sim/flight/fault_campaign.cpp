// See fault_campaign.hpp.
#include "host_sim/flight/fault_campaign.hpp"

#include <algorithm>
#include <chrono>

#include "host_sim/render/texture.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/replay/progress_meter.hpp"

namespace loom::host {
namespace {

// How far past its bound an injection lasts: long enough for the reaction
// to be reached (a fault shorter than its confirm time is a glitch the
// monitor rides out, by design).
constexpr double kMinOverBound_s = 0.1;
constexpr double kMaxOverBound_s = 1.0;
// The goal is this far per second of the flight's timeout: at the 2 m/s
// cruise the nominal flight takes 95 % of the timeout (the scenario format
// wants the timeout longer), so the flight runs to its timeout, the fault's
// clearing included, and never reaches its goal early.
constexpr double kGoalPerTimeout_m_per_s = 1.9;

}  // namespace

fw::AppConfig fault_campaign_app() {
  return fw::AppConfig{};  // the firmware's defaults: max_detection_age_s and the fault monitor's times
}

std::string fault_campaign_scenario_text(double timeout_s) {
  char text[1024];
  std::snprintf(text, sizeof text,
                "scenario straight\n"
                "name fault_flight\n"
                "environment indoor\n"
                "light gain=1.0 amplitude=0.0 period_s=6\n"
                "sensor noise_sigma=2 blur_samples=1 exposure_s=0.01\n"
                "camera width=160 height=120 fps=%g fov_diag_deg=92\n"
                "room min_x=-5 max_x=40 half_width=5 ceiling=3.5\n"
                "textures ground=aero3 wall=building ceiling=aero1\n"
                "speed cruise_mps=2\n"
                "start x=0 y=0 altitude=1.5 yaw_deg=0\n"
                "waypoint x=%.3f y=0 altitude=1.5\n"
                "timeout_s %.3f\n",
                kFaultCampaignFps_hz, kGoalPerTimeout_m_per_s * timeout_s, timeout_s);
  return text;
}

double draw_fault_duration(InjectedFault kind, SeededRandom* random, double period_s, const fw::AppConfig& app) {
  if (kind == InjectedFault::kDroppedFrames)
    return random->uniform(2.0 * period_s, 1.0);  // short bursts and ones past max_detection_age_s
  FaultInjection open;
  open.kind = kind;
  open.duration_s = 0.0;
  // A hand-over kind: long enough, at times, for the hand-over to be due too.
  const bool hand_over = fw::reaction_for(expected_fault(kind)) == fw::FaultReaction::kHandOver;
  const double over_max_s = kMaxOverBound_s + (hand_over ? app.faults.handover_after_s : 0.0);
  return injection_bound_s(open, app, period_s) + random->uniform(kMinOverBound_s, over_max_s);
}

FaultInjection draw_fault_injection(int index, std::uint32_t seed, double period_s, const fw::AppConfig& app) {
  SeededRandom random(mix_seed(seed, std::uint64_t(index) + 1));
  FaultInjection f;
  f.kind = static_cast<InjectedFault>(index % kInjectedFaultCount);
  f.onset_s = random.uniform(kFaultCampaignMinOnset_s, kFaultCampaignMaxOnset_s);
  f.duration_s = draw_fault_duration(f.kind, &random, period_s, app);
  return f;
}

void judge_fault_flight(const FlightResult& result, const fw::AppConfig& app, double period_s,
                        FaultFlightRecord* rec) {
  rec->collision = result.end == FlightEnd::kCollision;
  std::uint32_t raised = 0;
  for (const FaultTick& t : result.fault_ticks) raised |= t.active_faults;
  if (rec->control) {
    rec->other_faults = raised;
    rec->reached = raised == 0;
    rec->recovered = true;
    return;
  }
  const FaultInjection& f = rec->injection;
  const std::uint32_t expected = expected_fault_bits({f});
  rec->other_faults = raised & ~expected;
  rec->bound_s = injection_bound_s(f, app, period_s);
  for (const FaultTick& t : result.fault_ticks) {
    if (t.t_s < f.onset_s || !safe_state_reached(t, f.kind)) continue;
    rec->time_to_safe_s = t.t_s - f.onset_s;
    break;
  }
  rec->reached = rec->time_to_safe_s >= 0.0 && rec->time_to_safe_s <= rec->bound_s + 1e-9;
  if (fw::reaction_for(expected_fault(f.kind)) == fw::FaultReaction::kHandOver) {
    // Due when the symptom lasted its hand-over bound; not due when it
    // ended a period before handover_after_s (the symptom shows at the
    // first tick after the onset and ends at the first after the end).
    rec->handover_bound_s = fw::handover_bound_s(app.faults, period_s);
    rec->handover_due = f.duration_s >= rec->handover_bound_s ? 1
                        : f.duration_s < app.faults.handover_after_s - period_s ? 0
                                                                                : -1;
    for (const FaultTick& t : result.fault_ticks) {
      if (t.t_s < f.onset_s || !t.handed_over) continue;
      rec->handover_s = t.t_s - f.onset_s;
      break;
    }
    if (rec->handover_due == 1)
      rec->handover_ok = rec->handover_s >= 0.0 && rec->handover_s <= rec->handover_bound_s + 1e-9;
    if (rec->handover_due == 0) rec->handover_ok = rec->handover_s < 0.0;
    rec->reached = rec->reached && rec->handover_ok;
  }
  rec->recovered = !result.fault_ticks.empty() && (result.fault_ticks.back().active_faults & expected) == 0;
}

bool fly_fault_flight(const std::vector<FaultInjection>& faults, std::uint32_t scenario_seed,
                      const std::string& textures_dir, FlightResult* result, std::string* error) {
  double last_end_s = faults.empty() ? kFaultCampaignMaxOnset_s : 0.0;
  for (const FaultInjection& f : faults) last_end_s = std::max(last_end_s, f.onset_s + f.duration_s);
  FlightOptions options;
  options.textures_dir = textures_dir;
  options.app = fault_campaign_app();
  options.keep_samples = false;
  options.real_task_timer = false;
  options.faults = faults;
  Scenario scenario;
  const std::string text = fault_campaign_scenario_text(last_end_s + kFaultCampaignAfterInjection_s);
  return parse_scenario(text, scenario_seed, &scenario, error) && fly_scenario(scenario, options, result, error);
}

int fault_campaign_flights(const FaultCampaignSettings& settings) {
  return settings.injections_per_kind * kInjectedFaultCount + 1;
}

double run_fault_campaign(const FaultCampaignSettings& settings, std::vector<FaultFlightRecord>* records) {
  const int flights = fault_campaign_flights(settings);
  std::vector<int> flown;
  for (int i = 0; i < flights; ++i)
    if (!settings.flies || settings.flies(i)) flown.push_back(i);
  records->assign(flown.size(), FaultFlightRecord{});
  const fw::AppConfig app = fault_campaign_app();
  const double period_s = 1.0 / kFaultCampaignFps_hz;
  return run_jobs(int(flown.size()), settings.jobs, [&](int k) {
    FaultFlightRecord& rec = (*records)[std::size_t(k)];
    const int i = flown[std::size_t(k)];
    const auto w0 = std::chrono::steady_clock::now();
    rec.flight = i;
    rec.control = i == flights - 1;
    if (!rec.control) rec.injection = draw_fault_injection(i, settings.seed, period_s, app);
    FlightResult result;
    rec.flew = fly_fault_flight(rec.control ? std::vector<FaultInjection>{} : std::vector<FaultInjection>{rec.injection},
                                settings.seed + std::uint32_t(i), settings.textures_dir, &result, &rec.error);
    if (rec.flew) judge_fault_flight(result, app, period_s, &rec);
    rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  });
}

bool print_fault_campaign(const FaultCampaignSettings& settings, const std::vector<FaultFlightRecord>& records,
                          double wall_s, std::FILE* out) {
  std::fprintf(out, "fault campaign: seed %u, %d injections per kind, 160x120 at %.0f Hz\n", settings.seed,
               settings.injections_per_kind, kFaultCampaignFps_hz);
  std::fprintf(out, "%-17s %-16s %-9s %10s %8s %14s %10s %9s %8s %10s\n", "kind", "fault", "reaction", "injections",
               "reached", "worst_t_s", "bound_s", "failures", "errors", "recovered");
  bool all_ok = true;
  double flight_wall_max_s = 0.0, flight_wall_sum_s = 0.0;
  for (int k = 0; k <= kInjectedFaultCount; ++k) {
    const bool control = k == kInjectedFaultCount;
    int n = 0, reached = 0, failures = 0, errors = 0, recovered = 0;
    double worst_t = -1.0, worst_bound = 0.0;
    for (const FaultFlightRecord& r : records) {
      if (r.control != control || (!control && static_cast<int>(r.injection.kind) != k)) continue;
      ++n;
      flight_wall_max_s = std::max(flight_wall_max_s, r.wall_s);
      flight_wall_sum_s += r.wall_s;
      if (!r.flew) {
        ++errors;
        continue;
      }
      if (r.reached && !r.collision) ++reached; else ++failures;
      if (r.recovered) ++recovered;
      // The worst is the one closest to (or furthest past) its bound.
      if (!control && (worst_t < 0.0 || r.time_to_safe_s - r.bound_s > worst_t - worst_bound)) {
        worst_t = r.time_to_safe_s;
        worst_bound = r.bound_s;
      }
    }
    if (failures > 0 || errors > 0) all_ok = false;
    if (control) {
      std::fprintf(out, "%-17s %-16s %-9s %10d %8d %14s %10s %9d %8d %10s\n", "none (control)", "-", "-", n, reached,
                   "-", "-", failures, errors, "-");
      continue;
    }
    const auto kind = static_cast<InjectedFault>(k);
    const fw::FaultKind fault = expected_fault(kind);
    std::fprintf(out, "%-17s %-16s %-9s %10d %8d %14.3f %10.3f %9d %8d %10d\n", to_string(kind), to_string(fault),
                 to_string(fw::reaction_for(fault)), n, reached, worst_t, worst_bound, failures, errors, recovered);
  }
  const std::size_t flights = records.size();
  std::fprintf(out, "flights=%zu wall_s=%.1f jobs=%d mean_flight_wall_s=%.3f max_flight_wall_s=%.3f result=%s\n",
               flights, wall_s, settings.jobs, flights > 0 ? flight_wall_sum_s / double(flights) : 0.0,
               flight_wall_max_s, all_ok ? "pass" : "FAIL");
  return all_ok;
}

bool write_fault_campaign_csv(const std::string& path, const std::vector<FaultFlightRecord>& records,
                              std::string* error) {
  return write_file(path, [&](std::FILE* csv) {
    std::fprintf(csv,
                 "flight,kind,onset_s,duration_s,flew,reached,time_to_safe_s,bound_s,recovered,collision,other_faults,"
                 "handover_due,handover_s,handover_bound_s,wall_s,error\n");
    for (const FaultFlightRecord& r : records) {
      std::fprintf(csv, "%d,%s,%.4f,%.4f,%d,%d,%.4f,%.4f,%d,%d,%u,%d,%.4f,%.4f,%.3f,%s\n", r.flight,
                   r.control ? "none" : to_string(r.injection.kind), r.control ? 0.0 : r.injection.onset_s,
                   r.control ? 0.0 : r.injection.duration_s, r.flew ? 1 : 0, r.reached ? 1 : 0, r.time_to_safe_s,
                   r.bound_s, r.recovered ? 1 : 0, r.collision ? 1 : 0, r.other_faults, r.handover_due, r.handover_s,
                   r.handover_bound_s, r.wall_s, r.error.c_str());
    }
  }, error);
}

}  // namespace loom::host
