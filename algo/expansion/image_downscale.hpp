// Box-filter reduction of a grey image by an integer factor (each output
// pixel is the rounded mean of a factor x factor block). Used to describe a
// large ROI at a bounded resolution: SIFT first doubles its input, so its
// cost grows with the ROI's area while a camera above ~350 px of ROI width
// adds little that the size-expansion test needs. Written here because
// imgproc is outside the three allowed OpenCV modules.
#pragma once

#include "core/image_view.hpp"

namespace loom {

// The factor that brings `width_px` to at most `max_width_px` (1 when it fits
// or when max_width_px <= 0).
int downscale_factor(int width_px, int max_width_px);

// dst must be at least (src.width / factor) x (src.height / factor); the
// remainder columns and rows are dropped. False for a bad size or factor.
bool downscale_box(const GreyImageView& src, int factor, MutableGreyImage* dst);

}  // namespace loom
