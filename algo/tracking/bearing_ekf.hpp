// An extended Kalman filter from image bearing and angular size to a metric
// relative position, velocity and time to contact: seed 001, section I and
// III.2 ("Multiple objects are ... filtered using Extended Kalman filter
// algorithm [8]"; "we have to find the position and velocity of the moving
// obstacle"). The seed's printed filter (P_t = T P_{t-1} + S_t,
// C_t = M P_t + E_t) is linear; its measurement here is not, which is why
// this is the EKF and algo/tracking/box_kalman.hpp the linear filter.
//
// When it is used: when the vehicle's own velocity is known (from the
// autopilot, hal/autopilot.hpp), to turn a confirmed image track
// (algo/tracking/multi_target_tracker.hpp) into metres and seconds. The image alone
// gives the time to contact (1 / expansion rate) but no distance; the known
// own motion plus a prior on the obstacle's size and speed give the scale.
//
// Model (camera frame: x right, y down, z forward, m and m/s):
//   state x = [X, Y, Z, VX, VY, VZ, S]
//     p = (X, Y, Z): the obstacle's position relative to the camera;
//     V = (VX, VY, VZ): the obstacle's own velocity (over ground), in camera axes;
//     S: its physical size (m, the geometric mean of its frontal extents).
//   input  w = the vehicle's (camera's) own velocity, camera axes, known.
//   motion p' = V - w, V' = white acceleration, S' = slow white noise:
//     p+ = p + dt (V - w),  V+ = V,  S+ = S    (F linear, w enters as a control)
//   measurement z = h(x) = [u, v, s] = [X/Z, Y/Z, S/Z]
//     u, v: normalised image coordinates of the box centre ((px - c) / f);
//     s: angular size, sqrt(w_px h_px) / f.
//
// Choices, and where this departs from the brief's suggested options:
// - size as a state, not an assumed constant and not inverse depth. With an
//   assumed size every range error would be the size error, forever; as a
//   state with a prior (prior_size_m, prior_size_std_m) the filter starts at
//   "a typical drone" and corrects it once the own motion makes the scale
//   observable: for a nearly static obstacle, Z = TTC * |w_z| by the
//   velocity prior. Inverse depth would linearise h better at long range,
//   but its dynamics become nonlinear and the state is no longer the metric
//   one the planner wants; with the angular size measured the depth is never
//   unbounded, so the Cartesian form is kept.
// - the obstacle velocity (over ground) is the state rather than the relative
//   velocity, so that the prior "obstacles move slowly"
//   (prior_obstacle_speed_std_mps) is expressible; the relative velocity is
//   V - w (relative_velocity_mps).
// - the camera frame is taken as non-rotating over the filter's horizon: the
//   caller gives bearings and w in one attitude-compensated frame.
// - guards: non-finite inputs, dt < 0, s <= 0 are refused (false, state
//   unchanged); no update is made while the state has Z below min_depth_m
//   (h is singular at Z = 0); after an update Z >= min_depth_m and
//   S >= min_size_m (projection, covariance untouched).
// Jacobian of h (analytic, checked against finite differences in
// tests/unit/algo/tracking/test_bearing_ekf.cpp): see measurement_jacobian.
// Fixed-size Eigen, no heap, deterministic.
#pragma once
#include <Eigen/Core>

namespace loom {

using BearingState = Eigen::Matrix<double, 7, 1>;  // X, Y, Z (m), VX, VY, VZ (m/s), S (m)
using BearingCovariance = Eigen::Matrix<double, 7, 7>;
using BearingMeasurement = Eigen::Vector3d;       // u, v (normalised), s (rad)
using BearingMeasurementJacobian = Eigen::Matrix<double, 3, 7>;

struct BearingEkfConfig {
  // Obstacle acceleration PSD (m^2/s^3, per axis): sqrt(q t) m/s of speed
  // change in t seconds; 0.5 lets a drone change its speed by 0.7 m/s in a
  // second, a gentle manoeuvre, and keeps the velocity prior meaningful.
  double obstacle_accel_psd_m2_per_s3 = 0.5;
  // The apparent size drifts as the obstacle turns (aspect): a random walk
  // of ln S, per sqrt(second): 0.02, 1 cm per sqrt(s) on a 0.5 m drone.
  double size_log_random_walk_per_sqrt_s = 0.02;
  // Measurement standard deviations in normalised units (radians near the
  // axis): 0.003 is 2 px at f = 640 px, the tracker's box noise. The
  // angular size's is the sum of an absolute part (rad: the box edges' own
  // noise) and a part proportional to the size (a fraction: the box's
  // extent changing with the object's aspect), in quadrature.
  double bearing_noise = 0.003;
  double angular_size_noise = 0.006;
  double angular_size_rel_noise = 0.0;
  // Prior physical size (m): a small multirotor, 0.5 m across, and a
  // standard deviation wide enough to cover 0.25 - 1 m at two sigma.
  double prior_size_m = 0.5;
  double prior_size_std_m = 0.25;
  // Prior obstacle speed over ground (m/s, per axis, mean zero).
  double prior_obstacle_speed_std_mps = 2.0;
  // Guards: the nearest depth and the smallest size the state may take.
  double min_depth_m = 0.3;
  double min_size_m = 0.02;
};

class BearingEkf {
 public:
  BearingEkf() = default;
  explicit BearingEkf(const BearingEkfConfig& config) : config_(config) {}

  // Starts from one measurement: Z = S0 / s, X = u Z, Y = v Z, S = S0,
  // V = 0, with the covariance carried through the Jacobian of that inverse
  // map from diag(bearing^2, bearing^2, size^2, S0_std^2), plus the speed
  // prior. False for a non-finite z or s <= 0.
  bool initialise(const BearingMeasurement& z);
  // p += dt (V - w), P = F P F^T + Q(dt). w is the vehicle's velocity as
  // reported (camera axes), remembered for relative_velocity_mps. Its error
  // dw is taken by V (the filter's V is V + dw: p' = V - w holds for both);
  // as dw wanders, V must follow it: own_velocity_error_psd (m^2/s^3,
  // camera axes, a 3 x 3 PSD; zero: an exact w) is added to the obstacle's
  // acceleration PSD for the step. False (unchanged) for a non-finite input
  // or dt < 0.
  bool predict(double dt_s, const Eigen::Vector3d& own_velocity_mps,
               const Eigen::Matrix3d& own_velocity_error_psd = Eigen::Matrix3d::Zero());
  // EKF update: y = z - h(x), H = dh/dx at x, Joseph form. False (unchanged)
  // for a non-finite z, s <= 0, Z < min_depth_m or a failed factorisation.
  bool update(const BearingMeasurement& z);
  // y^T S^-1 y for gating; negative when it cannot be computed.
  double mahalanobis_squared(const BearingMeasurement& z) const;
  // The innovation y = z - h(x) and its covariance S = H P H^T + R at the
  // current state; false when an update would be refused.
  bool innovation(const BearingMeasurement& z, BearingMeasurement* y, Eigen::Matrix3d* S) const;
  // Re-expresses the state in new camera axes after the camera has turned:
  // p' = R p, V' = R V, w' = R w, P' = G P G^T with G = diag(R, R, 1)
  // (R = new_from_old, a rotation). This is how a rotating camera keeps the
  // filter's non-rotating model exact over one step: the caller rotates,
  // then predicts with w in the new axes. False (unchanged) when R is not
  // finite or not a rotation (|R^T R - I| > 1e-6).
  bool rotate_axes(const Eigen::Matrix3d& new_from_old);
  // A scalar pseudo-measurement of the time to contact along the optical
  // axis, tau = Z / c with c = w_Z - V_Z the closing speed (m/s) of the
  // state and w the own velocity of the last predict (the cue "range =
  // closing speed x TTC" of obstacle_state_estimator.hpp, with the closing
  // speed the filter's own rather than an assumed one). H = dtau/dx:
  //   dtau/dZ = 1 / c,  dtau/dV_Z = Z / c^2,  every other entry 0.
  // False (unchanged) for a non-finite or non-positive tau or std, or when
  // the state is not closing by at least min_closing_mps.
  bool update_time_to_contact(double ttc_s, double ttc_std_s, double min_closing_mps);
  // The same pseudo-measurement's squared Mahalanobis distance (1 dof), for
  // gating; negative when it cannot be computed.
  double time_to_contact_mahalanobis_squared(double ttc_s, double ttc_std_s, double min_closing_mps) const;
  // Its innovation y = tau_meas - tau(x) and variance s = H P H^T + std^2;
  // false when it cannot be computed (not closing, bad input).
  bool time_to_contact_innovation(double ttc_s, double ttc_std_s, double min_closing_mps, double* y, double* s) const;

  bool initialised() const { return initialised_; }
  const BearingState& state() const { return x_; }
  const BearingCovariance& covariance() const { return P_; }
  const BearingEkfConfig& config() const { return config_; }
  Eigen::Vector3d position_m() const { return x_.head<3>(); }
  Eigen::Vector3d relative_velocity_mps() const { return x_.segment<3>(3) - own_velocity_mps_; }
  double range_m() const { return x_.head<3>().norm(); }
  double size_m() const { return x_(6); }
  // Z / closing speed along the optical axis (s) when closing, else -1.
  double time_to_contact_s() const;

  // h(x) = [X/Z, Y/Z, S/Z] (Z > 0 assumed by the caller).
  static BearingMeasurement measure(const BearingState& x);
  // dh/dx at x, analytic:
  //   du/dX = 1/Z, du/dZ = -X/Z^2;
  //   dv/dY = 1/Z, dv/dZ = -Y/Z^2;
  //   ds/dZ = -S/Z^2, ds/dS = 1/Z;  every other entry 0 (h ignores V).
  static BearingMeasurementJacobian measurement_jacobian(const BearingState& x);
  static Eigen::Matrix<double, 7, 7> transition(double dt_s);
  // Continuous white acceleration per axis (q = obstacle_accel_psd_m2_per_s3
  // I + extra_psd on (p, V)) and the size's random walk (relative, at size S).
  static Eigen::Matrix<double, 7, 7> process_noise(double dt_s, const BearingEkfConfig& config, double size_m,
                                                   const Eigen::Matrix3d& extra_psd = Eigen::Matrix3d::Zero());
  // R at state x: diag(b^2, b^2, a^2 + (r s)^2), b bearing_noise,
  // a angular_size_noise, r angular_size_rel_noise, s = S / Z the
  // predicted angular size.
  static Eigen::Matrix3d measurement_noise(const BearingEkfConfig& config, const BearingState& x);

 private:
  BearingEkfConfig config_{};
  BearingState x_ = BearingState::Zero();
  BearingCovariance P_ = BearingCovariance::Identity();
  Eigen::Vector3d own_velocity_mps_ = Eigen::Vector3d::Zero();
  bool initialised_ = false;
};

// A track's box (px) to the EKF's measurement, through pinhole intrinsics
// (fx, fy focal lengths, px; cx0, cy0 principal point, px):
// u = (cx - cx0) / fx, v = (cy - cy0) / fy, s = sqrt((w / fx) (h / fy)).
BearingMeasurement bearing_from_box(double cx_px, double cy_px, double w_px, double h_px, double fx_px, double fy_px,
                                    double cx0_px, double cy0_px);

}  // namespace loom
