// Seed 001, section III.1.b.ii-iii: the points on B tracked into F_t, and
// the pruning by motion difference. See moving_points.hpp.
#include "algo/motion/moving_points.hpp"

#include <algorithm>
#include <cmath>

namespace loom {

namespace {

// The three LK window classes of the points on B: min, midway (odd), max.
void window_classes(const MotionDetectorConfig& c, int classes[3]) {
  const int hi = c.moving_lk_window_px, lo = c.moving_lk_min_window_px;
  classes[0] = lo;
  classes[1] = ((lo + hi) / 2) | 1;
  classes[2] = hi;
}

}  // namespace

// The LK window of a point on B: the shorter side of its changed region,
// down to one of the three classes; a point on no region gets the largest.
int MovingPoints::window_for(int region_short_side_px) const {
  int classes[3];
  window_classes(*config_, classes);
  const int side = region_short_side_px;
  if (side < 0) return classes[2];
  return side >= classes[2] ? classes[2] : (side >= classes[1] ? classes[1] : classes[0]);
}

int MovingPoints::by_window(const ChangedRegions::Candidates& from, const FlowPyramid& a, const FlowPyramid& b,
                            LkTracker* lk, Point2f* to, std::uint8_t* ok, const Homography* guess, Pass pass) {
  const int n = static_cast<int>(from.size());
  int classes[3];
  window_classes(*config_, classes);
  const int levels = guess != nullptr ? config_->moving_lk_predicted_max_level : -1;
  int tracked = 0;
  for (int c = 0; c < 3; ++c) {
    if (c > 0 && classes[c] == classes[c - 1]) continue;
    int k = 0;
    for (int i = 0; i < n; ++i)
      if (window_[i] == classes[c]) {
        class_index_[k] = i;
        if (pass == Pass::kForward && guess != nullptr) class_guess_[k] = apply_homography(*guess, from[std::size_t(i)]);
        class_from_[k] = from[std::size_t(i)];
        if (pass == Pass::kCheck) {
          class_to_[k] = to[i];
          class_ok_[k] = ok[i];
        }
        ++k;
      }
    if (k == 0) continue;
    const double eigen = config_->moving_min_eigen_threshold;
    if (pass == Pass::kForward)
      tracked += lk->track_forward(a, b, class_from_, k, class_to_, class_ok_, eigen, classes[c],
                                   guess != nullptr ? class_guess_ : nullptr, levels);
    else
      tracked += lk->check_back(a, b, class_from_, class_to_, k, class_ok_, eigen, classes[c], guess != nullptr, levels);
    for (int j = 0; j < k; ++j) {
      to[class_index_[j]] = class_to_[j];
      ok[class_index_[j]] = class_ok_[j];
    }
  }
  return tracked;
}

void MovingPoints::measure(ChangedRegions* regions, const FrameRing& ring, const Homography& g_tm1,
                           const Homography& g_t, double fit_rms_px, LkTracker* lk, MotionDiagnostics* d,
                           const EgoRules* ego) {
  const ChangedRegions::Candidates& from = regions->candidates();
  const int n = static_cast<int>(from.size());
  for (int i = 0; i < n; ++i) window_[i] = window_for(regions->short_side_px(from[std::size_t(i)]));
  // b.ii: L_t by LK on the appearance images F_{t-1} -> F_t (and, for the
  // two-interval test, F_{t-1} -> F_{t-2}). Predicted, the search starts
  // where the background would have taken each point (G_t P_{t-1}) and
  // follows the object's own motion only.
  const bool predict = config_->moving_lk_predicted_max_level >= 0;
  const Homography* guess = predict ? &g_t : nullptr;
  d->candidates_tracked = by_window(from, ring.pyramid(1), ring.pyramid(0), lk, to_, ok_, guess, Pass::kForward);
  const bool two = config_->two_interval_difference && invert_homography(g_tm1, &g_back_);
  if (two) {
    by_window(from, ring.pyramid(1), ring.pyramid(2), lk, back_, back_ok_, nullptr, Pass::kForward);
    d->candidates_back_tracked = by_window(from, ring.pyramid(1), ring.pyramid(2), lk, back_, back_ok_, nullptr,
                                           Pass::kCheck);
  }
  // The forward-backward check only on the tracks the test would keep: one
  // it drops is dropped whether or not it is consistent, so the check runs
  // on the few and the pruning keeps what it would after checking every
  // track. The epipolar counters count the forward tracks here (before the
  // check; they are diagnostics, the kept points do not depend on them).
  // The check does not move L_t, so each point's outcome is judged once.
  const float t = threshold_px2(fit_rms_px);
  int needed = 0;
  for (int i = 0; i < n; ++i) {
    if (ok_[i] == 0) continue;
    outcome_[i] = judge(g_t, from[std::size_t(i)], to_[i], i, two, t, ego);
    d->epipolar_static += outcome_[i].counts_static ? 1 : 0;
    d->epipolar_moving += outcome_[i].counts_moving ? 1 : 0;
    ok_[i] = static_cast<std::uint8_t>(outcome_[i].keep);
    needed += ok_[i];
  }
  d->candidates_checked = needed;
  by_window(from, ring.pyramid(1), ring.pyramid(0), lk, to_, ok_, guess, Pass::kCheck);
  kept_.clear();
  for (int i = 0; i < n; ++i)
    if (ok_[i] != 0 && !kept_.push_back(outcome_[i].point)) break;
  d->moving_points = static_cast<int>(kept_.size());
}

float MovingPoints::threshold_px2(double fit_rms_px) const {
  const double noise = config_->difference_noise_sigmas * fit_rms_px;
  return static_cast<float>(std::max(config_->motion_difference_threshold_px2, noise * noise));
}

// b.iii for one point, from P_{t-1} = p to p + L_t = l: the counters it
// moves and whether it is kept.
MovingPoints::PruneOutcome MovingPoints::judge(const Homography& g_t, const Point2f& p, const Point2f& l, int i,
                                               bool two_interval, float t, const EgoRules* ego) const {
  PruneOutcome o;
  const Point2f g = apply_homography(g_t, p);
  float rx = l.x - g.x, ry = l.y - g.y;
  float d2 = rx * rx + ry * ry;
  // The epipolar test on the one-interval D_t (ego_rules.hpp, rule 2).
  const EpipolarVerdict verdict = ego != nullptr ? ego->classify(g, rx, ry) : EpipolarVerdict::kImageOnly;
  if (verdict == EpipolarVerdict::kStatic) {
    o.counts_static = d2 > t;  // the seed's test would have kept it
    return o;
  }
  o.counts_moving = verdict == EpipolarVerdict::kMoving;
  const bool across_line = verdict == EpipolarVerdict::kMoving && config_->epipolar_below_threshold;
  if (two_interval && back_ok_[i] != 0) {
    const Point2f gb = apply_homography(g_back_, p);
    const float bx = back_[i].x - gb.x, by = back_[i].y - gb.y;
    if (!(rx * -bx + ry * -by > 0.0f)) return o;  // the two intervals disagree
    rx = 0.5f * (rx - bx);
    ry = 0.5f * (ry - by);
    // ||D2||^2 = 4 |mean|^2 against ratio * T.
    d2 = 4.0f * (rx * rx + ry * ry) / static_cast<float>(config_->two_interval_variance_ratio);
  }
  o.keep = d2 > t || across_line;
  o.point = KeptPoint{p, l, rx, ry, std::sqrt(d2)};
  return o;
}

// b.iii: pruning, ||D_t||^2 = ||g_t - L_t||^2 > T; with two_interval, the
// displacement over t-2 .. t against the variance ratio times T where the
// backward track exists (MotionDetectorConfig::two_interval_difference).
// The kept residual is the mean per interval.
void MovingPoints::prune(const Homography& g_t, const Point2f* from, const Point2f* to, const std::uint8_t* ok, int n,
                         bool two_interval, double fit_rms_px, MotionDiagnostics* d, const EgoRules* ego) {
  kept_.clear();
  const float t = threshold_px2(fit_rms_px);
  for (int i = 0; i < n; ++i) {
    if (ok != nullptr && ok[i] == 0) continue;
    const PruneOutcome o = judge(g_t, from[i], to[i], i, two_interval, t, ego);
    if (o.counts_static) ++d->epipolar_static;
    if (o.counts_moving) ++d->epipolar_moving;
    if (!o.keep) continue;
    if (!kept_.push_back(o.point)) break;
  }
  d->moving_points = static_cast<int>(kept_.size());
}

}  // namespace loom
