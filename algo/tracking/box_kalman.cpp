// Seed 001, section III.2: the constant-velocity box filter (see the header
// for the model and where it departs from the seed).
#include "algo/tracking/box_kalman.hpp"

#include <cmath>

#include "algo/tracking/kalman_update.hpp"

namespace loom {

namespace {

bool valid_box(const BoxMeasurement& z) { return z.allFinite() && z(2) > 0.0 && z(3) > 0.0; }

}  // namespace

Eigen::Matrix<double, 8, 8> BoxKalman::transition(double dt_s) {
  Eigen::Matrix<double, 8, 8> F = Eigen::Matrix<double, 8, 8>::Identity();
  F.topRightCorner<4, 4>() = dt_s * Eigen::Matrix4d::Identity();  // position += dt * rate
  return F;
}

Eigen::Matrix<double, 4, 8> BoxKalman::measurement_matrix() {
  Eigen::Matrix<double, 4, 8> H = Eigen::Matrix<double, 4, 8>::Zero();
  H.leftCols<4>() = Eigen::Matrix4d::Identity();
  return H;
}

Eigen::Matrix<double, 8, 8> BoxKalman::process_noise(double dt_s, const BoxKalmanConfig& config) {
  // Continuous white acceleration per axis i (i = cx, cy, w, h), integrated
  // over dt: Q[i,i] = q dt^3/3, Q[i,i+4] = Q[i+4,i] = q dt^2/2, Q[i+4,i+4] = q dt.
  Eigen::Matrix<double, 8, 8> Q = Eigen::Matrix<double, 8, 8>::Zero();
  const double dt2 = dt_s * dt_s;
  const double dt3 = dt2 * dt_s;
  for (int i = 0; i < 4; ++i) {
    const double q = i < 2 ? config.centre_accel_psd_px2_per_s3 : config.size_accel_psd_px2_per_s3;
    Q(i, i) = q * dt3 / 3.0;
    Q(i, i + 4) = q * dt2 / 2.0;
    Q(i + 4, i) = q * dt2 / 2.0;
    Q(i + 4, i + 4) = q * dt_s;
  }
  return Q;
}

BoxMeasurementCovariance BoxKalman::measurement_noise(const BoxKalmanConfig& config) {
  const double c2 = config.centre_noise_px * config.centre_noise_px;
  const double s2 = config.size_noise_px * config.size_noise_px;
  return Eigen::Vector4d(c2, c2, s2, s2).asDiagonal();
}

bool BoxKalman::initialise(const BoxMeasurement& z) {
  if (!valid_box(z)) return false;
  x_.head<4>() = z;
  x_.tail<4>().setZero();
  P_.setZero();
  P_.topLeftCorner<4, 4>() = measurement_noise(config_);
  const double vc2 = config_.initial_centre_velocity_std_pxps * config_.initial_centre_velocity_std_pxps;
  const double vs2 = config_.initial_size_velocity_std_pxps * config_.initial_size_velocity_std_pxps;
  P_.bottomRightCorner<4, 4>() = Eigen::Vector4d(vc2, vc2, vs2, vs2).asDiagonal();
  initialised_ = true;
  keep_size_positive();
  return true;
}

bool BoxKalman::predict(double dt_s) {
  if (!initialised_ || !std::isfinite(dt_s) || dt_s < 0.0) return false;
  const Eigen::Matrix<double, 8, 8> F = transition(dt_s);
  if (!kalman_commit_prediction<8>(&x_, &P_, F * x_, F, process_noise(dt_s, config_))) return false;
  keep_size_positive();
  return true;
}

bool BoxKalman::innovation(const BoxMeasurement& z, BoxMeasurement* y, BoxMeasurementCovariance* S) const {
  if (!initialised_ || !z.allFinite()) return false;
  const Eigen::Matrix<double, 4, 8> H = measurement_matrix();
  *y = z - H * x_;
  *S = H * P_ * H.transpose() + measurement_noise(config_);
  return true;
}

double BoxKalman::mahalanobis_squared(const BoxMeasurement& z) const {
  BoxMeasurement y;
  BoxMeasurementCovariance S;
  if (!innovation(z, &y, &S)) return -1.0;
  return loom::mahalanobis_squared<4>(y, S);
}

bool BoxKalman::update(const BoxMeasurement& z) {
  if (!initialised_ || !valid_box(z)) return false;
  const BoxMeasurement y = z - measurement_matrix() * x_;
  if (!kalman_update_joseph<8, 4>(&x_, &P_, y, measurement_matrix(), measurement_noise(config_))) return false;
  keep_size_positive();
  return true;
}

double BoxKalman::expansion_rate_per_s() const {
  // ln sqrt(w h) = (ln w + ln h) / 2, so its derivative is (w'/w + h'/h) / 2.
  return 0.5 * (x_(6) / x_(2) + x_(7) / x_(3));
}

double BoxKalman::time_to_contact_s() const {
  const double rate = expansion_rate_per_s();
  return rate > 0.0 ? 1.0 / rate : -1.0;
}

void BoxKalman::keep_size_positive() {
  const double floor_px = config_.min_size_px > 0.0 ? config_.min_size_px : 1.0;
  if (x_(2) < floor_px) x_(2) = floor_px;
  if (x_(3) < floor_px) x_(3) = floor_px;
}

}  // namespace loom
