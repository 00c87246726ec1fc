// A constant-velocity Kalman filter over one image box: seed 001, section
// III.2 ("Estimation of moving obstacle state"), P_t = T P_{t-1} + S_t,
// C_t = M P_t + E_t, with "a constant velocity model on transition control
// and measurement matrix".
//
//   state x = [cx, cy, w, h, vcx, vcy, vw, vh]   (px, px/s)
//   measurement z = [cx, cy, w, h]               (px), the detection box
//   T (here F) = [I  dt I; 0  I],  M (here H) = [I  0]
//
// Where it departs from the seed, and why:
// - the seed's S_t and E_t have no stated covariances. Here the process noise
//   is the continuous white-acceleration model (a velocity random walk): per
//   axis, with power spectral density q,
//     Q_axis(dt) = q [dt^3/3  dt^2/2; dt^2/2  dt],
//   full rank and exact for any dt, so frames that arrive late or are skipped
//   are handled by the same formula. The measurement noise is diagonal,
//   R = diag(sc^2, sc^2, ss^2, ss^2) (sc: centre, ss: size, px).
// - the seed's gain formula has lost its inverse; see algo/tracking/kalman_update.hpp
//   (K = P H^T S^-1 and the Joseph-form covariance update).
// - the seed filters "position and velocity"; the box's size and its rate are
//   filtered too, because the rate of growth of the box is what gives the
//   image time to contact (expansion_rate_per_s below).
// - guards: non-finite inputs, a negative dt or a non-positive measured size
//   are refused (false, state unchanged). w and h are kept at least
//   min_size_px after every step (a projection onto the feasible set; the
//   covariance is left alone), so a shrinking box never turns inside out.
// Fixed-size Eigen, no heap, deterministic.
#pragma once
#include <Eigen/Core>

namespace loom {

using BoxState = Eigen::Matrix<double, 8, 1>;        // cx, cy, w, h (px), vcx, vcy, vw, vh (px/s)
using BoxCovariance = Eigen::Matrix<double, 8, 8>;
using BoxMeasurement = Eigen::Matrix<double, 4, 1>;  // cx, cy, w, h (px)
using BoxMeasurementCovariance = Eigen::Matrix<double, 4, 4>;

struct BoxKalmanConfig {
  // White-acceleration power spectral densities (px^2/s^3). sqrt(q * t) is
  // the standard deviation of the velocity change accumulated over t seconds:
  // 40000 gives 200 px/s per second for the centre, enough for a small drone
  // that turns across the image at 30 Hz (about 37 px/s per frame), while the
  // position spread it adds in one frame is under 1 px.
  double centre_accel_psd_px2_per_s3 = 40000.0;
  // The box grows smoothly on approach; 10000 (100 px/s per second) follows
  // the hyperbolic growth of a looming obstacle in its last second.
  double size_accel_psd_px2_per_s3 = 10000.0;
  // Measurement standard deviations (px). The boxes come from clusters of
  // tracked corners (section III.1): the centre is a mean of many points and
  // steady to about 2 px, the extent depends on which extreme corners
  // survived pruning and wanders more.
  double centre_noise_px = 2.0;
  double size_noise_px = 4.0;
  // Standard deviations of the unknown rates at birth (px/s): a new track's
  // velocity is unknown; these cover any plausible image motion.
  double initial_centre_velocity_std_pxps = 200.0;
  double initial_size_velocity_std_pxps = 50.0;
  // Smallest width or height kept in the state (px): one pixel.
  double min_size_px = 1.0;
};

class BoxKalman {
 public:
  BoxKalman() = default;
  explicit BoxKalman(const BoxKalmanConfig& config) : config_(config) {}

  // Starts the filter at a measured box with zero rates, P = diag(R, rate
  // variances). False (not initialised) for a non-finite box or w, h <= 0.
  bool initialise(const BoxMeasurement& z);
  // x = F x, P = F P F^T + Q(dt). dt_s >= 0 and finite, else false.
  bool predict(double dt_s);
  // y = z - H x and S = H P H^T + R, for gating. False for a non-finite z.
  bool innovation(const BoxMeasurement& z, BoxMeasurement* y, BoxMeasurementCovariance* S) const;
  // y^T S^-1 y (chi-square with 4 dof under the model); negative when it
  // cannot be computed (non-finite z, S not positive definite).
  double mahalanobis_squared(const BoxMeasurement& z) const;
  // Joseph-form update. False (state unchanged) for a non-finite z, w or h
  // <= 0, or a failed factorisation.
  bool update(const BoxMeasurement& z);

  bool initialised() const { return initialised_; }
  const BoxState& state() const { return x_; }
  const BoxCovariance& covariance() const { return P_; }
  const BoxKalmanConfig& config() const { return config_; }
  // d ln sqrt(w h) / dt = (vw / w + vh / h) / 2 (1/s): the box's relative
  // growth rate; > 0 when it grows (the object comes closer).
  double expansion_rate_per_s() const;
  // 1 / expansion rate (s) when the box grows, else -1: for an object
  // approached at constant speed, the image time to contact.
  double time_to_contact_s() const;

  // The model's matrices, public so that tests and docs can check them.
  static Eigen::Matrix<double, 8, 8> transition(double dt_s);
  static Eigen::Matrix<double, 4, 8> measurement_matrix();
  static Eigen::Matrix<double, 8, 8> process_noise(double dt_s, const BoxKalmanConfig& config);
  static BoxMeasurementCovariance measurement_noise(const BoxKalmanConfig& config);

 private:
  void keep_size_positive();

  BoxKalmanConfig config_{};
  BoxState x_ = BoxState::Zero();
  BoxCovariance P_ = BoxCovariance::Identity();
  bool initialised_ = false;
};

}  // namespace loom
