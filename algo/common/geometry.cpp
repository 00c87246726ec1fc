// Seed 000 (size expansion), Eq. (3)-(4) and Fig. 10. See geometry.hpp.
#include "algo/common/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace loom {

double cross(const Point2f& o, const Point2f& a, const Point2f& b) {
  return (double(a.x) - o.x) * (double(b.y) - o.y) - (double(a.y) - o.y) * (double(b.x) - o.x);
}

std::size_t convex_hull(Span<Point2f> points, Span<Point2f> hull_out) {
  const std::size_t n = points.size();
  if (n == 0 || hull_out.size() < n + 1) return 0;
  std::sort(points.begin(), points.end(), [](const Point2f& a, const Point2f& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  // Drop exact duplicates so degenerate inputs give 1 or 2 vertices.
  std::size_t unique_n = 1;
  for (std::size_t i = 1; i < n; ++i)
    if (points[i].x != points[unique_n - 1].x || points[i].y != points[unique_n - 1].y)
      points[unique_n++] = points[i];
  if (unique_n < 3) {
    for (std::size_t i = 0; i < unique_n; ++i) hull_out[i] = points[i];
    return unique_n;
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < unique_n; ++i) {  // lower chain
    while (k >= 2 && cross(hull_out[k - 2], hull_out[k - 1], points[i]) <= 0.0) --k;
    hull_out[k++] = points[i];
  }
  for (std::size_t i = unique_n - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull_out[k - 2], hull_out[k - 1], points[i]) <= 0.0) --k;
    hull_out[k++] = points[i];
  }
  return k - 1;  // the last point repeats the first
}

double polygon_area(Span<const Point2f> polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return 0.0;
  double twice = 0.0;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
    twice += double(polygon[j].x) * polygon[i].y - double(polygon[i].x) * polygon[j].y;
  return std::fabs(twice) * 0.5;
}

BoundingBox bounding_box(Span<const Point2f> points) {
  BoundingBox box;
  if (points.empty()) return box;
  box.min_x = box.max_x = points[0].x;
  box.min_y = box.max_y = points[0].y;
  for (const Point2f& p : points) {
    box.min_x = std::min(box.min_x, p.x);
    box.max_x = std::max(box.max_x, p.x);
    box.min_y = std::min(box.min_y, p.y);
    box.max_y = std::max(box.max_y, p.y);
  }
  return box;
}

}  // namespace loom
