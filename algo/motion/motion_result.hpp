// What the moving-object detector reports for one frame F_t (seed 001,
// section III.1): one box per moving region, and why the frame gave what it
// gave (docs/moving-obstacles.md, "Detection pipeline").
#pragma once
#include <cstddef>
#include <cstdint>

#include "algo/common/capacities.hpp"
#include "algo/common/geometry.hpp"
#include "algo/motion/homography.hpp"
#include "core/fixed_vector.hpp"

namespace loom {

// Why a frame gave the detections it gave.
enum class MotionFrameStatus : std::uint8_t {
  kOk,                  // detections computed (possibly none)
  kNotInitialised,      // init() was not called or failed
  kBadFrame,            // null view, or a size other than the one given at init
  kBadTimestamp,        // not finite or not after the previous frame's; frame ignored
  kWarmingUp,           // fewer than three frames so far: no B yet
  kTooFewCorners,       // F_{t-1} gave fewer corners than the fit needs
  kTooFewTracks,        // fewer LK tracks passed the forward-backward check
  kBackgroundFitFailed, // fit_homography_ransac failed (fit_status says how)
  kPreviousFitFailed,   // G_{t-1} is missing (last frame's fit failed): no B
};
const char* to_string(MotionFrameStatus status);

// One moving region in F_t.
struct MotionDetection {
  float x_px = 0, y_px = 0, w_px = 0, h_px = 0;  // box in F_t, top-left origin
  // Mean residual image motion of the cluster, L_t - g_t (the object's own
  // motion once the background's is removed), divided by the frame interval.
  float vx_pxps = 0, vy_pxps = 0;
  int point_count = 0;  // pruned points in the cluster
  // Mean ||D_t|| / sqrt(T) over the cluster (> 1): how clearly it moves
  // against the background.
  float score = 0;
  BoundingBox box() const { return BoundingBox{x_px, y_px, x_px + w_px, y_px + h_px}; }
};
using MotionDetections = FixedVector<MotionDetection, static_cast<std::size_t>(cap::kMaxMotionClusters)>;

struct MotionDiagnostics {
  MotionFrameStatus status = MotionFrameStatus::kNotInitialised;
  HomographyFitStatus fit_status = HomographyFitStatus::kTooFewPoints;  // of G_t
  int corners = 0;             // Shi-Tomasi corners on F_{t-1}
  int tracked = 0;             // passed LK and the forward-backward check
  int inliers = 0;             // of G_t
  double fit_rms_px = 0;       // RMS transfer error over them
  int candidates = 0;          // points on B_{t-1}
  int candidates_dropped = 0;  // beyond cap::kMaxMovingPoints (the weakest)
  // Beyond the LK budget of the points on B (moving_lk_points_per_frame),
  // left untracked (ChangedRegions::keep_within_budget: each region's
  // strongest kept first); 0 on a frame within the budget.
  int candidates_over_budget = 0;
  int candidates_over_region_cap = 0;  // not tracked: past their changed region's cap (moving_lk_points_per_region)
  int candidates_tracked = 0;  // passed LK forward (status, end inside the image)
  int candidates_checked = 0;  // of those, the ones the pruning needed the forward-backward check for
  int moving_points = 0;       // kept by the pruning test
  int clusters = 0;            // with at least min_cluster_points
  int clusters_dropped = 0;    // beyond cap::kMaxMotionClusters (the smallest)
  int clusters_incoherent = 0; // mean residual under min_cluster_mean_residual_px
  int clusters_thin = 0;       // shorter side under min_cluster_side_cells
  int changed_pixels = 0;      // of B_{t-1} above b_threshold
  int candidates_back_tracked = 0;  // also tracked back into F_{t-2} (two-interval test)
  // The ego-motion rules (ego_rules.hpp) on this frame.
  bool derotated = false;          // rule 1: corners started from the measured rotation
  bool epipolar = false;           // rule 2: a focus and the frame's noise across the lines
  double epipolar_noise_px = 0;    // sigma_n, the inliers' RMS residual across their lines
  int epipolar_static = 0;         // points on B on their epipolar lines: parallax, dropped (forward tracks)
  int epipolar_moving = 0;         // points on B across their lines beyond the noise (forward tracks)
};

}  // namespace loom
