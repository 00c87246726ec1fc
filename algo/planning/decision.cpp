// The decision's priority table (decision.hpp).
#include "algo/planning/decision.hpp"

#include <cstring>
#include <initializer_list>

namespace loom {

const char* to_string(DecisionSource s) {
  switch (s) {
    case DecisionSource::kHover: return "hover";
    case DecisionSource::kReactive: return "reactive";
    case DecisionSource::kReplannedPath: return "replanned-path";
    case DecisionSource::kFreeZone: return "free-zone";
    case DecisionSource::kMission: return "mission";
  }
  return "?";
}

const char* to_string(DecisionPolicy p) {
  switch (p) {
    case DecisionPolicy::kStraight: return "straight";
    case DecisionPolicy::kReactiveOnly: return "reactive_only";
    case DecisionPolicy::kFreeZoneOnly: return "free_zone_only";
    case DecisionPolicy::kFull: return "full";
  }
  return "?";
}

bool parse_decision_policy(const char* text, DecisionPolicy* out) {
  for (DecisionPolicy p : {DecisionPolicy::kStraight, DecisionPolicy::kReactiveOnly, DecisionPolicy::kFreeZoneOnly,
                           DecisionPolicy::kFull}) {
    if (std::strcmp(text, to_string(p)) == 0) {
      *out = p;
      return true;
    }
  }
  return false;
}

DecisionBranches branches_for(DecisionPolicy p) {
  DecisionBranches b;
  switch (p) {
    case DecisionPolicy::kStraight: b = DecisionBranches{false, false, false, false}; break;
    case DecisionPolicy::kReactiveOnly: b = DecisionBranches{false, true, false, false}; break;
    case DecisionPolicy::kFreeZoneOnly: b = DecisionBranches{true, false, false, true}; break;
    case DecisionPolicy::kFull: b = DecisionBranches{true, true, true, true}; break;
  }
  return b;
}

bool is_free_zone_phase(NavPhase phase) {
  return phase == NavPhase::kAvoiding || phase == NavPhase::kAvoidHover || phase == NavPhase::kNoFreeZone ||
         phase == NavPhase::kBackward;
}

bool is_hover_phase(NavPhase phase) {
  return phase == NavPhase::kAvoidHover || phase == NavPhase::kNoFreeZone || phase == NavPhase::kStaleHold ||
         phase == NavPhase::kBackward;
}

namespace {

constexpr float kNoThreat = 1e30f;

// The branches 2-4 in their rank, each with its threat time (kNoThreat: none).
struct Candidate {
  DecisionSource source;
  float threat_s;
};

}  // namespace

Decision decide(const DecisionInput& in, const DecisionBranches& branches) {
  Decision d;
  if (branches.hover && (in.hover_condition || in.perception_stale)) {
    d.source = DecisionSource::kHover;
    // The navigator's own hover (line 31 with the latched sidestep, the
    // position hold of stale perception, the backward maneuver) when it is
    // in one; else zero velocity.
    if (in.navigator != nullptr && is_hover_phase(in.navigator->phase)) {
      d.velocity = in.navigator->velocity.velocity;
      d.yaw_rate_radps = in.navigator->velocity.yaw_rate_radps;
    }
    return d;
  }
  Candidate candidates[3];
  int n = 0;
  // A still obstacle the free zone is already avoiding is left to it: the
  // planner's branches compete for moving threats (seed 001 III.3 is made
  // for those), not for the frontal obstacle seed 000 flies round itself.
  const bool free_zone_flying =
      branches.free_zone && in.navigator != nullptr && is_free_zone_phase(in.navigator->phase);
  if (in.planner != nullptr && !(free_zone_flying && in.planner_threat_still)) {
    const CollisionPrediction& p = in.planner->prediction;
    if (branches.reactive && in.planner->command == ExecutionCommand::kReactiveHold)
      candidates[n++] = Candidate{DecisionSource::kReactive, p.collision ? p.time_s : 0.0f};
    if (branches.replanned_path && in.planner->command == ExecutionCommand::kPlannedPath)
      candidates[n++] = Candidate{DecisionSource::kReplannedPath, p.collision ? p.time_s : 0.0f};
  }
  if (in.navigator == nullptr) {
    d.source = DecisionSource::kHover;  // nothing to fly: hold
    return d;
  }
  if (branches.free_zone && is_free_zone_phase(in.navigator->phase))
    candidates[n++] = Candidate{DecisionSource::kFreeZone, in.frontal_ttc_s >= 0.0f ? in.frontal_ttc_s : kNoThreat};
  // The soonest threat; the rank (the order above) breaks ties.
  int best = -1;
  for (int i = 0; i < n; ++i)
    if (best < 0 || candidates[i].threat_s < candidates[best].threat_s) best = i;
  d.source = best >= 0 ? candidates[best].source : DecisionSource::kMission;
  if (d.source == DecisionSource::kReactive || d.source == DecisionSource::kReplannedPath) {
    d.velocity = in.planner->velocity_setpoint;
    return d;
  }
  d.velocity = in.navigator->velocity.velocity;
  d.yaw_rate_radps = in.navigator->velocity.yaw_rate_radps;
  return d;
}

}  // namespace loom
