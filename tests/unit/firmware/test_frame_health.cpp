// The frame checks the fault monitor is fed with (firmware/frame_health.hpp):
// a textured frame with sensor noise is usable; the same frame crushed
// towards black or white is dark or saturated; random bytes are garbled;
// the hash tells a byte-for-byte repeat from a frame one pixel different.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "firmware/frame_health.hpp"

using loom::GreyImageView;
using loom::fw::classify_frame;
using loom::fw::FrameHealthConfig;
using loom::fw::FrameVerdict;
using loom::fw::measure_frame;

namespace {

constexpr int kW = 160, kH = 120;

// A smooth scene (a slanted sine grating, 40 levels either side of 128)
// plus uniform noise of +-3 grey levels from a fixed LCG.
std::vector<std::uint8_t> textured_frame(std::uint32_t seed) {
  std::vector<std::uint8_t> px(std::size_t(kW) * kH);
  std::uint32_t lcg = seed;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      lcg = lcg * 1664525u + 1013904223u;
      const int noise = int(lcg >> 29) - 3;  // -3 .. +4
      const double scene = 128.0 + 40.0 * std::sin(0.15 * x + 0.07 * y);
      px[std::size_t(y) * kW + std::size_t(x)] = static_cast<std::uint8_t>(std::clamp(int(scene) + noise, 0, 255));
    }
  return px;
}

GreyImageView view(const std::vector<std::uint8_t>& px) { return GreyImageView{px.data(), kW, kH, kW}; }

}  // namespace

TEST_CASE("a textured, noisy frame is usable") {
  const std::vector<std::uint8_t> px = textured_frame(1);
  const auto stats = measure_frame(view(px), 4);
  CHECK(stats.mean_grey == doctest::Approx(128.0).epsilon(0.05));
  CHECK(stats.contrast_grey > 20.0);
  CHECK(stats.neighbour_diff_grey < 10.0);
  CHECK(classify_frame(stats, FrameHealthConfig{}) == FrameVerdict::kUsable);
}

TEST_CASE("the frame crushed to black is dark, to white saturated; a flat mid-grey wall is usable") {
  std::vector<std::uint8_t> dark = textured_frame(2), bright = dark, grey(std::size_t(kW) * kH, 140);
  for (auto& p : dark) p = static_cast<std::uint8_t>(p / 32);
  for (auto& p : bright) p = static_cast<std::uint8_t>(255 - (255 - p) / 32);
  const FrameHealthConfig config;
  CHECK(classify_frame(measure_frame(view(dark), 4), config) == FrameVerdict::kDark);
  CHECK(classify_frame(measure_frame(view(bright), 4), config) == FrameVerdict::kSaturated);
  // No contrast, but not dark or saturated: the untextured wall of seed
  // 000's Fig. 15 is a scene, not a fault of the camera.
  CHECK(classify_frame(measure_frame(view(grey), 4), config) == FrameVerdict::kUsable);
}

TEST_CASE("a dark frame with contrast above the threshold is usable (a night scene with lights)") {
  std::vector<std::uint8_t> px(std::size_t(kW) * kH, 4);
  for (int y = 0; y < kH; y += 16)
    for (int x = 0; x < kW; x += 16) px[std::size_t(y) * kW + std::size_t(x)] = 100;  // lights, on the sampled grid
  const auto stats = measure_frame(view(px), 4);
  CHECK(stats.mean_grey < FrameHealthConfig{}.dark_mean_max_grey);
  CHECK(stats.contrast_grey > FrameHealthConfig{}.min_contrast_grey);
  CHECK(classify_frame(stats, FrameHealthConfig{}) == FrameVerdict::kUsable);
}

TEST_CASE("random bytes are garbled") {
  std::vector<std::uint8_t> px(std::size_t(kW) * kH);
  std::uint32_t lcg = 7;
  for (auto& p : px) {
    lcg = lcg * 1664525u + 1013904223u;
    p = static_cast<std::uint8_t>(lcg >> 24);
  }
  const auto stats = measure_frame(view(px), 4);
  CHECK(stats.neighbour_diff_grey > 70.0);  // ~85 for uniform bytes
  CHECK(classify_frame(stats, FrameHealthConfig{}) == FrameVerdict::kGarbled);
}

TEST_CASE("the hash is equal for a repeat and differs for one changed pixel; an empty view gives zeros") {
  const std::vector<std::uint8_t> a = textured_frame(3);
  std::vector<std::uint8_t> b = a;
  CHECK(measure_frame(view(a), 4).hash == measure_frame(view(b), 4).hash);
  b[std::size_t(kW) * 5 + 3] ^= 1u;  // a pixel off the sampling grid
  CHECK(measure_frame(view(a), 4).hash != measure_frame(view(b), 4).hash);
  const auto empty = measure_frame(GreyImageView{}, 4);
  CHECK(empty.hash == 0u);
  CHECK(empty.mean_grey == 0.0);
}
