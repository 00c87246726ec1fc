// See dog_detector.hpp (seed 000, section 3.1; Lowe's detector as OpenCV
// 4.6's cv::SIFT runs it, octave -1's blurs split between the input's
// sampling and the doubled grid).
#include "algo/expansion/dog_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "algo/expansion/dog_detector_constants.hpp"
#include "algo/expansion/fast_atan2.hpp"
#include "core/math_constants.hpp"

namespace loom {

namespace {

using namespace dog;


int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}

// OpenCV's kernel size for a float image: 4 sigma each side, odd.
int kernel_radius(double sigma) {
  const int size = static_cast<int>(std::lrint(sigma * 8.0 + 1.0)) | 1;
  return (size - 1) / 2;
}

// Normalised Gaussian taps 0..radius (one side), as getGaussianKernel.
void gaussian_taps(double sigma, int radius, float* taps) {
  double w[64];
  double sum = 0;
  for (int k = 0; k <= radius; ++k) {
    w[k] = std::exp(-double(k * k) / (2.0 * sigma * sigma));
    sum += k == 0 ? w[k] : 2.0 * w[k];
  }
  for (int k = 0; k <= radius; ++k) taps[k] = static_cast<float>(w[k] / sum);
}

// d[i] = sum over k of c[k] x rows[k][i], i < n: the inner loop of every
// separable pass here (a tap's row is a row of the image or the row
// itself shifted by the tap). Up to six taps per sweep over d (as evenly
// as the count allows), so that d is loaded and stored once per sweep;
// each sweep a vector loop.
template <int G>
void sweep(float* __restrict d, const float* const* rows, const float* c, int n, bool first) {
  const float* __restrict r[G];
  float w[G];
  for (int g = 0; g < G; ++g) {
    r[g] = rows[g];
    w[g] = c[g];
  }
  if (first) {
    for (int i = 0; i < n; ++i) {
      float sum = w[0] * r[0][i];
      for (int g = 1; g < G; ++g) sum += w[g] * r[g][i];
      d[i] = sum;
    }
  } else {
    for (int i = 0; i < n; ++i) {
      float sum = w[0] * r[0][i];
      for (int g = 1; g < G; ++g) sum += w[g] * r[g][i];
      d[i] += sum;
    }
  }
}

void weighted_rows(float* __restrict d, const float* const* rows, const float* c, int count, int n) {
  constexpr int kMaxSweep = 6;
  const int sweeps = (count + kMaxSweep - 1) / kMaxSweep;
  for (int k = 0, s = 0; k < count; ++s) {
    const int g = (count - k + (sweeps - s) - 1) / (sweeps - s);  // the rest spread evenly over the sweeps left
    switch (g) {
      case 1: sweep<1>(d, rows + k, c + k, n, k == 0); break;
      case 2: sweep<2>(d, rows + k, c + k, n, k == 0); break;
      case 3: sweep<3>(d, rows + k, c + k, n, k == 0); break;
      case 4: sweep<4>(d, rows + k, c + k, n, k == 0); break;
      case 5: sweep<5>(d, rows + k, c + k, n, k == 0); break;
      default: sweep<6>(d, rows + k, c + k, n, k == 0); break;
    }
    k += g;
  }
}


// Total order for the strongest-first choice (response, then position,
// size and angle), so that it does not depend on the scan order of ties.
bool stronger(const DogKeypoint& a, const DogKeypoint& b) {
  if (a.response != b.response) return a.response > b.response;
  if (a.y_px != b.y_px) return a.y_px < b.y_px;
  if (a.x_px != b.x_px) return a.x_px < b.x_px;
  if (a.size_px != b.size_px) return a.size_px < b.size_px;
  return a.angle_deg < b.angle_deg;
}

}  // namespace

std::size_t DogDetector::storage_floats(int width_px, int height_px, const DogConfig& config) {
  const int layers = std::clamp(config.layers_per_octave, 1, kMaxLayers);
  const std::size_t w = std::size_t(std::max(width_px, 1)), h = std::size_t(std::max(height_px, 1));
  const std::size_t doubled = 4 * w * h;
  // Octave -1's planes on the doubled grid (layers + 3 Gaussians, layers +
  // 2 DoGs, the intermediate), two at the input's sampling, one padded row,
  // the doubling's tap records per output column and row.
  return doubled * std::size_t(2 * layers + 6) + 2 * w * h + 2 * std::max(w, h) + 2 * kMaxKernelRadius + 2 +
         std::size_t(kMaxTapSets) * 2 * (w + h) * std::size_t(kTapRecord);
}

std::size_t DogDetector::candidate_storage(int max_keypoints) {
  return std::size_t(std::clamp(max_keypoints * 8, 64, kMaxCandidates));
}

bool DogDetector::init(const DogConfig& config, int max_width_px, int max_height_px, Span<float> storage,
                       Span<DogKeypoint> candidates) {
  ready_ = false;
  config_ = config;
  layers_ = std::clamp(config.layers_per_octave, 1, kMaxLayers);
  max_w_ = max_width_px;
  max_h_ = max_height_px;
  const double t0 = std::sqrt(config_.base_sigma * config_.base_sigma -
                              4.0 * config_.input_sigma * config_.input_sigma);
  if (max_w_ <= 0 || max_h_ <= 0 || candidates.empty() || !(config_.doubled_sigma_px >= 0.0) ||
      !(config_.doubled_sigma_px <= t0 + 1e-3) || storage.size() < storage_floats(max_w_, max_h_, config_))
    return false;
  // The layers blurred whole on the doubled grid must fit its kernel, and
  // their b's and the rest's must fit the tap sets.
  if (config_.exact_layers < 0 || config_.exact_layers > kMaxTapSets - 1) return false;
  const double k = std::pow(2.0, 1.0 / layers_);
  for (int i = 0; i < std::min(config_.exact_layers, layers_ + 3); ++i) {
    const double s = config_.base_sigma * std::pow(k, i);
    if (kernel_radius(std::sqrt(s * s - 4.0 * config_.input_sigma * config_.input_sigma)) > kMaxDoubledRadius)
      return false;
  }
  const std::size_t w = std::size_t(max_w_), h = std::size_t(max_h_), doubled = 4 * w * h;
  float* p = storage.data();
  for (int i = 0; i < layers_ + 3; ++i, p += doubled) gauss_[i] = p;
  for (int i = 0; i < layers_ + 2; ++i, p += doubled) dog_[i] = p;
  tmp_ = p;
  p += doubled;
  native_[0] = p;
  p += w * h;
  native_[1] = p;
  p += w * h;
  row_ = p;
  p += 2 * std::max(w, h) + 2 * kMaxKernelRadius + 2;
  for (TapSet& set : tap_sets_) {
    set = TapSet{};
    set.col = p;
    p += 2 * w * std::size_t(kTapRecord);
    set.row = p;
    p += 2 * h * std::size_t(kTapRecord);
  }
  candidates_ = candidates;
  // The doubling's taps of every layer for the largest size, built here
  // (init) rather than on the first frame.
  for (int i = 0; i < layers_ + 3; ++i)
    if (taps_for(layer_doubled_sigma(i), max_w_, max_h_) == nullptr) return false;
  ready_ = true;
  return true;
}

// b_i (px of the doubled grid): t_i for the first exact_layers, then
// doubled_sigma_px (header comment).
double DogDetector::layer_doubled_sigma(int i) const {
  const double input2 = 4.0 * config_.input_sigma * config_.input_sigma;
  const double s = config_.base_sigma * std::pow(std::pow(2.0, 1.0 / layers_), i);
  const double t = std::sqrt(std::max(s * s - input2, 0.0));
  const double t0 = std::sqrt(std::max(config_.base_sigma * config_.base_sigma - input2, 0.0));
  return i < config_.exact_layers ? t : std::min(config_.doubled_sigma_px, t0);
}

// Separable Gaussian of `sigma` cut at 4 sigma, reflect-101 borders: as
// cv::GaussianBlur on a float image. `src` and `dst` may be the same.
void DogDetector::blur(const float* src, float* dst, int w, int h, double sigma) {
  float kernel[kMaxKernelRadius + 1] = {};
  const int radius = std::min(kernel_radius(sigma), kMaxKernelRadius);
  gaussian_taps(sigma, radius, kernel);
  // The taps as rows: the centre, then each pair (-k, +k) as two rows of one weight.
  float coeff[2 * kMaxKernelRadius + 1];
  const float* rows[2 * kMaxKernelRadius + 1];
  const int taps = 2 * radius + 1;
  coeff[0] = kernel[0];
  for (int k = 1; k <= radius; ++k) coeff[2 * k - 1] = coeff[2 * k] = kernel[k];
  // Horizontal: each row padded by reflection into row_, then weighted.
  for (int y = 0; y < h; ++y) {
    const float* s = src + std::size_t(y) * std::size_t(w);
    std::copy(s, s + w, row_ + radius);
    for (int k = 1; k <= radius; ++k) {
      row_[radius - k] = s[reflect101(-k, w)];
      row_[radius + w - 1 + k] = s[reflect101(w - 1 + k, w)];
    }
    const float* centre = row_ + radius;
    rows[0] = centre;
    for (int k = 1; k <= radius; ++k) {
      rows[2 * k - 1] = centre - k;
      rows[2 * k] = centre + k;
    }
    weighted_rows(tmp_ + std::size_t(y) * std::size_t(w), rows, coeff, taps, w);
  }
  // Vertical: rows weighted and summed, the inner loop along the row.
  for (int y = 0; y < h; ++y) {
    rows[0] = tmp_ + std::size_t(y) * std::size_t(w);
    for (int k = 1; k <= radius; ++k) {
      rows[2 * k - 1] = tmp_ + std::size_t(reflect101(y - k, h)) * std::size_t(w);
      rows[2 * k] = tmp_ + std::size_t(reflect101(y + k, h)) * std::size_t(w);
    }
    weighted_rows(dst + std::size_t(y) * std::size_t(w), rows, coeff, taps, w);
  }
}

// For each of the 2 n outputs along one axis of the doubled grid, the
// input samples it is made of: cv::resize's INTER_LINEAR doubling (output
// m reads input m / 2 - 1/4, replicated at the ends), then b's Gaussian on
// the doubled grid with reflect-101 borders (cv::GaussianBlur's), composed
// into one short filter on the input: the doubling's zeros are never
// multiplied. Record: the first input index, then kDoubledTaps weights.
void DogDetector::build_taps(int n, double sigma, float* taps, Phases* phases) const {
  float kernel[kMaxDoubledRadius + 1] = {1.0f};
  const int radius = sigma > 0 ? std::min(kernel_radius(sigma), kMaxDoubledRadius) : 0;
  if (radius > 0) gaussian_taps(sigma, radius, kernel);
  for (int m = 0; m < 2 * n; ++m) {
    float acc[kDoubledTaps + kMaxDoubledRadius + 4] = {};
    int lo = n, hi = -1;
    int idx[2 * (2 * kMaxDoubledRadius + 1)];
    float wt[2 * (2 * kMaxDoubledRadius + 1)];
    int count = 0;
    for (int k = -radius; k <= radius; ++k) {
      const int mm = reflect101(m + k, 2 * n);
      const float g = kernel[std::abs(k)];
      const float pos = 0.5f * float(mm) - 0.25f;
      int j = static_cast<int>(std::floor(pos));
      float f = pos - float(j);
      if (j < 0) {
        j = 0;
        f = 0;
      }
      if (j >= n - 1) {
        j = n - 1;
        f = 0;
      }
      idx[count] = j;
      wt[count++] = g * (1.0f - f);
      if (f > 0) {
        idx[count] = j + 1;
        wt[count++] = g * f;
      }
    }
    for (int i = 0; i < count; ++i) {
      lo = std::min(lo, idx[i]);
      hi = std::max(hi, idx[i]);
    }
    // The window starts early enough to stay inside the input.
    lo = std::max(0, std::min(lo, n - kDoubledTaps));
    for (int i = 0; i < count; ++i) acc[idx[i] - lo] += wt[i];
    float* rec = taps + std::size_t(m) * kTapRecord;
    rec[0] = float(lo);
    rec[1] = float(std::min(hi - lo + 1, kDoubledTaps));
    for (int t = 0; t < kDoubledTaps; ++t) rec[2 + t] = acc[t];
  }
  // The interior: outputs whose records are the middle's, shifted.
  const int mid = n / 2;
  auto same = [&](int i, int parity) {
    const float* a = taps + std::size_t(2 * i + parity) * kTapRecord;
    const float* b = taps + std::size_t(2 * mid + parity) * kTapRecord;
    if (int(a[0]) - i != int(b[0]) - mid || a[1] != b[1]) return false;
    for (int t = 0; t < kDoubledTaps; ++t)
      if (a[2 + t] != b[2 + t]) return false;
    return true;
  };
  int begin = mid, end = mid;
  while (begin > 0 && same(begin - 1, 0) && same(begin - 1, 1)) --begin;
  while (end < n && 2 * end + 1 < 2 * n && same(end, 0) && same(end, 1)) ++end;
  phases->begin = begin;
  phases->end = end;
  for (int parity = 0; parity < 2; ++parity) {
    const float* b = taps + std::size_t(2 * mid + parity) * kTapRecord;
    phases->offset[parity] = int(b[0]) - mid;
    phases->count[parity] = int(b[1]);
    for (int t = 0; t < kDoubledTaps; ++t) phases->weight[parity][t] = b[2 + t];
  }
}

// dst (2w x 2h) = G(b) * U(src): the doubling and b's blur (build_taps)
// as one separable filter of the input.
void DogDetector::upsample_blur(const TapSet& set, const float* src, float* dst, int w, int h) {
  const int W = 2 * w;
  const float* col_taps_ = set.col;
  const float* row_taps_ = set.row;
  // Horizontal: h rows of the input to h rows of 2 w; the interior by
  // parity (each a vector loop along the row into row_, then interleaved),
  // the few outputs near the ends from their records.
  const Phases& ph = set.col_phases;
  float* __restrict even = row_;
  float* __restrict odd = row_ + w;
  for (int y = 0; y < h; ++y) {
    const float* s = src + std::size_t(y) * std::size_t(w);
    float* __restrict t = tmp_ + std::size_t(y) * std::size_t(W);
    auto from_record = [&](int m) {
      const float* rec = col_taps_ + std::size_t(m) * kTapRecord;
      const float* in = s + static_cast<int>(rec[0]);
      const int count = static_cast<int>(rec[1]);
      float sum = 0;
      for (int k = 0; k < count; ++k) sum += rec[2 + k] * in[k];
      t[m] = sum;
    };
    for (int m = 0; m < 2 * ph.begin; ++m) from_record(m);
    for (int m = 2 * ph.end; m < W; ++m) from_record(m);
    const int n = ph.end - ph.begin;
    for (int parity = 0; parity < 2; ++parity) {
      const float* in = s + ph.begin + ph.offset[parity];
      const float* rows[kDoubledTaps];
      for (int k = 0; k < ph.count[parity]; ++k) rows[k] = in + k;
      weighted_rows(parity == 0 ? even : odd, rows, ph.weight[parity], ph.count[parity], n);
    }
    float* __restrict interior = t + 2 * ph.begin;
    for (int i = 0; i < n; ++i) {
      interior[2 * i] = even[i];
      interior[2 * i + 1] = odd[i];
    }
  }
  // Vertical: each output row a weighted sum of the rows read.
  for (int m = 0; m < 2 * h; ++m) {
    const float* rec = row_taps_ + std::size_t(m) * kTapRecord;
    const int lo = static_cast<int>(rec[0]), count = static_cast<int>(rec[1]);
    const float* rows[kDoubledTaps];
    for (int k = 0; k < count; ++k) rows[k] = tmp_ + std::size_t(lo + k) * std::size_t(W);
    weighted_rows(dst + std::size_t(m) * std::size_t(W), rows, rec + 2, count, W);
  }
}

// The doubling's taps for b at this size: built once, kept while the
// size is the same (a detector sees one ROI size).
const DogDetector::TapSet* DogDetector::taps_for(double b, int w, int h) {
  for (TapSet& set : tap_sets_)
    if (set.b == b && set.w == w && set.h == h) return &set;
  for (TapSet& set : tap_sets_)
    if (set.w != w || set.h != h || set.b < 0) {
      build_taps(w, b, set.col, &set.col_phases);
      Phases unused;
      build_taps(h, b, set.row, &unused);
      set.b = b;
      set.w = w;
      set.h = h;
      // The sets of another size are stale.
      for (TapSet& other : tap_sets_)
        if (other.w != w || other.h != h) other.b = -1;
      return &set;
    }
  return nullptr;
}


int DogDetector::detect(const GreyImageView& image, Span<DogKeypoint> out, int* found) {
  candidate_count_ = 0;
  found_ = 0;
  if (found != nullptr) *found = 0;
  const int w = image.width_px, h = image.height_px;
  if (!ready_ || !image.valid() || w > max_w_ || h > max_h_ || w < kDoubledTaps || h < kDoubledTaps) return 0;
  float* in = native_[0];
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* s = image.row(y);
    float* d = in + std::size_t(y) * std::size_t(w);
    for (int x = 0; x < w; ++x) d[x] = float(s[x]);
  }
  // Octave -1: layer i's total sigma t_i (px of the doubled grid, over
  // the doubled input), split as (2 a_i)^2 + b_i^2 = t_i^2 (header
  // comment): b_i = t_i (all of it on the doubled grid) for the first
  // exact_layers, b_i = doubled_sigma_px after them.
  const double k = std::pow(2.0, 1.0 / layers_);
  const double input2 = 4.0 * config_.input_sigma * config_.input_sigma;
  double previous_a = 0;
  int src = 0;  // native_[src] holds the input blurred by previous_a
  for (int i = 0; i < layers_ + 3; ++i) {
    const double s = config_.base_sigma * std::pow(k, i);
    const double t = std::sqrt(std::max(s * s - input2, 0.0));
    const double b = layer_doubled_sigma(i);
    const double a = 0.5 * std::sqrt(std::max(t * t - b * b, 0.0));
    if (a > previous_a + 1e-6) {
      const double step = std::sqrt(a * a - previous_a * previous_a);
      blur(native_[src], native_[1 - src], w, h, step);
      src = 1 - src;
      previous_a = a;
    }
    const TapSet* set = taps_for(b, w, h);
    if (set == nullptr) return 0;
    upsample_blur(*set, native_[src], gauss_[i], w, h);
  }

  // OpenCV's octave count for the doubled input: round(log2(min side) - 2) + 1.
  int ow = 2 * w, oh = 2 * h;
  const int octaves = static_cast<int>(std::lrint(std::log(double(std::min(ow, oh))) / std::log(2.0) - 2.0)) + 1;
  for (int o = 0; o < octaves && ow > 2 * kBorder && oh > 2 * kBorder; ++o) {
    const int octave = o - 1;
    if (o > 0) {
      // The base: every 2nd sample of the previous octave's layer of twice
      // its base sigma (cv::resize INTER_NEAREST to half the size).
      const int pw = ow, nw = ow / 2, nh = oh / 2;
      const float* top = gauss_[layers_];
      for (int y = 0; y < nh; ++y)
        for (int x = 0; x < nw; ++x)
          gauss_[0][std::size_t(y) * std::size_t(nw) + std::size_t(x)] =
              top[std::size_t(2 * y) * std::size_t(pw) + std::size_t(2 * x)];
      ow = nw;
      oh = nh;
      if (ow <= 2 * kBorder || oh <= 2 * kBorder) break;
      for (int i = 1; i < layers_ + 3; ++i) {
        const double prev = config_.base_sigma * std::pow(k, i - 1), total = prev * k;
        blur(gauss_[i - 1], gauss_[i], ow, oh, std::sqrt(total * total - prev * prev));
      }
    }
    find_extrema(octave, ow, oh);
  }

  // Exact duplicates (two extrema refined to the same point) removed, as
  // cv::SIFT's removeDuplicatedSorted; then the strongest.
  DogKeypoint* first = candidates_.data();
  std::sort(first, first + candidate_count_, [](const DogKeypoint& a, const DogKeypoint& b) {
    if (a.x_px != b.x_px) return a.x_px < b.x_px;
    if (a.y_px != b.y_px) return a.y_px < b.y_px;
    if (a.size_px != b.size_px) return a.size_px > b.size_px;
    return a.angle_deg < b.angle_deg;
  });
  int unique = 0;
  for (int i = 0; i < candidate_count_; ++i) {
    const DogKeypoint& c = first[i];
    if (unique > 0) {
      const DogKeypoint& u = first[unique - 1];
      if (u.x_px == c.x_px && u.y_px == c.y_px && u.size_px == c.size_px && u.angle_deg == c.angle_deg) continue;
    }
    first[unique++] = c;
  }
  found_ -= candidate_count_ - unique;
  candidate_count_ = unique;
  if (found != nullptr) *found = found_;
  const int keep = std::min<int>(candidate_count_, static_cast<int>(out.size()));
  std::partial_sort(first, first + keep, first + candidate_count_, stronger);
  for (int i = 0; i < keep; ++i) out[std::size_t(i)] = first[i];
  return keep;
}

}  // namespace loom
