// Seed 001, sections I and III.2: the obstacle states in the world frame
// (see the header for the frames, the steps and the fusion of the cues).
#include "algo/tracking/obstacle_state_estimator.hpp"

#include <cmath>

#include "algo/tracking/box_measurement.hpp"

namespace loom {

namespace {

bool finite_box(const TrackReport& t) {
  return std::isfinite(t.cx_px) && std::isfinite(t.cy_px) && std::isfinite(t.w_px) && std::isfinite(t.h_px) &&
         t.w_px > 0.0f && t.h_px > 0.0f;
}

Eigen::Vector3d position_of(const VehicleState& v) {
  return Eigen::Vector3d(v.position.x_m, v.position.y_m, v.position.z_m);
}
Eigen::Vector3d velocity_of(const VehicleState& v) {
  return Eigen::Vector3d(v.velocity.vx_mps, v.velocity.vy_mps, v.velocity.vz_mps);
}

bool finite_vehicle(const VehicleState& v) {
  return position_of(v).allFinite() && velocity_of(v).allFinite() && std::isfinite(v.attitude.roll_rad) &&
         std::isfinite(v.attitude.pitch_rad) && std::isfinite(v.attitude.yaw_rad);
}

// True when the box comes within margin_px of the image's border (when its size is known).
bool cut_by_border(const TrackReport& t, const PinholeIntrinsics& cam, double margin_px) {
  if (cam.width_px <= 0 || cam.height_px <= 0) return false;
  const double x0 = t.cx_px - 0.5 * t.w_px, x1 = t.cx_px + 0.5 * t.w_px;
  const double y0 = t.cy_px - 0.5 * t.h_px, y1 = t.cy_px + 0.5 * t.h_px;
  return x0 < margin_px || y0 < margin_px || x1 > cam.width_px - margin_px || y1 > cam.height_px - margin_px;
}

struct BoxPx {
  double cx, cy, w, h;
};

bool known_class(ObstacleClass c) {
  return c == ObstacleClass::kGeneric || c == ObstacleClass::kPerson || c == ObstacleClass::kDrone;
}

// The box the state takes: the detection itself when the tracker gives it
// (use_detection_box), else the tracker's box.
BoxPx box_of(const TrackReport& t, bool use_detection) {
  if (use_detection && t.updated && t.detected_w_px > 0.0f && t.detected_h_px > 0.0f &&
      std::isfinite(t.detected_cx_px) && std::isfinite(t.detected_cy_px) && std::isfinite(t.detected_w_px) &&
      std::isfinite(t.detected_h_px))
    return BoxPx{t.detected_cx_px, t.detected_cy_px, t.detected_w_px, t.detected_h_px};
  return BoxPx{t.cx_px, t.cy_px, t.w_px, t.h_px};
}

}  // namespace

const char* to_string(ObstacleClass object_class) {
  switch (object_class) {
    case ObstacleClass::kGeneric: return "generic";
    case ObstacleClass::kPerson: return "person";
    case ObstacleClass::kDrone: return "drone";
  }
  return "?";
}

double ObstacleClassPrior::size_m() const { return std::sqrt(width_m * height_m); }

const ObstacleClassPrior& ObstacleStateEstimator::prior_of(ObstacleClass object_class) const {
  switch (object_class) {
    case ObstacleClass::kPerson: return config_.person_prior;
    case ObstacleClass::kDrone: return config_.drone_prior;
    case ObstacleClass::kGeneric: break;
  }
  return config_.generic_prior;
}

int ObstacleStateEstimator::find(std::uint32_t id) const {
  for (std::size_t i = 0; i < states_.size(); ++i)
    if (states_[i].id == id) return static_cast<int>(i);
  return -1;
}

void ObstacleStateEstimator::reset() {
  states_.clear();
  own_velocity_ned_mps_.setZero();
  counters_ = ObstacleStateCounters{};
  last_t_s_ = 0.0;
  have_time_ = false;
}

RangeBankConfig ObstacleStateEstimator::bank_config(ObstacleClass object_class) const {
  const ObstacleClassPrior& prior = prior_of(object_class);
  RangeBankConfig c;
  c.filter = config_.filter;
  c.filter.prior_obstacle_speed_std_mps = prior.speed_std_mps;
  c.filter.obstacle_accel_psd_m2_per_s3 = prior.accel_psd_m2_per_s3;
  c.size_median_m = prior.size_m();
  c.size_log_std = prior.size_log_std;
  c.evidence_correlation_s = config_.box_error_correlation_s;
  return c;
}

bool ObstacleStateEstimator::step(double t_s, const VehicleState& vehicle, Span<const TrackReport> tracks,
                                  Span<const ObstacleClass> classes, ObstacleStateReports* out) {
  if (out != nullptr) out->clear();
  if (!std::isfinite(t_s) || (have_time_ && !(t_s > last_t_s_)) || !finite_vehicle(vehicle) ||
      (classes.size() != 0 && classes.size() != tracks.size())) {
    ++counters_.refused_steps;
    return false;
  }
  const Eigen::Matrix3d ned_from_camera =
      ned_from_body(vehicle.attitude.roll_rad, vehicle.attitude.pitch_rad, vehicle.attitude.yaw_rad) *
      body_from_forward_camera(config_.camera_tilt_down_rad);
  // The own velocity: the reported one through the vehicle's velocity-loop low-pass.
  const double dt_s = have_time_ ? t_s - last_t_s_ : 0.0;
  const double tc_s = config_.own_velocity_time_constant_s;
  own_velocity_ned_mps_ = have_time_ && tc_s > 0.0
                              ? Eigen::Vector3d(own_velocity_ned_mps_ + dt_s / (tc_s + dt_s) * (velocity_of(vehicle) - own_velocity_ned_mps_))
                              : velocity_of(vehicle);
  const Eigen::Vector3d own_velocity_camera_mps = ned_from_camera.transpose() * own_velocity_ned_mps_;
  // The own velocity's error wanders as a Gauss-Markov process: its
  // derivative's PSD 2 sigma^2 / tau per axis (NED), in camera axes.
  const double tau_s = config_.vehicle_velocity_noise_time_constant_s;
  const double h2 = config_.vehicle_velocity_noise_horizontal_mps * config_.vehicle_velocity_noise_horizontal_mps;
  const double v2 = config_.vehicle_velocity_noise_vertical_mps * config_.vehicle_velocity_noise_vertical_mps;
  const Eigen::Matrix3d own_error_psd_ned =
      tau_s > 0.0 ? Eigen::Matrix3d(Eigen::Vector3d(2.0 * h2 / tau_s, 2.0 * h2 / tau_s, 2.0 * v2 / tau_s).asDiagonal())
                  : Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d own_error_psd_camera = ned_from_camera.transpose() * own_error_psd_ned * ned_from_camera;

  // 1-2: every state into the current camera axes, then to t_s.
  for (std::size_t i = 0; i < states_.size(); ++i) {
    State& s = states_[i];
    s.measured = false;
    s.box_nis = -1.0;
    const Eigen::Matrix3d now_from_then = ned_from_camera.transpose() * s.ned_from_camera;
    if (!s.filter.rotate_axes(now_from_then) ||
        !s.filter.predict(t_s - s.last_t_s, own_velocity_camera_mps, own_error_psd_camera)) {
      s.alive = false;
      ++counters_.dropped_failed;
      continue;
    }
    s.ned_from_camera = ned_from_camera;
    s.last_t_s = t_s;
  }
  // 3-4: the tracks' boxes (and, at a state's start, its time to contact).
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const ObstacleClass object_class = classes.size() != 0 ? classes[k] : config_.default_class;
    if (!finite_box(tracks[k]) || !known_class(object_class)) {
      ++counters_.rejected_tracks;
      const int i = find(tracks[k].id);  // still reported: not stale
      if (i >= 0) states_[static_cast<std::size_t>(i)].last_seen_t_s = t_s;
      continue;
    }
    measure(tracks[k], object_class, t_s, ned_from_camera, own_velocity_camera_mps);
  }
  // 5: stale or failed states out, keeping the order of the others.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    const bool stale = t_s - states_[i].last_seen_t_s > config_.track_timeout_s;
    if (stale && states_[i].alive) ++counters_.dropped_stale;
    if (stale || !states_[i].alive) continue;
    if (kept != i) states_[kept] = states_[i];
    ++kept;
  }
  states_.resize(kept);
  ++counters_.steps;
  last_t_s_ = t_s;
  have_time_ = true;
  if (out != nullptr) report(vehicle, t_s, out);
  return true;
}

BearingMeasurement ObstacleStateEstimator::measurement_of(const TrackReport& track,
                                                          const Eigen::Matrix3d& ned_from_camera) const {
  const PinholeIntrinsics& cam = config_.camera;
  const BoxPx b = box_of(track, config_.use_detection_box);
  if (config_.upright_box_size) return bearing_from_upright_box(b.cx, b.cy, b.w, b.h, cam, ned_from_camera.transpose());
  return bearing_from_box(b.cx, b.cy, b.w, b.h, cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px);
}

bool ObstacleStateEstimator::start(State* s, const BearingMeasurement& z, const TrackReport& track,
                                   const Eigen::Vector3d& own_velocity_camera_mps) {
  RangeBank bank(bank_config(s->object_class));
  if (!bank.initialise(z) || !bank.predict(0.0, own_velocity_camera_mps)) return false;
  s->filter = bank;
  s->measured = true;
  ++s->bearing_updates;
  // The first and only cue: it carries the tracker's tentative frames.
  apply_expansion_cue(track, s);
  return true;
}

void ObstacleStateEstimator::measure(const TrackReport& track, ObstacleClass object_class, double t_s,
                                     const Eigen::Matrix3d& ned_from_camera,
                                     const Eigen::Vector3d& own_velocity_camera_mps) {
  int i = find(track.id);
  if (i >= 0 && !states_[static_cast<std::size_t>(i)].alive) return;  // failed this step; dropped below
  const BoxPx b = box_of(track, config_.use_detection_box);
  TrackReport used = track;
  used.cx_px = b.cx, used.cy_px = b.cy, used.w_px = b.w, used.h_px = b.h;
  const bool cut = track.updated && cut_by_border(used, config_.camera, config_.border_margin_px);
  if (cut) ++counters_.border_boxes;
  if (i >= 0 && cut) {
    states_[static_cast<std::size_t>(i)].last_seen_t_s = t_s;
    return;  // predicted only
  }
  const BearingMeasurement z = measurement_of(track, ned_from_camera);
  if (i < 0) {
    if (!track.updated || cut) return;  // a state starts from a measured, whole box
    if (states_.size() == states_.capacity()) {
      ++counters_.refused_births;
      return;
    }
    State s;
    s.id = track.id;
    s.object_class = object_class;
    s.ned_from_camera = ned_from_camera;
    s.birth_t_s = s.last_t_s = s.last_seen_t_s = t_s;
    if (!start(&s, z, track, own_velocity_camera_mps)) {
      ++counters_.dropped_failed;
      return;
    }
    ++counters_.births;
    states_.push_back(s);
    return;
  }
  State& s = states_[static_cast<std::size_t>(i)];
  s.last_seen_t_s = t_s;
  if (!track.updated) return;  // coasting: the tracker's box is its own prediction, no evidence
  const double d2 = s.filter.mahalanobis_squared(z);
  if (!(d2 >= 0.0) || d2 > config_.bearing_gate_chi2) {
    ++counters_.gated_boxes;
    if (++s.gated_in_a_row < config_.restart_after_gated_boxes) return;
    // The filter cannot explain the boxes any more: restart from this one.
    State restarted = s;
    restarted.ned_from_camera = ned_from_camera;
    if (!start(&restarted, z, track, own_velocity_camera_mps)) return;
    restarted.gated_in_a_row = 0;
    s = restarted;
    ++counters_.restarts;
    return;
  }
  s.gated_in_a_row = 0;
  if (!s.filter.update(z)) {
    ++counters_.failed_updates;
    return;
  }
  s.measured = true;
  s.box_nis = d2;
  ++s.bearing_updates;
}

void ObstacleStateEstimator::apply_expansion_cue(const TrackReport& track, State* s) {
  if (!config_.expansion_cue_enabled || !track.updated) return;
  const double tau_s = track.time_to_contact_s;
  if (!(tau_s > 0.0) || !(tau_s <= config_.expansion_cue_max_ttc_s)) return;
  // The closing speed must be known to a fraction of itself (see the config).
  const double closing_mps = s->filter.relative_velocity_mps()(2) * -1.0;
  const double closing_std_mps = std::sqrt(std::fmax(0.0, s->filter.covariance()(5, 5)));
  if (!(closing_mps > 0.0) || closing_std_mps > config_.expansion_cue_max_closing_rel_std * closing_mps) return;
  // tau = 1 / rate: sigma_tau = sigma_rate / rate^2 = sigma_rate tau^2.
  const double tau_std_s = config_.expansion_rate_std_per_s * tau_s * tau_s;
  const double d2 =
      s->filter.time_to_contact_mahalanobis_squared(tau_s, tau_std_s, config_.expansion_cue_min_closing_mps);
  if (d2 < 0.0) return;  // not closing: the cue does not apply
  if (d2 > config_.expansion_cue_gate_chi2) {
    ++counters_.expansion_gated;
    return;
  }
  if (s->filter.update_time_to_contact(tau_s, tau_std_s, config_.expansion_cue_min_closing_mps)) {
    ++s->expansion_updates;
    ++counters_.expansion_updates;
  }
}

namespace {

// [a]x, the cross-product matrix: [a]x b = a x b.
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

}  // namespace

void ObstacleStateEstimator::report(const VehicleState& vehicle, double t_s, ObstacleStateReports* out) const {
  // The angles held over a track (NED axes: tilt about north and east,
  // heading about down): the attitude's and the box centre's. A small
  // rotation dtheta moves a vector a by dtheta x a = -[a]x dtheta.
  const double b2 = config_.box_bearing_bias_std_rad * config_.box_bearing_bias_std_rad;
  const double tilt2 = config_.attitude_tilt_std_rad * config_.attitude_tilt_std_rad + b2;
  const double yaw2 = config_.attitude_yaw_std_rad * config_.attitude_yaw_std_rad + b2;
  const Eigen::Matrix3d held_angles = Eigen::Vector3d(tilt2, tilt2, yaw2).asDiagonal();
  const double h2 = config_.vehicle_velocity_noise_horizontal_mps * config_.vehicle_velocity_noise_horizontal_mps;
  const double v2 = config_.vehicle_velocity_noise_vertical_mps * config_.vehicle_velocity_noise_vertical_mps;
  const Eigen::Matrix3d own_velocity_error = Eigen::Vector3d(h2, h2, v2).asDiagonal();
  // Ids in increasing order (n <= 32: a selection by smallest remaining id).
  std::uint32_t previous = 0;
  bool first = true;
  for (std::size_t n = 0; n < states_.size(); ++n) {
    int best = -1;
    for (std::size_t i = 0; i < states_.size(); ++i) {
      const std::uint32_t id = states_[i].id;
      if ((first || id > previous) && (best < 0 || id < states_[static_cast<std::size_t>(best)].id))
        best = static_cast<int>(i);
    }
    if (best < 0) break;
    const State& s = states_[static_cast<std::size_t>(best)];
    previous = s.id;
    first = false;
    const Eigen::Matrix3d& R = s.ned_from_camera;
    const BearingCovariance& P = s.filter.covariance();
    ObstacleStateReport r;
    r.track_id = s.id;
    r.object_class = s.object_class;
    const Eigen::Vector3d p_c = s.filter.position_m();
    r.relative_position_ned_m = R * p_c;
    r.position_ned_m = position_of(vehicle) + r.relative_position_ned_m;
    r.velocity_ned_mps = R * s.filter.state().segment<3>(3);
    const Eigen::Matrix3d across_p = cross_matrix(r.relative_position_ned_m);
    const Eigen::Vector3d relative_velocity_ned_mps = R * s.filter.relative_velocity_mps();
    const Eigen::Matrix3d across_v = cross_matrix(relative_velocity_ned_mps);
    r.position_covariance_ned_m2 =
        R * P.block<3, 3>(0, 0) * R.transpose() + across_p * held_angles * across_p.transpose();
    r.velocity_covariance_ned_m2ps2 = R * P.block<3, 3>(3, 3) * R.transpose() +
                                      across_v * held_angles * across_v.transpose() + own_velocity_error;
    r.range_m = p_c.norm();
    if (r.range_m > 0.0) {
      const Eigen::Vector3d u = r.relative_position_ned_m / r.range_m;
      r.range_std_m = std::sqrt(std::fmax(0.0, u.dot(r.position_covariance_ned_m2 * u)));
      const double closing_mps = -u.dot(relative_velocity_ned_mps);
      r.time_to_contact_s = closing_mps > 0.0 ? r.range_m / closing_mps : -1.0;
    }
    r.range_rel_std = s.filter.log_range_std();
    const double prior = s.filter.prior_log_range_std();
    r.range_observable = r.range_rel_std * r.range_rel_std <= config_.range_observable_variance_ratio * prior * prior;
    r.size_m = s.filter.size_m();
    r.bearing_updates = s.bearing_updates;
    r.expansion_updates = s.expansion_updates;
    r.age_s = t_s - s.birth_t_s;
    r.prior_speed_std_mps = prior_of(s.object_class).speed_std_mps;
    r.measured = s.measured;
    r.box_nis = s.box_nis;
    out->push_back(r);
  }
}

}  // namespace loom
