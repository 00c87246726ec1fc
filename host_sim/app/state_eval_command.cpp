// See state_eval_command.hpp.
#include "host_sim/app/state_eval_command.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "algo/tracking/box_measurement.hpp"
#include "algo/tracking/multi_target_tracker.hpp"
#include "algo/tracking/obstacle_state_estimator.hpp"
#include "host_sim/render/intruder_scene.hpp"
#include "host_sim/replay/output_files.hpp"
#include "host_sim/scoring/quantile.hpp"
#include "host_sim/scoring/state_score.hpp"
#include "host_sim/telemetry/frame_telemetry.hpp"
#include "host_sim/telemetry/trajectory_state.hpp"

namespace loom::host {
namespace {

// The track box must overlap its truth box this much to be scored against it.
constexpr double kMatchMinIou = 0.3;

// The noise of this evaluation's measurement, measured by state-eval itself
// on seeds 1-5 (its "box noise" table; docs/obstacle-state.md, "The box
// noise", with the leave-one-seed-out folds, each within 15 % of these):
// the white part of the bearing through the reported attitude (the
// attitude's jitter at the frames' times; the truth boxes' own is 3e-5 rad,
// which is what --exact-telemetry leaves), the white part of ln s (a
// fraction of s), the slow wander of ln s (the apparent size as the object
// turns and the box's corners move, per sqrt(s)), and the tracker's
// expansion rate's error (1/s). The firmware's defaults are for the motion
// detector's boxes, not measured here.
constexpr double kBearingNoise_rad = 0.00105;
constexpr double kBearingNoiseExact_rad = 0.00003;
constexpr double kAngularSizeRelNoise = 0.0022;
constexpr double kSizeLogWander_per_sqrt_s = 0.051;
constexpr double kExpansionRateStd_per_s = 0.25;

Eigen::Vector3d ned(const WorldVec& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

BoundingBox to_box(const PixelBox& b) {
  return BoundingBox{static_cast<float>(b.x_px), static_cast<float>(b.y_px), static_cast<float>(b.x_px + b.w_px),
                     static_cast<float>(b.y_px + b.h_px)};
}

bool parse_class(const std::string& name, loom::ObstacleClass* out) {
  for (loom::ObstacleClass c : {loom::ObstacleClass::kDrone, loom::ObstacleClass::kPerson, loom::ObstacleClass::kGeneric}) {
    if (name == to_string(c)) {
      *out = c;
      return true;
    }
  }
  return false;
}

// e^T P^-1 e; NaN when P is not positive definite.
double normalised_squared(const Eigen::Vector3d& e, const Eigen::Matrix3d& P) {
  const Eigen::LLT<Eigen::Matrix3d> llt(P);
  if (llt.info() != Eigen::Success) return NAN;
  return e.dot(llt.solve(e));
}

// The truth of the box measurement (bearing_from_box's z = [u, v, s]) for an
// object centre at q (camera axes: x right, y down, z forward) of size S.
Eigen::Vector3d true_measurement(const Eigen::Vector3d& q, double size_m) {
  return Eigen::Vector3d(q.x() / q.z(), q.y() / q.z(), size_m / q.z());
}

Eigen::Vector3d in_camera(const CameraPose& pose, const Eigen::Vector3d& relative_ned_m) {
  const CameraAxes a = camera_axes(pose);
  return Eigen::Vector3d(relative_ned_m.dot(ned(a.right)), relative_ned_m.dot(ned(a.down)),
                         relative_ned_m.dot(ned(a.forward)));
}

}  // namespace

int run_state_eval_command(const CliArgs& args, const char* default_data_dir) {
  // README.md's command list; the priors: docs/obstacle-state.md.
  static constexpr OptionSpec kOptions[] = {
      text_option("--out", "the output folder"),
      int_option("--seeds", 1, 100, "seeds", "seeds to render"),
      int_option("--seed", 0, 2147483647.0, "", "first seed"),
      int_option("--sequences", 1, 100, "sequences", "sequences per seed"),
      int_option("--frames", 1, 100000, "frames", "frames per sequence"),
      int_option("--width", 32, 1280, "px", "image width (the intruder scene's 32 px at least)"),
      int_option("--height", 32, 960, "px", "image height (the intruder scene's 32 px at least)"),
      text_option("--class", "drone, person or generic"),
      text_option("--data", "the data folder"),
      flag_option("--no-expansion-cue", "no expansion cue"),
      flag_option("--exact-telemetry", "the vehicle's true state (no sensor errors, no latency)"),
      flag_option("--filtered-box", "the estimator takes the tracker's filtered box, not its detection box"),
      flag_option("--axis-aligned-box", "the box's size along the image's axes, not the object's upright ones"),
      real_option("--own-velocity-time-constant-s", 0, 10, "s", "the own velocity's low-pass (0: none)"),
      real_option("--speed-std-mps", 0.001, 100, "m/s", "speed prior sigma"),
      real_option("--accel-psd", 0.001, 1000, "m^2/s^3", "acceleration noise density"),
      real_option("--size-m", 0.01, 100, "m", "size prior (median)"),
      real_option("--size-log-std", 0.01, 3, "", "size prior (std of ln size)"),
      real_option("--camera-speed-mps", 0, 50, "m/s", "largest camera forward speed"),
      real_option("--size-noise", 0, 10, "", "angular size noise (a fraction of the size)"),
      real_option("--bearing-noise", 0, 10, "rad", "bearing noise"),
  };
  const std::string unknown = args.check({kOptions});
  const std::string out = args.get("--out", "");
  const int seeds = args.get_int("--seeds", 5);
  const int first_seed = args.get_int("--seed", 1);
  const int sequences = args.get_int("--sequences", 12);
  IntruderSetSpec spec;
  spec.textures_dir = textures_dir_of(args, default_data_dir);
  spec.width_px = args.get_int("--width", spec.width_px);
  spec.height_px = args.get_int("--height", spec.width_px * 3 / 4);
  spec.frames = args.get_int("--frames", spec.frames);
  spec.max_forward_speed_mps = args.get_double("--camera-speed-mps", spec.max_forward_speed_mps);
  const SensorErrorModel sensor_errors = args.has("--exact-telemetry") ? exact_telemetry() : SensorErrorModel{};
  ObstacleStateEstimatorConfig config;
  const std::string class_name = args.get("--class", "drone");
  std::string error;
  if (!unknown.empty()) error = unknown;
  else if (out.empty()) error = "--out OUT is required";
  else if (!parse_class(class_name, &config.default_class)) error = "--class drone|person|generic";
  else validate(spec, &error);
  if (!error.empty()) return command_error("state-eval", error, 2);
  config.expansion_cue_enabled = !args.has("--no-expansion-cue");
  config.filter.bearing_noise = sensor_errors.enabled ? kBearingNoise_rad : kBearingNoiseExact_rad;
  config.filter.angular_size_noise = 0.0;
  config.filter.angular_size_rel_noise = kAngularSizeRelNoise;
  config.filter.size_log_random_walk_per_sqrt_s = kSizeLogWander_per_sqrt_s;
  config.expansion_rate_std_per_s = kExpansionRateStd_per_s;
  if (!sensor_errors.enabled) {
    // The estimator is told the telemetry is exact.
    config.vehicle_velocity_noise_horizontal_mps = config.vehicle_velocity_noise_vertical_mps = 0.0;
    config.attitude_tilt_std_rad = config.attitude_yaw_std_rad = 0.0;
    config.own_velocity_time_constant_s = 0.0;
  }
  config.use_detection_box = !args.has("--filtered-box");
  config.upright_box_size = !args.has("--axis-aligned-box");
  config.own_velocity_time_constant_s =
      args.get_double("--own-velocity-time-constant-s", config.own_velocity_time_constant_s);
  config.filter.angular_size_rel_noise = args.get_double("--size-noise", config.filter.angular_size_rel_noise);
  config.filter.bearing_noise = args.get_double("--bearing-noise", config.filter.bearing_noise);
  // The chosen class's priors, for sensitivity runs (docs/obstacle-state.md).
  ObstacleClassPrior& prior = config.default_class == loom::ObstacleClass::kPerson  ? config.person_prior
                              : config.default_class == loom::ObstacleClass::kDrone ? config.drone_prior
                                                                              : config.generic_prior;
  prior.speed_std_mps = args.get_double("--speed-std-mps", prior.speed_std_mps);
  prior.accel_psd_m2_per_s3 = args.get_double("--accel-psd", prior.accel_psd_m2_per_s3);
  const double size_m = args.get_double("--size-m", prior.size_m());
  prior.width_m = prior.height_m = size_m;
  prior.size_log_std = args.get_double("--size-log-std", prior.size_log_std);
  if (!claim_output_folder(out, &error)) return command_error("state-eval", error, 1);

  std::vector<StateSample> samples;
  std::vector<int> seed_list;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(spec.width_px) * static_cast<std::size_t>(spec.height_px));
  const MutableGreyImage image{pixels.data(), spec.width_px, spec.height_px, spec.width_px};
  ObstacleStateCounters totals;
  int states_unmatched = 0, objects = 0, frames_without_state = 0;
  double focal_px = 0.0;
  std::vector<double> object_sizes;  // sqrt(width height), the truth of the size prior's quantity
  std::vector<int> object_seeds;     // each one's seed
  for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
    seed_list.push_back(seed);
    spec.seed = static_cast<std::uint32_t>(seed);
    for (int index = 0; index < sequences; ++index) {
      IntruderSequence sequence;
      IntruderScene scene;
      if (!make_intruder_sequence(spec, index, &sequence, &error) || !scene.init(sequence, &error)) {
        std::fprintf(stderr, "loom_sim state-eval: seed %d sequence %d: %s\n", seed, index, error.c_str());
        return 1;
      }
      objects += sequence.object_count;
      for (int k = 0; k < sequence.object_count; ++k) {
        const WorldVec& size = sequence.clip.world.objects[sequence.objects[k].object].size_m;
        object_sizes.push_back(std::sqrt(size.y * size.z));
        object_seeds.push_back(seed);
      }
      // The vehicle's state as the firmware would find it at each capture
      // time: through the sensor-error model, its latency and its dropouts
      // (docs/sensor-errors.md), each sequence its own draw of the errors.
      std::vector<double> capture_s;
      for (int f = 0; f < scene.frame_count(); ++f) capture_s.push_back(sequence.clip.time_s(f));
      const std::vector<FrameTelemetry> telemetry =
          frame_telemetry(sequence.clip.camera, capture_s, sensor_errors,
                          mix_seed(mix_seed(spec.seed, static_cast<std::uint64_t>(index)), kTelemetrySeedRole));
      config.camera = scene.camera();
      focal_px = scene.camera().fx_px;
      MultiTargetTracker tracker;
      ObstacleStateEstimator estimator(config);
      TrackReports tracks;
      ObstacleStateReports states;
      std::vector<std::vector<double>> previous_depth(kMaxIntruders + 1);  // per truth id: the frame before's Z
      for (int f = 0; f < scene.frame_count(); ++f) {
        IntruderFrameTruth truth;
        if (!scene.render(f, image, &truth)) {
          std::fprintf(stderr, "loom_sim state-eval: seed %d sequence %d frame %d: render failed\n", seed, index, f);
          return 1;
        }
        BoundingBox boxes[kMaxIntruders];
        for (int k = 0; k < truth.count; ++k) boxes[k] = to_box(truth.boxes[k].box);
        if (!tracker.step(truth.t_s, Span<const BoundingBox>(boxes, static_cast<std::size_t>(truth.count)), &tracks))
          continue;
        if (!fw::usable(telemetry[static_cast<std::size_t>(f)].status)) {
          ++frames_without_state;  // the firmware would have no state for this frame either
          continue;
        }
        const VehicleState& vehicle = telemetry[static_cast<std::size_t>(f)].state;
        if (!estimator.step(truth.t_s, vehicle, Span<const TrackReport>(tracks.data(), tracks.size()), {}, &states))
          continue;
        const CameraPose pose = sequence.clip.camera.pose_at(truth.t_s);
        const Eigen::Vector3d eye = ned(pose.position_ned_m);
        for (const ObstacleStateReport& state : states) {
          const TrackReport* track = nullptr;
          for (const TrackReport& t : tracks)
            if (t.id == state.track_id) track = &t;
          if (track == nullptr) continue;  // the tracker has deleted it; the state lives out its timeout
          int best = -1;
          double best_iou = kMatchMinIou;
          for (int k = 0; k < truth.count; ++k) {
            const double iou = box_iou(track->box(), boxes[k]);
            if (iou >= best_iou) {
              best_iou = iou;
              best = k;
            }
          }
          if (best < 0) {
            ++states_unmatched;
            continue;
          }
          const IntruderBox& tb = truth.boxes[best];
          const IntruderObject& intruder = sequence.objects[tb.id - 1];
          const SceneObject& object = sequence.clip.world.objects[intruder.object];
          const WorldBox bounds = object_bounds(object, truth.t_s);
          const Eigen::Vector3d rel = ned((bounds.min + bounds.max) * 0.5) - eye;
          const Eigen::Vector3d v_true = ned(object.velocity_mps);
          StateSample s;
          s.seed = seed;
          s.sequence = index;
          s.frame = truth.frame;
          s.track_id = state.track_id;
          s.object_id = tb.id;
          s.motion = to_string(intruder.motion);
          s.true_range_m = rel.norm();
          s.range_m = state.range_m;
          s.range_std_m = state.range_std_m;
          s.velocity_error_mps = (state.velocity_ned_mps - v_true).norm();
          s.true_speed_mps = v_true.norm();
          s.own_speed_mps = ned(sequence.clip.camera.velocity_at(truth.t_s)).norm();
          s.age_s = state.age_s;
          s.measured = state.measured;
          s.clipped = tb.box.w_px < tb.unclipped.w_px - 0.5 || tb.box.h_px < tb.unclipped.h_px - 0.5 || tb.occluded;
          s.nees_position = normalised_squared(state.relative_position_ned_m - rel, state.position_covariance_ned_m2);
          s.nees_velocity = normalised_squared(state.velocity_ned_mps - v_true, state.velocity_covariance_ned_m2ps2);
          s.box_nis = state.box_nis;
          s.range_observable = state.range_observable;
          s.range_rel_std = state.range_rel_std;
          s.true_size_m = std::sqrt(object.size_m.y * object.size_m.z);
          s.size_m = state.size_m;
          {
            const Eigen::Vector3d e = state.relative_position_ned_m - rel;
            const Eigen::Vector3d los = rel.normalized();
            const Eigen::Matrix3d& P = state.position_covariance_ned_m2;
            s.error_along_m = e.dot(los);
            s.std_along_m = std::sqrt(std::fmax(0.0, los.dot(P * los)));
            const Eigen::Vector3d across = e - s.error_along_m * los;
            s.error_across_m = across.norm();
            const Eigen::Vector3d dir = s.error_across_m > 0.0 ? Eigen::Vector3d(across / s.error_across_m)
                                                               : Eigen::Vector3d(los.unitOrthogonal());
            s.std_across_m = std::sqrt(std::fmax(0.0, dir.dot(P * dir)));
          }
          // The box noise: the boxes against the truth's projection (the
          // centre of the object's bounds, its size sqrt(width height)).
          const Eigen::Vector3d q = in_camera(pose, rel);
          const double true_size_m = std::sqrt(object.size_m.y * object.size_m.z);
          std::vector<double>& depth = previous_depth[static_cast<std::size_t>(tb.id)];
          const bool depth_before = !depth.empty() && depth[0] == truth.frame - 1;
          if (track->updated && !s.clipped && q.z() > 0.0) {
            const Eigen::Vector3d h = true_measurement(q, true_size_m);
            const PinholeIntrinsics& cam = scene.camera();
            // What the estimator takes (the same measurement function, the
            // vehicle's reported attitude), and the tracker's filtered box.
            const Eigen::Matrix3d camera_from_ned =
                (ned_from_body(vehicle.attitude) * body_from_forward_camera(config.camera_tilt_down_rad)).transpose();
            const bool detected = config.use_detection_box && track->detected_w_px > 0.0f;
            const double bx = detected ? track->detected_cx_px : track->cx_px;
            const double by = detected ? track->detected_cy_px : track->cy_px;
            const double bw = detected ? track->detected_w_px : track->w_px;
            const double bh = detected ? track->detected_h_px : track->h_px;
            const Eigen::Vector3d zt =
                config.upright_box_size
                    ? bearing_from_upright_box(bx, by, bw, bh, cam, camera_from_ned)
                    : bearing_from_box(bx, by, bw, bh, cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px);
            const Eigen::Vector3d zd = bearing_from_box(track->cx_px, track->cy_px, track->w_px, track->h_px, cam.fx_px,
                                                        cam.fy_px, cam.cx_px, cam.cy_px);
            s.du = zt.x() - h.x();
            s.dv = zt.y() - h.y();
            const Eigen::Vector3d q_seen = camera_from_ned * rel;
            s.seen_du = zt.x() - q_seen.x() / q_seen.z();
            s.seen_dv = zt.y() - q_seen.y() / q_seen.z();
            s.dlns = std::log(zt.z() / h.z());
            s.det_du = zd.x() - h.x();
            s.det_dv = zd.y() - h.y();
            s.det_dlns = std::log(zd.z() / h.z());
            if (depth_before) {
              const double true_rate = std::log(depth[1] / q.z()) * spec.fps;  // -Z'/Z over the frame
              s.rate_error_per_s = track->expansion_rate_per_s - true_rate;
            }
          }
          depth = {double(truth.frame), q.z()};
          samples.push_back(s);
        }
      }
      const ObstacleStateCounters& c = estimator.counters();
      totals.refused_births += c.refused_births;
      totals.refused_steps += c.refused_steps;
      totals.expansion_updates += c.expansion_updates;
      totals.expansion_gated += c.expansion_gated;
      totals.border_boxes += c.border_boxes;
      totals.gated_boxes += c.gated_boxes;
      totals.restarts += c.restarts;
    }
  }

  std::string csv =
      "seed,sequence,frame,track_id,object_id,motion,true_range_m,range_m,range_std_m,velocity_error_mps,"
      "true_speed_mps,own_speed_mps,age_s,measured,clipped,nees_position,nees_velocity,box_nis,range_observable,"
      "range_rel_std,du,dv,dlns,seen_du,seen_dv,det_du,det_dv,det_dlns,rate_error_per_s,true_size_m,size_m,error_along_m,std_along_m,"
      "error_across_m,std_across_m\n";
  std::vector<double> object_speeds, own_speeds;
  for (const StateSample& s : samples) {
    append_format(&csv,
           "%d,%d,%d,%u,%d,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%.4f,%.4f,%.4f,%d,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,"
           "%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
           s.seed, s.sequence, s.frame, s.track_id, s.object_id, s.motion, s.true_range_m, s.range_m, s.range_std_m,
           s.velocity_error_mps, s.true_speed_mps, s.own_speed_mps, s.age_s, s.measured ? 1 : 0, s.clipped ? 1 : 0,
           s.nees_position, s.nees_velocity, s.box_nis, s.range_observable ? 1 : 0, s.range_rel_std, s.du, s.dv, s.dlns, s.seen_du, s.seen_dv,
           s.det_du, s.det_dv, s.det_dlns, s.rate_error_per_s, s.true_size_m, s.size_m, s.error_along_m, s.std_along_m,
           s.error_across_m, s.std_across_m);
    object_speeds.push_back(s.true_speed_mps);
    own_speeds.push_back(s.own_speed_mps);
  }
  std::string text;
  append_format(&text,
         "# loom_sim state-eval: %d seeds (from %d) x %d sequences x %d frames (%dx%d, %.0f Hz, f = %.1f px, camera "
         "forward speed <= %.1f m/s), %d objects; truth boxes\n"
         "# -> tracker -> obstacle state estimator (class %s: size %.2f m, ln std %.0f %%, speed std %.2f m/s, accel PSD "
         "%.3g m^2/s^3; expansion cue %s); vehicle state %s\n",
         seeds, first_seed, sequences, spec.frames, spec.width_px, spec.height_px, spec.fps, focal_px,
         spec.max_forward_speed_mps, objects, class_name.c_str(), prior.size_m(), 100.0 * prior.size_log_std,
         prior.speed_std_mps, prior.accel_psd_m2_per_s3, config.expansion_cue_enabled ? "on" : "off",
         sensor_errors.enabled ? "through the sensor-error model (docs/sensor-errors.md)"
                               : "exact (--exact-telemetry: the truth, no latency)");
  append_format(&text,
         "# samples %zu (state-frames matched to a truth object), unmatched %d, frames without a vehicle state %d; "
         "speed over ground: objects median %.2f m/s, camera median %.2f m/s; object size sqrt(w h) median %.2f m "
         "(%.2f - %.2f)\n"
         "# estimator: boxes cut by the border %u, gated %u, restarts %u; expansion cue updates %u, gated %u; refused "
         "births %u, refused steps %u\n",
         samples.size(), states_unmatched, frames_without_state, quantile_of(object_speeds, 0.5),
         quantile_of(own_speeds, 0.5), quantile_of(object_sizes, 0.5), quantile_of(object_sizes, 0.0),
         quantile_of(object_sizes, 1.0), totals.border_boxes, totals.gated_boxes, totals.restarts,
         totals.expansion_updates, totals.expansion_gated, totals.refused_births, totals.refused_steps);
  append_format(&text,
         "# range error |range - true| (m, and %% of the true range), velocity error |v - v_true| (m/s), binned by the "
         "true range; in2sig: share with |range error| <= 2 range_std_m\n");
  text += "\n## every state-frame\n" + range_table(samples, seed_list, 0.0, false);
  append_format(&text, "\n## states at least %.1f s old\n", kSettledAge_s);
  text += range_table(samples, seed_list, kSettledAge_s, false);
  append_format(&text, "\n## states at least %.1f s old whose range is observable (range_observable)\n", kSettledAge_s);
  text += range_table(samples, seed_list, kSettledAge_s, true);
  append_format(&text,
         "\n## consistency: states at least %.1f s old; NEES of the relative position and of the velocity (NED, 3 dof "
         "each) against the truth, NIS of the box update (3 dof); one value per track (its mean over its frames: the "
         "frames of a track are correlated, the tracks are not), K tracks; band: two-sided 95 %% of chi2(3 K) / K; "
         "last frame: each track's last settled NEES_pos; pos<q95, nis<q95: share of samples under chi2_3(0.95) = "
         "7.81 (95 %% when consistent)\n",
         kSettledAge_s);
  text += consistency_table(samples, seed_list);
  append_format(&text,
         "\n## box noise: the measurement the estimator took (the detection box, its size along the upright axes at the "
         "reported attitude) against the truth's projection h(x_true) = [X/Z, Y/Z, S/Z] (S = sqrt(width height)), "
         "in the true camera axes and in the reported ones; boxes cut by the border or hidden in part left out; "
         "track_std: the std of the tracks' means; white: the std of the frame-to-frame change / sqrt 2; wander/rs: "
         "the std of the change over 0.5 s / sqrt(0.5 s); 1 px = %.5f rad\n",
         focal_px > 0.0 ? 1.0 / focal_px : NAN);
  text += box_noise_table(samples, seed_list);
  text +=
      "\n## the size prior's quantity: the objects' sqrt(width height) (m), its median and the std of its ln, per "
      "seed and from every seed but one (the leave-one-seed-out folds of the class's size prior)\n";
  text += size_table(object_sizes, object_seeds, seed_list);
  std::fputs(text.c_str(), stdout);
  if (!write_text_file(out + "/state_eval.txt", text, &error) || !write_text_file(out + "/state_errors.csv", csv, &error))
    return command_error("state-eval", error, 1);
  return 0;
}

}  // namespace loom::host
