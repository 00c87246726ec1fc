// Seed 001, section III.3, Algorithm 2 ExecutionLoop (execution_loop.hpp).
#include "algo/planning/execution_loop.hpp"

#include <algorithm>

namespace loom {

const char* to_string(ExecutionStatus s) {
  switch (s) {
    case ExecutionStatus::kIdle: return "idle";
    case ExecutionStatus::kFollowing: return "following";
    case ExecutionStatus::kPlanned: return "planned";
    case ExecutionStatus::kCommitted: return "committed";
    case ExecutionStatus::kReplanned: return "replanned";
    case ExecutionStatus::kReactive: return "reactive";
    case ExecutionStatus::kNoPath: return "no-path";
    case ExecutionStatus::kDone: return "done";
  }
  return "?";
}

const char* to_string(ExecutionCommand c) {
  switch (c) {
    case ExecutionCommand::kNone: return "none";
    case ExecutionCommand::kMissionSegment: return "mission-segment";
    case ExecutionCommand::kPlannedPath: return "planned-path";
    case ExecutionCommand::kReactiveHold: return "reactive-hold";
  }
  return "?";
}

ExecutionLoop::ExecutionLoop(const VehicleModel& model, const ClRrtConfig& planner, const ExecutionConfig& config,
                             const SafetyConfig& safety, const Airspace& airspace)
    : model_(model),
      planner_config_(planner),
      config_(config),
      safety_(safety),
      airspace_(airspace),
      horizon_s_(config.prediction_horizon_s > 0.0f ? config.prediction_horizon_s
                                                    : default_prediction_horizon_s(model.limits)),
      reactive_time_s_(config.reactive_time_s > 0.0f ? config.reactive_time_s
                                                     : default_reactive_time_s(model.limits, config.command_latency_s)),
      planner_(model, planner),
      rng_(ParkMiller::seeded(config.seed)) {}

bool ExecutionLoop::load_mission(const VehicleState& state, Span<const NedPoint> waypoints) {
  loaded_ = false;
  waypoints_.clear();
  if (waypoints.empty() || waypoints.size() > waypoints_.capacity()) return false;
  for (const NedPoint& w : waypoints) waypoints_.push_back(w);
  waypoint_index_ = 0;
  has_pending_ = false;
  recheck_retries_ = 0;
  hold_command_ = NedVelocity{};
  counters_ = ExecutionCounters{};
  rng_ = ParkMiller::seeded(config_.seed);
  loaded_ = true;
  set_nominal_path(state);
  return true;
}

void ExecutionLoop::set_nominal_path(const VehicleState& state) {
  has_committed_ = false;
  committed_is_plan_ = false;
  reacting_ = false;
  if (waypoint_index_ >= static_cast<int>(waypoints_.size())) return;
  committed_ = CommittedPath{};
  committed_.path.origin = state.position;
  committed_.path.references.push_back(waypoints_[static_cast<std::size_t>(waypoint_index_)]);
  committed_.path.speed_mps = planner_config_.cruise_speed_mps;
  has_committed_ = true;
}

NedVelocity ExecutionLoop::current_command(const VehicleState& state) const {
  if (!has_committed_) return hold_command_;
  const auto& refs = committed_.path.references;
  const int i = committed_.reference_index;
  const NedPoint& seg_start = i == 0 ? committed_.path.origin : refs[static_cast<std::size_t>(i - 1)];
  return pursuit_command(model_, state, seg_start, refs[static_cast<std::size_t>(i)], committed_.path.speed_mps);
}

bool ExecutionLoop::plan(const VehicleState& state, ExpandReport& report) {
  // The root: where the current command takes the vehicle after the latency.
  scratch_.clear();
  const PathSimResult ahead =
      has_committed_ ? simulate_path(model_, state, 0.0f, committed_.path.origin, committed_.path.references.span(),
                                     committed_.reference_index, committed_.path.speed_mps,
                                     planner_config_.arrival_radius_m, config_.command_latency_s, scratch_)
                     : simulate_hold(model_, state, 0.0f, hold_command_, config_.command_latency_s, scratch_);
  PlanningProblem problem;
  problem.start = ahead.end;
  problem.start_time_s = ahead.end_time_s;
  problem.goal = waypoints_[static_cast<std::size_t>(waypoint_index_)];
  problem.obstacles = obstacles_.span();
  problem.safety = safety_;
  problem.airspace = airspace_;
  for (int attempt = 0; attempt < std::max(config_.max_plan_attempts_per_step, 1); ++attempt) {
    planner_.reset(problem);
    report = planner_.expand(rng_, config_.edge_budget_per_plan);
    ++counters_.plans;
    counters_.tree_full_events += report.tree_full_events;
    if (planner_.best_path(pending_)) {
      has_pending_ = true;
      return true;
    }
    ++counters_.plan_failures;
  }
  has_pending_ = false;
  return false;
}

void ExecutionLoop::react(const VehicleState& state, const CollisionPrediction& p) {
  ++counters_.reactive_actions;
  has_committed_ = false;
  committed_is_plan_ = false;
  reacting_ = true;
  has_pending_ = false;
  const float altitude_m = -state.position.z_m;
  const float room_up_m = airspace_.max_altitude_m - safety_.vehicle_radius_m - altitude_m;
  const float room_down_m = altitude_m - airspace_.min_altitude_m - safety_.vehicle_radius_m;
  bool climb = true;  // the seed's example: "climbing up"
  if (p.violation == Violation::kObstacle && p.obstacle_index >= 0 &&
      p.obstacle_index < static_cast<int>(obstacles_.size())) {
    // The side away from the obstacle at the predicted time: below us -> up.
    const NedPoint o = predicted_position(obstacles_[static_cast<std::size_t>(p.obstacle_index)], p.time_s);
    climb = !(o.z_m < p.vehicle_position.z_m);  // z down: a smaller z is above
  } else if (p.violation == Violation::kAltitude) {
    climb = room_up_m >= room_down_m;
  }
  if (climb && room_up_m < config_.reactive_min_room_m && room_down_m > room_up_m) climb = false;
  if (!climb && room_down_m < config_.reactive_min_room_m && room_up_m > room_down_m) climb = true;
  const float room_m = climb ? room_up_m : room_down_m;
  float vz = climb ? -model_.limits.max_climb_rate_mps : model_.limits.max_descent_rate_mps;
  if (room_m <= 0.0f || p.violation == Violation::kGeofence) vz = 0.0f;  // no room: brake only
  hold_command_ = NedVelocity{0.0f, 0.0f, vz};
}

CollisionPrediction ExecutionLoop::check_pending(const VehicleState& state, bool& ok) {
  // Line 11: from the updated state to the goal, against the updated obstacles.
  scratch_.clear();
  const float end_s = static_cast<float>(cap::kMaxTrajectorySamples) * model_.step_s;
  const PathSimResult sim =
      simulate_path(model_, state, 0.0f, pending_.origin, pending_.references.span(), 0, pending_.speed_mps,
                    planner_config_.arrival_radius_m, end_s, scratch_);
  CollisionPrediction p = prediction_from(scratch_, obstacles_.span(), safety_, airspace_);
  p.storage_full = sim.storage_full;
  if (sim.storage_full) ++counters_.truncated_checks;
  ok = !p.collision && (sim.reached_end || sim.storage_full);
  return p;
}

void ExecutionLoop::gate_by_risk(CollisionPrediction* p, CollisionRisk* risk, int* risk_index) {
  if (!p->collision || p->violation != Violation::kObstacle) return;
  // The decision under uncertainty: how likely is the entry the inflated
  // zone predicts? (scratch_ holds the predicted trajectory.)
  for (std::size_t j = 0; j < obstacles_.size(); ++j) {
    const CollisionRisk r = collision_risk(scratch_.span(), obstacles_[j], safety_.vehicle_radius_m + safety_.margin_m);
    if (r.probability > risk->probability) {
      *risk = r;
      *risk_index = static_cast<int>(j);
    }
  }
  if (risk->probability < config_.act_probability) {
    ++counters_.unlikely_entries;
    p->collision = false;  // kept as predicted in violation / time for the log
  }
}

bool ExecutionLoop::mission_segment_clear(const VehicleState& state) {
  if (waypoint_index_ >= static_cast<int>(waypoints_.size())) return false;
  const NedPoint goal = waypoints_[static_cast<std::size_t>(waypoint_index_)];
  CollisionPrediction p =
      predict_collision(model_, state, state.position, Span<const NedPoint>(&goal, 1), 0, planner_config_.cruise_speed_mps,
                        planner_config_.arrival_radius_m, obstacles_.span(), safety_, airspace_, horizon_s_, scratch_);
  CollisionRisk risk;
  int index = -1;
  gate_by_risk(&p, &risk, &index);
  return !p.collision;
}

ExecutionOutput ExecutionLoop::step(const VehicleState& state, Span<const PredictedObstacle> obstacles) {
  ExecutionOutput out;
  out.waypoint_index = waypoint_index_;
  if (!loaded_) return out;  // kIdle, a zero setpoint
  counters_.obstacles_dropped += select_nearest_obstacles(obstacles, state.position, obstacles_);
  counters_.zone_reliefs += relieve_zones_holding(state.position, safety_, obstacles_);

  // (d) Line 19: advance the waypoints reached; the next leg starts straight.
  const int n = static_cast<int>(waypoints_.size());
  bool advanced = false;
  while (waypoint_index_ < n &&
         distance_m(state.position, waypoints_[static_cast<std::size_t>(waypoint_index_)]) <=
             config_.waypoint_tolerance_m) {
    ++waypoint_index_;
    ++counters_.waypoints_reached;
    advanced = true;
  }
  out.waypoint_index = waypoint_index_;
  if (waypoint_index_ >= n) {
    has_committed_ = false;
    has_pending_ = false;
    out.status = ExecutionStatus::kDone;
    return out;  // hover
  }
  if (advanced) {
    has_pending_ = false;
    recheck_retries_ = 0;
    set_nominal_path(state);
  }
  // The reference points reached on the committed path (the last is the waypoint).
  if (has_committed_) {
    auto& c = committed_;
    while (c.reference_index + 1 < static_cast<int>(c.path.references.size()) &&
           distance_m(state.position, c.path.references[static_cast<std::size_t>(c.reference_index)]) <=
               planner_config_.arrival_radius_m)
      ++c.reference_index;
  }

  if (has_pending_) {
    // (c) Lines 11-15: the new path, re-simulated from the updated state.
    bool ok = false;
    out.prediction = check_pending(state, ok);
    if (ok) {
      committed_ = CommittedPath{};
      committed_.path = pending_;
      has_committed_ = true;
      committed_is_plan_ = true;
      reacting_ = false;
      has_pending_ = false;
      recheck_retries_ = 0;
      ++counters_.commits;
      out.status = ExecutionStatus::kCommitted;
    } else {
      ++counters_.check_failures;
      has_pending_ = false;
      if (recheck_retries_ < config_.max_recheck_retries) {
        ++recheck_retries_;
        ++counters_.replans;
        out.status = plan(state, out.last_expand) ? ExecutionStatus::kReplanned : ExecutionStatus::kNoPath;
      } else {
        recheck_retries_ = 0;
        react(state, out.prediction);
        out.status = ExecutionStatus::kReactive;
      }
    }
  } else {
    // (a) Line 2: the collision on the committed path (or the held setpoint).
    out.prediction = has_committed_
                         ? predict_collision(model_, state, committed_.path.origin, committed_.path.references.span(),
                                             committed_.reference_index, committed_.path.speed_mps,
                                             planner_config_.arrival_radius_m, obstacles_.span(), safety_, airspace_,
                                             horizon_s_, scratch_)
                         : predict_collision_hold(model_, state, hold_command_, obstacles_.span(), safety_, airspace_,
                                                  horizon_s_, scratch_);
    if (!has_committed_ && reacting_ && out.prediction.collision && out.prediction.violation == Violation::kAltitude &&
        out.prediction.time_s <= reactive_time_s_) {
      // The reactive climb (descent) is an action "within the height limits"
      // (lines 4-5): its own limit ahead ends it. Level off and predict the
      // hover instead, so the limit never starts another reaction (which
      // reverses the climb, and the vehicle bobs there for ever).
      hold_command_.vz_mps = 0.0f;
      ++counters_.reactive_level_offs;
      out.prediction = predict_collision_hold(model_, state, hold_command_, obstacles_.span(), safety_, airspace_,
                                              horizon_s_, scratch_);
    }
    gate_by_risk(&out.prediction, &out.risk, &out.risk_obstacle_index);
    // A limit the held reaction will reach later is no collision to react
    // to: the branches below plan from the hold.
    const bool own_limit_ahead = !has_committed_ && reacting_ && out.prediction.violation == Violation::kAltitude;
    bool react_now = out.prediction.collision && !own_limit_ahead &&
                     (out.prediction.time_s <= reactive_time_s_ || !config_.tree_expand_enabled);
    // A height limit or the geofence ahead on the committed path is no
    // obstacle: it does not move, so a new path from here is the answer
    // (lines 6-9) and the reactive brake only when none is found.
    if (react_now && config_.tree_expand_enabled && out.prediction.violation != Violation::kObstacle) {
      if (plan(state, out.last_expand)) {
        react_now = false;
        ++counters_.limit_replans;
        out.status = ExecutionStatus::kPlanned;
      }
    }
    if (out.status == ExecutionStatus::kPlanned) {
      // planned above; the check of lines 11-15 runs next step
    } else if (react_now) {
      react(state, out.prediction);  // lines 4-5
      out.status = ExecutionStatus::kReactive;
    } else if (!config_.tree_expand_enabled && !has_committed_) {
      set_nominal_path(state);  // reactive only: back on the mission's segment once clear
      out.status = ExecutionStatus::kFollowing;
    } else if (!has_committed_ && !out.prediction.collision && mission_segment_clear(state)) {
      // Held (after a reaction or a failed plan) with nothing likely ahead:
      // the mission's segment is taken again when it is clear as well, so
      // that a plan that cannot be made (the vehicle at the edge of a
      // zone) does not hold the vehicle for ever.
      set_nominal_path(state);
      ++counters_.mission_resumes;
      out.status = ExecutionStatus::kFollowing;
    } else if (out.prediction.collision || !has_committed_) {
      // (b) Lines 6-9.
      out.status = plan(state, out.last_expand) ? ExecutionStatus::kPlanned : ExecutionStatus::kNoPath;
    } else {
      out.status = ExecutionStatus::kFollowing;
    }
  }
  out.velocity_setpoint = current_command(state);
  out.has_reference = has_committed_;
  out.command = has_committed_ ? (committed_is_plan_ ? ExecutionCommand::kPlannedPath : ExecutionCommand::kMissionSegment)
                               : (reacting_ ? ExecutionCommand::kReactiveHold : ExecutionCommand::kNone);
  if (has_committed_)
    out.reference_point = committed_.path.references[static_cast<std::size_t>(committed_.reference_index)];
  return out;
}

}  // namespace loom
