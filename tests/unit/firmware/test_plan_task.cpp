// The plan task in the firmware app (firmware/detection_app.hpp,
// docs/planning.md section 9) on a scripted scene: blank frames, a fixed
// vehicle state and a head-on intruder from an outside obstacle source.
#include <doctest/doctest.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <vector>

#include "firmware/detection_app.hpp"
#include "hal/sim/recording_autopilot.hpp"
#include "tests/support/memory_camera.hpp"

namespace {

constexpr int kW = 160, kH = 120;
constexpr double kRate_hz = 30.0;

// One intruder flying head-on at the vehicle, on the mission's line.
class HeadOnSource final : public loom::PlanningObstacleSource {
 public:
  std::size_t fill(double t_s, const loom::VehicleState&, loom::PredictedObstacle* out,
                   std::size_t capacity) override {
    if (capacity == 0) return 0;
    ++calls;
    loom::PredictedObstacle o;
    o.position = loom::NedPoint{static_cast<float>(20.0 - 2.0 * t_s), 0.0f, -6.0f};
    o.velocity = loom::NedVelocity{-2.0f, 0.0f, 0.0f};
    o.radius_m = 0.4f;
    out[0] = o;
    return 1;
  }
  int calls = 0;
};

struct Rig {
  loom::test::MemoryCamera camera{kW, kH, kRate_hz};
  loom::hal::sim::RecordingAutopilot autopilot;
  loom::hal::SteppedClock clock;
  std::unique_ptr<loom::fw::DetectionApp> app = std::make_unique<loom::fw::DetectionApp>(clock, clock);
  HeadOnSource source;

  explicit Rig(loom::DecisionPolicy policy) {
    for (int i = 0; i < 4; ++i) camera.add_frame(std::vector<std::uint8_t>(std::size_t(kW) * kH, std::uint8_t(90 + 10 * i)));
    loom::VehicleState s;
    s.valid = true;
    s.position.z_m = -6.0f;
    s.velocity.vx_mps = 2.5f;
    autopilot.set_state(s);
    loom::fw::AppConfig config;
    config.width_px = kW;
    config.height_px = kH;
    config.camera_rate_hz = kRate_hz;
    config.motion_enabled = false;
    config.navigation_enabled = true;
    config.decision_policy = policy;
    config.navigator.max_altitude_m = 15.0f;
    config.planning.rrt.cruise_speed_mps = 2.5f;
    config.tick_budget_us = 3600LL * 1000000LL;
    REQUIRE(app->init(config, &camera, &autopilot, nullptr));
    app->set_obstacle_source(&source);
    const loom::NedPoint start{0.0f, 0.0f, -6.0f};
    const loom::NedPoint goal{40.0f, 0.0f, -6.0f};
    REQUIRE(app->load_path(start, &goal, 1));
  }
  void ticks(int n) {
    for (int i = 0; i < n; ++i) {
      app->tick();
      clock.advance_us(static_cast<std::int64_t>(1e6 / kRate_hz));
    }
  }
};

const loom::fw::MemoryRegion* region(const loom::fw::MemoryPools& pools, const char* name) {
  for (const loom::fw::MemoryRegion& r : pools.regions())
    if (std::strcmp(r.name, name) == 0) return &r;
  return nullptr;
}

}  // namespace

TEST_CASE("plan task: the execution loop is carved at init, runs every third frame and its path is flown") {
  Rig rig(loom::DecisionPolicy::kFull);
  loom::fw::DetectionApp& app = *rig.app;
  REQUIRE(app.planning_active());
  CHECK(app.pools().sealed());
  const loom::fw::MemoryRegion* planner = region(app.pools(), "planner");
  REQUIRE(planner != nullptr);
  CHECK(planner->size_bytes == sizeof(loom::ExecutionLoop));
  // The planner object lives inside that region.
  const auto* base = static_cast<const void*>(app.planner());
  CHECK(base != nullptr);

  rig.ticks(9);
  CHECK(app.counters().plan_runs == 3);  // 10 Hz at 30 Hz
  CHECK(rig.source.calls == 3);
  CHECK(app.plan_obstacles().size() == 1);
  // Head-on at 20 m, closing at 4.5 m/s: a collision beyond the reactive
  // time, so TreeExpand plans, the next run checks and commits (Algorithm 2
  // lines 6-15), and the decision flies that path.
  const loom::ExecutionCounters& c = app.planner()->counters();
  CHECK(c.plans >= 1);
  CHECK(c.commits >= 1);
  CHECK(app.plan_output().command == loom::ExecutionCommand::kPlannedPath);
  CHECK(app.last_decision().source == loom::DecisionSource::kReplannedPath);
  CHECK(app.counters().decisions[static_cast<int>(loom::DecisionSource::kReplannedPath)] >= 1);
  CHECK(app.pools().refused_total() == 0);
}

TEST_CASE("plan task: TreeExpand's budget is the board's plan row's budget in edge simulations") {
  using loom::fw::BoardId;
  using loom::fw::board_profile;
  loom::fw::PlanningConfig p;
  p.tree_budget_fraction = 0.8f;
  p.execution.max_plan_attempts_per_step = 2;
  // The board's own edge cost: workstation 10000 us * 0.8 / (2 * 40 us) =
  // 100 edges; Pi 4 6000 us * 0.8 / (2 * 20 us) = 120.
  CHECK(loom::fw::DetectionApp::plan_edge_budget(p, board_profile(BoardId::kWorkstation)) == 100);
  CHECK(loom::fw::DetectionApp::plan_edge_budget(p, board_profile(BoardId::kPi4)) == 120);
  // A configured cost overrides the board's.
  p.edge_cost_us = 80.0f;
  CHECK(loom::fw::DetectionApp::plan_edge_budget(p, board_profile(BoardId::kWorkstation)) == 50);

  // The host's cost of one edge on the encounter-like problem (printed for
  // docs/timing-budget.md; not asserted, the host is shared).
  const loom::VehicleModel model = loom::VehicleModel::make(loom::VehicleLimits{}, loom::GuidanceConfig{});
  loom::ExecutionConfig config;
  config.edge_budget_per_plan = 400;
  loom::ExecutionLoop loop(model, loom::ClRrtConfig{}, config, loom::SafetyConfig{}, loom::Airspace{});
  const loom::VehicleState start = loom::vehicle_at(loom::NedPoint{0, 0, -10}, loom::NedVelocity{4, 0, 0});
  const loom::NedPoint goal{60, 0, -10};
  REQUIRE(loop.load_mission(start, loom::Span<const loom::NedPoint>(&goal, 1)));
  loom::PredictedObstacle o;
  o.position = loom::NedPoint{30, 0, -10};
  o.velocity = loom::NedVelocity{-4, 0, 0};
  const auto t0 = std::chrono::steady_clock::now();
  const loom::ExecutionOutput out = loop.step(start, loom::Span<const loom::PredictedObstacle>(&o, 1));
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(out.last_expand.total_edge_simulations > 0);
  MESSAGE("one plan: " << out.last_expand.total_edge_simulations << " edge simulations in " << us << " us, "
                       << us / out.last_expand.total_edge_simulations << " us per edge on this host");
}

TEST_CASE("plan task: without a planning policy nothing is carved and decide flies the navigator as before") {
  Rig rig(loom::DecisionPolicy::kFreeZoneOnly);
  loom::fw::DetectionApp& app = *rig.app;
  CHECK_FALSE(app.planning_active());
  CHECK(region(app.pools(), "planner") == nullptr);
  rig.ticks(9);
  CHECK(app.counters().plan_runs == 0);
  CHECK(rig.source.calls == 0);
  CHECK(app.last_decision().source != loom::DecisionSource::kReplannedPath);
  CHECK(app.last_decision().source != loom::DecisionSource::kReactive);
}

TEST_CASE("plan task: reactive only never plans, it climbs when the intruder comes close") {
  Rig rig(loom::DecisionPolicy::kReactiveOnly);
  loom::fw::DetectionApp& app = *rig.app;
  REQUIRE(app.planning_active());
  rig.ticks(30);
  CHECK(app.planner()->counters().plans == 0);
  CHECK(app.planner()->counters().reactive_actions >= 1);
  CHECK(app.counters().decisions[static_cast<int>(loom::DecisionSource::kReactive)] >= 1);
}
