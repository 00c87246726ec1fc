// Seed 001, section III.1 (moving-object detection): the pipeline of the
// stages, with the ego-motion rules of ego_rules.hpp when the frames carry
// the camera's state. See motion_detector.hpp for the order and the files.
#include "algo/motion/motion_detector.hpp"

#include <algorithm>
#include <cmath>

namespace loom {

const char* to_string(MotionFrameStatus status) {
  switch (status) {
    case MotionFrameStatus::kOk: return "ok";
    case MotionFrameStatus::kNotInitialised: return "not_initialised";
    case MotionFrameStatus::kBadFrame: return "bad_frame";
    case MotionFrameStatus::kBadTimestamp: return "bad_timestamp";
    case MotionFrameStatus::kWarmingUp: return "warming_up";
    case MotionFrameStatus::kTooFewCorners: return "too_few_corners";
    case MotionFrameStatus::kTooFewTracks: return "too_few_tracks";
    case MotionFrameStatus::kBackgroundFitFailed: return "background_fit_failed";
    case MotionFrameStatus::kPreviousFitFailed: return "previous_fit_failed";
  }
  return "?";
}

namespace {

constexpr int kMinSide_px = 16;

bool config_valid(const MotionDetectorConfig& c) {
  return c.max_corners >= 8 && c.processing_max_width_px >= 16 && c.corner_quality > 0 && c.corner_quality < 1 &&
         c.corner_min_distance_fraction_of_width >= 0 && c.corner_block_px >= 3 && c.lk_window_px >= 5 &&
         c.lk_max_level >= 0 && c.lk_max_level <= 7 && c.lk_max_iterations >= 1 && c.lk_epsilon_px > 0 &&
         c.forward_backward_max_px > 0 && c.lk_min_eigen_threshold >= 0 && c.moving_min_eigen_threshold >= 0 && c.b_threshold >= 1 && c.b_threshold <= 254 &&
         c.candidate_cell_fraction_of_width > 0 && c.motion_difference_threshold_px2 >= 0 &&
         c.cluster_link_fraction_of_width > 0 && c.min_cluster_points >= 1 && c.min_cluster_side_cells >= 0 && c.moving_lk_window_px >= 5 &&
         c.moving_lk_window_px <= c.lk_window_px && c.moving_lk_min_window_px >= 5 &&
         c.moving_lk_min_window_px <= c.moving_lk_window_px && c.two_interval_variance_ratio >= 1 && c.min_cluster_mean_residual_px >= 0 && c.changed_cell_min_fraction >= 0 && c.changed_cell_min_fraction <= 1 &&
         c.fit.min_inliers >= 4 && c.camera.fx_px >= 0 && c.camera.fy_px >= 0 && c.ego_derotated_max_level >= -1 &&
         c.ego_derotated_max_level <= 7 && c.epipolar_noise_sigmas > 0 && c.ego_velocity_noise_mps >= 0 &&
         c.epipolar_max_direction_sigma_rad > 0 && c.prediction_fallback_inlier_ratio >= 0 &&
         c.prediction_fallback_inlier_ratio <= 1 && c.moving_lk_points_per_frame >= 1 && c.moving_lk_points_per_region >= 0 && c.corner_detection_level >= 0 && c.corner_detection_level <= 3;
}

bool size_valid(int w, int h) {
  return w >= kMinSide_px && h >= kMinSide_px && w <= cap::kMaxImageWidth_px && h <= cap::kMaxImageHeight_px;
}

// The config the detector runs with: the corners clamped to the capacity,
// the LK windows made odd. The arena is sized for this one (an even window
// grows by one pixel, and with it every pyramid's border).
MotionDetectorConfig normalised(const MotionDetectorConfig& config) {
  MotionDetectorConfig c = config;
  c.max_corners = std::min(config.max_corners, cap::kMaxFlowPoints);
  if (c.lk_window_px % 2 == 0) ++c.lk_window_px;
  if (c.moving_lk_window_px % 2 == 0) ++c.moving_lk_window_px;
  if (c.moving_lk_min_window_px % 2 == 0) ++c.moving_lk_min_window_px;
  return c;
}

}  // namespace

std::size_t MotionDetector::arena_bytes_needed(const MotionDetectorConfig& config, int width_px, int height_px) {
  if (!config_valid(config) || !size_valid(width_px, height_px)) return 0;
  const MotionDetectorConfig c = normalised(config);
  const ProcessingGeometry g = processing_geometry(c, width_px, height_px);
  return FrameRing::bytes_needed(g, c.lk_window_px) + ChangedRegions::bytes_needed(g) + MovingClusters::bytes_needed(g);
}

bool MotionDetector::init(const MotionDetectorConfig& config, int width_px, int height_px, ByteArena* arena) {
  initialised_ = false;
  if (arena == nullptr || !config_valid(config) || !size_valid(width_px, height_px)) return false;
  config_ = normalised(config);
  geometry_ = processing_geometry(config_, width_px, height_px);
  if (!ring_.init(geometry_, config_.lk_window_px, arena)) return false;
  lk_.init(config_, geometry_.width_px, geometry_.height_px, geometry_.lk_levels);
  if (!background_.init(&config_, geometry_.width_px)) return false;
  if (!regions_.init(config_, geometry_, arena)) return false;
  points_.init(&config_);
  ego_.init(&config_, geometry_);
  if (!clusters_.init(&config_, geometry_, arena)) return false;
  reset();
  initialised_ = true;
  return true;
}

void MotionDetector::reset() {
  frames_seen_ = 0;
  last_t_s_ = 0;
  ring_.reset();
  background_.reset();
  ego_.reset();
  regions_.mark_stale();
}

MotionFrameStatus MotionDetector::process(const GreyImageView& frame, double t_s, MotionDetections* out,
                                          MotionDiagnostics* diagnostics, ForeignCallObserver* observer,
                                          const CameraState& camera) {
  MotionDiagnostics local;
  MotionDiagnostics* d = diagnostics != nullptr ? diagnostics : &local;
  *d = MotionDiagnostics{};
  regions_.mark_stale();
  if (out != nullptr) out->clear();
  auto finish = [&](MotionFrameStatus s) {
    d->status = s;
    return s;
  };
  lk_.set_observer(observer);
  if (!initialised_ || out == nullptr) return finish(MotionFrameStatus::kNotInitialised);
  if (!frame.valid() || frame.width_px != geometry_.input_width_px || frame.height_px != geometry_.input_height_px)
    return finish(MotionFrameStatus::kBadFrame);
  if (!std::isfinite(t_s) || (frames_seen_ > 0 && !(t_s > last_t_s_))) return finish(MotionFrameStatus::kBadTimestamp);
  const double dt_s = frames_seen_ > 0 ? t_s - last_t_s_ : 0.0;
  last_t_s_ = t_s;

  // History: F_t and its pyramid into the ring; the last G_t becomes G_{t-1}.
  ring_.push(frame, observer);
  ego_.push(camera);  // with F_{t-1}'s state: this frame's ego-motion (ego_rules.hpp)
  background_.advance();
  ++frames_seen_;
  if (frames_seen_ < 2) return finish(MotionFrameStatus::kWarmingUp);

  // a.i-a.iii: G_t.
  d->derotated = ego_.derotates();
  const MotionFrameStatus status = background_.estimate(ring_.pyramid(1), ring_.pyramid(0), &lk_, observer, d, &ego_);
  if (status != MotionFrameStatus::kOk) return finish(status);
  // The frame's noise across the epipolar lines, from G_t's inliers (rule 2).
  ego_.measure_noise(background_.current(), background_.fit_source(), background_.fit_destination(),
                     background_.fit_inliers(), background_.fit_pairs());
  d->epipolar = ego_.has_focus();
  d->epipolar_noise_px = ego_.noise_px();
  if (frames_seen_ < 3) return finish(MotionFrameStatus::kWarmingUp);
  if (!background_.have_previous()) return finish(MotionFrameStatus::kPreviousFitFailed);

  // b.i: B_{t-1}.
  if (!regions_.subtract(ring_.frame(2), ring_.frame(1), ring_.frame(0), background_.previous(), background_.current()))
    return finish(MotionFrameStatus::kPreviousFitFailed);  // G_{t-1} singular: no usable B
  // b.ii: the points on B and its changed regions.
  regions_.find(d);
  if (regions_.candidates().empty()) return finish(MotionFrameStatus::kOk);
  // b.ii-iii: their LK into F_t, the pruning; then the clusters and boxes.
  points_.measure(&regions_, ring_, background_.previous(), background_.current(), background_.fit_rms_px(), &lk_, d,
                  &ego_);
  if (d->candidates_over_budget > 0) ++over_budget_frames_;
  clusters_.cluster(points_.kept(), &regions_, dt_s, d, out);
  return finish(MotionFrameStatus::kOk);
}

int MotionDetector::prune_and_cluster(Span<const Point2f> from, Span<const Point2f> to, const Homography& g_t,
                                      double dt_s, MotionDetections* out, MotionDiagnostics* diagnostics) {
  MotionDiagnostics local;
  MotionDiagnostics* d = diagnostics != nullptr ? diagnostics : &local;
  *d = MotionDiagnostics{};
  if (out == nullptr) return 0;
  out->clear();
  if (!initialised_ || from.size() != to.size()) return 0;
  const int n = static_cast<int>(std::min<std::size_t>(from.size(), std::size_t(cap::kMaxMovingPoints)));
  d->candidates = static_cast<int>(from.size());
  d->candidates_dropped = static_cast<int>(from.size()) - n;
  points_.prune(g_t, from.data(), to.data(), nullptr, n, false, background_.fit_rms_px(), d);
  clusters_.cluster(points_.kept(), nullptr, dt_s, d, out);
  d->status = MotionFrameStatus::kOk;
  return static_cast<int>(out->size());
}

double MotionDetector::changed_fraction(const BoundingBox& box_input_px) const {
  if (!initialised_) return -1.0;
  return regions_.changed_fraction(box_input_px);
}

}  // namespace loom
