// Seed 001, section III.2: association, lifecycle and reporting of the box
// tracks (see the header for the method and where it departs from the seed).
#include "algo/tracking/multi_target_tracker.hpp"

#include <cmath>
#include <limits>

namespace loom {

namespace {

BoundingBox to_bounding_box(const BoxMeasurement& z) {
  BoundingBox b;
  b.min_x = static_cast<float>(z(0) - 0.5 * z(2));
  b.max_x = static_cast<float>(z(0) + 0.5 * z(2));
  b.min_y = static_cast<float>(z(1) - 0.5 * z(3));
  b.max_y = static_cast<float>(z(1) + 0.5 * z(3));
  return b;
}


}  // namespace

BoundingBox TrackReport::box() const {
  BoundingBox b;
  b.min_x = cx_px - 0.5f * w_px;
  b.max_x = cx_px + 0.5f * w_px;
  b.min_y = cy_px - 0.5f * h_px;
  b.max_y = cy_px + 0.5f * h_px;
  return b;
}

double box_iou(const BoundingBox& a, const BoundingBox& b) {
  const double ix = std::fmin(a.max_x, b.max_x) - std::fmax(a.min_x, b.min_x);
  const double iy = std::fmin(a.max_y, b.max_y) - std::fmax(a.min_y, b.min_y);
  if (!(ix > 0.0) || !(iy > 0.0)) return 0.0;
  const double inter = ix * iy;
  const double area_a = static_cast<double>(a.width()) * a.height();
  const double area_b = static_cast<double>(b.width()) * b.height();
  const double uni = area_a + area_b - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

bool min_cost_assignment(Span<const double> cost, int n, Span<int> row_to_col) {
  if (n < 0 || n > kMaxAssignmentSize) return false;
  const std::size_t nn = static_cast<std::size_t>(n);
  if (cost.size() < nn * nn || row_to_col.size() < nn) return false;
  for (std::size_t k = 0; k < nn * nn; ++k)
    if (!std::isfinite(cost[k])) return false;
  // Shortest augmenting paths with row potentials u and column potentials v
  // (indices 1..n; column 0 is the virtual start). owner[c] is the row on
  // column c, way[c] the previous column on the augmenting path. Each row
  // costs O(n^2), the whole O(n^3).
  constexpr int kN = kMaxAssignmentSize + 1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double u[kN] = {}, v[kN] = {}, min_slack[kN];
  int owner[kN] = {}, way[kN] = {};
  bool used[kN];
  for (int row = 1; row <= n; ++row) {
    owner[0] = row;
    int c0 = 0;
    for (int c = 0; c <= n; ++c) {
      min_slack[c] = kInf;
      used[c] = false;
    }
    do {
      used[c0] = true;
      const int r0 = owner[c0];
      double delta = kInf;
      int c1 = 0;
      for (int c = 1; c <= n; ++c) {
        if (used[c]) continue;
        const double slack = cost[static_cast<std::size_t>((r0 - 1) * n + (c - 1))] - u[r0] - v[c];
        if (slack < min_slack[c]) {
          min_slack[c] = slack;
          way[c] = c0;
        }
        if (min_slack[c] < delta) {
          delta = min_slack[c];
          c1 = c;
        }
      }
      for (int c = 0; c <= n; ++c) {
        if (used[c]) {
          u[owner[c]] += delta;
          v[c] -= delta;
        } else {
          min_slack[c] -= delta;
        }
      }
      c0 = c1;
    } while (owner[c0] != 0);
    do {  // flip the path back to the start
      const int c1 = way[c0];
      owner[c0] = owner[c1];
      c0 = c1;
    } while (c0 != 0);
  }
  for (int c = 1; c <= n; ++c) row_to_col[static_cast<std::size_t>(owner[c] - 1)] = c - 1;
  return true;
}

void MultiTargetTracker::reset() {
  tracks_.clear();
  counters_ = TrackerCounters{};
  next_id_ = 1;
  last_t_s_ = 0.0;
  have_time_ = false;
}

bool MultiTargetTracker::step(double t_s, Span<const BoundingBox> detections, TrackReports* out) {
  out->clear();
  if (!std::isfinite(t_s) || (have_time_ && !(t_s > last_t_s_))) {
    ++counters_.refused_frames;
    return false;
  }
  const double dt_s = have_time_ ? t_s - last_t_s_ : 0.0;
  last_t_s_ = t_s;
  have_time_ = true;
  ++counters_.frames;

  Detections dets;
  collect(detections, &dets);
  for (Track& t : tracks_) {
    t.filter.predict(dt_s);  // dt_s is finite and >= 0: cannot be refused
    t.updated = false;
    ++t.age_frames;
  }
  int track_to_det[cap::kMaxTracks];
  bool det_taken[cap::kMaxMotionClusters] = {};
  associate(dets, track_to_det);
  apply(t_s, dets, track_to_det, det_taken);
  run_lifecycle(t_s);
  give_birth(t_s, dets, det_taken);
  report(t_s, out);
  return true;
}

void MultiTargetTracker::collect(Span<const BoundingBox> detections, Detections* valid) {
  for (const BoundingBox& b : detections) {
    const BoxMeasurement z(0.5 * (static_cast<double>(b.min_x) + b.max_x), 0.5 * (static_cast<double>(b.min_y) + b.max_y),
                           static_cast<double>(b.width()), static_cast<double>(b.height()));
    if (!z.allFinite() || !(z(2) > 0.0) || !(z(3) > 0.0)) {
      ++counters_.rejected_detections;
      continue;
    }
    if (!valid->push_back(z)) ++counters_.dropped_detections;
  }
}

void MultiTargetTracker::associate(const Detections& dets, int* track_to_det) {
  const int nt = static_cast<int>(tracks_.size());
  const int nd = static_cast<int>(dets.size());
  const int n = nt > nd ? nt : nd;
  const double gate = config_.gate_chi2;
  // Reduced costs: d2 - gate for a gated pair (< 0, worth making), 0 for a
  // pair no gate admits and for the padding (as good as leaving both alone).
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const std::size_t k = static_cast<std::size_t>(r * n + c);
      cost_[k] = 0.0;
      fallback_[k] = 0;
      if (r >= nt || c >= nd) continue;
      const BoxKalman& f = tracks_[static_cast<std::size_t>(r)].filter;
      const BoxMeasurement& z = dets[static_cast<std::size_t>(c)];
      const double d2 = f.mahalanobis_squared(z);
      if (d2 >= 0.0 && d2 < gate) {
        cost_[k] = d2 - gate;
        continue;
      }
      if (!config_.fallback_enabled) continue;
      const BoxMeasurement predicted = f.state().head<4>();
      const double iou = box_iou(to_bounding_box(predicted), to_bounding_box(z));
      const double radius_px = config_.fallback_centre_radius_rel * std::sqrt(predicted(2) * predicted(3));
      const double dist_px = std::hypot(z(0) - predicted(0), z(1) - predicted(1));
      const double centre_score = radius_px > 0.0 && dist_px < radius_px ? 1.0 - dist_px / radius_px : 0.0;
      const double score = iou >= config_.fallback_min_iou ? std::fmax(iou, centre_score) : centre_score;
      if (score > 0.0) {
        cost_[k] = -0.5 * gate * score;
        fallback_[k] = 1;
      }
    }
  }
  int row_to_col[kMaxAssignmentSize];
  const std::size_t cells = static_cast<std::size_t>(n * n);
  if (!min_cost_assignment(Span<const double>(cost_, cells), n, Span<int>(row_to_col, kMaxAssignmentSize))) {
    for (int r = 0; r < nt; ++r) track_to_det[r] = -1;  // unreachable with finite config; every track misses
    return;
  }
  for (int r = 0; r < nt; ++r) {
    const int c = row_to_col[r];
    const bool real = c < nd && cost_[static_cast<std::size_t>(r * n + c)] < 0.0;
    track_to_det[r] = real ? c : -1;
    if (real && fallback_[static_cast<std::size_t>(r * n + c)] != 0) ++counters_.fallback_associations;
  }
}

void MultiTargetTracker::apply(double t_s, const Detections& dets, const int* track_to_det, bool* det_taken) {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    const int c = track_to_det[i];
    if (c >= 0 && t.filter.update(dets[static_cast<std::size_t>(c)])) {
      det_taken[c] = true;
      t.detection = dets[static_cast<std::size_t>(c)];
      t.updated = true;
      t.last_hit_t_s = t_s;
      ++t.hits;
      t.misses = 0;
    } else {
      ++t.misses;
    }
  }
}

bool MultiTargetTracker::confirmable(const Track& t, double t_s) const {
  return t.hits >= config_.confirm_hits && t_s - t.birth_t_s <= config_.confirm_window_s;
}

void MultiTargetTracker::run_lifecycle(double t_s) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    if (!t.confirmed && confirmable(t, t_s)) {
      t.confirmed = true;
      ++counters_.confirmations;
    }
    // A tentative track has its first confirm_window_s to earn M hits; a
    // confirmed one may coast max_coast_s after its last hit.
    const bool coasted_out = t_s - t.last_hit_t_s > config_.max_coast_s;
    const bool expired = t.confirmed ? coasted_out : t_s - t.birth_t_s > config_.confirm_window_s || coasted_out;
    if (expired) {
      ++counters_.deletions;
      continue;
    }
    if (kept != i) tracks_[kept] = t;
    ++kept;
  }
  tracks_.resize(kept);  // order, and so id order, is kept
}

void MultiTargetTracker::give_birth(double t_s, const Detections& dets, const bool* det_taken) {
  for (std::size_t c = 0; c < dets.size(); ++c) {
    if (det_taken[c]) continue;
    const BoundingBox box = to_bounding_box(dets[c]);
    bool fragment = false;
    for (const Track& t : tracks_) {
      if (t.updated && box_iou(box, to_bounding_box(t.filter.state().head<4>())) >= config_.birth_suppression_iou) {
        fragment = true;
        break;
      }
    }
    if (fragment) {
      ++counters_.suppressed_births;
      continue;
    }
    Track t;
    t.filter = BoxKalman(config_.filter);
    if (!t.filter.initialise(dets[c])) continue;  // collect() admitted only valid boxes
    t.detection = dets[c];
    t.id = next_id_;
    t.birth_t_s = t.last_hit_t_s = t_s;
    t.hits = 1;
    t.age_frames = 1;
    t.updated = true;
    if (!tracks_.push_back(t)) {
      ++counters_.refused_births;  // full table: the existing tracks are kept
      continue;
    }
    ++next_id_;
    ++counters_.births;
    Track& born = tracks_.back();
    if (confirmable(born, t_s)) {  // M = 1 confirms at birth
      born.confirmed = true;
      ++counters_.confirmations;
    }
  }
}

void MultiTargetTracker::report(double t_s, TrackReports* out) const {
  for (const Track& t : tracks_) {
    if (!t.confirmed) continue;
    const BoxState& x = t.filter.state();
    TrackReport r;
    r.id = t.id;
    r.cx_px = static_cast<float>(x(0));
    r.cy_px = static_cast<float>(x(1));
    r.w_px = static_cast<float>(x(2));
    r.h_px = static_cast<float>(x(3));
    r.vx_pxps = static_cast<float>(x(4));
    r.vy_pxps = static_cast<float>(x(5));
    r.expansion_rate_per_s = static_cast<float>(t.filter.expansion_rate_per_s());
    r.time_to_contact_s = static_cast<float>(t.filter.time_to_contact_s());
    const BoxCovariance& p = t.filter.covariance();
    r.centre_std_px = static_cast<float>(std::sqrt(0.5 * (p(0, 0) + p(1, 1))));
    r.hits = t.hits;
    r.misses = t.misses;
    r.age_frames = t.age_frames;
    r.age_s = static_cast<float>(t_s - t.birth_t_s);
    r.since_hit_s = static_cast<float>(t_s - t.last_hit_t_s);
    r.updated = t.updated;
    if (t.updated) {
      r.detected_cx_px = static_cast<float>(t.detection(0));
      r.detected_cy_px = static_cast<float>(t.detection(1));
      r.detected_w_px = static_cast<float>(t.detection(2));
      r.detected_h_px = static_cast<float>(t.detection(3));
    }
    out->push_back(r);  // cannot overflow: both hold cap::kMaxTracks
  }
}

}  // namespace loom
