// Seed 000, Algorithm 1 lines 10-14 for one pair of described frames:
// growing keypoints (Eq. 2), ratio(mkp) (Eq. 5), convex hulls (Eq. 3) and
// their areas (Eq. 4), ratio(C) (Eq. 6), the state (Eq. 7), the hover test
// of Algorithm 3, the extreme points (Fig. 10) and the free zones (Eq. 8-9).
// Departures (options in ExpansionConfig): the one-expansion-centre
// consensus before the hulls, a minimum of kept points and of hull area,
// and thresholds that follow the interval (ttc_threshold_s).
#pragma once

#include "algo/descriptor_matcher.hpp"
#include "algo/expansion_config.hpp"
#include "algo/expansion_result.hpp"
#include "algo/features.hpp"

namespace loom {

// Working memory for one measurement (lives inside the detector).
struct ExpansionScratch {
  FixedVector<Point2f, cap::kMaxMatches> ref_points;
  FixedVector<Point2f, cap::kMaxMatches> cur_points;
  FixedVector<float, cap::kMaxMatches> size_ratios;
  FixedVector<std::uint8_t, cap::kMaxMatches> inlier_mask;
  FixedVector<std::uint8_t, cap::kMaxMatches> candidate_mask;
  FixedVector<std::uint8_t, cap::kMaxMatches> eligible_mask;
  FixedVector<Point2f, cap::kMaxMatches> hull_input;
  FixedVector<float, cap::kMaxPairwiseSamples> pair_ratios;
};

// Departure ("scale from pairwise point distances"): the median over point
// pairs of |q_i - q_j| / |p_i - p_j|, pairs closer than min_distance_px in
// the reference left out. Invariant to translation and rotation, and a
// median, so a minority of wrong matches does not move it. 0 when no pair.
// Pairs are taken in a fixed stride order up to the scratch capacity.
double pairwise_distance_scale(Span<const Point2f> ref, Span<const Point2f> cur, float min_distance_px,
                               FixedVector<float, cap::kMaxPairwiseSamples>* ratios);

// The Eq. 7 thresholds for a pair `interval_s` apart (see ttc_threshold_s).
void thresholds_for_interval(const ExpansionConfig& config, double interval_s, double* size_threshold,
                             double* area_threshold);

// Fills the measurement fields of *out (not the frame bookkeeping nor the
// hysteresis flag). roi_* are the ROI's size in pixels.
void measure_expansion(const FeatureFrame& ref, const FeatureFrame& cur, Span<const FeatureMatch> matches,
                       const ExpansionConfig& config, float roi_width_px, float roi_height_px,
                       ExpansionScratch* scratch, ExpansionResult* out);

}  // namespace loom
