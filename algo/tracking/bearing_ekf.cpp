// Seed 001, sections I and III.2: the bearing / angular-size EKF (see the
// header for the model, the choices and where it departs from the seed).
#include "algo/tracking/bearing_ekf.hpp"

#include <cmath>

#include "algo/tracking/kalman_update.hpp"

namespace loom {

namespace {

bool valid_measurement(const BearingMeasurement& z) { return z.allFinite() && z(2) > 0.0; }

}  // namespace

BearingMeasurement BearingEkf::measure(const BearingState& x) {
  return BearingMeasurement(x(0) / x(2), x(1) / x(2), x(6) / x(2));
}

BearingMeasurementJacobian BearingEkf::measurement_jacobian(const BearingState& x) {
  // u = X/Z, v = Y/Z, s = S/Z; by the quotient rule d(a/Z)/dZ = -a/Z^2.
  const double inv_z = 1.0 / x(2);
  const double inv_z2 = inv_z * inv_z;
  BearingMeasurementJacobian H = BearingMeasurementJacobian::Zero();
  H(0, 0) = inv_z;          // du/dX
  H(0, 2) = -x(0) * inv_z2;  // du/dZ
  H(1, 1) = inv_z;          // dv/dY
  H(1, 2) = -x(1) * inv_z2;  // dv/dZ
  H(2, 2) = -x(6) * inv_z2;  // ds/dZ
  H(2, 6) = inv_z;          // ds/dS
  return H;
}

Eigen::Matrix<double, 7, 7> BearingEkf::transition(double dt_s) {
  Eigen::Matrix<double, 7, 7> F = Eigen::Matrix<double, 7, 7>::Identity();
  F.block<3, 3>(0, 3) = dt_s * Eigen::Matrix3d::Identity();  // p += dt V (the -dt w is the control term)
  return F;
}

Eigen::Matrix<double, 7, 7> BearingEkf::process_noise(double dt_s, const BearingEkfConfig& config, double size_m,
                                                       const Eigen::Matrix3d& extra_psd) {
  // Continuous white acceleration of PSD matrix A on V: [A dt^3/3, A dt^2/2;
  // A dt^2/2, A dt] on (p, V); a random walk of ln S, (r S)^2 dt on S.
  const Eigen::Matrix3d A = config.obstacle_accel_psd_m2_per_s3 * Eigen::Matrix3d::Identity() + extra_psd;
  const double dt2 = dt_s * dt_s;
  Eigen::Matrix<double, 7, 7> Q = Eigen::Matrix<double, 7, 7>::Zero();
  Q.block<3, 3>(0, 0) = A * (dt2 * dt_s / 3.0);
  Q.block<3, 3>(0, 3) = A * (dt2 / 2.0);
  Q.block<3, 3>(3, 0) = A * (dt2 / 2.0);
  Q.block<3, 3>(3, 3) = A * dt_s;
  const double rw = config.size_log_random_walk_per_sqrt_s * size_m;
  Q(6, 6) = rw * rw * dt_s;
  return Q;
}

Eigen::Matrix3d BearingEkf::measurement_noise(const BearingEkfConfig& config, const BearingState& x) {
  const double s = x(2) > 0.0 ? x(6) / x(2) : 0.0;
  const double b2 = config.bearing_noise * config.bearing_noise;
  const double rel = config.angular_size_rel_noise * s;
  const double s2 = config.angular_size_noise * config.angular_size_noise + rel * rel;
  return Eigen::Vector3d(b2, b2, s2).asDiagonal();
}

bool BearingEkf::initialise(const BearingMeasurement& z) {
  if (!valid_measurement(z)) return false;
  const double u = z(0), v = z(1), s = z(2), S = config_.prior_size_m;
  if (!(S > 0.0)) return false;
  const double Z = S / s;
  x_.setZero();
  x_ << u * Z, v * Z, Z, 0.0, 0.0, 0.0, S;
  // g(u, v, s, S) = (u S/s, v S/s, S/s, S); J = dg/d(u, v, s, S):
  //   dX = [S/s, 0, -u S/s^2, u/s], dY = [0, S/s, -v S/s^2, v/s],
  //   dZ = [0, 0, -S/s^2, 1/s],     dS = [0, 0, 0, 1].
  Eigen::Matrix4d J = Eigen::Matrix4d::Zero();
  J(0, 0) = S / s;
  J(0, 2) = -u * S / (s * s);
  J(0, 3) = u / s;
  J(1, 1) = S / s;
  J(1, 2) = -v * S / (s * s);
  J(1, 3) = v / s;
  J(2, 2) = -S / (s * s);
  J(2, 3) = 1.0 / s;
  J(3, 3) = 1.0;
  BearingState at;
  at << u * Z, v * Z, Z, 0.0, 0.0, 0.0, S;
  const Eigen::Matrix3d R = measurement_noise(config_, at);
  const double S2 = config_.prior_size_std_m * config_.prior_size_std_m;
  const Eigen::Matrix4d input_cov = Eigen::Vector4d(R(0, 0), R(1, 1), R(2, 2), S2).asDiagonal();
  const Eigen::Matrix4d pos_size_cov = J * input_cov * J.transpose();  // over (X, Y, Z, S)
  P_.setZero();
  constexpr int kIndex[4] = {0, 1, 2, 6};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) P_(kIndex[r], kIndex[c]) = pos_size_cov(r, c);
  const double v2 = config_.prior_obstacle_speed_std_mps * config_.prior_obstacle_speed_std_mps;
  P_.block<3, 3>(3, 3) = v2 * Eigen::Matrix3d::Identity();
  if (!x_.allFinite() || !P_.allFinite()) {
    x_.setZero();
    P_.setIdentity();
    return false;
  }
  own_velocity_mps_.setZero();
  initialised_ = true;
  return true;
}

bool BearingEkf::predict(double dt_s, const Eigen::Vector3d& own_velocity_mps,
                         const Eigen::Matrix3d& own_velocity_error_psd) {
  if (!initialised_ || !std::isfinite(dt_s) || dt_s < 0.0 || !own_velocity_mps.allFinite() ||
      !own_velocity_error_psd.allFinite())
    return false;
  const Eigen::Matrix<double, 7, 7> F = transition(dt_s);
  BearingState x_new = F * x_;
  x_new.head<3>() -= dt_s * own_velocity_mps;  // control input: the camera moves by w dt
  if (!kalman_commit_prediction<7>(&x_, &P_, x_new, F, process_noise(dt_s, config_, x_(6), own_velocity_error_psd)))
    return false;
  own_velocity_mps_ = own_velocity_mps;
  return true;
}

bool BearingEkf::innovation(const BearingMeasurement& z, BearingMeasurement* y, Eigen::Matrix3d* S) const {
  if (!initialised_ || !valid_measurement(z) || !(x_(2) >= config_.min_depth_m)) return false;
  const BearingMeasurementJacobian H = measurement_jacobian(x_);
  *y = z - measure(x_);
  *S = H * P_ * H.transpose() + measurement_noise(config_, x_);
  return true;
}

double BearingEkf::mahalanobis_squared(const BearingMeasurement& z) const {
  BearingMeasurement y;
  Eigen::Matrix3d S;
  if (!innovation(z, &y, &S)) return -1.0;
  return loom::mahalanobis_squared<3>(y, S);
}

bool BearingEkf::update(const BearingMeasurement& z) {
  if (!initialised_ || !valid_measurement(z) || !(x_(2) >= config_.min_depth_m)) return false;
  const BearingMeasurement y = z - measure(x_);
  if (!kalman_update_joseph<7, 3>(&x_, &P_, y, measurement_jacobian(x_), measurement_noise(config_, x_))) return false;
  if (x_(2) < config_.min_depth_m) x_(2) = config_.min_depth_m;
  if (x_(6) < config_.min_size_m) x_(6) = config_.min_size_m;
  return true;
}

bool BearingEkf::rotate_axes(const Eigen::Matrix3d& new_from_old) {
  if (!initialised_ || !new_from_old.allFinite()) return false;
  if ((new_from_old.transpose() * new_from_old - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) return false;
  Eigen::Matrix<double, 7, 7> G = Eigen::Matrix<double, 7, 7>::Identity();
  G.block<3, 3>(0, 0) = new_from_old;
  G.block<3, 3>(3, 3) = new_from_old;
  x_ = G * x_;
  const BearingCovariance P = G * P_ * G.transpose();
  P_ = 0.5 * (P + P.transpose());
  own_velocity_mps_ = new_from_old * own_velocity_mps_;
  return true;
}

namespace {

// tau = Z / (w_Z - V_Z) and its gradient; false when not closing by min_closing_mps.
bool ttc_model(const BearingState& x, const Eigen::Vector3d& w, double min_closing_mps, double* tau,
               Eigen::Matrix<double, 1, 7>* H) {
  const double closing_mps = w(2) - x(5);
  if (!(closing_mps >= min_closing_mps) || !(closing_mps > 0.0)) return false;
  *tau = x(2) / closing_mps;
  H->setZero();
  (*H)(0, 2) = 1.0 / closing_mps;                    // dtau/dZ
  (*H)(0, 5) = x(2) / (closing_mps * closing_mps);  // dtau/dV_Z: d(Z / (w_Z - V_Z))/dV_Z
  return true;
}

}  // namespace

bool BearingEkf::time_to_contact_innovation(double ttc_s, double ttc_std_s, double min_closing_mps, double* y,
                                            double* s) const {
  if (!initialised_ || !std::isfinite(ttc_s) || !(ttc_s > 0.0) || !std::isfinite(ttc_std_s) || !(ttc_std_s > 0.0))
    return false;
  double tau = 0.0;
  Eigen::Matrix<double, 1, 7> H;
  if (!ttc_model(x_, own_velocity_mps_, min_closing_mps, &tau, &H)) return false;
  *s = (H * P_ * H.transpose())(0, 0) + ttc_std_s * ttc_std_s;
  *y = ttc_s - tau;
  return *s > 0.0;
}

double BearingEkf::time_to_contact_mahalanobis_squared(double ttc_s, double ttc_std_s, double min_closing_mps) const {
  double y = 0.0, s = 0.0;
  if (!time_to_contact_innovation(ttc_s, ttc_std_s, min_closing_mps, &y, &s)) return -1.0;
  return y * y / s;
}

bool BearingEkf::update_time_to_contact(double ttc_s, double ttc_std_s, double min_closing_mps) {
  if (!initialised_ || !std::isfinite(ttc_s) || !(ttc_s > 0.0) || !std::isfinite(ttc_std_s) || !(ttc_std_s > 0.0))
    return false;
  double tau = 0.0;
  Eigen::Matrix<double, 1, 7> H;
  if (!ttc_model(x_, own_velocity_mps_, min_closing_mps, &tau, &H)) return false;
  const Eigen::Matrix<double, 1, 1> y(ttc_s - tau);
  const Eigen::Matrix<double, 1, 1> R(ttc_std_s * ttc_std_s);
  if (!kalman_update_joseph<7, 1>(&x_, &P_, y, H, R)) return false;
  if (x_(2) < config_.min_depth_m) x_(2) = config_.min_depth_m;
  if (x_(6) < config_.min_size_m) x_(6) = config_.min_size_m;
  return true;
}

double BearingEkf::time_to_contact_s() const {
  const double closing_mps = -relative_velocity_mps()(2);  // Z decreases when closing
  return closing_mps > 0.0 ? x_(2) / closing_mps : -1.0;
}

BearingMeasurement bearing_from_box(double cx_px, double cy_px, double w_px, double h_px, double fx_px, double fy_px,
                                    double cx0_px, double cy0_px) {
  return BearingMeasurement((cx_px - cx0_px) / fx_px, (cy_px - cy0_px) / fy_px,
                            std::sqrt((w_px / fx_px) * (h_px / fy_px)));
}

}  // namespace loom
