// See dog_detector.hpp (seed 000, section 3.1): the extrema over the DoG
// layers, their refinement, the contrast and edge tests and the
// orientations, as OpenCV 4.6's cv::SIFT runs them (its findScaleSpaceExtrema,
// adjustLocalExtrema and calcOrientationHist). The scale space is in
// dog_detector.cpp.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "algo/expansion/dog_detector.hpp"
#include "algo/expansion/dog_detector_constants.hpp"
#include "algo/expansion/fast_atan2.hpp"
#include "core/math_constants.hpp"

namespace loom {

namespace {

using namespace dog;

// mx, mn = the pointwise maximum and minimum of three rows.
void pointwise_extremes(const float* __restrict a, const float* __restrict b, const float* __restrict c,
                        float* __restrict mx, float* __restrict mn, int n) {
  for (int x = 0; x < n; ++x) {
    const float ab_max = a[x] > b[x] ? a[x] : b[x], ab_min = a[x] < b[x] ? a[x] : b[x];
    mx[x] = ab_max > c[x] ? ab_max : c[x];
    mn[x] = ab_min < c[x] ? ab_min : c[x];
  }
}

// hx, hn at x = the extremes of mx, mn over x - 1, x, x + 1 (1 <= x < n - 1).
void neighbour_extremes(const float* __restrict mx, const float* __restrict mn, float* __restrict hx,
                        float* __restrict hn, int n) {
  for (int x = 1; x + 1 < n; ++x) {
    const float lmax = mx[x - 1] > mx[x] ? mx[x - 1] : mx[x], lmin = mn[x - 1] < mn[x] ? mn[x - 1] : mn[x];
    hx[x] = lmax > mx[x + 1] ? lmax : mx[x + 1];
    hn[x] = lmin < mn[x + 1] ? lmin : mn[x + 1];
  }
}

// One row of an orientation histogram's samples (cv::SIFT's convention:
// dx = right - left, dy = above - below, angles in [0, 360)): the
// Gaussian-weighted magnitude and the bin of each. `row` points at the
// first sample, `above` and `below` at the same column one row up and
// down; wx per column, wy for the row.
void gradient_bins(const float* __restrict row, const float* __restrict above, const float* __restrict below,
                   const float* __restrict wx, float wy, int n, float* __restrict magnitude, int* __restrict bins) {
  constexpr float kBinsPerRad = kOriBins / (2.0f * kPi_f);
  for (int j = 0; j < n; ++j) {
    const float gx = row[j + 1] - row[j - 1];
    const float gy = above[j] - below[j];
    // fast_atan2 (0.3 deg at most) against bins of 10 deg, as OpenCV's fastAtan2.
    float ori = fast_atan2(gy, gx) * kBinsPerRad;
    ori = ori < 0 ? ori + float(kOriBins) : ori;
    int bin = static_cast<int>(ori + 0.5f);
    bin = bin >= kOriBins ? bin - kOriBins : bin;
    bins[j] = bin;
    magnitude[j] = wy * wx[j] * std::sqrt(gx * gx + gy * gy);
  }
}

// The DoG's value and its first and second differences at (r, c) of a
// layer, between the layers below and above, for an image in [0, 1].
struct Derivatives {
  float value, dx, dy, ds, dxx, dyy, dss, dxy, dxs, dys;
};

Derivatives derivatives(const float* prev, const float* img, const float* next, int w, int r, int c) {
  auto at = [w, r, c](const float* p, int dy, int dx) {
    return p[std::size_t(r + dy) * std::size_t(w) + std::size_t(c + dx)];
  };
  const float first = kImgScale * 0.5f, second = kImgScale, cross = kImgScale * 0.25f;
  const float v2 = at(img, 0, 0) * 2.0f;
  Derivatives d;
  d.value = at(img, 0, 0) * kImgScale;
  d.dx = (at(img, 0, 1) - at(img, 0, -1)) * first;
  d.dy = (at(img, 1, 0) - at(img, -1, 0)) * first;
  d.ds = (at(next, 0, 0) - at(prev, 0, 0)) * first;
  d.dxx = (at(img, 0, 1) + at(img, 0, -1) - v2) * second;
  d.dyy = (at(img, 1, 0) + at(img, -1, 0) - v2) * second;
  d.dss = (at(next, 0, 0) + at(prev, 0, 0) - v2) * second;
  d.dxy = (at(img, 1, 1) - at(img, 1, -1) - at(img, -1, 1) + at(img, -1, -1)) * cross;
  d.dxs = (at(next, 0, 1) - at(next, 0, -1) - at(prev, 0, 1) + at(prev, 0, -1)) * cross;
  d.dys = (at(next, 1, 0) - at(next, -1, 0) - at(prev, 1, 0) + at(prev, -1, 0)) * cross;
  return d;
}

}  // namespace

void DogDetector::add_keypoints(int octave, int layer, int c, int r, int w, int h) {
  const int layers = layers_;
  float xi = 0, xr = 0, xc = 0;
  int i = 0;
  // Quadratic refinement in x, y and scale (Lowe's Eq. 3; OpenCV's adjustLocalExtrema).
  for (; i < kMaxInterpSteps; ++i) {
    const Derivatives g = derivatives(dog_[layer - 1], dog_[layer], dog_[layer + 1], w, r, c);
    // Solve H X = dD by Cramer's rule (H symmetric); a singular H has no extremum to refine to.
    const double a = g.dxx, b = g.dxy, cc = g.dxs, d = g.dyy, e = g.dys, f = g.dss;
    const double det = a * (d * f - e * e) - b * (b * f - e * cc) + cc * (b * e - d * cc);
    if (!(std::fabs(det) > 1e-30)) return;
    const double X0 = (g.dx * (d * f - e * e) - b * (g.dy * f - e * g.ds) + cc * (g.dy * e - d * g.ds)) / det;
    const double X1 = (a * (g.dy * f - e * g.ds) - g.dx * (b * f - e * cc) + cc * (b * g.ds - g.dy * cc)) / det;
    const double X2 = (a * (d * g.ds - g.dy * e) - b * (b * g.ds - g.dy * cc) + g.dx * (b * e - d * cc)) / det;
    xc = static_cast<float>(-X0);
    xr = static_cast<float>(-X1);
    xi = static_cast<float>(-X2);
    if (std::fabs(xi) < 0.5f && std::fabs(xr) < 0.5f && std::fabs(xc) < 0.5f) break;
    if (std::fabs(xi) > 1e6f || std::fabs(xr) > 1e6f || std::fabs(xc) > 1e6f) return;
    c += static_cast<int>(std::lrint(xc));
    r += static_cast<int>(std::lrint(xr));
    layer += static_cast<int>(std::lrint(xi));
    if (layer < 1 || layer > layers || c < kBorder || c >= w - kBorder || r < kBorder || r >= h - kBorder) return;
  }
  if (i >= kMaxInterpSteps) return;
  // Contrast of the interpolated extremum, and the edge test on the 2 x 2 Hessian.
  const Derivatives dv = derivatives(dog_[layer - 1], dog_[layer], dog_[layer + 1], w, r, c);
  const float contrast = dv.value + 0.5f * (dv.dx * xc + dv.dy * xr + dv.ds * xi);
  if (std::fabs(contrast) * float(layers) < float(config_.contrast_threshold)) return;
  const float tr = dv.dxx + dv.dyy, det2 = dv.dxx * dv.dyy - dv.dxy * dv.dxy;
  const float edge = float(config_.edge_threshold);
  if (det2 <= 0 || tr * tr * edge >= (edge + 1) * (edge + 1) * det2) return;

  // The keypoint's sigma in octave pixels; its orientations (Lowe's
  // section 5) from the Gaussian layer of its scale.
  const float scale_octave = static_cast<float>(config_.base_sigma * std::pow(2.0, double(layer + xi) / layers));
  const int radius = static_cast<int>(std::lrint(kOriRadius * scale_octave));
  const float weight_scale = -1.0f / (2.0f * (kOriSigmaFactor * scale_octave) * (kOriSigmaFactor * scale_octave));
  // The Gaussian weight is separable: one exp per row and per column.
  float weight[2 * kMaxOriRadius + 1];
  const int rad = std::min(radius, kMaxOriRadius);
  for (int q = -rad; q <= rad; ++q) weight[q + rad] = std::exp(float(q * q) * weight_scale);
  float raw[kOriBins + 4] = {};
  float* hist = raw + 2;
  const float* g = gauss_[layer];
  // Per row: the gradients, their weighted magnitudes and bins in vector
  // loops (gradient_bins), then the histogram's scattered adds.
  const int x0 = std::max(c - rad, 1), x1 = std::min(c + rad, w - 2);
  float magnitude[2 * kMaxOriRadius + 1];
  int bins[2 * kMaxOriRadius + 1];
  for (int dy_i = -rad; dy_i <= rad; ++dy_i) {
    const int y = r + dy_i;
    if (y <= 0 || y >= h - 1 || x1 < x0) continue;
    const float* row = g + std::size_t(y) * std::size_t(w);
    gradient_bins(row + x0, row + x0 - w, row + x0 + w, weight + (x0 - c + rad), weight[dy_i + rad], x1 - x0 + 1,
                  magnitude, bins);
    for (int j = 0; j <= x1 - x0; ++j) hist[bins[j]] += magnitude[j];
  }
  hist[-1] = hist[kOriBins - 1];
  hist[-2] = hist[kOriBins - 2];
  hist[kOriBins] = hist[0];
  hist[kOriBins + 1] = hist[1];
  float smooth[kOriBins];
  float peak = 0;
  for (int j = 0; j < kOriBins; ++j) {
    smooth[j] = (hist[j - 2] + hist[j + 2]) * (1.0f / 16) + (hist[j - 1] + hist[j + 1]) * (4.0f / 16) +
                hist[j] * (6.0f / 16);
    peak = std::max(peak, smooth[j]);
  }
  const float threshold = peak * kOriPeakRatio;
  const float step = std::ldexp(1.0f, octave);  // input pixels per octave pixel
  for (int j = 0; j < kOriBins; ++j) {
    const int l = j > 0 ? j - 1 : kOriBins - 1, rr = j < kOriBins - 1 ? j + 1 : 0;
    if (!(smooth[j] > smooth[l] && smooth[j] > smooth[rr] && smooth[j] >= threshold)) continue;
    float bin = float(j) + 0.5f * (smooth[l] - smooth[rr]) / (smooth[l] - 2 * smooth[j] + smooth[rr]);
    bin = bin < 0 ? kOriBins + bin : bin >= kOriBins ? bin - kOriBins : bin;
    ++found_;  // one keypoint an orientation, as cv::SIFT's
    if (std::size_t(candidate_count_) >= candidates_.size()) continue;  // counted in found_, not kept
    DogKeypoint& k = candidates_[std::size_t(candidate_count_++)];
    k.x_px = (float(c) + xc) * step;
    k.y_px = (float(r) + xr) * step;
    k.size_px = 2.0f * scale_octave * step;
    float angle = 360.0f - bin * (360.0f / kOriBins);
    if (std::fabs(angle - 360.0f) < 1.1920929e-7f) angle = 0.0f;
    k.angle_deg = angle;
    k.response = std::fabs(contrast);
    k.octave = octave;
  }
}

void DogDetector::find_extrema(int octave, int w, int h) {
  const std::size_t n = std::size_t(w) * std::size_t(h);
  for (int i = 0; i < layers_ + 2; ++i) {
    const float* __restrict a = gauss_[i + 1];
    const float* __restrict b = gauss_[i];
    float* __restrict d = dog_[i];
    for (std::size_t p = 0; p < n; ++p) d[p] = a[p] - b[p];
  }
  // Extrema over the 26 neighbours (ties count, as OpenCV's), above
  // cv::SIFT's pre-test: floor(0.5 x contrast / layers x 255) grey levels,
  // an integer (0 at the default contrast). The maximum of the 27 samples
  // is the 3 x 3 maximum of the three layers' pointwise maximum, so the
  // test is three vector passes per row (the pointwise and horizontal
  // maximum and minimum, then the vertical ones against the centre),
  // exactly cv::SIFT's comparisons in another order.
  const float pre = std::floor(static_cast<float>(0.5 * config_.contrast_threshold / layers_ * 255.0));
  // Row buffers in tmp_ (free between blurs): 3 rows of horizontal maxima,
  // 3 of minima, the pointwise maximum and minimum of one row, one row of flags.
  float* hmax[3] = {tmp_, tmp_ + w, tmp_ + 2 * std::size_t(w)};
  float* hmin[3] = {tmp_ + 3 * std::size_t(w), tmp_ + 4 * std::size_t(w), tmp_ + 5 * std::size_t(w)};
  float* const pmax = tmp_ + 6 * std::size_t(w);
  float* const pmin = tmp_ + 7 * std::size_t(w);
  auto* flags = reinterpret_cast<std::uint8_t*>(tmp_ + 8 * std::size_t(w));
  for (int layer = 1; layer <= layers_; ++layer) {
    const float* cur = dog_[layer];
    const float* prv = dog_[layer - 1];
    const float* nxt = dog_[layer + 1];
    auto horizontal = [&](int y) {
      const std::size_t row = std::size_t(y) * std::size_t(w);
      pointwise_extremes(prv + row, cur + row, nxt + row, pmax, pmin, w);
      neighbour_extremes(pmax, pmin, hmax[y % 3], hmin[y % 3], w);
    };
    for (int y = kBorder - 1; y < kBorder + 1; ++y) horizontal(y);
    for (int y = kBorder; y < h - kBorder; ++y) {
      horizontal(y + 1);
      const float* __restrict v = cur + std::size_t(y) * std::size_t(w);
      const float* __restrict m0 = hmax[(y + 2) % 3];
      const float* __restrict m1 = hmax[y % 3];
      const float* __restrict m2 = hmax[(y + 1) % 3];
      const float* __restrict n0 = hmin[(y + 2) % 3];
      const float* __restrict n1 = hmin[y % 3];
      const float* __restrict n2 = hmin[(y + 1) % 3];
      for (int x = kBorder; x < w - kBorder; ++x) {
        const float vx = v[x];
        const float m01 = m0[x] > m1[x] ? m0[x] : m1[x], n01 = n0[x] < n1[x] ? n0[x] : n1[x];
        const float m = m01 > m2[x] ? m01 : m2[x], mn = n01 < n2[x] ? n01 : n2[x];
        const bool is_max = vx > pre && vx >= m;
        const bool is_min = vx < -pre && vx <= mn;
        flags[x] = static_cast<std::uint8_t>(is_max | is_min);
      }
      // Most of a row is no extremum: 8 flags at a time.
      for (int x = kBorder; x < w - kBorder; ++x) {
        if (x + 8 <= w - kBorder) {
          std::uint64_t eight;
          std::memcpy(&eight, flags + x, sizeof(eight));
          if (eight == 0) {
            x += 7;
            continue;
          }
        }
        if (flags[x] != 0) add_keypoints(octave, layer, x, y, w, h);
      }
    }
  }
}
}  // namespace loom
