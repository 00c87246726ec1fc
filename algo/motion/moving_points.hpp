// The points on moving objects and the pruning, seed 001, section III.1:
//  b.ii  each point P_{t-1} on B_{t-1} (changed_regions.hpp), carried to the
//        appearance image F_{t-1}, tracked into F_t by Lucas-Kanade
//        (lk_tracker.hpp): L_t, the point's local motion;
//  b.iii pruning by motion difference: D_t = g_t - L_t, g_t where the
//        background motion G_t sends P_{t-1}; the point is kept when
//        ||D_t||^2 > T (motion_difference_threshold_px2).
// Departures from the seed, and why:
//  - The points on B get the same forward-backward check as the background
//    corners (the seed applies it to a.ii only): on a low-texture pixel LK
//    converges anywhere, and a wrong L_t would pass the pruning test. It
//    runs only on the tracks the pruning test would keep: one it drops is
//    dropped either way, so the kept points are those of checking every
//    track, for the backward pass of the few (docs/moving-obstacles.md,
//    "An LK budget"). The epipolar counters (diagnostics) then count
//    forward tracks, before the check.
//  - The LK window of a point is the shorter side of its changed region of
//    B, in three classes from moving_lk_min_window_px to moving_lk_window_px
//    (a small drone's window is then mostly object; a point on no region
//    gets the largest): one tracking pass per class.
//  - T from the frame's own noise (difference_noise_sigmas, off by
//    default): T_frame = max(T, (z rms)^2), rms the background fit's.
//  - Over two intervals (two_interval_difference, off by default): P_{t-1}
//    is also tracked back into F_{t-2}, and where that track exists the
//    test is on the displacement over t-2 .. t against the variance ratio
//    times T, both intervals moving the same way.
//  - The epipolar test (ego_rules.hpp, rule 2; with a focus of expansion):
//    a point whose D_t lies on its epipolar line within the frame's noise
//    (and not inward) is a static point's parallax and is dropped; with
//    epipolar_below_threshold one across its line is kept under T too.
//  - Predicted starts at G_t(P_{t-1}) (moving_lk_predicted_max_level, off
//    by default: it gave false tracks over a static scene).
// (MotionDetectorConfig holds each parameter's evidence.)
#pragma once
#include <cstddef>
#include <cstdint>

#include "algo/common/capacities.hpp"
#include "algo/common/geometry.hpp"
#include "algo/motion/changed_regions.hpp"
#include "algo/motion/ego_rules.hpp"
#include "algo/motion/frame_ring.hpp"
#include "algo/motion/homography.hpp"
#include "algo/motion/lk_tracker.hpp"
#include "algo/motion/motion_detector_config.hpp"
#include "algo/motion/motion_result.hpp"
#include "core/fixed_vector.hpp"

namespace loom {

// A point kept by the pruning test (b.iii).
struct KeptPoint {
  Point2f from;                         // P_{t-1}, in F_{t-1}
  Point2f to;                           // P_{t-1} + L_t, in F_t
  float residual_x = 0, residual_y = 0;  // L_t - g_t (per interval with the two-interval test)
  float difference = 0;                  // ||D_t|| (scaled like the test with two intervals)
};
using KeptPoints = FixedVector<KeptPoint, static_cast<std::size_t>(cap::kMaxMovingPoints)>;

class MovingPoints {
 public:
  // `config` must outlive this object.
  void init(const MotionDetectorConfig* config) { config_ = config; }

  // b.ii and b.iii on the candidates of `regions` (after ChangedRegions::find):
  // their LK from F_{t-1} into F_t (and, for the two-interval test, into
  // F_{t-2}) on the ring's pyramids, then the pruning under G_t; fills the
  // tracked and moving-point counts of `d`. `ego` (nullable): this frame's
  // epipolar test.
  void measure(ChangedRegions* regions, const FrameRing& ring, const Homography& g_tm1, const Homography& g_t,
               double fit_rms_px, LkTracker* lk, MotionDiagnostics* d, const EgoRules* ego = nullptr);

  // b.iii alone on n correspondences from[i] -> to[i] (ok: nullable, the
  // ones to test); two_interval reads the backward tracks of the last
  // measure(). fit_rms_px: the background fit's, for difference_noise_sigmas.
  void prune(const Homography& g_t, const Point2f* from, const Point2f* to, const std::uint8_t* ok, int n,
             bool two_interval, double fit_rms_px, MotionDiagnostics* d, const EgoRules* ego = nullptr);

  const KeptPoints& kept() const { return kept_; }

 private:
  static constexpr std::size_t kPoints = static_cast<std::size_t>(cap::kMaxMovingPoints);
  int window_for(int region_short_side_px) const;
  // One LK pass over the candidates from pyramid a to b, one call per
  // window class: kForward writes to[] and ok[] (LkTracker::track_forward),
  // kCheck checks the tracks whose ok[] is set (LkTracker::check_back).
  // `guess` (nullable): the homography whose image of each point is its
  // predicted start (kCheck: the backward search then starts at the point).
  // Returns how many ok[] the pass leaves set.
  enum class Pass { kForward, kCheck };
  int by_window(const ChangedRegions::Candidates& from, const FlowPyramid& a, const FlowPyramid& b, LkTracker* lk,
                Point2f* to, std::uint8_t* ok, const Homography* guess, Pass pass);
  // What b.iii does with one point if its track is kept: the counters it
  // moves and whether, and as what, it is kept (the two-interval test reads
  // back_ and back_ok_ of point i).
  struct PruneOutcome {
    bool counts_static = false;  // MotionDiagnostics::epipolar_static
    bool counts_moving = false;  // MotionDiagnostics::epipolar_moving
    bool keep = false;
    KeptPoint point;
  };
  PruneOutcome judge(const Homography& g_t, const Point2f& p, const Point2f& l, int i, bool two_interval, float t,
                     const EgoRules* ego) const;
  // T of this frame (px^2): the configured one, or the fit's noise.
  float threshold_px2(double fit_rms_px) const;

  const MotionDetectorConfig* config_ = nullptr;
  // Per candidate: the LK window, L_t's end in F_t, L_{t-2}'s end in F_{t-2}.
  int window_[kPoints] = {};
  Point2f to_[kPoints] = {};
  std::uint8_t ok_[kPoints] = {};
  Point2f back_[kPoints] = {};  // L_{t-2}: P_{t-1} tracked back into F_{t-2}
  std::uint8_t back_ok_[kPoints] = {};
  Homography g_back_;  // G_{t-1}^-1: F_{t-1} -> F_{t-2}
  // Gather scratch of one window class.
  Point2f class_from_[kPoints] = {}, class_to_[kPoints] = {}, class_guess_[kPoints] = {};
  std::uint8_t class_ok_[kPoints] = {};
  int class_index_[kPoints] = {};
  PruneOutcome outcome_[kPoints] = {};  // measure()'s outcome of each forward track
  KeptPoints kept_;
};

}  // namespace loom
