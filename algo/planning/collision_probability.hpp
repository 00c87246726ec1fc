// The probability of a collision with an obstacle known only to within its
// covariance: the decision under uncertainty of docs/planning.md, section
// 10. Seed 001 section I ("By knowing the state of a moving object,
// collision is estimated") and III.3 (Algorithm 2 line 2, "predict the
// collision up to a time horizon") say that a collision is predicted, not
// how sure the prediction is; with a monocular range known to tens of per
// cent that matters: a 2-sigma safety zone (predicted_obstacle.hpp) around
// a state 8 m away with 2 m of spread reaches the vehicle within a second
// although the chance that the obstacle is really there is a few per cent.
//
// Model: at a trajectory sample the obstacle's centre relative to the
// vehicle is Gaussian, mean r(t) = c(t) - p(t) (the linear motion model of
// predicted_obstacle.hpp), covariance sigma(t)^2 I (its growth as
// predicted_position_std_m; with a line-of-sight spread the variance along
// the miss direction m, sigma^2 = sigma_c^2 + (sigma_a^2 - sigma_c^2)(m.u)^2,
// the one that moves the centre towards or away from the vehicle). The
// event is the obstacle's centre within R = the caller's radius + the
// obstacle's: with the vehicle radius and the margin, the safety zone of
// seed 001 III.3 constraint 1 ("Dynamic obstacle should not enter into
// UAV's safety zone"), unscaled by the spread, which is the Gaussian's
// now. Two readings:
// - the encounter (Foster's two-dimensional probability of conjunction
//   analysis): while the two close, the relative position sweeps along the
//   relative velocity, so what decides is the miss vector in the plane
//   across it at the closest approach of the means (time t*, distance d*):
//     P_2 = P(|x| < R), x ~ N(d*, sigma(t*)^2 I_2)
//         = integral_0^R (rho / s^2) exp(-(rho^2 + d^2) / 2 s^2) I0(rho d / s^2) drho
//   (Gauss-Legendre over the part of [0, R] within 6 sigma of d*, with the
//   exponentially scaled I0 of Abramowitz and Stegun 9.8.1-9.8.2);
// - the instantaneous one, for a pair that barely moves relative to each
//   other (a still obstacle and a hovering vehicle), the 3-D ball at t*:
//     P_3(d, R, s) = Phi((R-d)/s) + Phi((R+d)/s) - 1 - (s/d) [phi((R-d)/s) - phi((R+d)/s)]
//     P_3(0, R, s) = 2 Phi(R/s) - 1 - 2 (R/s) phi(R/s)
// P_2 counts the cylinder around the sweep, P_3 the ball only (P_2 >= P_3):
// P_2 is taken when the relative position moves over the samples by at
// least the cloud's width, 2 (R + 2 sigma(t*)), else P_3.
// The closest approach is taken over the samples the caller simulated (the
// prediction horizon), so an obstacle closing after it carries no risk yet.
// Cost: one pass over the samples, then one quadrature (24 nodes) per
// obstacle: bounded by cap::kMaxTrajectorySamples + 24 per obstacle.
#pragma once
#include "algo/planning/predicted_obstacle.hpp"

namespace loom {

// P(|x| < radius_m) for x ~ N(mu, sigma^2 I_3), |mu| = distance_m. Returns
// 1 when sigma is zero and the distance inside, 0 outside.
float probability_inside_ball(float distance_m, float radius_m, float sigma_m);
// The same in two dimensions (the encounter plane).
float probability_inside_disc(float distance_m, float radius_m, float sigma_m);

struct CollisionRisk {
  float probability = 0.0f;  // P_2 or P_3 at the closest approach
  float time_s = 0.0f;       // t*, the closest approach of the means (from now)
  float distance_m = 0.0f;   // d*, the mean centre distance then
};

// The trajectory's risk with one obstacle; R = zone_radius_m + the
// obstacle's radius. Empty trajectory: zero risk.
CollisionRisk collision_risk(Span<const TrajectorySample> samples, const PredictedObstacle& obstacle,
                             float zone_radius_m);

}  // namespace loom
