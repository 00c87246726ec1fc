// Seed 000, Algorithm 2 and Eq. (1). See descriptor_matcher.hpp.
#include "algo/expansion/descriptor_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "algo/common/capacities.hpp"

namespace loom {

namespace {

// Current keypoints gated at a time (a stack array; any count is matched,
// chunk after chunk, in index order).
constexpr int kCandidateChunk = 256;

// One float of a descriptor stored as bytes: descriptor rows need not be
// float-aligned (32-bit ARM traps or is slow on unaligned float loads, and
// -Wcast-align refuses the cast there), and memcpy compiles to a plain load
// where alignment allows it.
float load_float(const std::uint8_t* p) {
  float v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Squared L2 of two descriptors of `n` floats each, stored as bytes.
float l2_squared(const std::uint8_t* a, const std::uint8_t* b, int n) {
  float s0 = 0, s1 = 0, s2 = 0, s3 = 0;  // four lanes so the compiler vectorises
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const std::uint8_t* pa = a + 4 * i;
    const std::uint8_t* pb = b + 4 * i;
    const float d0 = load_float(pa) - load_float(pb), d1 = load_float(pa + 4) - load_float(pb + 4),
                d2 = load_float(pa + 8) - load_float(pb + 8), d3 = load_float(pa + 12) - load_float(pb + 12);
    s0 += d0 * d0;
    s1 += d1 * d1;
    s2 += d2 * d2;
    s3 += d3 * d3;
  }
  for (; i < n; ++i) {
    const float d = load_float(a + 4 * i) - load_float(b + 4 * i);
    s0 += d * d;
  }
  return (s0 + s1) + (s2 + s3);
}

// Squared L2 of two 8-bit descriptors of kSiftLikeValues values: one
// plain loop over a fixed length, so the compiler vectorises it. Always the
// whole sum (at most 128 x 255^2, exact in an int32 and in a float): an
// early exit past the pair's limit gives the same matches (a distance
// beyond it changes nothing) but its branch mispredicts on data, and costs
// more than the half it skips.
std::int32_t l2_u8(const std::uint8_t* a, const std::uint8_t* b) {
  std::int32_t sum = 0;
  for (int i = 0; i < kSiftLikeValues; ++i) {
    const std::int32_t d = std::int32_t(a[i]) - std::int32_t(b[i]);
    sum += d * d;
  }
  return sum;
}

float hamming(const std::uint8_t* a, const std::uint8_t* b, int bytes) {
  int bits = 0;
  int i = 0;
  for (; i + 8 <= bytes; i += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a + i, 8);
    std::memcpy(&y, b + i, 8);
    bits += __builtin_popcountll(x ^ y);
  }
  for (; i < bytes; ++i) bits += __builtin_popcount(unsigned(a[i] ^ b[i]));
  return float(bits);
}

}  // namespace

float descriptor_distance(const std::uint8_t* a, const std::uint8_t* b, int bytes, bool binary) {
  if (binary) return hamming(a, b, bytes);
  if (bytes == kSiftLikeValues) return float(l2_u8(a, b));
  static_assert(cap::kMaxDescriptorBytes <= 128 * 4, "every float descriptor is compared whole");
  const int n = bytes / 4 > 128 ? 128 : bytes / 4;
  return l2_squared(a, b, n);
}

int match_features(const FeatureFrame& ref, const FeatureFrame& cur, const MatchConfig& config,
                   MatchScratch scratch, Span<FeatureMatch> out) {
  if (ref.count == 0 || cur.count == 0 || ref.descriptor_bytes != cur.descriptor_bytes ||
      ref.binary != cur.binary)
    return 0;
  if (scratch.best_distance.size() < std::size_t(cur.count) || scratch.best_ref.size() < std::size_t(cur.count))
    return 0;
  const float inf = std::numeric_limits<float>::infinity();
  for (int j = 0; j < cur.count; ++j) {
    scratch.best_distance[std::size_t(j)] = inf;
    scratch.best_ref[std::size_t(j)] = -1;
  }
  const bool gated = config.max_displacement_px > 0.0f;
  const float gate_sq = config.max_displacement_px * config.max_displacement_px;
  // Squared L2 is compared against ratio^2; Hamming against ratio.
  const float ratio_cmp = ref.binary ? config.ratio : config.ratio * config.ratio;
  const bool u8 = !ref.binary && ref.descriptor_bytes == kSiftLikeValues;

  int written = 0;
  for (int i = 0; i < ref.count; ++i) {
    const Keypoint& kr = ref.keypoint(i);
    const std::uint8_t* dr = ref.descriptor(i);
    float d1 = inf, d2 = inf;
    int best = -1;
    for (int chunk = 0; chunk < cur.count; chunk += kCandidateChunk) {
      // The chunk's candidates inside the gate, in index order (the order
      // decides ties): a branch-free pass, so the compared pairs are not
      // interleaved with mispredicted gate tests.
      std::int16_t candidates[kCandidateChunk];
      const int end = std::min(cur.count, chunk + kCandidateChunk);
      int count = 0;
      for (int j = chunk; j < end; ++j) {
        const Keypoint& kc = cur.keypoint(j);
        const float dx = kc.x_px - kr.x_px, dy = kc.y_px - kr.y_px;
        candidates[count] = static_cast<std::int16_t>(j);
        count += (!gated || !(dx * dx + dy * dy > gate_sq)) ? 1 : 0;
      }
      for (int c = 0; c < count; ++c) {
        const int j = candidates[c];
        const float d = u8 ? float(l2_u8(dr, cur.descriptor(j)))
                           : descriptor_distance(dr, cur.descriptor(j), ref.descriptor_bytes, ref.binary);
        // The row's two best and the column's best, as selects: which
        // candidate is nearer is data, and branches on it mispredict.
        const bool nearest = d < d1;
        d2 = nearest ? d1 : (d < d2 ? d : d2);
        d1 = nearest ? d : d1;
        best = nearest ? j : best;
        const float column = scratch.best_distance[std::size_t(j)];
        const bool column_nearest = d < column;
        scratch.best_distance[std::size_t(j)] = column_nearest ? d : column;
        scratch.best_ref[std::size_t(j)] = column_nearest ? static_cast<std::int16_t>(i) : scratch.best_ref[std::size_t(j)];
      }
    }
    if (best < 0) continue;
    // A lone candidate (d2 = inf) passes: nothing else looked alike.
    if (!(d1 <= ratio_cmp * d2)) continue;
    if (std::size_t(written) >= out.size()) break;
    out[std::size_t(written++)] = FeatureMatch{static_cast<std::int16_t>(i), static_cast<std::int16_t>(best), d1};
  }
  if (!config.mutual_check) return written;
  int kept = 0;
  for (int m = 0; m < written; ++m) {
    const FeatureMatch& fm = out[std::size_t(m)];
    if (scratch.best_ref[std::size_t(fm.cur_index)] == fm.ref_index) out[std::size_t(kept++)] = fm;
  }
  return kept;
}

}  // namespace loom
