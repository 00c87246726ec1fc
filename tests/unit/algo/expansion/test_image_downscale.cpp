// The box reduction used to bound the described ROI's resolution.
#include <doctest/doctest.h>

#include <vector>

#include "algo/expansion/image_downscale.hpp"

TEST_CASE("the reduction factor brings a width under the limit") {
  CHECK(loom::downscale_factor(188, 320) == 1);
  CHECK(loom::downscale_factor(372, 320) == 2);
  CHECK(loom::downscale_factor(743, 320) == 3);
  CHECK(loom::downscale_factor(500, 0) == 1);
}

TEST_CASE("each output pixel is the rounded mean of its block, remainders dropped") {
  const int w = 5, h = 4;
  std::vector<std::uint8_t> src(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) src[std::size_t(y * w + x)] = static_cast<std::uint8_t>(10 * x + y);
  std::vector<std::uint8_t> dst(4, 0);
  loom::MutableGreyImage out{dst.data(), 2, 2, 2};
  REQUIRE(loom::downscale_box(loom::GreyImageView{src.data(), w, h, w}, 2, &out));
  CHECK(out.width_px == 2);
  CHECK(out.height_px == 2);
  // Block (0,0): 0, 10, 1, 11 -> 5.5 -> 6.
  CHECK(dst[0] == 6);
  // Block (1,1): x 2..3, y 2..3: 22, 32, 23, 33 -> 27.5 -> 28.
  CHECK(dst[3] == 28);
}

TEST_CASE("a destination too small or a bad factor is refused") {
  std::vector<std::uint8_t> src(16, 1), dst(1, 0);
  loom::MutableGreyImage out{dst.data(), 1, 1, 1};
  CHECK_FALSE(loom::downscale_box(loom::GreyImageView{src.data(), 4, 4, 4}, 2, &out));
  CHECK_FALSE(loom::downscale_box(loom::GreyImageView{src.data(), 4, 4, 4}, 0, &out));
}
