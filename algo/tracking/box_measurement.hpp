// The obstacle state estimator's measurement from a track's box
// (docs/obstacle-state.md, "The box measurement"): bearing and angular size
// z = [u, v, s] (bearing_from_box, algo/tracking/bearing_ekf.hpp), the size
// taken from the box's extents along the object's own upright axes rather
// than the image's.
//
// Why: the detector's box is axis-aligned in the image. When the camera
// rolls by phi, an upright rectangle of image extents W x H (an obstacle
// stands or flies level: its edges along and across the world's vertical)
// has the axis-aligned box
//   w = W |cos phi| + H |sin phi|,   h = W |sin phi| + H |cos phi|,
// larger than W x H: sqrt(w h) reads 16 % large for a 2:1 rectangle at
// 8 deg of roll (the rendered scenes roll by up to 8 deg), and that error
// comes and goes with the roll, which the filter would read as range. The
// vehicle knows its roll, so the extents are solved for:
//   W = (w c - h s) / (c^2 - s^2),   H = (h c - w s) / (c^2 - s^2),
//   c = |cos phi|, s = |sin phi|,
// phi the image angle of the world's vertical at the box (not just the
// camera's roll: pitch and the bearing turn it too). A round object's box
// does not grow with roll, and the correction makes it smaller by
// 1 / (c + s) (8 % at 5 deg): the estimator's obstacles are taken as
// upright rectangles (a drone seen from the side, a person, a pole).
// Beyond max_upright_correction_rad the 2 x 2 solve is ill-conditioned
// (singular at 45 deg) and the box is taken as it is.
// Pure, no state.
#pragma once
#include <Eigen/Core>

#include "algo/tracking/bearing_ekf.hpp"
#include "core/camera_model.hpp"

namespace loom {

// |phi| above this (rad): no correction (c^2 - s^2 = cos 2 phi <= 0.5 at 30 deg).
inline constexpr double kMaxUprightCorrection_rad = 0.5235987755982988;

// The image angle (rad) of the world's down direction at normalised image
// point (u, v) for a camera whose axes are camera_from_ned (rows: the
// camera's x right, y down, z forward in NED): 0 when the vertical runs
// straight down the image, positive when it leans to the image's +x. 0 when
// the vertical is (nearly) along the line of sight.
double image_vertical_angle_rad(const Eigen::Matrix3d& camera_from_ned, double u, double v);

// The extents (px) of the upright rectangle whose image-axis-aligned box at
// image angle phi is w x h; false (and w, h unchanged) when |phi| is beyond
// kMaxUprightCorrection_rad or the solve gives a non-positive extent (the
// box is not such a rectangle's).
bool upright_extent(double w_px, double h_px, double phi_rad, double* upright_w_px, double* upright_h_px);

// bearing_from_box of the box (px) with its size from upright_extent at the
// box's vertical angle (the box as it is when the correction does not apply).
BearingMeasurement bearing_from_upright_box(double cx_px, double cy_px, double w_px, double h_px,
                                            const PinholeIntrinsics& camera, const Eigen::Matrix3d& camera_from_ned);

}  // namespace loom
