// Seed 001, section III.1.a.ii: pyramidal LK with the bi-directional
// check, and the pyramids it runs on. See lk_tracker.hpp.
#include "algo/motion/lk_tracker.hpp"

#include <opencv2/video.hpp>

#include <algorithm>
#include <cstring>

#include "algo/common/image_view_cv.hpp"
#include "algo/motion/motion_buffers.hpp"

namespace loom {

namespace {

cv::Mat points_mat(const Point2f* p, int n) {
  static_assert(sizeof(Point2f) == 2 * sizeof(float), "Point2f must be two packed floats for cv::Mat CV_32FC2");
  return cv::Mat(n, 1, CV_32FC2, const_cast<Point2f*>(p));
}

}  // namespace

int flow_pyramid_levels(int w, int h, int window_px, int max_level) {
  int level = 0;
  while (level < max_level) {
    const int nw = (w + 1) / 2, nh = (h + 1) / 2;
    if (nw <= window_px || nh <= window_px) break;
    w = nw;
    h = nh;
    ++level;
  }
  return level;
}

std::size_t flow_pyramid_bytes(int w, int h, int window_px, int levels, bool derivatives) {
  std::size_t total = 0;
  for (int l = 0; l <= levels; ++l) {
    const std::size_t area = std::size_t(w + 2 * window_px) * std::size_t(h + 2 * window_px);
    total += padded_to_row_align(area) + kMotionRowAlign +
             (derivatives ? padded_to_row_align(area * 4) + kMotionRowAlign : 0);
    w = (w + 1) / 2;
    h = (h + 1) / 2;
  }
  return total;
}

bool carve_flow_pyramid(ByteArena* arena, int w, int h, int window_px, int levels, bool derivatives,
                        FlowPyramid* pyramid) {
  const int win = window_px;
  const int step = derivatives ? 2 : 1;
  pyramid->levels = levels;
  pyramid->derivatives = derivatives;
  pyramid->mats.assign(std::size_t(step * (levels + 1)), cv::Mat());
  pyramid->data.assign(pyramid->mats.size(), nullptr);
  for (int l = 0; l <= levels; ++l) {
    const int bw = w + 2 * win, bh = h + 2 * win;
    for (int k = 0; k < step; ++k) {
      const int type = k == 0 ? CV_8UC1 : CV_16SC2;
      const std::size_t elem = k == 0 ? 1 : 4;
      void* p = arena->allocate(padded_to_row_align(std::size_t(bw) * std::size_t(bh) * elem), kMotionRowAlign);
      if (p == nullptr) return false;
      const cv::Mat whole(bh, bw, type, p);
      // OpenCV keeps each level as the interior of its bordered buffer.
      cv::Mat interior = whole(cv::Rect(win, win, w, h));
      pyramid->data[std::size_t(step * l + k)] = interior.data;
      pyramid->mats[std::size_t(step * l + k)] = interior;
    }
    w = (w + 1) / 2;
    h = (h + 1) / 2;
  }
  return true;
}

std::uint32_t build_flow_pyramid(const GreyImageView& frame, int window_px, FlowPyramid* pyramid) {
  const cv::Size win(window_px, window_px);
  cv::buildOpticalFlowPyramid(as_mat_header(frame), pyramid->mats, win, pyramid->levels, pyramid->derivatives);
  // Every level should have been written into its arena buffer; a level
  // OpenCV had to reallocate still works (on the heap) and is counted.
  std::uint32_t reallocated = 0;
  for (std::size_t i = 0; i < pyramid->mats.size() && i < pyramid->data.size(); ++i)
    if (pyramid->mats[i].data != pyramid->data[i]) ++reallocated;
  return reallocated;
}

void LkTracker::init(const MotionDetectorConfig& config, int width_px, int height_px, int levels) {
  max_iterations_ = config.lk_max_iterations;
  epsilon_px_ = config.lk_epsilon_px;
  forward_backward_max_px_ = config.forward_backward_max_px;
  width_px_ = width_px;
  height_px_ = height_px;
  levels_ = levels;
  observer_ = nullptr;
}

int LkTracker::track_forward(const FlowPyramid& a, const FlowPyramid& b, const Point2f* from, int n, Point2f* to,
                             std::uint8_t* ok, double min_eigen, int window_px, const Point2f* guess, int levels) {
  if (n <= 0) return 0;
  const cv::Size win(window_px, window_px);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, max_iterations_, epsilon_px_);
  const int max_level = levels >= 0 ? std::min(levels, levels_) : levels_;
  const bool predicted = guess != nullptr;
  if (predicted) std::memcpy(to, guess, sizeof(Point2f) * std::size_t(n));
  cv::Mat from_mat = points_mat(from, n), to_mat = points_mat(to, n);
  cv::Mat fwd(n, 1, CV_8UC1, status_fwd_), err(n, 1, CV_32FC1, error_);
  {
    ForeignCallScope scope(observer_);
    cv::calcOpticalFlowPyrLK(a.mats, b.mats, from_mat, to_mat, fwd, err, win, max_level, criteria,
                             predicted ? cv::OPTFLOW_USE_INITIAL_FLOW : 0, min_eigen);
  }
  const float max_x = static_cast<float>(width_px_ - 1), max_y = static_cast<float>(height_px_ - 1);
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const Point2f& q = to[i];
    const bool inside = q.x >= 0 && q.y >= 0 && q.x <= max_x && q.y <= max_y;
    ok[i] = static_cast<std::uint8_t>(status_fwd_[i] != 0 && inside);
    kept += ok[i];
  }
  return kept;
}

int LkTracker::check_back(const FlowPyramid& a, const FlowPyramid& b, const Point2f* from, const Point2f* to, int n,
                          std::uint8_t* ok, double min_eigen, int window_px, bool predicted, int levels) {
  // The points to check, gathered: OpenCV tracks each point on its own, so
  // a subset gives each of its points the result it has in the whole set.
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (ok[i] != 0) {
      sub_index_[m] = i;
      sub_to_[m] = to[i];
      back_[m] = from[i];  // the start when predicted: the point itself
      ++m;
    }
  if (m == 0) return 0;
  const cv::Size win(window_px, window_px);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, max_iterations_, epsilon_px_);
  const int max_level = levels >= 0 ? std::min(levels, levels_) : levels_;
  cv::Mat to_mat = points_mat(sub_to_, m), back_mat = points_mat(back_, m);
  cv::Mat bwd(m, 1, CV_8UC1, status_bwd_), err(m, 1, CV_32FC1, error_);
  {
    ForeignCallScope scope(observer_);
    cv::calcOpticalFlowPyrLK(b.mats, a.mats, to_mat, back_mat, bwd, err, win, max_level, criteria,
                             predicted ? cv::OPTFLOW_USE_INITIAL_FLOW : 0, min_eigen);
  }
  const float fb2 = static_cast<float>(forward_backward_max_px_ * forward_backward_max_px_);
  int kept = 0;
  for (int k = 0; k < m; ++k) {
    const int i = sub_index_[k];
    ok[i] = static_cast<std::uint8_t>(status_bwd_[k] != 0 && distance_squared(back_[k], from[i]) <= fb2);
    kept += ok[i];
  }
  return kept;
}

int LkTracker::track(const FlowPyramid& a, const FlowPyramid& b, const Point2f* from, int n, Point2f* to,
                     std::uint8_t* ok, double min_eigen, int window_px, const Point2f* guess, int levels) {
  if (n <= 0) return 0;
  track_forward(a, b, from, n, to, ok, min_eigen, window_px, guess, levels);
  return check_back(a, b, from, to, n, ok, min_eigen, window_px, guess != nullptr, levels);
}

}  // namespace loom
