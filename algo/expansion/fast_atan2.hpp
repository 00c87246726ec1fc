// atan2 in [-pi, pi], max error about 0.005 rad (0.3 deg): enough to
// split orientation bins of 10 deg (the DoG detector's) or 45 deg (the
// grid descriptor's). Branch-free (the selects are arithmetic): gradient
// directions are random from sample to sample, so branches would be
// mispredicted half the time.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/math_constants.hpp"

namespace loom {

inline float fast_atan2(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  const float a = mn / (mx + 1e-30f);
  const float s = a * a;
  float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
  const float steep = static_cast<float>(ay > ax), left = static_cast<float>(x < 0);
  r += steep * (0.5f * kPi_f - 2.0f * r);
  r += left * (kPi_f - 2.0f * r);
  return std::copysign(r, y);
}

}  // namespace loom
