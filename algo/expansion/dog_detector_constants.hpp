// Constants of the split-blur SIFT detector (dog_detector.hpp) that its
// scale space (dog_detector.cpp) and its extrema and orientations
// (dog_extrema.cpp) share: cv::SIFT 4.6's own values, by their names there.
#pragma once

namespace loom::dog {

inline constexpr int kBorder = 5;            // SIFT_IMG_BORDER: no extrema nearer the edge
inline constexpr int kMaxInterpSteps = 5;    // SIFT_MAX_INTERP_STEPS
inline constexpr int kOriBins = 36;          // SIFT_ORI_HIST_BINS
inline constexpr float kOriSigmaFactor = 1.5f;                // SIFT_ORI_SIG_FCTR
inline constexpr float kOriRadius = 3.0f * kOriSigmaFactor;   // SIFT_ORI_RADIUS
inline constexpr float kOriPeakRatio = 0.8f;                  // SIFT_ORI_PEAK_RATIO
inline constexpr int kMaxKernelRadius = 31;  // 4 sigma of the largest layer step (3.1 px of an octave at 3 layers), with room
inline constexpr int kMaxDoubledRadius = 20;  // 4 sigma of the largest layer blurred whole on the doubled grid (t_5 = 4.98 px)
// Input samples one doubled-grid output reads after the doubling and b:
// 2 r + 1 doubled taps span r + 1 input pixels, plus the interpolation's neighbour.
inline constexpr int kDoubledTaps = kMaxDoubledRadius + 3;
inline constexpr int kTapRecord = 2 + kDoubledTaps;  // the first input index, the count, then the weights
inline constexpr int kMaxLayers = 5;         // layers + 3 <= 8 planes
inline constexpr int kMaxOriRadius = 64;     // 4.5 sigma of the largest keypoint an octave holds, with room

// The image grey levels 0..255 as floats, as cv::SIFT's float path
// (SIFT_FIXPT_SCALE = 1); derivatives are scaled to an image in [0, 1].
inline constexpr float kImgScale = 1.0f / 255.0f;

}  // namespace loom::dog
