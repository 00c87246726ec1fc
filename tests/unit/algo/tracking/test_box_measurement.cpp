// The box measurement along the object's upright axes
// (algo/tracking/box_measurement.hpp): a rolled rectangle's axis-aligned box
// solved back to the rectangle, the image angle of the world's vertical
// against a projected vertical segment, and the level camera's measurement
// left as it was.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>

#include "algo/common/rotation.hpp"
#include "algo/tracking/box_measurement.hpp"
#include "core/math_constants.hpp"

using namespace loom;

namespace {

// The axis-aligned box (px) of a W x H rectangle turned by phi in the image.
void rolled_box(double W, double H, double phi, double* w, double* h) {
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (int i = 0; i < 4; ++i) {
    const double x = ((i & 1) ? 0.5 : -0.5) * W, y = ((i & 2) ? 0.5 : -0.5) * H;
    const double rx = std::cos(phi) * x - std::sin(phi) * y, ry = std::sin(phi) * x + std::cos(phi) * y;
    x0 = std::fmin(x0, rx), x1 = std::fmax(x1, rx), y0 = std::fmin(y0, ry), y1 = std::fmax(y1, ry);
  }
  *w = x1 - x0;
  *h = y1 - y0;
}

Eigen::Matrix3d camera_from_ned(double roll, double pitch, double yaw) {
  return (ned_from_body(roll, pitch, yaw) * body_from_forward_camera(0.0)).transpose();
}

}  // namespace

TEST_CASE("box measurement: a rolled rectangle's axis-aligned box is solved back to the rectangle") {
  for (double deg : {-25.0, -8.0, -1.0, 0.0, 3.0, 8.0, 25.0}) {
    CAPTURE(deg);
    const double phi = deg * kRadPerDeg;
    double w = 0, h = 0;
    rolled_box(40.0, 16.0, phi, &w, &h);
    if (deg != 0.0) CHECK(std::sqrt(w * h) > std::sqrt(40.0 * 16.0) * 1.01);  // the box overstates the size
    double W = 0, H = 0;
    REQUIRE(upright_extent(w, h, phi, &W, &H));
    CHECK(W == doctest::Approx(40.0).epsilon(1e-9));
    CHECK(H == doctest::Approx(16.0).epsilon(1e-9));
  }
  // Beyond 30 deg the solve is not attempted (singular at 45 deg); a box no
  // rolled rectangle makes (a tall thin one read as rolled) is refused.
  double W = -1, H = -1;
  CHECK_FALSE(upright_extent(30.0, 30.0, 35.0 * kRadPerDeg, &W, &H));
  CHECK_FALSE(upright_extent(4.0, 40.0, 20.0 * kRadPerDeg, &W, &H));
  CHECK(W == -1.0);
  CHECK(H == -1.0);
}

TEST_CASE("box measurement: the image angle of the vertical matches a projected vertical segment") {
  const double attitudes[][3] = {{0.0, 0.0, 0.3}, {0.1, 0.0, 0.0}, {-0.12, -0.1, 1.0}, {0.05, 0.14, -2.0}};
  const double points[][2] = {{0.0, 0.0}, {0.4, -0.2}, {-0.5, 0.3}};
  for (const auto& a : attitudes) {
    const Eigen::Matrix3d C = camera_from_ned(a[0], a[1], a[2]);
    for (const auto& uv : points) {
      // A point at 10 m on the ray through (u, v) and one 1 cm below it, projected.
      const Eigen::Vector3d p_ned = C.transpose() * (10.0 * Eigen::Vector3d(uv[0], uv[1], 1.0));
      const Eigen::Vector3d q0 = C * p_ned, q1 = C * (p_ned + Eigen::Vector3d(0.0, 0.0, 0.01));
      const double du = q1.x() / q1.z() - q0.x() / q0.z(), dv = q1.y() / q1.z() - q0.y() / q0.z();
      CHECK(image_vertical_angle_rad(C, uv[0], uv[1]) == doctest::Approx(std::atan2(du, dv)).epsilon(1e-3));
    }
  }
  // A level camera sees the vertical straight down the image; a rolled one
  // sees it turned by the roll at the centre.
  CHECK(image_vertical_angle_rad(camera_from_ned(0.0, 0.0, 0.7), 0.0, 0.0) == doctest::Approx(0.0));
  CHECK(std::fabs(image_vertical_angle_rad(camera_from_ned(0.1, 0.0, 0.0), 0.0, 0.0)) == doctest::Approx(0.1));
}

TEST_CASE("box measurement: a level camera's measurement is bearing_from_box's; a rolled one's is the rectangle's") {
  const PinholeIntrinsics cam{200.0, 200.0, 160.0, 120.0, 320, 240};
  const BearingMeasurement level = bearing_from_upright_box(150.0, 110.0, 30.0, 12.0, cam, camera_from_ned(0, 0, 0.4));
  const BearingMeasurement plain = bearing_from_box(150.0, 110.0, 30.0, 12.0, 200.0, 200.0, 160.0, 120.0);
  CHECK((level - plain).norm() < 1e-12);
  // Rolled by 8 deg: the box of a 30 x 12 px rectangle at the centre.
  const double roll = 8.0 * kRadPerDeg;
  double w = 0, h = 0;
  rolled_box(30.0, 12.0, roll, &w, &h);
  const BearingMeasurement rolled = bearing_from_upright_box(160.0, 120.0, w, h, cam, camera_from_ned(roll, 0, 0));
  CHECK(rolled(2) == doctest::Approx(std::sqrt(30.0 * 12.0) / 200.0).epsilon(1e-6));
  CHECK(bearing_from_box(160.0, 120.0, w, h, 200.0, 200.0, 160.0, 120.0)(2) > 1.1 * rolled(2));
}
