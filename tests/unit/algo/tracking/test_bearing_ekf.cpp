// The bearing / angular-size EKF (algo/tracking/bearing_ekf.hpp, seed 001 sections I
// and III.2): the analytic Jacobian against finite differences, the
// initialisation and prediction against hand values, the update against the
// textbook gain, convergence on simulated approaches with a known time to
// contact, and the guards.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "algo/tracking/bearing_ekf.hpp"

using namespace loom;

namespace {

BearingState state_of(double X, double Y, double Z, double VX, double VY, double VZ, double S) {
  BearingState x;
  x << X, Y, Z, VX, VY, VZ, S;
  return x;
}

}  // namespace

TEST_CASE("bearing EKF: the analytic measurement Jacobian matches central finite differences") {
  const BearingState states[] = {state_of(2.0, -1.0, 25.0, 0.5, 0.0, -3.0, 0.6),
                                 state_of(-0.3, 0.8, 2.0, 0.0, 1.0, 0.0, 0.3),
                                 state_of(10.0, 5.0, 60.0, -2.0, 0.5, 1.0, 1.5)};
  for (const BearingState& x : states) {
    const BearingMeasurementJacobian H = BearingEkf::measurement_jacobian(x);
    BearingMeasurementJacobian numeric;
    for (int j = 0; j < 7; ++j) {
      const double h = 1e-6 * std::fmax(1.0, std::fabs(x(j)));
      BearingState plus = x, minus = x;
      plus(j) += h;
      minus(j) -= h;
      numeric.col(j) = (BearingEkf::measure(plus) - BearingEkf::measure(minus)) / (2 * h);
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 7; ++c) CHECK(H(r, c) == doctest::Approx(numeric(r, c)).epsilon(1e-6).scale(1e-9));
  }
}

TEST_CASE("bearing EKF: initialisation places the obstacle at the prior size's depth along the bearing") {
  BearingEkfConfig c;
  c.prior_size_m = 0.5;
  BearingEkf f(c);
  // s = 0.02 rad of a 0.5 m object: Z = 0.5 / 0.02 = 25 m, X = 0.1 * 25, Y = -0.05 * 25.
  REQUIRE(f.initialise(BearingMeasurement(0.1, -0.05, 0.02)));
  CHECK(f.state()(2) == doctest::Approx(25.0));
  CHECK(f.state()(0) == doctest::Approx(2.5));
  CHECK(f.state()(1) == doctest::Approx(-1.25));
  CHECK(f.size_m() == doctest::Approx(0.5));
  // var Z = (S/s^2)^2 var s + (1/s)^2 var S = 1250^2 * 0.006^2 + 50^2 * 0.25^2.
  const double var_z = 1250.0 * 1250.0 * 0.006 * 0.006 + 50.0 * 50.0 * 0.25 * 0.25;
  CHECK(f.covariance()(2, 2) == doctest::Approx(var_z));
  // cov(Z, S) = (1/s) var S = 50 * 0.0625.
  CHECK(f.covariance()(2, 6) == doctest::Approx(50.0 * 0.0625));
  CHECK(f.covariance()(3, 3) == doctest::Approx(c.prior_obstacle_speed_std_mps * c.prior_obstacle_speed_std_mps));
}

TEST_CASE("bearing EKF: prediction moves the obstacle by its velocity minus the vehicle's own") {
  BearingEkf f;
  REQUIRE(f.initialise(BearingMeasurement(0.0, 0.0, 0.02)));  // Z = 25 m, V = 0
  const double z0 = f.state()(2);
  const double pzz = f.covariance()(2, 2);
  const double pvv = f.covariance()(5, 5);
  REQUIRE(f.predict(0.1, Eigen::Vector3d(1.0, 0.0, 5.0)));
  // p+ = p + dt (V - w) = (0, 0, 25) + 0.1 * (-1, 0, -5).
  CHECK(f.state()(0) == doctest::Approx(-0.1));
  CHECK(f.state()(2) == doctest::Approx(z0 - 0.5));
  // P_zz+ = P_zz + dt^2 P_vv + q dt^3 / 3 (no initial position-velocity correlation).
  const double q = f.config().obstacle_accel_psd_m2_per_s3;
  CHECK(f.covariance()(2, 2) == doctest::Approx(pzz + 0.01 * pvv + q * 0.001 / 3.0));
  CHECK(f.relative_velocity_mps()(2) == doctest::Approx(-5.0));
  CHECK(f.time_to_contact_s() == doctest::Approx((z0 - 0.5) / 5.0));
}

TEST_CASE("bearing EKF: the Joseph-form update equals the textbook gain K = P H^T (H P H^T + R)^-1") {
  BearingEkf f;
  REQUIRE(f.initialise(BearingMeasurement(0.05, 0.02, 0.025)));
  REQUIRE(f.predict(0.2, Eigen::Vector3d(0.0, 0.0, 4.0)));
  const BearingState x = f.state();
  const BearingCovariance P = f.covariance();
  const BearingMeasurement z(0.052, 0.019, 0.0262);
  const BearingMeasurementJacobian H = BearingEkf::measurement_jacobian(x);
  const Eigen::Matrix3d R = BearingEkf::measurement_noise(f.config(), x);
  const Eigen::Matrix3d S = H * P * H.transpose() + R;
  const Eigen::Matrix<double, 7, 3> K = P * H.transpose() * S.inverse();
  const BearingState x_expected = x + K * (z - BearingEkf::measure(x));
  const BearingCovariance P_expected = (BearingCovariance::Identity() - K * H) * P;
  const double d2_expected = (z - BearingEkf::measure(x)).dot(S.inverse() * (z - BearingEkf::measure(x)));
  CHECK(f.mahalanobis_squared(z) == doctest::Approx(d2_expected));
  REQUIRE(f.update(z));
  for (int i = 0; i < 7; ++i) CHECK(f.state()(i) == doctest::Approx(x_expected(i)).epsilon(1e-9).scale(0));
  CHECK((f.covariance() - P_expected).cwiseAbs().maxCoeff() < 1e-9 * P.cwiseAbs().maxCoeff());
  CHECK(f.covariance()(2, 2) < P(2, 2));  // a measurement never adds depth uncertainty
}

TEST_CASE("bearing EKF: on approaches to a static obstacle the TTC converges in every run and the range without bias") {
  // The vehicle flies at 5 m/s along the optical axis towards a static 0.8 m
  // object at (2, -1, 40) m; the filter's size prior is wrong (0.5 m). The
  // TTC (Z / Z') needs no scale and converges in every run. The range needs
  // the scale, which a straight approach gives only through the prior that
  // the obstacle is slow (configured here: a static-obstacle setting); one
  // run can be off by a third, the mean over runs has no bias.
  BearingEkfConfig c;
  c.prior_size_m = 0.5;
  c.prior_size_std_m = 0.3;
  c.prior_obstacle_speed_std_mps = 0.2;
  c.obstacle_accel_psd_m2_per_s3 = 0.02;
  c.size_log_random_walk_per_sqrt_s = 0.0125;  // 1 cm per sqrt(s) on the 0.8 m object: a static one hardly turns
  const double dt = 1.0 / 30.0, size = 0.8;
  const Eigen::Vector3d own(0.0, 0.0, 5.0);
  const int runs = 10;
  double range_ratio_sum = 0.0;
  for (int run = 1; run <= runs; ++run) {
    BearingEkf f(c);
    std::mt19937 rng(static_cast<std::mt19937::result_type>(run));
    std::normal_distribution<double> noise(0.0, 1.0);
    Eigen::Vector3d p(2.0, -1.0, 40.0);
    auto observe = [&]() {
      return BearingMeasurement(p.x() / p.z() + c.bearing_noise * noise(rng),
                                p.y() / p.z() + c.bearing_noise * noise(rng),
                                size / p.z() + 0.3 * c.angular_size_noise * noise(rng));
    };
    // The first observation without noise: the initial depth is then exactly
    // the prior's, 0.5 / (0.8 / 40) (with noise it is off by the size noise,
    // 9 % a sigma here, and a 10 % check fails on some draws).
    REQUIRE(f.initialise(BearingMeasurement(p.x() / p.z(), p.y() / p.z(), size / p.z())));
    CHECK(f.state()(2) == doctest::Approx(25.0).epsilon(1e-9));
    for (int k = 1; k <= 150; ++k) {  // 5 s: from 40 m to 15 m
      p -= dt * own;
      REQUIRE(f.predict(dt, own));
      REQUIRE(f.update(observe()));
    }
    const double true_ttc_s = p.z() / 5.0;
    CHECK(true_ttc_s == doctest::Approx(3.0));
    CHECK(f.time_to_contact_s() == doctest::Approx(true_ttc_s).epsilon(0.1).scale(0));
    const double ratio = f.range_m() / p.norm();
    CHECK(ratio > 0.6);
    CHECK(ratio < 1.4);
    range_ratio_sum += ratio;
  }
  CHECK(range_ratio_sum / runs == doctest::Approx(1.0).epsilon(0.1).scale(0));
}

TEST_CASE("bearing EKF: an obstacle flying at the vehicle gives the TTC of the combined closing speed") {
  // Obstacle at 3 m/s towards the vehicle, vehicle at 4 m/s: closing at 7
  // m/s from 50 m. The TTC needs no scale (it is Z / Z' for any size), so it
  // converges whatever the size prior says.
  BearingEkf f;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double dt = 1.0 / 30.0, size = 1.0;
  const Eigen::Vector3d own(0.0, 0.0, 4.0), obstacle(0.0, 0.0, -3.0);
  Eigen::Vector3d p(-1.0, 0.5, 50.0);
  auto observe = [&]() {
    const BearingEkfConfig& c = f.config();
    return BearingMeasurement(p.x() / p.z() + c.bearing_noise * noise(rng), p.y() / p.z() + c.bearing_noise * noise(rng),
                              size / p.z() + 0.3 * c.angular_size_noise * noise(rng));
  };
  REQUIRE(f.initialise(observe()));
  for (int k = 1; k <= 120; ++k) {  // 4 s: from 50 m to 22 m
    p += dt * (obstacle - own);
    REQUIRE(f.predict(dt, own));
    REQUIRE(f.update(observe()));
  }
  const double true_ttc_s = p.z() / 7.0;
  CHECK(true_ttc_s == doctest::Approx(3.143).epsilon(1e-3).scale(0));
  CHECK(f.time_to_contact_s() == doctest::Approx(true_ttc_s).epsilon(0.12).scale(0));
}

TEST_CASE("bearing EKF: non-finite or impossible inputs are refused and leave the state unchanged") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  BearingEkf f;
  CHECK_FALSE(f.update(BearingMeasurement(0, 0, 0.01)));  // not initialised
  CHECK_FALSE(f.initialise(BearingMeasurement(nan, 0, 0.01)));
  CHECK_FALSE(f.initialise(BearingMeasurement(0, 0, 0.0)));
  CHECK_FALSE(f.initialised());
  REQUIRE(f.initialise(BearingMeasurement(0.0, 0.0, 0.05)));
  const BearingState x = f.state();
  const BearingCovariance P = f.covariance();
  CHECK_FALSE(f.predict(nan, Eigen::Vector3d::Zero()));
  CHECK_FALSE(f.predict(-0.1, Eigen::Vector3d::Zero()));
  CHECK_FALSE(f.predict(0.1, Eigen::Vector3d(0, inf, 0)));
  CHECK_FALSE(f.update(BearingMeasurement(nan, 0, 0.05)));
  CHECK_FALSE(f.update(BearingMeasurement(0, 0, -0.05)));
  CHECK(f.mahalanobis_squared(BearingMeasurement(0, inf, 0.05)) < 0.0);
  CHECK(f.state() == x);
  CHECK(f.covariance() == P);
  // Flown past (Z below the guard): no update through the singular h.
  REQUIRE(f.predict(3.0, Eigen::Vector3d(0, 0, 5.0)));  // 10 m -> -5 m
  CHECK_FALSE(f.update(BearingMeasurement(0.0, 0.0, 0.05)));
}

TEST_CASE("bearing EKF: a box maps to normalised bearing and angular size through the intrinsics") {
  // f = 500 px, principal point (320, 240): a 20 x 10 px box centred at (370, 215).
  const BearingMeasurement z = bearing_from_box(370, 215, 20, 10, 500, 500, 320, 240);
  CHECK(z(0) == doctest::Approx(0.1));
  CHECK(z(1) == doctest::Approx(-0.05));
  CHECK(z(2) == doctest::Approx(std::sqrt(0.04 * 0.02)));
}

TEST_CASE("bearing EKF: turning the axes rotates position, velocity and covariance, and back again") {
  BearingEkf f;
  REQUIRE(f.initialise(BearingMeasurement(0.1, -0.05, 0.02)));
  REQUIRE(f.predict(0.1, Eigen::Vector3d(0.5, 0.0, 4.0)));
  const BearingState x = f.state();
  const BearingCovariance P = f.covariance();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, -0.1).normalized()).toRotationMatrix();
  REQUIRE(f.rotate_axes(R));
  CHECK((f.position_m() - R * x.head<3>()).norm() < 1e-12);
  CHECK((f.state().segment<3>(3) - R * x.segment<3>(3)).norm() < 1e-12);
  CHECK(f.size_m() == x(6));
  // The range and the speed do not depend on the axes; nor does the trace.
  CHECK(f.range_m() == doctest::Approx(x.head<3>().norm()));
  CHECK(f.covariance().trace() == doctest::Approx(P.trace()));
  REQUIRE(f.rotate_axes(R.transpose()));
  CHECK((f.state() - x).norm() < 1e-12);
  CHECK((f.covariance() - P).cwiseAbs().maxCoeff() < 1e-9 * P.cwiseAbs().maxCoeff());
  // Not a rotation, or not finite: refused, unchanged.
  CHECK_FALSE(f.rotate_axes(2.0 * Eigen::Matrix3d::Identity()));
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(f.rotate_axes(bad));
  CHECK((f.state() - x).norm() < 1e-12);
}

TEST_CASE("bearing EKF: a time-to-contact pseudo-measurement pulls Z towards closing speed x tau") {
  // State: Z = 25 m (prior size), V = 0, own speed 5 m/s along the axis:
  // tau = 25 / 5 = 5 s. A measured tau of 4 s says Z is nearer 20 m (with
  // V_Z at its prior): the update lowers Z, moves V_Z towards the vehicle
  // (the other way to a shorter tau) and shrinks both variances.
  BearingEkf f;
  REQUIRE(f.initialise(BearingMeasurement(0.0, 0.0, 0.02)));
  REQUIRE(f.predict(0.0, Eigen::Vector3d(0.0, 0.0, 5.0)));
  const BearingState x = f.state();
  const BearingCovariance P = f.covariance();
  const double d2 = f.time_to_contact_mahalanobis_squared(4.0, 0.4, 0.5);
  // H = [0 0 1/c 0 0 Z/c^2 0], c = 5: S = H P H^T + 0.4^2.
  const double h_z = 1.0 / 5.0, h_v = 25.0 / 25.0;
  const double S = h_z * h_z * P(2, 2) + h_v * h_v * P(5, 5) + 2 * h_z * h_v * P(2, 5) + 0.16;
  CHECK(d2 == doctest::Approx(1.0 / S));
  REQUIRE(f.update_time_to_contact(4.0, 0.4, 0.5));
  CHECK(f.state()(2) < x(2));
  CHECK(f.state()(5) < 0.0);
  CHECK(f.covariance()(2, 2) < P(2, 2));
  CHECK(f.covariance()(5, 5) < P(5, 5));
  // Not closing by 0.5 m/s, or a bad tau: refused, unchanged.
  BearingEkf g;
  REQUIRE(g.initialise(BearingMeasurement(0.0, 0.0, 0.02)));
  REQUIRE(g.predict(0.0, Eigen::Vector3d(0.0, 0.0, 0.2)));
  const BearingState y = g.state();
  CHECK_FALSE(g.update_time_to_contact(4.0, 0.4, 0.5));
  CHECK(g.time_to_contact_mahalanobis_squared(4.0, 0.4, 0.5) < 0.0);
  CHECK_FALSE(f.update_time_to_contact(std::numeric_limits<double>::quiet_NaN(), 0.4, 0.5));
  CHECK_FALSE(f.update_time_to_contact(-1.0, 0.4, 0.5));
  CHECK_FALSE(f.update_time_to_contact(4.0, 0.0, 0.5));
  CHECK(g.state() == y);
}

TEST_CASE("bearing EKF: the own velocity's error adds acceleration noise; the size noise has a relative part") {
  BearingEkfConfig c;
  c.angular_size_noise = 0.001;
  c.angular_size_rel_noise = 0.05;
  BearingEkf a(c), b(c);
  REQUIRE(a.initialise(BearingMeasurement(0.0, 0.0, 0.02)));  // Z = 25 m, S = 0.5 m
  REQUIRE(b.initialise(BearingMeasurement(0.0, 0.0, 0.02)));
  const Eigen::Matrix3d psd = Eigen::Vector3d(0.09, 0.25, 0.09).asDiagonal();
  const double dt = 0.1;
  REQUIRE(a.predict(dt, Eigen::Vector3d(0.0, 0.0, 2.0)));
  REQUIRE(b.predict(dt, Eigen::Vector3d(0.0, 0.0, 2.0), psd));
  CHECK(b.state() == a.state());  // the mean is not moved
  // [A dt^3/3, A dt^2/2; A dt^2/2, A dt] more on (p, V), per axis.
  CHECK(b.covariance()(1, 1) - a.covariance()(1, 1) == doctest::Approx(0.25 * dt * dt * dt / 3.0));
  CHECK(b.covariance()(1, 4) - a.covariance()(1, 4) == doctest::Approx(0.25 * dt * dt / 2.0));
  CHECK(b.covariance()(3, 3) - a.covariance()(3, 3) == doctest::Approx(0.09 * dt));
  // R_ss = a^2 + (r s)^2 at the predicted s = S / Z.
  const BearingState& x = a.state();
  const double s = x(6) / x(2);
  const Eigen::Matrix3d R = BearingEkf::measurement_noise(c, x);
  CHECK(R(2, 2) == doctest::Approx(0.001 * 0.001 + 0.05 * 0.05 * s * s));
  CHECK(R(0, 0) == doctest::Approx(c.bearing_noise * c.bearing_noise));
}
