// The grid descriptor (a departure from seed 000 section 3.1, see
// algo/expansion/grid_descriptor.hpp): it must tell the same patch apart from a
// different one, survive a change of scale and brightness, and turn with
// the keypoint's orientation.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "algo/expansion/descriptor_matcher.hpp"
#include "algo/expansion/grid_descriptor.hpp"

using namespace loom;

namespace {

// A smooth random texture, sampled at scale s about (cx, cy), with gain g.
std::vector<std::uint8_t> texture(int w, int h, double s, double g, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0, 6.283), freq(0.05, 0.25);
  double fx[12], fy[12], ph[12];
  for (int i = 0; i < 12; ++i) {
    fx[i] = freq(rng) * (i % 2 ? 1 : -1);
    fy[i] = freq(rng);
    ph[i] = phase(rng);
  }
  std::vector<std::uint8_t> img(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = (x - w / 2.0) / s, v = (y - h / 2.0) / s;
      double value = 0;
      for (int i = 0; i < 12; ++i) value += std::sin(fx[i] * u + fy[i] * v + ph[i]);
      img[std::size_t(y * w + x)] = static_cast<std::uint8_t>(std::clamp(128.0 + g * 18.0 * value, 0.0, 255.0));
    }
  return img;
}

std::vector<std::uint8_t> describe(const std::vector<std::uint8_t>& img, int w, int h, GridKeypoint kp) {
  std::vector<float> storage(box_pyramid_floats(w, h));
  BoxPyramid pyramid;
  REQUIRE(build_box_pyramid(GreyImageView{img.data(), w, h, w}, Span<float>(storage.data(), storage.size()), &pyramid));
  std::vector<std::uint8_t> d(kGridDescriptorBytes);
  grid_descriptor(pyramid, kp, d.data());
  return d;
}

float distance(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  float s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += float(a[i] - b[i]) * float(a[i] - b[i]);
  return std::sqrt(s);
}

}  // namespace

TEST_CASE("the same patch seen larger and brighter stays nearer than a different patch") {
  const int w = 160, h = 160;
  const auto base = texture(w, h, 1.0, 1.0, 1);
  const auto zoomed = texture(w, h, 1.3, 1.2, 1);  // the approach: 30 % larger, brighter
  const auto other = texture(w, h, 1.0, 1.0, 2);
  const GridKeypoint kp{80, 80, 16, 0};
  GridKeypoint kp_zoomed = kp;
  kp_zoomed.size_px = 16 * 1.3f;
  const auto d_base = describe(base, w, h, kp);
  const auto d_zoom = describe(zoomed, w, h, kp_zoomed);
  const auto d_other = describe(other, w, h, kp);
  const float same = distance(d_base, d_zoom), different = distance(d_base, d_other);
  MESSAGE("distance same patch (scaled 1.3, gain 1.2) " << same << ", different patch " << different);
  CHECK(same < 0.5f * different);
}

TEST_CASE("a keypoint elsewhere in the same texture gets a different descriptor") {
  const int w = 160, h = 160;
  const auto img = texture(w, h, 1.0, 1.0, 3);
  const auto a = describe(img, w, h, GridKeypoint{50, 50, 14, 0});
  const auto b = describe(img, w, h, GridKeypoint{110, 100, 14, 0});
  const auto a2 = describe(img, w, h, GridKeypoint{50, 50, 14, 0});
  CHECK(distance(a, a2) == 0.0f);  // deterministic
  CHECK(distance(a, b) > 50.0f);
}
