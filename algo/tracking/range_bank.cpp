// See range_bank.hpp.
#include "algo/tracking/range_bank.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "algo/tracking/kalman_update.hpp"

namespace loom {

namespace {

double node(int k) { return (k - 0.5 * (kRangeBankSize - 1)) * RangeBank::kNodeSpacing; }

}  // namespace

bool RangeBank::initialise(const BearingMeasurement& z) {
  const double sigma = config_.size_log_std;
  if (!(config_.size_median_m > 0.0) || !(sigma > 0.0) || !std::isfinite(sigma)) return false;
  // The prior weights at the nodes, and the hypotheses' own width so that
  // the mixture's variance of ln S is sigma^2.
  double prior[kRangeBankSize], sum = 0.0, second = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) sum += prior[k] = std::exp(-0.5 * node(k) * node(k));
  for (int k = 0; k < kRangeBankSize; ++k) second += prior[k] / sum * node(k) * node(k);
  const double own_log_std = sigma * std::sqrt(std::fmax(0.0, 1.0 - second));
  RangeBank started(config_);
  for (int k = 0; k < kRangeBankSize; ++k) {
    BearingEkfConfig c = config_.filter;
    const double scale = std::exp(node(k) * sigma);  // this hypothesis's size over the median's
    c.prior_size_m = config_.size_median_m * scale;
    c.prior_size_std_m = c.prior_size_m * own_log_std;
    // The obstacle manoeuvres in proportion to its size (see the header; its
    // speed prior is over ground and the same for all; the size's drift is relative).
    c.obstacle_accel_psd_m2_per_s3 *= scale * scale;
    started.filters_[k] = BearingEkf(c);
    if (!started.filters_[k].initialise(z)) return false;
    started.log_weights_[k] = std::log(prior[k] / sum);
  }
  started.initialised_ = true;
  started.mix();
  *this = started;
  return true;
}

bool RangeBank::rotate_axes(const Eigen::Matrix3d& new_from_old) {
  // BearingEkf::rotate_axes refuses only a non-finite or non-rotation R,
  // the same for every hypothesis: checked on the first, the rest follow.
  if (!initialised_ || !filters_[0].rotate_axes(new_from_old)) return false;
  for (int k = 1; k < kRangeBankSize; ++k) filters_[k].rotate_axes(new_from_old);
  own_velocity_mps_ = new_from_old * own_velocity_mps_;
  mix();
  return true;
}

bool RangeBank::predict(double dt_s, const Eigen::Vector3d& own_velocity_mps,
                        const Eigen::Matrix3d& own_velocity_error_psd) {
  if (!initialised_ || !std::isfinite(dt_s) || dt_s < 0.0 || !own_velocity_mps.allFinite() ||
      !own_velocity_error_psd.allFinite())
    return false;
  bool all = true;
  for (BearingEkf& f : filters_) all = f.predict(dt_s, own_velocity_mps, own_velocity_error_psd) && all;
  own_velocity_mps_ = own_velocity_mps;
  since_update_s_ += dt_s;
  mix();
  return all;
}

double RangeBank::mahalanobis_squared(const BearingMeasurement& z) const {
  if (!initialised_) return -1.0;
  BearingMeasurement y[kRangeBankSize];
  Eigen::Matrix3d S[kRangeBankSize];
  bool ok[kRangeBankSize];
  double total = 0.0;
  Eigen::Vector3d mean_y = Eigen::Vector3d::Zero();
  for (int k = 0; k < kRangeBankSize; ++k) {
    ok[k] = filters_[k].innovation(z, &y[k], &S[k]);
    if (!ok[k]) continue;
    total += weight(k);
    mean_y += weight(k) * y[k];
  }
  if (!(total > 0.0)) return -1.0;
  mean_y /= total;
  Eigen::Matrix3d S_mix = Eigen::Matrix3d::Zero();
  for (int k = 0; k < kRangeBankSize; ++k) {
    if (!ok[k]) continue;
    const Eigen::Vector3d d = y[k] - mean_y;
    S_mix += weight(k) / total * (S[k] + d * d.transpose());
  }
  return loom::mahalanobis_squared<3>(mean_y, S_mix);
}

bool RangeBank::update(const BearingMeasurement& z) {
  if (!initialised_) return false;
  BearingMeasurement y[kRangeBankSize];
  Eigen::Matrix3d S[kRangeBankSize];
  bool ok[kRangeBankSize];
  Eigen::Matrix3d pooled = Eigen::Matrix3d::Zero();
  double total = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) {
    ok[k] = filters_[k].innovation(z, &y[k], &S[k]);
    if (!ok[k]) continue;
    pooled += weight(k) * S[k];
    total += weight(k);
  }
  if (!(total > 0.0)) return false;
  pooled /= total;
  const Eigen::LLT<Eigen::Matrix3d> llt(pooled);
  if (llt.info() != Eigen::Success) return false;
  // One box's share of the evidence: the time it covers over the errors' correlation time.
  const double T = config_.evidence_correlation_s;
  const double share = T > 0.0 ? std::fmin(1.0, since_update_s_ / T) : 1.0;
  // Each hypothesis updated in place (BearingEkf::update leaves a refused one as it was).
  bool any = false;
  double lowest = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) {
    ok[k] = ok[k] && filters_[k].update(z);
    if (!ok[k]) continue;
    log_weights_[k] += -0.5 * share * llt.matrixL().solve(y[k]).squaredNorm();
    if (!any || log_weights_[k] < lowest) lowest = log_weights_[k];
    any = true;
  }
  if (!any) return false;
  for (int k = 0; k < kRangeBankSize; ++k)
    if (!ok[k]) log_weights_[k] = lowest + std::log(config_.min_weight_ratio);
  since_update_s_ = 0.0;
  normalise_weights();
  mix();
  return true;
}

double RangeBank::time_to_contact_mahalanobis_squared(double ttc_s, double ttc_std_s, double min_closing_mps) const {
  if (!initialised_) return -1.0;
  double y[kRangeBankSize], s[kRangeBankSize], mean_y = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) {
    if (!filters_[k].time_to_contact_innovation(ttc_s, ttc_std_s, min_closing_mps, &y[k], &s[k])) return -1.0;
    mean_y += weight(k) * y[k];
  }
  double s_mix = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) s_mix += weight(k) * (s[k] + (y[k] - mean_y) * (y[k] - mean_y));
  return s_mix > 0.0 ? mean_y * mean_y / s_mix : -1.0;
}

bool RangeBank::update_time_to_contact(double ttc_s, double ttc_std_s, double min_closing_mps) {
  if (!initialised_) return false;
  RangeBank next = *this;
  for (int k = 0; k < kRangeBankSize; ++k) {
    double y = 0.0, s = 0.0;
    if (!filters_[k].time_to_contact_innovation(ttc_s, ttc_std_s, min_closing_mps, &y, &s) ||
        !next.filters_[k].update_time_to_contact(ttc_s, ttc_std_s, min_closing_mps))
      return false;
    next.log_weights_[k] += -0.5 * (y * y / s + std::log(s));
  }
  next.normalise_weights();
  next.mix();
  *this = next;
  return true;
}

double RangeBank::weight(int k) const { return std::exp(log_weights_[k]); }

double RangeBank::log_range_std() const {
  double m[kRangeBankSize], v[kRangeBankSize], mean = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) {
    const Eigen::Vector3d p = filters_[k].position_m();
    const double r = p.norm();
    const Eigen::Vector3d u = r > 0.0 ? Eigen::Vector3d(p / r) : Eigen::Vector3d::UnitZ();
    m[k] = std::log(std::fmax(r, 1e-9));
    v[k] = r > 0.0 ? u.dot(filters_[k].covariance().block<3, 3>(0, 0) * u) / (r * r) : 0.0;
    mean += weight(k) * m[k];
  }
  double var = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) var += weight(k) * (v[k] + (m[k] - mean) * (m[k] - mean));
  return std::sqrt(std::fmax(0.0, var));
}

void RangeBank::normalise_weights() {
  double top = log_weights_[0];
  for (int k = 1; k < kRangeBankSize; ++k) top = std::fmax(top, log_weights_[k]);
  const double floor = std::log(config_.min_weight_ratio);
  double sum = 0.0;
  for (int k = 0; k < kRangeBankSize; ++k) {
    log_weights_[k] = std::fmax(log_weights_[k] - top, floor);
    sum += std::exp(log_weights_[k]);
  }
  const double log_sum = std::log(sum);
  for (double& w : log_weights_) w -= log_sum;
}

void RangeBank::mix() {
  mean_.setZero();
  for (int k = 0; k < kRangeBankSize; ++k) mean_ += weight(k) * filters_[k].state();
  covariance_.setZero();
  for (int k = 0; k < kRangeBankSize; ++k) {
    const BearingState d = filters_[k].state() - mean_;
    covariance_ += weight(k) * (filters_[k].covariance() + d * d.transpose());
  }
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
}

}  // namespace loom
