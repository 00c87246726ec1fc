// See image_downscale.hpp.
#include "algo/expansion/image_downscale.hpp"

namespace loom {

int downscale_factor(int width_px, int max_width_px) {
  if (max_width_px <= 0 || width_px <= max_width_px) return 1;
  return (width_px + max_width_px - 1) / max_width_px;
}

bool downscale_box(const GreyImageView& src, int factor, MutableGreyImage* dst) {
  if (!src.valid() || factor < 1 || dst == nullptr || dst->data == nullptr) return false;
  const int w = src.width_px / factor, h = src.height_px / factor;
  if (w < 1 || h < 1 || dst->width_px < w || dst->height_px < h || dst->stride_bytes < w) return false;
  const int area = factor * factor;
  for (int y = 0; y < h; ++y) {
    std::uint8_t* out = dst->row(y);
    for (int x = 0; x < w; ++x) {
      int sum = 0;
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* in = src.row(y * factor + dy) + x * factor;
        for (int dx = 0; dx < factor; ++dx) sum += in[dx];
      }
      out[x] = static_cast<std::uint8_t>((sum + area / 2) / area);
    }
  }
  dst->width_px = w;
  dst->height_px = h;
  return true;
}

}  // namespace loom
