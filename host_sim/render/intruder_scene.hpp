// Synthetic ground truth for moving-obstacle detection: a moving
// camera over a textured world with up to kMaxIntruders small moving
// objects ("intruders", drone-sized), and the exact per-frame box of each
// object's visible extent.
//
// The world (metres; x right, y down, z forward, the camera's axes at rest):
//   - a ground plane y = ground_y_m far below the camera (30-80 m; aerial
//     photo, mirrored tiling) and a vertical backdrop plane z = backdrop_z_m
//     far ahead (150-300 m; a building or poster photo), meeting at an
//     antialiased horizon. Both are far compared with the camera's
//     translation, so the background's image motion is one homography to a
//     few hundredths of a pixel a frame: the assumption of seed 001's
//     detector (docs/moving-obstacles.md, "Rendered intruder set");
//   - optionally a pole: a tall vertical textured strip standing on the
//     ground, nearer than some object's path, so that object is briefly
//     occluded (the pole, a few metres away, has some parallax: a static thing a
//     detector must not call moving);
//   - 1 to 4 objects: fronto-parallel textured rectangles (0.3-0.8 m wide)
//     moving in straight lines at constant velocity in the world. Each is
//     made to cross the view, approach (grow) or recede (shrink), the last
//     two also moving across the image; depths are
//     drawn so that the unclipped projected box is 8 to 60 px on its longer
//     side in every frame where any of it is in the image.
// The camera's six degrees of freedom each follow offset + rate * t +
// amplitude * sin(2 pi hz t + phase): slow forward flight (<= 0.8 m/s) with
// little drift and sway, pan (yaw), tilt and roll. Everything is drawn from SeededRandom streams of
// (seed, sequence index), so the same seed gives the same bytes; the
// static-scene variant (with_objects = false) draws the same camera and
// background as its object variant and no objects.
//
// Rendering casts one ray per pixel, composites the surfaces front to back
// with antialiased edges (pixel coverage from the edge distance over the
// pixel's footprint), samples textures through their mip pyramids
// (host_sim/render/texture.hpp) and adds Gaussian sensor noise.
//
// Truth box of an object in a frame: the bounding box of its projected
// rectangle (its four corners through the pinhole: a projected plane quad
// is a quad, so this is exact), clipped to the image [0, W] x [0, H]. When a
// nearer surface hides part of it, the box is further cut to the bounding
// box of the pixels where the object is what is seen (its share of the
// pixel >= 0.5), i.e. its visible extent at pixel resolution. An object
// with fewer than kMinVisiblePixels such pixels (out of frame, fully
// occluded, a sliver at the border) has no box that frame. Ids are 1-based
// and persist over the sequence.
//
// Host tool: textures and the sequence description use std::vector and
// std::string, built once in IntruderScene::init; render() does not allocate.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/image_view.hpp"
#include "host_sim/render/pinhole_camera.hpp"
#include "host_sim/render/texture.hpp"

namespace loom::host {

inline constexpr int kMaxIntruders = 4;
// Fewer visible pixels than this and the object has no truth row that frame.
inline constexpr int kMinVisiblePixels = 4;

enum class IntruderMotion : std::uint8_t {
  kCrossing,     // enters on one side, leaves on the other, at a roughly constant depth
  kApproaching,  // in view, depth falls over the clip (grows to up to max_object_px)
  kReceding,     // in view, depth rises over the clip (shrinks to min_object_px)
};
const char* to_string(IntruderMotion motion);

// What the caller chooses; the rest of a sequence is drawn from the seed.
struct IntruderSetSpec {
  int width_px = 320;
  int height_px = 240;
  double fov_diag_deg = kDefaultDiagonalFov_deg;
  double fps = 30.0;
  // 3 s per sequence: an approaching or receding object crosses half the
  // image over the clip (>= 1.5 px a frame at 320 px), see intruder_scene.cpp.
  int frames = 90;           // per sequence
  std::uint32_t seed = 1;
  bool with_objects = true;  // false: the static-scene variant (no objects, empty truth)
  std::string textures_dir;  // "" or missing files: procedural textures
  double noise_sigma = 1.5;  // grey levels
  double min_object_px = 8.0;   // longer side of an object's unclipped box, whenever in view
  double max_object_px = 60.0;
  // The camera's forward speed is drawn in [0, this] (m/s). 0.8 m/s keeps
  // the background's image motion one homography (seed 001's detector
  // assumption, see intruder_scene.cpp); the obstacle-state evaluation
  // (loom_sim state-eval) raises it to give the estimator own motion to
  // range against, and uses only the truth boxes.
  double max_forward_speed_mps = 0.8;
};

bool validate(const IntruderSetSpec& spec, std::string* error);

// One degree of freedom: offset + rate * t + amplitude * sin(2 pi hz t + phase).
struct SmoothLaw {
  double offset = 0.0;
  double rate = 0.0;
  double amplitude = 0.0;
  double hz = 0.0;
  double phase_rad = 0.0;
  double at(double t_s) const;
  // d/dt of at(t_s): rate + 2 pi hz amplitude cos(2 pi hz t + phase).
  double rate_at(double t_s) const;
};

// Camera path: position in metres, angles in radians. pan + turns right
// (about the world's down axis), tilt + looks down, roll + turns the image
// clockwise; applied as R = R_pan * R_tilt * R_roll (camera to world).
struct CameraPath {
  SmoothLaw x_m, y_m, z_m;
  SmoothLaw pan_rad, tilt_rad, roll_rad;
};

struct CameraState {
  Vec3 position_m;
  double world_from_camera[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
};
CameraState camera_state_at(const CameraPath& path, double t_s);
// The camera's velocity in the world (m/s), the derivative of its position
// laws: the own motion an estimator is given (the truth, as the autopilot's
// velocity would be).
Vec3 camera_velocity_at(const CameraPath& path, double t_s);
// Camera coordinates of a world point, and back.
Vec3 to_camera(const CameraState& camera, const Vec3& world_m);
Vec3 to_world(const CameraState& camera, const Vec3& camera_m);

struct IntruderObject {
  int id = 0;  // 1-based, the truth.csv id
  IntruderMotion motion = IntruderMotion::kCrossing;
  double width_m = 0.5;
  double height_m = 0.3;
  Vec3 start_m;        // centre at t = 0 (world)
  Vec3 velocity_mps;   // constant
  std::string texture_name;
  double texture_u = 0.5;         // centre of the texture window (normalised)
  double texture_v = 0.5;
  double texture_span = 0.4;      // window width as a fraction of the texture's width
  double grey_offset = 0.0;       // value = mean + offset + gain * (texel - mean)
  double grey_gain = 1.0;
  Vec3 centre_at(double t_s) const;
};

struct IntruderPole {
  bool present = false;
  double x_m = 0.0;
  double z_m = 10.0;
  double half_width_m = 0.2;
  double height_m = 12.0;  // above the ground
  std::string texture_name;
};

// A fully drawn sequence: everything the renderer needs.
struct IntruderSequence {
  IntruderSetSpec set;
  int index = 0;
  CameraPath camera;
  double ground_y_m = 3.0;
  double backdrop_z_m = 40.0;
  std::string ground_texture;
  std::string backdrop_texture;
  double ground_tile_m = 24.0;    // one texture copy, metres
  double backdrop_tile_m = 30.0;
  double brightness_gain = 1.0;
  IntruderPole pole;
  int object_count = 0;
  IntruderObject objects[kMaxIntruders];
};

// Draws sequence `index` of the set (deterministic in (spec.seed, index)).
// False when the spec is invalid or no object placement satisfies the size
// limits (only for extreme specs).
bool make_intruder_sequence(const IntruderSetSpec& spec, int index, IntruderSequence* out, std::string* error);

// An axis-aligned box in continuous image coordinates (top-left origin).
struct PixelBox {
  double x_px = 0.0;
  double y_px = 0.0;
  double w_px = 0.0;
  double h_px = 0.0;
};

// Bounding box of object `object`'s projected rectangle at frame_index
// (0-based), not clipped; false when a corner is not in front of the camera.
bool projected_object_box(const IntruderSequence& sequence, const PinholeCamera& camera, int object,
                          int frame_index, PixelBox* out);

struct IntruderBox {
  int id = 0;
  PixelBox box;                // visible extent, clipped to the image (the truth.csv row)
  PixelBox unclipped;          // the whole projected rectangle
  int visible_pixels = 0;      // pixels where the object is what is seen
  bool occluded = false;       // some of its in-image pixels are hidden by a nearer surface
};

struct IntruderFrameTruth {
  int frame = 0;  // 1-based: the N of frame_N.pgm
  double t_s = 0.0;
  int count = 0;
  IntruderBox boxes[kMaxIntruders];
};

class IntruderScene {
 public:
  bool init(const IntruderSequence& sequence, std::string* error);

  const IntruderSequence& sequence() const { return sequence_; }
  const PinholeCamera& camera() const { return camera_; }
  int frame_count() const { return sequence_.set.frames; }

  // Renders frame_index (0-based) into `out` (exactly width x height) and
  // fills *truth (not optional: the visible extent comes from the render).
  // False for a bad index or image size. Deterministic.
  bool render(int frame_index, const MutableGreyImage& out, IntruderFrameTruth* truth) const;

 private:
  const Texture& texture(int slot) const { return textures_[static_cast<std::size_t>(slot)]; }
  int texture_slot(const std::string& name) const;
  // One frame's rendering, in the order render() calls them.
  struct ObjectFrame;
  struct Layer;
  struct FrameRays;
  void frame_objects(const CameraState& state, double t_s, ObjectFrame* objects) const;
  double background_along(const FrameRays& rays, const Vec3& d, double length2, double* t_background) const;
  int layers_along(const FrameRays& rays, const Vec3& d, double length2, double t_background, int x, int y,
                   const ObjectFrame* objects, Layer* layers) const;
  static double composite(Layer* layers, int layer_count, int x, int y, ObjectFrame* objects, double* remaining);
  void fill_truth(int frame_index, double t_s, const ObjectFrame* objects, IntruderFrameTruth* truth) const;

  IntruderSequence sequence_;
  PinholeCamera camera_;
  std::vector<std::string> texture_names_;
  std::vector<Texture> textures_;
  int ground_slot_ = 0;
  int backdrop_slot_ = 0;
  int pole_slot_ = 0;
  int object_slots_[kMaxIntruders] = {};
};

// The sequence as "key = value" lines (scene.txt).
std::string describe(const IntruderSequence& sequence);

// truth.csv rows "frame,x,y,w,h,id" (no header) for one frame, appended to *csv.
inline constexpr const char* kIntruderTruthCsvHeader = "frame,x,y,w,h,id";
void append_truth_rows(const IntruderFrameTruth& truth, std::string* csv);

// Renders the sequence into dir: frame_N.pgm, timestamps.txt, truth.csv, scene.txt.
bool render_intruder_recording(const IntruderSequence& sequence, const std::string& dir, std::string* error);

}  // namespace loom::host
