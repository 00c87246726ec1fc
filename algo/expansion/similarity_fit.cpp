// See similarity_fit.hpp (a departure from seed 000, documented there).
#include "algo/expansion/similarity_fit.hpp"

#include <cmath>

#include "algo/common/park_miller.hpp"

namespace loom {

double Similarity2::scale() const { return std::hypot(a, b); }
double Similarity2::rotation_rad() const { return std::atan2(b, a); }
Point2f Similarity2::apply(const Point2f& p) const {
  return Point2f{static_cast<float>(a * p.x - b * p.y + tx), static_cast<float>(b * p.x + a * p.y + ty)};
}

bool Similarity2::fixed_point(Point2f* centre) const {
  // (I - M) c = t with M = [a -b; b a].
  const double p = 1.0 - a, q = b;  // I - M = [p q; -q p]
  const double det = p * p + q * q;
  if (det < 1e-10) return false;
  centre->x = static_cast<float>((p * tx - q * ty) / det);
  centre->y = static_cast<float>((q * tx + p * ty) / det);
  return true;
}

namespace {

bool model_from_two(const Point2f& p1, const Point2f& p2, const Point2f& q1, const Point2f& q2, Similarity2* m) {
  const double dpx = double(p2.x) - p1.x, dpy = double(p2.y) - p1.y;
  const double dqx = double(q2.x) - q1.x, dqy = double(q2.y) - q1.y;
  const double den = dpx * dpx + dpy * dpy;
  if (den < 1e-6) return false;
  // (a + ib) = dq / dp as complex numbers.
  m->a = (dqx * dpx + dqy * dpy) / den;
  m->b = (dqy * dpx - dqx * dpy) / den;
  m->tx = q1.x - (m->a * p1.x - m->b * p1.y);
  m->ty = q1.y - (m->b * p1.x + m->a * p1.y);
  return true;
}

int count_inliers(Span<const Point2f> ref, Span<const Point2f> cur, const Similarity2& m, float tol,
                  double* residual_sum, Span<std::uint8_t> mask, Span<const std::uint8_t> eligible) {
  const double tol_sq = double(tol) * tol;
  int n = 0;
  double sum = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (!eligible.empty() && !eligible[i]) {
      if (!mask.empty()) mask[i] = 0;
      continue;
    }
    const Point2f q = m.apply(ref[i]);
    const double dx = double(q.x) - cur[i].x, dy = double(q.y) - cur[i].y;
    const double e = dx * dx + dy * dy;
    const bool in = e <= tol_sq;
    if (!mask.empty()) mask[i] = in ? 1 : 0;
    if (in) {
      ++n;
      sum += e;
    }
  }
  *residual_sum = sum;
  return n;
}

bool plausible(const Similarity2& m, const SimilarityFitConfig& c) {
  const double s = m.scale();
  return s >= c.min_scale && s <= c.max_scale && std::fabs(m.rotation_rad()) <= c.max_rotation_rad;
}

}  // namespace

bool fit_similarity_least_squares(Span<const Point2f> ref, Span<const Point2f> cur, Span<const std::uint8_t> mask,
                                  Similarity2* model) {
  double n = 0, mpx = 0, mpy = 0, mqx = 0, mqy = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (!mask[i]) continue;
    n += 1;
    mpx += ref[i].x;
    mpy += ref[i].y;
    mqx += cur[i].x;
    mqy += cur[i].y;
  }
  if (n < 2) return false;
  mpx /= n;
  mpy /= n;
  mqx /= n;
  mqy /= n;
  double sxx = 0, sab = 0, sba = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (!mask[i]) continue;
    const double px = ref[i].x - mpx, py = ref[i].y - mpy;
    const double qx = cur[i].x - mqx, qy = cur[i].y - mqy;
    sxx += px * px + py * py;
    sab += px * qx + py * qy;
    sba += px * qy - py * qx;
  }
  if (sxx < 1e-9) return false;
  model->a = sab / sxx;
  model->b = sba / sxx;
  model->tx = mqx - (model->a * mpx - model->b * mpy);
  model->ty = mqy - (model->b * mpx + model->a * mpy);
  return true;
}

SimilarityFitResult fit_similarity_ransac(Span<const Point2f> ref, Span<const Point2f> cur,
                                          const SimilarityFitConfig& config, Span<std::uint8_t> inlier_mask,
                                          Span<const std::uint8_t> eligible) {
  SimilarityFitResult result;
  const std::size_t n = ref.size();
  if (n < 2 || cur.size() != n || inlier_mask.size() < n) return result;
  if (!eligible.empty() && eligible.size() < n) return result;
  ParkMiller rng = ParkMiller::seeded(config.seed);
  const std::size_t pairs = n * (n - 1) / 2;
  const bool exhaustive = pairs <= std::size_t(config.max_iterations);
  const std::size_t iterations = exhaustive ? pairs : std::size_t(config.max_iterations);
  int best_inliers = 0;
  double best_residual = 0;
  std::size_t ei = 0, ej = 1;
  const Span<std::uint8_t> no_mask;
  for (std::size_t it = 0; it < iterations; ++it) {
    std::size_t i, j;
    if (exhaustive) {
      i = ei;
      j = ej;
      if (++ej == n) {
        ++ei;
        ej = ei + 1;
      }
    } else {
      i = rng.next() % n;
      j = rng.next() % (n - 1);
      if (j >= i) ++j;
    }
    Similarity2 m;
    if (!eligible.empty() && (!eligible[i] || !eligible[j])) continue;
    if (!model_from_two(ref[i], ref[j], cur[i], cur[j], &m) || !plausible(m, config)) continue;
    double residual = 0;
    const int k = count_inliers(ref, cur, m, config.inlier_tolerance_px, &residual, no_mask, eligible);
    if (k > best_inliers || (k == best_inliers && k > 0 && residual < best_residual)) {
      best_inliers = k;
      best_residual = residual;
      result.model = m;
    }
  }
  if (best_inliers < 2) return result;
  double residual = 0;
  count_inliers(ref, cur, result.model, config.inlier_tolerance_px, &residual, inlier_mask, eligible);
  // Two refinement rounds: least squares on the inliers, then re-select.
  for (int round = 0; round < 2; ++round) {
    Similarity2 refined;
    if (!fit_similarity_least_squares(ref, cur, Span<const std::uint8_t>(inlier_mask.data(), n), &refined) ||
        !plausible(refined, config))
      break;
    Span<std::uint8_t> trial(inlier_mask.data(), n);
    const int k = count_inliers(ref, cur, refined, config.inlier_tolerance_px, &residual, trial, eligible);
    result.model = refined;
    best_inliers = k;
  }
  result.inliers = count_inliers(ref, cur, result.model, config.inlier_tolerance_px, &residual, inlier_mask, eligible);
  result.ok = result.inliers >= 2;
  return result;
}

}  // namespace loom
