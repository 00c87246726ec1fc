// See homography.hpp: seed 001 section III.1.a.iii (the global perspective
// transformation G_t), solved by RANSAC + normalised DLT + Levenberg-Marquardt.
// Every Eigen object here is fixed-size (3x3, 8x8, 9x9): no heap.
#include "algo/motion/homography.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "algo/common/park_miller.hpp"

namespace loom {

namespace {

using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Mat8 = Eigen::Matrix<double, 8, 8>;
using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

constexpr int kSampleSize = 4;

Mat3 to_mat(const Homography& H) { return Eigen::Map<const Mat3>(H.h); }
Homography from_mat(const Mat3& m) {
  Homography H;
  Eigen::Map<Mat3>(H.h) = m;
  return H;
}

// Hartley normalisation: centroid to the origin, mean distance sqrt(2).
struct Normaliser {
  double cx = 0, cy = 0, s = 1;
  Mat3 matrix() const {
    Mat3 t;
    t << s, 0, -s * cx, 0, s, -s * cy, 0, 0, 1;
    return t;
  }
  Mat3 inverse() const {
    Mat3 t;
    t << 1 / s, 0, cx, 0, 1 / s, cy, 0, 0, 1;
    return t;
  }
};

// Calls for_each(visit) where visit(p, q) receives every selected pair.
template <typename ForEach>
bool normalisers(const ForEach& for_each, Normaliser* ns, Normaliser* nd) {
  double n = 0, sx = 0, sy = 0, dx = 0, dy = 0;
  for_each([&](const Point2f& p, const Point2f& q) {
    n += 1;
    sx += p.x;
    sy += p.y;
    dx += q.x;
    dy += q.y;
  });
  if (n < kSampleSize) return false;
  ns->cx = sx / n;
  ns->cy = sy / n;
  nd->cx = dx / n;
  nd->cy = dy / n;
  double rs = 0, rd = 0;
  for_each([&](const Point2f& p, const Point2f& q) {
    rs += std::hypot(p.x - ns->cx, p.y - ns->cy);
    rd += std::hypot(q.x - nd->cx, q.y - nd->cy);
  });
  if (rs <= 1e-12 * n || rd <= 1e-12 * n) return false;  // all points coincide
  ns->s = std::sqrt(2.0) * n / rs;
  nd->s = std::sqrt(2.0) * n / rd;
  return true;
}

// H&Z Alg. 4.2. The null vector of A^T A (accumulated two rows per pair, so
// A itself, 2n x 9, is never stored) is the eigenvector of its smallest
// eigenvalue. A second eigenvalue near zero means a family of solutions.
template <typename ForEach>
bool dlt(const ForEach& for_each, Mat3* H_out, Normaliser* ns_out = nullptr, Normaliser* nd_out = nullptr) {
  Normaliser ns, nd;
  if (!normalisers(for_each, &ns, &nd)) return false;
  Mat9 ata = Mat9::Zero();
  for_each([&](const Point2f& p, const Point2f& q) {
    const double x = ns.s * (p.x - ns.cx), y = ns.s * (p.y - ns.cy);
    const double u = nd.s * (q.x - nd.cx), v = nd.s * (q.y - nd.cy);
    Vec9 r1, r2;
    r1 << -x, -y, -1, 0, 0, 0, u * x, u * y, u;
    r2 << 0, 0, 0, -x, -y, -1, v * x, v * y, v;
    ata.noalias() += r1 * r1.transpose();
    ata.noalias() += r2 * r2.transpose();
  });
  const Eigen::SelfAdjointEigenSolver<Mat9> eig(ata);
  if (eig.info() != Eigen::Success) return false;
  const Vec9& ev = eig.eigenvalues();  // ascending
  if (!(ev(1) > 1e-10 * ev(8))) return false;
  const Vec9 h = eig.eigenvectors().col(0);
  const Mat3 hn = Eigen::Map<const Mat3>(h.data());
  *H_out = nd.inverse() * hn * ns.matrix();
  if (ns_out) *ns_out = ns;
  if (nd_out) *nd_out = nd;
  return true;
}

bool normalise(Mat3* m) {
  const double h22 = (*m)(2, 2);
  const double norm = m->norm();
  if (!(norm > 0) || !std::isfinite(norm)) return false;
  if (std::fabs(h22) > 1e-12 * norm)
    *m /= h22;
  else
    *m /= norm;
  return true;
}

// Squared forward transfer error || q - H p ||^2; infinite behind the
// vanishing line (third coordinate <= 0 after normalisation to H22 = 1).
double transfer_error_sq(const Mat3& H, const Point2f& p, const Point2f& q) {
  const double w = H(2, 0) * p.x + H(2, 1) * p.y + H(2, 2);
  if (!(w > 0)) return std::numeric_limits<double>::infinity();
  const double x = (H(0, 0) * p.x + H(0, 1) * p.y + H(0, 2)) / w;
  const double y = (H(1, 0) * p.x + H(1, 1) * p.y + H(1, 2)) / w;
  const double ex = x - q.x, ey = y - q.y;
  return ex * ex + ey * ey;
}

// Inlier count and sum of their squared errors; writes `mask` when non-empty.
int count_inliers(const Mat3& H, Span<const Point2f> src, Span<const Point2f> dst, double threshold_sq,
                  double* sum_sq, Span<std::uint8_t> mask) {
  int k = 0;
  double sum = 0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const double e = transfer_error_sq(H, src[i], dst[i]);
    const bool in = e <= threshold_sq;
    if (!mask.empty()) mask[i] = in ? 1 : 0;
    if (in) {
      ++k;
      sum += e;
    }
  }
  *sum_sq = sum;
  return k;
}

// A sample is degenerate when any three of its points are (nearly)
// collinear in src or in dst (the angle at a vertex under ~0.6 deg), or when
// a triple's orientation flips: a real camera motion does not mirror the
// background, and such samples give folded, useless homographies.
bool sample_degenerate(const Point2f* p, const Point2f* q) {
  static constexpr int kTriples[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  constexpr double kMinSine = 0.01;
  for (const auto& t : kTriples) {
    const double cp = cross(p[t[0]], p[t[1]], p[t[2]]);
    const double cq = cross(q[t[0]], q[t[1]], q[t[2]]);
    const double lp = std::hypot(p[t[1]].x - p[t[0]].x, p[t[1]].y - p[t[0]].y) *
                      std::hypot(p[t[2]].x - p[t[0]].x, p[t[2]].y - p[t[0]].y);
    const double lq = std::hypot(q[t[1]].x - q[t[0]].x, q[t[1]].y - q[t[0]].y) *
                      std::hypot(q[t[2]].x - q[t[0]].x, q[t[2]].y - q[t[0]].y);
    if (std::fabs(cp) <= kMinSine * lp || std::fabs(cq) <= kMinSine * lq) return true;
    if ((cp > 0) != (cq > 0)) return true;
  }
  return false;
}

// Four distinct indices in [0, n), uniformly, with a fixed number of draws:
// the r-th draw picks among the n - r indices not yet taken.
void draw_sample(ParkMiller* rng, std::size_t n, std::size_t* idx) {
  std::size_t sorted[kSampleSize];
  for (int r = 0; r < kSampleSize; ++r) {
    std::size_t v = rng->next() % (n - static_cast<std::size_t>(r));
    int pos = 0;
    for (; pos < r && v >= sorted[pos]; ++pos) ++v;  // skip the taken ones, in order
    for (int j = r; j > pos; --j) sorted[j] = sorted[j - 1];
    sorted[pos] = v;
    idx[r] = v;
  }
}

// Samples needed to draw an all-inlier one with probability `confidence`.
int adaptive_sample_count(double inlier_fraction, double confidence, int cap_samples) {
  const double w4 = std::pow(inlier_fraction, kSampleSize);
  if (w4 >= 1.0) return 1;
  const double denom = std::log1p(-w4);
  if (!(denom < 0)) return cap_samples;
  const double needed = std::ceil(std::log1p(-confidence) / denom);
  return needed >= cap_samples ? cap_samples : std::max(1, static_cast<int>(needed));
}

// Levenberg-Marquardt on sum over the masked pairs of || q - H p ||^2, in
// the DLT's normalised coordinates (which keeps J^T J well conditioned; the
// cost differs from the pixel one by the constant factor nd.s^2), with
// H22 = 1 fixed and the other 8 entries free.
bool refine_lm(Span<const Point2f> src, Span<const Point2f> dst, Span<const std::uint8_t> mask, int iterations,
               Mat3* H) {
  Normaliser ns, nd;
  const auto for_each = [&](const auto& visit) {
    for (std::size_t i = 0; i < src.size(); ++i)
      if (mask[i]) visit(src[i], dst[i]);
  };
  if (!normalisers(for_each, &ns, &nd)) return false;
  Mat3 hn = nd.matrix() * (*H) * ns.inverse();
  if (!(std::fabs(hn(2, 2)) > 1e-9 * hn.norm())) return false;
  hn /= hn(2, 2);
  Vec8 params = Eigen::Map<const Vec9>(hn.data()).head<8>();

  // Cost, and (when wanted) J^T J and J^T r of the residual q - H p.
  const auto evaluate = [&](const Vec8& h, Mat8* jtj, Vec8* jtr) {
    double cost = 0;
    if (jtj) {
      jtj->setZero();
      jtr->setZero();
    }
    bool finite = true;
    for_each([&](const Point2f& p, const Point2f& q) {
      const double x = ns.s * (p.x - ns.cx), y = ns.s * (p.y - ns.cy);
      const double u = nd.s * (q.x - nd.cx), v = nd.s * (q.y - nd.cy);
      const double w = h(6) * x + h(7) * y + 1.0;
      if (!(w > 0)) {
        finite = false;
        return;
      }
      const double iw = 1.0 / w;
      const double xp = (h(0) * x + h(1) * y + h(2)) * iw;
      const double yp = (h(3) * x + h(4) * y + h(5)) * iw;
      const double rx = u - xp, ry = v - yp;
      cost += rx * rx + ry * ry;
      if (!jtj) return;
      Vec8 jx, jy;
      jx << x * iw, y * iw, iw, 0, 0, 0, -x * xp * iw, -y * xp * iw;
      jy << 0, 0, 0, x * iw, y * iw, iw, -x * yp * iw, -y * yp * iw;
      jtj->noalias() += jx * jx.transpose();
      jtj->noalias() += jy * jy.transpose();
      *jtr += jx * rx + jy * ry;
    });
    return finite ? cost : std::numeric_limits<double>::infinity();
  };

  Mat8 jtj;
  Vec8 jtr;
  double cost = evaluate(params, &jtj, &jtr);
  if (!std::isfinite(cost)) return false;
  double lambda = 1e-3;
  for (int it = 0; it < iterations && cost > 0; ++it) {
    Mat8 damped = jtj;
    for (int d = 0; d < 8; ++d) damped(d, d) += lambda * (jtj(d, d) > 0 ? jtj(d, d) : 1.0);
    const Vec8 step = damped.ldlt().solve(jtr);
    if (!step.allFinite()) break;
    const Vec8 trial = params + step;
    const double trial_cost = evaluate(trial, nullptr, nullptr);
    if (trial_cost < cost) {
      params = trial;
      cost = evaluate(params, &jtj, &jtr);
      lambda = std::max(lambda * 0.1, 1e-12);
      if (step.norm() <= 1e-13 * (1.0 + params.norm())) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) break;
    }
  }
  Vec9 h9;
  h9 << params, 1.0;
  *H = nd.inverse() * Eigen::Map<const Mat3>(h9.data()) * ns.matrix();
  return normalise(H);
}

}  // namespace

bool normalise_homography(Homography* H) {
  Mat3 m = to_mat(*H);
  if (!normalise(&m)) return false;
  *H = from_mat(m);
  return true;
}

Point2f apply_homography(const Homography& H, const Point2f& p) {
  const double w = H.h[6] * p.x + H.h[7] * p.y + H.h[8];
  const double x = (H.h[0] * p.x + H.h[1] * p.y + H.h[2]) / w;
  const double y = (H.h[3] * p.x + H.h[4] * p.y + H.h[5]) / w;
  return Point2f{static_cast<float>(x), static_cast<float>(y)};
}

bool invert_homography(const Homography& H, Homography* inverse) {
  const Mat3 m = to_mat(H);
  const double scale = m.cwiseAbs().maxCoeff();
  const double det = m.determinant();
  if (!(std::fabs(det) > 1e-12 * scale * scale * scale)) return false;
  Mat3 inv = m.inverse();
  if (!normalise(&inv)) return false;
  *inverse = from_mat(inv);
  return true;
}

Homography compose(const Homography& outer, const Homography& inner) {
  Mat3 m = to_mat(outer) * to_mat(inner);
  if (!normalise(&m)) return Homography{};
  return from_mat(m);
}

const char* to_string(HomographyFitStatus status) {
  switch (status) {
    case HomographyFitStatus::kOk:
      return "ok";
    case HomographyFitStatus::kSizeMismatch:
      return "size mismatch";
    case HomographyFitStatus::kTooFewPoints:
      return "too few points";
    case HomographyFitStatus::kDegenerate:
      return "degenerate";
    case HomographyFitStatus::kTooFewInliers:
      return "too few inliers";
  }
  return "unknown";
}

bool fit_homography_dlt(Span<const Point2f> src, Span<const Point2f> dst, Span<const std::uint8_t> mask,
                        Homography* H) {
  if (dst.size() != src.size() || (!mask.empty() && mask.size() < src.size())) return false;
  const auto for_each = [&](const auto& visit) {
    for (std::size_t i = 0; i < src.size(); ++i)
      if (mask.empty() || mask[i]) visit(src[i], dst[i]);
  };
  Mat3 m;
  if (!dlt(for_each, &m) || !normalise(&m)) return false;
  *H = from_mat(m);
  return true;
}

HomographyFitResult fit_homography_ransac(Span<const Point2f> src, Span<const Point2f> dst,
                                          const HomographyFitConfig& config, Span<std::uint8_t> inlier_mask) {
  HomographyFitResult result;
  const std::size_t n = src.size();
  if (dst.size() != n || inlier_mask.size() < n) {
    result.status = HomographyFitStatus::kSizeMismatch;
    return result;
  }
  Span<std::uint8_t> mask(inlier_mask.data(), n);
  for (std::size_t i = 0; i < n; ++i) mask[i] = 0;
  const int min_inliers = std::max(config.min_inliers, kSampleSize);
  if (n < static_cast<std::size_t>(min_inliers)) {
    result.status = HomographyFitStatus::kTooFewPoints;
    return result;
  }
  const double threshold_sq = config.inlier_threshold_px * config.inlier_threshold_px;
  const int max_samples = std::max(1, std::min(config.max_iterations, cap::kRansacMaxIterations));
  const Span<std::uint8_t> no_mask;

  // 1. RANSAC over minimal samples.
  ParkMiller rng = ParkMiller::seeded(config.seed);
  Mat3 best = Mat3::Identity();
  int best_k = 0;
  double best_sum = 0;
  int limit = max_samples;
  int drawn = 0;
  for (; drawn < limit; ++drawn) {
    std::size_t idx[kSampleSize];
    draw_sample(&rng, n, idx);
    Point2f p[kSampleSize], q[kSampleSize];
    for (int j = 0; j < kSampleSize; ++j) {
      p[j] = src[idx[j]];
      q[j] = dst[idx[j]];
    }
    if (sample_degenerate(p, q)) continue;
    const auto sample = [&](const auto& visit) {
      for (int j = 0; j < kSampleSize; ++j) visit(p[j], q[j]);
    };
    Mat3 model;
    if (!dlt(sample, &model) || !normalise(&model)) continue;
    double sum = 0;
    const int k = count_inliers(model, src, dst, threshold_sq, &sum, no_mask);
    if (k > best_k || (k == best_k && k > 0 && sum < best_sum)) {
      best_k = k;
      best_sum = sum;
      best = model;
      limit = std::min(limit, adaptive_sample_count(double(k) / double(n), config.confidence, max_samples));
    }
  }
  result.samples_drawn = drawn;
  if (best_k == 0) {
    result.status = HomographyFitStatus::kDegenerate;
    return result;
  }

  // 2. Refinement: DLT on the consensus, then LM; each step is kept only if
  // its consensus is at least as large.
  double sum = 0;
  int k = count_inliers(best, src, dst, threshold_sq, &sum, mask);
  if (k >= min_inliers) {
    Homography refit;
    if (fit_homography_dlt(src, dst, mask, &refit)) {
      const Mat3 m = to_mat(refit);
      double s2 = 0;
      const int k2 = count_inliers(m, src, dst, threshold_sq, &s2, no_mask);
      if (k2 >= k) {
        best = m;
        k = count_inliers(best, src, dst, threshold_sq, &sum, mask);
      }
    }
    Mat3 m = best;
    if (config.refine_iterations > 0 && refine_lm(src, dst, mask, config.refine_iterations, &m)) {
      double s2 = 0;
      const int k2 = count_inliers(m, src, dst, threshold_sq, &s2, no_mask);
      if (k2 >= k) {
        best = m;
        k = count_inliers(best, src, dst, threshold_sq, &sum, mask);
      }
    }
  }
  result.inliers = k;
  if (k < min_inliers) {
    for (std::size_t i = 0; i < n; ++i) mask[i] = 0;
    result.status = HomographyFitStatus::kTooFewInliers;
    return result;
  }
  result.H = from_mat(best);
  result.rms_error_px = std::sqrt(sum / k);
  result.status = HomographyFitStatus::kOk;
  return result;
}

}  // namespace loom
