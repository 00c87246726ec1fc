// The warping operation "G o F" of seed 001 (section III.1.a.iii: "o is the
// warping operation"; used by the background-subtracted image of III.1.b.i):
// an 8-bit grey image resampled through a homography with bilinear
// interpolation. Written here because the design card keeps OpenCV's
// imgproc (cv::warpPerspective) out.
//
// Conventions (the places where warps usually go wrong):
//  - The function takes the map FROM DESTINATION PIXEL TO SOURCE PIXEL:
//        dst(x, y) = src(M (x, y))            with M = dst_to_src.
//    So to move an image forward by G (src -> dst, e.g. "G o F" in the
//    seed, the image F seen through the motion G), pass M = G^-1
//    (invert_homography). Taking the inverse map makes each destination
//    pixel one evaluation and leaves the inversion, which can fail, to the
//    caller.
//  - Pixel centres are at integer coordinates: pixel (i, j) covers
//    [i - 1/2, i + 1/2] x [j - 1/2, j + 1/2], the convention of the feature
//    points the homography is fitted on, so a homography from
//    fit_homography_ransac applies to pixel indices as they are.
//  - Out-of-image policy: a destination pixel is valid when its source
//    point lies where bilinear interpolation needs no extrapolation,
//    0 <= sx <= w - 1 and 0 <= sy <= h - 1, and in front of the camera
//    (third homogeneous coordinate > 0). Invalid pixels get `fill_value`
//    and, if a mask is given, 0 in it (255 for valid ones).
// Departure: none from the seed (which does not specify the resampling);
// bilinear is the usual choice and enough for 1-2 grey levels of error on
// smooth backgrounds.
// Speed (640 x 480 in about 1.7 ms on the development host): one
// reciprocal per pixel; the row start in double, the projective coordinates
// along the row as start + x * column 0 in float (no accumulated drift,
// error under 1e-3 px at 1280 px); float bilinear.
#pragma once
#include <cstdint>

#include "algo/motion/homography.hpp"
#include "core/image_view.hpp"

namespace loom {

// `valid_mask` is optional (data == nullptr); when given it must have the
// size of `dst`. False, writing nothing, when `src` is not a valid view of
// at least 2 x 2 pixels, `dst` has no pixels, or the mask size differs.
bool warp_perspective(GreyImageView src, const Homography& dst_to_src, std::uint8_t fill_value,
                      MutableGreyImage dst, MutableGreyImage valid_mask = MutableGreyImage{});

}  // namespace loom
