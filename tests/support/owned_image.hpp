// A grey image that owns its pixels, for tests that build frames by hand.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image_view.hpp"

namespace loom::test {

struct OwnedImage {
  int width_px, height_px;
  std::vector<std::uint8_t> pixels;
  OwnedImage(int w, int h, std::uint8_t value = 0) : width_px(w), height_px(h), pixels(std::size_t(w) * h, value) {}
  std::uint8_t& at(int x, int y) { return pixels[std::size_t(y) * width_px + x]; }
  std::uint8_t at(int x, int y) const { return pixels[std::size_t(y) * width_px + x]; }
  GreyImageView view() const { return GreyImageView{pixels.data(), width_px, height_px, width_px}; }
  MutableGreyImage image() { return MutableGreyImage{pixels.data(), width_px, height_px, width_px}; }
};

}  // namespace loom::test
