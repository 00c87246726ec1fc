// The collision probability of a trajectory (collision_probability.hpp).
#include "algo/planning/collision_probability.hpp"

#include <algorithm>
#include <cmath>

namespace loom {
namespace {

constexpr double kInvSqrt2 = 0.70710678118654752;
constexpr double kInvSqrt2Pi = 0.39894228040143268;

double normal_cdf(double x) { return 0.5 * std::erfc(-x * kInvSqrt2); }
double normal_pdf(double x) { return kInvSqrt2Pi * std::exp(-0.5 * x * x); }

}  // namespace

float probability_inside_ball(float distance_m, float radius_m, float sigma_m) {
  const double d = std::max(0.0, double(distance_m)), R = std::max(0.0, double(radius_m)), s = double(sigma_m);
  if (!(R > 0.0)) return 0.0f;
  if (!(s > 0.0)) return d < R ? 1.0f : 0.0f;
  double p = 0.0;
  if (d < 1e-3 * s) {
    const double x = R / s;  // the centred chi (3 dof) CDF
    p = 2.0 * normal_cdf(x) - 1.0 - 2.0 * x * normal_pdf(x);
  } else {
    const double a = (R - d) / s, b = (R + d) / s;
    p = normal_cdf(a) + normal_cdf(b) - 1.0 - (s / d) * (normal_pdf(a) - normal_pdf(b));
  }
  return static_cast<float>(std::min(1.0, std::max(0.0, p)));
}

namespace {

// I0(x) exp(-x), x >= 0 (Abramowitz and Stegun 9.8.1, 9.8.2; |error| < 2e-7 relative).
double bessel_i0_scaled(double x) {
  if (x < 3.75) {
    const double t = (x / 3.75) * (x / 3.75);
    const double i0 = 1.0 + t * (3.5156229 + t * (3.0899424 + t * (1.2067492 + t * (0.2659732 + t * (0.0360768 + t * 0.0045813)))));
    return i0 * std::exp(-x);
  }
  const double t = 3.75 / x;
  const double p = 0.39894228 + t * (0.01328592 + t * (0.00225319 + t * (-0.00157565 + t * (0.00916281 +
                   t * (-0.02057706 + t * (0.02635537 + t * (-0.01647633 + t * 0.00392377)))))));
  return p / std::sqrt(x);
}

// 24-point Gauss-Legendre on [-1, 1]: the positive nodes and their weights.
constexpr int kHalfNodes = 12;
constexpr double kNodes[kHalfNodes] = {0.0640568928626056, 0.1911188674736163, 0.3150426796961634, 0.4337935076260451,
                                       0.5454214713888396, 0.6480936519369755, 0.7401241915785544, 0.8200019859739029,
                                       0.8864155270044011, 0.9382745520027328, 0.9747285559713095, 0.9951872199970213};
constexpr double kWeights[kHalfNodes] = {0.1279381953467522, 0.1258374563468283, 0.1216704729278034, 0.1155056680537256,
                                         0.1074442701159656, 0.0976186521041139, 0.0861901615319533, 0.0733464814110803,
                                         0.0592985849154368, 0.0442774388174198, 0.0285313886289337, 0.0123412297999872};

}  // namespace

float probability_inside_disc(float distance_m, float radius_m, float sigma_m) {
  const double d = std::max(0.0, double(distance_m)), R = std::max(0.0, double(radius_m)), s = double(sigma_m);
  if (!(R > 0.0)) return 0.0f;
  if (!(s > 0.0)) return d < R ? 1.0f : 0.0f;
  // The integrand (a Rice density) lives within a few sigma of d.
  const double lo = std::max(0.0, d - 6.0 * s), hi = std::min(R, d + 6.0 * s);
  if (!(hi > lo)) return 0.0f;
  const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo), s2 = s * s;
  double sum = 0.0;
  for (int k = 0; k < kHalfNodes; ++k)
    for (double sign : {-1.0, 1.0}) {
      const double rho = mid + sign * half * kNodes[k];
      // (rho / s^2) exp(-(rho - d)^2 / 2 s^2) [I0(rho d / s^2) exp(-rho d / s^2)]
      sum += kWeights[k] * (rho / s2) * std::exp(-0.5 * (rho - d) * (rho - d) / s2) * bessel_i0_scaled(rho * d / s2);
    }
  return static_cast<float>(std::min(1.0, std::max(0.0, sum * half)));
}

CollisionRisk collision_risk(Span<const TrajectorySample> samples, const PredictedObstacle& obstacle,
                             float zone_radius_m) {
  CollisionRisk risk;
  if (samples.empty()) return risk;
  // The closest approach of the means over the samples.
  std::size_t best = 0;
  float best_d = 0.0f;
  NedPoint miss;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const NedPoint c = predicted_position(obstacle, samples[i].t_s);
    const NedPoint r{c.x_m - samples[i].position.x_m, c.y_m - samples[i].position.y_m, c.z_m - samples[i].position.z_m};
    const float d = std::sqrt(r.x_m * r.x_m + r.y_m * r.y_m + r.z_m * r.z_m);
    if (i == 0 || d < best_d) {
      best = i;
      best_d = d;
      miss = r;
    }
  }
  const float t = samples[best].t_s;
  float sigma = predicted_position_std_m(obstacle, t);
  if (has_range_axis(obstacle) && best_d > 0.0f) {
    // The variance along the miss direction (the header's model).
    const NedPoint& u = obstacle.line_of_sight_ned;
    const float cos_a = (miss.x_m * u.x_m + miss.y_m * u.y_m + miss.z_m * u.z_m) / best_d;
    const float sa = predicted_range_std_m(obstacle, t);
    sigma = std::sqrt(std::max(0.0f, sigma * sigma + (sa * sa - sigma * sigma) * cos_a * cos_a));
  }
  const float contact_m = zone_radius_m + obstacle.radius_m;
  // Does the relative position sweep through the whole cloud over the
  // samples (the encounter reading) or stay in it (the instantaneous one)?
  const TrajectorySample& first = samples[0];
  const TrajectorySample& last = samples[samples.size() - 1];
  const NedPoint c0 = predicted_position(obstacle, first.t_s), c1 = predicted_position(obstacle, last.t_s);
  const NedPoint& p0 = first.position;
  const NedPoint& p1 = last.position;
  const float sx = (c1.x_m - p1.x_m) - (c0.x_m - p0.x_m), sy = (c1.y_m - p1.y_m) - (c0.y_m - p0.y_m),
              sz = (c1.z_m - p1.z_m) - (c0.z_m - p0.z_m);
  const bool sweeps = std::sqrt(sx * sx + sy * sy + sz * sz) >= 2.0f * (contact_m + 2.0f * sigma);
  risk.probability = sweeps ? probability_inside_disc(best_d, contact_m, sigma)
                            : probability_inside_ball(best_d, contact_m, sigma);
  risk.time_s = t;
  risk.distance_m = best_d;
  return risk;
}

}  // namespace loom
