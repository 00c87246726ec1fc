// Ideal pinhole camera for the synthetic-approach renderer: no distortion,
// square pixels, principal point at the image centre. Sized by its diagonal
// field of view because that is how the seed states its camera (seed 000,
// section 3.1: a 92 deg diagonal image, of which a 62 deg diagonal ROI is
// processed).
//
// Conventions (used by every host_sim renderer file):
// - camera axes: x right, y down, z forward along the optical axis;
// - continuous image coordinates: pixel (i, j) covers [i, i+1) x [j, j+1),
//   so its centre is (i + 0.5, j + 0.5) and the principal point of a
//   W x H image is (W/2, H/2). A plane edge projected to x lands between
//   pixel centres exactly where coverage is half, which keeps measured
//   widths unbiased.
#pragma once

namespace loom::host {

inline constexpr double kDefaultDiagonalFov_deg = 92.0;  // seed 000's camera

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

struct ImagePoint {
  double x_px = 0.0;
  double y_px = 0.0;
};

struct PinholeCamera {
  int width_px = 0;
  int height_px = 0;
  double focal_px = 0.0;  // same in x and y (square pixels)
  double cx_px = 0.0;     // principal point, continuous coordinates
  double cy_px = 0.0;
};

// f = (diagonal / 2) / tan(fov_diag / 2). Returns a camera with focal_px 0
// when the size is not positive or the field of view is outside (0, 180).
PinholeCamera make_pinhole_camera(int width_px, int height_px,
                                  double fov_diag_deg = kDefaultDiagonalFov_deg);

// Diagonal field of view back from the focal length (for reports and tests).
double diagonal_fov_deg(const PinholeCamera& camera);

// Projects a point in camera coordinates. False (and *out untouched) when the
// point is not in front of the camera (z <= 0).
bool project(const PinholeCamera& camera, const Vec3& point_m, ImagePoint* out);

// The camera-frame point at depth z_m that projects to (x_px, y_px).
Vec3 unproject(const PinholeCamera& camera, const ImagePoint& pixel, double z_m);

// Ray direction through continuous image point (x_px, y_px), scaled so that
// its z component is 1 (not unit length: hits are then origin + z * ray).
Vec3 ray_through(const PinholeCamera& camera, double x_px, double y_px);

// Projected length in pixels of a length_m segment parallel to the image
// plane at depth z_m: length * f / z.
double projected_length_px(const PinholeCamera& camera, double length_m, double z_m);

}  // namespace loom::host
