// Seed 000, Algorithm 2 and Eq. (1): brute-force matching with the ratio
// test, and the departures (mutual check, spatial gate).
#include <doctest/doctest.h>

#include <cstring>
#include <vector>

#include "algo/expansion/descriptor_matcher.hpp"

using namespace loom;

namespace {
struct Frame {
  std::vector<Keypoint> kp;
  std::vector<std::uint8_t> desc;
  FeatureFrame f;
  void add(float x, float y, std::initializer_list<float> d) {
    kp.push_back(Keypoint{x, y, 5, 1});
    std::vector<float> v(d);
    v.resize(128, 0.0f);
    const std::size_t at = desc.size();
    desc.resize(at + 512);
    std::memcpy(desc.data() + at, v.data(), 512);
  }
  FeatureFrame& done() {
    f.keypoint_storage = Span<Keypoint>(kp.data(), kp.size());
    f.descriptor_storage = Span<std::uint8_t>(desc.data(), desc.size());
    f.count = static_cast<int>(kp.size());
    f.descriptor_bytes = 512;
    f.binary = false;
    return f;
  }
};

int run(FeatureFrame& a, FeatureFrame& b, const MatchConfig& c, std::vector<FeatureMatch>* out) {
  std::vector<float> best_d(64);
  std::vector<std::int16_t> best_r(64);
  out->assign(64, FeatureMatch{});
  const int n = match_features(a, b, c,
                               MatchScratch{Span<float>(best_d.data(), best_d.size()),
                                            Span<std::int16_t>(best_r.data(), best_r.size())},
                               Span<FeatureMatch>(out->data(), out->size()));
  out->resize(std::size_t(n));
  return n;
}
}  // namespace

TEST_CASE("a distinctive nearest neighbour passes the ratio test; an ambiguous one does not (Eq. 1)") {
  Frame a, b;
  a.add(10, 10, {1, 0, 0});
  a.add(20, 20, {0, 1, 0});
  b.add(11, 10, {1, 0.05f, 0});   // close to a0, far from everything else
  b.add(21, 20, {0, 1, 0.5f});    // close to a1 ...
  b.add(22, 20, {0, 1, 0.55f});   // ... and so is this one: ambiguous
  MatchConfig c;
  c.ratio = 0.8f;
  c.mutual_check = false;
  std::vector<FeatureMatch> m;
  REQUIRE(run(a.done(), b.done(), c, &m) == 1);
  CHECK(m[0].ref_index == 0);
  CHECK(m[0].cur_index == 0);
}

TEST_CASE("the paper's ratio 0.28 is far stricter than Lowe's 0.8") {
  Frame a, b;
  a.add(10, 10, {1, 0, 0});
  b.add(10, 10, {1, 0.5f, 0});  // d1 = 0.5, d2 = 1.41: ratio 0.35
  b.add(30, 30, {0, 1, 0});
  MatchConfig loose, strict;
  loose.ratio = 0.8f;
  strict.ratio = 0.28f;
  std::vector<FeatureMatch> m;
  CHECK(run(a.done(), b.done(), loose, &m) == 1);
  CHECK(run(a.done(), b.done(), strict, &m) == 0);
}

TEST_CASE("the mutual check drops a match whose current keypoint prefers another reference keypoint") {
  Frame a, b;
  a.add(10, 10, {1, 0, 0});
  a.add(12, 10, {0.9f, 0.1f, 0});
  b.add(11, 10, {0.92f, 0.08f, 0});
  b.add(40, 40, {0, 0, 1});
  MatchConfig c;
  c.ratio = 1.0f;
  c.mutual_check = false;
  std::vector<FeatureMatch> m;
  CHECK(run(a.done(), b.done(), c, &m) == 2);  // both reference keypoints pick b0
  c.mutual_check = true;
  REQUIRE(run(a.done(), b.done(), c, &m) == 1);
  CHECK(m[0].ref_index == 1);  // b0's own nearest
}

TEST_CASE("the spatial gate never pairs keypoints farther apart than its radius") {
  Frame a, b;
  a.add(10, 10, {1, 0, 0});
  b.add(90, 90, {1, 0, 0});  // identical descriptor, but far away
  b.add(14, 10, {0.7f, 0.3f, 0});
  MatchConfig c;
  c.ratio = 0.9f;
  c.mutual_check = false;
  c.max_displacement_px = 10;
  std::vector<FeatureMatch> m;
  REQUIRE(run(a.done(), b.done(), c, &m) == 1);
  CHECK(m[0].cur_index == 1);
}

TEST_CASE("Hamming distance counts differing bits of binary descriptors") {
  const std::uint8_t x[5] = {0xFF, 0x00, 0x0F, 0x01, 0x80};
  const std::uint8_t y[5] = {0x00, 0x00, 0x0F, 0x03, 0x00};
  CHECK(descriptor_distance(x, y, 5, true) == 8 + 1 + 1);
}

namespace {
// The plain double loop of Algorithm 2 with the departures, every pair
// compared whole in index order: what match_features must give, match for
// match (its candidate lists and selects are only a faster way there).
std::vector<FeatureMatch> plain_matches(const FeatureFrame& ref, const FeatureFrame& cur, const MatchConfig& c) {
  std::vector<float> column(std::size_t(cur.count), 1e30f);
  std::vector<int> column_ref(std::size_t(cur.count), -1);
  std::vector<FeatureMatch> rows;
  for (int i = 0; i < ref.count; ++i) {
    float d1 = 1e30f, d2 = 1e30f;
    int best = -1;
    for (int j = 0; j < cur.count; ++j) {
      const float dx = cur.keypoint(j).x_px - ref.keypoint(i).x_px, dy = cur.keypoint(j).y_px - ref.keypoint(i).y_px;
      if (c.max_displacement_px > 0 && dx * dx + dy * dy > c.max_displacement_px * c.max_displacement_px) continue;
      const float d = descriptor_distance(ref.descriptor(i), cur.descriptor(j), ref.descriptor_bytes, false);
      if (d < d1) {
        d2 = d1;
        d1 = d;
        best = j;
      } else if (d < d2) {
        d2 = d;
      }
      if (d < column[std::size_t(j)]) {
        column[std::size_t(j)] = d;
        column_ref[std::size_t(j)] = i;
      }
    }
    if (best >= 0 && (d2 >= 1e30f || d1 <= c.ratio * c.ratio * d2))
      rows.push_back(FeatureMatch{std::int16_t(i), std::int16_t(best), d1});
  }
  std::vector<FeatureMatch> kept;
  for (const FeatureMatch& m : rows)
    if (!c.mutual_check || column_ref[std::size_t(m.cur_index)] == m.ref_index) kept.push_back(m);
  return kept;
}

// n keypoints with 8-bit descriptors (the grid descriptor's layout) drawn
// from few values, so that equal distances (ties) are common.
struct ByteFrame {
  std::vector<Keypoint> kp;
  std::vector<std::uint8_t> desc;
  FeatureFrame f;
  ByteFrame(int n, std::uint32_t seed) {
    std::uint32_t s = seed;
    const auto next = [&s] { return s = s * 1664525u + 1013904223u; };
    for (int i = 0; i < n; ++i) {
      kp.push_back(Keypoint{float(next() % 200), float(next() % 150), 4, 1});
      for (int k = 0; k < kSiftLikeValues; ++k) desc.push_back(std::uint8_t(next() >> 29));  // 0..7
    }
    f.keypoint_storage = Span<Keypoint>(kp.data(), kp.size());
    f.descriptor_storage = Span<std::uint8_t>(desc.data(), desc.size());
    f.count = n;
    f.descriptor_bytes = kSiftLikeValues;
  }
};
}  // namespace

TEST_CASE("8-bit descriptors: the same matches as the plain double loop, ties to the lower index, over 256 keypoints") {
  ByteFrame ref(300, 1), cur(600, 2);  // more current keypoints than one candidate list holds
  // Exact copies make ties: cur 450 repeats cur 10, cur 599 repeats cur 300.
  std::memcpy(cur.desc.data() + 450 * kSiftLikeValues, cur.desc.data() + 10 * kSiftLikeValues, kSiftLikeValues);
  std::memcpy(cur.desc.data() + 599 * kSiftLikeValues, cur.desc.data() + 300 * kSiftLikeValues, kSiftLikeValues);
  std::vector<float> best_d(600);
  std::vector<std::int16_t> best_r(600);
  std::vector<FeatureMatch> out(600);
  for (const float gate : {0.0f, 60.0f})
    for (const bool mutual : {false, true}) {
      MatchConfig c;
      c.ratio = 0.95f;
      c.mutual_check = mutual;
      c.max_displacement_px = gate;
      const int n = match_features(ref.f, cur.f, c,
                                   MatchScratch{Span<float>(best_d.data(), best_d.size()),
                                                Span<std::int16_t>(best_r.data(), best_r.size())},
                                   Span<FeatureMatch>(out.data(), out.size()));
      const std::vector<FeatureMatch> expected = plain_matches(ref.f, cur.f, c);
      REQUIRE(n == int(expected.size()));
      CHECK(n > 0);
      for (int m = 0; m < n; ++m) {
        CHECK(out[std::size_t(m)].ref_index == expected[std::size_t(m)].ref_index);
        CHECK(out[std::size_t(m)].cur_index == expected[std::size_t(m)].cur_index);
        CHECK(out[std::size_t(m)].distance == expected[std::size_t(m)].distance);
      }
    }
}
