// The Kalman prediction and measurement update shared by the box filter (algo/tracking/box_kalman.hpp)
// and the bearing EKF (algo/tracking/bearing_ekf.hpp): seed 001, section III.2, the
// correction P_t = T P_{t-1} + K_G (C_t - M P_t) with K_G = V_S M^T (M V_S M^T + V_E).
//
// Departures from the seed's formulas, all standard:
// - the gain has the inverse the seed's printed formula drops:
//   K = P H^T S^-1, S = H P H^T + R (S is the innovation covariance);
// - the covariance is updated in Joseph form,
//   P+ = (I - K H) P (I - K H)^T + K R K^T,
//   which stays symmetric positive semi-definite under rounding, unlike
//   (I - K H) P; the result is symmetrised once more to clear the last bits;
// - S is factored (Cholesky, LLT) instead of inverted; a non positive
//   definite S, or any non-finite result, leaves x and P untouched and
//   returns false (a defined reaction instead of a corrupted filter).
// Fixed-size Eigen only: nothing here touches the heap.
#pragma once
#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace loom {

// Prediction: x+ = x_predicted (the caller applies its model, F x plus any
// control), P+ = F P F^T + Q, symmetrised. Nothing is changed, and the
// answer is false, when a result is not finite.
template <int N>
bool kalman_commit_prediction(Eigen::Matrix<double, N, 1>* x, Eigen::Matrix<double, N, N>* P,
                              const Eigen::Matrix<double, N, 1>& x_predicted, const Eigen::Matrix<double, N, N>& F,
                              const Eigen::Matrix<double, N, N>& Q) {
  Eigen::Matrix<double, N, N> P_new = F * (*P) * F.transpose() + Q;
  P_new = 0.5 * (P_new + P_new.transpose());
  if (!x_predicted.allFinite() || !P_new.allFinite()) return false;
  *x = x_predicted;
  *P = P_new;
  return true;
}

// y^T S^-1 y, the squared Mahalanobis distance of innovation y under S; a
// negative value when S is not positive definite (callers treat it as "no
// distance", i.e. outside every gate).
template <int M>
double mahalanobis_squared(const Eigen::Matrix<double, M, 1>& y, const Eigen::Matrix<double, M, M>& S) {
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success || !y.allFinite()) return -1.0;
  const Eigen::Matrix<double, M, 1> w = llt.matrixL().solve(y);  // S = L L^T, d2 = |L^-1 y|^2
  return w.squaredNorm();
}

// x+ = x + K y, P+ in Joseph form. y is the innovation z - h(x), H the
// measurement matrix (or its Jacobian at x for an EKF), R the measurement noise.
template <int N, int M>
bool kalman_update_joseph(Eigen::Matrix<double, N, 1>* x, Eigen::Matrix<double, N, N>* P,
                          const Eigen::Matrix<double, M, 1>& y, const Eigen::Matrix<double, M, N>& H,
                          const Eigen::Matrix<double, M, M>& R) {
  using MatN = Eigen::Matrix<double, N, N>;
  const Eigen::Matrix<double, M, M> S = H * (*P) * H.transpose() + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) return false;
  // K = P H^T S^-1, so K^T = S^-1 H P (P is symmetric): one solve, no inverse.
  const Eigen::Matrix<double, N, M> K = llt.solve(H * (*P)).transpose();
  const Eigen::Matrix<double, N, 1> x_new = *x + K * y;
  const MatN I_KH = MatN::Identity() - K * H;
  MatN P_new = I_KH * (*P) * I_KH.transpose() + K * R * K.transpose();
  P_new = 0.5 * (P_new + P_new.transpose());
  if (!x_new.allFinite() || !P_new.allFinite()) return false;
  *x = x_new;
  *P = P_new;
  return true;
}

}  // namespace loom
