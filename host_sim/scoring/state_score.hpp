// The obstacle states' scores against rendered truth (loom_sim state-eval,
// docs/obstacle-state.md, "Measured error against rendered truth" and
// "Consistency"): range and velocity errors binned by the true range, the
// normalised estimation errors (NEES) and innovations (NIS) against their
// chi-square bands, and the box noise the estimator's measurement sees.
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace loom::host {

// One state at one frame, matched to a truth object.
struct StateSample {
  int seed = 0, sequence = 0, frame = 0;
  std::uint32_t track_id = 0;
  int object_id = 0;
  const char* motion = "";
  double true_range_m = 0, range_m = 0, range_std_m = 0;
  double velocity_error_mps = 0, true_speed_mps = 0, own_speed_mps = 0;
  double age_s = 0;
  double true_size_m = 0, size_m = 0;  // sqrt(width height): the object's, the state's
  // The relative position's error (NED, m) and its reported covariance's
  // standard deviations along the line of sight and across it (m).
  double error_along_m = 0, std_along_m = 0, error_across_m = 0, std_across_m = 0;
  bool measured = false;  // the state took a box this frame
  bool clipped = false;   // the truth box is cut by the border or hidden in part
  // e^T P^-1 e of the relative position (NED, 3 dof) and of the velocity over
  // ground (3 dof) against the truth; NaN when P is not positive definite.
  double nees_position = 0, nees_velocity = 0;
  double box_nis = -1;  // ObstacleStateReport::box_nis (-1: no box update this frame)
  bool range_observable = false;
  double range_rel_std = 0;  // ObstacleStateReport::range_rel_std
  // The box the estimator was given against the truth's projection h(x_true)
  // (docs/obstacle-state.md, "The box noise"): bearing u, v (rad), ln of the
  // angular size; NaN when the box is cut or hidden, or not measured.
  double du = NAN, dv = NAN, dlns = NAN;
  // The same bearing through the vehicle's reported attitude (what the
  // filter compares it with: the box's error and the attitude's).
  double seen_du = NAN, seen_dv = NAN;
  // The same for the tracker's filtered box (TrackReport cx, cy, w, h).
  double det_du = NAN, det_dv = NAN, det_dlns = NAN;
  // The tracker's expansion rate against the truth's -Z'/Z (1/s); NaN as above.
  double rate_error_per_s = NAN;
};

// printf into the end of *text (one line of a report, up to 767 characters).
void append_format(std::string* text, const char* format, ...) __attribute__((format(printf, 2, 3)));

// Samples at least this old make the "settled" tables and the consistency.
inline constexpr double kSettledAge_s = 1.0;

// The range / velocity tables: per seed and bin, all seeds pooled, the worst
// seed; states at least min_age_s old; `observable_only`: only states whose
// range_observable is set.
std::string range_table(const std::vector<StateSample>& samples, const std::vector<int>& seeds, double min_age_s,
                        bool observable_only);

// Per seed: one value per track (its NEES averaged over its settled frames),
// their mean against the two-sided 95 % band of chi-square(K dof) / K for K
// tracks; the same for the velocity NEES and the box NIS; how many seeds are
// inside. Also the share of settled samples under the 0.95 quantile.
std::string consistency_table(const std::vector<StateSample>& samples, const std::vector<int>& seeds);

// The box noise (docs/obstacle-state.md, "The box noise"): for each
// quantity (the measurement's u, v, ln s against the truth's projection,
// its u, v through the reported attitude, the expansion rate's error, the
// tracker's filtered box's u, v, ln s), per seed and pooled: the mean, the
// standard deviation, the standard deviation of the tracks' means (the
// error a track keeps), the white part (the standard deviation of the
// frame-to-frame change over sqrt 2) and the rate of its slow wander (the
// standard deviation of the change over 15 frames, 0.5 s, per sqrt(s));
// then the leave-one-seed-out folds: each seed's figures from the others.
std::string box_noise_table(const std::vector<StateSample>& samples, const std::vector<int>& seeds);

// The objects' sizes (m, one per object, `object_seeds` its seed): per seed
// and pooled, the count, the median and the standard deviation of ln size;
// then the same from every seed but one.
std::string size_table(const std::vector<double>& sizes_m, const std::vector<int>& object_seeds,
                       const std::vector<int>& seeds);

}  // namespace loom::host
