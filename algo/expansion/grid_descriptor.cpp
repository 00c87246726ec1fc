// See grid_descriptor.hpp (a departure from seed 000, section 3.1).
#include "algo/expansion/grid_descriptor.hpp"
#include "algo/expansion/fast_atan2.hpp"
#include "core/math_constants.hpp"

#include <algorithm>
#include <cmath>

namespace loom {

namespace {

constexpr int kGrid = 16;               // samples per side
constexpr int kCells = 4;               // cells per side (4 x 4 samples each)
constexpr int kSamplesPerCell = kGrid / kCells;
constexpr int kBins = 8;                // orientation bins per cell
static_assert((kBins & (kBins - 1)) == 0, "bins wrap by masking");
static_assert(kCells * kCells * kBins == kGridDescriptorBytes, "Lowe's layout");
constexpr float kWindowPerSize = 6.0f;  // SIFT: 4 cells x 3 sigma, sigma = size / 2
constexpr int kMinLevelSide = 4;        // coarser levels are not built

// Per grid row / column: the separable Gaussian weight (sigma = half the
// window, as SIFT) and the bilinear split between the two nearest cell centres.
struct GridTables {
  float weight[kGrid] = {};
  int cell0[kGrid] = {};
  float cell_frac[kGrid] = {};
};

GridTables make_tables() {
  GridTables t;
  const float sigma = 0.5f * kGrid;
  for (int i = 0; i < kGrid; ++i) {
    const float c = (float(i) + 0.5f) / kSamplesPerCell - 0.5f;
    t.cell0[i] = static_cast<int>(std::floor(c));
    t.cell_frac[i] = c - float(t.cell0[i]);
    const float d = float(i) - 0.5f * (kGrid - 1);
    t.weight[i] = std::exp(-d * d / (2.0f * sigma * sigma));
  }
  return t;
}

// One pyramid level, read bilinearly at base-image coordinates.
struct LevelReader {
  const float* data = nullptr;
  int w = 0, h = 0;
  float scale = 1;   // base pixels -> level pixels
  float offset = 0;  // pixel centres: (x + 0.5) * scale - 0.5
  float read(float x, float y, bool clamp) const {
    float lx = x * scale + offset, ly = y * scale + offset;
    if (clamp) {
      lx = std::clamp(lx, 0.0f, float(w - 1) - 1e-3f);
      ly = std::clamp(ly, 0.0f, float(h - 1) - 1e-3f);
    }
    const int x0 = static_cast<int>(lx), y0 = static_cast<int>(ly);
    const float fx = lx - float(x0), fy = ly - float(y0);
    const float* r0 = data + std::size_t(y0) * std::size_t(w) + std::size_t(x0);
    const float* r1 = r0 + w;
    const float top = r0[0] + fx * (r0[1] - r0[0]);
    const float bottom = r1[0] + fx * (r1[1] - r1[0]);
    return top + fy * (bottom - top);
  }
};

}  // namespace

std::size_t box_pyramid_floats(int width_px, int height_px) {
  std::size_t total = 0;
  int w = width_px, h = height_px;
  for (int l = 0; l < kBoxPyramidMaxLevels && w >= 1 && h >= 1; ++l) {
    total += std::size_t(w) * std::size_t(h);
    if (w / 2 < kMinLevelSide || h / 2 < kMinLevelSide) break;
    w /= 2;
    h /= 2;
  }
  return total;
}

bool build_box_pyramid(const GreyImageView& image, Span<float> storage, BoxPyramid* out) {
  *out = BoxPyramid{};
  if (!image.valid() || storage.size() < box_pyramid_floats(image.width_px, image.height_px)) return false;
  float* dst = storage.data();
  int w = image.width_px, h = image.height_px;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = image.row(y);
    for (int x = 0; x < w; ++x) dst[std::size_t(y) * std::size_t(w) + std::size_t(x)] = row[x];
  }
  out->level[0] = dst;
  out->width_px[0] = w;
  out->height_px[0] = h;
  out->levels = 1;
  while (out->levels < kBoxPyramidMaxLevels && w / 2 >= kMinLevelSide && h / 2 >= kMinLevelSide) {
    const float* src = dst;
    const int sw = w;
    dst += std::size_t(w) * std::size_t(h);
    w /= 2;
    h /= 2;
    for (int y = 0; y < h; ++y) {
      const float* a = src + std::size_t(2 * y) * std::size_t(sw);
      const float* b = a + sw;
      float* d = dst + std::size_t(y) * std::size_t(w);
      for (int x = 0; x < w; ++x) d[x] = 0.25f * (a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1]);
    }
    out->level[out->levels] = dst;
    out->width_px[out->levels] = w;
    out->height_px[out->levels] = h;
    ++out->levels;
  }
  return true;
}

void grid_descriptor(const BoxPyramid& pyramid, const GridKeypoint& kp, std::uint8_t* out) {
  static const GridTables t = make_tables();  // the same for every keypoint (16 exp a call otherwise)
  // Sample grid: u along the keypoint's orientation, v across it.
  const float window = std::max(4.0f, kWindowPerSize * kp.size_px);
  const float step = window / kGrid;
  // The level whose pixel is nearest the grid step (box filter ~ step).
  const int level = std::clamp(static_cast<int>(std::floor(std::log2(std::max(step, 1.0f)) + 0.5f)), 0,
                               pyramid.levels - 1);
  const float a = kp.angle_deg * (kPi_f / 180.0f);
  const float cu = std::cos(a) * step, su = std::sin(a) * step;
  LevelReader rd;
  rd.data = pyramid.level[level];
  rd.w = pyramid.width_px[level];
  rd.h = pyramid.height_px[level];
  rd.scale = 1.0f / float(1 << level);
  rd.offset = 0.5f * rd.scale - 0.5f;
  if (rd.w < 2 || rd.h < 2) {  // a degenerate level: nothing to describe
    for (int k = 0; k < kGridDescriptorBytes; ++k) out[k] = 0;
    return;
  }
  // Clamp only when the window's bounding square reaches the border.
  const float reach = 0.5f * kGrid * (std::fabs(cu) + std::fabs(su)) + 1.0f;
  const bool clamp = (kp.x_px - reach) * rd.scale + rd.offset < 0.0f ||
                     (kp.y_px - reach) * rd.scale + rd.offset < 0.0f ||
                     (kp.x_px + reach) * rd.scale + rd.offset > float(rd.w - 1) - 1e-3f ||
                     (kp.y_px + reach) * rd.scale + rd.offset > float(rd.h - 1) - 1e-3f;
  float s[kGrid][kGrid];
  const float half = 0.5f * (kGrid - 1);
  for (int i = 0; i < kGrid; ++i) {
    const float v = float(i) - half;
    const float bx = kp.x_px - v * su, by = kp.y_px + v * cu;
    for (int j = 0; j < kGrid; ++j) {
      const float u = float(j) - half;
      s[i][j] = rd.read(bx + u * cu, by + u * su, clamp);
    }
  }
  // Central differences (one-sided at the edges) and their weighted magnitude.
  float gu[kGrid][kGrid], gv[kGrid][kGrid], mag[kGrid][kGrid];
  for (int i = 0; i < kGrid; ++i) {
    const int ip = std::min(i + 1, kGrid - 1), im = std::max(i - 1, 0);
    for (int j = 0; j < kGrid; ++j) {
      gu[i][j] = s[i][std::min(j + 1, kGrid - 1)] - s[i][std::max(j - 1, 0)];
      gv[i][j] = s[ip][j] - s[im][j];
    }
  }
  // Orientation as a fractional bin in [0, kBins], one pass the compiler can vectorise.
  float bin[kGrid][kGrid];
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      mag[i][j] = std::sqrt(gu[i][j] * gu[i][j] + gv[i][j] * gv[i][j]) * (t.weight[i] * t.weight[j]);
      bin[i][j] = (fast_atan2(gv[i][j], gu[i][j]) + kPi_f) * (kBins / (2.0f * kPi_f));
    }
  // Accumulate into cells padded by one on each side, so the bilinear
  // split needs no bounds test; the padding is dropped afterwards.
  constexpr int kPadded = kCells + 2;
  float padded[kPadded][kPadded][kBins] = {};
  for (int i = 0; i < kGrid; ++i) {
    const int ri = t.cell0[i] + 1;
    const float wi1 = t.cell_frac[i], wi0 = 1.0f - wi1;
    for (int j = 0; j < kGrid; ++j) {
      const float m = mag[i][j];
      if (m <= 0.0f) continue;
      // Orientation bin (linear between the two nearest) ...
      const float ob = bin[i][j];
      int o0 = static_cast<int>(ob);
      const float wo = ob - float(o0);
      o0 &= kBins - 1;
      const int o1 = (o0 + 1) & (kBins - 1);
      // ... and cell (bilinear between the nearest cell centres).
      const int rj = t.cell0[j] + 1;
      const float wj1 = t.cell_frac[j], wj0 = 1.0f - wj1;
      const float m0 = m * (1.0f - wo), m1 = m * wo;
      float* c00 = padded[ri][rj];
      float* c01 = padded[ri][rj + 1];
      float* c10 = padded[ri + 1][rj];
      float* c11 = padded[ri + 1][rj + 1];
      c00[o0] += m0 * wi0 * wj0;
      c00[o1] += m1 * wi0 * wj0;
      c01[o0] += m0 * wi0 * wj1;
      c01[o1] += m1 * wi0 * wj1;
      c10[o0] += m0 * wi1 * wj0;
      c10[o1] += m1 * wi1 * wj0;
      c11[o0] += m0 * wi1 * wj1;
      c11[o1] += m1 * wi1 * wj1;
    }
  }
  float hist[kCells * kCells * kBins];
  for (int r = 0; r < kCells; ++r)
    for (int c = 0; c < kCells; ++c)
      for (int k = 0; k < kBins; ++k)
        hist[(r * kCells + c) * kBins + k] = padded[r + 1][c + 1][k];
  // Lowe's normalisation: unit length, clip at 0.2, unit length again.
  float norm = 0;
  for (float h : hist) norm += h * h;
  const float clip = 0.2f * std::sqrt(norm);
  float norm2 = 0;
  for (float& h : hist) {
    h = std::min(h, clip);
    norm2 += h * h;
  }
  // Scaled like OpenCV's SIFT (unit length x 512, saturated to 8 bits).
  const float scale = norm2 > 0 ? 512.0f / std::sqrt(norm2) : 0.0f;
  for (int k = 0; k < kGridDescriptorBytes; ++k)
    out[k] = static_cast<std::uint8_t>(std::min(255.0f, hist[k] * scale + 0.5f));
}

}  // namespace loom
