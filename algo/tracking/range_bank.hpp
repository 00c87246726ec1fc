// A range-parameterised bank of bearing EKFs (docs/obstacle-state.md, "The
// range bank"): kRangeBankSize BearingEkfs (algo/tracking/bearing_ekf.hpp)
// started from the same box at sizes spread over the class's log-normal
// size prior, each a narrow slice of it, weighted by how well each explains
// the boxes since (a Gaussian sum; the range-parameterised EKF of
// bearings-only tracking, Peach 1995).
//
// Why a bank and not one EKF: the size prior is log-normal (a class spans a
// factor of 3 or more in size: a drone 0.2-0.7 m), and the range it gives,
// Z = S / s, is as skewed; one Gaussian over it is either too narrow for the
// small objects or too wide for the large ones, and each EKF update
// linearises h(x) = [X/Z, Y/Z, S/Z] at one range. Each hypothesis here
// carries a slice 0.42 of the prior's width, so its linearisation holds
// over its own uncertainty, and the mixture keeps the prior's shape until
// the boxes tell the hypotheses apart (the vehicle's own manoeuvres, the
// obstacle's speed prior). When nothing tells them apart the weights stay
// at the prior's and the range's spread is the prior's: the state says the
// range is not observable (log_range_std against prior_log_range_std).
//
// The hypotheses: node k at g_k = (k - (K - 1) / 2) kNodeSpacing standard
// deviations of ln S, size S_k = S_median exp(g_k sigma), prior weight
// proportional to exp(-g_k^2 / 2), each hypothesis's own size standard
// deviation S_k sigma_w with sigma_w^2 = sigma^2 (1 - sum_k w_k g_k^2), so
// that the mixture's variance of ln S is the prior's sigma^2. Each
// hypothesis's obstacle manoeuvres in proportion to its size (acceleration
// PSD q (S_k / S_median)^2): a hypothesis at twice the range is then the
// image's twin of the median one, a twice larger obstacle turning twice as
// hard, and the two differ only in what the vehicle's own motion (and the
// obstacle's speed prior, a statement about speed over ground, kept the
// same for all: a static structure is static whatever its size) makes of
// them. With one absolute PSD the far hypotheses would predict a smoother
// image motion and win on every straight flyer.
// Weights: w_k <- w_k exp(-(dt / T) y_k^T S^-1 y_k / 2) at each box update,
// y_k the hypothesis's innovation, S = sum w_k S_k their pooled innovation
// covariance, dt the time since the last box, T evidence_correlation_s (the
// boxes' errors' correlation time: a tempered likelihood); normalised; a weight is held at min_weight_ratio of the
// largest, never zero, so that a hypothesis can come back. The pooled S,
// not each hypothesis's own: the hypotheses' own S_k differ by how much
// unmodelled motion each expects in angle (the vehicle's velocity error,
// v / Z), and the full Gaussian likelihood then rewards the far ones for
// expecting less, whatever the boxes say (measured: 15-45 % far in ln);
// on the pooled S only the innovations, what each hypothesis predicted,
// are compared.
// The reported state is the mixture's mean and covariance (moment matched):
// x = sum w_k x_k, P = sum w_k (P_k + (x_k - x)(x_k - x)^T).
// Fixed-size Eigen, no heap, deterministic.
#pragma once
#include <Eigen/Core>

#include "algo/tracking/bearing_ekf.hpp"

namespace loom {

inline constexpr int kRangeBankSize = 5;

struct RangeBankConfig {
  // The hypotheses' filter; prior_size_m and prior_size_std_m are set per
  // hypothesis from the size prior below.
  BearingEkfConfig filter{};
  // The log-normal size prior: median (m) and standard deviation of ln S.
  double size_median_m = 0.5;
  double size_log_std = 0.5;
  // A hypothesis's weight is held at this fraction of the largest at least:
  // 1e-9 is far below any weight that matters in the mixture (a hypothesis
  // 6 sigma off in one box), yet lets it recover.
  double min_weight_ratio = 1e-9;
  // The boxes' errors are not white: a box keeps most of its error from one
  // frame to the next (the solid's perspective, its turning, the attitude's
  // slow error), over about this long (s): on the rendered set the error's
  // spread is reached by its slow wander in (std / wander)^2 = 0.8-1.5 s
  // (docs/obstacle-state.md, "The box noise"). The hypotheses' likelihoods
  // count one box's evidence in that time, not each frame's as if
  // independent (a tempered likelihood: the exponent dt / this): frames
  // inside it tell the hypotheses apart no more than one would. 0: every
  // frame counts fully.
  double evidence_correlation_s = 1.0;
};

class RangeBank {
 public:
  // The node spacing in prior standard deviations of ln S: the spacing at
  // which each hypothesis's own width sigma_w (above) is half the spacing,
  // so that neighbours overlap at one of their sigmas (a range between two
  // nodes is reached by both, not only by re-weighting them) while the
  // mixture keeps the prior's variance: 0.844 for five nodes (they span
  // +-1.7 sigma; sigma_w = 0.42 sigma).
  static constexpr double kNodeSpacing = 0.844;

  RangeBank() = default;
  explicit RangeBank(const RangeBankConfig& config) : config_(config) {}

  // Starts every hypothesis from one box (BearingEkf::initialise at its
  // size). False for an invalid z or prior.
  bool initialise(const BearingMeasurement& z);
  // BearingEkf::rotate_axes and predict on every hypothesis; false for a
  // refused input (non-finite, dt < 0, R not a rotation: the bank
  // unchanged) or when a hypothesis's result is not finite (the bank is then
  // not to be used: the estimator drops it).
  bool rotate_axes(const Eigen::Matrix3d& new_from_old);
  bool predict(double dt_s, const Eigen::Vector3d& own_velocity_mps,
               const Eigen::Matrix3d& own_velocity_error_psd = Eigen::Matrix3d::Zero());
  // The box's squared Mahalanobis distance under the mixture's predicted
  // measurement (mean sum w_k h_k, covariance sum w_k (S_k + (h_k - h)(h_k - h)^T));
  // negative when no hypothesis can take it.
  double mahalanobis_squared(const BearingMeasurement& z) const;
  // Updates every hypothesis with the box and re-weights them; false
  // (unchanged) when none can take it. A hypothesis that cannot (flown past
  // its own range) is left as it was, its weight at the floor.
  bool update(const BearingMeasurement& z);
  // The time-to-contact pseudo-measurement (BearingEkf::update_time_to_contact)
  // on every hypothesis, re-weighted by its likelihood; only when every
  // hypothesis is closing by min_closing_mps (false, unchanged, otherwise).
  // The distance: under the mixture's predicted tau, as for the box.
  double time_to_contact_mahalanobis_squared(double ttc_s, double ttc_std_s, double min_closing_mps) const;
  bool update_time_to_contact(double ttc_s, double ttc_std_s, double min_closing_mps);

  bool initialised() const { return initialised_; }
  const RangeBankConfig& config() const { return config_; }
  // The mixture (moment matched).
  const BearingState& state() const { return mean_; }
  const BearingCovariance& covariance() const { return covariance_; }
  Eigen::Vector3d position_m() const { return mean_.head<3>(); }
  Eigen::Vector3d relative_velocity_mps() const { return mean_.segment<3>(3) - own_velocity_mps_; }
  double size_m() const { return mean_(6); }
  // The standard deviation of ln(range) over the mixture (its relative
  // range uncertainty), and what the size prior alone leaves it once the
  // angular size is measured (ln Z = ln S - ln s: the prior's sigma).
  double log_range_std() const;
  double prior_log_range_std() const { return config_.size_log_std; }
  const BearingEkf& hypothesis(int k) const { return filters_[k]; }
  double weight(int k) const;

 private:
  void normalise_weights();
  void mix();

  RangeBankConfig config_{};
  BearingEkf filters_[kRangeBankSize];
  double log_weights_[kRangeBankSize] = {};
  BearingState mean_ = BearingState::Zero();
  BearingCovariance covariance_ = BearingCovariance::Identity();
  Eigen::Vector3d own_velocity_mps_ = Eigen::Vector3d::Zero();
  double since_update_s_ = 0.0;  // predicted time since the last box update
  bool initialised_ = false;
};

}  // namespace loom
