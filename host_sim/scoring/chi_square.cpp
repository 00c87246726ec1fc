// See chi_square.hpp. The regularised incomplete gamma function by its
// series (x < a + 1) and its continued fraction (otherwise, modified Lentz).
#include "host_sim/scoring/chi_square.hpp"

#include <cmath>
#include <limits>

namespace loom::host {
namespace {

constexpr int kMaxTerms = 1000;
constexpr double kTiny = 1e-300;
constexpr double kEpsilon = 1e-15;

// P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0.
double lower_regularised_gamma(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < kMaxTerms; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * kEpsilon) break;
    }
    return sum * std::exp(log_prefix);
  }
  // Q(a, x) by the continued fraction 1 / (x + 1 - a - 1 (1 - a) / (x + 3 - a - ...)).
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int n = 1; n < kMaxTerms; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kEpsilon) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double chi_square_cdf(double x, double dof) {
  if (!(dof > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return lower_regularised_gamma(0.5 * dof, 0.5 * x);
}

double chi_square_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  double lo = 0.0, hi = dof + 10.0 * std::sqrt(2.0 * dof) + 10.0;
  while (chi_square_cdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ChiSquareBand mean_chi_square_band(int samples, double dof, double confidence) {
  ChiSquareBand band;
  if (samples <= 0) return ChiSquareBand{std::nan(""), std::nan("")};
  const double k = static_cast<double>(samples);
  band.low = chi_square_quantile(0.5 * (1.0 - confidence), k * dof) / k;
  band.high = chi_square_quantile(0.5 * (1.0 + confidence), k * dof) / k;
  return band;
}

}  // namespace loom::host
