// The moving-object detector's parameters (seed 001, section III.1), by
// stage, each with its reason and the evidence behind its value
// (docs/moving-obstacles.md, "Parameters and what they do to the vtest_a
// score", "Predicted starts", "Scores over seeds"). Pixel values are in
// pixels of the processing level (frame_ring.hpp) unless they say
// otherwise.
#pragma once

#include "algo/motion/homography.hpp"
#include "core/camera_model.hpp"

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
  // even with half of them on movers. 150 (the fit's error sigma sqrt(8 /
  // N) still 0.07 px) cost half the background's LK, but on a two-plane
  // scene the fit settled on the other wall (tests/unit/algo/motion/
  // test_motion_ego.cpp) and the static intruder scenes gained confirmed
  // false tracks (seed 3: 1 -> 6; docs/moving-obstacles.md, "An LK budget").
  int max_corners = 300;                      // clamped to cap::kMaxFlowPoints
  // Relative to the strongest corner's min eigenvalue (OpenCV's meaning).
  // 0.01 is OpenCV's usual value; low so that weakly textured frames still
  // give enough corners.
  double corner_quality = 0.01;
  // Minimum corner spacing as a fraction of the width (8 px at 320): spreads
  // the corners over the frame so that G is not fitted on one region.
  double corner_min_distance_fraction_of_width = 0.025;
  int corner_block_px = 3;                    // Shi-Tomasi window (OpenCV's default)
  // The pyramid level the corners are found on (0: the processing level).
  // The corners only choose where the correspondences are; LK places them
  // on the base level. Level 1 scores a quarter of the pixels (1.8 M instead
  // of 7 M instructions a frame), but its corners are a coarser texture's,
  // and with them the two-plane scene of test_motion_ego.cpp no longer broke
  // one homography for the image-only detector: 0 (docs/moving-obstacles.md,
  // "An LK budget").
  int corner_detection_level = 0;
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
  // The predicted fit fails, and the frame is tracked again in full, when
  // the share of the corners that are inliers of G_t falls under this
  // fraction of the last fit's share (without a last fit, of 1): the share
  // of background corners is the scene's and changes little in one frame
  // period, while a wrong prediction drops it at once. Half: a jerk that
  // loses most corners falls back; a near obstacle that holds half of the
  // corners frame after frame does not (a fixed half of the corners
  // re-tracked each such frame in full for the same G).
  double prediction_fallback_inlier_ratio = 0.5;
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
  // a window as wide as its body (docs/moving-obstacles.md, "Scores over
  // seeds"). 7 px: the smallest window whose 49 gradients still
  // give LK a well-conditioned 2x2 system on a textured object.
  int moving_lk_min_window_px = 7;
  // The LK budget of the points on B: at most this many are tracked a
  // frame (ChangedRegions::keep_within_budget: each changed region's
  // strongest B first, region by region, the ones on no region last;
  // MotionDiagnostics::candidates_over_budget counts the rest; a region
  // with fewer candidates than min_cluster_points ranks with those). A
  // point's track costs about 30 k x86-64 instructions a pyramid level and
  // direction with the 15 px window (callgrind, budget-check's workload),
  // about 230 k over every level, forward and back (95 M for the 400 of the
  // worst run): 200 points are up to about 45 M, where the 30 M budget of
  // the whole task (20 ms at the Pi 4's 1.5e9 instructions/s,
  // docs/timing-budget.md) would leave room for a few dozen after the
  // warp, the corners and the background's LK.
  // At 100 vtest_a lost 6 points of recall (walkers and residue regions
  // outnumber the points), at 200 it holds (docs/moving-obstacles.md, "An
  // LK budget"). A cluster needs min_cluster_points points and its box is
  // the extent of its changed region, so a large region gives up its
  // redundant points first.
  int moving_lk_points_per_frame = 200;
  // At most this many points of one changed region are tracked, its
  // strongest B (ChangedRegions::keep_within_budget), however much of the
  // budget is left: a region's points measure one motion and its box is
  // the region's own extent, so past a few dozen more points add cost, not
  // evidence. Where the camera moves, B holds large regions (residue of the
  // fit, a near object's parallax) whose hundreds of candidates filled the
  // budget: the Pi 4's longest motion run 125 -> 90 M instructions.
  // Measured over the rendered set (5 seeds x 8 sequences, static scenes)
  // and vtest_a at 12, 16, 24, 32, 48 and no cap: 12 lost continuity
  // (worst seed 0.545 -> 0.385) and vtest_a recall (0.835 -> 0.825); 24
  // lost the object crossing its epipolar line in test_motion_ego.cpp (8
  // of 11 frames) where it shares a region with the wall's parallax; from
  // 32 up every seed's MOTA is the uncapped one's within 0.01
  // (docs/moving-obstacles.md, "An LK budget"). 0: no cap.
  int moving_lk_points_per_region = 32;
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
  // --- ego-motion: the camera's state on each frame (algo/motion/ego_rules.hpp;
  // docs/moving-obstacles.md, "Ego-motion rules"; docs/ego-motion.md). ---
  // The camera, in input pixels (the detector scales it to the processing
  // level by 2^-level). fx_px 0 (the default): no ego-motion rule, the
  // image-only detector whatever the frames' states. The firmware sets it
  // from AppConfig::camera_intrinsics or, without a calibration, from the
  // frontal detector's camera_fov_diag_deg (intrinsics_from_diagonal_fov),
  // the camera every other consumer of the frames uses.
  PinholeIntrinsics camera{};
  // Rule 1: with two valid camera states, the background corners' LK
  // starts at G_{t-1}'s prediction corrected by the measured change of
  // rotation, H_t H_{t-1}^-1 (H = K R_cur^T R_ref K^-1), or, without
  // G_{t-1}, where the rotation H_t sends them; over ego_derotated_max_level
  // levels. What is left for LK is the change of the translation's flow and
  // the state's errors (docs/sensor-errors.md: 1e-5 rad of attitude noise
  // is 0.002 px at f = 193 px).
  bool ego_derotated_starts = true;
  // Levels above the base for starts from G_{t-1} and the measured change
  // of rotation. 0: the base level alone, whose 15 px window follows an
  // error of a few pixels; the measured rotation leaves the change of the
  // translation's flow over 1/30 s (hundredths of a pixel on the rendered
  // backgrounds) and the state's errors (a gyro bias of 1 deg/s over a
  // 33 ms extrapolation: 0.1 px), where G_{t-1} alone leaves the whole
  // change of the camera's motion (a jerk: several px, hence its 1 level).
  int ego_derotated_max_level = 0;
  // Rule 2: the epipolar test, with a focus of expansion (forward speed
  // over kMinForwardSpeed_mps).
  bool epipolar_test = true;
  // z: a point is across its epipolar line when |D_perp| > z sigma_perp,
  // sigma_perp from the frame's own inliers and the focus's uncertainty. 3:
  // a one-in-370 false alarm for Gaussian noise on one axis.
  double epipolar_noise_sigmas = 3.0;
  // sigma_v (m/s): the noise of the velocity estimate on each axis, which
  // moves the focus by f sigma_v / v_z. 0.5 m/s: the larger of EKF3's
  // horizontal and vertical velocity noise (docs/sensor-errors.md, AP-EKF3).
  double ego_velocity_noise_mps = 0.5;
  // Where the epipolar line's direction is less certain than this (rad;
  // sigma_e / |g - e|), the test says nothing and the seed's test decides:
  // 0.35 rad (20 deg) leaks a third of the motion along the line across it
  // at one sigma.
  double epipolar_max_direction_sigma_rad = 0.35;
  // A point across its line beyond the noise is kept even when ||D_t||^2 <=
  // T (slow objects the fixed T misses). Off: the test only removes points.
  bool epipolar_below_threshold = false;
};

}  // namespace loom
