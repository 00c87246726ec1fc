// The one list of obstacles the decision layer reads:
// the frontal obstacle of the size-expansion detector (seed 000,
// Algorithm 1's Obs with its box, Eq. 8-9) and the confirmed tracks of
// moving obstacles (seed 001, section III.2) with their image velocity and
// the expansion rate of their box (time to contact in image terms).
// Boxes in full-image pixels, top-left origin. Pure, fixed capacity.
#pragma once
#include <cstdint>

#include "algo/common/capacities.hpp"
#include "algo/expansion/expansion_result.hpp"
#include "core/fixed_vector.hpp"
#include "algo/common/geometry.hpp"
#include "algo/tracking/multi_target_tracker.hpp"

namespace loom {

enum class ObstacleSource : std::uint8_t { kFrontal, kTrack };
const char* to_string(ObstacleSource source);

struct ObstacleEntry {
  ObstacleSource source = ObstacleSource::kFrontal;
  std::uint32_t id = 0;          // track id; 0 for the frontal obstacle
  BoundingBox box_px;            // full image
  float vx_pxps = 0.0f, vy_pxps = 0.0f;  // tracks: image velocity
  float expansion_rate_per_s = 0.0f;    // d ln(size) / dt (tracks); frontal: (scale - 1) / interval
  float ttc_s = -1.0f;                   // -1: not closing
  bool coasting = false;                 // tracks: predicted through a missed detection
};

// One frontal entry plus every track.
using ObstacleList = FixedVector<ObstacleEntry, static_cast<std::size_t>(cap::kMaxTracks) + 1>;

// Rebuilds `out`: the frontal obstacle first when `frontal.obstacle`, then
// the tracks in their reported order.
void build_obstacle_list(const ExpansionResult& frontal, const TrackReports& tracks, ObstacleList* out);

}  // namespace loom
