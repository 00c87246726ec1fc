// The background-subtracted image and what the detector reads from it,
// seed 001, section III.1.b.i and the first half of b.ii:
//  b.i   B_{t-1} = 1/2 |F_{t-1} - G_{t-1} o F_{t-2}| + 1/2 |F_{t-1} - (G_t)^-1 o F_t|
//        (background_subtracted, background_subtraction.hpp, on the frame
//        ring with the warp scratch carved here);
//  b.ii  the points P_{t-1} on B_{t-1} ("corner points on moving objects"),
//        which the moving-point stage carries to F_{t-1} and tracks into F_t
//        (moving_points.hpp).
// Departures from the seed, and why:
//  - Points on B are the strongest pixel of each small cell of B above
//    b_threshold (a grid non-maximum selection; the strongest
//    cap::kMaxMovingPoints when more qualify), not Shi-Tomasi on B: B is a
//    difference image whose "corners" are few on the weakly textured
//    inside of a walker, while the grid gives evenly spread points over
//    every moving region at a bounded cost. Each point is still verified by
//    the seed's own test (LK on the appearance images, then pruning).
//  - Changed regions: a cell is changed when at least
//    changed_cell_min_fraction of its pixels exceed b_threshold, and
//    8-connected changed cells form a region (the object's silhouette in
//    B). The seed has no regions; here they size each point's LK window
//    (its region's shorter side, short_side_px) and join points into
//    clusters and grow the boxes (moving_clusters.hpp).
//  - changed_fraction(box): the share of B above b_threshold under a box,
//    for callers that want evidence of motion where a track is predicted
//    (the seed's "correct the miss-detection" by the Kalman output).
//  - A budget of LK tracks (moving_lk_points_per_frame): when more
//    candidates qualify, each region's strongest first, region by region
//    (keep_within_budget), counted in candidates_over_budget.
// Memory: B, the warp scratch, the masks and the per-cell arrays are carved
// from a ByteArena at init; the candidates are a fixed member.
#pragma once
#include <cstddef>
#include <cstdint>

#include "algo/common/capacities.hpp"
#include "algo/common/geometry.hpp"
#include "algo/motion/frame_ring.hpp"
#include "algo/motion/homography.hpp"
#include "algo/motion/motion_detector_config.hpp"
#include "algo/motion/motion_result.hpp"
#include "core/byte_arena.hpp"
#include "core/fixed_vector.hpp"
#include "core/image_view.hpp"
#include "core/span.hpp"

namespace loom {

class ChangedRegions {
 public:
  using Candidates = FixedVector<Point2f, static_cast<std::size_t>(cap::kMaxMovingPoints)>;

  // Arena bytes init() takes.
  static std::size_t bytes_needed(const ProcessingGeometry& geometry);
  // Carves B, its scratch and the cell arrays (initialisation only); false
  // when the arena has no room.
  bool init(const MotionDetectorConfig& config, const ProcessingGeometry& geometry, ByteArena* arena);

  // This frame has no B (yet).
  void mark_stale() { fresh_ = false; }
  // b.i: B_{t-1} from the ring's three frames; false (and no B) when
  // G_{t-1} is singular.
  bool subtract(GreyImageView f_tm2, GreyImageView f_tm1, GreyImageView f_t, const Homography& g_tm1,
                const Homography& g_t);
  // b.ii: the candidate points on B and the changed regions of its cells;
  // fills the changed-pixel and candidate counts of `d`.
  void find(MotionDiagnostics* d);

  const Candidates& candidates() const { return candidates_; }
  // The root cell of the changed region under p, or of one of its 8
  // neighbours (a point on the rim of a region); -1 when none.
  int region_of(const Point2f& p);
  // The shorter side (px) of the changed region whose cell holds p; -1 when
  // that cell is unchanged or outside the grid.
  int short_side_px(const Point2f& p);
  // The root cell of cell g's region; -1 when g is unchanged.
  int cell_root(int g);

  GreyImageView image() const { return b_.view(); }
  // The share of this frame's B above b_threshold under a box (input
  // pixels); -1 when this frame computed no B. See
  // MotionDetector::changed_fraction.
  double changed_fraction(const BoundingBox& box_input_px) const;

 private:
  void find_candidates(MotionDiagnostics* d);
  void keep_within_budget(MotionDiagnostics* d);
  void link_cells();
  void measure_regions();

  ProcessingGeometry geometry_{};
  int b_threshold_ = 16;
  int min_changed_per_cell_ = 1;
  MutableGreyImage b_{}, warped_{}, warped_valid_{}, valid_{};
  bool fresh_ = false;         // b_ was computed by the last process() call
  Span<int> cell_parent_;      // per cell of B: union-find parent, -1 when unchanged (arena)
  Span<int> region_short_px_;  // per root cell: the region's shorter side (px), from measure_regions (arena)
  Span<int> region_extent_;    // per root cell: min gx, max gx, min gy, max gy (arena scratch)
  Candidates candidates_;      // P_{t-1}
  std::uint8_t candidate_b_[cap::kMaxMovingPoints] = {};  // B at each candidate
  int budget_ = cap::kMaxMovingPoints;                    // moving_lk_points_per_frame
  int min_cluster_points_ = 3;                            // MotionDetectorConfig::min_cluster_points
  int per_region_ = 0;                                    // moving_lk_points_per_region
  // keep_within_budget's order: the region (-1: none), the rank within it,
  // 255 - B, the candidate's index.
  struct BudgetKey {
    int region, rank, weakness, index;
  };
  BudgetKey order_[cap::kMaxMovingPoints] = {};
};

}  // namespace loom
