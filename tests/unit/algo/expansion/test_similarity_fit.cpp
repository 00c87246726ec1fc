// The one-expansion-centre consensus (a departure from seed 000, see
// algo/expansion/similarity_fit.hpp): exact, noisy and outlier-ridden correspondences.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "algo/expansion/similarity_fit.hpp"

using namespace loom;

TEST_CASE("an exact similarity is recovered, with its fixed point") {
  Similarity2 truth;
  truth.a = 1.2 * std::cos(0.1);
  truth.b = 1.2 * std::sin(0.1);
  truth.tx = 5;
  truth.ty = -3;
  std::vector<Point2f> ref, cur;
  for (int i = 0; i < 20; ++i) {
    ref.push_back(Point2f{float(i * 7 % 50), float(i * 13 % 40)});
    cur.push_back(truth.apply(ref.back()));
  }
  std::vector<std::uint8_t> mask(ref.size());
  const SimilarityFitResult r = fit_similarity_ransac(Span<const Point2f>(ref.data(), ref.size()),
                                                      Span<const Point2f>(cur.data(), cur.size()),
                                                      SimilarityFitConfig{}, Span<std::uint8_t>(mask.data(), mask.size()));
  REQUIRE(r.ok);
  CHECK(r.inliers == 20);
  CHECK(r.model.scale() == doctest::Approx(1.2).epsilon(1e-4));
  CHECK(r.model.rotation_rad() == doctest::Approx(0.1).epsilon(1e-3));
  Point2f c;
  REQUIRE(r.model.fixed_point(&c));
  const Point2f back = truth.apply(c);
  CHECK(back.x == doctest::Approx(c.x).epsilon(1e-3));
  CHECK(back.y == doctest::Approx(c.y).epsilon(1e-3));
}

TEST_CASE("with 1 px noise and 30 % outliers the scale is within 1 % and the outliers are rejected") {
  std::mt19937 rng(42);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(0.0f, 200.0f);
  std::vector<Point2f> ref, cur;
  std::vector<int> is_outlier;
  for (int i = 0; i < 100; ++i) {
    const Point2f p{u(rng), u(rng)};
    ref.push_back(p);
    const bool outlier = i % 10 < 3;
    is_outlier.push_back(outlier);
    cur.push_back(outlier ? Point2f{u(rng), u(rng)}
                          : Point2f{100 + 1.15f * (p.x - 100) + noise(rng), 80 + 1.15f * (p.y - 80) + noise(rng)});
  }
  std::vector<std::uint8_t> mask(ref.size());
  SimilarityFitConfig config;
  config.inlier_tolerance_px = 4.0f;
  const SimilarityFitResult r = fit_similarity_ransac(Span<const Point2f>(ref.data(), ref.size()),
                                                      Span<const Point2f>(cur.data(), cur.size()), config,
                                                      Span<std::uint8_t>(mask.data(), mask.size()));
  REQUIRE(r.ok);
  CHECK(r.model.scale() == doctest::Approx(1.15).epsilon(0.01));
  int wrong = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) wrong += (mask[i] != 0) == (is_outlier[i] != 0) ? 1 : 0;
  CHECK(wrong <= 3);  // an outlier may land near the model by chance
  Point2f c;
  REQUIRE(r.model.fixed_point(&c));
  CHECK(c.x == doctest::Approx(100).epsilon(0.05));
  CHECK(c.y == doctest::Approx(80).epsilon(0.05));
}

TEST_CASE("points that are not eligible take no part in the fit") {
  std::vector<Point2f> ref = {{0, 0}, {10, 0}, {0, 10}, {10, 10}, {50, 50}, {60, 50}, {50, 60}};
  std::vector<Point2f> cur;
  for (std::size_t i = 0; i < ref.size(); ++i)
    cur.push_back(i < 4 ? Point2f{ref[i].x * 1.1f, ref[i].y * 1.1f} : Point2f{ref[i].x + 3, ref[i].y + 3});
  std::vector<std::uint8_t> eligible = {0, 0, 0, 0, 1, 1, 1}, mask(ref.size());
  const SimilarityFitResult r = fit_similarity_ransac(
      Span<const Point2f>(ref.data(), ref.size()), Span<const Point2f>(cur.data(), cur.size()), SimilarityFitConfig{},
      Span<std::uint8_t>(mask.data(), mask.size()), Span<const std::uint8_t>(eligible.data(), eligible.size()));
  REQUIRE(r.ok);
  CHECK(r.inliers == 3);
  CHECK(r.model.scale() == doctest::Approx(1.0).epsilon(1e-4));
  for (int i = 0; i < 4; ++i) CHECK(mask[std::size_t(i)] == 0);
}

TEST_CASE("implausible scales and too few points give no model") {
  std::vector<Point2f> ref = {{0, 0}, {10, 0}}, cur = {{0, 0}, {100, 0}};  // scale 10
  std::vector<std::uint8_t> mask(2);
  CHECK_FALSE(fit_similarity_ransac(Span<const Point2f>(ref.data(), 2), Span<const Point2f>(cur.data(), 2),
                                    SimilarityFitConfig{}, Span<std::uint8_t>(mask.data(), 2))
                  .ok);
  CHECK_FALSE(fit_similarity_ransac(Span<const Point2f>(ref.data(), 1), Span<const Point2f>(cur.data(), 1),
                                    SimilarityFitConfig{}, Span<std::uint8_t>(mask.data(), 2))
                  .ok);
}
