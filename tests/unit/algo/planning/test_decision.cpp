// The decision (algo/planning/decision.hpp, docs/architecture.md
// "Decision"): the hover first; the soonest threat among the avoidance
// branches, with the rank for equal or absent threat times; a policy's
// switched-off branches fall through to the next.
#include <doctest/doctest.h>

#include <initializer_list>

#include "algo/planning/decision.hpp"
#include "algo/planning/execution_loop.hpp"

using namespace loom;

namespace {

NavigatorOutput navigator(NavPhase phase, float vx) {
  NavigatorOutput n;
  n.phase = phase;
  n.velocity.velocity = NedVelocity{vx, 0.0f, 0.0f};
  return n;
}

ExecutionOutput planner(ExecutionCommand command, float vx, float vz) {
  ExecutionOutput o;
  o.command = command;
  o.velocity_setpoint = NedVelocity{vx, 0.0f, vz};
  return o;
}

}  // namespace

TEST_CASE("planning:decision the hover condition wins over every other branch") {
  const NavigatorOutput nav = navigator(NavPhase::kAvoiding, 2.0f);
  const ExecutionOutput react = planner(ExecutionCommand::kReactiveHold, 0.0f, -0.7f);
  DecisionInput in;
  in.hover_condition = true;
  in.planner = &react;
  in.navigator = &nav;
  const Decision d = decide(in, branches_for(DecisionPolicy::kFull));
  CHECK(d.source == DecisionSource::kHover);
  CHECK(d.velocity.vx_mps == 0.0f);  // the navigator is not in a hover phase: zero velocity
  CHECK(d.velocity.vz_mps == 0.0f);
  // The navigator's own hover (Algorithm 3 line 31 with the latched sidestep) is flown.
  NavigatorOutput hover_nav = navigator(NavPhase::kAvoidHover, 0.0f);
  hover_nav.velocity.velocity.vy_mps = 0.4f;
  in.navigator = &hover_nav;
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).velocity.vy_mps == doctest::Approx(0.4f));
  // Stale perception is the same branch.
  in.hover_condition = false;
  in.perception_stale = true;
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kHover);
}

TEST_CASE("planning:decision reactive beats the replanned path, the free zone and the mission") {
  const NavigatorOutput nav = navigator(NavPhase::kAvoiding, 2.0f);
  const ExecutionOutput react = planner(ExecutionCommand::kReactiveHold, 0.0f, -0.7f);
  DecisionInput in;
  in.planner = &react;
  in.navigator = &nav;
  const Decision d = decide(in, branches_for(DecisionPolicy::kFull));
  CHECK(d.source == DecisionSource::kReactive);
  CHECK(d.velocity.vz_mps == doctest::Approx(-0.7f));
  CHECK(d.velocity.vx_mps == 0.0f);
}

TEST_CASE("planning:decision the replanned path beats the free-zone maneuver and the mission") {
  const NavigatorOutput nav = navigator(NavPhase::kAvoiding, 2.0f);
  const ExecutionOutput path = planner(ExecutionCommand::kPlannedPath, 3.0f, 0.0f);
  DecisionInput in;
  in.planner = &path;
  in.navigator = &nav;
  const Decision d = decide(in, branches_for(DecisionPolicy::kFull));
  CHECK(d.source == DecisionSource::kReplannedPath);
  CHECK(d.velocity.vx_mps == doctest::Approx(3.0f));
}

TEST_CASE("planning:decision the free-zone maneuver beats the mission; the mission is last") {
  const ExecutionOutput segment = planner(ExecutionCommand::kMissionSegment, 3.0f, 0.0f);
  DecisionInput in;
  in.planner = &segment;  // the planner on the mission's own segment does not take over
  for (NavPhase phase : {NavPhase::kAvoiding, NavPhase::kAvoidHover, NavPhase::kNoFreeZone, NavPhase::kBackward}) {
    const NavigatorOutput nav = navigator(phase, 1.5f);
    in.navigator = &nav;
    const Decision d = decide(in, branches_for(DecisionPolicy::kFull));
    CHECK(d.source == DecisionSource::kFreeZone);
    CHECK(d.velocity.vx_mps == doctest::Approx(1.5f));
  }
  const NavigatorOutput follow = navigator(NavPhase::kFollowPath, 2.0f);
  in.navigator = &follow;
  const Decision d = decide(in, branches_for(DecisionPolicy::kFull));
  CHECK(d.source == DecisionSource::kMission);
  CHECK(d.velocity.vx_mps == doctest::Approx(2.0f));
  in.planner = nullptr;  // no planner at all: the same
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kMission);
}

TEST_CASE("planning:decision a policy's switched-off branches fall through to the mission") {
  const NavigatorOutput nav = navigator(NavPhase::kAvoiding, 2.0f);
  const ExecutionOutput react = planner(ExecutionCommand::kReactiveHold, 0.0f, -0.7f);
  const ExecutionOutput path = planner(ExecutionCommand::kPlannedPath, 3.0f, 0.0f);
  DecisionInput in;
  in.hover_condition = true;
  in.planner = &react;
  in.navigator = &nav;
  CHECK(decide(in, branches_for(DecisionPolicy::kStraight)).source == DecisionSource::kMission);
  // Reactive only: no hover, the reactive action, no free zone.
  CHECK(decide(in, branches_for(DecisionPolicy::kReactiveOnly)).source == DecisionSource::kReactive);
  in.planner = &path;
  CHECK(decide(in, branches_for(DecisionPolicy::kReactiveOnly)).source == DecisionSource::kMission);
  // Free zone only (seed 000's navigator alone): hover, then the maneuver, never the planner.
  CHECK(decide(in, branches_for(DecisionPolicy::kFreeZoneOnly)).source == DecisionSource::kHover);
  in.hover_condition = false;
  CHECK(decide(in, branches_for(DecisionPolicy::kFreeZoneOnly)).source == DecisionSource::kFreeZone);
}

TEST_CASE("planning:decision the execution loop reports what its setpoint flies") {
  const VehicleModel model = VehicleModel::make(VehicleLimits{}, GuidanceConfig{});
  ExecutionLoop loop(model, ClRrtConfig{}, ExecutionConfig{}, SafetyConfig{}, Airspace{});
  const VehicleState start = vehicle_at(NedPoint{0, 0, -10}, NedVelocity{4, 0, 0});
  const NedPoint goal{60, 0, -10};
  REQUIRE(loop.load_mission(start, Span<const NedPoint>(&goal, 1)));
  CHECK(loop.step(start, Span<const PredictedObstacle>()).command == ExecutionCommand::kMissionSegment);
  // Close ahead, head-on: the reactive hold.
  PredictedObstacle o;
  o.position = NedPoint{6, 0, -10};
  o.velocity = NedVelocity{-4, 0, 0};
  const ExecutionOutput out = loop.step(start, Span<const PredictedObstacle>(&o, 1));
  CHECK(out.status == ExecutionStatus::kReactive);
  CHECK(out.command == ExecutionCommand::kReactiveHold);
}

TEST_CASE("planning:decision without TreeExpand the loop reacts on any predicted collision, then resumes the mission") {
  const VehicleModel model = VehicleModel::make(VehicleLimits{}, GuidanceConfig{});
  ExecutionConfig config;
  config.tree_expand_enabled = false;
  ExecutionLoop loop(model, ClRrtConfig{}, config, SafetyConfig{}, Airspace{});
  const VehicleState start = vehicle_at(NedPoint{0, 0, -10}, NedVelocity{4, 0, 0});
  const NedPoint goal{60, 0, -10};
  REQUIRE(loop.load_mission(start, Span<const NedPoint>(&goal, 1)));
  PredictedObstacle o;  // far: with TreeExpand this would plan, not react
  o.position = NedPoint{30, 0, -10};
  o.velocity = NedVelocity{-2, 0, 0};
  const ExecutionOutput out = loop.step(start, Span<const PredictedObstacle>(&o, 1));
  CHECK(out.status == ExecutionStatus::kReactive);
  CHECK(loop.counters().plans == 0);
  // Clear: back on the mission's segment, still no plan.
  const ExecutionOutput clear = loop.step(start, Span<const PredictedObstacle>());
  CHECK(clear.command == ExecutionCommand::kMissionSegment);
  CHECK(loop.counters().plans == 0);
}

TEST_CASE("planning:decision the soonest threat orders the reactive action, the replanned path and the free zone") {
  const NavigatorOutput nav = navigator(NavPhase::kAvoiding, 2.0f);
  ExecutionOutput react = planner(ExecutionCommand::kReactiveHold, 0.0f, -0.7f);
  react.prediction.collision = true;
  react.prediction.time_s = 1.5f;  // an intruder 1.5 s away
  DecisionInput in;
  in.planner = &react;
  in.navigator = &nav;
  in.frontal_ttc_s = 0.8f;  // the frontal obstacle 0.8 s ahead: sooner
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kFreeZone);
  in.frontal_ttc_s = 2.5f;  // later than the intruder
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kReactive);
  in.frontal_ttc_s = -1.0f;  // no flag this tick: the rank
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kReactive);
  // A replanned path with a collision predicted on it 3 s ahead yields to a frontal obstacle 1 s ahead.
  ExecutionOutput path = planner(ExecutionCommand::kPlannedPath, 3.0f, 0.0f);
  path.prediction.collision = true;
  path.prediction.time_s = 3.0f;
  in.planner = &path;
  in.frontal_ttc_s = 1.0f;
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kFreeZone);
  // Without a collision predicted on it, the path answers every known threat: it keeps its rank.
  path.prediction.collision = false;
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kReplannedPath);
  in.frontal_ttc_s = -1.0f;
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kReplannedPath);
}

TEST_CASE("planning:decision a still threat the free zone is avoiding is left to it; a moving one is not") {
  const NavigatorOutput avoiding = navigator(NavPhase::kAvoiding, 2.0f);
  ExecutionOutput react = planner(ExecutionCommand::kReactiveHold, 0.0f, -0.7f);
  react.prediction.collision = true;
  react.prediction.time_s = 0.5f;  // sooner than the frontal TTC
  DecisionInput in;
  in.planner = &react;
  in.navigator = &avoiding;
  in.frontal_ttc_s = 1.2f;
  // A moving threat: the soonest wins.
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kReactive);
  // The same threat still (the frontal obstacle in the planner's world): the free zone flies.
  in.planner_threat_still = true;
  const Decision d = decide(in, branches_for(DecisionPolicy::kFull));
  CHECK(d.source == DecisionSource::kFreeZone);
  CHECK(d.velocity.vx_mps == 2.0f);
  // Without the free-zone branch (reactive only) or before the navigator
  // avoids, the planner still acts on a still threat.
  CHECK(decide(in, branches_for(DecisionPolicy::kReactiveOnly)).source == DecisionSource::kReactive);
  const NavigatorOutput mission = navigator(NavPhase::kFollowPath, 2.0f);
  in.navigator = &mission;
  CHECK(decide(in, branches_for(DecisionPolicy::kFull)).source == DecisionSource::kReactive);
}
