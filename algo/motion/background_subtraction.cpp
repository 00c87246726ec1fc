// See background_subtraction.hpp: seed 001, section III.1.b.i,
// B_{t-1} = 1/2 |F_{t-1} - G_{t-1} o F_{t-2}| + 1/2 |F_{t-1} - (G_t)^-1 o F_t|.
#include "algo/motion/background_subtraction.hpp"

#include "algo/motion/perspective_warp.hpp"

namespace loom {

namespace {

bool same_size(int w, int h, const MutableGreyImage& image) {
  return image.data != nullptr && image.width_px == w && image.height_px == h && image.stride_bytes >= w;
}
bool same_size(int w, int h, const GreyImageView& image) {
  return image.valid() && image.width_px == w && image.height_px == h;
}

// max - min rather than a branch: the form compilers turn into SIMD.
inline std::uint8_t abs_diff(std::uint8_t a, std::uint8_t b) {
  const std::uint8_t hi = a > b ? a : b, lo = a > b ? b : a;
  return static_cast<std::uint8_t>(hi - lo);
}

// The row loops are kept out of line on purpose: inlined into the caller,
// GCC 12 leaves them scalar; on their own they become SIMD (3-4x faster).
// One row of the first term: d1 = |f - g|.
[[gnu::noinline]] void abs_diff_row(const std::uint8_t* f, const std::uint8_t* g, std::uint8_t* out, int n) {
  for (int x = 0; x < n; ++x) out[x] = abs_diff(f[x], g[x]);
}

// One row of B: the rounded mean of d1 (already in `b`) and d2 = |f - g|,
// zeroed where either term is missing. Masks are 0 or 255, so "both valid"
// is a bitwise and, and so is the zeroing.
[[gnu::noinline]] void mean_row(const std::uint8_t* f, const std::uint8_t* g, const std::uint8_t* g_valid, std::uint8_t* valid,
              std::uint8_t* b, int n) {
  for (int x = 0; x < n; ++x) {
    const std::uint8_t both = static_cast<std::uint8_t>(valid[x] & g_valid[x]);
    const int d1 = b[x], d2 = abs_diff(f[x], g[x]);
    b[x] = static_cast<std::uint8_t>(((d1 + d2 + 1) >> 1) & both);
    valid[x] = both;
  }
}

}  // namespace

bool background_subtracted(GreyImageView f_tm2, GreyImageView f_tm1, GreyImageView f_t, const Homography& g_tm1,
                           const Homography& g_t, const BackgroundSubtractionBuffers& buffers, MutableGreyImage b) {
  const int w = f_tm1.width_px, h = f_tm1.height_px;
  if (!f_tm1.valid() || w < 2 || h < 2) return false;
  if (!same_size(w, h, f_tm2) || !same_size(w, h, f_t) || !same_size(w, h, b) ||
      !same_size(w, h, buffers.warped) || !same_size(w, h, buffers.warped_valid) || !same_size(w, h, buffers.valid))
    return false;
  // (G_{t-1} o F_{t-2})(x) = F_{t-2}(G_{t-1}^-1 x): the warp's dst -> src map is G_{t-1}^-1.
  Homography g_tm1_inverse;
  if (!invert_homography(g_tm1, &g_tm1_inverse)) return false;

  // First term: d1 = |F_{t-1} - G_{t-1} o F_{t-2}|, kept in b; its validity in `valid`.
  warp_perspective(f_tm2, g_tm1_inverse, 0, buffers.warped, buffers.valid);
  for (int y = 0; y < h; ++y) abs_diff_row(f_tm1.row(y), buffers.warped.row(y), b.row(y), w);
  // Second term: ((G_t)^-1 o F_t)(x) = F_t(G_t x): the dst -> src map is G_t itself.
  warp_perspective(f_t, g_t, 0, buffers.warped, buffers.warped_valid);
  for (int y = 0; y < h; ++y)
    mean_row(f_tm1.row(y), buffers.warped.row(y), buffers.warped_valid.row(y), buffers.valid.row(y), b.row(y), w);
  return true;
}

}  // namespace loom
