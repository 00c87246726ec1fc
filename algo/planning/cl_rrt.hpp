// TreeExpand, Algorithm 1 of seed 001, section III.3: the closed-loop RRT
// of Kuwata et al., "Real-time motion planning with applications to
// autonomous urban driving", IEEE TCST 2009.
//
//   1: for the budget do
//   2:   z_s = a sample                                  draw_sample (goal bias p_g)
//   3:   sort the nodes by the heuristic, ascending      order_by_heuristic
//   4:   for each node q in that order do
//   5:     X(t) = closed loop from q towards z_s; check  simulate_edge + check_trajectory
//   6-7:   if it satisfies the constraints: add the end of X(t), parent q; break
//  10:   for each new node q_n do
//  11:     cost(q_n) = cost(q) + length of X(t)          TreeNode::cost_m
//  12-15:  closed loop from q_n to the goal; if it satisfies the constraints,
//          q_n is goal reachable, cost-to-go = that trajectory's length
//   path: the goal-reachable q* with the least cost + cost-to-go, root .. q*, goal.
//
// Heuristic (line 3), as Kuwata: until a goal-reachable node exists the tree
// explores, key = |z_s - p(q)| (m); after, it optimises,
// key = cost(q) + |z_s - p(q)| (m), the estimated length of a path via q to z_s.
// Ties: lower node index first, so the order is a total one (deterministic).
//
// Choices and departures:
// - The budget is a number of edge simulations (each parent tried and each
//   goal attempt counts one), not time: the caller maps its time budget to
//   it, nothing here reads a clock. expand() can be called again to go on
//   (anytime): the best path so far is always available.
// - Samples: uniform in the north/east/down box spanning the start and the
//   goal, grown by sample_margin_m (sample_vertical_margin_m down), cut to
//   the airspace; with probability goal_bias_probability the goal itself.
//   Kuwata samples around the vehicle in polar coordinates biased ahead; a
//   box fits the geofence here and needs no road frame.
// - A sample farther than max_reference_step_m from q is pulled back to
//   that distance along the line (RRT steering), so one edge stays short
//   enough for its obstacle prediction to be meaningful; a sample within
//   2 arrival radii of q is not simulated from q (it would add q again).
// - At most max_parents_tried_per_sample parents per sample (Kuwata tries
//   all): a sample no near node reaches is dropped rather than spending the
//   budget on far ones.
// - The reference segment of an edge starts at the parent's reference point
//   (the root's: its position), so re-simulating a path from the root state
//   (simulate_path) reproduces the node states bit for bit.
// - An edge must arrive within arrival_radius_m of its reference inside
//   edge_time_slack * distance / speed + edge_settle_time_s; one that does
//   not (orbiting a point inside its turn circle) is not added.
// - Capacities: a full tree (cap::kMaxTreeNodes) stops expanding and keeps
//   its best path, tree_full_events counts it; a node at depth
//   cap::kMaxPathNodes - 1 is not extended (depth_limited_parents); an edge
//   longer than cap::kMaxTrajectorySamples fails (storage_full_edges).
// Storage: all inside the object (fixed capacity), nothing after construction.
#pragma once
#include <cstdint>

#include "algo/common/park_miller.hpp"
#include "algo/planning/predicted_obstacle.hpp"

namespace loom {

struct ClRrtConfig {
  float cruise_speed_mps = 4.0f;      // the commanded speed of every edge
  float arrival_radius_m = 1.0f;      // a reference point (and the goal) is reached within this
  float goal_bias_probability = 0.1f; // share of samples at the goal (Kuwata uses a goal bias too)
  float sample_margin_m = 15.0f;      // horizontal growth of the sample box: room for a detour
  float sample_vertical_margin_m = 5.0f;
  float max_reference_step_m = 12.0f; // three seconds at cruise speed
  float edge_time_slack = 1.5f;       // allowance over distance / speed (dimensionless)
  float edge_settle_time_s = 3.0f;    // plus the lag and a turn onto the segment
  int max_parents_tried_per_sample = 8;
};

struct TreeNode {
  VehicleState state;          // the end of the edge's trajectory
  NedPoint reference;          // the reference point the edge tracked (root: its position)
  float time_s = 0.0f;         // time at that end (from the problem's now)
  float cost_m = 0.0f;         // flown length from the root
  float cost_to_go_m = 0.0f;   // flown length of the goal trajectory (when goal_reachable)
  std::int16_t parent = -1;
  std::uint8_t depth = 0;      // edges from the root
  bool goal_reachable = false;
  bool goal_tried = false;
};
using TreeNodes = FixedVector<TreeNode, cap::kMaxTreeNodes>;
using NodeOrder = FixedVector<std::int16_t, cap::kMaxTreeNodes>;

struct PlanningProblem {
  VehicleState start;
  float start_time_s = 0.0f;  // when the vehicle is at start (e.g. after the command latency)
  NedPoint goal;
  Span<const PredictedObstacle> obstacles;  // the caller's storage, alive while planning
  SafetyConfig safety;
  Airspace airspace;
};

struct PlannedPath {
  NedPoint origin;  // the root's position: the first segment starts here
  FixedVector<NedPoint, cap::kMaxPathNodes> references;  // the goal last
  float start_time_s = 0.0f;
  float cost_m = 0.0f;  // cost + cost-to-go of q*
  float speed_mps = 0.0f;
};

struct ExpandReport {
  int edge_simulations = 0;  // this call
  int samples_drawn = 0;     // this call
  int nodes_added = 0;       // this call
  int nodes_used = 0;
  int node_capacity = cap::kMaxTreeNodes;
  bool tree_full = false;
  // Since reset():
  int tree_full_events = 0;
  int storage_full_edges = 0;
  int depth_limited_parents = 0;
  int total_edge_simulations = 0;
  bool path_found = false;
  int best_node = -1;
  float best_cost_m = 0.0f;
};

// Line 3: node indices in ascending heuristic order for the sample.
void order_by_heuristic(Span<const TreeNode> nodes, const NedPoint& sample, bool optimizing, NodeOrder& order);

class ClRrt {
 public:
  ClRrt(const VehicleModel& model, const ClRrtConfig& config) : model_(model), config_(config) {}

  // A new tree: the root at the problem's start.
  void reset(const PlanningProblem& problem);
  // Algorithm 1 for at most max_edge_simulations edges (see the header).
  ExpandReport expand(ParkMiller& rng, int max_edge_simulations);
  // The path via q* (false when no node reaches the goal yet).
  bool best_path(PlannedPath& out) const;
  int best_node() const;

  const TreeNodes& nodes() const { return nodes_; }
  const ClRrtConfig& config() const { return config_; }
  const VehicleModel& model() const { return model_; }
  const PlanningProblem& problem() const { return problem_; }
  NedPoint draw_sample(ParkMiller& rng) const;

 private:
  bool try_goal(std::size_t node);
  // Line 5 and the constraint check: the closed-loop edge from q towards
  // `reference` (into scratch_), counted; true when it arrives and keeps
  // every constraint.
  bool try_edge(const TreeNode& q, const NedPoint& reference, EdgeResult* e);
  bool optimizing() const;
  void fill_report(ExpandReport& r) const;

  VehicleModel model_;
  ClRrtConfig config_;
  PlanningProblem problem_;
  TreeNodes nodes_;
  NodeOrder order_;
  Trajectory scratch_;
  int tree_full_events_ = 0;
  int storage_full_edges_ = 0;
  int depth_limited_parents_ = 0;
  int total_edges_ = 0;
};

}  // namespace loom
