// Seed 001, section III.1.a: corners, their LK flow and the background
// homography G_t. See background_motion.hpp.
#include "algo/motion/background_motion.hpp"

#include <algorithm>

namespace loom {

bool BackgroundMotion::init(const MotionDetectorConfig* config, int width_px) {
  config_ = config;
  // The corners are found on pyramid level corner_detection_level, so
  // their spacing is scaled to it.
  const double scale = 1.0 / double(1 << config->corner_detection_level);
  gftt_ = cv::GFTTDetector::create(config->max_corners, config->corner_quality,
                                   config->corner_min_distance_fraction_of_width * width_px * scale,
                                   config->corner_block_px, false, 0.04);
  if (gftt_.empty()) return false;
  // GFTT gives at most max_corners; the reserve keeps detect() off the heap.
  keypoints_.reserve(std::size_t(config->max_corners) + 16);
  reset();
  return true;
}

void BackgroundMotion::reset() {
  have_g_tm1_ = have_g_t_ = false;
  g_tm1_ = g_t_ = Homography{};
  last_inlier_share_ = 1.0;
}

void BackgroundMotion::advance() {
  have_g_tm1_ = have_g_t_;
  g_tm1_ = g_t_;
  have_g_t_ = false;
  g_t_ = Homography{};
}

MotionFrameStatus BackgroundMotion::estimate(const FlowPyramid& prev, const FlowPyramid& cur, LkTracker* lk,
                                             ForeignCallObserver* observer, MotionDiagnostics* d,
                                             const EgoRules* ego) {
  const MotionDetectorConfig& config = *config_;
  // a.i: Shi-Tomasi corners on F_{t-1}.
  // On pyramid level corner_detection_level (the pyramid's own at most);
  // OpenCV's pyramid samples level l + 1 at the even pixels of level l, so
  // a corner at x there is at 2^l x on the base.
  keypoints_.clear();
  const int level = std::min(config.corner_detection_level, prev.levels);
  const std::size_t step = prev.derivatives ? 2 : 1;
  {
    ForeignCallScope scope(observer);
    gftt_->detect(prev.mats[step * std::size_t(level)], keypoints_);
  }
  const float scale = static_cast<float>(1 << level);
  corners_.clear();
  for (const cv::KeyPoint& k : keypoints_)
    if (!corners_.push_back(Point2f{k.pt.x * scale, k.pt.y * scale})) break;
  d->corners = static_cast<int>(corners_.size());
  if (d->corners < config.fit.min_inliers) return MotionFrameStatus::kTooFewCorners;
  // a.ii: LK with the bi-directional check.
  const int n = d->corners;
  corner_tracks_.resize(std::size_t(n));
  corner_ok_.resize(std::size_t(n));
  // Predicted starts (ego_rules.hpp, rule 1, with the camera's states;
  // else MotionDetectorConfig::lk_predicted_max_level): G_{t-1} with the
  // measured change of rotation over ego_derotated_max_level levels; without
  // G_{t-1}, the measured rotation alone over every level (the translation's
  // flow is not known yet); without a state, G_{t-1} alone.
  Homography change;
  const bool derotating = ego != nullptr && ego->derotates() && config.ego_derotated_max_level >= 0;
  const bool corrected = derotating && have_g_tm1_ && ego->rotation_change(&change);
  const bool rotation_only = derotating && !corrected;
  const bool predict = corrected || rotation_only || (have_g_tm1_ && config.lk_predicted_max_level >= 0);
  int levels = config.lk_predicted_max_level;
  if (corrected) {
    const Homography g = compose(change, g_tm1_);
    for (int i = 0; i < n; ++i) corner_guess_[i] = apply_homography(g, corners_[std::size_t(i)]);
    levels = config.ego_derotated_max_level;
  } else if (rotation_only) {
    for (int i = 0; i < n; ++i)
      if (!ego->predict(corners_[std::size_t(i)], &corner_guess_[i])) corner_guess_[i] = corners_[std::size_t(i)];
    levels = config.lk_max_level;
  } else if (predict) {
    for (int i = 0; i < n; ++i) corner_guess_[i] = apply_homography(g_tm1_, corners_[std::size_t(i)]);
  }
  d->tracked = lk->track(prev, cur, corners_.data(), n, corner_tracks_.data(), corner_ok_.data(),
                         config.lk_min_eigen_threshold, config.lk_window_px, predict ? corner_guess_ : nullptr,
                         predict ? levels : -1);
  MotionFrameStatus status = fit_tracked_corners(d);
  // The share of the corners that are inliers of G is the scene's share of
  // background corners, which changes little in one frame period; a wrong
  // prediction drops it at once (corners lost or one texture period off).
  // So the predicted fit fails when its share falls under
  // prediction_fallback_inlier_ratio of the last fit's (the frame G_{t-1}
  // came from; without one, of all the corners). A near obstacle over half
  // of the image keeps the share near one half frame after frame: against
  // a fixed half every such frame was tracked twice for the same G.
  const double reference = have_g_tm1_ ? last_inlier_share_ : 1.0;
  const double share = n > 0 ? double(d->inliers) / double(n) : 0.0;
  if (predict && (status != MotionFrameStatus::kOk || share < config.prediction_fallback_inlier_ratio * reference)) {
    // The camera's motion changed more than the shallow search follows (a
    // right prediction leaves most corners on the background, inliers of
    // G_t; a wrong one leaves them on a wrong texture period or lost): the
    // seed's full search, from the unmoved corners.
    ++prediction_fallbacks_;
    d->tracked = lk->track(prev, cur, corners_.data(), n, corner_tracks_.data(), corner_ok_.data(),
                           config.lk_min_eigen_threshold, config.lk_window_px);
    status = fit_tracked_corners(d);
  }
  if (status == MotionFrameStatus::kOk) last_inlier_share_ = double(d->inliers) / double(n);
  return status;
}

// a.iii on the corners tracked by a.ii.
MotionFrameStatus BackgroundMotion::fit_tracked_corners(MotionDiagnostics* d) {
  const int n = d->corners;
  if (d->tracked < config_->fit.min_inliers) return MotionFrameStatus::kTooFewTracks;
  fit_src_.clear();
  fit_dst_.clear();
  for (int i = 0; i < n; ++i) {
    if (corner_ok_[std::size_t(i)] == 0) continue;
    fit_src_.push_back(corners_[std::size_t(i)]);
    fit_dst_.push_back(corner_tracks_[std::size_t(i)]);
  }
  // a.iii: G_t.
  inlier_mask_.resize(fit_src_.size());
  const HomographyFitResult fit =
      fit_homography_ransac(fit_src_.span(), fit_dst_.span(), config_->fit, inlier_mask_.span());
  d->fit_status = fit.status;
  d->inliers = fit.inliers;
  d->fit_rms_px = fit.rms_error_px;
  last_fit_rms_px_ = fit.rms_error_px;
  if (!fit.ok()) return MotionFrameStatus::kBackgroundFitFailed;
  g_t_ = fit.H;
  have_g_t_ = true;
  return MotionFrameStatus::kOk;
}

}  // namespace loom
