// See track_reporting.hpp.
#include "algo/tracking/track_reporting.hpp"

#include <cmath>

namespace loom {

bool report_track(const TrackReport& track, double changed_fraction, const TrackReportingConfig& config) {
  if (track.updated) return true;
  const double size_px = std::sqrt(static_cast<double>(track.w_px) * static_cast<double>(track.h_px));
  if (track.centre_std_px > config.coast_max_centre_std_rel * size_px) return false;
  if (config.coast_min_changed_fraction > 0.0 && changed_fraction >= 0.0 &&
      changed_fraction < config.coast_min_changed_fraction)
    return false;
  return true;
}

}  // namespace loom
