// Departure from seed 000 (a named option, ExpansionDetectorConfig::expansion_consensus):
// the matches kept by Eq. (2) are required to agree on one expansion about
// one centre, p_cur = s R(theta) p_ref + t (a 2-D similarity), found by
// RANSAC over two-point samples and refined by least squares. A frontal
// obstacle approached along the optical axis maps exactly so; stray matches
// and the background (s ~ 1) do not join the obstacle's consensus. Without
// it the convex hull of Eq. (3), being made of extreme points, is decided by
// the worst outliers.
// Pure and deterministic: the sampler is a fixed-seed generator.
#pragma once
#include <cstdint>

#include "algo/common/geometry.hpp"
#include "core/span.hpp"

namespace loom {

struct Similarity2 {
  double a = 1, b = 0, tx = 0, ty = 0;  // p' = [a -b; b a] p + t
  double scale() const;
  double rotation_rad() const;
  Point2f apply(const Point2f& p) const;
  // The point the map leaves in place: the centre of expansion (the image
  // of the direction of travel for a frontal plane). False when s R ~ I.
  bool fixed_point(Point2f* centre) const;
};

struct SimilarityFitConfig {
  int max_iterations = 200;
  float inlier_tolerance_px = 3.0f;
  double min_scale = 0.5, max_scale = 3.0;
  double max_rotation_rad = 0.35;  // about 20 deg between the compared frames
  std::uint32_t seed = 0x10057u;
};

struct SimilarityFitResult {
  bool ok = false;
  Similarity2 model;
  int inliers = 0;
};

// `inlier_mask` (size >= n) receives 1 for inliers. ref/cur are corresponding
// points. `eligible` (optional, size n) restricts the fit to points marked 1,
// so a caller can peel off one consensus after another.
SimilarityFitResult fit_similarity_ransac(Span<const Point2f> ref, Span<const Point2f> cur,
                                          const SimilarityFitConfig& config, Span<std::uint8_t> inlier_mask,
                                          Span<const std::uint8_t> eligible = Span<const std::uint8_t>());

// Least-squares similarity over the masked correspondences (Umeyama without reflection).
bool fit_similarity_least_squares(Span<const Point2f> ref, Span<const Point2f> cur,
                                  Span<const std::uint8_t> mask, Similarity2* model);

}  // namespace loom
