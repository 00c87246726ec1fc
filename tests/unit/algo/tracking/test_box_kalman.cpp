// The constant-velocity box Kalman filter (algo/tracking/box_kalman.hpp, seed 001
// section III.2). The expected numbers are worked out by hand from the
// model's formulas on a 1-D reduced case, not read back from the program.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "algo/tracking/box_kalman.hpp"

using namespace loom;

namespace {

BoxKalmanConfig hand_config() {
  BoxKalmanConfig c;
  c.centre_accel_psd_px2_per_s3 = 40000.0;  // q
  c.size_accel_psd_px2_per_s3 = 10000.0;
  c.centre_noise_px = 2.0;                  // R_cx = 4
  c.size_noise_px = 4.0;
  c.initial_centre_velocity_std_pxps = 200.0;  // P_v0 = 40000
  c.initial_size_velocity_std_pxps = 50.0;
  c.min_size_px = 1.0;
  return c;
}

bool same(const BoxKalman& a, const BoxState& x, const BoxCovariance& P) {
  return a.state() == x && a.covariance() == P;
}

}  // namespace

// The cx axis is decoupled from the others (P stays block diagonal per
// (position, rate) pair), so one axis is a 1-D constant-velocity filter:
//   after initialise:  P = [4 0; 0 40000], x = [100, 0]
//   predict dt = 0.1:  P = F P F^T + Q,  F = [1 0.1; 0 1],
//                      Q = q [dt^3/3 dt^2/2; dt^2/2 dt] = [13.333 200; 200 4000]
//     P11 = 4 + 0.01 * 40000 + 13.333 = 417.333
//     P12 = 0.1 * 40000 + 200         = 4200
//     P22 = 40000 + 4000              = 44000
//   update z = 110:    S = P11 + 4 = 421.333, K = [P11, P12] / S
//     x = [100 + 10 K1, 10 K2] = [109.905, 99.684]
//     P11 = P11 R / S = 3.9620, P12 = P12 R / S = 39.873, P22 = P22 - P12^2 / S = 2132.9
TEST_CASE("Kalman box filter: predict and update match the hand-worked 1-D case") {
  BoxKalman f(hand_config());
  REQUIRE(f.initialise(BoxMeasurement(100, 50, 20, 10)));
  CHECK(f.covariance()(0, 0) == doctest::Approx(4.0));
  CHECK(f.covariance()(4, 4) == doctest::Approx(40000.0));

  REQUIRE(f.predict(0.1));
  const double P11 = 4.0 + 0.01 * 40000.0 + 40000.0 * 0.001 / 3.0;
  const double P12 = 0.1 * 40000.0 + 40000.0 * 0.01 / 2.0;
  const double P22 = 40000.0 + 40000.0 * 0.1;
  CHECK(P11 == doctest::Approx(417.333).epsilon(1e-5).scale(0));
  CHECK(f.covariance()(0, 0) == doctest::Approx(P11));
  CHECK(f.covariance()(0, 4) == doctest::Approx(P12));
  CHECK(f.covariance()(4, 0) == doctest::Approx(P12));
  CHECK(f.covariance()(4, 4) == doctest::Approx(P22));
  CHECK(f.covariance()(0, 1) == doctest::Approx(0.0));  // axes stay decoupled
  CHECK(f.state()(0) == doctest::Approx(100.0));        // zero rate: the box stays

  // The innovation covariance the gate uses: S = P11 + R on this axis.
  BoxMeasurement y;
  BoxMeasurementCovariance S;
  REQUIRE(f.innovation(BoxMeasurement(110, 50, 20, 10), &y, &S));
  CHECK(y(0) == doctest::Approx(10.0));
  CHECK(S(0, 0) == doctest::Approx(P11 + 4.0));
  // Only cx differs, S is block diagonal: d2 = 10^2 / S11.
  CHECK(f.mahalanobis_squared(BoxMeasurement(110, 50, 20, 10)) == doctest::Approx(100.0 / (P11 + 4.0)));

  REQUIRE(f.update(BoxMeasurement(110, 50, 20, 10)));
  const double s = P11 + 4.0;
  CHECK(f.state()(0) == doctest::Approx(100.0 + 10.0 * P11 / s));
  CHECK(f.state()(0) == doctest::Approx(109.905).epsilon(1e-5).scale(0));
  CHECK(f.state()(4) == doctest::Approx(10.0 * P12 / s));
  CHECK(f.state()(4) == doctest::Approx(99.684).epsilon(1e-5).scale(0));
  CHECK(f.covariance()(0, 0) == doctest::Approx(P11 * 4.0 / s));
  CHECK(f.covariance()(0, 4) == doctest::Approx(P12 * 4.0 / s));
  CHECK(f.covariance()(4, 4) == doctest::Approx(P22 - P12 * P12 / s));
  CHECK(f.state()(1) == doctest::Approx(50.0));  // an exact measurement of cy leaves it
}

TEST_CASE("Kalman box filter: the process noise is the white-acceleration integral per axis") {
  const BoxKalmanConfig c = hand_config();
  const auto Q = BoxKalman::process_noise(0.2, c);
  // size axis w: q = 10000, dt = 0.2: dt^3/3 q = 26.667, dt^2/2 q = 200, dt q = 2000.
  CHECK(Q(2, 2) == doctest::Approx(10000.0 * 0.008 / 3.0));
  CHECK(Q(2, 6) == doctest::Approx(200.0));
  CHECK(Q(6, 6) == doctest::Approx(2000.0));
  CHECK(Q(0, 2) == doctest::Approx(0.0));
  CHECK((Q - Q.transpose()).norm() == doctest::Approx(0.0));
}

TEST_CASE("Kalman box filter: a far detection is outside the chi-square gate, a near one inside") {
  BoxKalman f(hand_config());
  REQUIRE(f.initialise(BoxMeasurement(100, 100, 20, 20)));
  for (int k = 1; k <= 10; ++k) {  // a steady box: the filter becomes confident
    REQUIRE(f.predict(1.0 / 30.0));
    REQUIRE(f.update(BoxMeasurement(100, 100, 20, 20)));
  }
  REQUIRE(f.predict(1.0 / 30.0));
  const double gate_4dof_99 = 13.28;
  CHECK(f.mahalanobis_squared(BoxMeasurement(102, 99, 21, 20)) < gate_4dof_99);
  CHECK(f.mahalanobis_squared(BoxMeasurement(300, 100, 20, 20)) > gate_4dof_99);
}

TEST_CASE("Kalman box filter: non-finite or degenerate inputs are refused and leave the state unchanged") {
  BoxKalman f(hand_config());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_FALSE(f.predict(0.1));  // not initialised
  CHECK_FALSE(f.initialise(BoxMeasurement(nan, 0, 10, 10)));
  CHECK_FALSE(f.initialise(BoxMeasurement(0, 0, 0, 10)));
  CHECK_FALSE(f.initialised());
  REQUIRE(f.initialise(BoxMeasurement(10, 10, 10, 10)));
  REQUIRE(f.predict(0.05));
  const BoxState x = f.state();
  const BoxCovariance P = f.covariance();
  CHECK_FALSE(f.predict(nan));
  CHECK_FALSE(f.predict(inf));
  CHECK_FALSE(f.predict(-0.01));
  CHECK_FALSE(f.update(BoxMeasurement(nan, 10, 10, 10)));
  CHECK_FALSE(f.update(BoxMeasurement(10, inf, 10, 10)));
  CHECK_FALSE(f.update(BoxMeasurement(10, 10, -3, 10)));
  CHECK(f.mahalanobis_squared(BoxMeasurement(nan, 10, 10, 10)) < 0.0);
  CHECK(same(f, x, P));
}

TEST_CASE("Kalman box filter: width and height stay positive when a shrinking box is predicted far ahead") {
  BoxKalman f(hand_config());
  REQUIRE(f.initialise(BoxMeasurement(50, 50, 10, 10)));
  for (int k = 1; k <= 8; ++k) {  // shrinks by 1 px per frame at 10 Hz: -10 px/s
    REQUIRE(f.predict(0.1));
    REQUIRE(f.update(BoxMeasurement(50, 50, 10 - k, 10 - k)));
  }
  CHECK(f.state()(6) < -5.0);
  REQUIRE(f.predict(2.0));  // would be about -18 px without the guard
  CHECK(f.state()(2) >= 1.0);
  CHECK(f.state()(3) >= 1.0);
  CHECK(f.time_to_contact_s() == doctest::Approx(-1.0));  // shrinking: no contact
}

TEST_CASE("Kalman box filter: the expansion rate of a linearly growing box matches the analytic rate") {
  // w = 20 + 10 t, h = 10 + 5 t: d ln sqrt(w h)/dt = (10/w + 5/h)/2; at t = 3 s
  // w = 50, h = 25, the rate is (0.2 + 0.2)/2 = 0.2 1/s and the TTC 5 s.
  BoxKalman f(hand_config());
  const double dt = 1.0 / 30.0;
  REQUIRE(f.initialise(BoxMeasurement(200, 100, 20, 10)));
  for (int k = 1; k <= 90; ++k) {
    const double t = k * dt;
    REQUIRE(f.predict(dt));
    REQUIRE(f.update(BoxMeasurement(200, 100, 20 + 10 * t, 10 + 5 * t)));
  }
  const double analytic = 0.5 * (10.0 / 50.0 + 5.0 / 25.0);
  CHECK(analytic == doctest::Approx(0.2));
  CHECK(f.expansion_rate_per_s() == doctest::Approx(analytic).epsilon(0.02).scale(0));
  CHECK(f.time_to_contact_s() == doctest::Approx(1.0 / analytic).epsilon(0.02).scale(0));
}

TEST_CASE("Kalman box filter: the Joseph-form covariance stays symmetric and positive through many updates") {
  BoxKalmanConfig c = hand_config();
  c.centre_noise_px = 1e-4;  // a near-exact measurement, where (I - K H) P loses symmetry
  c.size_noise_px = 1e-4;
  BoxKalman f(c);
  REQUIRE(f.initialise(BoxMeasurement(10, 10, 10, 10)));
  for (int k = 1; k <= 2000; ++k) {
    REQUIRE(f.predict(1.0 / 30.0));
    REQUIRE(f.update(BoxMeasurement(10 + 0.5 * k, 10, 10, 10)));
  }
  const BoxCovariance& P = f.covariance();
  CHECK((P - P.transpose()).cwiseAbs().maxCoeff() == doctest::Approx(0.0));
  const Eigen::SelfAdjointEigenSolver<BoxCovariance> eig(P);
  CHECK(eig.eigenvalues().minCoeff() > 0.0);
}
