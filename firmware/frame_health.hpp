// Is a camera frame usable at all? Cheap statistics of one frame, taken by
// the detect task before the detector sees it (docs/faults.md, "Symptoms").
// A frame is refused when
//   - it is dark or saturated: its mean grey level is near 0 or 255 AND its
//     contrast (standard deviation) is below min_contrast_grey, i.e. what
//     is left of the scene is at the level of the sensor's noise: no
//     keypoint can be told from the noise (seed 000, section 3.1 needs
//     keypoints to measure expansion);
//   - it is garbled: the mean absolute difference of horizontally adjacent
//     pixels is above garbled_neighbour_diff_grey. A scene seen through
//     optics is spatially correlated (adjacent pixels differ by a few grey
//     levels plus the noise); bytes that are not an image (a torn DMA
//     buffer, a wrong pixel format) differ by ~85 levels on average.
// The frame's 64-bit FNV-1a hash lets the caller see a frame repeated
// byte for byte (a frozen driver): a real sensor's read noise makes two
// captures never identical. Pure: no state, no allocation.
#pragma once
#include <cstdint>

#include "core/image_view.hpp"

namespace loom::fw {

struct FrameHealthConfig {
  double dark_mean_max_grey = 16.0;        // mean below this and no contrast: dark
  double saturated_mean_min_grey = 239.0;  // mean above this and no contrast: saturated
  // Twice a typical sensor noise sigma (1-3 grey levels in the simulated
  // campaign, docs/closed-loop.md): a dark or saturated frame with less
  // spread than this holds nothing but noise.
  double min_contrast_grey = 4.0;
  double garbled_neighbour_diff_grey = 40.0;
  // Statistics on every sample_step_px-th pixel of every sample_step_px-th
  // row (the hash covers every pixel).
  int sample_step_px = 4;
};

enum class FrameVerdict : std::uint8_t { kUsable, kDark, kSaturated, kGarbled, kWrongSize };
const char* to_string(FrameVerdict verdict);

struct FrameStats {
  double mean_grey = 0.0;
  double contrast_grey = 0.0;        // standard deviation of the sampled pixels
  double neighbour_diff_grey = 0.0;  // mean |I(x+1, y) - I(x, y)| on the sampled rows
  std::uint64_t hash = 0;            // FNV-1a over every pixel, row by row, 8 bytes a step
};

// An empty view (no data, no pixels) gives zeros.
FrameStats measure_frame(const GreyImageView& image, int sample_step_px);
FrameVerdict classify_frame(const FrameStats& stats, const FrameHealthConfig& config);

}  // namespace loom::fw
