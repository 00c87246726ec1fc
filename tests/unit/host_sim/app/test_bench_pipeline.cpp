// The bench's 2x enlargement of real frames (host_sim/app/bench_pipeline.hpp):
// bilinear at pixel centres, so a flat image stays flat, a ramp stays a ramp
// at half the slope, and the mean is kept.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "host_sim/app/bench_pipeline.hpp"

TEST_CASE("bench: the bilinear 2x enlargement keeps flat images flat, halves a ramp's slope and keeps the mean") {
  constexpr int kW = 8, kH = 6;
  std::vector<std::uint8_t> src(kW * kH), dst(4 * kW * kH);
  SUBCASE("flat") {
    for (auto& v : src) v = 77;
    loom::host::enlarge_bilinear_2x(src.data(), kW, kH, dst.data());
    for (const std::uint8_t v : dst) CHECK(v == 77);
  }
  SUBCASE("horizontal ramp") {
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) src[std::size_t(y * kW + x)] = static_cast<std::uint8_t>(30 * x);
    loom::host::enlarge_bilinear_2x(src.data(), kW, kH, dst.data());
    for (int y = 0; y < 2 * kH; ++y) {
      // Inside the borders, neighbouring output pixels differ by half an input step.
      for (int x = 1; x + 2 < 2 * kW; ++x) CHECK(int(dst[std::size_t(y * 2 * kW + x + 1)]) - int(dst[std::size_t(y * 2 * kW + x)]) == 15);
      CHECK(dst[std::size_t(y * 2 * kW)] == 0);                      // clamped at the left edge
      CHECK(dst[std::size_t(y * 2 * kW + 2 * kW - 1)] == 30 * (kW - 1));  // and at the right
    }
  }
  SUBCASE("mean of a checkerboard") {
    long sum_src = 0, sum_dst = 0;
    for (int i = 0; i < kW * kH; ++i) sum_src += src[std::size_t(i)] = static_cast<std::uint8_t>(((i % kW + i / kW) % 2) * 200);
    loom::host::enlarge_bilinear_2x(src.data(), kW, kH, dst.data());
    for (const std::uint8_t v : dst) sum_dst += v;
    CHECK(std::labs(sum_dst - 4 * sum_src) <= 4L * kW * kH);  // rounding only
  }
}
