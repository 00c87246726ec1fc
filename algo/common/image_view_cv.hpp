// The zero-copy bridge from GreyImageView to a cv::Mat header (no pixel is
// copied, no heap is touched: a Mat built on user data owns nothing).
#pragma once
#include <opencv2/core.hpp>

#include "core/image_view.hpp"

namespace loom {

// OpenCV's header type is non-const; the functions this module calls on the
// result only read it, which is why casting away const here is sound.
inline cv::Mat as_mat_header(const GreyImageView& v) {
  return cv::Mat(v.height_px, v.width_px, CV_8UC1, const_cast<std::uint8_t*>(v.data),
                 static_cast<std::size_t>(v.stride_bytes));
}

inline cv::Mat as_mat_header(const MutableGreyImage& v) {
  return cv::Mat(v.height_px, v.width_px, CV_8UC1, v.data, static_cast<std::size_t>(v.stride_bytes));
}

}  // namespace loom
