// Moving-object detection from a moving camera: seed 001, section III.1
// (docs/moving-obstacles.md, "Detection pipeline"). Per frame F_t,
// process() runs the stages in order, each in its own file:
//  frame_ring         F_t at the processing level and its LK pyramid into
//                     the ring of F_t, F_{t-1}, F_{t-2};
//  background_motion  a.i   Shi-Tomasi corners c_{t-1} on F_{t-1};
//                     a.ii  their local motion M_t by pyramidal LK
//                           (lk_tracker), kept when ||M_t + (M_t)^-1|| is small;
//                     a.iii the background motion G_t, a homography fitted
//                           robustly to c_{t-1} -> c_t (homography.hpp);
//  changed_regions    b.i   B_{t-1} = 1/2 |F_{t-1} - G_{t-1} o F_{t-2}| + 1/2 |F_{t-1} - G_t^-1 o F_t|
//                           (background_subtraction.hpp);
//                     b.ii  the points P_{t-1} on B_{t-1}, and B's changed regions;
//  moving_points      b.ii  P_{t-1} tracked into F_t by LK on the
//                           appearance images (L_t);
//                     b.iii pruning: kept when ||D_t||^2 = ||g_t - L_t||^2 > T,
//                           g_t where G_t sends P_{t-1};
//  moving_clusters    the kept points clustered by spatial proximity, one
//                     box each;
//  ego_rules          with the frames' camera states (docs/ego-motion.md):
//                     a.ii's LK started from the measured rotation, and
//                     b.iii's epipolar test (a static point's parallax lies
//                     on its line through the focus of expansion). Without
//                     a state every step is the image-only one above.
// Each stage's file names its departures from the seed. This file's: a
// frame that cannot be used (a bad size, a time not after the last one,
// fewer than three frames, a failed background fit at this frame or the
// last) gives no detections and a status that says why
// (MotionFrameStatus), never detections from a stale or identity G.
// Memory: every image buffer (the frame ring and its pyramids, B and the
// warp scratch, the cell arrays) is carved from one ByteArena at init,
// sized by arena_bytes_needed(), the sum of the stages' bytes_needed();
// point arrays are fixed-size members of the stages. OpenCV's own scratch
// inside GFTT and LK is its business (counted by the observer).
// Deterministic; OpenCV is expected to run single-threaded
// (cv::setNumThreads(0), done by the application).
#pragma once
#include <cstddef>
#include <cstdint>

#include "algo/common/geometry.hpp"
#include "algo/motion/background_motion.hpp"
#include "algo/motion/changed_regions.hpp"
#include "algo/motion/ego_rules.hpp"
#include "algo/motion/frame_ring.hpp"
#include "algo/motion/homography.hpp"
#include "algo/motion/lk_tracker.hpp"
#include "algo/motion/motion_detector_config.hpp"
#include "algo/motion/motion_result.hpp"
#include "algo/motion/moving_clusters.hpp"
#include "algo/motion/moving_points.hpp"
#include "core/byte_arena.hpp"
#include "core/camera_state.hpp"
#include "core/foreign_call_observer.hpp"
#include "core/image_view.hpp"
#include "core/span.hpp"

namespace loom {

class MotionDetector {
 public:
  MotionDetector() = default;
  MotionDetector(const MotionDetector&) = delete;
  MotionDetector& operator=(const MotionDetector&) = delete;

  // Arena bytes init() takes for frames of width_px x height_px (0 when the
  // size or the config is unusable).
  static std::size_t arena_bytes_needed(const MotionDetectorConfig& config, int width_px, int height_px);

  // Carves the buffers, creates the OpenCV detector and reserves its output
  // (initialisation only). False when the size is outside 16 x 16 ..
  // cap::kMaxImageWidth_px x kMaxImageHeight_px, the config is invalid or
  // the arena has no room.
  bool init(const MotionDetectorConfig& config, int width_px, int height_px, ByteArena* arena);

  // One frame at time t_s (s). Clears and fills `out`; `diagnostics`
  // (nullable) says what happened. The frame is copied, the caller's
  // buffer may be reused at once. `camera`: the camera's state at the
  // frame's capture time (FrameRecord::camera); with this frame's and the
  // last frame's valid and config().camera set, the ego-motion rules run
  // (ego_rules.hpp); not valid (the default): the image-only detector.
  MotionFrameStatus process(const GreyImageView& frame, double t_s, MotionDetections* out,
                            MotionDiagnostics* diagnostics = nullptr, ForeignCallObserver* observer = nullptr,
                            const CameraState& camera = CameraState{});

  // Steps b.iii and the clustering alone, on given correspondences (in
  // pixels of the processing level; the boxes come out in input pixels)
  // P_{t-1} = from[i] -> L_t = to[i] under the background motion g_t, with
  // points joined by the link distance only (no B regions). For tests and
  // for callers with their own tracks; uses the detector's scratch, so it
  // needs init(). Returns the number of detections.
  int prune_and_cluster(Span<const Point2f> from, Span<const Point2f> to, const Homography& g_t, double dt_s,
                        MotionDetections* out, MotionDiagnostics* diagnostics = nullptr);

  // Forgets the history (the next frame starts a warm-up); keeps the buffers.
  void reset();

  const MotionDetectorConfig& config() const { return config_; }
  bool initialised() const { return initialised_; }
  // G_t of the last frame (identity unless its fit succeeded), in pixels of
  // the processing level (input pixels scaled by 2^-processing_level()).
  const Homography& background_motion() const { return background_.current(); }
  // B_{t-1} of the last frame with status kOk (for pictures and tests), at
  // the processing level.
  GreyImageView background_subtracted_image() const { return regions_.image(); }
  int processing_level() const { return geometry_.level; }
  // Evidence of motion under a box (input pixels, F_t; e.g. a coasting
  // track's prediction): the share of its pixels where this frame's
  // B_{t-1} exceeds b_threshold, in [0, 1]. B describes F_{t-1}, so the
  // box is read one frame early, which is within a pixel or two for the
  // objects this detects. -1 when this frame computed no B (warm-up, a
  // failed fit): no evidence either way. 0 for a box outside the image.
  double changed_fraction(const BoundingBox& box_input_px) const;
  // OpenCV pyramid levels that were not built in the arena (should stay 0).
  std::uint32_t pyramid_reallocations() const { return ring_.reallocations(); }
  // Frames whose predicted background LK failed and were tracked again in full.
  std::uint32_t prediction_fallbacks() const { return background_.prediction_fallbacks(); }
  // Frames with more candidate points on B than the LK budget
  // (moving_lk_points_per_frame; MotionDiagnostics::candidates_over_budget).
  std::uint32_t over_budget_frames() const { return over_budget_frames_; }

 private:
  MotionDetectorConfig config_{};
  bool initialised_ = false;
  ProcessingGeometry geometry_{};
  int frames_seen_ = 0;
  double last_t_s_ = 0;
  std::uint32_t over_budget_frames_ = 0;
  // The stages, in the order process() runs them; lk_ is shared by the two
  // that track points.
  FrameRing ring_;
  LkTracker lk_;
  BackgroundMotion background_;
  ChangedRegions regions_;
  MovingPoints points_;
  MovingClusters clusters_;
  EgoRules ego_;  // the vehicle's motion between F_{t-1} and F_t, when the frames carry it
};

}  // namespace loom
