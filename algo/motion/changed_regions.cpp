// Seed 001, section III.1.b.i and b.ii: B_{t-1}, its candidate points and
// its changed regions. See changed_regions.hpp.
#include "algo/motion/changed_regions.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "algo/motion/background_subtraction.hpp"
#include "algo/motion/motion_buffers.hpp"
#include "algo/motion/union_find.hpp"

namespace loom {

std::size_t ChangedRegions::bytes_needed(const ProcessingGeometry& g) {
  // B, the warp scratch, its validity, B's validity; per cell the parent,
  // the shorter side and the four extents.
  return 4 * image_bytes(g.width_px, g.height_px) + 6 * cell_array_bytes(g.cells());
}

bool ChangedRegions::init(const MotionDetectorConfig& config, const ProcessingGeometry& geometry, ByteArena* arena) {
  geometry_ = geometry;
  b_threshold_ = config.b_threshold;
  budget_ = std::min(config.moving_lk_points_per_frame, cap::kMaxMovingPoints);
  min_cluster_points_ = config.min_cluster_points;
  per_region_ = config.moving_lk_points_per_region;
  const int cell = geometry.cell_px;
  min_changed_per_cell_ = std::max(1, static_cast<int>(std::ceil(config.changed_cell_min_fraction * cell * cell)));
  const int w = geometry.width_px, h = geometry.height_px;
  b_ = carve_image(arena, w, h);
  warped_ = carve_image(arena, w, h);
  warped_valid_ = carve_image(arena, w, h);
  valid_ = carve_image(arena, w, h);
  if (b_.data == nullptr || warped_.data == nullptr || warped_valid_.data == nullptr || valid_.data == nullptr)
    return false;
  for (int y = 0; y < h; ++y) std::memset(b_.row(y), 0, std::size_t(w));
  const std::size_t cells = geometry.cells();
  cell_parent_ = arena->allocate_array<int>(cells);
  region_short_px_ = arena->allocate_array<int>(cells);
  region_extent_ = arena->allocate_array<int>(4 * cells);
  fresh_ = false;
  return !cell_parent_.empty() && !region_short_px_.empty() && !region_extent_.empty();
}

bool ChangedRegions::subtract(GreyImageView f_tm2, GreyImageView f_tm1, GreyImageView f_t, const Homography& g_tm1,
                              const Homography& g_t) {
  const BackgroundSubtractionBuffers buffers{warped_, warped_valid_, valid_};
  fresh_ = background_subtracted(f_tm2, f_tm1, f_t, g_tm1, g_t, buffers, b_);
  return fresh_;
}

void ChangedRegions::find(MotionDiagnostics* d) {
  find_candidates(d);
  if (candidates_.empty()) return;
  link_cells();
  measure_regions();
  keep_within_budget(d);
}

// The LK budget of the points on B (moving_lk_points_per_frame): when more
// candidates qualify, each changed region gets its strongest candidate,
// then every region its second strongest, and so on (ties: the brighter B,
// then the earlier cell), and the candidates on no region come last, by
// B. So a small object next to a large one keeps its points (a cluster
// needs min_cluster_points of them) while a large region, whose box is its
// own extent, gives up the redundant ones; a region with fewer candidates
// than a cluster needs ranks with the candidates on no region. A region
// gives at most moving_lk_points_per_region candidates, its strongest,
// even when the budget has room (counted: candidates_over_region_cap).
// The kept candidates stay in cell order; the number the budget left out
// is counted (candidates_over_budget).
void ChangedRegions::keep_within_budget(MotionDiagnostics* d) {
  const int n = static_cast<int>(candidates_.size());
  if (budget_ <= 0 || (n <= budget_ && per_region_ <= 0)) return;
  // Pass 1: per candidate its region (-1: none), ordered by region, then
  // the stronger B first; the position within its region is its rank.
  for (int i = 0; i < n; ++i) {
    const int region = region_of(candidates_[std::size_t(i)]);
    order_[i] = BudgetKey{region, 0, 255 - candidate_b_[i], i};
  }
  std::sort(order_, order_ + n, [](const BudgetKey& a, const BudgetKey& b) {
    if (a.region != b.region) return a.region < b.region;
    if (a.weakness != b.weakness) return a.weakness < b.weakness;
    return a.index < b.index;
  });
  // Pass 2: the rank within each region (region-less candidates after every
  // ranked one), then the budget's worth by rank, B and cell.
  // A region with fewer candidates than a cluster needs (min_cluster_points)
  // cannot be reported by itself: its candidates rank with those on no region.
  constexpr int kNoRegion = cap::kMaxMovingPoints;  // above any rank within a region
  for (int i = 0, run = 0; i < n; ++i) {
    run = (i > 0 && order_[i].region == order_[i - 1].region) ? run + 1 : 0;
    order_[i].rank = order_[i].region < 0 ? kNoRegion : run;
  }
  for (int i = 0; i < n;) {
    int j = i;
    while (j < n && order_[j].region == order_[i].region) ++j;
    if (j - i < min_cluster_points_)
      for (int k = i; k < j; ++k) order_[k].rank = kNoRegion;
    i = j;
  }
  std::sort(order_, order_ + n, [](const BudgetKey& a, const BudgetKey& b) {
    if (a.rank != b.rank) return a.rank < b.rank;
    if (a.weakness != b.weakness) return a.weakness < b.weakness;
    return a.index < b.index;
  });
  // Past its region's cap a candidate is not tracked (counted); the
  // budget's worth of the others by rank.
  std::uint8_t keep[cap::kMaxMovingPoints] = {};
  int over_cap = 0;
  for (int i = 0, kept = 0; i < n; ++i) {
    const bool capped = per_region_ > 0 && order_[i].rank < kNoRegion && order_[i].rank >= per_region_;
    over_cap += capped ? 1 : 0;
    if (capped || kept >= budget_) continue;
    keep[order_[i].index] = 1;
    ++kept;
  }
  int k = 0;
  for (int i = 0; i < n; ++i)
    if (keep[i] != 0) {
      candidates_[std::size_t(k)] = candidates_[std::size_t(i)];
      candidate_b_[k++] = candidate_b_[i];
    }
  candidates_.resize(std::size_t(k));
  d->candidates_over_region_cap = over_cap;
  d->candidates_over_budget = n - k - over_cap;
}

// b.ii: one candidate per cell of B_{t-1}, its strongest pixel above the
// threshold. When more cells qualify than cap::kMaxMovingPoints, the
// strongest are kept: a histogram of the cell maxima gives the level at
// which the count fits, so no sort and no second buffer are needed.
void ChangedRegions::find_candidates(MotionDiagnostics* d) {
  const int cell = geometry_.cell_px;
  const int grid_w = geometry_.grid_w, grid_h = geometry_.grid_h;
  const int thr = b_threshold_;
  int histogram[256] = {};
  int changed = 0;
  const GreyImageView b = b_.view();
  // Pass 1: counts. Each cell's maximum is recomputed in pass 2; B is small
  // enough that reading it twice costs less than storing the cell maxima.
  const int min_fill = min_changed_per_cell_;
  for (int gy = 0; gy < grid_h; ++gy) {
    for (int gx = 0; gx < grid_w; ++gx) {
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
      cell_parent_[std::size_t(gy * grid_w + gx)] = count >= min_fill ? gy * grid_w + gx : -1;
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
  candidates_.clear();
  for (int gy = 0; gy < grid_h; ++gy) {
    for (int gx = 0; gx < grid_w; ++gx) {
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
      if (best >= level && candidates_.push_back(Point2f{static_cast<float>(bx), static_cast<float>(by)}))
        candidate_b_[candidates_.size() - 1] = static_cast<std::uint8_t>(best);
    }
  }
  d->candidates = qualified;
  d->candidates_dropped = qualified - static_cast<int>(candidates_.size());
}

// 8-connected union-find over the changed cells (cell_parent_ holds -1 for
// unchanged cells, the cell itself for changed ones, from find_candidates).
void ChangedRegions::link_cells() {
  int* parent = cell_parent_.data();
  const int grid_w = geometry_.grid_w, grid_h = geometry_.grid_h;
  for (int gy = 0; gy < grid_h; ++gy)
    for (int gx = 0; gx < grid_w; ++gx) {
      const int g = gy * grid_w + gx;
      if (parent[g] < 0) continue;
      if (gx > 0 && parent[g - 1] >= 0) unite(parent, g, g - 1);
      if (gy == 0) continue;
      const int up = g - grid_w;
      if (parent[up] >= 0) unite(parent, g, up);
      if (gx > 0 && parent[up - 1] >= 0) unite(parent, g, up - 1);
      if (gx + 1 < grid_w && parent[up + 1] >= 0) unite(parent, g, up + 1);
    }
}

// Per root cell of the changed regions (after link_cells): the region's
// shorter side in px, for the LK window of the points on it.
void ChangedRegions::measure_regions() {
  const int grid_w = geometry_.grid_w;
  const int cells = grid_w * geometry_.grid_h;
  int* ext = region_extent_.data();
  for (int g = 0; g < cells; ++g) {
    if (cell_parent_[std::size_t(g)] < 0) continue;
    const int r = find_root(cell_parent_.data(), g), gx = g % grid_w, gy = g / grid_w;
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
    region_short_px_[std::size_t(g)] = (std::min(e[1] - e[0], e[3] - e[2]) + 1) * geometry_.cell_px;
  }
}

int ChangedRegions::region_of(const Point2f& p) {
  const int cell = geometry_.cell_px, grid_w = geometry_.grid_w, grid_h = geometry_.grid_h;
  const int gx = static_cast<int>(p.x) / cell, gy = static_cast<int>(p.y) / cell;
  for (int r = 0; r < 9; ++r) {
    const int x = gx + (r % 3 == 0 ? 0 : (r % 3 == 1 ? -1 : 1)), y = gy + (r / 3 == 0 ? 0 : (r / 3 == 1 ? -1 : 1));
    if (x < 0 || y < 0 || x >= grid_w || y >= grid_h) continue;
    const int g = y * grid_w + x;
    if (cell_parent_[std::size_t(g)] >= 0) return find_root(cell_parent_.data(), g);
  }
  return -1;
}

int ChangedRegions::short_side_px(const Point2f& p) {
  const int gx = static_cast<int>(p.x) / geometry_.cell_px, gy = static_cast<int>(p.y) / geometry_.cell_px;
  if (gx < 0 || gy < 0 || gx >= geometry_.grid_w || gy >= geometry_.grid_h) return -1;
  const int root = cell_root(gy * geometry_.grid_w + gx);
  return root < 0 ? -1 : region_short_px_[std::size_t(root)];
}

int ChangedRegions::cell_root(int g) {
  return cell_parent_[std::size_t(g)] < 0 ? -1 : find_root(cell_parent_.data(), g);
}

double ChangedRegions::changed_fraction(const BoundingBox& box_input_px) const {
  if (!fresh_) return -1.0;
  // Input pixel centres at integers: the box [x0, x1) covers the pixels
  // whose centres lie in it; at the processing level the same in 2^-l.
  const float inv = 1.0f / geometry_.scale;
  const int x0 = std::max(0, static_cast<int>(std::ceil(box_input_px.min_x * inv - 0.5f)));
  const int y0 = std::max(0, static_cast<int>(std::ceil(box_input_px.min_y * inv - 0.5f)));
  const int x1 = std::min(geometry_.width_px, static_cast<int>(std::ceil(box_input_px.max_x * inv - 0.5f)));
  const int y1 = std::min(geometry_.height_px, static_cast<int>(std::ceil(box_input_px.max_y * inv - 0.5f)));
  if (!(x1 > x0 && y1 > y0)) return 0.0;
  const int thr = b_threshold_;
  long changed = 0;
  for (int y = y0; y < y1; ++y) {
    const std::uint8_t* row = b_.row(y);
    for (int x = x0; x < x1; ++x) changed += row[x] > thr;
  }
  return static_cast<double>(changed) / (static_cast<double>(x1 - x0) * static_cast<double>(y1 - y0));
}

}  // namespace loom
