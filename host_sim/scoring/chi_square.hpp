// The chi-square distribution for the consistency checks of the host tools
// (loom_sim state-eval, docs/obstacle-state.md, "Consistency"): a filter
// whose covariance is right has normalised errors e^T P^-1 e distributed as
// chi-square with the error's dimension as degrees of freedom; the mean of K
// independent such values times K is chi-square with K dof degrees.
#pragma once

namespace loom::host {

// P(X <= x) for X chi-square with `dof` > 0 degrees of freedom (the
// regularised lower incomplete gamma P(dof / 2, x / 2)); 0 for x <= 0.
double chi_square_cdf(double x, double dof);
// The x with chi_square_cdf(x, dof) = p, p in (0, 1) (bisection to 1e-12
// relative); NaN for p outside (0, 1) or dof <= 0.
double chi_square_quantile(double p, double dof);

// The two-sided band a mean of `samples` independent chi-square(dof)
// values falls in with probability `confidence` (0.95: 2.5 % on each
// side): [q((1 - c) / 2, K dof) / K, q((1 + c) / 2, K dof) / K].
struct ChiSquareBand {
  double low = 0.0, high = 0.0;
  bool contains(double mean) const { return mean >= low && mean <= high; }
};
ChiSquareBand mean_chi_square_band(int samples, double dof, double confidence);

}  // namespace loom::host
