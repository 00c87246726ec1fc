// Seed 001, section III.1 (moving-object detection). See motion_detector.hpp
// for the pipeline and where it departs from the seed.
#include "algo/motion/motion_detector.hpp"

#include <opencv2/video.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "algo/motion/background_subtraction.hpp"
#include "algo/common/image_view_cv.hpp"

namespace loom {

const char* to_string(MotionFrameStatus status) {
  switch (status) {
    case MotionFrameStatus::kOk: return "ok";
    case MotionFrameStatus::kNotInitialised: return "not_initialised";
    case MotionFrameStatus::kBadFrame: return "bad_frame";
    case MotionFrameStatus::kBadTimestamp: return "bad_timestamp";
    case MotionFrameStatus::kWarmingUp: return "warming_up";
    case MotionFrameStatus::kTooFewCorners: return "too_few_corners";
    case MotionFrameStatus::kTooFewTracks: return "too_few_tracks";
    case MotionFrameStatus::kBackgroundFitFailed: return "background_fit_failed";
    case MotionFrameStatus::kPreviousFitFailed: return "previous_fit_failed";
  }
  return "?";
}

namespace {

constexpr int kMinSide_px = 16;
constexpr std::size_t kRowAlign = 16;

bool config_valid(const MotionDetectorConfig& c) {
  return c.max_corners >= 8 && c.processing_max_width_px >= 16 && c.corner_quality > 0 && c.corner_quality < 1 &&
         c.corner_min_distance_fraction_of_width >= 0 && c.corner_block_px >= 3 && c.lk_window_px >= 5 &&
         c.lk_max_level >= 0 && c.lk_max_level <= 7 && c.lk_max_iterations >= 1 && c.lk_epsilon_px > 0 &&
         c.forward_backward_max_px > 0 && c.lk_min_eigen_threshold >= 0 && c.moving_min_eigen_threshold >= 0 && c.b_threshold >= 1 && c.b_threshold <= 254 &&
         c.candidate_cell_fraction_of_width > 0 && c.motion_difference_threshold_px2 >= 0 &&
         c.cluster_link_fraction_of_width > 0 && c.min_cluster_points >= 1 && c.min_cluster_side_cells >= 0 && c.moving_lk_window_px >= 5 &&
         c.moving_lk_window_px <= c.lk_window_px && c.moving_lk_min_window_px >= 5 &&
         c.moving_lk_min_window_px <= c.moving_lk_window_px && c.two_interval_variance_ratio >= 1 && c.min_cluster_mean_residual_px >= 0 && c.changed_cell_min_fraction >= 0 && c.changed_cell_min_fraction <= 1 &&
         c.fit.min_inliers >= 4;
}

bool size_valid(int w, int h) {
  return w >= kMinSide_px && h >= kMinSide_px && w <= cap::kMaxImageWidth_px && h <= cap::kMaxImageHeight_px;
}

std::size_t padded(std::size_t bytes) { return (bytes + kRowAlign - 1) & ~(kRowAlign - 1); }

// The pyramid levels buildOpticalFlowPyramid makes for this size: it stops
// once the next level would not exceed the window (cv::buildOpticalFlowPyramid).
int pyramid_levels(int w, int h, int window, int max_level) {
  int level = 0;
  while (level < max_level) {
    const int nw = (w + 1) / 2, nh = (h + 1) / 2;
    if (nw <= window || nh <= window) break;
    w = nw;
    h = nh;
    ++level;
  }
  return level;
}

// Bytes of one pyramid: each level bordered by the window on every side,
// 1 byte a pixel for the image and 4 (two int16 derivatives) for the gradient.
std::size_t pyramid_bytes(int w, int h, int window, int levels, bool derivatives) {
  std::size_t total = 0;
  for (int l = 0; l <= levels; ++l) {
    const std::size_t area = std::size_t(w + 2 * window) * std::size_t(h + 2 * window);
    total += padded(area) + kRowAlign + (derivatives ? padded(area * 4) + kRowAlign : 0);
    w = (w + 1) / 2;
    h = (h + 1) / 2;
  }
  return total;
}

// The pyramid level on which B is computed and its size: the first level
// at most max_width wide (never above the pyramid's top).
int level_at_most(int w, int h, int max_width, int levels, int* bw, int* bh) {
  int level = 0;
  while (level < levels && w > max_width) {
    w = (w + 1) / 2;
    h = (h + 1) / 2;
    ++level;
  }
  *bw = w;
  *bh = h;
  return level;
}

// The pyramid level everything but the pyramid itself runs on, and its size.
int level_for_processing(const MotionDetectorConfig& c, int w, int h, int* pw, int* ph) {
  return level_at_most(w, h, c.processing_max_width_px, pyramid_levels(w, h, c.lk_window_px, 16), pw, ph);
}

int cell_size_px(const MotionDetectorConfig& c, int w) {
  return std::max(2, static_cast<int>(std::lround(c.candidate_cell_fraction_of_width * w)));
}

MutableGreyImage carve_image(ByteArena* arena, int w, int h) {
  const int stride = static_cast<int>(padded(std::size_t(w)));
  auto* p = static_cast<std::uint8_t*>(arena->allocate(std::size_t(stride) * std::size_t(h), kRowAlign));
  if (p == nullptr) return MutableGreyImage{};
  return MutableGreyImage{p, w, h, stride};
}

std::size_t image_bytes(int w, int h) { return padded(std::size_t(w)) * std::size_t(h) + kRowAlign; }

cv::Mat points_mat(const Point2f* p, int n) {
  static_assert(sizeof(Point2f) == 2 * sizeof(float), "Point2f must be two packed floats for cv::Mat CV_32FC2");
  return cv::Mat(n, 1, CV_32FC2, const_cast<Point2f*>(p));
}

float distance_squared(const Point2f& a, const Point2f& b) {
  const float dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

int find_root(int* parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

}  // namespace

std::size_t MotionDetector::arena_bytes_needed(const MotionDetectorConfig& config, int width_px, int height_px) {
  if (!config_valid(config) || !size_valid(width_px, height_px)) return 0;
  int bw = 0, bh = 0;
  const int p = level_for_processing(config, width_px, height_px, &bw, &bh);
  const int lk_levels = pyramid_levels(bw, bh, config.lk_window_px, config.lk_max_level);
  const std::size_t image = image_bytes(bw, bh);
  const int cell = cell_size_px(config, bw);
  const std::size_t cells = std::size_t(bw / cell) * std::size_t(bh / cell);
  // 3 frames, B, the warp scratch, its validity, B's validity.
  return std::size_t(kFrames + 4) * image + 7 * (cells * sizeof(int) + alignof(int)) + kFrames * pyramid_bytes(bw, bh, config.lk_window_px, lk_levels, true) +
         (p > 0 ? pyramid_bytes(width_px, height_px, config.lk_window_px, p, false) : 0);
}

bool MotionDetector::carve_pyramid(ByteArena* arena, int w, int h, int levels, bool derivatives, Pyramid* pyramid) {
  const int win = config_.lk_window_px;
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
      void* p = arena->allocate(padded(std::size_t(bw) * std::size_t(bh) * elem), kRowAlign);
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

bool MotionDetector::init(const MotionDetectorConfig& config, int width_px, int height_px, ByteArena* arena) {
  initialised_ = false;
  if (arena == nullptr || !config_valid(config) || !size_valid(width_px, height_px)) return false;
  config_ = config;
  config_.max_corners = std::min(config.max_corners, cap::kMaxFlowPoints);
  if (config_.lk_window_px % 2 == 0) ++config_.lk_window_px;
  if (config_.moving_lk_window_px % 2 == 0) ++config_.moving_lk_window_px;
  if (config_.moving_lk_min_window_px % 2 == 0) ++config_.moving_lk_min_window_px;
  width_px_ = width_px;
  height_px_ = height_px;
  b_level_ = level_for_processing(config_, width_px, height_px, &b_width_px_, &b_height_px_);
  lk_levels_ = pyramid_levels(b_width_px_, b_height_px_, config_.lk_window_px, config_.lk_max_level);
  b_scale_ = static_cast<float>(1 << b_level_);
  cell_px_ = cell_size_px(config_, b_width_px_);
  link_px_ = config_.cluster_link_fraction_of_width * b_width_px_;
  grid_w_ = b_width_px_ / cell_px_;
  grid_h_ = b_height_px_ / cell_px_;
  min_changed_per_cell_ =
      std::max(1, static_cast<int>(std::ceil(config_.changed_cell_min_fraction * cell_px_ * cell_px_)));

  for (MutableGreyImage& f : frames_) {
    f = carve_image(arena, b_width_px_, b_height_px_);
    if (f.data == nullptr) return false;
  }
  b_ = carve_image(arena, b_width_px_, b_height_px_);
  warped_ = carve_image(arena, b_width_px_, b_height_px_);
  warped_valid_ = carve_image(arena, b_width_px_, b_height_px_);
  valid_ = carve_image(arena, b_width_px_, b_height_px_);
  if (b_.data == nullptr || warped_.data == nullptr || warped_valid_.data == nullptr || valid_.data == nullptr)
    return false;
  for (int y = 0; y < b_height_px_; ++y) std::memset(b_.row(y), 0, std::size_t(b_width_px_));
  for (Pyramid& p : pyramids_)
    if (!carve_pyramid(arena, b_width_px_, b_height_px_, lk_levels_, true, &p)) return false;
  if (b_level_ > 0 && !carve_pyramid(arena, width_px, height_px, b_level_, false, &down_)) return false;
  const std::size_t cells = std::size_t(grid_w_) * std::size_t(grid_h_);
  cell_parent_ = arena->allocate_array<int>(cells);
  region_point_ = arena->allocate_array<int>(cells);
  region_short_px_ = arena->allocate_array<int>(cells);
  region_extent_ = arena->allocate_array<int>(4 * cells);
  if (cell_parent_.empty() || region_point_.empty() || region_short_px_.empty() || region_extent_.empty())
    return false;
  for (int& r : region_point_) r = -1;

  gftt_ = cv::GFTTDetector::create(config_.max_corners, config_.corner_quality,
                                   config_.corner_min_distance_fraction_of_width * b_width_px_,
                                   config_.corner_block_px,
                                   false, 0.04);
  if (gftt_.empty()) return false;
  // GFTT gives at most max_corners; the reserve keeps detect() off the heap.
  keypoints_.reserve(std::size_t(config_.max_corners) + 16);
  reset();
  initialised_ = true;
  return true;
}

void MotionDetector::reset() {
  newest_ = -1;
  newest_pyramid_ = 0;
  frames_seen_ = 0;
  last_t_s_ = 0;
  have_g_tm1_ = have_g_t_ = false;
  g_tm1_ = g_t_ = Homography{};
  b_fresh_ = false;
}

GreyImageView MotionDetector::frame_view(int age) const {
  return frames_[(newest_ - age + kFrames) % kFrames].view();
}

void MotionDetector::build_pyramid(const GreyImageView& frame, Pyramid* pyramid) {
  const cv::Size win(config_.lk_window_px, config_.lk_window_px);
  cv::buildOpticalFlowPyramid(as_mat_header(frame), pyramid->mats, win, pyramid->levels, pyramid->derivatives);
  // Every level should have been written into its arena buffer; a level
  // OpenCV had to reallocate still works (on the heap) and is counted.
  for (std::size_t i = 0; i < pyramid->mats.size() && i < pyramid->data.size(); ++i)
    if (pyramid->mats[i].data != pyramid->data[i]) ++pyramid_reallocations_;
}

int MotionDetector::track(const Pyramid& a, const Pyramid& b, const Point2f* from, int n, Point2f* to,
                          std::uint8_t* ok, double min_eigen, int window_px, const Point2f* guess, int levels) {
  if (n <= 0) return 0;
  const cv::Size win(window_px, window_px);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, config_.lk_max_iterations,
                                  config_.lk_epsilon_px);
  const bool predicted = guess != nullptr && levels >= 0;
  const int max_level = predicted ? std::min(levels, lk_levels_) : lk_levels_;
  const int flags = predicted ? cv::OPTFLOW_USE_INITIAL_FLOW : 0;
  if (predicted) {
    // Forward from the prediction; backward from the point itself, where a
    // consistent track must return.
    std::memcpy(to, guess, sizeof(Point2f) * std::size_t(n));
    std::memcpy(back_, from, sizeof(Point2f) * std::size_t(n));
  }
  cv::Mat from_mat = points_mat(from, n), to_mat = points_mat(to, n), back_mat = points_mat(back_, n);
  cv::Mat fwd(n, 1, CV_8UC1, status_fwd_), bwd(n, 1, CV_8UC1, status_bwd_), err(n, 1, CV_32FC1, error_);
  {
    ForeignCallScope scope(observer_);
    cv::calcOpticalFlowPyrLK(a.mats, b.mats, from_mat, to_mat, fwd, err, win, max_level, criteria, flags, min_eigen);
    cv::calcOpticalFlowPyrLK(b.mats, a.mats, to_mat, back_mat, bwd, err, win, max_level, criteria, flags, min_eigen);
  }
  const float fb2 = static_cast<float>(config_.forward_backward_max_px * config_.forward_backward_max_px);
  const float max_x = static_cast<float>(b_width_px_ - 1), max_y = static_cast<float>(b_height_px_ - 1);
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const Point2f& q = to[i];
    const bool inside = q.x >= 0 && q.y >= 0 && q.x <= max_x && q.y <= max_y;
    ok[i] = static_cast<std::uint8_t>(status_fwd_[i] != 0 && status_bwd_[i] != 0 && inside &&
                                      distance_squared(back_[i], from[i]) <= fb2);
    kept += ok[i];
  }
  return kept;
}

MotionFrameStatus MotionDetector::fit_background(MotionDiagnostics* d) {
  const Pyramid& prev = pyramid_at(1);
  const Pyramid& cur = pyramid_at(0);
  // a.i: Shi-Tomasi corners on F_{t-1}.
  keypoints_.clear();
  {
    ForeignCallScope scope(observer_);
    gftt_->detect(prev.mats[0], keypoints_);
  }
  corners_.clear();
  for (const cv::KeyPoint& k : keypoints_)
    if (!corners_.push_back(Point2f{k.pt.x, k.pt.y})) break;
  d->corners = static_cast<int>(corners_.size());
  if (d->corners < config_.fit.min_inliers) return MotionFrameStatus::kTooFewCorners;
  // a.ii: LK with the bi-directional check.
  const int n = d->corners;
  corner_tracks_.resize(std::size_t(n));
  corner_ok_.resize(std::size_t(n));
  // Predicted starts from G_{t-1} (MotionDetectorConfig::lk_predicted_max_level).
  const bool predict = have_g_tm1_ && config_.lk_predicted_max_level >= 0;
  if (predict)
    for (int i = 0; i < n; ++i) corner_guess_[i] = apply_homography(g_tm1_, corners_[std::size_t(i)]);
  d->tracked = track(prev, cur, corners_.data(), n, corner_tracks_.data(), corner_ok_.data(),
                     config_.lk_min_eigen_threshold, config_.lk_window_px, predict ? corner_guess_ : nullptr,
                     config_.lk_predicted_max_level);
  MotionFrameStatus status = fit_tracked_corners(d);
  if (predict && (status != MotionFrameStatus::kOk || 2 * d->inliers < n)) {
    // The camera's motion changed more than the shallow search follows (a
    // right prediction leaves most corners on the background, inliers of
    // G_t; a wrong one leaves them on a wrong texture period or lost): the
    // seed's full search, from the unmoved corners.
    ++prediction_fallbacks_;
    d->tracked = track(prev, cur, corners_.data(), n, corner_tracks_.data(), corner_ok_.data(),
                       config_.lk_min_eigen_threshold, config_.lk_window_px);
    status = fit_tracked_corners(d);
  }
  return status;
}

// a.iii on the corners tracked by a.ii.
MotionFrameStatus MotionDetector::fit_tracked_corners(MotionDiagnostics* d) {
  const int n = d->corners;
  if (d->tracked < config_.fit.min_inliers) return MotionFrameStatus::kTooFewTracks;
  fit_src_.clear();
  fit_dst_.clear();
  for (int i = 0; i < n; ++i) {
    if (corner_ok_[std::size_t(i)] == 0) continue;
    fit_src_.push_back(corners_[std::size_t(i)]);
    fit_dst_.push_back(corner_tracks_[std::size_t(i)]);
  }
  // a.iii: G_t.
  inlier_mask_.resize(fit_src_.size());
  const HomographyFitResult fit =
      fit_homography_ransac(fit_src_.span(), fit_dst_.span(), config_.fit, inlier_mask_.span());
  d->fit_status = fit.status;
  d->inliers = fit.inliers;
  d->fit_rms_px = fit.rms_error_px;
  last_fit_rms_px_ = fit.rms_error_px;
  if (!fit.ok()) return MotionFrameStatus::kBackgroundFitFailed;
  g_t_ = fit.H;
  have_g_t_ = true;
  return MotionFrameStatus::kOk;
}

// b.ii: one candidate per cell of B_{t-1}, its strongest pixel above the
// threshold. When more cells qualify than cap::kMaxMovingPoints, the
// strongest are kept: a histogram of the cell maxima gives the level at
// which the count fits, so no sort and no second buffer are needed.
void MotionDetector::find_candidates(MotionDiagnostics* d) {
  const int cell = cell_px_;
  const int thr = config_.b_threshold;
  int histogram[256] = {};
  int changed = 0;
  const GreyImageView b = b_.view();
  // Pass 1: counts. Each cell's maximum is recomputed in pass 2; B is small
  // enough that reading it twice costs less than storing the cell maxima.
  const int min_fill = min_changed_per_cell_;
  for (int gy = 0; gy < grid_h_; ++gy) {
    for (int gx = 0; gx < grid_w_; ++gx) {
      const int cx = gx * cell, cy = gy * cell;
      int best = 0, count = 0;
      for (int y = cy; y < cy + cell; ++y) {
        const std::uint8_t* row = b.row(y);
        for (int x = cx; x < cx + cell; ++x) {
          best = std::max<int>(best, row[x]);
          count += row[x] > thr;
        }
      }
      changed += count;
      cell_parent_[std::size_t(gy * grid_w_ + gx)] = count >= min_fill ? gy * grid_w_ + gx : -1;
      if (best > thr) ++histogram[best];
    }
  }
  d->changed_pixels = changed;
  int level = thr + 1, total = 0;
  for (int v = 255; v > thr; --v) {
    if (total + histogram[v] > cap::kMaxMovingPoints) {
      level = v + 1;
      break;
    }
    total += histogram[v];
  }
  int qualified = 0;
  for (int v = thr + 1; v < 256; ++v) qualified += histogram[v];
  moving_from_.clear();
  for (int gy = 0; gy < grid_h_; ++gy) {
    for (int gx = 0; gx < grid_w_; ++gx) {
      const int cx = gx * cell, cy = gy * cell;
      int best = -1, bx = 0, by = 0;
      for (int y = cy; y < cy + cell; ++y) {
        const std::uint8_t* row = b.row(y);
        for (int x = cx; x < cx + cell; ++x)
          if (row[x] > best) {
            best = row[x];
            bx = x;
            by = y;
          }
      }
      if (best >= level) moving_from_.push_back(Point2f{static_cast<float>(bx), static_cast<float>(by)});
    }
  }
  d->candidates = qualified;
  d->candidates_dropped = qualified - static_cast<int>(moving_from_.size());
}

// 8-connected union-find over the changed cells (cell_parent_ holds -1 for
// unchanged cells, the cell itself for changed ones, from find_candidates).
void MotionDetector::link_changed_cells() {
  int* parent = cell_parent_.data();
  auto unite = [parent](int a, int b) {
    const int ra = find_root(parent, a), rb = find_root(parent, b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  };
  for (int gy = 0; gy < grid_h_; ++gy)
    for (int gx = 0; gx < grid_w_; ++gx) {
      const int g = gy * grid_w_ + gx;
      if (parent[g] < 0) continue;
      if (gx > 0 && parent[g - 1] >= 0) unite(g, g - 1);
      if (gy == 0) continue;
      const int up = g - grid_w_;
      if (parent[up] >= 0) unite(g, up);
      if (gx > 0 && parent[up - 1] >= 0) unite(g, up - 1);
      if (gx + 1 < grid_w_ && parent[up + 1] >= 0) unite(g, up + 1);
    }
}

// The root cell of the changed region under p, or of one of its 8
// neighbours (a point on the rim of a region); -1 when none.
int MotionDetector::region_of(const Point2f& p) {
  const int gx = static_cast<int>(p.x) / cell_px_, gy = static_cast<int>(p.y) / cell_px_;
  for (int r = 0; r < 9; ++r) {
    const int x = gx + (r % 3 == 0 ? 0 : (r % 3 == 1 ? -1 : 1)), y = gy + (r / 3 == 0 ? 0 : (r / 3 == 1 ? -1 : 1));
    if (x < 0 || y < 0 || x >= grid_w_ || y >= grid_h_) continue;
    const int g = y * grid_w_ + x;
    if (cell_parent_[std::size_t(g)] >= 0) return find_root(cell_parent_.data(), g);
  }
  return -1;
}

// Per root cell of the changed regions (after link_changed_cells): the
// region's shorter side in px, for the LK window of the points on it.
void MotionDetector::measure_regions() {
  const int cells = grid_w_ * grid_h_;
  int* ext = region_extent_.data();
  for (int g = 0; g < cells; ++g) {
    if (cell_parent_[std::size_t(g)] < 0) continue;
    const int r = find_root(cell_parent_.data(), g), gx = g % grid_w_, gy = g / grid_w_;
    int* e = ext + 4 * r;
    if (r == g) {
      e[0] = e[1] = gx;
      e[2] = e[3] = gy;
    }
    e[0] = std::min(e[0], gx);
    e[1] = std::max(e[1], gx);
    e[2] = std::min(e[2], gy);
    e[3] = std::max(e[3], gy);
  }
  // The root is the lowest index of its region, so it was visited first.
  for (int g = 0; g < cells; ++g) {
    if (cell_parent_[std::size_t(g)] != g) continue;
    const int* e = ext + 4 * g;
    region_short_px_[std::size_t(g)] = (std::min(e[1] - e[0], e[3] - e[2]) + 1) * cell_px_;
  }
}

// The LK window of a point on B: the shorter side of its changed region,
// down to one of three classes (min, midway, max); a point on no region
// gets the largest.
int MotionDetector::window_for(const Point2f& p) const {
  const int hi = config_.moving_lk_window_px, lo = config_.moving_lk_min_window_px;
  const int gx = static_cast<int>(p.x) / cell_px_, gy = static_cast<int>(p.y) / cell_px_;
  if (gx < 0 || gy < 0 || gx >= grid_w_ || gy >= grid_h_) return hi;
  int g = gy * grid_w_ + gx;
  if (cell_parent_[std::size_t(g)] < 0) return hi;
  int* parent = const_cast<int*>(cell_parent_.data());
  g = find_root(parent, g);
  const int side = region_short_px_[std::size_t(g)];
  const int mid = ((lo + hi) / 2) | 1;
  return side >= hi ? hi : (side >= mid ? mid : lo);
}

// LK of the moving candidates from pyramid a to b, one call per window class.
int MotionDetector::track_moving(int n, const Pyramid& a, const Pyramid& b, Point2f* to, std::uint8_t* ok,
                                 const Homography* guess) {
  const int hi = config_.moving_lk_window_px, lo = config_.moving_lk_min_window_px;
  const int classes[3] = {lo, ((lo + hi) / 2) | 1, hi};
  int tracked = 0;
  for (int c = 0; c < 3; ++c) {
    if (c > 0 && classes[c] == classes[c - 1]) continue;
    int k = 0;
    for (int i = 0; i < n; ++i)
      if (moving_window_[i] == classes[c]) {
        class_index_[k] = i;
        if (guess != nullptr) class_guess_[k] = apply_homography(*guess, moving_from_[std::size_t(i)]);
        class_from_[k++] = moving_from_[std::size_t(i)];
      }
    if (k == 0) continue;
    tracked += track(a, b, class_from_, k, class_to_, class_ok_, config_.moving_min_eigen_threshold, classes[c],
                     guess != nullptr ? class_guess_ : nullptr, config_.moving_lk_predicted_max_level);
    for (int j = 0; j < k; ++j) {
      to[class_index_[j]] = class_to_[j];
      ok[class_index_[j]] = class_ok_[j];
    }
  }
  return tracked;
}

void MotionDetector::detect_moving(double dt_s, MotionDiagnostics* d, MotionDetections* out) {
  find_candidates(d);
  const int n = static_cast<int>(moving_from_.size());
  if (n == 0) return;
  link_changed_cells();
  measure_regions();
  for (int i = 0; i < n; ++i) moving_window_[i] = window_for(moving_from_[std::size_t(i)]);
  // b.ii: L_t by LK on the appearance images F_{t-1} -> F_t (and, for the
  // two-interval test, F_{t-1} -> F_{t-2}).
  moving_to_.resize(std::size_t(n));
  // Starting where the background would have taken each point (G_t P_{t-1}):
  // LK then searches the object's own motion only.
  const bool predict = config_.moving_lk_predicted_max_level >= 0;
  d->candidates_tracked =
      track_moving(n, pyramid_at(1), pyramid_at(0), moving_to_.data(), moving_ok_, predict ? &g_t_ : nullptr);
  const bool two = config_.two_interval_difference && invert_homography(g_tm1_, &g_back_);
  if (two) d->candidates_back_tracked = track_moving(n, pyramid_at(1), pyramid_at(2), moving_back_, moving_back_ok_);
  prune(g_t_, moving_from_.data(), moving_to_.data(), moving_ok_, n, two);
  d->moving_points = static_cast<int>(kept_from_.size());
  cluster(true, dt_s, d, out);
}

// b.iii: pruning, ||D_t||^2 = ||g_t - L_t||^2 > T; with two_interval, the
// displacement over t-2 .. t against 2 T where the backward track exists
// (MotionDetectorConfig::two_interval_difference). The kept residual is
// the mean per interval.
void MotionDetector::prune(const Homography& g_t, const Point2f* from, const Point2f* to, const std::uint8_t* ok,
                           int n, bool two_interval) {
  kept_from_.clear();
  kept_to_.clear();
  const double noise = config_.difference_noise_sigmas * last_fit_rms_px_;
  const float t = static_cast<float>(std::max(config_.motion_difference_threshold_px2, noise * noise));
  for (int i = 0; i < n; ++i) {
    if (ok != nullptr && ok[i] == 0) continue;
    const Point2f& p = from[i];
    const Point2f& l = to[i];
    const Point2f g = apply_homography(g_t, p);
    float rx = l.x - g.x, ry = l.y - g.y;
    float d2 = rx * rx + ry * ry;
    if (two_interval && moving_back_ok_[i] != 0) {
      const Point2f gb = apply_homography(g_back_, p);
      const float bx = moving_back_[i].x - gb.x, by = moving_back_[i].y - gb.y;
      if (!(rx * -bx + ry * -by > 0.0f)) continue;  // the two intervals disagree
      rx = 0.5f * (rx - bx);
      ry = 0.5f * (ry - by);
      // ||D2||^2 = 4 |mean|^2 against ratio * T.
      d2 = 4.0f * (rx * rx + ry * ry) / static_cast<float>(config_.two_interval_variance_ratio);
    }
    if (!(d2 > t)) continue;
    const std::size_t k = kept_from_.size();
    if (!kept_from_.push_back(p)) break;
    kept_to_.push_back(l);
    kept_residual_x_[k] = rx;
    kept_residual_y_[k] = ry;
    kept_difference_[k] = std::sqrt(d2);
  }
}

int MotionDetector::prune_and_cluster(Span<const Point2f> from, Span<const Point2f> to, const Homography& g_t,
                                      double dt_s, MotionDetections* out, MotionDiagnostics* diagnostics) {
  MotionDiagnostics local;
  MotionDiagnostics* d = diagnostics != nullptr ? diagnostics : &local;
  *d = MotionDiagnostics{};
  if (out == nullptr) return 0;
  out->clear();
  if (!initialised_ || from.size() != to.size()) return 0;
  const int n = static_cast<int>(std::min<std::size_t>(from.size(), std::size_t(cap::kMaxMovingPoints)));
  d->candidates = static_cast<int>(from.size());
  d->candidates_dropped = static_cast<int>(from.size()) - n;
  prune(g_t, from.data(), to.data(), nullptr, n, false);
  d->moving_points = static_cast<int>(kept_from_.size());
  cluster(false, dt_s, d, out);
  d->status = MotionFrameStatus::kOk;
  return static_cast<int>(out->size());
}

// Clustering (in F_{t-1}): the kept points joined into clusters, their
// sums, then one box per cluster that passes the tests.
void MotionDetector::cluster(bool use_regions, double dt_s, MotionDiagnostics* d, MotionDetections* out) {
  const int m = static_cast<int>(kept_from_.size());
  if (m == 0) return;
  link_points(use_regions, m);
  sum_clusters(use_regions, m);
  emit_clusters(m, dt_s, d, out);
}

// Two kept points are in one cluster when they are closer than the link
// distance, or when they lie on one connected region of changed cells of B
// (8-connected, link_changed_cells): the region is the object's silhouette
// in B, so its points belong together however far apart.
void MotionDetector::link_points(bool use_regions, int m) {
  for (int i = 0; i < m; ++i) parent_[i] = i;
  auto unite = [&](int i, int j) {
    const int ri = find_root(parent_, i), rj = find_root(parent_, j);
    if (ri != rj) parent_[std::max(ri, rj)] = std::min(ri, rj);  // lowest index is the root: deterministic
  };
  const float link2 = static_cast<float>(link_px_ * link_px_);
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j)
      if (distance_squared(kept_from_[std::size_t(i)], kept_from_[std::size_t(j)]) < link2) unite(i, j);
  // Points on one region: the region's root cell remembers its first point.
  for (int i = 0; i < m; ++i) {
    point_region_[i] = use_regions ? region_of(kept_from_[std::size_t(i)]) : -1;
    if (point_region_[i] < 0) continue;
    int& first = region_point_[std::size_t(point_region_[i])];
    if (first < 0)
      first = i;
    else
      unite(first, i);
  }
}

// Per-cluster sums, indexed by the root point; boxes grow to the changed
// cells of their regions (pixel centres of the cell's first and last
// pixel), and the region marks are cleared on the way.
void MotionDetector::sum_clusters(bool use_regions, int m) {
  ClusterSum* sums = sums_;
  for (int i = 0; i < m; ++i) sums[i].count = 0;
  for (int i = 0; i < m; ++i) {
    const Point2f& p = kept_from_[std::size_t(i)];
    const Point2f& l = kept_to_[std::size_t(i)];
    ClusterSum& s = sums[find_root(parent_, i)];
    if (s.count == 0) s = ClusterSum{0, p.x, p.y, p.x, p.y, 0, 0, 0, 0, 0};
    ++s.count;
    s.min_x = std::min(s.min_x, p.x);
    s.min_y = std::min(s.min_y, p.y);
    s.max_x = std::max(s.max_x, p.x);
    s.max_y = std::max(s.max_y, p.y);
    s.dx += l.x - p.x;
    s.dy += l.y - p.y;
    s.rx += kept_residual_x_[i];
    s.ry += kept_residual_y_[i];
    s.diff += kept_difference_[i];
  }
  const float last = static_cast<float>(cell_px_ - 1);
  const float cell_step = static_cast<float>(cell_px_);
  for (int g = 0; use_regions && g < grid_w_ * grid_h_; ++g) {
    if (cell_parent_[std::size_t(g)] < 0) continue;
    const int first = region_point_[std::size_t(find_root(cell_parent_.data(), g))];
    if (first < 0) continue;
    ClusterSum& s = sums[find_root(parent_, first)];
    const float x = static_cast<float>(g % grid_w_) * cell_step, y = static_cast<float>(g / grid_w_) * cell_step;
    s.min_x = std::min(s.min_x, x);
    s.min_y = std::min(s.min_y, y);
    s.max_x = std::max(s.max_x, x + last);
    s.max_y = std::max(s.max_y, y + last);
  }
  for (int i = 0; i < m; ++i)
    if (point_region_[i] >= 0) region_point_[std::size_t(point_region_[i])] = -1;
}

// The largest clusters that fit (ties: lowest root index), each tested for
// coherent motion and thickness, then boxed in F_t and input pixels.
void MotionDetector::emit_clusters(int m, double dt_s, MotionDiagnostics* d, MotionDetections* out) {
  const ClusterSum* sums = sums_;
  int* roots = roots_;
  int root_count = 0;
  for (int i = 0; i < m; ++i)
    if (find_root(parent_, i) == i && sums[i].count >= config_.min_cluster_points) roots[root_count++] = i;
  d->clusters = root_count;
  const int keep = std::min(root_count, cap::kMaxMotionClusters);
  d->clusters_dropped = root_count - keep;
  // std::sort with an index tie-break: the same order as a stable sort, without
  // std::stable_sort's temporary heap buffer.
  std::sort(roots, roots + root_count, [&](int a, int b) {
    return sums[a].count != sums[b].count ? sums[a].count > sums[b].count : a < b;
  });
  const float sqrt_t = static_cast<float>(std::sqrt(std::max(config_.motion_difference_threshold_px2, 1e-12)));
  for (int k = 0; k < keep; ++k) {
    const ClusterSum& s = sums[roots[k]];
    const float inv = 1.0f / static_cast<float>(s.count);
    if (std::hypot(s.rx * inv, s.ry * inv) < static_cast<float>(config_.min_cluster_mean_residual_px)) {
      ++d->clusters_incoherent;
      continue;
    }
    const float bx0 = s.min_x, by0 = s.min_y, bx1 = s.max_x, by1 = s.max_y;
    if (std::min(bx1 - bx0, by1 - by0) + 1.0f < static_cast<float>(config_.min_cluster_side_cells * cell_px_)) {
      ++d->clusters_thin;
      continue;
    }
    // From F_{t-1} to F_t by the cluster's mean LK motion; pixel centres at
    // integers, so a box spanning pixels x0..x1 is [x0 - 1/2, x1 + 1/2].
    // Then to the input's pixels: level-l pixel x is input pixel 2^l x (pyrDown).
    const float mx = s.dx * inv, my = s.dy * inv, scale = b_scale_;
    MotionDetection det;
    det.x_px = (bx0 - 0.5f + mx) * scale;
    det.y_px = (by0 - 0.5f + my) * scale;
    det.w_px = (bx1 - bx0 + 1.0f) * scale;
    det.h_px = (by1 - by0 + 1.0f) * scale;
    const float per_s = dt_s > 0 ? static_cast<float>(scale / dt_s) : 0.0f;
    det.vx_pxps = s.rx * inv * per_s;
    det.vy_pxps = s.ry * inv * per_s;
    det.point_count = s.count;
    det.score = s.diff * inv / sqrt_t;
    out->push_back(det);
  }
}

double MotionDetector::changed_fraction(const BoundingBox& box_input_px) const {
  if (!initialised_ || !b_fresh_) return -1.0;
  // Input pixel centres at integers: the box [x0, x1) covers the pixels
  // whose centres lie in it; at the processing level the same in 2^-l.
  const float inv = 1.0f / b_scale_;
  const int x0 = std::max(0, static_cast<int>(std::ceil(box_input_px.min_x * inv - 0.5f)));
  const int y0 = std::max(0, static_cast<int>(std::ceil(box_input_px.min_y * inv - 0.5f)));
  const int x1 = std::min(b_width_px_, static_cast<int>(std::ceil(box_input_px.max_x * inv - 0.5f)));
  const int y1 = std::min(b_height_px_, static_cast<int>(std::ceil(box_input_px.max_y * inv - 0.5f)));
  if (!(x1 > x0 && y1 > y0)) return 0.0;
  const int thr = config_.b_threshold;
  long changed = 0;
  for (int y = y0; y < y1; ++y) {
    const std::uint8_t* row = b_.row(y);
    for (int x = x0; x < x1; ++x) changed += row[x] > thr;
  }
  return static_cast<double>(changed) / (static_cast<double>(x1 - x0) * static_cast<double>(y1 - y0));
}

MotionFrameStatus MotionDetector::process(const GreyImageView& frame, double t_s, MotionDetections* out,
                                          MotionDiagnostics* diagnostics, ForeignCallObserver* observer) {
  MotionDiagnostics local;
  MotionDiagnostics* d = diagnostics != nullptr ? diagnostics : &local;
  *d = MotionDiagnostics{};
  b_fresh_ = false;
  if (out != nullptr) out->clear();
  auto finish = [&](MotionFrameStatus s) {
    d->status = s;
    return s;
  };
  observer_ = observer;
  if (!initialised_ || out == nullptr) return finish(MotionFrameStatus::kNotInitialised);
  if (!frame.valid() || frame.width_px != width_px_ || frame.height_px != height_px_)
    return finish(MotionFrameStatus::kBadFrame);
  if (!std::isfinite(t_s) || (frames_seen_ > 0 && !(t_s > last_t_s_))) return finish(MotionFrameStatus::kBadTimestamp);
  const double dt_s = frames_seen_ > 0 ? t_s - last_t_s_ : 0.0;
  last_t_s_ = t_s;

  // History: F_t's pyramid into the other pyramid slot, and F_t at the
  // processing level (the input, or its pyramid level b_level_) into the ring.
  // The input reduced to the processing level (pyrDown steps, no
  // derivatives), into the ring; then its LK pyramid, with derivatives.
  if (b_level_ > 0) {
    ForeignCallScope scope(observer);
    build_pyramid(frame, &down_);
  }
  newest_ = (newest_ + 1) % kFrames;
  const MutableGreyImage& slot = frames_[newest_];
  const cv::Mat& reduced = down_.mats.empty() ? cv::Mat() : down_.mats.back();
  for (int y = 0; y < b_height_px_; ++y) {
    const std::uint8_t* src = b_level_ == 0 ? frame.row(y) : reduced.ptr<std::uint8_t>(y);
    std::memcpy(slot.row(y), src, std::size_t(b_width_px_));
  }
  newest_pyramid_ = (newest_pyramid_ + 1) % kFrames;
  {
    ForeignCallScope scope(observer);
    build_pyramid(slot.view(), &pyramids_[newest_pyramid_]);
  }
  have_g_tm1_ = have_g_t_;
  g_tm1_ = g_t_;
  have_g_t_ = false;
  g_t_ = Homography{};
  ++frames_seen_;
  if (frames_seen_ < 2) return finish(MotionFrameStatus::kWarmingUp);

  const MotionFrameStatus status = fit_background(d);
  if (status != MotionFrameStatus::kOk) return finish(status);
  if (frames_seen_ < 3) return finish(MotionFrameStatus::kWarmingUp);
  if (!have_g_tm1_) return finish(MotionFrameStatus::kPreviousFitFailed);

  // b.i: B_{t-1}.
  const BackgroundSubtractionBuffers buffers{warped_, warped_valid_, valid_};
  if (!background_subtracted(frame_view(2), frame_view(1), frame_view(0), g_tm1_, g_t_, buffers, b_))
    return finish(MotionFrameStatus::kPreviousFitFailed);  // G_{t-1} singular: no usable B
  b_fresh_ = true;
  detect_moving(dt_s, d, out);
  return finish(MotionFrameStatus::kOk);
}

}  // namespace loom
