// Seed 000, Algorithm 2 and Eq. (1): brute-force matching of the reference
// frame's descriptors against the current frame's, keeping a match when
// d1 <= ratio * d2 (the paper's "minimum distance ratio" 0.28, read as
// Lowe's ratio test, see ../shared/reference/anchors.md).
// Departures, each an option:
//  - mutual check (the current keypoint's best match must be the same
//    reference keypoint: the paper's "MatchSymKeypoints");
//  - a spatial gate: candidates farther than max_displacement_px are not
//    compared (an approaching obstacle moves keypoints by a bounded amount
//    between nearby frames). It cuts the cost and the false matches; the
//    ratio test then runs among gated candidates.
// Written here rather than cv::BFMatcher so that it allocates nothing and
// computes each distance once for both directions. Non-binary descriptors
// are SIFT-like, 128 values, stored as floats (512 bytes, OpenCV's SIFT)
// or as 8-bit values (128 bytes, the grid descriptor or SIFT with CV_8U).
// The inner loop is written for the CPU's branch predictor and vector
// unit, not for fewer operations: each row's gated candidates are listed
// first, then compared in index order (ties go to the lower index, as in a
// plain double loop) with the bests kept by selects.
#pragma once
#include <cstdint>

#include "algo/expansion/features.hpp"
#include "core/span.hpp"

namespace loom {

// Values of a non-binary descriptor; stored in exactly this many bytes it is 8-bit.
inline constexpr int kSiftLikeValues = 128;

struct MatchConfig {
  float ratio = 0.8f;                 // Lowe's ratio; the paper's value is 0.28
  bool mutual_check = true;
  float max_displacement_px = 0.0f;   // <= 0: no gate (the paper)
};

struct FeatureMatch {
  std::int16_t ref_index = 0;
  std::int16_t cur_index = 0;
  float distance = 0;
};

// Per-current-keypoint scratch for the mutual check (capacity >= cur.count).
struct MatchScratch {
  Span<float> best_distance;
  Span<std::int16_t> best_ref;
};

// Returns the number of matches written to `out` (at most out.size()).
int match_features(const FeatureFrame& ref, const FeatureFrame& cur, const MatchConfig& config,
                   MatchScratch scratch, Span<FeatureMatch> out);

// Squared L2 distance of two float or 8-bit descriptors / Hamming distance of binary ones.
float descriptor_distance(const std::uint8_t* a, const std::uint8_t* b, int bytes, bool binary);

}  // namespace loom
