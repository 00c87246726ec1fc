// Departure from seed 000, section 3.1 (a named option,
// FeatureConfig::sift_descriptor = kGridHistogram): the keypoints are SIFT's
// (position, size and orientation from OpenCV's detector, as in the
// paper), but their descriptors are computed here, on a 16 x 16 grid of
// box-filtered samples laid over the keypoint's window (6 x its size,
// turned by its orientation), as 4 x 4 cells of 8-bin gradient-orientation
// histograms: the layout of Lowe's descriptor (128 values, normalised,
// clipped at 0.2, normalised again, 8-bit like OpenCV's) without its
// Gaussian scale space.
// Why: OpenCV's descriptor samples every pixel of every window in its
// Gaussian pyramid, half of the SIFT time on a 188 x 142 ROI (~20 us a
// keypoint here); a grid read from a box-filtered pyramid (the level whose
// pixel matches the grid step, bilinear: 1 k reads a keypoint) takes ~4 us
// (its orientation pass vectorised, algo/expansion/CMakeLists.txt).
// The descriptor only has to tell apart nearby keypoints (matching is
// gated to a radius, ratio-tested and mutual), not to find them in a
// database.
// Pure: the caller gives the pyramid's storage (no allocation).
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/image_view.hpp"
#include "core/span.hpp"

namespace loom {

inline constexpr int kGridDescriptorBytes = 128;  // 8-bit values, like SIFT with CV_8U
inline constexpr int kBoxPyramidMaxLevels = 8;

// The image and its 2 x 2 box-mean reductions (level l: means over
// 2^l x 2^l pixels), as floats, in storage the caller gives.
struct BoxPyramid {
  int levels = 0;
  int width_px[kBoxPyramidMaxLevels] = {};
  int height_px[kBoxPyramidMaxLevels] = {};
  const float* level[kBoxPyramidMaxLevels] = {};
};

// Floats build_box_pyramid needs for an image of width_px x height_px.
std::size_t box_pyramid_floats(int width_px, int height_px);

// False when the image is unusable or the storage too small.
bool build_box_pyramid(const GreyImageView& image, Span<float> storage, BoxPyramid* out);

struct GridKeypoint {
  float x_px = 0, y_px = 0;
  float size_px = 0;     // OpenCV's KeyPoint::size (diameter)
  float angle_deg = 0;   // OpenCV's KeyPoint::angle (image coordinates, y down)
};

// Writes kGridDescriptorBytes values to `out`.
void grid_descriptor(const BoxPyramid& pyramid, const GridKeypoint& kp, std::uint8_t* out);

}  // namespace loom
