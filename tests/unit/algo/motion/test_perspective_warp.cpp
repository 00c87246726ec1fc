// The warping operation "G o F" of seed 001 (algo/motion/perspective_warp.hpp):
// dst(x, y) = src(M (x, y)), bilinear, pixel centres at integers, checked
// against values worked out by hand.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "algo/motion/perspective_warp.hpp"

using namespace loom;

namespace {

struct Image {
  int width_px, height_px, stride_bytes;
  std::vector<std::uint8_t> pixels;
  Image(int w, int h, int padding = 0, std::uint8_t value = 0)
      : width_px(w), height_px(h), stride_bytes(w + padding), pixels(std::size_t(w + padding) * h, value) {}
  std::uint8_t& at(int x, int y) { return pixels[std::size_t(y) * stride_bytes + x]; }
  GreyImageView view() const { return GreyImageView{pixels.data(), width_px, height_px, stride_bytes}; }
  MutableGreyImage image() { return MutableGreyImage{pixels.data(), width_px, height_px, stride_bytes}; }
};

Image random_texture(int w, int h, int padding, unsigned seed) {
  Image img(w, h, padding);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = static_cast<std::uint8_t>(u(rng));
  return img;
}

Homography matrix(const double (&h)[9]) {
  Homography H;
  for (int i = 0; i < 9; ++i) H.h[i] = h[i];
  return H;
}

// The bilinear value at (sx, sy) in double, by the textbook formula.
double bilinear(Image& src, double sx, double sy) {
  int x0 = static_cast<int>(std::floor(sx)), y0 = static_cast<int>(std::floor(sy));
  if (x0 == src.width_px - 1) --x0;
  if (y0 == src.height_px - 1) --y0;
  const double fx = sx - x0, fy = sy - y0;
  return (1 - fy) * ((1 - fx) * src.at(x0, y0) + fx * src.at(x0 + 1, y0)) +
         fy * ((1 - fx) * src.at(x0, y0 + 1) + fx * src.at(x0 + 1, y0 + 1));
}

}  // namespace

TEST_CASE("the identity warp gives back the same image, every pixel valid") {
  Image src = random_texture(37, 23, 5, 1);
  Image dst(37, 23, 0, 1), mask(37, 23, 0, 1);
  REQUIRE(warp_perspective(src.view(), Homography{}, 9, dst.image(), mask.image()));
  for (int y = 0; y < 23; ++y)
    for (int x = 0; x < 37; ++x) {
      CHECK(dst.at(x, y) == src.at(x, y));
      CHECK(mask.at(x, y) == 255);
    }
}

TEST_CASE("a warp by a fractional translation is the hand-computed bilinear blend; the uncovered edge is flagged") {
  // dst(x, y) = src(x + 1/4, y + 1/2) = 3/8 a + 1/8 b + 3/8 c + 1/8 d, with
  // a, b the pixels (x, y), (x+1, y) and c, d the two below; the warp must
  // give exactly that, rounded half up (the weights are exact in float).
  Image src = random_texture(40, 30, 3, 2);
  Image dst(40, 30), mask(40, 30);
  const Homography shift = matrix({1, 0, 0.25, 0, 1, 0.5, 0, 0, 1});
  REQUIRE(warp_perspective(src.view(), shift, 17, dst.image(), mask.image()));
  int checked = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      // Source x + 1/4 > 39 on the last column, y + 1/2 > 29 on the last row.
      const bool inside = x <= 38 && y <= 28;
      CHECK(mask.at(x, y) == (inside ? 255 : 0));
      if (!inside) {
        CHECK(dst.at(x, y) == 17);
        continue;
      }
      const int blend8 = 3 * src.at(x, y) + src.at(x + 1, y) + 3 * src.at(x, y + 1) + src.at(x + 1, y + 1);
      const int expected = (blend8 + 4) / 8;  // blend8 / 8 rounded half up
      CHECK(int(dst.at(x, y)) == expected);
      ++checked;
    }
  CHECK(checked == 39 * 29);
}

TEST_CASE("a warp by a 2x magnification reproduces a linear ramp exactly") {
  // Bilinear interpolation is exact on a linear function: src = 2x + 3y,
  // dst(x, y) = src(x / 2, y / 2) = x + 1.5 y, rounded half up.
  Image src(32, 24);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) src.at(x, y) = static_cast<std::uint8_t>(2 * x + 3 * y);
  Image dst(64, 48), mask(64, 48);
  const Homography half = matrix({0.5, 0, 0, 0, 0.5, 0, 0, 0, 1});
  REQUIRE(warp_perspective(src.view(), half, 0, dst.image(), mask.image()));
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool inside = x <= 62 && y <= 46;  // x / 2 <= 31, y / 2 <= 23
      CHECK(mask.at(x, y) == (inside ? 255 : 0));
      if (inside) CHECK(int(dst.at(x, y)) == (2 * x + 3 * y + 1) / 2);
    }
}

TEST_CASE("a projective warp matches the bilinear value at M (x, y) and flags every pixel from outside") {
  Image src = random_texture(80, 60, 0, 3);
  Image dst(80, 60), mask(80, 60);
  // Rotation, zoom, shift and a perspective strong enough that the third
  // coordinate w goes negative at the image's right (behind the camera).
  const Homography M = matrix({0.9, 0.15, 12.0, -0.1, 1.1, -8.0, -0.015, 0.001, 1.0});
  REQUIRE(warp_perspective(src.view(), M, 3, dst.image(), mask.image()));
  int valid = 0, invalid = 0, behind = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      const double w = M.h[6] * x + M.h[7] * y + M.h[8];
      const double sx = (M.h[0] * x + M.h[1] * y + M.h[2]) / w, sy = (M.h[3] * x + M.h[4] * y + M.h[5]) / w;
      const bool inside = w > 0 && sx >= 0 && sx <= 79 && sy >= 0 && sy <= 59;
      behind += w <= 0;
      CHECK(mask.at(x, y) == (inside ? 255 : 0));
      if (inside) {
        ++valid;
        // Bound: within 1 grey level of the double-precision blend (float
        // interpolation plus rounding to 8 bits).
        CHECK(std::fabs(dst.at(x, y) - bilinear(src, sx, sy)) <= 1.0);
      } else {
        ++invalid;
        CHECK(dst.at(x, y) == 3);
      }
    }
  // The case exercises all three outcomes.
  CHECK(valid > 1000);
  CHECK(invalid > 100);
  CHECK(behind > 0);
}

TEST_CASE("without a mask the warp still fills; bad arguments are refused and nothing is written") {
  Image src = random_texture(16, 16, 0, 4);
  Image dst(16, 16, 0, 42);
  const Homography far = matrix({1, 0, 100, 0, 1, 0, 0, 0, 1});
  REQUIRE(warp_perspective(src.view(), far, 5, dst.image()));
  CHECK(dst.at(0, 0) == 5);
  CHECK(dst.at(15, 15) == 5);

  Image untouched(16, 16, 0, 42), small_mask(8, 8);
  CHECK_FALSE(warp_perspective(src.view(), Homography{}, 0, untouched.image(), small_mask.image()));
  CHECK_FALSE(warp_perspective(GreyImageView{src.pixels.data(), 1, 1, 1}, Homography{}, 0, untouched.image()));
  CHECK_FALSE(warp_perspective(src.view(), Homography{}, 0, MutableGreyImage{}));
  CHECK(untouched.at(3, 3) == 42);
}

TEST_CASE("warp timing at 640 x 480 (printed, not asserted)") {
  Image src = random_texture(640, 480, 0, 5);
  Image dst(640, 480), mask(640, 480);
  const double c = 1.02 * std::cos(0.035), s = 1.02 * std::sin(0.035);
  const Homography M = matrix({c, -s, 8.0, s, c, -5.0, 2e-5, -1.5e-5, 1.0});
  constexpr int kRuns = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kRuns; ++i) REQUIRE(warp_perspective(src.view(), M, 0, dst.image(), mask.image()));
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("warp_perspective 640x480 with mask: %.3f ms per frame\n",
              std::chrono::duration<double, std::milli>(t1 - t0).count() / kRuns);
  CHECK(mask.at(320, 240) == 255);
}
