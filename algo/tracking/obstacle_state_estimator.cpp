// Seed 001, sections I and III.2: the obstacle states in the world frame
// (see the header for the frames, the steps and the fusion of the cues).
#include "algo/tracking/obstacle_state_estimator.hpp"

#include <cmath>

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

bool known_class(ObstacleClass c) {
  return c == ObstacleClass::kGeneric || c == ObstacleClass::kPerson || c == ObstacleClass::kDrone;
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
  counters_ = ObstacleStateCounters{};
  last_t_s_ = 0.0;
  have_time_ = false;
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
  const Eigen::Vector3d own_velocity_camera_mps = ned_from_camera.transpose() * velocity_of(vehicle);

  // 1-2: every state into the current camera axes, then to t_s.
  for (std::size_t i = 0; i < states_.size(); ++i) {
    State& s = states_[i];
    s.measured = false;
    s.box_nis = -1.0;
    const Eigen::Matrix3d now_from_then = ned_from_camera.transpose() * s.ned_from_camera;
    if (!s.filter.rotate_axes(now_from_then) || !s.filter.predict(t_s - s.last_t_s, own_velocity_camera_mps)) {
      s.alive = false;
      ++counters_.dropped_failed;
      continue;
    }
    s.ned_from_camera = ned_from_camera;
    s.last_t_s = t_s;
  }
  // 3-4: the tracks' boxes and time to contact.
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

void ObstacleStateEstimator::measure(const TrackReport& track, ObstacleClass object_class, double t_s,
                                     const Eigen::Matrix3d& ned_from_camera,
                                     const Eigen::Vector3d& own_velocity_camera_mps) {
  const PinholeIntrinsics& cam = config_.camera;
  const BearingMeasurement z =
      bearing_from_box(track.cx_px, track.cy_px, track.w_px, track.h_px, cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px);
  int i = find(track.id);
  if (i >= 0 && !states_[static_cast<std::size_t>(i)].alive) return;  // failed this step; dropped below
  const bool cut = track.updated && cut_by_border(track, cam, config_.border_margin_px);
  if (cut) ++counters_.border_boxes;
  if (i >= 0 && cut) {
    states_[static_cast<std::size_t>(i)].last_seen_t_s = t_s;
    return;  // predicted only
  }
  if (i < 0) {
    if (!track.updated || cut) return;  // a state starts from a measured, whole box
    if (states_.size() == states_.capacity()) {
      ++counters_.refused_births;
      return;
    }
    State s;
    BearingEkfConfig filter = config_.filter;
    const ObstacleClassPrior& prior = prior_of(object_class);
    filter.prior_size_m = prior.size_m();
    filter.prior_size_std_m = prior.size_rel_std * prior.size_m();
    filter.prior_obstacle_speed_std_mps = prior.speed_std_mps;
    filter.obstacle_accel_psd_m2_per_s3 = prior.accel_psd_m2_per_s3;
    s.filter = BearingEkf(filter);
    if (!s.filter.initialise(z) || !s.filter.predict(0.0, own_velocity_camera_mps)) {
      ++counters_.dropped_failed;
      return;
    }
    s.id = track.id;
    s.object_class = object_class;
    s.ned_from_camera = ned_from_camera;
    s.birth_t_s = s.last_t_s = s.last_seen_t_s = t_s;
    // The first cue is due at once: it carries the tracker's tentative frames.
    s.last_cue_t_s = t_s - config_.expansion_cue_period_s;
    s.measured = true;
    s.bearing_updates = 1;
    ++counters_.births;
    apply_expansion_cue(track, t_s, &s);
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
    BearingEkf restarted(s.filter.config());
    if (!restarted.initialise(z) || !restarted.predict(0.0, own_velocity_camera_mps)) return;
    s.filter = restarted;
    s.ned_from_camera = ned_from_camera;
    s.gated_in_a_row = 0;
    s.last_cue_t_s = t_s - config_.expansion_cue_period_s;
    s.measured = true;
    ++s.bearing_updates;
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
  apply_expansion_cue(track, t_s, &s);
}

void ObstacleStateEstimator::apply_expansion_cue(const TrackReport& track, double t_s, State* s) {
  if (!config_.expansion_cue_enabled || !track.updated) return;
  const double tau_s = track.time_to_contact_s;
  if (!(tau_s > 0.0) || !(tau_s <= config_.expansion_cue_max_ttc_s)) return;
  if (t_s - s->last_cue_t_s < config_.expansion_cue_period_s) return;
  // The closing speed must be known to a fraction of itself (see the config).
  const double closing_mps = s->filter.relative_velocity_mps()(2) * -1.0;
  const double closing_std_mps = std::sqrt(std::fmax(0.0, s->filter.covariance()(5, 5)));
  if (!(closing_mps > 0.0) || closing_std_mps > config_.expansion_cue_max_closing_rel_std * closing_mps) return;
  // tau = 1 / rate: sigma_tau = sigma_rate / rate^2 = sigma_rate tau^2.
  const double tau_std_s = config_.expansion_rate_std_per_s * tau_s * tau_s;
  const double d2 =
      s->filter.time_to_contact_mahalanobis_squared(tau_s, tau_std_s, config_.expansion_cue_min_closing_mps);
  if (d2 < 0.0) return;  // not closing: the cue does not apply
  s->last_cue_t_s = t_s;
  if (d2 > config_.expansion_cue_gate_chi2) {
    ++counters_.expansion_gated;
    return;
  }
  if (s->filter.update_time_to_contact(tau_s, tau_std_s, config_.expansion_cue_min_closing_mps)) {
    ++s->expansion_updates;
    ++counters_.expansion_updates;
  }
}

void ObstacleStateEstimator::report(const VehicleState& vehicle, double t_s, ObstacleStateReports* out) const {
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
    r.position_covariance_ned_m2 = R * P.block<3, 3>(0, 0) * R.transpose();
    r.velocity_covariance_ned_m2ps2 = R * P.block<3, 3>(3, 3) * R.transpose();
    r.range_m = p_c.norm();
    if (r.range_m > 0.0) {
      const Eigen::Vector3d u = p_c / r.range_m;
      r.range_std_m = std::sqrt(std::fmax(0.0, u.dot(P.block<3, 3>(0, 0) * u)));
      const double closing_mps = -u.dot(s.filter.relative_velocity_mps());
      r.time_to_contact_s = closing_mps > 0.0 ? r.range_m / closing_mps : -1.0;
    }
    r.size_m = s.filter.size_m();
    r.bearing_updates = s.bearing_updates;
    r.expansion_updates = s.expansion_updates;
    r.age_s = t_s - s.birth_t_s;
    r.measured = s.measured;
    r.box_nis = s.box_nis;
    out->push_back(r);
  }
}

}  // namespace loom
