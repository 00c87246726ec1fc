// The "in the path" test of the size-expansion detector
// (docs/size-expansion-detector.md, "In the path"): the centre of expansion
// of a set, with the camera's rotation removed by comparing the set with its
// background set.
#include <doctest/doctest.h>

#include <cmath>

#include "algo/expansion/expansion_measure.hpp"

namespace {

// A set whose points map as p' = s (p - e) + e + r: expansion s about the
// focus of expansion e, plus a rotation flow r shared by the whole view.
loom::ConsensusSetStats make_set(double s, loom::Point2f e, loom::Point2f r, loom::Point2f centroid, int n,
                                 double residual_px, double spread_px) {
  loom::ConsensusSetStats st;
  st.inliers = n;
  st.has_model = true;
  st.model.a = s;
  st.model.b = 0;
  st.model.tx = (1 - s) * e.x + r.x;
  st.model.ty = (1 - s) * e.y + r.y;
  st.model_scale = s;
  st.residual_rms_px = residual_px;
  st.spread_rms_px = spread_px;
  st.ref_centroid = centroid;
  return st;
}

}  // namespace

TEST_CASE("in path: the focus of expansion is recovered whatever the camera's rotation flow") {
  const loom::Point2f e{62.0f, 41.0f};
  for (const loom::Point2f r : {loom::Point2f{0, 0}, loom::Point2f{9, -4}, loom::Point2f{-15, 6}}) {
    const loom::ConsensusSetStats obstacle = make_set(1.25, e, r, {70, 45}, 20, 0.5, 15);
    const loom::ConsensusSetStats background = make_set(1.02, e, r, {90, 30}, 60, 0.5, 50);
    loom::Point2f c;
    double sigma = 0;
    REQUIRE(loom::in_path_centre(obstacle, background, 2.0, &c, &sigma));
    CHECK(c.x == doctest::Approx(e.x).epsilon(1e-4));
    CHECK(c.y == doctest::Approx(e.y).epsilon(1e-4));
    CHECK(sigma > 0);
    CHECK(sigma < 5.0);
    // The set's own fixed point is off by r / (1 - s): the reason for the comparison.
    loom::Point2f own;
    REQUIRE(obstacle.model.fixed_point(&own));
    CHECK(std::hypot(own.x - e.x - r.x / (1 - 1.25), own.y - e.y - r.y / (1 - 1.25)) < 1e-3);
  }
}

TEST_CASE("in path: two sets that expand alike give no centre (one surface, or both far)") {
  const loom::Point2f e{50, 50}, r{5, 0};
  const loom::ConsensusSetStats a = make_set(1.10, e, r, {40, 40}, 12, 1.0, 10);
  const loom::ConsensusSetStats b = make_set(1.101, e, r, {60, 60}, 12, 1.0, 10);
  loom::Point2f c;
  double sigma = 0;
  CHECK_FALSE(loom::in_path_centre(a, b, 2.0, &c, &sigma));
  // Noisier fits need a larger difference: the same pair with a clear one passes.
  const loom::ConsensusSetStats far = make_set(1.0, e, r, {60, 60}, 40, 1.0, 40);
  CHECK(loom::in_path_centre(a, far, 2.0, &c, &sigma));
}

TEST_CASE("in path: the centre's uncertainty grows with the matching noise and shrinks with more points") {
  const loom::Point2f e{50, 50}, r{3, 2};
  const loom::ConsensusSetStats background = make_set(1.0, e, r, {80, 80}, 60, 0.5, 40);
  loom::Point2f c;
  double quiet = 0, noisy = 0, many = 0;
  REQUIRE(loom::in_path_centre(make_set(1.2, e, r, {55, 50}, 12, 0.5, 10), background, 2.0, &c, &quiet));
  REQUIRE(loom::in_path_centre(make_set(1.2, e, r, {55, 50}, 12, 2.0, 10), background, 2.0, &c, &noisy));
  REQUIRE(loom::in_path_centre(make_set(1.2, e, r, {55, 50}, 48, 0.5, 10), background, 2.0, &c, &many));
  CHECK(noisy > 2 * quiet);
  CHECK(many < quiet);
  CHECK(loom::linear_map_sigma(make_set(1.2, e, r, {0, 0}, 12, 0.5, 10)) ==
        doctest::Approx(0.5 / (10 * std::sqrt(12.0))));
}
