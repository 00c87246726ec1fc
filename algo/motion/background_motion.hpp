// Background motion estimation, seed 001, section III.1.a ("ego-motion
// compensation"), F_{t-1} -> F_t:
//  a.i   Shi-Tomasi corners c_{t-1} on F_{t-1}, Q(s) = min{lambda_1, lambda_2}
//        (cv::GFTTDetector, at most max_corners, spaced);
//  a.ii  their local motion M_t by pyramidal Lucas-Kanade with the
//        bi-directional check (lk_tracker.hpp), c_t = c_{t-1} + M_t;
//  a.iii the background motion G_t = argmin_G sum ||c_t - G o c_{t-1}||^2,
//        a homography (the seed's perspective model) fitted robustly to
//        c_{t-1} -> c_t (fit_homography_ransac, homography.hpp).
// G_t of this frame becomes G_{t-1} of the next (advance()), so B (b.i)
// has both.
// Departures from the seed, and why:
//  - The fit is RANSAC, then least squares (Levenberg-Marquardt) on the
//    inliers only, with an inlier threshold of 1 px
//    (MotionDetectorConfig::fit): the moving objects' own corners would
//    pull a plain least-squares G towards them (docs/moving-obstacles.md,
//    "Departures from the seed, and why").
//  - Predicted starts, for time: with a G_{t-1}, each corner's LK starts at
//    G_{t-1}(c_{t-1}) over lk_predicted_max_level levels; when the share of
//    the corners that are inliers of G_t falls under half of the last
//    fit's (prediction_fallback_inlier_ratio), or the fit fails, the frame is
//    tracked again with the seed's full search from the unmoved corners,
//    and prediction_fallbacks() counts it (docs/moving-obstacles.md,
//    "Predicted starts").
//  - Derotated starts (ego_rules.hpp, rule 1): with a valid pair of camera
//    states each corner starts at G_{t-1}'s prediction corrected by the
//    measured change of rotation (or, without G_{t-1}, where the measured
//    rotation sends it), over ego_derotated_max_level levels, with the same
//    fallback to the full search; without a state, G_{t-1}'s prediction
//    as above.
//  - A failed background fit (too few corners, tracks or inliers) is a
//    status, not a stale or identity G: the detector then gives no
//    detections for that frame and the next (B needs G_{t-1} and G_t).
//    Using an identity or stale G would report the whole moving background
//    as obstacles.
// Memory: the corner and track arrays are fixed members; GFTT's keypoint
// vector is reserved at init. OpenCV's own scratch inside GFTT and LK is
// its business (counted by the observer).
#pragma once
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

#include "algo/common/capacities.hpp"
#include "algo/common/geometry.hpp"
#include "algo/motion/homography.hpp"
#include "algo/motion/ego_rules.hpp"
#include "algo/motion/lk_tracker.hpp"
#include "algo/motion/motion_detector_config.hpp"
#include "algo/motion/motion_result.hpp"
#include "core/fixed_vector.hpp"
#include "core/foreign_call_observer.hpp"

namespace loom {

class BackgroundMotion {
 public:
  // Creates the corner detector for frames width_px wide and reserves its
  // output (initialisation only). `config` must outlive this object.
  bool init(const MotionDetectorConfig* config, int width_px);
  // Forgets G_t and G_{t-1}.
  void reset();
  // A new frame: the last frame's G_t becomes G_{t-1}, and G_t is unknown.
  void advance();

  // a.i-a.iii from the pyramids of F_{t-1} and F_t: G_t, or the status
  // that says why there is none; fills the corner and fit counts of `d`.
  // `ego` (nullable): this frame's ego-motion, for derotated starts.
  MotionFrameStatus estimate(const FlowPyramid& prev, const FlowPyramid& cur, LkTracker* lk,
                             ForeignCallObserver* observer, MotionDiagnostics* d, const EgoRules* ego = nullptr);

  bool have_current() const { return have_g_t_; }
  bool have_previous() const { return have_g_tm1_; }
  // G_t (identity unless this frame's fit succeeded) and G_{t-1}.
  const Homography& current() const { return g_t_; }
  const Homography& previous() const { return g_tm1_; }
  // RMS transfer error of the last fit over its inliers (px).
  double fit_rms_px() const { return last_fit_rms_px_; }
  // Frames whose predicted LK failed and were tracked again in full.
  std::uint32_t prediction_fallbacks() const { return prediction_fallbacks_; }
  // The pairs of the last fit and its inlier mask (for the frame's noise).
  const Point2f* fit_source() const { return fit_src_.data(); }
  const Point2f* fit_destination() const { return fit_dst_.data(); }
  const std::uint8_t* fit_inliers() const { return inlier_mask_.data(); }
  int fit_pairs() const { return static_cast<int>(fit_src_.size()); }

 private:
  using FlowPoints = FixedVector<Point2f, static_cast<std::size_t>(cap::kMaxFlowPoints)>;
  using FlowFlags = FixedVector<std::uint8_t, static_cast<std::size_t>(cap::kMaxFlowPoints)>;

  MotionFrameStatus fit_tracked_corners(MotionDiagnostics* d);

  const MotionDetectorConfig* config_ = nullptr;
  cv::Ptr<cv::GFTTDetector> gftt_;
  std::vector<cv::KeyPoint> keypoints_;  // reserved at init
  FlowPoints corners_, corner_tracks_;   // c_{t-1}, c_t
  FlowFlags corner_ok_, inlier_mask_;
  FlowPoints fit_src_, fit_dst_;                      // the tracked pairs handed to the fit
  Point2f corner_guess_[cap::kMaxFlowPoints] = {};  // G_{t-1}(c_{t-1}): predicted starts
  bool have_g_tm1_ = false, have_g_t_ = false;
  Homography g_tm1_, g_t_;
  double last_fit_rms_px_ = 0;
  double last_inlier_share_ = 1.0;  // inliers / corners of the last fit that succeeded
  std::uint32_t prediction_fallbacks_ = 0;
};

}  // namespace loom
