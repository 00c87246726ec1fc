// Requirements of the world renderer (host_sim/render/world_renderer): objects
// appear where the pinhole projection puts them (panel width W f / Z, boxes,
// cylinders, yaw, pitch and roll, moving objects), the horizon of a level
// camera is the centre row, untextured faces stay distinguishable, renders
// are deterministic, and noise, light gain and motion blur do what their
// parameters say. Timings are printed, never asserted.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "host_sim/render/world_renderer.hpp"

namespace {

using loom::GreyImageView;
using loom::MutableGreyImage;
using namespace loom::host;

constexpr int kWidth_px = 320;
constexpr int kHeight_px = 240;

struct Image {
  std::vector<std::uint8_t> pixels;
  MutableGreyImage view;
  Image(int width_px, int height_px)
      : pixels(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px)),
        view{pixels.data(), width_px, height_px, width_px} {}
  int at(int x, int y) const { return view.view().at(x, y); }
};

// A room so large that its walls sit at the horizon, everything black: what
// is white in the image is the object under test.
World black_world() {
  World world;
  world.environment.kind = EnvironmentKind::kIndoor;
  world.environment.room_min_x_m = -1e4;
  world.environment.room_max_x_m = 1e5;
  world.environment.room_half_width_m = 1e5;
  world.environment.ceiling_m = 1e4;
  world.environment.ground_texture = "black";
  world.environment.wall_texture = "black";
  world.environment.ceiling_texture = "black";
  return world;
}

// The same room with a white floor: the horizon is the white/black boundary.
World white_floor_world() {
  World world = black_world();
  world.environment.ground_texture = "white";
  return world;
}

// Grey 128 everywhere: what the sensor model adds is all there is to see.
World grey_world() {
  World world = black_world();
  world.environment.ground_texture = "grey";
  world.environment.wall_texture = "grey";
  world.environment.ceiling_texture = "grey";
  return world;
}

SceneObject white_object(ShapeKind shape, double x_m, double y_m, double bottom_m, WorldVec size_m) {
  SceneObject o;
  o.shape = shape;
  o.x_m = x_m;
  o.y_m = y_m;
  o.bottom_m = bottom_m;
  o.size_m = size_m;
  o.texture_name = "white";
  return o;
}

// A white panel whose front face is at x = front_m.
SceneObject white_panel(double front_m, double y_m, double width_m, double height_m) {
  constexpr double kThickness_m = 0.02;
  return white_object(ShapeKind::kPanel, front_m + 0.5 * kThickness_m, y_m, 0.0,
                      WorldVec{kThickness_m, width_m, height_m});
}

CameraPose level_pose_at(double x_m, double y_m, double height_m) {
  CameraPose pose;
  pose.position_ned_m = WorldVec{x_m, y_m, -height_m};
  return pose;
}

Image render_world(const World& world, double t_s, const CameraPose& pose,
                   const CameraPose* exposure_end = nullptr, int width_px = kWidth_px,
                   int height_px = kHeight_px, std::uint64_t frame_seed = 1) {
  WorldRenderer renderer;
  std::string error;
  REQUIRE_MESSAGE(renderer.init(world, width_px, height_px, kDefaultDiagonalFov_deg, &error), error);
  Image image(width_px, height_px);
  REQUIRE(renderer.render(t_s, pose, frame_seed, image.view, exposure_end));
  return image;
}

double focal_px() { return loom::intrinsics_from_diagonal_fov(kWidth_px, kHeight_px, kDefaultDiagonalFov_deg).fx_px; }

// White coverage summed along a row or a column (edges are antialiased, so
// the sum of a white-on-black run is its length in pixels).
double row_coverage_px(const Image& image, int y) {
  double sum = 0.0;
  for (int x = 0; x < image.view.width_px; ++x) sum += image.at(x, y) / 255.0;
  return sum;
}
double column_coverage_px(const Image& image, int x) {
  double sum = 0.0;
  for (int y = 0; y < image.view.height_px; ++y) sum += image.at(x, y) / 255.0;
  return sum;
}
// The horizon's row (continuous) in column x of a white floor under black:
// the floor covers the column from the horizon down.
double horizon_row_px(const Image& image, int x) { return image.view.height_px - column_coverage_px(image, x); }

// Pixel-edge extent [lo, hi) of the pixels brighter than half white in row y
// (-1, -1 when none): an edge at continuous x = e makes pixels with centres
// beyond e more than half covered.
struct Span {
  int lo = -1;
  int hi = -1;
};
Span bright_span_in_row(const Image& image, int y) {
  Span s;
  for (int x = 0; x < image.view.width_px; ++x) {
    if (image.at(x, y) > 127) {
      if (s.lo < 0) s.lo = x;
      s.hi = x + 1;
    }
  }
  return s;
}
Span bright_span_in_column(const Image& image, int x) {
  Span s;
  for (int y = 0; y < image.view.height_px; ++y) {
    if (image.at(x, y) > 127) {
      if (s.lo < 0) s.lo = y;
      s.hi = y + 1;
    }
  }
  return s;
}

// Projected bounding rectangle of a box's 8 corners.
struct Rect {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
};
Rect projected_bounds(const WorldRenderer& renderer, const CameraPose& pose, const WorldBox& b) {
  Rect r;
  for (int corner = 0; corner < 8; ++corner) {
    const WorldVec c{(corner & 1) != 0 ? b.max.x : b.min.x, (corner & 2) != 0 ? b.max.y : b.min.y,
                     (corner & 4) != 0 ? b.max.z : b.min.z};
    ImagePoint p;
    REQUIRE(project(renderer.camera(), pose, c, &p));
    r.x0 = std::min(r.x0, p.x_px);
    r.x1 = std::max(r.x1, p.x_px);
    r.y0 = std::min(r.y0, p.y_px);
    r.y1 = std::max(r.y1, p.y_px);
  }
  return r;
}

double mean_of(const Image& image) {
  double sum = 0.0;
  for (std::uint8_t v : image.pixels) sum += v;
  return sum / static_cast<double>(image.pixels.size());
}

double std_of(const Image& image) {
  const double mean = mean_of(image);
  double sum = 0.0;
  for (std::uint8_t v : image.pixels) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(image.pixels.size()));
}

// Ten obstacles of every shape along the first 30 m of a corridor.
World ten_obstacles(EnvironmentKind kind, const std::string& textures_dir) {
  World world;
  world.environment.kind = kind;
  world.textures_dir = textures_dir;
  const char* names[] = {"graf1", "box_in_scene", "box", "board", "leuvenA"};
  for (int i = 0; i < 10; ++i) {
    SceneObject o;
    o.texture_name = names[i % 5];
    o.x_m = 4.0 + 2.7 * i;
    o.y_m = (i % 3 - 1) * 1.8;
    switch (i % 5) {
      case 0: o.shape = ShapeKind::kPanel; o.size_m = WorldVec{0.05, 0.6, 1.75}; break;
      case 1: o.shape = ShapeKind::kBox; o.size_m = WorldVec{0.8, 0.8, 1.0}; break;
      case 2: o.shape = ShapeKind::kCylinder; o.size_m = WorldVec{0.5, 0.5, 3.0}; break;
      case 3:
        o.shape = ShapeKind::kTree;
        o.size_m = WorldVec{0.3, 0.3, 4.0};
        o.crown_diameter_m = 2.0;
        o.crown_height_m = 2.0;
        break;
      default:
        o.shape = ShapeKind::kBox;
        o.bottom_m = 1.9;
        o.size_m = WorldVec{0.2, 2.5, 0.6};
        o.obstacle_class = ObstacleClass::kHanging;
        break;
    }
    world.objects.push_back(o);
  }
  world.objects[3].untextured = true;  // the paper's failure case among them
  return world;
}

bool is_directory(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

}  // namespace

TEST_CASE("world renderer: a panel W wide at depth Z straight ahead is W f / Z px wide") {
  constexpr double kWidth_m = 1.0;
  constexpr double kHeight_m = 1.7;
  for (double depth_m : {2.0, 4.0, 9.0}) {
    World world = black_world();
    world.objects.push_back(white_panel(depth_m, 0.0, kWidth_m, kHeight_m));
    const Image image = render_world(world, 0.0, level_pose_at(0.0, 0.0, 0.5 * kHeight_m));
    const double f = focal_px();
    CAPTURE(depth_m);
    CHECK(std::fabs(row_coverage_px(image, kHeight_px / 2) - kWidth_m * f / depth_m) < 1.0);
    CHECK(std::fabs(column_coverage_px(image, kWidth_px / 2) - kHeight_m * f / depth_m) < 1.0);
    // Centred: as much of it left of the principal point as right.
    const Span span = bright_span_in_row(image, kHeight_px / 2);
    CHECK(std::abs((span.lo + span.hi) - kWidth_px) <= 1);
  }
}

TEST_CASE("world renderer: an off-axis box covers the projection of its corners") {
  World world = black_world();
  world.objects.push_back(white_object(ShapeKind::kBox, 6.0, 1.2, 0.3, WorldVec{1.0, 1.0, 1.0}));
  const CameraPose pose = level_pose_at(0.0, 0.0, 0.6);
  WorldRenderer renderer;
  REQUIRE(renderer.init(world, kWidth_px, kHeight_px, kDefaultDiagonalFov_deg, nullptr));
  Image image(kWidth_px, kHeight_px);
  REQUIRE(renderer.render(0.0, pose, 1, image.view));
  const Rect expected = projected_bounds(renderer, pose, object_bounds(world.objects[0], 0.0));
  // The row through the box's middle; the column through its front face's
  // centre (the front face's top and bottom edges are horizontal lines).
  const int mid_y = static_cast<int>(0.5 * (expected.y0 + expected.y1));
  ImagePoint front;
  REQUIRE(project(renderer.camera(), pose, WorldVec{5.5, 1.2, -0.8}, &front));
  const Span columns = bright_span_in_row(image, mid_y);
  const Span rows = bright_span_in_column(image, static_cast<int>(front.x_px));
  CHECK(expected.x0 > kWidth_px / 2);  // right of the centre: +y is right
  CHECK(std::fabs(columns.lo - expected.x0) <= 1.0);
  CHECK(std::fabs(columns.hi - expected.x1) <= 1.0);
  // The camera is between the box's bottom and top: neither is visible.
  ImagePoint top, bottom;
  REQUIRE(project(renderer.camera(), pose, WorldVec{5.5, 1.2, -1.3}, &top));
  REQUIRE(project(renderer.camera(), pose, WorldVec{5.5, 1.2, -0.3}, &bottom));
  CHECK(std::fabs(rows.lo - top.y_px) <= 1.0);
  CHECK(std::fabs(rows.hi - bottom.y_px) <= 1.0);
}

TEST_CASE("world renderer: a cylinder's silhouette is the tangent lines from the camera") {
  constexpr double kDepth_m = 6.0;
  constexpr double kOffset_m = -1.0;  // left
  constexpr double kRadius_m = 0.4;
  World world = black_world();
  SceneObject pillar = white_object(ShapeKind::kCylinder, kDepth_m, kOffset_m, 0.0,
                                    WorldVec{2 * kRadius_m, 2 * kRadius_m, 3.0});
  world.objects.push_back(pillar);
  const Image image = render_world(world, 0.0, level_pose_at(0.0, 0.0, 1.0));
  const double f = focal_px();
  const double centre_rad = std::atan2(kOffset_m, kDepth_m);
  const double half_rad = std::asin(kRadius_m / std::hypot(kDepth_m, kOffset_m));
  const double left_px = 0.5 * kWidth_px + f * std::tan(centre_rad - half_rad);
  const double right_px = 0.5 * kWidth_px + f * std::tan(centre_rad + half_rad);
  for (int y : {kHeight_px / 2, kHeight_px / 2 + 30}) {
    const Span span = bright_span_in_row(image, y);
    CAPTURE(y);
    CHECK(std::fabs(span.lo - left_px) <= 1.0);
    CHECK(std::fabs(span.hi - right_px) <= 1.0);
  }
}

TEST_CASE("world renderer: a level camera sees the horizon on the centre row") {
  const Image image = render_world(white_floor_world(), 0.0, level_pose_at(0.0, 0.0, 1.5));
  for (int x : {10, kWidth_px / 2, kWidth_px - 10}) {
    CAPTURE(x);
    CHECK(std::fabs(horizon_row_px(image, x) - 0.5 * kHeight_px) < 0.5);
  }
}

TEST_CASE("world renderer: pitching up moves the horizon down by f tan(pitch)") {
  constexpr double kPitch_rad = 0.1;
  CameraPose pose = level_pose_at(0.0, 0.0, 1.5);
  pose.pitch_rad = kPitch_rad;
  const Image image = render_world(white_floor_world(), 0.0, pose);
  CHECK(std::fabs(horizon_row_px(image, kWidth_px / 2) - (0.5 * kHeight_px + focal_px() * std::tan(kPitch_rad))) <
        0.5);
}

TEST_CASE("world renderer: rolling right tilts the horizon up on the right by tan(roll)") {
  constexpr double kRoll_rad = 0.2;
  CameraPose pose = level_pose_at(0.0, 0.0, 1.5);
  pose.roll_rad = kRoll_rad;
  const Image image = render_world(white_floor_world(), 0.0, pose);
  const int left_x = 30;
  const int right_x = kWidth_px - 30;
  const double left_row = horizon_row_px(image, left_x);
  const double right_row = horizon_row_px(image, right_x);
  CHECK(right_row < left_row);
  CHECK((left_row - right_row) / (right_x - left_x) == doctest::Approx(std::tan(kRoll_rad)).epsilon(0.02));
  // The horizon still passes through the principal point.
  CHECK(std::fabs(horizon_row_px(image, kWidth_px / 2) - 0.5 * kHeight_px) < 0.5 + std::tan(kRoll_rad));
}

TEST_CASE("world renderer: yawing right moves an object left, to where projection puts it") {
  World world = black_world();
  world.objects.push_back(white_panel(5.0, 0.0, 1.0, 1.7));
  CameraPose pose = level_pose_at(0.0, 0.0, 0.85);
  pose.yaw_rad = 0.15;
  WorldRenderer renderer;
  REQUIRE(renderer.init(world, kWidth_px, kHeight_px, kDefaultDiagonalFov_deg, nullptr));
  Image image(kWidth_px, kHeight_px);
  REQUIRE(renderer.render(0.0, pose, 1, image.view));
  ImagePoint left, right;
  REQUIRE(project(renderer.camera(), pose, WorldVec{5.0, -0.5, -0.85}, &left));
  REQUIRE(project(renderer.camera(), pose, WorldVec{5.0, 0.5, -0.85}, &right));
  const Span span = bright_span_in_row(image, kHeight_px / 2);
  CHECK(span.hi < kWidth_px / 2);  // wholly left of the centre
  CHECK(std::fabs(span.lo - left.x_px) <= 1.0);
  CHECK(std::fabs(span.hi - right.x_px) <= 1.0);
}

TEST_CASE("world renderer: a moving object is drawn where its velocity has taken it") {
  constexpr double kDepth_m = 5.0;
  World world = black_world();
  SceneObject walker = white_panel(kDepth_m, -1.0, 0.5, 1.7);
  walker.velocity_mps = WorldVec{0.0, 1.0, 0.0};
  walker.motion_start_s = 0.5;
  world.objects.push_back(walker);
  const CameraPose pose = level_pose_at(0.0, 0.0, 0.85);
  const Span before = bright_span_in_row(render_world(world, 0.5, pose), kHeight_px / 2);
  const Span after = bright_span_in_row(render_world(world, 1.5, pose), kHeight_px / 2);  // 1 m to the right
  const double f = focal_px();
  CHECK(std::fabs(before.lo - (0.5 * kWidth_px - 1.25 * f / kDepth_m)) <= 1.0);
  CHECK(std::fabs(after.lo - (0.5 * kWidth_px - 0.25 * f / kDepth_m)) <= 1.0);
}

TEST_CASE("world renderer: the faces of an untextured box differ by their shading") {
  World world = grey_world();
  SceneObject box = white_object(ShapeKind::kBox, 4.0, 1.5, 0.0, WorldVec{1.0, 1.0, 1.0});
  box.untextured = true;
  box.flat_grey = 128;  // the same grey as the room: only shading tells it apart
  world.objects.push_back(box);
  CameraPose pose = level_pose_at(0.0, 0.0, 0.5);
  WorldRenderer renderer;
  REQUIRE(renderer.init(world, kWidth_px, kHeight_px, kDefaultDiagonalFov_deg, nullptr));
  Image image(kWidth_px, kHeight_px);
  REQUIRE(renderer.render(0.0, pose, 1, image.view));
  // A pixel on the front face (x = 3.5) and one on the left side (y = 1.0).
  ImagePoint front, side;
  REQUIRE(project(renderer.camera(), pose, WorldVec{3.5, 1.7, -0.5}, &front));
  REQUIRE(project(renderer.camera(), pose, WorldVec{4.2, 1.0, -0.5}, &side));
  const int front_grey = image.at(static_cast<int>(front.x_px), static_cast<int>(front.y_px));
  const int side_grey = image.at(static_cast<int>(side.x_px), static_cast<int>(side.y_px));
  CHECK(front_grey == 128);
  CHECK(std::abs(front_grey - side_grey) >= 10);
}

TEST_CASE("world renderer: the same inputs give the same bytes, another frame seed other noise") {
  World world = ten_obstacles(EnvironmentKind::kOutdoor, "");
  world.environment.noise_sigma = 3.0;
  CameraPose pose = level_pose_at(1.0, 0.2, 1.4);
  pose.yaw_rad = 0.05;
  pose.roll_rad = -0.03;
  const Image a = render_world(world, 0.7, pose, nullptr, kWidth_px, kHeight_px, 42);
  const Image b = render_world(world, 0.7, pose, nullptr, kWidth_px, kHeight_px, 42);
  const Image c = render_world(world, 0.7, pose, nullptr, kWidth_px, kHeight_px, 43);
  CHECK(a.pixels == b.pixels);
  CHECK(a.pixels != c.pixels);
}

TEST_CASE("world renderer: sensor noise has the set sigma and no bias") {
  constexpr double kSigma = 6.0;
  World world = grey_world();
  const CameraPose pose = level_pose_at(0.0, 0.0, 1.0);
  const Image clean = render_world(world, 0.0, pose);
  world.environment.noise_sigma = kSigma;
  const Image noisy = render_world(world, 0.0, pose);
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < clean.pixels.size(); ++i) {
    const double d = static_cast<double>(noisy.pixels[i]) - clean.pixels[i];
    sum += d;
    sum_sq += d * d;
  }
  const double n = static_cast<double>(clean.pixels.size());
  const double mean = sum / n;
  CHECK(std::fabs(mean) < 0.1);
  CHECK(std::sqrt(sum_sq / n - mean * mean) == doctest::Approx(kSigma).epsilon(0.03));
}

TEST_CASE("world renderer: changing light scales the mean brightness by gain(t)") {
  World world = grey_world();
  world.environment.light_gain = 1.0;
  world.environment.light_amplitude = 0.5;
  world.environment.light_period_s = 4.0;
  WorldRenderer renderer;
  REQUIRE(renderer.init(world, kWidth_px, kHeight_px, kDefaultDiagonalFov_deg, nullptr));
  CHECK(renderer.light_gain_at(1.0) == doctest::Approx(1.5));
  CHECK(renderer.light_gain_at(3.0) == doctest::Approx(0.5));
  const CameraPose pose = level_pose_at(0.0, 0.0, 1.0);
  Image steady(kWidth_px, kHeight_px), bright(kWidth_px, kHeight_px), dark(kWidth_px, kHeight_px);
  REQUIRE(renderer.render(0.0, pose, 1, steady.view));
  REQUIRE(renderer.render(1.0, pose, 1, bright.view));
  REQUIRE(renderer.render(3.0, pose, 1, dark.view));
  CHECK(mean_of(bright) / mean_of(steady) == doctest::Approx(1.5).epsilon(0.01));
  CHECK(mean_of(dark) / mean_of(steady) == doctest::Approx(0.5).epsilon(0.01));
}

TEST_CASE("world renderer: motion blur smears an edge over the distance moved in the exposure") {
  constexpr double kDepth_m = 4.0;
  World world = black_world();
  world.objects.push_back(white_panel(kDepth_m, 0.0, 1.0, 1.7));
  world.environment.motion_blur_samples = 8;
  world.environment.exposure_s = 0.02;
  const CameraPose start = level_pose_at(0.0, -0.1, 0.85);
  const CameraPose end = level_pose_at(0.0, 0.1, 0.85);  // 10 m/s sideways
  const Image sharp = render_world(world, 0.0, start, &start);
  const Image blurred = render_world(world, 0.0, start, &end);
  const auto grey_pixels = [](const Image& image) {
    int n = 0;
    for (int x = 0; x < kWidth_px; ++x) {
      const int v = image.at(x, kHeight_px / 2);
      n += (v > 10 && v < 245) ? 1 : 0;
    }
    return n;
  };
  const double smear_px = 0.2 * focal_px() / kDepth_m;  // ~9.6 px per edge
  CHECK(grey_pixels(sharp) <= 2);
  CHECK(grey_pixels(blurred) >= static_cast<int>(2 * (smear_px - 2)));
  // Blur moves light around, it does not make or lose it.
  CHECK(row_coverage_px(blurred, kHeight_px / 2) == doctest::Approx(row_coverage_px(sharp, kHeight_px / 2)).epsilon(0.02));
}

TEST_CASE("world renderer: procedural textures stand in when there is no texture folder") {
  const World world = ten_obstacles(EnvironmentKind::kIndoor, "");
  WorldRenderer renderer;
  std::string error;
  REQUIRE_MESSAGE(renderer.init(world, kWidth_px, kHeight_px, kDefaultDiagonalFov_deg, &error), error);
  // 5 object names + 1 flat grey (the untextured one) + ground, wall and ceiling.
  CHECK(renderer.texture_count() == 9);
  Image image(kWidth_px, kHeight_px);
  REQUIRE(renderer.render(0.0, level_pose_at(0.0, 0.0, 1.5), 1, image.view));
  CHECK(std_of(image) > 15.0);  // textured, not a flat field
}

TEST_CASE("world renderer: textures come from the data folder when it is there") {
  const std::string dir = std::string(LOOM_DATA_DIR) + "/textures";
  if (!is_directory(dir)) {
    MESSAGE("skipped: no " << dir);
    return;
  }
  const CameraPose pose = level_pose_at(0.0, 0.0, 1.5);
  const Image from_files = render_world(ten_obstacles(EnvironmentKind::kOutdoor, dir), 0.0, pose);
  const Image procedural = render_world(ten_obstacles(EnvironmentKind::kOutdoor, ""), 0.0, pose);
  CHECK(from_files.pixels != procedural.pixels);
  CHECK(std_of(from_files) > 15.0);
}

TEST_CASE("world renderer: render refuses an image of the wrong size or before init") {
  WorldRenderer renderer;
  Image image(kWidth_px, kHeight_px);
  CHECK_FALSE(renderer.render(0.0, level_pose_at(0.0, 0.0, 1.0), 1, image.view));
  REQUIRE(renderer.init(grey_world(), kWidth_px, kHeight_px, kDefaultDiagonalFov_deg, nullptr));
  Image small(kWidth_px / 2, kHeight_px);
  CHECK_FALSE(renderer.render(0.0, level_pose_at(0.0, 0.0, 1.0), 1, small.view));
  World bad = grey_world();
  bad.environment.motion_blur_samples = 0;
  std::string error;
  CHECK_FALSE(renderer.init(bad, kWidth_px, kHeight_px, kDefaultDiagonalFov_deg, &error));
  CHECK_FALSE(error.empty());
}
