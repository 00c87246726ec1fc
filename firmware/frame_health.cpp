// See frame_health.hpp.
#include "firmware/frame_health.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>

namespace loom::fw {

const char* to_string(FrameVerdict verdict) {
  switch (verdict) {
    case FrameVerdict::kUsable: return "usable";
    case FrameVerdict::kDark: return "dark";
    case FrameVerdict::kSaturated: return "saturated";
    case FrameVerdict::kGarbled: return "garbled";
    case FrameVerdict::kWrongSize: return "wrong_size";
  }
  return "?";
}

FrameStats measure_frame(const GreyImageView& image, int sample_step_px) {
  FrameStats s;
  if (image.data == nullptr || image.width_px <= 0 || image.height_px <= 0) return s;
  const int step = std::max(1, sample_step_px);
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a 64-bit offset basis
  double sum = 0.0, sum_sq = 0.0, diff_sum = 0.0;
  long samples = 0, diffs = 0;
  for (int y = 0; y < image.height_px; ++y) {
    const std::uint8_t* row = image.row(y);
    // FNV-1a over 8-byte words, the tail byte by byte: one multiply per 8
    // pixels instead of per pixel (the multiply chain is the cost of a
    // whole-frame pass). Multiplying by the odd prime is invertible, so two
    // frames one pixel apart still hash apart.
    int i = 0;
    for (; i + 8 <= image.width_px; i += 8) {
      std::uint64_t word;
      std::memcpy(&word, row + i, sizeof word);
      hash ^= word;
      hash *= 1099511628211ull;  // FNV prime
    }
    for (; i < image.width_px; ++i) {
      hash ^= row[i];
      hash *= 1099511628211ull;
    }
    if (y % step != 0) continue;
    for (int x = 0; x < image.width_px; x += step) {
      const double v = row[x];
      sum += v;
      sum_sq += v * v;
      ++samples;
      if (x + 1 < image.width_px) {
        diff_sum += std::abs(int(row[x + 1]) - int(row[x]));
        ++diffs;
      }
    }
  }
  s.hash = hash;
  s.mean_grey = sum / double(samples);
  s.contrast_grey = std::sqrt(std::max(0.0, sum_sq / double(samples) - s.mean_grey * s.mean_grey));
  s.neighbour_diff_grey = diffs > 0 ? diff_sum / double(diffs) : 0.0;
  return s;
}

FrameVerdict classify_frame(const FrameStats& stats, const FrameHealthConfig& config) {
  if (stats.neighbour_diff_grey > config.garbled_neighbour_diff_grey) return FrameVerdict::kGarbled;
  const bool flat = stats.contrast_grey < config.min_contrast_grey;
  if (flat && stats.mean_grey < config.dark_mean_max_grey) return FrameVerdict::kDark;
  if (flat && stats.mean_grey > config.saturated_mean_min_grey) return FrameVerdict::kSaturated;
  return FrameVerdict::kUsable;
}

}  // namespace loom::fw
