// The chi-square distribution of the consistency checks
// (host_sim/scoring/chi_square.hpp): the CDF against the closed forms of 2
// and 1 degrees of freedom, the quantile as its inverse, and the band of a
// mean of K samples against drawn samples.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "host_sim/scoring/chi_square.hpp"

using namespace loom::host;

TEST_CASE("chi-square: the CDF has the closed forms of 1 and 2 degrees of freedom, the quantile inverts it") {
  for (double x : {0.01, 0.3, 1.0, 2.5, 7.0, 20.0}) {
    CAPTURE(x);
    CHECK(chi_square_cdf(x, 2.0) == doctest::Approx(1.0 - std::exp(-x / 2.0)).epsilon(1e-10));
    CHECK(chi_square_cdf(x, 1.0) == doctest::Approx(std::erf(std::sqrt(x / 2.0))).epsilon(1e-10));
  }
  for (double dof : {1.0, 3.0, 6.0, 90.0, 3000.0}) {
    for (double p : {0.025, 0.5, 0.95, 0.975}) {
      CAPTURE(dof);
      CAPTURE(p);
      CHECK(chi_square_cdf(chi_square_quantile(p, dof), dof) == doctest::Approx(p).epsilon(1e-9));
    }
  }
  CHECK(chi_square_cdf(0.0, 3.0) == 0.0);
  CHECK(std::isnan(chi_square_quantile(1.0, 3.0)));
  CHECK(std::isnan(chi_square_quantile(0.5, 0.0)));
}

TEST_CASE("chi-square: the mean of K draws falls in the two-sided 95 % band 95 % of the time") {
  std::mt19937 rng(11);
  std::chi_squared_distribution<double> draw(3.0);
  for (int k : {1, 5, 30}) {
    CAPTURE(k);
    const ChiSquareBand band = mean_chi_square_band(k, 3.0, 0.95);
    CHECK(band.low < 3.0);
    CHECK(band.high > 3.0);
    int inside = 0, below = 0;
    const int trials = 20000;
    for (int i = 0; i < trials; ++i) {
      double sum = 0.0;
      for (int j = 0; j < k; ++j) sum += draw(rng);
      if (band.contains(sum / k)) ++inside;
      if (sum / k < band.low) ++below;
    }
    CHECK(double(inside) / trials == doctest::Approx(0.95).epsilon(0.01));
    CHECK(double(below) / trials == doctest::Approx(0.025).epsilon(0.3));  // two-sided: 2.5 % below
  }
}
