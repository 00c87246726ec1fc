// The background motion G_t of seed 001, section III.1.a.iii
// (algo/motion/homography.hpp): exact, noisy and outlier-ridden correspondences,
// and the failures the fit must report rather than hide.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "algo/motion/homography.hpp"

using namespace loom;

namespace {

Span<const Point2f> span_of(const std::vector<Point2f>& v) { return Span<const Point2f>(v.data(), v.size()); }
Span<std::uint8_t> span_of(std::vector<std::uint8_t>& v) { return Span<std::uint8_t>(v.data(), v.size()); }

// A realistic frame-to-frame background motion on a 640 x 480 image: 2 deg
// of roll, 2 % zoom, a shift and a little perspective.
Homography camera_motion() {
  const double c = 1.02 * std::cos(0.035), s = 1.02 * std::sin(0.035);
  Homography H;
  const double h[9] = {c, -s, 8.0, s, c, -5.0, 2e-5, -1.5e-5, 1.0};
  for (int i = 0; i < 9; ++i) H.h[i] = h[i];
  return H;
}

// RMS of || H_a p - H_b p || over a 32 x 24 grid covering the 640 x 480 image.
double grid_rms_difference_px(const Homography& a, const Homography& b) {
  double sum = 0;
  int n = 0;
  for (int gy = 0; gy < 24; ++gy)
    for (int gx = 0; gx < 32; ++gx) {
      const Point2f p{20.0f * gx + 10.0f, 20.0f * gy + 10.0f};
      const Point2f qa = apply_homography(a, p), qb = apply_homography(b, p);
      sum += double(qa.x - qb.x) * (qa.x - qb.x) + double(qa.y - qb.y) * (qa.y - qb.y);
      ++n;
    }
  return std::sqrt(sum / n);
}

double max_relative_difference(const Homography& a, const Homography& b) {
  double largest = 0, worst = 0;
  for (int i = 0; i < 9; ++i) largest = std::fmax(largest, std::fabs(b.h[i]));
  for (int i = 0; i < 9; ++i) worst = std::fmax(worst, std::fabs(a.h[i] - b.h[i]));
  return worst / largest;
}

struct Scene {
  std::vector<Point2f> src, dst;
  std::vector<int> is_outlier;
};

// n background points moved by `truth` plus Gaussian noise (sigma_px per
// axis); a fraction of them replaced by mismatches anywhere in the image.
Scene noisy_scene(const Homography& truth, int n, double outlier_fraction, double sigma_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(0.0f, 640.0f), uy(0.0f, 480.0f);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(sigma_px));
  Scene s;
  const int outliers = static_cast<int>(std::lround(outlier_fraction * n));
  for (int i = 0; i < n; ++i) {
    const Point2f p{ux(rng), uy(rng)};
    const bool outlier = i < outliers;
    Point2f q = apply_homography(truth, p);
    if (outlier) {
      // A mismatch: a point far (> 10 px) from where the background would put it.
      Point2f r;
      do {
        r = Point2f{ux(rng), uy(rng)};
      } while (std::hypot(r.x - q.x, r.y - q.y) < 10.0f);
      q = r;
    } else {
      q.x += noise(rng);
      q.y += noise(rng);
    }
    s.src.push_back(p);
    s.dst.push_back(q);
    s.is_outlier.push_back(outlier ? 1 : 0);
  }
  return s;
}

}  // namespace

TEST_CASE("homography helpers: apply, invert and compose agree with each other") {
  const Homography H = camera_motion();
  Homography inverse;
  REQUIRE(invert_homography(H, &inverse));
  CHECK(inverse.h[8] == doctest::Approx(1.0));
  const Point2f p{123.25f, 321.5f};
  const Point2f back = apply_homography(inverse, apply_homography(H, p));
  CHECK(back.x == doctest::Approx(p.x).epsilon(1e-6));
  CHECK(back.y == doctest::Approx(p.y).epsilon(1e-6));
  // H^-1 o H is the identity, entry by entry.
  const Homography id = compose(inverse, H);
  const Homography identity;
  CHECK(max_relative_difference(id, identity) < 1e-12);
  // compose(outer, inner) applies inner first.
  Homography shift;
  shift.h[2] = 10.0;
  const Point2f a = apply_homography(compose(shift, H), p), b = apply_homography(H, p);
  CHECK(a.x == doctest::Approx(b.x + 10.0f).epsilon(1e-6));
  CHECK(a.y == doctest::Approx(b.y).epsilon(1e-6));
  // A rank-2 matrix has no inverse, and the output is left untouched.
  Homography singular;
  const double rank2[9] = {1, 2, 3, 2, 4, 6, 0, 1, 1};
  for (int i = 0; i < 9; ++i) singular.h[i] = rank2[i];
  Homography untouched = shift;
  CHECK_FALSE(invert_homography(singular, &untouched));
  CHECK(untouched.h[2] == 10.0);
  // Normalisation puts H[2][2] to 1 and refuses the zero matrix.
  Homography scaled = H;
  for (double& v : scaled.h) v *= -3.0;
  REQUIRE(normalise_homography(&scaled));
  CHECK(max_relative_difference(scaled, H) < 1e-15);
  Homography zero;
  for (double& v : zero.h) v = 0.0;
  CHECK_FALSE(normalise_homography(&zero));
}

TEST_CASE("a homography fit on exact correspondences recovers a projective H to 1e-9 relative") {
  // The points are integers and H is built so that every image point is
  // exactly representable in float (w = 1 + (x + y) / 1024 is 0.5, 1 or 2
  // on the three lines used, numerators are short dyadic numbers): the
  // correspondences carry no rounding, so only the solver's error remains.
  Homography truth;
  const double h[9] = {1.0625, 0.0625, 3.5, -0.03125, 0.96875, -2.25, 1.0 / 1024, 1.0 / 1024, 1.0};
  for (int i = 0; i < 9; ++i) truth.h[i] = h[i];
  std::vector<Point2f> src, dst;
  for (const int line : {-512, 0, 1024})
    for (int t = -200; t <= 200; t += 40) {
      const Point2f p{float(line / 2 + t), float(line / 2 - t)};
      src.push_back(p);
      dst.push_back(apply_homography(truth, p));
    }
  std::vector<std::uint8_t> mask(src.size(), 7);
  const HomographyFitResult r = fit_homography_ransac(span_of(src), span_of(dst), HomographyFitConfig{}, span_of(mask));
  REQUIRE(r.status == HomographyFitStatus::kOk);
  CHECK(r.inliers == int(src.size()));
  CHECK(max_relative_difference(r.H, truth) < 1e-9);
  CHECK(r.H.h[8] == 1.0);
  CHECK(r.rms_error_px < 1e-6);
  for (const std::uint8_t m : mask) CHECK(m == 1);
  // The plain DLT on the same points is as exact.
  Homography dlt;
  REQUIRE(fit_homography_dlt(span_of(src), span_of(dst), Span<const std::uint8_t>(), &dlt));
  CHECK(max_relative_difference(dlt, truth) < 1e-9);
}

TEST_CASE("a homography fit recovers a realistic camera motion from float-rounded exact points to 1e-3 px") {
  const Homography truth = camera_motion();
  const Scene s = noisy_scene(truth, 100, 0.0, 0.0, 3);
  std::vector<std::uint8_t> mask(s.src.size());
  const HomographyFitResult r = fit_homography_ransac(span_of(s.src), span_of(s.dst), HomographyFitConfig{}, span_of(mask));
  REQUIRE(r.ok());
  CHECK(r.inliers == 100);
  // float rounding of the points (~3e-5 px at 640 px) is the only error.
  CHECK(grid_rms_difference_px(r.H, truth) < 1e-3);
}

TEST_CASE("a homography fit with 0.5 px noise and 30 % or 50 % outliers is within 0.5 px RMS and rejects the outliers") {
  const Homography truth = camera_motion();
  for (const double outlier_fraction : {0.3, 0.5}) {
    CAPTURE(outlier_fraction);
    const Scene s = noisy_scene(truth, 300, outlier_fraction, 0.5, 11);
    std::vector<std::uint8_t> mask(s.src.size());
    const auto t0 = std::chrono::steady_clock::now();
    const HomographyFitResult r = fit_homography_ransac(span_of(s.src), span_of(s.dst), HomographyFitConfig{}, span_of(mask));
    const auto t1 = std::chrono::steady_clock::now();
    REQUIRE(r.ok());
    int outliers = 0, outliers_rejected = 0, inliers = 0, inliers_kept = 0;
    for (std::size_t i = 0; i < mask.size(); ++i) {
      if (s.is_outlier[i]) {
        ++outliers;
        outliers_rejected += mask[i] == 0;
      } else {
        ++inliers;
        inliers_kept += mask[i] == 1;
      }
    }
    const double grid_rms = grid_rms_difference_px(r.H, truth);
    std::printf("homography fit: %d points, %.0f %% outliers: grid RMS %.3f px, inlier RMS %.3f px, "
                "%d inliers, %d samples, %.3f ms\n",
                int(s.src.size()), 100 * outlier_fraction, grid_rms, r.rms_error_px, r.inliers, r.samples_drawn,
                std::chrono::duration<double, std::milli>(t1 - t0).count());
    // Bound: the transfer error of the fitted G against the true one,
    // RMS over a grid covering the image, under 0.5 px (the noise is
    // 0.5 px per axis per point; 150-210 inliers average most of it out).
    CHECK(grid_rms < 0.5);
    // Bound: at least 95 % of the mismatches are outside the consensus
    // (they are all > 10 px off, the threshold is 2 px).
    CHECK(outliers_rejected >= 0.95 * outliers);
    // Bound: at least 95 % of the true background points are kept (a
    // 0.5 px-per-axis error exceeds 2 px with probability e^-8).
    CHECK(inliers_kept >= 0.95 * inliers);
    // The RMS inlier error is the noise, sigma * sqrt(2) = 0.71 px, not more.
    CHECK(r.rms_error_px > 0.5);
    CHECK(r.rms_error_px < 0.9);
    CHECK(r.samples_drawn <= cap::kRansacMaxIterations);
  }
}

TEST_CASE("the homography fit is deterministic: the same input gives the same bits") {
  const Scene s = noisy_scene(camera_motion(), 200, 0.4, 0.5, 5);
  std::vector<std::uint8_t> m1(s.src.size()), m2(s.src.size());
  const HomographyFitResult a = fit_homography_ransac(span_of(s.src), span_of(s.dst), HomographyFitConfig{}, span_of(m1));
  const HomographyFitResult b = fit_homography_ransac(span_of(s.src), span_of(s.dst), HomographyFitConfig{}, span_of(m2));
  REQUIRE(a.ok());
  for (int i = 0; i < 9; ++i) CHECK(a.H.h[i] == b.H.h[i]);
  CHECK(m1 == m2);
  CHECK(a.samples_drawn == b.samples_drawn);
}

TEST_CASE("homography fit failures (too few points, collinear points, no consensus) are reported, not fitted") {
  std::vector<std::uint8_t> mask(64, 9);
  HomographyFitConfig config;

  SUBCASE("fewer points than the minimal sample") {
    const std::vector<Point2f> p{{0, 0}, {10, 0}, {0, 10}};
    const HomographyFitResult r = fit_homography_ransac(span_of(p), span_of(p), config, span_of(mask));
    CHECK(r.status == HomographyFitStatus::kTooFewPoints);
    CHECK_FALSE(r.ok());
    CHECK(mask[0] == 0);
  }
  SUBCASE("fewer points than min_inliers") {
    std::vector<Point2f> p;
    for (int i = 0; i < config.min_inliers - 1; ++i) p.push_back(Point2f{float(i * 37 % 100), float(i * 61 % 90)});
    const HomographyFitResult r = fit_homography_ransac(span_of(p), span_of(p), config, span_of(mask));
    CHECK(r.status == HomographyFitStatus::kTooFewPoints);
  }
  SUBCASE("all points on one line") {
    std::vector<Point2f> p, q;
    for (int i = 0; i < 30; ++i) {
      p.push_back(Point2f{float(10 + 7 * i), float(20 + 3 * i)});
      q.push_back(Point2f{float(12 + 7 * i), float(21 + 3 * i)});
    }
    const HomographyFitResult r = fit_homography_ransac(span_of(p), span_of(q), config, span_of(mask));
    CHECK(r.status == HomographyFitStatus::kDegenerate);
    Homography dlt;
    CHECK_FALSE(fit_homography_dlt(span_of(p), span_of(q), Span<const std::uint8_t>(), &dlt));
    const Homography identity;
    CHECK(max_relative_difference(r.H, identity) == 0.0);
  }
  SUBCASE("unrelated points: no consensus of min_inliers") {
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> u(0.0f, 640.0f);
    std::vector<Point2f> p, q;
    for (int i = 0; i < 40; ++i) {
      p.push_back(Point2f{u(rng), u(rng)});
      q.push_back(Point2f{u(rng), u(rng)});
    }
    const HomographyFitResult r = fit_homography_ransac(span_of(p), span_of(q), config, span_of(mask));
    CHECK(r.status == HomographyFitStatus::kTooFewInliers);
    CHECK(r.inliers < config.min_inliers);
    for (int i = 0; i < 40; ++i) CHECK(mask[std::size_t(i)] == 0);
  }
  SUBCASE("a mask shorter than the points") {
    const Scene s = noisy_scene(camera_motion(), 80, 0.0, 0.0, 1);
    const HomographyFitResult r =
        fit_homography_ransac(span_of(s.src), span_of(s.dst), config, Span<std::uint8_t>(mask.data(), 79));
    CHECK(r.status == HomographyFitStatus::kSizeMismatch);
  }
}

TEST_CASE("every homography fit status has its own name") {
  const HomographyFitStatus all[] = {HomographyFitStatus::kOk, HomographyFitStatus::kSizeMismatch,
                                     HomographyFitStatus::kTooFewPoints, HomographyFitStatus::kDegenerate,
                                     HomographyFitStatus::kTooFewInliers};
  for (const auto a : all)
    for (const auto b : all)
      if (a != b) CHECK(std::string(to_string(a)) != std::string(to_string(b)));
  CHECK(std::string(to_string(HomographyFitStatus::kTooFewInliers)) == "too few inliers");
}
