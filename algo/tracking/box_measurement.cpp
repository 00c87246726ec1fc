// See box_measurement.hpp.
#include "algo/tracking/box_measurement.hpp"

#include <cmath>

namespace loom {

namespace {
// Below this image length of the vertical's projection (normalised units
// per unit of the vertical) the vertical is along the line of sight.
constexpr double kMinVerticalImageLength = 1e-6;
}  // namespace

double image_vertical_angle_rad(const Eigen::Matrix3d& camera_from_ned, double u, double v) {
  // A point q + e d (d the down direction in camera axes) projects to
  // ((q_x + e d_x) / (q_z + e d_z), ...): at e = 0 its image direction is
  // (d_x - u d_z, d_y - v d_z) (times 1 / q_z).
  const Eigen::Vector3d d = camera_from_ned.col(2);
  const double a = d.x() - u * d.z();
  const double b = d.y() - v * d.z();
  if (std::hypot(a, b) < kMinVerticalImageLength) return 0.0;
  return std::atan2(a, b);
}

bool upright_extent(double w_px, double h_px, double phi_rad, double* upright_w_px, double* upright_h_px) {
  if (!std::isfinite(phi_rad) || std::fabs(phi_rad) > kMaxUprightCorrection_rad) return false;
  const double c = std::fabs(std::cos(phi_rad)), s = std::fabs(std::sin(phi_rad));
  const double det = c * c - s * s;
  const double w = (w_px * c - h_px * s) / det;
  const double h = (h_px * c - w_px * s) / det;
  if (!(w > 0.0) || !(h > 0.0)) return false;
  *upright_w_px = w;
  *upright_h_px = h;
  return true;
}

BearingMeasurement bearing_from_upright_box(double cx_px, double cy_px, double w_px, double h_px,
                                            const PinholeIntrinsics& camera, const Eigen::Matrix3d& camera_from_ned) {
  const double u = (cx_px - camera.cx_px) / camera.fx_px;
  const double v = (cy_px - camera.cy_px) / camera.fy_px;
  double w = w_px, h = h_px;
  // The angle is measured in normalised coordinates; with fx != fy the
  // image's own angle differs by the aspect, negligible for square pixels.
  upright_extent(w_px, h_px, image_vertical_angle_rad(camera_from_ned, u, v), &w, &h);
  return bearing_from_box(cx_px, cy_px, w, h, camera.fx_px, camera.fy_px, camera.cx_px, camera.cy_px);
}

}  // namespace loom
