// The obstacle state estimator (algo/tracking/obstacle_state_estimator.hpp,
// seed 001 sections I and III.2): synthetic obstacles projected through a
// pinhole camera here, from a vehicle whose motion and attitude are known;
// the states must converge to the truth within the tolerances stated in
// each case. Also the frames, the guards, the table's capacity, the timeout
// and determinism.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/math_constants.hpp"
#include "algo/tracking/obstacle_state_estimator.hpp"

using namespace loom;

namespace {

// A 320 x 240 camera with a 300 px focal length (56 deg horizontal field).
constexpr double kFocalPx = 300.0, kCx = 160.0, kCy = 120.0, kWidthPx = 320.0, kHeightPx = 240.0;

ObstacleStateEstimatorConfig camera_config() {
  ObstacleStateEstimatorConfig c;
  c.camera = loom::PinholeIntrinsics{kFocalPx, kFocalPx, kCx, kCy, 0, 0};  // size unknown: no border cut
  return c;
}

// The simulated vehicle's truth in double; the estimator takes it as the
// autopilot reports it (core VehicleState, floats).
struct TruthVehicle {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  operator loom::VehicleState() const {  // NOLINT: implicit, so that the cases read as before
    loom::VehicleState s;
    s.position = loom::NedPoint{float(position_ned_m.x()), float(position_ned_m.y()), float(position_ned_m.z())};
    s.velocity =
        loom::NedVelocity{float(velocity_ned_mps.x()), float(velocity_ned_mps.y()), float(velocity_ned_mps.z())};
    s.attitude = loom::Attitude{float(roll_rad), float(pitch_rad), float(yaw_rad)};
    s.valid = true;
    return s;
  }
};

struct Obstacle {
  Eigen::Vector3d start_ned_m;
  Eigen::Vector3d velocity_ned_mps;
  double width_m, height_m;
  Eigen::Vector3d at(double t_s) const { return start_ned_m + t_s * velocity_ned_mps; }
};

// The obstacle's box through the pinhole (its centre's projection, its
// fronto-parallel extent f W / Z by f H / Z); false when behind or out of view.
bool project_box(const Obstacle& o, double t_s, const TruthVehicle& v, double* cx, double* cy, double* w,
                 double* h) {
  const Eigen::Matrix3d ned_from_camera =
      ned_from_body(v.roll_rad, v.pitch_rad, v.yaw_rad) * body_from_forward_camera(0.0);
  const Eigen::Vector3d p = ned_from_camera.transpose() * (o.at(t_s) - v.position_ned_m);
  if (p.z() < 1.0) return false;
  *cx = kCx + kFocalPx * p.x() / p.z();
  *cy = kCy + kFocalPx * p.y() / p.z();
  *w = kFocalPx * o.width_m / p.z();
  *h = kFocalPx * o.height_m / p.z();
  return *cx > 0 && *cx < kWidthPx && *cy > 0 && *cy < kHeightPx;
}

struct Sample {
  bool visible = false;
  TrackReport track;
  TruthVehicle vehicle;
};

// One frame: the vehicle at t, the track's box with Gaussian pixel noise,
// and the tracker's time to contact as a noise-free box filter would give
// it (from the box size one frame earlier): 1 / (d ln sqrt(w h) / dt).
template <typename VehicleAt>
Sample sample(const Obstacle& o, double t_s, double dt_s, VehicleAt vehicle_at, double noise_px, std::mt19937* rng,
              std::uint32_t id = 1) {
  std::normal_distribution<double> n(0.0, 1.0);
  Sample s;
  s.vehicle = vehicle_at(t_s);
  double cx = 0, cy = 0, w = 0, h = 0, cx0 = 0, cy0 = 0, w0 = 0, h0 = 0;
  s.visible = project_box(o, t_s, s.vehicle, &cx, &cy, &w, &h);
  const bool before = project_box(o, t_s - dt_s, vehicle_at(t_s - dt_s), &cx0, &cy0, &w0, &h0);
  s.track.id = id;
  s.track.cx_px = static_cast<float>(cx + noise_px * n(*rng));
  s.track.cy_px = static_cast<float>(cy + noise_px * n(*rng));
  s.track.w_px = static_cast<float>(w + noise_px * n(*rng));
  s.track.h_px = static_cast<float>(h + noise_px * n(*rng));
  s.track.updated = true;
  const double rate = before ? std::log(std::sqrt(w * h) / std::sqrt(w0 * h0)) / dt_s : 0.0;
  s.track.expansion_rate_per_s = static_cast<float>(rate);
  s.track.time_to_contact_s = rate > 0.0 ? static_cast<float>(1.0 / rate) : -1.0f;
  return s;
}

Span<const TrackReport> one(const TrackReport& t) { return Span<const TrackReport>(&t, 1); }

// The vehicle of the moving-obstacle case: north at 3 m/s, weaving east by
// +-3 m (0.08 Hz), yawing +-0.15 rad about 0.1 rad, nose 0.05 rad down,
// 0.02 rad of roll, 20 m up.
TruthVehicle weaving_vehicle(double t_s) {
  TruthVehicle v;
  const double w = 2.0 * loom::kPi * 0.08;
  v.position_ned_m = Eigen::Vector3d(3.0 * t_s, 3.0 * std::sin(w * t_s), -20.0);
  v.velocity_ned_mps = Eigen::Vector3d(3.0, 3.0 * w * std::cos(w * t_s), 0.0);
  v.yaw_rad = 0.1 + 0.15 * std::sin(0.7 * t_s);
  v.pitch_rad = -0.05;
  v.roll_rad = 0.02;
  return v;
}

// Runs the moving-obstacle case; the last report and the truth at its time.
struct RunResult {
  ObstacleStateReport last;
  Eigen::Vector3d true_relative_m, true_velocity_mps;
  int reports = 0;
  std::vector<ObstacleStateReport> all;
};

RunResult run_moving_case(const ObstacleStateEstimatorConfig& config, std::uint32_t seed) {
  const Obstacle o{Eigen::Vector3d(30.0, 6.0, -21.0), Eigen::Vector3d(-1.0, -0.6, 0.1), 0.8, 0.5};
  ObstacleStateEstimator est(config);
  std::mt19937 rng(seed);
  const double dt = 1.0 / 30.0;
  RunResult r;
  for (int k = 1; k <= 165; ++k) {  // 5.5 s: the range falls from 31 m to 9 m
    const double t = k * dt;
    const Sample s = sample(o, t, dt, weaving_vehicle, 0.5, &rng);
    REQUIRE(s.visible);
    ObstacleStateReports out;
    REQUIRE(est.step(t, s.vehicle, one(s.track), {}, &out));
    REQUIRE(out.size() == 1);
    r.last = out[0];
    r.all.push_back(out[0]);
    r.true_relative_m = o.at(t) - s.vehicle.position_ned_m;
    r.true_velocity_mps = o.velocity_ned_mps;
    ++r.reports;
  }
  return r;
}

}  // namespace

TEST_CASE("obstacle state: the camera's axes map to NED through the mount and the vehicle's attitude") {
  // Level, yaw 90 deg (facing east): the optical axis is east, the image's
  // x (right) is south, its y (down) is down.
  const double half_pi = 1.5707963267948966;
  const Eigen::Matrix3d R = ned_from_body(0.0, 0.0, half_pi) * body_from_forward_camera(0.0);
  CHECK((R.col(2) - Eigen::Vector3d(0, 1, 0)).norm() < 1e-12);
  CHECK((R.col(0) - Eigen::Vector3d(-1, 0, 0)).norm() < 1e-12);
  CHECK((R.col(1) - Eigen::Vector3d(0, 0, 1)).norm() < 1e-12);
  // Nose up by 0.3 rad and a camera tilted down by 0.3 rad: the axis is level, north.
  const Eigen::Matrix3d level = ned_from_body(0.0, 0.3, 0.0) * body_from_forward_camera(0.3);
  CHECK((level.col(2) - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);
  // A roll of +0.4 rad (right wing down) turns the image's x axis down.
  const Eigen::Matrix3d rolled = ned_from_body(0.4, 0.0, 0.0) * body_from_forward_camera(0.0);
  CHECK(rolled.col(0).z() == doctest::Approx(std::sin(0.4)));
  CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("obstacle state: an obstacle on a known line, seen from a weaving, yawing vehicle, converges") {
  // The obstacle (0.8 x 0.5 m: sqrt = 0.63 m, 26 % above the drone prior)
  // flies a straight line at (-1, -0.6, 0.1) m/s; the vehicle weaves and
  // yaws (the bearing motion against the own motion, cue a, gives the scale
  // the size prior gets wrong). After 5.5 s (range 31 m -> 8 m), over 5
  // noise draws:
  // - with the model matched to a straight flyer (acceleration PSD 0.05
  //   m^2/s^3): range within 10 %, velocity over ground within 0.5 m/s
  //   (|V| = 1.17 m/s);
  // - with the default drone model (0.5 m^2/s^3, a manoeuvring drone: the
  //   velocity may wander, so the scale is held less firmly): the truth
  //   within 3 sigma of the reported covariance, on the range and on each
  //   NED axis, and the range within 35 %.
  // The boxes' noise here is white (drawn per frame): the estimator is told
  // so (box_error_correlation_s = 0), in both models.
  ObstacleStateEstimatorConfig white = camera_config();
  white.box_error_correlation_s = 0.0;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    CAPTURE(seed);
    ObstacleStateEstimatorConfig straight = white;
    straight.drone_prior.accel_psd_m2_per_s3 = 0.05;
    const RunResult m = run_moving_case(straight, seed);
    const double true_range = m.true_relative_m.norm();
    CHECK(m.last.range_m == doctest::Approx(true_range).epsilon(0.10));
    CHECK((m.last.velocity_ned_mps - m.true_velocity_mps).norm() < 0.5);
    // The weave has told about the range: its relative spread well below
    // the size prior's, and falling (not yet halved, so not observable by
    // the flag's criterion); the flag is that criterion.
    const double prior_spread = straight.drone_prior.size_log_std;
    CHECK(m.last.range_rel_std < 0.65 * prior_spread);
    CHECK(m.last.range_rel_std < m.all[m.all.size() / 2].range_rel_std);
    for (const ObstacleStateReport& x : m.all)
      CHECK(x.range_observable == (x.range_rel_std * x.range_rel_std <=
                                   straight.range_observable_variance_ratio * prior_spread * prior_spread));

    const RunResult r = run_moving_case(white, seed);
    CHECK(r.last.range_m == doctest::Approx(true_range).epsilon(0.35));
    CHECK(std::fabs(r.last.range_m - true_range) < 3.0 * r.last.range_std_m);
    for (const RunResult* run : {&m, &r}) {
      for (int a = 0; a < 3; ++a) {
        const double err = run->last.relative_position_ned_m(a) - run->true_relative_m(a);
        CHECK(std::fabs(err) < 3.0 * std::sqrt(run->last.position_covariance_ned_m2(a, a)));
        const double verr = run->last.velocity_ned_mps(a) - run->true_velocity_mps(a);
        CHECK(std::fabs(verr) < 3.0 * std::sqrt(run->last.velocity_covariance_ned_m2ps2(a, a)));
      }
    }
    // Absolute = the vehicle's position as the estimator was given it (floats) + relative.
    const loom::VehicleState given = weaving_vehicle(165.0 / 30.0);
    const Eigen::Vector3d given_position(given.position.x_m, given.position.y_m, given.position.z_m);
    CHECK(r.last.position_ned_m.isApprox(given_position + r.last.relative_position_ned_m));
    CHECK(r.last.range_m == doctest::Approx(r.last.relative_position_ned_m.norm()));
    // The covariances are covariances: symmetric, positive definite.
    const Eigen::Matrix3d P = r.last.position_covariance_ned_m2;
    CHECK((P - P.transpose()).cwiseAbs().maxCoeff() < 1e-9 * P.cwiseAbs().maxCoeff());
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P).eigenvalues().minCoeff() > 0.0);
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(r.last.velocity_covariance_ned_m2ps2).eigenvalues().minCoeff() >
          0.0);
  }
}

TEST_CASE("obstacle state: without parallax the range stays unobservable, and says so, while the TTC converges") {
  // The vehicle flies north at 3 m/s, level; a drone 40 m ahead flies south
  // at 2 m/s on nearly the same line: no parallax (neither accelerates), no
  // size certainty (the drone prior), so the boxes fix the bearing and the
  // time to contact (8 s at the start) but not the range.
  const Obstacle o{Eigen::Vector3d(40.0, 0.6, -20.4), Eigen::Vector3d(-2.0, 0.0, 0.0), 0.6, 0.25};
  auto vehicle_at = [](double t_s) {
    TruthVehicle v;
    v.position_ned_m = Eigen::Vector3d(3.0 * t_s, 0.0, -20.0);
    v.velocity_ned_mps = Eigen::Vector3d(3.0, 0.0, 0.0);
    return v;
  };
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    CAPTURE(seed);
    ObstacleStateEstimator est(camera_config());
    std::mt19937 rng(seed);
    const double dt = 1.0 / 30.0;
    ObstacleStateReports out;
    double t = 0.0;
    for (int k = 1; k <= 120; ++k) {  // 4 s: 40 m -> 20 m
      t = k * dt;
      const Sample s = sample(o, t, dt, vehicle_at, 0.3, &rng);
      REQUIRE(s.visible);
      REQUIRE(est.step(t, s.vehicle, one(s.track), {}, &out));
      REQUIRE(out.size() == 1);
      CHECK_FALSE(out[0].range_observable);
    }
    const Eigen::Vector3d rel = o.at(t) - vehicle_at(t).position_ned_m;
    CHECK(out[0].range_rel_std > 0.8 * camera_config().drone_prior.size_log_std);
    CHECK(std::fabs(out[0].range_m - rel.norm()) < 2.5 * out[0].range_std_m);
    CHECK(out[0].time_to_contact_s == doctest::Approx(rel.x() / 5.0).epsilon(0.1));
  }
}

TEST_CASE("obstacle state: the attitude's held error is in the reported covariance") {
  // A hovering vehicle whose reported heading is 5 deg off (one sigma of the
  // default attitude_yaw_std_rad) watches a drone cross 12 m ahead. The
  // boxes fix the bearing in the camera to a few mrad; in NED it is off by
  // the heading error, 1 m across the line of sight. With the attitude's
  // error in the covariance the truth is inside 3 sigma on every axis;
  // without it, it is far outside across the line of sight.
  const Obstacle o{Eigen::Vector3d(12.0, -3.0, -20.5), Eigen::Vector3d(0.0, 2.0, 0.0), 0.5, 0.3};
  const double yaw_error_rad = 5.0 * loom::kPi / 180.0;
  auto truth_at = [](double) {
    TruthVehicle v;
    v.position_ned_m = Eigen::Vector3d(0.0, 0.0, -20.0);
    return v;
  };
  ObstacleStateEstimatorConfig told = camera_config(), untold = camera_config();
  untold.attitude_tilt_std_rad = untold.attitude_yaw_std_rad = 0.0;
  ObstacleStateEstimator with_attitude(told), without_attitude(untold);
  std::mt19937 rng(5);
  const double dt = 1.0 / 30.0;
  ObstacleStateReports a, b;
  double t = 0.0;
  for (int k = 1; k <= 60; ++k) {
    t = k * dt;
    const Sample s = sample(o, t, dt, truth_at, 0.3, &rng);
    REQUIRE(s.visible);
    TruthVehicle reported = s.vehicle;
    reported.yaw_rad += yaw_error_rad;
    REQUIRE(with_attitude.step(t, reported, one(s.track), {}, &a));
    REQUIRE(without_attitude.step(t, reported, one(s.track), {}, &b));
  }
  REQUIRE(a.size() == 1);
  REQUIRE(b.size() == 1);
  const Eigen::Vector3d rel = o.at(t) - truth_at(t).position_ned_m;
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(rel).normalized();  // horizontal, across the line of sight
  const double err_a = across.dot(a[0].relative_position_ned_m - rel);
  const double err_b = across.dot(b[0].relative_position_ned_m - rel);
  CHECK(std::fabs(err_a) > 0.5);  // the heading error shows: about 1 m
  CHECK(std::fabs(err_a) < 3.0 * std::sqrt(across.dot(a[0].position_covariance_ned_m2 * across)));
  CHECK(std::fabs(err_b) > 3.0 * std::sqrt(across.dot(b[0].position_covariance_ned_m2 * across)));
}

TEST_CASE("obstacle state: the detection box is measured, not the tracker's filtered box") {
  // The tracker's box lags its detection by 10 px: the state starts on the
  // detection's bearing; told to take the filtered box, on that one's.
  TrackReport t;
  t.id = 4;
  t.cx_px = 150.0f;
  t.cy_px = 120.0f;
  t.w_px = t.h_px = 20.0f;
  t.detected_cx_px = 160.0f;
  t.detected_cy_px = 120.0f;
  t.detected_w_px = t.detected_h_px = 20.0f;
  t.updated = true;
  ObstacleStateEstimatorConfig config = camera_config();
  ObstacleStateEstimator detection(config);
  config.use_detection_box = false;
  ObstacleStateEstimator filtered(config);
  TruthVehicle v;
  ObstacleStateReports a, b;
  REQUIRE(detection.step(0.1, v, one(t), {}, &a));
  REQUIRE(filtered.step(0.1, v, one(t), {}, &b));
  REQUIRE(a.size() == 1);
  REQUIRE(b.size() == 1);
  // A level camera looking north: camera x is east. The detection is at the
  // principal point (no bearing); the filtered box 10 px left of it.
  CHECK(std::fabs(a[0].relative_position_ned_m.y()) < 1e-9);
  CHECK(b[0].relative_position_ned_m.y() / b[0].relative_position_ned_m.x() == doctest::Approx(-10.0 / kFocalPx));
  // A coasting track has no detection: its state is only predicted.
  t.updated = false;
  REQUIRE(detection.step(0.2, v, one(t), {}, &a));
  CHECK_FALSE(a[0].measured);
}

TEST_CASE("obstacle state: a static obstacle approached head-on gives range = own speed x time to contact") {
  // Level flight north at 5 m/s at a static obstacle 40 m ahead of unknown
  // class (generic prior 1 m) that is 1.4 m across: the size prior is 29 %
  // off. After 5 s (15 m to go): range within 10 % of 5 m/s x the true TTC
  // (the truth: the obstacle is static), the reported TTC within 10 %, the
  // speed over ground below 0.5 m/s, and the expansion cue (b) applied.
  const Obstacle o{Eigen::Vector3d(40.0, 0.5, -20.3), Eigen::Vector3d::Zero(), 1.4, 1.4};
  auto vehicle_at = [](double t_s) {
    TruthVehicle v;
    v.position_ned_m = Eigen::Vector3d(5.0 * t_s, 0.0, -20.0);
    v.velocity_ned_mps = Eigen::Vector3d(5.0, 0.0, 0.0);
    return v;
  };
  ObstacleStateEstimatorConfig config = camera_config();
  config.default_class = ObstacleClass::kGeneric;
  config.box_error_correlation_s = 0.0;  // the boxes' noise here is white, drawn per frame
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    CAPTURE(seed);
    ObstacleStateEstimator est(config);
    std::mt19937 rng(seed);
    const double dt = 1.0 / 30.0;
    ObstacleStateReports out;
    double t = 0.0;
    for (int k = 1; k <= 150; ++k) {
      t = k * dt;
      const Sample s = sample(o, t, dt, vehicle_at, 0.5, &rng);
      REQUIRE(s.visible);
      REQUIRE(est.step(t, s.vehicle, one(s.track), {}, &out));
    }
    REQUIRE(out.size() == 1);
    const Eigen::Vector3d rel = o.at(t) - vehicle_at(t).position_ned_m;
    const double true_ttc_s = rel.x() / 5.0;
    CHECK(out[0].range_m == doctest::Approx(5.0 * true_ttc_s).epsilon(0.10));
    CHECK(out[0].range_m == doctest::Approx(rel.norm()).epsilon(0.10));
    CHECK(out[0].time_to_contact_s == doctest::Approx(true_ttc_s).epsilon(0.10));
    CHECK(out[0].range_m == doctest::Approx(5.0 * out[0].time_to_contact_s).epsilon(0.10));
    CHECK(out[0].velocity_ned_mps.norm() < 0.5);
    // A static obstacle's range follows from the own speed: observable.
    CHECK(out[0].range_observable);
    CHECK(out[0].expansion_updates > 0);
    CHECK(est.counters().expansion_updates > 0);
    CHECK(out[0].object_class == ObstacleClass::kGeneric);
  }
}

TEST_CASE("obstacle state: non-finite telemetry, time or boxes are refused, counted, and change nothing") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Obstacle o{Eigen::Vector3d(30.0, 6.0, -21.0), Eigen::Vector3d(-1.0, -0.6, 0.1), 0.8, 0.5};
  ObstacleStateEstimator clean(camera_config()), dirty(camera_config());
  std::mt19937 rng(3);
  const double dt = 1.0 / 30.0;
  std::uint32_t refused = 0, rejected = 0;
  ObstacleStateReports a, b;
  for (int k = 1; k <= 60; ++k) {
    const double t = k * dt;
    const Sample s = sample(o, t, dt, weaving_vehicle, 0.5, &rng);
    REQUIRE(clean.step(t, s.vehicle, one(s.track), {}, &a));
    if (k % 10 == 5) {  // a bad step first, at the same time: refused, no trace
      TruthVehicle bad = s.vehicle;
      switch ((k / 10) % 4) {
        case 0: bad.yaw_rad = nan; break;
        case 1: bad.velocity_ned_mps.y() = inf; break;
        case 2: bad.position_ned_m.z() = nan; break;
        default: bad.roll_rad = -inf; break;
      }
      ObstacleStateReports junk;
      junk.push_back(ObstacleStateReport{});
      CHECK_FALSE(dirty.step(t, bad, one(s.track), {}, &junk));
      CHECK(junk.size() == 0);
      ++refused;
    }
    REQUIRE(dirty.step(t, s.vehicle, one(s.track), {}, &b));
    if (k % 10 == 7) {  // time not increasing: refused
      CHECK_FALSE(dirty.step(t, s.vehicle, one(s.track), {}, nullptr));
      CHECK_FALSE(dirty.step(nan, s.vehicle, one(s.track), {}, nullptr));
      refused += 2;
    }
  }
  CHECK(dirty.counters().refused_steps == refused);
  CHECK(clean.counters().refused_steps == 0);
  REQUIRE(a.size() == 1);
  REQUIRE(b.size() == 1);
  CHECK(a[0].relative_position_ned_m == b[0].relative_position_ned_m);
  CHECK(a[0].velocity_ned_mps == b[0].velocity_ned_mps);
  CHECK(a[0].position_covariance_ned_m2 == b[0].position_covariance_ned_m2);
  // A class span of the wrong size is refused too.
  const ObstacleClass two[2] = {ObstacleClass::kDrone, ObstacleClass::kPerson};
  const Sample s = sample(o, 61 * dt, dt, weaving_vehicle, 0.5, &rng);
  CHECK_FALSE(dirty.step(61 * dt, s.vehicle, one(s.track), Span<const ObstacleClass>(two, 2), nullptr));
  // A NaN box: that track is rejected (counted) and its state not updated,
  // only predicted, like a coasting one.
  TrackReport bad_box = s.track;
  bad_box.w_px = std::numeric_limits<float>::quiet_NaN();
  TrackReport coasting = s.track;
  coasting.updated = false;
  ObstacleStateEstimator rejecting = dirty, predicting = dirty;
  ObstacleStateReports r1, r2;
  REQUIRE(rejecting.step(61 * dt, s.vehicle, one(bad_box), {}, &r1));
  REQUIRE(predicting.step(61 * dt, s.vehicle, one(coasting), {}, &r2));
  ++rejected;
  CHECK(rejecting.counters().rejected_tracks == rejected);
  REQUIRE(r1.size() == 1);
  REQUIRE(r2.size() == 1);
  CHECK_FALSE(r1[0].measured);
  CHECK(r1[0].relative_position_ned_m == r2[0].relative_position_ned_m);
  CHECK(r1[0].bearing_updates == b[0].bearing_updates);
  // A NaN box never starts a state.
  ObstacleStateEstimator fresh(camera_config());
  REQUIRE(fresh.step(1.0, s.vehicle, one(bad_box), {}, nullptr));
  CHECK(fresh.state_count() == 0);
  CHECK(fresh.counters().rejected_tracks == 1);
}

TEST_CASE("obstacle state: a full table refuses new tracks and counts them, never evicting a state") {
  const int cap_tracks = cap::kMaxObstacleStates_tracks;
  const int extra = 3;
  std::vector<TrackReport> tracks;
  for (int i = 0; i < cap_tracks + extra; ++i) {
    TrackReport t;
    t.id = static_cast<std::uint32_t>(100 + i);
    t.cx_px = static_cast<float>(20 + 8 * (i % 32));
    t.cy_px = 120.0f;
    t.w_px = t.h_px = 10.0f;
    t.updated = true;
    tracks.push_back(t);
  }
  ObstacleStateEstimator est(camera_config());
  TruthVehicle v;
  ObstacleStateReports out;
  const Span<const TrackReport> all(tracks.data(), tracks.size());
  REQUIRE(est.step(0.1, v, all, {}, &out));
  CHECK(est.state_count() == static_cast<std::size_t>(cap_tracks));
  CHECK(out.size() == static_cast<std::size_t>(cap_tracks));
  CHECK(est.counters().refused_births == static_cast<std::uint32_t>(extra));
  CHECK(est.counters().births == static_cast<std::uint32_t>(cap_tracks));
  REQUIRE(est.step(0.2, v, all, {}, &out));
  CHECK(est.counters().refused_births == static_cast<std::uint32_t>(2 * extra));
  // The first-born are kept, in id order.
  for (int i = 0; i < cap_tracks; ++i) CHECK(out[static_cast<std::size_t>(i)].track_id == tracks[static_cast<std::size_t>(i)].id);
}

TEST_CASE("obstacle state: a state whose track is no longer reported is dropped after the timeout") {
  ObstacleStateEstimatorConfig config = camera_config();
  const Obstacle o{Eigen::Vector3d(30.0, 6.0, -21.0), Eigen::Vector3d(-1.0, -0.6, 0.1), 0.8, 0.5};
  ObstacleStateEstimator est(config);
  std::mt19937 rng(5);
  const double dt = 1.0 / 30.0;
  double t = 0.0;
  int k = 0;
  for (k = 1; k <= 30; ++k) {
    t = k * dt;
    const Sample s = sample(o, t, dt, weaving_vehicle, 0.5, &rng);
    REQUIRE(est.step(t, s.vehicle, one(s.track), {}, nullptr));
  }
  const double last_seen = t;
  CHECK(est.state_count() == 1);
  ObstacleStateReports out;
  for (;; ++k) {  // no tracks any more
    t = k * dt;
    REQUIRE(est.step(t, weaving_vehicle(t), {}, {}, &out));
    if (t - last_seen <= config.track_timeout_s) {
      CHECK(out.size() == 1);
      CHECK_FALSE(out[0].measured);
    } else {
      CHECK(out.size() == 0);
      break;
    }
  }
  CHECK(est.counters().dropped_stale == 1);
  CHECK(est.state_count() == 0);
  // Its id coming back later starts a new state.
  const Sample s = sample(o, t + dt, dt, weaving_vehicle, 0.5, &rng);
  REQUIRE(est.step(t + dt, s.vehicle, one(s.track), {}, &out));
  CHECK(est.counters().births == 2);
}

TEST_CASE("obstacle state: the same inputs give the same bytes, whatever the order of the tracks") {
  const RunResult a = run_moving_case(camera_config(), 7);
  const RunResult b = run_moving_case(camera_config(), 7);
  REQUIRE(a.all.size() == b.all.size());
  for (std::size_t i = 0; i < a.all.size(); ++i) {
    CHECK(a.all[i].relative_position_ned_m == b.all[i].relative_position_ned_m);
    CHECK(a.all[i].velocity_covariance_ned_m2ps2 == b.all[i].velocity_covariance_ned_m2ps2);
  }
  // Two obstacles, given in either order: the same states, reported in id order.
  const Obstacle o1{Eigen::Vector3d(30.0, 6.0, -21.0), Eigen::Vector3d(-1.0, -0.6, 0.1), 0.8, 0.5};
  const Obstacle o2{Eigen::Vector3d(25.0, -2.0, -19.0), Eigen::Vector3d(0.5, 0.8, 0.0), 0.5, 0.5};
  ObstacleStateEstimator forward(camera_config()), backward(camera_config());
  std::mt19937 rng1(9), rng2(9);
  const double dt = 1.0 / 30.0;
  ObstacleStateReports fo, bo;
  for (int k = 1; k <= 60; ++k) {
    const double t = k * dt;
    const Sample s1 = sample(o1, t, dt, weaving_vehicle, 0.5, &rng1, 4);
    const Sample s2 = sample(o2, t, dt, weaving_vehicle, 0.5, &rng2, 9);
    REQUIRE(s1.visible);
    REQUIRE(s2.visible);
    const TrackReport f[2] = {s1.track, s2.track};
    const TrackReport r[2] = {s2.track, s1.track};
    const ObstacleClass fc[2] = {ObstacleClass::kDrone, ObstacleClass::kPerson};
    const ObstacleClass rc[2] = {ObstacleClass::kPerson, ObstacleClass::kDrone};
    REQUIRE(forward.step(t, s1.vehicle, Span<const TrackReport>(f, 2), Span<const ObstacleClass>(fc, 2), &fo));
    REQUIRE(backward.step(t, s1.vehicle, Span<const TrackReport>(r, 2), Span<const ObstacleClass>(rc, 2), &bo));
  }
  REQUIRE(fo.size() == 2);
  REQUIRE(bo.size() == 2);
  CHECK(fo[0].track_id == 4);
  CHECK(fo[1].track_id == 9);
  CHECK(fo[1].object_class == ObstacleClass::kPerson);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(fo[i].track_id == bo[i].track_id);
    CHECK(fo[i].relative_position_ned_m == bo[i].relative_position_ned_m);
    CHECK(fo[i].position_covariance_ned_m2 == bo[i].position_covariance_ned_m2);
  }
}

TEST_CASE("obstacle state: a box cut by the image border is not used; boxes the filter cannot explain restart it") {
  ObstacleStateEstimatorConfig config = camera_config();
  config.camera.width_px = static_cast<int>(kWidthPx);
  config.camera.height_px = static_cast<int>(kHeightPx);
  ObstacleStateEstimator est(config);
  TruthVehicle v;
  TrackReport t;
  t.id = 3;
  t.cx_px = 4.0f;  // a 12 px box reaching past x = 0: entering the view
  t.cy_px = 120.0f;
  t.w_px = t.h_px = 12.0f;
  t.updated = true;
  REQUIRE(est.step(0.1, v, one(t), {}, nullptr));
  CHECK(est.state_count() == 0);  // no state from a cut box
  CHECK(est.counters().border_boxes == 1);
  t.cx_px = 160.0f;  // whole: a state
  REQUIRE(est.step(0.2, v, one(t), {}, nullptr));
  REQUIRE(est.state_count() == 1);
  ObstacleStateReports out;
  t.cx_px = 317.0f;  // cut at the right border: predicted only
  REQUIRE(est.step(0.3, v, one(t), {}, &out));
  REQUIRE(out.size() == 1);
  CHECK_FALSE(out[0].measured);
  CHECK(out[0].bearing_updates == 1);
  CHECK(est.counters().border_boxes == 2);
  // A box jumping across the image and growing fourfold: outside the gate,
  // not used; after restart_after_gated_boxes of them the state restarts
  // from the box (at the prior size's range of the new angular size).
  t.cx_px = 60.0f;
  t.w_px = t.h_px = 48.0f;
  double t_s = 0.3;
  for (int k = 1; k < config.restart_after_gated_boxes; ++k) {
    t_s += 0.1;
    REQUIRE(est.step(t_s, v, one(t), {}, &out));
    CHECK_FALSE(out[0].measured);
  }
  CHECK(est.counters().gated_boxes == static_cast<std::uint32_t>(config.restart_after_gated_boxes - 1));
  CHECK(est.counters().restarts == 0);
  t_s += 0.1;
  REQUIRE(est.step(t_s, v, one(t), {}, &out));
  CHECK(est.counters().restarts == 1);
  CHECK(out[0].measured);
  // The restarted state is a new state from that box: the same as a fresh
  // estimator's from it, its range about the prior size's (the mixture's
  // mean lies above the median by the prior's skew, within one sigma).
  ObstacleStateEstimator fresh(config);
  ObstacleStateReports fresh_out;
  REQUIRE(fresh.step(t_s, v, one(t), {}, &fresh_out));
  REQUIRE(fresh_out.size() == 1);
  CHECK((out[0].relative_position_ned_m - fresh_out[0].relative_position_ned_m).norm() < 1e-9);
  CHECK((out[0].position_covariance_ned_m2 - fresh_out[0].position_covariance_ned_m2).cwiseAbs().maxCoeff() < 1e-9);
  const double median_range_m = config.drone_prior.size_m() / (48.0 / kFocalPx);
  CHECK(out[0].relative_position_ned_m.x() > median_range_m);
  CHECK(out[0].relative_position_ned_m.x() < median_range_m * std::exp(config.drone_prior.size_log_std));
}
