// Requirements of the moving-obstacle ground-truth renderer
// (host_sim/render/intruder_scene): truth boxes follow the pinhole projection, are
// clipped to the image and cut by occluders; sequences are deterministic per
// seed; the static variant has no objects; objects stay 8-60 px; the
// recordings replay through hal/sim.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "hal/sim/recorded_camera.hpp"
#include "host_sim/render/intruder_scene.hpp"
#include "host_sim/scoring/track_score.hpp"
#include "tests/support/temp_folder.hpp"

namespace {

using loom::MutableGreyImage;
using namespace loom::host;
using namespace loom::hal::sim;

struct Frame {
  std::vector<std::uint8_t> pixels;
  MutableGreyImage image;
  Frame(int width_px, int height_px)
      : pixels(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px)),
        image{pixels.data(), width_px, height_px, width_px} {}
  int at(int x, int y) const { return pixels[static_cast<std::size_t>(y * image.width_px + x)]; }
};

// A still camera looking along +z at a black backdrop and ground, with one
// white object (no noise): geometry is readable from the pixels.
IntruderSequence still_scene(double x_m, double y_m, double z_m, double width_m, double height_m) {
  IntruderSequence s;
  s.set.frames = 1;
  s.set.noise_sigma = 0.0;
  s.ground_texture = "black";
  s.backdrop_texture = "black";
  s.ground_y_m = 10.0;
  s.backdrop_z_m = 60.0;
  s.object_count = 1;
  IntruderObject& o = s.objects[0];
  o.id = 1;
  o.width_m = width_m;
  o.height_m = height_m;
  o.start_m = Vec3{x_m, y_m, z_m};
  o.texture_name = "white";
  return s;
}

IntruderFrameTruth render_one(const IntruderSequence& sequence, Frame* frame, int index = 0) {
  IntruderScene scene;
  std::string error;
  REQUIRE_MESSAGE(scene.init(sequence, &error), error);
  IntruderFrameTruth truth;
  REQUIRE(scene.render(index, frame->image, &truth));
  return truth;
}

}  // namespace

TEST_CASE("an object's truth box at depth Z has the pinhole size W f / Z and position") {
  const IntruderSequence s = still_scene(0.2, -0.1, 6.0, 0.5, 0.3);
  Frame frame(s.set.width_px, s.set.height_px);
  const IntruderFrameTruth truth = render_one(s, &frame);
  const PinholeCamera camera = make_pinhole_camera(s.set.width_px, s.set.height_px, s.set.fov_diag_deg);
  REQUIRE(truth.count == 1);
  const PixelBox& box = truth.boxes[0].box;
  CHECK(truth.boxes[0].id == 1);
  CHECK(truth.frame == 1);
  CHECK(box.w_px == doctest::Approx(camera.focal_px * 0.5 / 6.0).epsilon(1e-9));
  CHECK(box.h_px == doctest::Approx(camera.focal_px * 0.3 / 6.0).epsilon(1e-9));
  CHECK(box.x_px == doctest::Approx(camera.cx_px + camera.focal_px * (0.2 - 0.25) / 6.0).epsilon(1e-9));
  CHECK(box.y_px == doctest::Approx(camera.cy_px + camera.focal_px * (-0.1 - 0.15) / 6.0).epsilon(1e-9));
  CHECK_FALSE(truth.boxes[0].occluded);
  // The pixels agree: white inside the box, black a pixel outside it.
  const int cx = static_cast<int>(box.x_px + box.w_px / 2);
  const int cy = static_cast<int>(box.y_px + box.h_px / 2);
  CHECK(frame.at(cx, cy) > 250);
  CHECK(frame.at(static_cast<int>(box.x_px) - 1, cy) < 5);
  CHECK(frame.at(static_cast<int>(box.x_px + box.w_px) + 1, cy) < 5);
  CHECK(truth.boxes[0].visible_pixels == doctest::Approx(box.w_px * box.h_px).epsilon(0.2));
}

TEST_CASE("truth boxes are clipped to the image and objects out of view have none") {
  IntruderSequence s = still_scene(-3.2, 0.0, 4.0, 0.8, 0.4);  // straddles the left edge
  Frame frame(s.set.width_px, s.set.height_px);
  const PinholeCamera camera = make_pinhole_camera(s.set.width_px, s.set.height_px, s.set.fov_diag_deg);
  const double left_px = camera.cx_px + camera.focal_px * (-3.2 - 0.4) / 4.0;
  const double right_px = camera.cx_px + camera.focal_px * (-3.2 + 0.4) / 4.0;
  REQUIRE(left_px < 0.0);
  REQUIRE(right_px > 2.0);
  IntruderFrameTruth truth = render_one(s, &frame);
  REQUIRE(truth.count == 1);
  CHECK(truth.boxes[0].box.x_px == 0.0);
  CHECK(truth.boxes[0].box.w_px == doctest::Approx(right_px).epsilon(1e-9));
  CHECK(truth.boxes[0].unclipped.x_px == doctest::Approx(left_px).epsilon(1e-9));

  s.objects[0].start_m.x = -8.0;  // wholly left of the view
  truth = render_one(s, &frame);
  CHECK(truth.count == 0);
}

TEST_CASE("a nearer pole cuts an object's box to its visible part, or hides it") {
  IntruderSequence s = still_scene(0.0, 0.0, 8.0, 0.8, 0.4);
  s.pole.present = true;
  s.pole.texture_name = "grey";
  s.pole.z_m = 4.0;
  s.pole.height_m = 30.0;
  s.pole.x_m = -0.2;  // x/z in [-0.075, -0.025]: the left third of the object's [-0.05, 0.05]
  s.pole.half_width_m = 0.1;
  Frame frame(s.set.width_px, s.set.height_px);
  const PinholeCamera camera = make_pinhole_camera(s.set.width_px, s.set.height_px, s.set.fov_diag_deg);
  IntruderFrameTruth truth = render_one(s, &frame);
  REQUIRE(truth.count == 1);
  CHECK(truth.boxes[0].occluded);
  const double pole_right_px = camera.cx_px + camera.focal_px * -0.1 / 4.0;
  const double object_right_px = camera.cx_px + camera.focal_px * 0.4 / 8.0;
  CHECK(truth.boxes[0].box.x_px == doctest::Approx(pole_right_px).epsilon(0.01));
  CHECK(truth.boxes[0].box.x_px + truth.boxes[0].box.w_px == doctest::Approx(object_right_px).epsilon(0.01));

  s.pole.half_width_m = 0.5;  // wider than the object's shadow on the pole's plane
  s.pole.x_m = 0.0;
  truth = render_one(s, &frame);
  CHECK(truth.count == 0);
}

TEST_CASE("the same seed gives the same frames and truth; another seed another sequence") {
  IntruderSetSpec spec;
  spec.frames = 20;
  IntruderSequence a, b, c;
  std::string error;
  REQUIRE(make_intruder_sequence(spec, 3, &a, &error));
  REQUIRE(make_intruder_sequence(spec, 3, &b, &error));
  spec.seed = 2;
  REQUIRE(make_intruder_sequence(spec, 3, &c, &error));
  CHECK(describe(a) == describe(b));
  CHECK(describe(a) != describe(c));
  Frame fa(spec.width_px, spec.height_px), fb(spec.width_px, spec.height_px), fc(spec.width_px, spec.height_px);
  const IntruderFrameTruth ta = render_one(a, &fa, 12);
  const IntruderFrameTruth tb = render_one(b, &fb, 12);
  render_one(c, &fc, 12);
  CHECK(fa.pixels == fb.pixels);
  CHECK(fa.pixels != fc.pixels);
  REQUIRE(ta.count == tb.count);
  std::string rows_a, rows_b;
  append_truth_rows(ta, &rows_a);
  append_truth_rows(tb, &rows_b);
  CHECK(rows_a == rows_b);
}

TEST_CASE("the static variant keeps the camera and background and has no truth rows") {
  IntruderSetSpec spec;
  spec.frames = 30;
  IntruderSequence with, without;
  std::string error;
  REQUIRE(make_intruder_sequence(spec, 1, &with, &error));
  spec.with_objects = false;
  REQUIRE(make_intruder_sequence(spec, 1, &without, &error));
  CHECK(with.object_count >= 1);
  CHECK(without.object_count == 0);
  CHECK(without.camera.pan_rad.rate == with.camera.pan_rad.rate);
  CHECK(without.camera.z_m.rate == with.camera.z_m.rate);
  CHECK(without.backdrop_texture == with.backdrop_texture);
  IntruderScene scene;
  REQUIRE(scene.init(without, &error));
  Frame frame(spec.width_px, spec.height_px);
  for (int i = 0; i < spec.frames; i += 7) {
    IntruderFrameTruth truth;
    REQUIRE(scene.render(i, frame.image, &truth));
    CHECK(truth.count == 0);
  }
}

TEST_CASE("objects are 8 to 60 px on their longer side whenever in view, with all three motions") {
  IntruderSetSpec spec;  // the defaults of `loom_sim intruders`
  const PinholeCamera camera = make_pinhole_camera(spec.width_px, spec.height_px, spec.fov_diag_deg);
  int motions[3] = {0, 0, 0};
  int poles = 0;
  for (int index = 0; index < 12; ++index) {
    IntruderSequence s;
    std::string error;
    REQUIRE_MESSAGE(make_intruder_sequence(spec, index, &s, &error), error);
    CHECK(s.object_count >= 1);
    CHECK(s.object_count <= kMaxIntruders);
    poles += s.pole.present ? 1 : 0;
    for (int k = 0; k < s.object_count; ++k) {
      ++motions[static_cast<int>(s.objects[k].motion)];
      CHECK(s.objects[k].id == k + 1);
      for (int i = 0; i < spec.frames; ++i) {
        PixelBox box;
        REQUIRE(projected_object_box(s, camera, k, i, &box));
        const bool in_view = box.x_px < spec.width_px && box.x_px + box.w_px > 0 && box.y_px < spec.height_px &&
                             box.y_px + box.h_px > 0;
        if (!in_view) continue;
        const double longer_px = std::max(box.w_px, box.h_px);
        CHECK(longer_px >= 8.0);
        CHECK(longer_px <= 60.0);
      }
    }
  }
  CHECK(motions[0] > 0);
  CHECK(motions[1] > 0);
  CHECK(motions[2] > 0);
  CHECK(poles > 0);
}

TEST_CASE("a rendered intruder recording replays through RecordedCamera and its truth reads back") {
  loom::test::TempFolder folder;
  REQUIRE(folder.ok());
  IntruderSetSpec spec;
  spec.frames = 6;
  spec.width_px = 160;
  spec.height_px = 120;
  IntruderSequence s;
  std::string error;
  REQUIRE(make_intruder_sequence(spec, 0, &s, &error));
  const std::string dir = folder.file("seq_00");
  REQUIRE_MESSAGE(render_intruder_recording(s, dir, &error), error);
  RecordedCamera camera;
  const RecordingOpenResult opened = camera.open(dir.c_str(), RecordedCameraConfig{});
  REQUIRE_MESSAGE(opened.ok(), opened.message);
  CHECK(camera.frame_count() == 6);
  CHECK(camera.width_px() == 160);
  CHECK(camera.has_timestamps());
  std::ifstream truth_file(dir + "/truth.csv");
  std::string header;
  std::getline(truth_file, header);
  CHECK(header == "frame,x,y,w,h,id");
  std::vector<ScoredBox> boxes;
  bool has_ids = false;
  REQUIRE_MESSAGE(read_truth_csv(dir + "/truth.csv", &boxes, &has_ids, &error), error);
  CHECK(has_ids);
  for (const ScoredBox& b : boxes) {
    CHECK(b.frame >= 1);
    CHECK(b.frame <= 6);
    CHECK(b.id >= 1);
    CHECK(b.x_px >= 0.0);
    CHECK(b.x_px + b.w_px <= 160.0 + 1e-6);
  }
  std::ifstream scene_file(dir + "/scene.txt");
  const std::string scene((std::istreambuf_iterator<char>(scene_file)), std::istreambuf_iterator<char>());
  CHECK(scene.find("objects = " + std::to_string(s.object_count)) != std::string::npos);
}

TEST_CASE("intruder scene: the camera's velocity is the derivative of its position laws") {
  IntruderSetSpec spec;
  IntruderSequence sequence;
  std::string error;
  REQUIRE(make_intruder_sequence(spec, 2, &sequence, &error));
  const double h = 1e-5;
  for (double t : {0.0, 0.7, 1.9, 2.95}) {
    const Vec3 v = camera_velocity_at(sequence.camera, t);
    const Vec3 a = camera_state_at(sequence.camera, t - h).position_m;
    const Vec3 b = camera_state_at(sequence.camera, t + h).position_m;
    CHECK(v.x == doctest::Approx((b.x - a.x) / (2 * h)).epsilon(1e-6).scale(1e-6));
    CHECK(v.y == doctest::Approx((b.y - a.y) / (2 * h)).epsilon(1e-6).scale(1e-6));
    CHECK(v.z == doctest::Approx((b.z - a.z) / (2 * h)).epsilon(1e-6).scale(1e-6));
  }
}
