// The one decision of the module: which of the avoidance layers flies this
// tick (docs/architecture.md "Decision", docs/planning.md sections 9-10).
// The hover comes first; among the avoidance branches 2-4 the most urgent
// threat decides, by its time to contact (the planner's predicted
// collision time; the frontal detector's TTC for the free zone); equal
// times, or no threat time, fall back on this rank:
//
//   1 hover         the size-expansion hover condition holds (seed 000,
//                   section 4, Algorithm 3 line 31: ObAreaRatio > 2 and
//                   KPSizeRatio > 1.5, the obstacle is under ~50 cm), or
//                   perception is stale (the safe reaction): the navigator's
//                   hover setpoint when it is in a hover phase, else zero
//                   velocity
//   2 reactive      the execution loop's reactive action (seed 001, III.3,
//                   Algorithm 2 line 5: a collision closer than the time to
//                   stop): brake and climb / descend
//   3 replanned     a path TreeExpand made and line 11's check passed
//                   (Algorithm 2 line 15), being flown
//   4 free zone     the Algorithm 3 maneuver of seed 000 section 4 (the
//                   navigator's episode: sidestep, its hover, backward)
//   5 mission       the navigator's mission path (Eq. 10-12)
//
// Threat times: the reactive action answers the collision its prediction
// found (its time), the replanned path the collision predicted on it; a
// hold or a path without one is the answer to every known threat (the
// frontal obstacle among them, remembered by the plan task) and keeps its
// rank (time 0). The free
// zone the frontal obstacle's TTC while the navigator is in its maneuver
// (no flag this tick: no time). So a free-zone sidestep from an obstacle
// 0.8 s ahead flies before a reactive climb from an intruder 1.5 s away,
// and the reverse.
// A policy switches branches off (the encounters comparison,
// docs/closed-loop.md); the mission is always there. Pure: inputs in, one
// setpoint out, no state.
#pragma once
#include <cstdint>

#include "algo/avoidance/avoidance_navigator.hpp"
#include "algo/planning/execution_loop.hpp"

namespace loom {

enum class DecisionSource : std::uint8_t { kHover, kReactive, kReplannedPath, kFreeZone, kMission };
inline constexpr int kDecisionSourceCount = 5;
const char* to_string(DecisionSource s);

struct DecisionBranches {
  bool hover = true;
  bool reactive = true;
  bool replanned_path = true;
  bool free_zone = true;
};

enum class DecisionPolicy : std::uint8_t {
  kStraight,      // the mission only (no avoidance)
  kReactiveOnly,  // reactive climb / descent and the mission
  kFreeZoneOnly,  // seed 000: hover, the free-zone maneuver, the mission
  kFull,          // every branch
};
const char* to_string(DecisionPolicy p);
// The inverse of to_string(DecisionPolicy); false (and *out untouched) for any other text.
bool parse_decision_policy(const char* text, DecisionPolicy* out);
DecisionBranches branches_for(DecisionPolicy p);

struct DecisionInput {
  bool hover_condition = false;    // ExpansionResult::hover of the latest result
  bool perception_stale = false;   // no detector result for max_detection_age_s
  const ExecutionOutput* planner = nullptr;  // null: the planner does not run
  const NavigatorOutput* navigator = nullptr;  // required
  float frontal_ttc_s = -1.0f;  // the detector's TTC when it flags an obstacle this tick, else < 0
  // The planner's predicted collision is with a still obstacle (is_still,
  // predicted_obstacle.hpp): the frontal detector's, which the free-zone
  // maneuver (seed 000, Algorithms 3-4) is made for.
  bool planner_threat_still = false;
};

struct Decision {
  DecisionSource source = DecisionSource::kMission;
  NedVelocity velocity;  // NED setpoint
  float yaw_rate_radps = 0.0f;
};

Decision decide(const DecisionInput& in, const DecisionBranches& branches);

// The navigator's phases that are the free-zone maneuver (branch 4).
bool is_free_zone_phase(NavPhase phase);
// The navigator's phases whose setpoint is a hover (branch 1 flies it).
bool is_hover_phase(NavPhase phase);

}  // namespace loom
