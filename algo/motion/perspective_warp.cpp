// See perspective_warp.hpp: the warping operation "o" of seed 001, section
// III.1.a.iii / III.1.b.i, dst(x, y) = src(M (x, y)), bilinear, pixel
// centres at integer coordinates.
#include "algo/motion/perspective_warp.hpp"

namespace loom {

bool warp_perspective(GreyImageView src, const Homography& dst_to_src, std::uint8_t fill_value,
                      MutableGreyImage dst, MutableGreyImage valid_mask) {
  if (!src.valid() || src.width_px < 2 || src.height_px < 2) return false;
  if (dst.data == nullptr || dst.width_px <= 0 || dst.height_px <= 0 || dst.stride_bytes < dst.width_px) return false;
  const bool with_mask = valid_mask.data != nullptr;
  if (with_mask && (valid_mask.width_px != dst.width_px || valid_mask.height_px != dst.height_px ||
                    valid_mask.stride_bytes < valid_mask.width_px))
    return false;

  const double* m = dst_to_src.h;
  const float max_x = static_cast<float>(src.width_px - 1), max_y = static_cast<float>(src.height_px - 1);
  // The top-left tap of the 2x2 neighbourhood stays one pixel inside, so a
  // source point exactly on the last column/row reads weight 1 from it.
  const int last_x0 = src.width_px - 2, last_y0 = src.height_px - 2;
  const long stride = src.stride_bytes;
  // Column 0 of M: the step of the projective coordinates per pixel in x.
  const float du = static_cast<float>(m[0]), dv = static_cast<float>(m[3]), dw = static_cast<float>(m[6]);
  // Each row in chunks: first the source points of a chunk (no branches, so
  // the compiler vectorises the division), then the bilinear taps of the
  // valid ones. The arithmetic per pixel is the one of a single loop, in
  // the same order, so the result is the same to the bit; the split only
  // takes the branches and the division out of the gathering loop
  // (budget-check: the two warps of B were 11 M instructions a frame at
  // 320 x 240, the largest cost of the motion task after LK).
  constexpr int kChunk = 256;
  float sxs[kChunk], sys[kChunk];
  for (int y = 0; y < dst.height_px; ++y) {
    std::uint8_t* out = dst.row(y);
    std::uint8_t* valid = with_mask ? valid_mask.row(y) : nullptr;
    // Projective coordinates of (0, y) in double; along the row start + x *
    // step in float (not accumulated, so no drift: the error stays a few
    // 1e-7 relative, under 1e-3 px on a 1280 px frame).
    const double u_row = m[1] * y + m[2], v_row = m[4] * y + m[5], w_row = m[7] * y + m[8];
    const float u0 = static_cast<float>(u_row), v0 = static_cast<float>(v_row), w0 = static_cast<float>(w_row);
    for (int x_begin = 0; x_begin < dst.width_px; x_begin += kChunk) {
      const int n = dst.width_px - x_begin < kChunk ? dst.width_px - x_begin : kChunk;
      for (int i = 0; i < n; ++i) {
        const float xf = static_cast<float>(x_begin + i);
        const float w = w0 + dw * xf;
        const float r = 1.0f / w;  // the one division per pixel
        const float sx = (u0 + du * xf) * r, sy = (v0 + dv * xf) * r;
        // Behind the camera (w <= 0) or outside the source: marked by a
        // negative x (every comparison with a NaN is false, so it is too).
        const bool inside = (w > 0.0f) & (sx >= 0.0f) & (sx <= max_x) & (sy >= 0.0f) & (sy <= max_y);
        sxs[i] = inside ? sx : -1.0f;
        sys[i] = sy;
      }
      for (int i = 0; i < n; ++i) {
        const int x = x_begin + i;
        const float sx = sxs[i], sy = sys[i];
        if (!(sx >= 0.0f)) {
          out[x] = fill_value;
          if (valid) valid[x] = 0;
          continue;
        }
        int x0 = static_cast<int>(sx), y0 = static_cast<int>(sy);
        if (x0 > last_x0) x0 = last_x0;
        if (y0 > last_y0) y0 = last_y0;
        const float fx = sx - static_cast<float>(x0), fy = sy - static_cast<float>(y0);
        const std::uint8_t* p = src.data + y0 * stride + x0;
        const float a = p[0], b = p[1], c = p[stride], d = p[stride + 1];
        const float top = a + fx * (b - a), bottom = c + fx * (d - c);
        out[x] = static_cast<std::uint8_t>(top + fy * (bottom - top) + 0.5f);
        if (valid) valid[x] = 255;
      }
    }
  }
  return true;
}

}  // namespace loom
