// Seed 001, section III.3, Algorithm 1 TreeExpand (cl_rrt.hpp).
#include "algo/planning/cl_rrt.hpp"

#include <algorithm>
#include <cmath>

namespace loom {

namespace {

// [0, 1) from one Park-Miller draw (1 .. 2^31 - 2).
float uniform01(ParkMiller& rng) { return static_cast<float>(double(rng.next() - 1u) / 2147483646.0); }

float lerp(float lo, float hi, float u) { return lo + (hi - lo) * u; }

}  // namespace

void order_by_heuristic(Span<const TreeNode> nodes, const NedPoint& sample, bool optimizing, NodeOrder& order) {
  float key[cap::kMaxTreeNodes];
  order.clear();
  for (std::size_t i = 0; i < nodes.size() && i < static_cast<std::size_t>(cap::kMaxTreeNodes); ++i) {
    key[i] = distance_m(nodes[i].state.position, sample) + (optimizing ? nodes[i].cost_m : 0.0f);
    order.push_back(static_cast<std::int16_t>(i));
  }
  std::sort(order.begin(), order.end(), [&key](std::int16_t a, std::int16_t b) {
    const float ka = key[static_cast<std::size_t>(a)], kb = key[static_cast<std::size_t>(b)];
    return ka < kb || (ka == kb && a < b);
  });
}

void ClRrt::reset(const PlanningProblem& problem) {
  problem_ = problem;
  nodes_.clear();
  TreeNode root;
  root.state = problem.start;
  root.reference = problem.start.position;
  root.time_s = problem.start_time_s;
  nodes_.push_back(root);
  tree_full_events_ = 0;
  storage_full_edges_ = 0;
  depth_limited_parents_ = 0;
  total_edges_ = 0;
}

bool ClRrt::optimizing() const {
  for (const TreeNode& n : nodes_)
    if (n.goal_reachable) return true;
  return false;
}

NedPoint ClRrt::draw_sample(ParkMiller& rng) const {
  if (uniform01(rng) < config_.goal_bias_probability) return problem_.goal;
  const NedPoint& s = problem_.start.position;
  const NedPoint& g = problem_.goal;
  const Airspace& a = problem_.airspace;
  const float r = problem_.safety.vehicle_radius_m;
  const float m = config_.sample_margin_m, mv = config_.sample_vertical_margin_m;
  const float x_lo = std::max(std::min(s.x_m, g.x_m) - m, a.north_min_m + r);
  const float x_hi = std::max(std::min(std::max(s.x_m, g.x_m) + m, a.north_max_m - r), x_lo);
  const float y_lo = std::max(std::min(s.y_m, g.y_m) - m, a.east_min_m + r);
  const float y_hi = std::max(std::min(std::max(s.y_m, g.y_m) + m, a.east_max_m - r), y_lo);
  const float z_lo = std::max(std::min(s.z_m, g.z_m) - mv, -a.max_altitude_m + r);
  const float z_hi = std::max(std::min(std::max(s.z_m, g.z_m) + mv, -a.min_altitude_m - r), z_lo);
  const float ux = uniform01(rng), uy = uniform01(rng), uz = uniform01(rng);
  return NedPoint{lerp(x_lo, x_hi, ux), lerp(y_lo, y_hi, uy), lerp(z_lo, z_hi, uz)};
}

bool ClRrt::try_edge(const TreeNode& q, const NedPoint& reference, EdgeResult* e) {
  ++total_edges_;
  scratch_.clear();
  EdgeRequest r;
  r.start = q.state;
  r.start_time_s = q.time_s;
  r.segment_start = q.reference;
  r.reference = reference;
  r.speed_mps = config_.cruise_speed_mps;
  r.arrival_radius_m = config_.arrival_radius_m;
  r.max_duration_s = config_.edge_time_slack * distance_m(q.state.position, reference) / config_.cruise_speed_mps +
                     config_.edge_settle_time_s;
  *e = simulate_edge(model_, r, scratch_);
  if (e->storage_full) ++storage_full_edges_;
  if (!e->reached) return false;
  return check_trajectory(scratch_.span(), problem_.obstacles, problem_.safety, problem_.airspace).ok();
}

bool ClRrt::try_goal(std::size_t i) {
  TreeNode& q = nodes_[i];
  q.goal_tried = true;
  EdgeResult e;
  if (!try_edge(q, problem_.goal, &e)) return false;
  q.goal_reachable = true;
  q.cost_to_go_m = e.length_m;
  return true;
}

ExpandReport ClRrt::expand(ParkMiller& rng, int max_edge_simulations) {
  ExpandReport rep;
  const int budget = std::max(max_edge_simulations, 0);
  // Lines 10-17 for nodes a previous call added without the budget to try the goal.
  for (std::size_t i = 0; i < nodes_.size() && rep.edge_simulations < budget; ++i) {
    if (nodes_[i].goal_tried) continue;
    try_goal(i);
    ++rep.edge_simulations;
  }
  const int max_depth = cap::kMaxPathNodes - 1;  // a node's path: depth references, plus the goal
  while (rep.edge_simulations < budget) {
    if (nodes_.full()) {  // out of room: stop, keep the best so far, count it
      rep.tree_full = true;
      ++tree_full_events_;
      break;
    }
    const NedPoint z = draw_sample(rng);  // line 2
    ++rep.samples_drawn;
    order_by_heuristic(nodes_.span(), z, optimizing(), order_);  // line 3
    int tried = 0;
    for (const std::int16_t qi : order_) {  // line 4
      if (tried >= config_.max_parents_tried_per_sample || rep.edge_simulations >= budget) break;
      const TreeNode q = nodes_[static_cast<std::size_t>(qi)];
      if (q.depth + 1 > max_depth) {  // its child's path would not fit
        ++depth_limited_parents_;
        continue;
      }
      // Steering: at most max_reference_step_m from q.
      NedPoint target = z;
      const float d = distance_m(q.state.position, z);
      if (d > config_.max_reference_step_m) {
        const float k = config_.max_reference_step_m / d;
        target = NedPoint{q.state.position.x_m + (z.x_m - q.state.position.x_m) * k,
                          q.state.position.y_m + (z.y_m - q.state.position.y_m) * k,
                          q.state.position.z_m + (z.z_m - q.state.position.z_m) * k};
      }
      if (distance_m(q.state.position, target) <= 2.0f * config_.arrival_radius_m) continue;
      ++tried;
      ++rep.edge_simulations;
      EdgeResult e;
      if (!try_edge(q, target, &e)) continue;  // line 5
      TreeNode n;  // lines 6-7, 11
      n.state = e.end;
      n.reference = target;
      n.time_s = e.end_time_s;
      n.cost_m = q.cost_m + e.length_m;
      n.parent = qi;
      n.depth = static_cast<std::uint8_t>(q.depth + 1);
      nodes_.push_back(n);
      ++rep.nodes_added;
      if (rep.edge_simulations < budget) {  // lines 12-15
        try_goal(nodes_.size() - 1);
        ++rep.edge_simulations;
      }
      break;
    }
  }
  fill_report(rep);
  return rep;
}

int ClRrt::best_node() const {
  int best = -1;
  float best_cost = 0.0f;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const TreeNode& n = nodes_[i];
    if (!n.goal_reachable) continue;
    const float c = n.cost_m + n.cost_to_go_m;
    if (best < 0 || c < best_cost) {
      best = static_cast<int>(i);
      best_cost = c;
    }
  }
  return best;
}

void ClRrt::fill_report(ExpandReport& r) const {
  r.nodes_used = static_cast<int>(nodes_.size());
  r.tree_full_events = tree_full_events_;
  r.storage_full_edges = storage_full_edges_;
  r.depth_limited_parents = depth_limited_parents_;
  r.total_edge_simulations = total_edges_;
  r.best_node = best_node();
  r.path_found = r.best_node >= 0;
  if (r.path_found) {
    const TreeNode& b = nodes_[static_cast<std::size_t>(r.best_node)];
    r.best_cost_m = b.cost_m + b.cost_to_go_m;
  }
}

bool ClRrt::best_path(PlannedPath& out) const {
  out.references.clear();
  const int best = best_node();
  if (best < 0 || nodes_.empty()) return false;
  // Walk q* back to the root (depth <= kMaxPathNodes - 1 by construction).
  NedPoint chain[cap::kMaxPathNodes];
  int count = 0;
  for (int i = best; i > 0 && count < cap::kMaxPathNodes; i = nodes_[static_cast<std::size_t>(i)].parent)
    chain[count++] = nodes_[static_cast<std::size_t>(i)].reference;
  for (int k = count - 1; k >= 0; --k) out.references.push_back(chain[k]);
  if (!out.references.push_back(problem_.goal)) return false;
  out.origin = nodes_[0].reference;
  out.start_time_s = nodes_[0].time_s;
  const TreeNode& b = nodes_[static_cast<std::size_t>(best)];
  out.cost_m = b.cost_m + b.cost_to_go_m;
  out.speed_mps = config_.cruise_speed_mps;
  return true;
}

}  // namespace loom
