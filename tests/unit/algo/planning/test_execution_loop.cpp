// Seed 001, section III.3, Algorithm 2 ExecutionLoop as a step function
// (algo/planning/execution_loop.hpp): its branches on scripted scenes and a
// closed-loop head-on encounter.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>

#include "algo/planning/execution_loop.hpp"

using namespace loom;

namespace {

const VehicleModel kModel = VehicleModel::make(VehicleLimits{}, GuidanceConfig{});
const NedPoint kGoal{60, 0, -10};
const VehicleState kStart = vehicle_at(NedPoint{0, 0, -10}, NedVelocity{4, 0, 0});

PredictedObstacle obstacle(float x, float y, float z, float vx, float r = 0.5f) {
  PredictedObstacle o;
  o.position = NedPoint{x, y, z};
  o.velocity = NedVelocity{vx, 0, 0};
  o.radius_m = r;
  return o;
}

PredictedObstacle advanced(const PredictedObstacle& o, float dt_s) {
  PredictedObstacle a = o;
  a.position = predicted_position(o, dt_s);
  return a;
}

struct Scene {
  ExecutionLoop loop;
  explicit Scene(const ExecutionConfig& config = ExecutionConfig{}, const Airspace& air = Airspace{})
      : loop(kModel, ClRrtConfig{}, config, SafetyConfig{}, air) {}
  bool load(const VehicleState& s, const NedPoint* wps, int n) {
    return loop.load_mission(s, Span<const NedPoint>(wps, static_cast<std::size_t>(n)));
  }
};

}  // namespace

TEST_CASE("planning: with nothing in the way the execution loop follows the straight leg without planning") {
  static Scene scene;
  REQUIRE(scene.load(kStart, &kGoal, 1));
  const ExecutionOutput out = scene.loop.step(kStart, Span<const PredictedObstacle>());
  CHECK(out.status == ExecutionStatus::kFollowing);
  CHECK_FALSE(out.prediction.collision);
  CHECK(scene.loop.counters().plans == 0);
  CHECK(out.velocity_setpoint.vx_mps == doctest::Approx(4.0f));
  CHECK(std::fabs(out.velocity_setpoint.vy_mps) < 1e-4f);
  CHECK(out.has_reference);
}

TEST_CASE("planning: a predicted collision beyond the reactive time plans, and the next tick checks and commits") {
  static Scene scene;
  REQUIRE(scene.load(kStart, &kGoal, 1));
  const PredictedObstacle o = obstacle(45, 0, -10, -4);  // closing at 8 m/s: ~5.5 s to the safety zone
  const ExecutionOutput first = scene.loop.step(kStart, Span<const PredictedObstacle>(&o, 1));
  REQUIRE(first.prediction.collision);
  CHECK(first.prediction.time_s > scene.loop.reactive_time_s());
  CHECK(first.prediction.time_s < scene.loop.horizon_s());
  CHECK(first.status == ExecutionStatus::kPlanned);
  CHECK(scene.loop.has_pending());
  CHECK(scene.loop.counters().plans >= 1);
  CHECK(first.last_expand.path_found);
  CHECK(first.velocity_setpoint.vx_mps == doctest::Approx(4.0f));  // still the old command meanwhile
  // One tick later: the vehicle flew the command, the obstacle moved on.
  const VehicleState s1 = step_vehicle(kModel, kStart, first.velocity_setpoint);
  const PredictedObstacle o1 = advanced(o, kModel.step_s);
  const PlannedPath pending = scene.loop.pending();
  const ExecutionOutput second = scene.loop.step(s1, Span<const PredictedObstacle>(&o1, 1));
  CHECK(second.status == ExecutionStatus::kCommitted);
  CHECK(scene.loop.counters().commits == 1);
  CHECK(scene.loop.counters().check_failures == 0);
  REQUIRE(scene.loop.has_committed());
  REQUIRE(scene.loop.committed().path.references.size() == pending.references.size());
  CHECK(std::memcmp(scene.loop.committed().path.references.data(), pending.references.data(),
                    pending.references.size() * sizeof(NedPoint)) == 0);
  // The setpoint now follows the new path (away from the straight line).
  CHECK(std::fabs(second.velocity_setpoint.vy_mps) + std::fabs(second.velocity_setpoint.vz_mps) > 0.1f);
}

TEST_CASE("planning: a new path that fails its check with the updated obstacles is replanned, and bounded") {
  const PredictedObstacle o = obstacle(45, 0, -10, -4);
  for (const int retries : {3, 0}) {
    ExecutionConfig config;
    config.max_recheck_retries = retries;
    Scene scene(config);
    REQUIRE(scene.load(kStart, &kGoal, 1));
    const ExecutionOutput first = scene.loop.step(kStart, Span<const PredictedObstacle>(&o, 1));
    REQUIRE(first.status == ExecutionStatus::kPlanned);
    // A new, static obstacle appears on the pending path's first reference point.
    const NedPoint on_path = scene.loop.pending().references[0];
    const VehicleState s1 = step_vehicle(kModel, kStart, first.velocity_setpoint);
    const PredictedObstacle now[] = {advanced(o, kModel.step_s), obstacle(on_path.x_m, on_path.y_m, on_path.z_m, 0, 1.0f)};
    const ExecutionOutput second = scene.loop.step(s1, Span<const PredictedObstacle>(now, 2));
    CHECK(scene.loop.counters().check_failures == 1);
    CHECK(second.prediction.collision);
    if (retries > 0) {
      CHECK(second.status == ExecutionStatus::kReplanned);
      CHECK(scene.loop.counters().replans == 1);
      CHECK(scene.loop.counters().commits == 0);
      REQUIRE(scene.loop.has_pending());  // the new plan avoids the new obstacle too
      CHECK(distance_m(scene.loop.pending().references[0], on_path) > 1.0f);
    } else {
      CHECK(second.status == ExecutionStatus::kReactive);  // no retries left: react
      CHECK(scene.loop.counters().reactive_actions == 1);
      CHECK(scene.loop.counters().replans == 0);
    }
  }
}

TEST_CASE("planning: a collision close ahead takes the reactive action, away from the obstacle and within the height limits") {
  {
    static Scene scene;
    REQUIRE(scene.load(kStart, &kGoal, 1));
    const PredictedObstacle o = obstacle(10, 0, -10, -4);  // ~1 s away
    const ExecutionOutput out = scene.loop.step(kStart, Span<const PredictedObstacle>(&o, 1));
    REQUIRE(out.prediction.collision);
    CHECK(out.prediction.time_s <= scene.loop.reactive_time_s());
    CHECK(out.status == ExecutionStatus::kReactive);
    CHECK(out.velocity_setpoint.vz_mps == doctest::Approx(-kModel.limits.max_climb_rate_mps));  // up
    CHECK(out.velocity_setpoint.vx_mps == 0.0f);  // braking
    CHECK(scene.loop.counters().reactive_actions == 1);
    CHECK_FALSE(scene.loop.has_committed());
    // The next tick plans from the reactive climb (there is no path any more).
    const VehicleState s1 = step_vehicle(kModel, kStart, out.velocity_setpoint);
    const PredictedObstacle o1 = advanced(o, kModel.step_s);
    const ExecutionOutput next = scene.loop.step(s1, Span<const PredictedObstacle>(&o1, 1));
    CHECK((next.status == ExecutionStatus::kReactive || next.status == ExecutionStatus::kPlanned ||
           next.status == ExecutionStatus::kNoPath));
    CHECK(scene.loop.counters().plans + scene.loop.counters().reactive_actions >= 2);
  }
  {
    static Scene scene;
    REQUIRE(scene.load(kStart, &kGoal, 1));
    const PredictedObstacle above = obstacle(10, 0, -10.6f, -4);  // 0.6 m above our level
    const ExecutionOutput out = scene.loop.step(kStart, Span<const PredictedObstacle>(&above, 1));
    CHECK(out.status == ExecutionStatus::kReactive);
    CHECK(out.velocity_setpoint.vz_mps == doctest::Approx(kModel.limits.max_descent_rate_mps));  // down
  }
  {
    Airspace low_ceiling;
    low_ceiling.max_altitude_m = 11.0f;  // 0.7 m of room above (radius 0.3) < 1.5 m
    Scene local(ExecutionConfig{}, low_ceiling);
    Scene* s = &local;
    REQUIRE(s->load(kStart, &kGoal, 1));
    const PredictedObstacle o = obstacle(10, 0, -10, -4);
    const ExecutionOutput out = s->loop.step(kStart, Span<const PredictedObstacle>(&o, 1));
    CHECK(out.status == ExecutionStatus::kReactive);
    CHECK(out.velocity_setpoint.vz_mps > 0.0f);  // descends: no room to climb
  }
}

TEST_CASE("planning: a reactive climb that reaches its height limit levels off and plans, never reverses") {
  Airspace ceiling;
  ceiling.max_altitude_m = 12.0f;  // 1.7 m of room above (radius 0.3): just over the minimum room
  Scene local(ExecutionConfig{}, ceiling);
  REQUIRE(local.load(kStart, &kGoal, 1));
  const PredictedObstacle o = obstacle(10, 0, -10, -4);
  ExecutionOutput out = local.loop.step(kStart, Span<const PredictedObstacle>(&o, 1));
  REQUIRE(out.status == ExecutionStatus::kReactive);
  REQUIRE(out.velocity_setpoint.vz_mps < 0.0f);  // climbs
  // GIVEN the obstacle gone (the frontal detector stops flagging once the
  // vehicle brakes) WHEN the loop steps on THEN the climb is never reversed
  // by its own ceiling, and the loop leaves the reaction: for a plan, or,
  // with nothing ahead, for the mission's segment again.
  VehicleState s = kStart;
  bool planned = false;
  for (int tick = 0; tick < 60; ++tick) {
    s = step_vehicle(kModel, s, out.velocity_setpoint);
    out = local.loop.step(s, Span<const PredictedObstacle>());
    // While the reaction holds, never a descent (a committed path may then
    // take the vehicle back down to the goal's altitude).
    if (out.command == ExecutionCommand::kReactiveHold) CHECK(out.velocity_setpoint.vz_mps <= 0.0f);
    CHECK(-s.position.z_m <= ceiling.max_altitude_m);
    if (out.status == ExecutionStatus::kPlanned || out.status == ExecutionStatus::kCommitted) planned = true;
  }
  CHECK((planned || local.loop.counters().mission_resumes >= 1));
  CHECK(local.loop.counters().reactive_actions == 1);
  CHECK(local.loop.has_committed());
}

TEST_CASE("planning: hovering inside a still obstacle's zone, the loop plans a way out instead of reacting again and again") {
  static Scene scene;
  const VehicleState hover = vehicle_at(NedPoint{0, 0, -10}, NedVelocity{0, 0, 0});
  REQUIRE(scene.load(hover, &kGoal, 1));
  // A frontal detection's sphere: 2.4 m of zone, the vehicle 2 m from its centre.
  PredictedObstacle ahead = obstacle(2.0f, 0, -10, 0, 0.8f);
  ahead.position_std_m = 0.4f;
  VehicleState s = hover;
  ExecutionOutput out;
  bool committed = false;
  for (int tick = 0; tick < 20 && !committed; ++tick) {
    out = scene.loop.step(s, Span<const PredictedObstacle>(&ahead, 1));
    committed = out.status == ExecutionStatus::kCommitted;
    s = step_vehicle(kModel, s, out.velocity_setpoint);
  }
  CHECK(committed);
  // At most the one brake of the first step (the straight leg heads into it).
  CHECK(scene.loop.counters().reactive_actions <= 1);
  CHECK(scene.loop.counters().zone_reliefs >= 1);
  // The committed path never comes closer than the vehicle was.
  for (int tick = 0; tick < 30; ++tick) {
    s = step_vehicle(kModel, s, out.velocity_setpoint);
    out = scene.loop.step(s, Span<const PredictedObstacle>(&ahead, 1));
    CHECK(distance_m(s.position, ahead.position) > 2.0f - 0.3f);
  }
}

TEST_CASE("planning: waypoints advance when reached and the loop is done after the last") {
  static Scene scene;
  const NedPoint wps[] = {NedPoint{20, 0, -10}, kGoal};
  REQUIRE(scene.load(kStart, wps, 2));
  CHECK(scene.loop.waypoint_index() == 0);
  const VehicleState at_first = vehicle_at(NedPoint{19.5f, 0.2f, -10}, NedVelocity{4, 0, 0});
  const ExecutionOutput a = scene.loop.step(at_first, Span<const PredictedObstacle>());
  CHECK(a.waypoint_index == 1);
  CHECK(scene.loop.counters().waypoints_reached == 1);
  CHECK(a.status == ExecutionStatus::kFollowing);
  CHECK(a.reference_point.x_m == kGoal.x_m);  // the new leg: straight to the next waypoint
  const VehicleState at_last = vehicle_at(NedPoint{59.6f, 0, -10}, NedVelocity{4, 0, 0});
  const ExecutionOutput b = scene.loop.step(at_last, Span<const PredictedObstacle>());
  CHECK(b.status == ExecutionStatus::kDone);
  CHECK(scene.loop.counters().waypoints_reached == 2);
  CHECK(b.velocity_setpoint.vx_mps == 0.0f);  // hover
  CHECK(scene.loop.step(at_last, Span<const PredictedObstacle>()).status == ExecutionStatus::kDone);
  // Not loaded: idle.
  Scene idle;
  CHECK(idle.loop.step(kStart, Span<const PredictedObstacle>()).status == ExecutionStatus::kIdle);
  CHECK_FALSE(idle.load(kStart, wps, 0));
}

TEST_CASE("planning: more obstacles than the planner considers are counted as dropped") {
  Scene scene;
  REQUIRE(scene.load(kStart, &kGoal, 1));
  PredictedObstacle many[20];
  for (int i = 0; i < 20; ++i) many[i] = obstacle(0, 100.0f + static_cast<float>(i), -10, 0);
  scene.loop.step(kStart, Span<const PredictedObstacle>(many, 20));
  CHECK(scene.loop.counters().obstacles_dropped == 20 - cap::kMaxPlanningObstacles);
}

namespace {

struct FlightLog {
  bool done = false;
  float min_separation_m = 1e9f;
  float time_s = 0.0f;
  ExecutionCounters counters;
  float setpoint_sum = 0.0f;
  int ticks = 0;
  NedPoint final_position;
};

// The closed loop: the same model as "truth", one step() per 0.1 s tick,
// the intruder on its straight line, given to the loop at the tick's time.
FlightLog fly_head_on(std::uint32_t seed, float setpoint_checksum[], int checksum_len) {
  ExecutionConfig config;
  config.seed = seed;
  Scene local(config);
  Scene* scene = &local;
  REQUIRE(scene->load(kStart, &kGoal, 1));
  const PredictedObstacle intruder = obstacle(60, 0, -10, -4);
  VehicleState truth = kStart;
  FlightLog log;
  for (int k = 0; k < 600; ++k) {
    const float t = static_cast<float>(k) * kModel.step_s;
    const PredictedObstacle now = advanced(intruder, t);
    const ExecutionOutput out = scene->loop.step(truth, Span<const PredictedObstacle>(&now, 1));
    if (k < checksum_len) setpoint_checksum[k] = out.velocity_setpoint.vy_mps + 3.0f * out.velocity_setpoint.vz_mps;
    log.min_separation_m = std::min(log.min_separation_m, distance_m(truth.position, now.position));
    if (out.status == ExecutionStatus::kDone) {
      log.done = true;
      log.time_s = t;
      break;
    }
    truth = step_vehicle(kModel, truth, out.velocity_setpoint);
    ++log.ticks;
  }
  log.counters = scene->loop.counters();
  log.final_position = truth.position;
  return log;
}

}  // namespace

TEST_CASE("planning: in closed loop a head-on intruder is avoided and the mission goal reached") {
  float sums[100] = {};
  const FlightLog log = fly_head_on(1, sums, 100);
  CHECK(log.done);
  CHECK(distance_m(log.final_position, kGoal) <= ExecutionConfig{}.waypoint_tolerance_m);
  const SafetyConfig safety;
  // Never inside the safety zone (vehicle + margin + intruder), let alone touching.
  CHECK(log.min_separation_m > safety.vehicle_radius_m + safety.margin_m + 0.5f);
  CHECK(log.counters.plans >= 1);
  CHECK(log.counters.commits >= 1);
  CHECK(log.counters.reactive_actions == 0);  // seen early enough to plan
  CHECK(log.time_s < 40.0f);
  MESSAGE("head-on: done in " << log.time_s << " s, min separation " << log.min_separation_m << " m, plans "
                              << log.counters.plans << ", commits " << log.counters.commits);
}

TEST_CASE("planning: the execution loop is deterministic for a seed") {
  float a[200] = {}, b[200] = {};
  const FlightLog la = fly_head_on(9, a, 200);
  const FlightLog lb = fly_head_on(9, b, 200);
  CHECK(la.ticks == lb.ticks);
  CHECK(std::memcmp(a, b, sizeof a) == 0);
  CHECK(std::memcmp(&la.final_position, &lb.final_position, sizeof la.final_position) == 0);
  CHECK(la.counters.plans == lb.counters.plans);
}

TEST_CASE("planning: a zone entry that is unlikely is not acted on; a likely one is") {
  // A still obstacle 20 m ahead, 4 m to the side, known to 2 m: its
  // 2-sigma zone (0.3 + 0.5 + 0.5 + 4 = 5.3 m) reaches the straight leg,
  // but the chance that it is really within 1.3 m of the leg is small.
  PredictedObstacle o = obstacle(20, 4, -10, 0);
  o.position_std_m = 2.0f;
  static Scene scene;
  REQUIRE(scene.load(kStart, &kGoal, 1));
  const ExecutionOutput out = scene.loop.step(kStart, Span<const PredictedObstacle>(&o, 1));
  CHECK(out.prediction.violation == Violation::kObstacle);  // the zone is entered...
  CHECK_FALSE(out.prediction.collision);                   // ...but not acted on
  CHECK(out.risk.probability < ExecutionConfig{}.act_probability);
  CHECK(out.status == ExecutionStatus::kFollowing);
  CHECK(scene.loop.counters().unlikely_entries == 1);
  CHECK(scene.loop.counters().plans == 0);
  // With every entry acted on (act_probability 0) the same scene plans.
  ExecutionConfig every;
  every.act_probability = 0.0f;
  static Scene zone_only(every);
  REQUIRE(zone_only.load(kStart, &kGoal, 1));
  const ExecutionOutput planned = zone_only.loop.step(kStart, Span<const PredictedObstacle>(&o, 1));
  CHECK(planned.prediction.collision);
  CHECK(planned.status != ExecutionStatus::kFollowing);
  // On the leg itself, the same spread: likely, acted on.
  PredictedObstacle ahead = obstacle(20, 0.5f, -10, 0);
  ahead.position_std_m = 2.0f;
  static Scene likely;
  REQUIRE(likely.load(kStart, &kGoal, 1));
  const ExecutionOutput acted = likely.loop.step(kStart, Span<const PredictedObstacle>(&ahead, 1));
  CHECK(acted.risk.probability >= ExecutionConfig{}.act_probability);
  CHECK(acted.prediction.collision);
  CHECK(acted.status != ExecutionStatus::kFollowing);
}
