// Seed 000, Eq. (3)-(4): the convex hull and its shoelace area.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "algo/common/geometry.hpp"

using loom::Point2f;
using loom::Span;

namespace {
std::vector<Point2f> hull_of(std::vector<Point2f> points) {
  std::vector<Point2f> hull(points.size() + 1);
  const std::size_t n = loom::convex_hull(Span<Point2f>(points.data(), points.size()), Span<Point2f>(hull.data(), hull.size()));
  hull.resize(n);
  return hull;
}
double area(const std::vector<Point2f>& polygon) {
  return loom::polygon_area(Span<const Point2f>(polygon.data(), polygon.size()));
}
}  // namespace

TEST_CASE("the hull of a square with inner and edge points is its four corners") {
  const std::vector<Point2f> pts = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {2, 2}, {1, 3}, {2, 0}, {4, 2}};
  const auto hull = hull_of(pts);
  REQUIRE(hull.size() == 4);
  CHECK(area(hull) == doctest::Approx(16.0));
}

TEST_CASE("degenerate point sets give degenerate hulls of zero area") {
  CHECK(hull_of({}).empty());
  CHECK(hull_of({{1, 1}}).size() == 1);
  CHECK(hull_of({{1, 1}, {1, 1}, {1, 1}}).size() == 1);
  const auto segment = hull_of({{0, 0}, {1, 1}, {2, 2}, {3, 3}});
  CHECK(segment.size() == 2);
  CHECK(area(segment) == 0.0);
}

TEST_CASE("the shoelace area matches hand values for a triangle and an L shape (Eq. 4)") {
  CHECK(area({{0, 0}, {4, 0}, {0, 3}}) == doctest::Approx(6.0));
  // Orientation does not change the magnitude.
  CHECK(area({{0, 3}, {4, 0}, {0, 0}}) == doctest::Approx(6.0));
  // A non-convex simple polygon (Eq. 4 holds for any simple polygon).
  CHECK(area({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}) == doctest::Approx(3.0));
}

TEST_CASE("random point sets: every point lies in the hull, the hull is convex, and its area bounds every triangle") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-100.0f, 100.0f);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Point2f> pts(3 + trial * 3);
    for (Point2f& p : pts) p = Point2f{u(rng), u(rng)};
    const auto hull = hull_of(pts);
    REQUIRE(hull.size() >= 3);
    // Convex, one orientation: every turn has the same sign.
    const double first = loom::cross(hull[0], hull[1], hull[2]);
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const double c = loom::cross(hull[i], hull[(i + 1) % hull.size()], hull[(i + 2) % hull.size()]);
      CHECK(c * first > 0.0);
    }
    // Every input point is inside or on the boundary.
    for (const Point2f& p : pts)
      for (std::size_t i = 0; i < hull.size(); ++i)
        CHECK(loom::cross(hull[i], hull[(i + 1) % hull.size()], p) * first >= -1e-3);
    const double a = area(hull);
    for (std::size_t i = 0; i + 2 < pts.size(); i += 3) CHECK(a + 1e-6 >= area({pts[i], pts[i + 1], pts[i + 2]}));
  }
}

TEST_CASE("scaling a point set by s scales its hull area by s squared (the identity behind Eq. 6)") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 50.0f);
  std::vector<Point2f> pts(40), scaled(40);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i] = Point2f{u(rng), u(rng)};
    scaled[i] = Point2f{10 + 1.3f * (pts[i].x - 10), 20 + 1.3f * (pts[i].y - 20)};
  }
  CHECK(area(hull_of(scaled)) / area(hull_of(pts)) == doctest::Approx(1.69).epsilon(1e-4));
}

TEST_CASE("the bounding box holds the extreme points P_l, P_r, P_u, P_d (Fig. 10)") {
  const std::vector<Point2f> pts = {{3, 5}, {-1, 2}, {7, 1}, {2, 9}};
  const loom::BoundingBox b = loom::bounding_box(Span<const Point2f>(pts.data(), pts.size()));
  CHECK(b.min_x == -1);
  CHECK(b.max_x == 7);
  CHECK(b.min_y == 1);
  CHECK(b.max_y == 9);
}
