// Background motion as a plane-to-plane perspective map (seed 001, section
// III.1.a.iii): G_t = argmin_G sum || c_t - G o c_{t-1} ||^2 over the
// Lucas-Kanade correspondences c_{t-1} -> c_t, with G the 9-parameter
// "perspective transformation model" (a 3x3 homography, 8 degrees of
// freedom once H[2][2] = 1).
//
// How it is solved (the seed names only the objective):
//  1. RANSAC over 4-point samples (Hartley & Zisserman, Alg. 4.6), drawn by
//     the project's fixed-seed generator (algo/common/park_miller.hpp), with the
//     adaptive sample count N = log(1 - p) / log(1 - w^4), never more than
//     cap::kRansacMaxIterations. Samples with three collinear points, or
//     whose orientation flips between src and dst (no camera motion mirrors
//     the background), are rejected before fitting.
//  2. Each model is the normalised DLT (H&Z Alg. 4.2): Hartley normalisation
//     of both point sets, the null vector of A^T A (9x9, Eigen's fixed-size
//     self-adjoint eigen-solver), denormalised.
//  3. Refinement: DLT on all inliers, re-select, then Levenberg-Marquardt on
//     the forward transfer error || dst - H src ||^2 (exactly the seed's
//     objective, restricted to the inliers), re-select.
// Departures from the seed, and why:
//  - The seed's least squares over all correspondences is what the final LM
//    step solves, but only over the inliers: the moving obstacles themselves
//    are in C_t and would bias a plain least-squares G towards them.
//  - The error is the forward transfer error in dst pixels (the seed's),
//    not the symmetric one; the inlier threshold is on the same quantity.
// No heap: fixed-size Eigen matrices only; the points come as spans and the
// per-point inlier flags go to a caller-provided span.
#pragma once
#include <cstdint>

#include "algo/common/capacities.hpp"
#include "algo/common/geometry.hpp"
#include "core/span.hpp"

namespace loom {

// Row-major 3x3, p' ~ H p in homogeneous pixel coordinates (pixel centres
// at integer coordinates, as for feature points). Default: identity.
struct Homography {
  double h[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double operator()(int row, int col) const { return h[row * 3 + col]; }
};

// Scales H so that H[2][2] = 1. When |H[2][2]| is tiny (the origin maps to
// infinity, never the case for frame-to-frame motion) scales to unit
// Frobenius norm instead. False for the zero matrix.
bool normalise_homography(Homography* H);

// H applied to p, divided through. A point on H's vanishing line (third
// homogeneous coordinate 0) gives non-finite coordinates.
Point2f apply_homography(const Homography& H, const Point2f& p);

// Inverse, normalised as above. False (and *inverse untouched) when H is
// singular: |det| <= 1e-12 times the cube of its largest entry.
bool invert_homography(const Homography& H, Homography* inverse);

// outer o inner: the map that applies `inner` first, then `outer`
// (the matrix product outer * inner), normalised.
Homography compose(const Homography& outer, const Homography& inner);

enum class HomographyFitStatus : std::uint8_t {
  kOk,
  kSizeMismatch,    // src/dst lengths differ, or the mask is shorter than them
  kTooFewPoints,    // fewer correspondences than config.min_inliers (or 4)
  kDegenerate,      // no sample or inlier set spans the plane (e.g. all collinear)
  kTooFewInliers,   // the best consensus is smaller than config.min_inliers
};
const char* to_string(HomographyFitStatus status);

struct HomographyFitConfig {
  // A correspondence is an inlier when || dst - H src || <= this. LK
  // points are good to a few tenths of a pixel; 2 px leaves room for the
  // non-planar background the seed warns of without taking in slow movers.
  double inlier_threshold_px = 2.0;
  // RANSAC stops once a sample made only of inliers has been drawn with
  // this probability (given the best inlier fraction so far).
  double confidence = 0.995;
  // Clamped to cap::kRansacMaxIterations (the time budget is sized on it).
  int max_iterations = cap::kRansacMaxIterations;
  // Below this the result is kTooFewInliers: twice the minimal sample, so
  // that the fit is over-determined and the consensus is evidence.
  int min_inliers = 8;
  int refine_iterations = 8;  // Levenberg-Marquardt steps (each 8x8 solve)
  std::uint32_t seed = 0x4f17u;
};

struct HomographyFitResult {
  HomographyFitStatus status = HomographyFitStatus::kTooFewPoints;
  Homography H;              // src -> dst, H[2][2] = 1; identity unless kOk
  int inliers = 0;
  double rms_error_px = 0;   // RMS forward transfer error over the inliers
  int samples_drawn = 0;     // RANSAC samples, degenerate ones included
  bool ok() const { return status == HomographyFitStatus::kOk; }
};

// Robust fit of dst ~ H src. `inlier_mask` (size >= src.size()) receives 1
// for the final inliers and 0 otherwise (all 0 on failure).
HomographyFitResult fit_homography_ransac(Span<const Point2f> src, Span<const Point2f> dst,
                                          const HomographyFitConfig& config, Span<std::uint8_t> inlier_mask);

// Normalised DLT over the correspondences with mask[i] != 0 (an empty mask
// means all). False when fewer than 4 are selected or they do not determine
// a unique H (the null space of A^T A is not one-dimensional).
bool fit_homography_dlt(Span<const Point2f> src, Span<const Point2f> dst, Span<const std::uint8_t> mask,
                        Homography* H);

}  // namespace loom
