// Non-owning 8-bit grey image views (width, height, stride) and the
// zero-copy bridge to cv::Mat headers. Frames live in firmware's pool; algo
// code only ever sees views of them.
#pragma once
#include <cstdint>

namespace loom {

struct GreyImageView {
  const std::uint8_t* data = nullptr;
  int width_px = 0;
  int height_px = 0;
  int stride_bytes = 0;

  bool valid() const {
    return data != nullptr && width_px > 0 && height_px > 0 && stride_bytes >= width_px;
  }
  const std::uint8_t* row(int y) const { return data + static_cast<long>(y) * stride_bytes; }
  std::uint8_t at(int x, int y) const { return row(y)[x]; }
  // A sub-rectangle sharing the same pixels; the caller keeps it inside.
  GreyImageView crop(int x, int y, int w, int h) const {
    return GreyImageView{row(y) + x, w, h, stride_bytes};
  }
};

struct MutableGreyImage {
  std::uint8_t* data = nullptr;
  int width_px = 0;
  int height_px = 0;
  int stride_bytes = 0;

  std::uint8_t* row(int y) const { return data + static_cast<long>(y) * stride_bytes; }
  GreyImageView view() const { return GreyImageView{data, width_px, height_px, stride_bytes}; }
};

}  // namespace loom
