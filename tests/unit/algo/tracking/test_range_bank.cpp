// The range bank (algo/tracking/range_bank.hpp): its hypotheses carry the
// log-normal size prior; without parallax their weights stay the prior's
// and the range's spread with them (the range is not observable); with the
// vehicle's own manoeuvres the spread falls and the range is found; the guards.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "algo/tracking/range_bank.hpp"
#include "core/math_constants.hpp"

using namespace loom;

namespace {

constexpr double kDt = 1.0 / 30.0;

RangeBankConfig drone_bank() {
  RangeBankConfig c;
  c.size_median_m = 0.4;
  c.size_log_std = 0.3;
  c.filter.bearing_noise = 0.001;
  c.filter.angular_size_noise = 0.0;
  c.filter.angular_size_rel_noise = 0.01;
  c.filter.prior_obstacle_speed_std_mps = 4.0;
  c.filter.obstacle_accel_psd_m2_per_s3 = 0.5;
  return c;
}

BearingMeasurement observe(const Eigen::Vector3d& p, double size_m, double bearing_std, double rel_std,
                           std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return BearingMeasurement(p.x() / p.z() + bearing_std * n(*rng), p.y() / p.z() + bearing_std * n(*rng),
                            size_m / p.z() * (1.0 + rel_std * n(*rng)));
}

double weight_change(const RangeBank& a, const double* prior) {
  double most = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) most = std::fmax(most, std::fabs(a.weight(k) - prior[k]));
  return most;
}

}  // namespace

TEST_CASE("range bank: the hypotheses carry the size prior's median and spread") {
  const RangeBankConfig c = drone_bank();
  RangeBank bank(c);
  const double s = 0.02;  // 0.4 m at 20 m
  REQUIRE(bank.initialise(BearingMeasurement(0.1, -0.05, s)));
  double sum = 0.0, mean_ln = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) {
    sum += bank.weight(k);
    mean_ln += bank.weight(k) * std::log(bank.hypothesis(k).size_m());
  }
  CHECK(sum == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(std::exp(mean_ln) == doctest::Approx(c.size_median_m).epsilon(1e-9));  // symmetric nodes
  // The variance of ln S over the mixture (the nodes' spread and each one's
  // own width) is the prior's.
  double var = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) {
    const BearingEkf& f = bank.hypothesis(k);
    const double own = f.covariance()(6, 6) / (f.size_m() * f.size_m());
    var += bank.weight(k) * (own + std::pow(std::log(f.size_m()) - mean_ln, 2));
  }
  CHECK(std::sqrt(var) == doctest::Approx(c.size_log_std).epsilon(0.02));
  // Every hypothesis on the box's bearing, at its own range S_k / s.
  for (int k = 0; k < kRangeBankSize; ++k) {
    const BearingEkf& f = bank.hypothesis(k);
    CHECK(f.position_m().z() == doctest::Approx(f.size_m() / s).epsilon(1e-9));
    CHECK(f.position_m().x() / f.position_m().z() == doctest::Approx(0.1));
  }
  // The range's spread at the start is the size prior's (the box's own noise adds 1 %).
  CHECK(bank.log_range_std() == doctest::Approx(bank.prior_log_range_std()).epsilon(0.05));
}

TEST_CASE("range bank: without parallax the weights stay the prior's and the range stays unobservable") {
  // A drone crossing at 2.5 m/s, 12 m ahead, seen from a vehicle that hovers
  // or flies straight at constant velocity: every hypothesis explains the
  // boxes as well as every other (the image is the same at any scale when
  // the vehicle does not accelerate).
  for (const double own_speed_mps : {0.0, 3.0}) {
    CAPTURE(own_speed_mps);
    RangeBank bank(drone_bank());
    std::mt19937 rng(7);
    Eigen::Vector3d p(-3.0, 0.5, 12.0);
    const Eigen::Vector3d v(2.5, 0.0, -0.5), w(0.0, 0.0, own_speed_mps);
    REQUIRE(bank.initialise(observe(p, 0.5, 0.001, 0.01, &rng)));
    REQUIRE(bank.predict(0.0, w));
    double prior[kRangeBankSize];
    for (int k = 0; k < kRangeBankSize; ++k) prior[k] = bank.weight(k);
    for (int i = 0; i < 90; ++i) {  // 3 s
      p += kDt * (v - w);
      REQUIRE(bank.predict(kDt, w));
      REQUIRE(bank.update(observe(p, 0.5, 0.001, 0.01, &rng)));
    }
    CHECK(weight_change(bank, prior) < 0.05);
    CHECK(bank.log_range_std() > 0.85 * bank.prior_log_range_std());
    // The truth (0.5 m, 25 % above the median) is inside the reported spread.
    const double range = bank.position_m().norm();
    CHECK(std::fabs(std::log(range / p.norm())) < 2.0 * bank.log_range_std());
  }
}

TEST_CASE("range bank: the vehicle's own manoeuvres make the range observable") {
  // A static obstacle (a pole: speed prior 0.5 m/s) 20 m ahead, 2 m off the
  // path; the vehicle flies at it at 3 m/s weaving +-2 m across (0.2 Hz):
  // the bearing moves against the known own motion by an amount set by the
  // range alone.
  RangeBankConfig c = drone_bank();
  c.size_median_m = 1.0;
  c.size_log_std = 0.5;
  c.filter.prior_obstacle_speed_std_mps = 0.5;
  c.filter.obstacle_accel_psd_m2_per_s3 = 0.02;
  RangeBank bank(c);
  std::mt19937 rng(3);
  const double true_size_m = 1.4;  // 40 % above the prior's median
  const Eigen::Vector3d pole(2.0, 0.0, 20.0);
  auto own_position = [](double t) {
    return Eigen::Vector3d(2.0 * std::sin(2.0 * kPi * 0.2 * t), 0.0, 3.0 * t);
  };
  auto own_velocity = [](double t) {
    return Eigen::Vector3d(2.0 * 2.0 * kPi * 0.2 * std::cos(2.0 * kPi * 0.2 * t), 0.0, 3.0);
  };
  REQUIRE(bank.initialise(observe(pole - own_position(0.0), true_size_m, 0.001, 0.01, &rng)));
  REQUIRE(bank.predict(0.0, own_velocity(0.0)));
  const double start_spread = bank.log_range_std();
  Eigen::Vector3d p = pole;
  for (int i = 1; i <= 120; ++i) {  // 4 s: 20 m -> 8 m
    const double t = i * kDt;
    p = pole - own_position(t);
    REQUIRE(bank.predict(kDt, own_velocity(t)));
    REQUIRE(bank.update(observe(p, true_size_m, 0.001, 0.01, &rng)));
  }
  CHECK(bank.log_range_std() < 0.5 * start_spread);
  CHECK(bank.position_m().norm() == doctest::Approx(p.norm()).epsilon(0.1));
  CHECK(bank.size_m() == doctest::Approx(true_size_m).epsilon(0.1));
}

TEST_CASE("range bank: refused inputs leave it unchanged") {
  RangeBank bank(drone_bank());
  CHECK_FALSE(bank.update(BearingMeasurement(0.0, 0.0, 0.02)));  // not started
  CHECK_FALSE(bank.initialise(BearingMeasurement(0.0, 0.0, -0.02)));
  RangeBankConfig bad = drone_bank();
  bad.size_log_std = 0.0;
  CHECK_FALSE(RangeBank(bad).initialise(BearingMeasurement(0.0, 0.0, 0.02)));
  REQUIRE(bank.initialise(BearingMeasurement(0.0, 0.0, 0.02)));
  const BearingState x = bank.state();
  const BearingCovariance P = bank.covariance();
  CHECK_FALSE(bank.predict(-0.1, Eigen::Vector3d::Zero()));
  CHECK_FALSE(bank.predict(0.1, Eigen::Vector3d(0.0, std::nan(""), 0.0)));
  CHECK_FALSE(bank.update(BearingMeasurement(0.0, std::nan(""), 0.02)));
  CHECK(bank.mahalanobis_squared(BearingMeasurement(0.0, 0.0, 0.0)) < 0.0);
  CHECK(bank.state() == x);
  CHECK(bank.covariance() == P);
}

TEST_CASE("range bank: a box's evidence is shared over the errors' correlation time") {
  // The same boxes, told white (every frame counts) and told correlated over
  // 1 s: each 1/30 s box moves the log-weights 30 times less.
  RangeBankConfig white = drone_bank(), correlated = drone_bank();
  white.evidence_correlation_s = 0.0;
  correlated.evidence_correlation_s = 1.0;
  RangeBank a(white), b(correlated);
  const Eigen::Vector3d w(1.0, 0.0, 2.0);
  REQUIRE(a.initialise(BearingMeasurement(0.1, 0.0, 0.04)));
  REQUIRE(b.initialise(BearingMeasurement(0.1, 0.0, 0.04)));
  REQUIRE(a.predict(kDt, w));
  REQUIRE(b.predict(kDt, w));
  double before[kRangeBankSize];
  for (int k = 0; k < kRangeBankSize; ++k) before[k] = a.weight(k);
  const BearingMeasurement z(0.1, 0.0, 0.04);  // what a still object would give: the hypotheses disagree
  REQUIRE(a.update(z));
  REQUIRE(b.update(z));
  for (int k = 1; k < kRangeBankSize; ++k) {
    CAPTURE(k);
    const double da = std::log(a.weight(k) / a.weight(0)) - std::log(before[k] / before[0]);
    const double db = std::log(b.weight(k) / b.weight(0)) - std::log(before[k] / before[0]);
    REQUIRE(std::fabs(da) > 1e-6);
    CHECK(db == doctest::Approx(da * kDt / 1.0).epsilon(1e-6));
  }
}
