// The background-subtracted image of seed 001, section III.1.b.i:
//
//     B_{t-1} = 1/2 |F_{t-1} - G_{t-1} o F_{t-2}| + 1/2 |F_{t-1} - (G_t)^-1 o F_t|
//
// with G_{t-1} the background motion F_{t-2} -> F_{t-1} and G_t the motion
// F_{t-1} -> F_t (both from fit_homography_ransac on corner tracks, section
// III.1.a.iii), and "G o F" the image F carried forward by G, i.e.
// (G o F)(x) = F(G^-1 x). So the two warps read
//     (G_{t-1} o F_{t-2})(x) = F_{t-2}(G_{t-1}^-1 x)  and  ((G_t)^-1 o F_t)(x) = F_t(G_t x),
// both resampled by warp_perspective (bilinear, pixel centres at integers).
// B is computed for the middle frame F_{t-1}, as in the seed, so that the
// forward and backward compensation errors average out.
// Departures, and why:
//  - Integer arithmetic: B = (d1 + d2 + 1) / 2 with d = |difference| in grey
//    levels, i.e. the seed's formula rounded half up to 8 bits.
//  - Where either warped frame has no source pixel (it came from outside
//    F_{t-2} or F_t) the formula is undefined; there B = 0 and the output
//    validity mask is 0, so the border strips the camera motion uncovers
//    are never taken for motion.
#pragma once
#include "algo/motion/homography.hpp"
#include "core/image_view.hpp"

namespace loom {

// All three images the size of F_{t-1}, owned by the caller (frame pool).
struct BackgroundSubtractionBuffers {
  MutableGreyImage warped;        // scratch: a neighbour frame warped onto F_{t-1}
  MutableGreyImage warped_valid;  // scratch: that warp's validity (255 / 0)
  MutableGreyImage valid;         // out: 255 where both terms of B exist, else 0
};

// Writes B_{t-1} into `b` (size of F_{t-1}). False, writing nothing, when
// the frames or buffers differ in size from F_{t-1} or G_{t-1} is singular.
bool background_subtracted(GreyImageView f_tm2, GreyImageView f_tm1, GreyImageView f_t, const Homography& g_tm1,
                           const Homography& g_t, const BackgroundSubtractionBuffers& buffers, MutableGreyImage b);

}  // namespace loom
