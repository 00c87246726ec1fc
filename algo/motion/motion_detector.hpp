// Moving-object detection from a moving camera: seed 001, section III.1
// (docs/moving-obstacles.md, "Detection pipeline"). Per frame F_t:
//  a.i   Shi-Tomasi corners c_{t-1} on F_{t-1} (cv::GFTTDetector);
//  a.ii  their local motion M_t by pyramidal Lucas-Kanade F_{t-1} -> F_t,
//        kept when the bi-directional check ||M_t + (M_t)^-1|| is small;
//  a.iii the background motion G_t, a homography fitted robustly to
//        c_{t-1} -> c_t (algo/motion/homography.hpp);
//  b.i   B_{t-1} = 1/2 |F_{t-1} - G_{t-1} o F_{t-2}| + 1/2 |F_{t-1} - G_t^-1 o F_t|
//        (algo/motion/background_subtraction.hpp);
//  b.ii  corner points P_{t-1} on B_{t-1}, carried to F_{t-1} and tracked
//        into F_t by Lucas-Kanade on the appearance images (L_t);
//  b.iii pruning: a point is kept when ||D_t||^2 = ||g_t - L_t||^2 > T, with
//        g_t where G_t sends P_{t-1};
//  then  the kept points clustered by spatial proximity, one box each.
//
// Departures from the seed, and why:
//  - Points on B are the strongest pixel of each small cell of B above a
//    threshold (a grid non-maximum selection), not Shi-Tomasi on B: B is a
//    difference image whose "corners" are few on the weakly textured
//    inside of a walker, while the grid gives evenly spread points over
//    every moving region at a bounded cost. Each point is still verified by
//    the seed's own test (LK on the appearance images, then pruning).
//  - Those points get the same forward-backward check as the background
//    corners (the seed applies it to a.ii only): on a low-texture pixel LK
//    converges anywhere, and a wrong L_t would pass the pruning test.
//  - Clusters: the seed groups the pruned points "by spatial proximity";
//    here two points are joined when they are close (a few px) or when they
//    lie on one connected region of changed cells of B (the object's
//    silhouette in B). The box is the extent of the points and of those
//    regions (whole objects, not just their corners), moved from F_{t-1} to
//    F_t by the cluster's mean LK motion, so it describes F_t. A cluster is
//    kept with at least min_cluster_points points whose mean residual
//    motion is at least min_cluster_mean_residual_px, and whose box is at
//    least min_cluster_side_cells cells on its shorter side (a line of
//    points is an edge's residue).
//  - changed_fraction(box): the share of B above b_threshold under a box,
//    for callers that want evidence of motion where a track is predicted
//    (the seed's "correct the miss-detection" by the Kalman output).
//  - Everything after the image pyramid runs on the pyramid level at most
//    processing_max_width_px wide (the input itself up to 320 px); the boxes
//    are scaled back to the input's pixels.
//  - A failed background fit (too few corners, tracks or inliers) yields no
//    detections for that frame and the next (B needs G_{t-1} and G_t); the
//    status says why. Using an identity or stale G would report the whole
//    moving background as obstacles.
//  - One image pyramid per frame (with its derivatives) is built once and
//    used by every LK call that frame and, as F_{t-1}'s, the next frame.
// Memory: every image buffer (3 frames, pyramids, B and the warp scratch,
// the cell map) is carved from a ByteArena at init, sized by
// arena_bytes_needed(); point arrays are fixed-size members. OpenCV's own
// scratch inside GFTT and LK is its business (counted by the observer).
// Deterministic; OpenCV is expected to run single-threaded
// (cv::setNumThreads(0), done by the application).
#pragma once
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

#include "core/byte_arena.hpp"
#include "algo/common/capacities.hpp"
#include "core/fixed_vector.hpp"
#include "core/foreign_call_observer.hpp"
#include "algo/common/geometry.hpp"
#include "algo/motion/homography.hpp"
#include "core/image_view.hpp"

namespace loom {

struct MotionDetectorConfig {
  // --- resolution. ---
  // Everything after the image pyramid (corners, LK, G, B, clustering)
  // runs on the first pyramid level at most this wide, and the boxes are
  // scaled back to the input's pixels: walkers and drones of interest are
  // many pixels wide at 320, and the cost then hardly grows with the input
  // size (640 x 480 costs one more pyramid level and its copy). It also
  // makes every pixel parameter below mean the same at any input size.
  int processing_max_width_px = 320;
  // --- a.i: background corners on F_{t-1} (Shi-Tomasi). ---
  // 300 corners over-determine an 8-parameter homography many times over
  // even with half of them on movers; more only costs LK time.
  int max_corners = 300;                      // clamped to cap::kMaxFlowPoints
  // Relative to the strongest corner's min eigenvalue (OpenCV's meaning).
  // 0.01 is OpenCV's usual value; low so that weakly textured frames still
  // give enough corners.
  double corner_quality = 0.01;
  // Minimum corner spacing as a fraction of the width (8 px at 320): spreads
  // the corners over the frame so that G is not fitted on one region.
  double corner_min_distance_fraction_of_width = 0.025;
  int corner_block_px = 3;                    // Shi-Tomasi window (OpenCV's default)
  // --- a.ii: Lucas-Kanade. ---
  int lk_window_px = 15;                      // square window, odd
  // Pyramid levels above the base: 3 levels of halving let a 15 px window
  // follow motions of about 60 px per frame.
  int lk_max_level = 3;
  // Predicted starts (a departure from the seed's plain pyramidal LK, for
  // time). When a background model of the previous frame exists, each
  // background corner starts at G_{t-1}(p): the camera's motion over one
  // frame predicts the next one, and what is left is its change in 1/30 s
  // (an angular acceleration, a few px at 320). The search then needs only
  // this many levels above the base: a 15 px window at 1 level follows a
  // prediction error of about 20 px. Where the prediction fails (a jerk:
  // fewer than half the corners inliers of G_t, or no homography), the frame is
  // tracked again from the unmoved points over lk_max_level levels,
  // counted (MotionDetector::prediction_fallbacks). -1: no prediction (the
  // seed's LK, every level, every frame). Over the five intruder seeds and
  // vtest_a the scores move by at most 0.008 and the motion task's
  // instruction count falls 13 % (docs/moving-obstacles.md, "Predicted starts").
  int lk_predicted_max_level = 1;
  // The same for the points on B, started at G_t(P_{t-1}), where the
  // background would have taken them, so that LK searches the object's own
  // motion only, over this many levels (2: about 25 px a frame with the
  // 7 px window). Off (-1): it saves another 13 % but gave confirmed false
  // tracks over a static scene (2 on seed 3, 0 without): a point on a
  // misregistered edge, started at the background's prediction, settles
  // on a nearby edge and looks like motion.
  int moving_lk_predicted_max_level = -1;
  int lk_max_iterations = 20;
  double lk_epsilon_px = 0.03;
  // OpenCV's default: refuses points whose gradient matrix is near singular.
  double lk_min_eigen_threshold = 1e-4;
  // Bi-directional check: a track is kept when tracking back from F_t lands
  // within this distance of where it started (the seed's
  // ||M_t + (M_t)^-1||; about 1 px is the usual value).
  double forward_backward_max_px = 1.0;
  // --- a.iii: background homography (algo/motion/homography.hpp). ---
  // The inlier threshold is 1 px, not the fit's 2 px default: walkers move
  // 1-2 px a frame at 320 px, and at 2 px their corners join the consensus
  // and bend G towards them (inlier RMS 0.37 px at 2 px, 0.21 px at 1 px on
  // vtest_a). The scores there are alike (recall / precision 0.860 / 0.829
  // at 1 px, 0.859 / 0.841 at 2 px), but at 2 px the rendered test scene
  // of tests/unit/algo/motion/test_motion_detector.cpp gets one frame whose G is off
  // over a quarter of the image (a dozen false boxes).
  HomographyFitConfig fit = default_fit();
  static HomographyFitConfig default_fit() {
    HomographyFitConfig c;
    c.inlier_threshold_px = 1.0;
    return c;
  }
  // --- b.ii: points on B_{t-1}. ---
  // B (grey levels) above this is "changed". Sensor noise and resampling
  // leave B at a few grey levels on a well-compensated background; the
  // value is a contrast, independent of the image size.
  int b_threshold = 16;
  // One candidate point per cell (the strongest B in it); as a fraction of
  // the width (4 px at 320): several points per walker even at 10 px wide.
  double candidate_cell_fraction_of_width = 0.0125;
  // LK's minimum-eigenvalue test for the points on B (OpenCV's measure: the
  // smaller eigenvalue of the window's gradient matrix over the window
  // area). Stricter than for the background corners in principle: on a
  // straight edge LK slides along it and the motion difference is
  // spurious. On vtest_a any value from 1e-4 to 3e-3 scores the same.
  double moving_min_eigen_threshold = 1e-3;
  // LK window (px, odd) for those points. Smaller windows follow small
  // objects rather than the background around them (7 px: rendered set
  // recall 0.644 -> 0.696) but track walkers' limbs and clothing noisily
  // (vtest_a precision 0.861 -> 0.769); the background's window is kept.
  int moving_lk_window_px = 15;
  // The window of a point on B is sized to the changed region of B it lies
  // on: its shorter side (px), rounded down to 7, 11 or 15 px and never
  // under this. A 12 x 5 px drone moving 1-2 px a frame has a changed
  // region about 8 px on its shorter side, so its points get a 7 px window
  // that is mostly object, where the 15 px window was mostly background
  // and LK followed the background (the residual vanished). A walker keeps
  // a window as wide as its body (docs/moving-obstacles.md, "Window sized
  // to the region"). 7 px: the smallest window whose 49 gradients still
  // give LK a well-conditioned 2x2 system on a textured object.
  int moving_lk_min_window_px = 7;
  // --- b.iii: pruning by motion difference. ---
  // T in ||g_t - L_t||^2 > T (px^2 per frame^2, in pixels of the
  // processing level). sqrt(T) = 1 px/frame is
  // about five times the residual of the background fit (0.2 px RMS) and
  // LK's noise, so misregistered edges and swaying bystanders drop out,
  // while a walker (1-3 px/frame at 320 px and 30 Hz) stays. T = 0.5
  // trades 4 points of precision for 2 of recall on vtest_a.
  double motion_difference_threshold_px2 = 1.0;
  // The same threshold from this frame's own noise: T_frame = max(T,
  // (difference_noise_sigmas * rms)^2), rms the background fit's transfer
  // error (px, measured on this frame's inliers). A frame whose background
  // fits worse (parallax, blur, a rolling shutter) then needs a larger
  // motion difference. 0: the fixed T alone.
  double difference_noise_sigmas = 0.0;
  // b.iii over two frame intervals. Each point P_{t-1} on B is also tracked
  // back into F_{t-2}, and its own displacement from t-2 to t is
  // D2 = (L_t - g_t) - (L_{t-2} - g_{t-2}), g_{t-2} = G_{t-1}^-1 P_{t-1}:
  // twice the one-interval displacement for an object moving at constant
  // velocity over 2/30 s, while the noise of two independent LK tracks adds
  // only in variance (2 sigma^2). The same false-alarm probability as the
  // one-interval test ||D_t||^2 > T is then ||D2||^2 > 2 T, which keeps an
  // object moving sqrt(T / 2) = 0.71 px a frame instead of 1 px. Both
  // intervals must also move the same way (r_f . -r_b > 0): a constant
  // velocity model over two frames (seed 001, III.2), which residue of
  // misregistered edges (random directions) passes only half the time. A
  // point whose backward track fails (occlusion, image border) falls back
  // to the one-interval test. Off by default: alone it raised recall on
  // every seed but lowered the worst seed's precision (photo 0.721 -> 0.669)
  // and MOTA (0.379 -> 0.353) against the one-interval test
  // (docs/moving-obstacles.md, "Scores over seeds"); the code is kept.
  bool two_interval_difference = false;
  // The variance of ||D2||^2 against that of ||D_t||^2 for a background
  // point: 2 (1 + rho), rho the correlation of the LK errors of the two
  // intervals. rho = 0 (independent errors, 2) keeps objects down to
  // sqrt(T / 2) px a frame; rho = 1 (an error that repeats, e.g. LK sliding
  // along the same edge both ways, 4) keeps the one-interval speed
  // threshold sqrt(T) and spends the gain on precision. Chosen by
  // leave-one-sequence-out over the seeds and vtest_a
  // (docs/moving-obstacles.md, "Scores over seeds").
  double two_interval_variance_ratio = 2.0;
  // --- clustering and boxes. ---
  // Two kept points are in the same cluster when closer than this fraction
  // of the width (3 px at 320, under the candidate spacing): points are
  // joined mostly by the changed regions of B below, whose outlines follow
  // the objects; a wide link distance joins neighbours into one box whose
  // centre falls between them (0.04 of the width lost 4 points of recall).
  double cluster_link_fraction_of_width = 0.01;
  // A cluster with fewer points is noise (one wrong LK track is one point).
  int min_cluster_points = 3;
  // A cluster whose box is thinner than this many candidate cells (4 px at
  // 320) on its shorter side is a line of points with no changed region of
  // B under it: the residue of an edge (a horizon, a roof line) that LK
  // slides along, not an object. One cell: vtest_a precision 0.855 -> 0.861
  // at the same recall; on the rendered static scenes it removed 6 of 13
  // false tracks before the renderer's horizon was antialiased.
  double min_cluster_side_cells = 1.0;
  // A cluster is reported when its mean residual motion |mean(L_t - g_t)|
  // is at least this (px/frame at the processing level, like T): a moving object's points move together,
  // while points left over by misregistered edges have residuals that
  // point every way and cancel.
  double min_cluster_mean_residual_px = 0.5;
  // A cell (candidate_cell) of B is "changed" when at least this fraction
  // of its pixels exceed b_threshold; connected changed cells form the
  // regions that join points into clusters and give the boxes their extent.
  // Half keeps the one- or two-pixel residue lines of misregistered edges
  // from bridging separate objects into one region (a quarter: recall 0.68
  // on vtest_a instead of 0.86).
  double changed_cell_min_fraction = 0.5;
};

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
  int candidates_tracked = 0;  // passed LK and the forward-backward check
  int moving_points = 0;       // kept by the pruning test
  int clusters = 0;            // with at least min_cluster_points
  int clusters_dropped = 0;    // beyond cap::kMaxMotionClusters (the smallest)
  int clusters_incoherent = 0; // mean residual under min_cluster_mean_residual_px
  int clusters_thin = 0;       // shorter side under min_cluster_side_cells
  int changed_pixels = 0;      // of B_{t-1} above b_threshold
  int candidates_back_tracked = 0;  // also tracked back into F_{t-2} (two-interval test)
};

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
  // buffer may be reused at once.
  MotionFrameStatus process(const GreyImageView& frame, double t_s, MotionDetections* out,
                            MotionDiagnostics* diagnostics = nullptr, ForeignCallObserver* observer = nullptr);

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
  const Homography& background_motion() const { return g_t_; }
  // B_{t-1} of the last frame with status kOk (for pictures and tests), at
  // the processing level.
  GreyImageView background_subtracted_image() const { return b_.view(); }
  int processing_level() const { return b_level_; }
  // Evidence of motion under a box (input pixels, F_t; e.g. a coasting
  // track's prediction): the share of its pixels where this frame's
  // B_{t-1} exceeds b_threshold, in [0, 1]. B describes F_{t-1}, so the
  // box is read one frame early, which is within a pixel or two for the
  // objects this detects. -1 when this frame computed no B (warm-up, a
  // failed fit): no evidence either way. 0 for a box outside the image.
  double changed_fraction(const BoundingBox& box_input_px) const;
  // OpenCV pyramid levels that were not built in the arena (should stay 0).
  std::uint32_t pyramid_reallocations() const { return pyramid_reallocations_; }
  // Frames whose predicted background LK failed and were tracked again in full.
  std::uint32_t prediction_fallbacks() const { return prediction_fallbacks_; }

 private:
  static constexpr int kFrames = 3;
  static constexpr int kMaxPyramidMats = 2 * 8;  // image and derivative per level
  using FlowPoints = FixedVector<Point2f, static_cast<std::size_t>(cap::kMaxFlowPoints)>;
  using MovingPoints = FixedVector<Point2f, static_cast<std::size_t>(cap::kMaxMovingPoints)>;

  struct Pyramid {
    std::vector<cv::Mat> mats;     // OpenCV's layout; headers over arena memory
    int levels = 0;                // above the base
    bool derivatives = false;      // interleaved image / gradient levels (OpenCV's layout)
    std::vector<std::uint8_t*> data;  // the arena address of each, to detect reallocation
  };

  bool carve_pyramid(ByteArena* arena, int w, int h, int levels, bool derivatives, Pyramid* pyramid);
  void build_pyramid(const GreyImageView& frame, Pyramid* pyramid);
  // LK from pyramid a to b for `n` points, then back; writes the forward
  // positions and whether each passed both directions and the check.
  // `guess` (nullable): where each point is expected in b; the search then
  // starts there and uses `levels` pyramid levels (else lk_levels_ from the
  // unmoved points). The backward pass starts at the point itself.
  int track(const Pyramid& a, const Pyramid& b, const Point2f* from, int n, Point2f* to, std::uint8_t* ok,
            double min_eigen, int window_px, const Point2f* guess = nullptr, int levels = -1);
  MotionFrameStatus fit_background(MotionDiagnostics* d);
  MotionFrameStatus fit_tracked_corners(MotionDiagnostics* d);
  void find_candidates(MotionDiagnostics* d);
  void link_changed_cells();
  int region_of(const Point2f& p);
  void detect_moving(double dt_s, MotionDiagnostics* d, MotionDetections* out);
  void prune(const Homography& g_t, const Point2f* from, const Point2f* to, const std::uint8_t* ok, int n,
             bool two_interval);
  void measure_regions();
  int window_for(const Point2f& p) const;
  // `guess` (nullable): the homography whose image of each point is its predicted start.
  int track_moving(int n, const Pyramid& a, const Pyramid& b, Point2f* to, std::uint8_t* ok,
                   const Homography* guess = nullptr);
  void cluster(bool use_regions, double dt_s, MotionDiagnostics* d, MotionDetections* out);
  void link_points(bool use_regions, int m);
  void sum_clusters(bool use_regions, int m);
  void emit_clusters(int m, double dt_s, MotionDiagnostics* d, MotionDetections* out);
  const Pyramid& pyramid_at(int age) const { return pyramids_[(newest_pyramid_ - age + kFrames) % kFrames]; }
  GreyImageView frame_view(int age) const;
  // 0: F_t, 1: F_{t-1}, 2: F_{t-2}

  MotionDetectorConfig config_{};
  bool initialised_ = false;
  int width_px_ = 0, height_px_ = 0;
  int lk_levels_ = 0;     // LK pyramid levels above the processing level
  int b_level_ = 0;       // the processing level (B, the frame ring, corners, LK base)
  int b_width_px_ = 0, b_height_px_ = 0;
  float b_scale_ = 1.0f;  // 2^b_level_
  int cell_px_ = 4;
  double link_px_ = 13;
  int grid_w_ = 0, grid_h_ = 0, min_changed_per_cell_ = 1;
  Span<int> cell_parent_;   // per cell of B: union-find parent, -1 when unchanged (arena)
  Span<int> region_point_;  // per root cell: the first kept point on that region, else -1 (arena)
  Span<int> region_short_px_;  // per root cell: the region's shorter side (px), from measure_regions (arena)
  Span<int> region_extent_;    // per root cell: min gx, max gx, min gy, max gy (arena scratch)
  int point_region_[cap::kMaxMovingPoints] = {};

  MutableGreyImage frames_[kFrames]{};
  Pyramid pyramids_[kFrames];  // LK pyramids of F_t, F_{t-1}, F_{t-2} at the processing level (pyramid_at)
  Pyramid down_;         // the input reduced to the processing level (used when it is above 0)
  int newest_ = -1;        // index of F_t in frames_
  int newest_pyramid_ = 0;
  int frames_seen_ = 0;
  double last_t_s_ = 0;
  bool have_g_tm1_ = false, have_g_t_ = false;
  Homography g_tm1_, g_t_;
  bool b_fresh_ = false;  // b_ was computed by the last process() call

  MutableGreyImage b_{}, warped_{}, warped_valid_{}, valid_{};

  cv::Ptr<cv::GFTTDetector> gftt_;
  std::vector<cv::KeyPoint> keypoints_;  // reserved at init

  FlowPoints corners_, corner_tracks_;
  FixedVector<std::uint8_t, static_cast<std::size_t>(cap::kMaxFlowPoints)> corner_ok_;
  FixedVector<std::uint8_t, static_cast<std::size_t>(cap::kMaxFlowPoints)> inlier_mask_;
  FlowPoints fit_src_, fit_dst_;
  // Scratch for LK: back-tracked points, OpenCV status and error per point.
  Point2f back_[cap::kMaxFlowPoints] = {};
  std::uint8_t status_fwd_[cap::kMaxFlowPoints] = {};
  std::uint8_t status_bwd_[cap::kMaxFlowPoints] = {};
  float error_[cap::kMaxFlowPoints] = {};

  MovingPoints moving_from_, moving_to_;
  std::uint8_t moving_ok_[cap::kMaxMovingPoints] = {};
  Point2f moving_back_[cap::kMaxMovingPoints] = {};  // L_{t-2}: P_{t-1} tracked back into F_{t-2}
  std::uint8_t moving_back_ok_[cap::kMaxMovingPoints] = {};
  Homography g_back_;  // G_{t-1}^-1: F_{t-1} -> F_{t-2}
  bool have_g_back_ = false;
  // Per-window-class gather scratch for LK on the points on B.
  Point2f class_from_[cap::kMaxMovingPoints] = {}, class_to_[cap::kMaxMovingPoints] = {};
  Point2f class_guess_[cap::kMaxMovingPoints] = {};
  Point2f corner_guess_[cap::kMaxFlowPoints] = {};  // G_{t-1}(p): predicted starts of the corners
  std::uint8_t class_ok_[cap::kMaxMovingPoints] = {};
  int class_index_[cap::kMaxMovingPoints] = {};
  int moving_window_[cap::kMaxMovingPoints] = {};
  // Kept points (after pruning) and their union-find parents.
  MovingPoints kept_from_, kept_to_;
  float kept_residual_x_[cap::kMaxMovingPoints] = {}, kept_residual_y_[cap::kMaxMovingPoints] = {};
  float kept_difference_[cap::kMaxMovingPoints] = {};
  int parent_[cap::kMaxMovingPoints] = {};
  struct ClusterSum {
    int count;
    float min_x, min_y, max_x, max_y;  // point extent in F_{t-1}
    float dx, dy;                      // summed LK motion L_t - P_{t-1}
    float rx, ry;                      // summed residual L_t - g_t
    float diff;                        // summed ||D_t||
  };
  ClusterSum sums_[cap::kMaxMovingPoints] = {};
  int roots_[cap::kMaxMovingPoints] = {};
  ForeignCallObserver* observer_ = nullptr;  // the current process() call's

  std::uint32_t pyramid_reallocations_ = 0;
  std::uint32_t prediction_fallbacks_ = 0;
  double last_fit_rms_px_ = 0;  // this frame's background fit (MotionDetectorConfig::difference_noise_sigmas)
};

}  // namespace loom
