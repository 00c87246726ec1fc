// Each moving obstacle's state in the world frame, with its covariance:
// seed 001, section III.2 ("To estimate the collision between UAV and
// obstacle, we have to find the position and velocity of the moving
// obstacle. For this estimation, extended kalman filtering technique is
// used"), and section I ("By knowing the state of a moving object, collision
// is estimated"). One RangeBank (algo/tracking/range_bank.hpp: five
// BearingEkfs, algo/tracking/bearing_ekf.hpp, over the class's size prior)
// per confirmed track of algo/tracking/multi_target_tracker.hpp.
//
// Frames (docs/obstacle-state.md has the equations mapped to this code):
//   camera C: x right, y down, z forward (the image's axes; the EKF's);
//   body   B: x forward, y right, z down (FRD), the vehicle's;
//   world  N: local NED (x north, y east, z down), metres, as hal/autopilot.hpp.
//   N_from_B = Rz(yaw) Ry(pitch) Rx(roll) (aerospace ZYX, PX4's convention);
//   B_from_C: a forward-looking camera tilted down by camera_tilt_down_rad,
//     columns x_C = (0, 1, 0), y_C = (-sin t, 0, cos t), z_C = (cos t, 0, sin t);
//   N_from_C = N_from_B B_from_C.
// The camera is taken at the vehicle's position (its lever arm, a few cm, is
// far below the range error). The vehicle's state is the autopilot's, with
// its errors (docs/sensor-errors.md): the config says how large they are.
//
// Per step (one camera frame, time t):
//   1. every state is re-expressed in the current camera axes
//      (rotate_axes with C_now_from_C_prev = N_from_C(t)^T N_from_C(t_prev)):
//      the EKF's model is non-rotating, the vehicle is not;
//   2. predicted to t with the own velocity w_C = N_from_C^T v_N (control),
//      v_N the reported velocity through the vehicle's velocity-loop
//      low-pass (own_velocity_time_constant_s), its error's wander as extra
//      acceleration noise;
//   3. updated with the track's detection box (bearing_from_upright_box
//      through the camera intrinsics and the attitude) when the tracker
//      updated it this frame; a coasting track is only predicted;
//   4. at a state's start (or restart) only, updated with the tracker's time
//      to contact (cue b, below);
//   5. states whose track has not been reported for track_timeout_s are dropped.
//
// The three range cues, and how they are fused:
//   (a) bearings against the vehicle's own motion: each EKF of the bank; the
//       own velocity is its control input, so a bearing that moves less or
//       more than the own motion predicts at a given range is evidence on Z,
//       and the bank's weights follow it. It needs the vehicle to accelerate
//       (weave, change speed) or the obstacle to be slow (the class's speed
//       prior); a constant-velocity vehicle and a constant-velocity
//       obstacle give the same boxes at every range.
//   (c) an object-size prior per class (ObstacleClassPrior): log-normal, its
//       median sqrt(width height) and the std of its ln; the bank's five
//       hypotheses span it, and s = S / Z ties each one's Z to its S. With
//       no parallax the range stays what this prior makes it, and says so
//       (ObstacleStateReport::range_observable false, range_rel_std the
//       prior's).
//   (b) expansion rate x closing speed: the tracker's time to contact
//       (1 / expansion rate of its box filter) as a scalar pseudo-measurement
//       tau = Z / (w_Z - V_Z) (RangeBank::update_time_to_contact), i.e.
//       "range = closing speed x TTC" with the closing speed the state's own.
//       Its variance follows from the expansion rate's: sigma_tau =
//       expansion_rate_std_per_s * tau^2. The tracker's expansion rate is
//       made from the same boxes the EKF takes (s = S / Z carries d ln s /
//       dt), so after a state's start it would count them twice: it is
//       applied once, at the start, where it carries the tracker's tentative
//       frames the EKF has not seen; only when tau is below
//       expansion_cue_max_ttc_s and the state closes by
//       expansion_cue_min_closing_mps with that closing speed known to
//       expansion_cue_max_closing_rel_std of itself (a slow class: generic,
//       0.5 m/s, against an own speed of 1.7 m/s or more). Why tau = Z /
//       (w_Z - V_Z) and not Z = w_Z tau of an assumed-static obstacle: the
//       latter pulls an obstacle flying at the vehicle (V_Z < 0) to a
//       fraction w_Z / (w_Z - V_Z) of its range; here "slow" is the class's
//       speed prior.
//
// Guards: a step with a non-finite or non-increasing time or non-finite
// vehicle telemetry is refused (false, counted, no state changes); a track
// with a non-finite or empty box is rejected (counted, its state only
// predicted); a box cut by the image border or outside the filter's gate
// is not used (counted; after restart_after_gated_boxes gated boxes in a
// row the state restarts from the box); a new track that finds the table
// full is refused (counted per step). Pure, deterministic (the order of the states is the order of the
// tracks' ids), no heap.
#pragma once
#include <cstdint>

#include <Eigen/Core>

#include "algo/common/capacities.hpp"
#include "algo/tracking/bearing_ekf.hpp"
#include "algo/tracking/range_bank.hpp"
#include "algo/tracking/multi_target_tracker.hpp"
#include "algo/common/rotation.hpp"  // ned_from_body, body_from_forward_camera
#include "core/fixed_vector.hpp"
#include "core/span.hpp"
#include "core/camera_model.hpp"
#include "core/vehicle_state.hpp"

namespace loom {

enum class ObstacleClass : std::uint8_t { kGeneric, kPerson, kDrone };
const char* to_string(ObstacleClass object_class);

// Frontal extents of a class (m: the median size is sqrt(width height)),
// the standard deviation of ln(size) (the class's log-normal size prior,
// the range bank's: algo/tracking/range_bank.hpp), the standard deviation
// of its speed over ground (m/s per axis, mean zero) and the PSD of its
// acceleration (m^2/s^3 per axis: sqrt(q t) m/s of speed change in t
// seconds). The EKF's size is sqrt(width height), the quantity its
// angular-size measurement sees.
struct ObstacleClassPrior {
  double width_m = 1.0;
  double height_m = 1.0;
  double size_log_std = 0.5;
  double speed_std_mps = 2.0;
  double accel_psd_m2_per_s3 = 0.5;
  double size_m() const;
};

struct ObstacleStateEstimatorConfig {
  // The per-track EKFs of the range bank; prior_size_m, prior_size_std_m,
  // prior_obstacle_speed_std_mps and obstacle_accel_psd_m2_per_s3 are
  // replaced by the track's class prior.
  BearingEkfConfig filter{};
  // The camera the tracker's boxes come from (core/camera_model.hpp); an
  // image size of 0 is unknown: no box is taken as cut by the border.
  PinholeIntrinsics camera{};
  // A box within this of the image's border is cut by it (px): its size and
  // centre are not the object's (an object entering the view "grows" at
  // the border), so it updates nothing and starts no state (counted); its
  // state is only predicted, as for a coasting track. 1 px: the tracker's
  // box noise is below it.
  double border_margin_px = 1.0;
  // Box updates whose squared Mahalanobis distance (3 dof) exceeds this are
  // not applied (counted): 16.27 is the 0.999 quantile, so a consistent
  // filter loses one box in a thousand; a box the filter cannot explain is a
  // cut, occluded or merged box, or a filter that has gone wrong.
  double bearing_gate_chi2 = 16.27;
  // After this many consecutive gated boxes the state restarts from the
  // current box (counted): the filter, not the boxes, is wrong. 5 frames,
  // 0.17 s at 30 Hz: longer than a pole's occlusion lasts at drone speeds.
  int restart_after_gated_boxes = 5;
  // Camera mount: forward-looking, its optical axis tilted down from the
  // body's x axis by this angle (rad).
  double camera_tilt_down_rad = 0.0;
  // The measurement: the tracker's detection box of the frame
  // (TrackReport::detected_*) rather than its filtered box, whose errors
  // are correlated from frame to frame by the box filter and would be
  // counted as independent evidence a second time; and its size along the
  // object's upright axes (algo/tracking/box_measurement.hpp) rather than
  // the image's, which the camera's roll inflates.
  bool use_detection_box = true;
  bool upright_box_size = true;
  // How long the boxes' errors stay with them (s): the range bank counts one
  // box's evidence in this time (RangeBankConfig::evidence_correlation_s).
  // 1 s: the rendered truth boxes' (docs/obstacle-state.md, "The box
  // noise"); a detector's boxes, cluster extents that keep their split of
  // object and background from frame to frame, are no less correlated.
  // 0: white box errors (each frame independent).
  double box_error_correlation_s = 1.0;
  // The vehicle's state as the autopilot reports it (docs/sensor-errors.md,
  // "Values"). Its velocity (the EKF's control): a Gauss-Markov error of
  // these stationary standard deviations (m/s per axis: the GPS velocity
  // noise EKF3 is tuned for, horizontal and vertical) and correlation time
  // (s). The filter's obstacle velocity takes the error (p' = V - w holds for
  // V + dw and w + dw), and follows its wander as extra acceleration noise of
  // PSD 2 sigma^2 / tau per axis (a first-order Gauss-Markov process's
  // derivative); the reported velocity over ground carries sigma^2 more.
  // Why the velocity and not the baseline between two reported positions:
  // the position's white error (0.01 m a sample) and random walk (0.012 m a
  // frame) are as large as the camera's own motion over a frame (0.017 m at
  // 0.5 m/s) and jump from frame to frame; an EKF moved by such a jittered
  // baseline reads the missing parallax as range and lands 25-35 % far (a
  // measured bias, docs/obstacle-state.md, "Own motion"), while the
  // velocity's error is smooth and only shifts V. Its attitude's error held
  // over a run (rad, 1 sigma: PX4's tilt alignment bound 3 / sqrt(2) deg per
  // axis, a heading error of 5 deg) turns the whole scene seen by the camera
  // about the vehicle, which no box can show: it is added to the reported
  // NED covariances (report).
  // The reported velocity's error jumps from frame to frame (a first-order
  // Gauss-Markov error changes by sigma sqrt(2 dt / tau), 0.054 m/s a 30 Hz
  // frame) while the vehicle's own velocity does not: it follows its
  // setpoints through PX4's velocity loop, gain MPC_XY_VEL_P_ACC = 1.8 /s, a
  // 0.56 s time constant. The control is the reported velocity through a
  // first-order low-pass of that time constant (0: none). Unfiltered, the
  // jumps are parallax the images never show, which the range bank reads as
  // range (far: 15-30 % in ln on the rendered set).
  double own_velocity_time_constant_s = 0.56;
  double vehicle_velocity_noise_horizontal_mps = 0.3;
  double vehicle_velocity_noise_vertical_mps = 0.5;
  double vehicle_velocity_noise_time_constant_s = 2.0;
  double attitude_tilt_std_rad = 0.037;
  double attitude_yaw_std_rad = 0.0873;
  // The box centre's error that stays with a track (rad, 1 sigma): the box
  // of a solid is not centred on the solid's centre's image (perspective,
  // the near face larger than the far one). Like the attitude's it is not
  // averaged down by more boxes, and is added across the line of sight in
  // the report. 0.0005 rad: the rendered truth boxes' (docs/obstacle-state.md,
  // "The box noise": 0.00054 rad, the tracks' means' spread); small next to
  // the attitude's, it matters only with an exact attitude.
  double box_bearing_bias_std_rad = 0.0005;
  // Class priors (cue c). A standing adult: 0.5 m shoulders, 1.7 m tall,
  // sqrt(0.85) = 0.92 m, adults span about +-15 % (ln: 0.15); walking pace
  // 1.4 m/s, so 1.5 m/s per axis; a walker changes pace slowly, 0.3
  // m^2/s^3 (0.5 m/s in a second). A small multirotor, seen from the side
  // (span by height, 0.55 x 0.27 m): sqrt(w h) of 0.38 m median, ln std
  // 0.33 (0.20-0.74 m at two sigma; sub-250 g models to photography drones,
  // whose frontal sqrt(w h) is 0.15-0.7 m), as measured on the rendered
  // intruder set's objects (seeds 1-5; the leave-one-seed-out folds, 0.375-
  // 0.393 m and 0.324-0.342, in docs/obstacle-state.md, "The size prior");
  // 4 m/s per axis (speeds to 12 m/s at 3 sigma: small multirotors cruise
  // at 5-15 m/s) and 0.5 m^2/s^3 (a gently manoeuvring drone). Anything else: 1 m, ln std 0.5, and
  // slow, 0.5 m/s per axis and 0.02 m^2/s^3 (0.14 m/s in a second): an
  // obstacle of no known class is most often a structure (pole, tree,
  // wall) or a drifting one, which is the "obstacle slow" of cue (b).
  ObstacleClassPrior person_prior{0.5, 1.7, 0.15, 1.5, 0.3};
  ObstacleClassPrior drone_prior{0.55, 0.268, 0.33, 4.0, 0.5};
  ObstacleClassPrior generic_prior{1.0, 1.0, 0.5, 0.5, 0.02};
  // The class of a track the caller gives none for (the moving-object
  // detector of seed 001 finds flying vehicles: a drone).
  ObstacleClass default_class = ObstacleClass::kDrone;
  // A state whose track has not been reported for this long is dropped
  // (s). 0.5 s: the tracker itself deletes a track after 0.18 s of coasting
  // (MultiTargetTrackerConfig::max_coast_s), so a state lives on only while
  // a track of the same id could come back; ids are never reused.
  double track_timeout_s = 0.5;
  // Cue b (expansion x closing speed), applied once, when a state starts
  // (or restarts): the tracker's time to contact then carries the
  // tentative frames the EKF has not seen; afterwards it is made of the
  // boxes the EKF takes itself (d ln s / dt is in them), and would count
  // them twice. The std of the tracker's expansion rate (1/s): 0.25, as
  // measured with exact boxes on the rendered set (docs/obstacle-state.md,
  // "The box noise": the box filter's own lag and noise); a detector's
  // boxes can only add to it.
  bool expansion_cue_enabled = true;
  double expansion_rate_std_per_s = 0.25;
  // Only for tau below this (s): at 20 s the rate is 0.05 /s, a sixth of its std.
  double expansion_cue_max_ttc_s = 20.0;
  // Only when the state closes along the optical axis by this much (m/s),
  // and when the closing speed's own standard deviation is below this
  // fraction of it: dtau/dV_Z = Z / c^2, so with c uncertain to more than
  // a third tau = Z / c is too curved over the uncertainty for a linearised
  // update (one cue would move V_Z by metres per second on a guess).
  double expansion_cue_min_closing_mps = 0.5;
  double expansion_cue_max_closing_rel_std = 0.3;
  // Cue updates whose squared Mahalanobis distance (1 dof) exceeds this are
  // rejected (counted): 6.63 is the 0.99 quantile.
  double expansion_cue_gate_chi2 = 6.63;
  // The range is observable (ObstacleStateReport::range_observable) when the
  // variance of ln(range) is at most this fraction of what the class's size
  // prior alone leaves it (its ln std: with the angular size measured,
  // ln Z = ln S - ln s): the vehicle's own motion (and the speed prior) have
  // then told at least three times as much about the range as the size
  // prior (1 / 4: the relative range std halved). Without parallax (a
  // straight flight at a head-on intruder, a hovering camera) the range is
  // the prior's, and stays unobservable.
  double range_observable_variance_ratio = 0.25;
};

// One obstacle's state, as reported each step.
struct ObstacleStateReport {
  std::uint32_t track_id = 0;  // the tracker's id
  ObstacleClass object_class = ObstacleClass::kDrone;
  Eigen::Vector3d relative_position_ned_m = Eigen::Vector3d::Zero();  // obstacle minus vehicle
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();           // absolute (vehicle position + relative)
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();         // over ground
  // Covariances in NED: the filter's, plus the attitude's and the box
  // centre's held errors across the line of sight (and across the relative
  // velocity), plus (velocity) the reported own velocity's error.
  Eigen::Matrix3d position_covariance_ned_m2 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d velocity_covariance_ned_m2ps2 = Eigen::Matrix3d::Zero();
  double range_m = 0.0;
  double range_std_m = 0.0;        // sqrt(u^T P_pos u), u the line of sight
  // The range's relative standard deviation (the std of ln range over the
  // range bank's hypotheses), and whether the range is observable: the
  // measurements, not the class's size prior, set it
  // (ObstacleStateEstimatorConfig::range_observable_variance_ratio). When
  // not, range_m is the size prior's guess and range_std_m its spread.
  double range_rel_std = 0.0;
  bool range_observable = false;
  double time_to_contact_s = -1.0;  // range / closing speed along the line of sight when closing, else -1
  double size_m = 0.0;             // the EKF's size, sqrt(width height)
  int bearing_updates = 0;         // box updates since the state's birth
  int expansion_updates = 0;       // cue-b updates since its birth
  double age_s = 0.0;              // since its birth
  double prior_speed_std_mps = 0.0;  // its class's speed prior (ObstacleClassPrior::speed_std_mps)
  bool measured = false;           // updated with a box this step
  // The box update's normalised innovation squared y^T S^-1 y this step (3 dof:
  // bearing u, v and angular size s; chi-square with 3 dof for a consistent
  // filter), -1 when no box update was applied this step (coasting, gated,
  // border-cut, or the state's first box).
  double box_nis = -1.0;
};

using ObstacleStateReports = FixedVector<ObstacleStateReport, static_cast<std::size_t>(cap::kMaxObstacleStates_tracks)>;

struct ObstacleStateCounters {
  std::uint32_t steps = 0;                 // accepted steps
  std::uint32_t refused_steps = 0;         // non-finite or non-increasing time, non-finite telemetry
  std::uint32_t rejected_tracks = 0;       // non-finite or empty boxes, unknown class
  std::uint32_t border_boxes = 0;          // boxes cut by the image border: not used
  std::uint32_t gated_boxes = 0;           // boxes outside bearing_gate_chi2: not used
  std::uint32_t restarts = 0;              // states restarted after restart_after_gated_boxes
  std::uint32_t refused_births = 0;        // the table was full
  std::uint32_t births = 0;
  std::uint32_t dropped_stale = 0;         // track not reported for track_timeout_s
  std::uint32_t dropped_failed = 0;        // the filter refused a prediction or an initialisation
  std::uint32_t failed_updates = 0;        // the filter refused a box update (flown past, factorisation)
  std::uint32_t expansion_updates = 0;     // cue-b pseudo-measurements applied
  std::uint32_t expansion_gated = 0;       // cue-b pseudo-measurements outside the gate
};

class ObstacleStateEstimator {
 public:
  ObstacleStateEstimator() = default;
  explicit ObstacleStateEstimator(const ObstacleStateEstimatorConfig& config) : config_(config) {}

  // One frame at t_s: the tracker's confirmed tracks of that frame (any
  // order), the class of each (`classes` empty: default_class for all; else
  // one per track), and the vehicle's state at t_s. Writes every state to
  // `out` in id order. False (nothing changes, `out` cleared, counted) for a
  // non-finite or non-increasing t_s, non-finite telemetry, or a class span
  // of the wrong size.
  bool step(double t_s, const VehicleState& vehicle, Span<const TrackReport> tracks,
            Span<const ObstacleClass> classes, ObstacleStateReports* out);
  void reset();

  const ObstacleStateEstimatorConfig& config() const { return config_; }
  const ObstacleStateCounters& counters() const { return counters_; }
  std::size_t state_count() const { return states_.size(); }

 private:
  struct State {
    RangeBank filter;
    std::uint32_t id = 0;
    ObstacleClass object_class = ObstacleClass::kDrone;
    Eigen::Matrix3d ned_from_camera = Eigen::Matrix3d::Identity();  // the axes the filter is in
    double birth_t_s = 0.0, last_t_s = 0.0, last_seen_t_s = 0.0;
    int bearing_updates = 0, expansion_updates = 0;
    int gated_in_a_row = 0;
    double box_nis = -1.0;  // this step's box update (ObstacleStateReport::box_nis)
    bool measured = false;
    bool alive = true;
  };

  const ObstacleClassPrior& prior_of(ObstacleClass object_class) const;
  RangeBankConfig bank_config(ObstacleClass object_class) const;
  int find(std::uint32_t id) const;
  BearingMeasurement measurement_of(const TrackReport& track, const Eigen::Matrix3d& ned_from_camera) const;
  bool start(State* state, const BearingMeasurement& z, const TrackReport& track,
             const Eigen::Vector3d& own_velocity_camera_mps);
  void measure(const TrackReport& track, ObstacleClass object_class, double t_s, const Eigen::Matrix3d& ned_from_camera,
               const Eigen::Vector3d& own_velocity_camera_mps);
  void apply_expansion_cue(const TrackReport& track, State* state);
  void report(const VehicleState& vehicle, double t_s, ObstacleStateReports* out) const;

  ObstacleStateEstimatorConfig config_{};
  ObstacleStateCounters counters_{};
  FixedVector<State, static_cast<std::size_t>(cap::kMaxObstacleStates_tracks)> states_;
  double last_t_s_ = 0.0;
  bool have_time_ = false;
  Eigen::Vector3d own_velocity_ned_mps_ = Eigen::Vector3d::Zero();  // the low-passed reported velocity
};

}  // namespace loom
