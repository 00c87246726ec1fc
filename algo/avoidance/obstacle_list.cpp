// See obstacle_list.hpp.
#include "algo/avoidance/obstacle_list.hpp"

namespace loom {

const char* to_string(ObstacleSource source) {
  return source == ObstacleSource::kFrontal ? "frontal" : "track";
}

void build_obstacle_list(const ExpansionResult& frontal, const TrackReports& tracks, ObstacleList* out) {
  out->clear();
  if (frontal.obstacle) {
    ObstacleEntry e;
    e.source = ObstacleSource::kFrontal;
    const auto ox = static_cast<float>(frontal.roi.x), oy = static_cast<float>(frontal.roi.y);
    e.box_px = BoundingBox{frontal.obstacle_box.min_x + ox, frontal.obstacle_box.min_y + oy,
                           frontal.obstacle_box.max_x + ox, frontal.obstacle_box.max_y + oy};
    if (frontal.interval_s > 0.0 && frontal.scale > 0.0)
      e.expansion_rate_per_s = static_cast<float>((frontal.scale - 1.0) / frontal.interval_s);
    e.ttc_s = static_cast<float>(frontal.ttc_s);
    out->push_back(e);
  }
  for (const TrackReport& t : tracks) {
    ObstacleEntry e;
    e.source = ObstacleSource::kTrack;
    e.id = t.id;
    e.box_px = t.box();
    e.vx_pxps = t.vx_pxps;
    e.vy_pxps = t.vy_pxps;
    e.expansion_rate_per_s = t.expansion_rate_per_s;
    e.ttc_s = t.time_to_contact_s;
    e.coasting = !t.updated;
    out->push_back(e);
  }
}

}  // namespace loom
