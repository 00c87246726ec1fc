// Requirements of the world's geometry (host_sim/render/world_scene): the parts
// and bounds of each shape, the vehicle-body collision test (round
// cylinders, hanging obstacles free underneath, moving obstacles where their
// motion puts them), the distance to a point and the ray entry the renderer
// uses.
#include <cmath>

#include <doctest/doctest.h>

#include "host_sim/render/world_scene.hpp"

namespace {

using namespace loom::host;

// A vehicle body of 0.4 x 0.4 x 0.2 m.
const WorldVec kBodyHalf_m{0.2, 0.2, 0.1};

SceneObject box_at(double x_m, double y_m, double bottom_m, WorldVec size_m) {
  SceneObject o;
  o.shape = ShapeKind::kBox;
  o.x_m = x_m;
  o.y_m = y_m;
  o.bottom_m = bottom_m;
  o.size_m = size_m;
  return o;
}

SceneObject pillar_at(double x_m, double y_m, double diameter_m, double height_m) {
  SceneObject o = box_at(x_m, y_m, 0.0, WorldVec{diameter_m, diameter_m, height_m});
  o.shape = ShapeKind::kCylinder;
  o.obstacle_class = ObstacleClass::kPillar;
  return o;
}

SceneObject tree_at(double x_m, double y_m) {
  SceneObject o = box_at(x_m, y_m, 0.0, WorldVec{0.3, 0.3, 5.0});
  o.shape = ShapeKind::kTree;
  o.crown_diameter_m = 3.0;
  o.crown_height_m = 2.5;
  return o;
}

}  // namespace

TEST_CASE("world: object bounds follow the shape, the hanging height and the motion") {
  const SceneObject hanging = box_at(5.0, 1.0, 1.2, WorldVec{0.4, 2.0, 0.5});
  const WorldBox b = object_bounds(hanging, 0.0);
  CHECK(b.min.x == doctest::Approx(4.8));
  CHECK(b.max.x == doctest::Approx(5.2));
  CHECK(b.min.y == doctest::Approx(0.0));
  CHECK(b.max.y == doctest::Approx(2.0));
  CHECK(b.min.z == doctest::Approx(-1.7));  // top 1.7 m above the ground
  CHECK(b.max.z == doctest::Approx(-1.2));  // bottom 1.2 m above the ground

  const WorldBox tree = object_bounds(tree_at(0.0, 0.0), 0.0);
  CHECK(tree.max.x - tree.min.x == doctest::Approx(3.0));  // the crown is the widest part
  CHECK(tree.min.z == doctest::Approx(-5.0));
  CHECK(tree.max.z == doctest::Approx(0.0));

  SceneObject walker = box_at(10.0, -3.0, 0.0, WorldVec{0.3, 0.5, 1.7});
  walker.velocity_mps = WorldVec{0.0, 1.5, 0.0};
  walker.motion_start_s = 2.0;
  CHECK(object_bounds(walker, 1.0).min.y == doctest::Approx(-3.25));  // still before its start
  CHECK(object_bounds(walker, 4.0).min.y == doctest::Approx(-3.25 + 3.0));
}

TEST_CASE("world: a tree is a round trunk under a box crown") {
  ObjectPart parts[kMaxObjectParts];
  REQUIRE(object_parts(tree_at(0.0, 0.0), 0.0, parts) == 2);
  CHECK(parts[0].cylinder);
  CHECK_FALSE(parts[1].cylinder);
  CHECK(parts[0].box.min.z == doctest::Approx(-2.5));  // the trunk ends where the crown starts
  CHECK(parts[1].box.max.z == doctest::Approx(-2.5));
}

TEST_CASE("world: a body hits a box it overlaps and misses one beside it") {
  const SceneObject box = box_at(5.0, 0.0, 0.0, WorldVec{1.0, 1.0, 1.0});
  CHECK(body_intersects(box, 0.0, WorldVec{4.4, 0.0, -0.5}, kBodyHalf_m));   // front face 4.5, body to 4.6
  CHECK_FALSE(body_intersects(box, 0.0, WorldVec{4.2, 0.0, -0.5}, kBodyHalf_m));  // body ends at 4.4
  CHECK_FALSE(body_intersects(box, 0.0, WorldVec{5.0, 0.0, -1.2}, kBodyHalf_m));  // above its top (z -1)
  CHECK(body_intersects(box, 0.0, WorldVec{5.0, 0.0, -1.05}, kBodyHalf_m));
}

TEST_CASE("world: a panel is as thin as its thickness") {
  SceneObject panel = box_at(3.0, 0.0, 0.0, WorldVec{0.05, 0.6, 1.7});
  panel.shape = ShapeKind::kPanel;
  CHECK(body_intersects(panel, 0.0, WorldVec{2.8, 0.0, -1.0}, kBodyHalf_m));
  CHECK_FALSE(body_intersects(panel, 0.0, WorldVec{2.7, 0.0, -1.0}, kBodyHalf_m));
  CHECK_FALSE(body_intersects(panel, 0.0, WorldVec{3.0, 0.55, -1.0}, kBodyHalf_m));  // beside it
}

TEST_CASE("world: a cylinder is round, not its bounding box") {
  const SceneObject pillar = pillar_at(0.0, 0.0, 1.0, 3.0);
  // Diagonally off the axis: the body's corner is inside the bounding
  // square but 0.51 m from the axis (outside the 0.5 m radius), then 0.42 m.
  CHECK_FALSE(body_intersects(pillar, 0.0, WorldVec{0.56, 0.56, -1.0}, kBodyHalf_m));
  CHECK(body_intersects(pillar, 0.0, WorldVec{0.5, 0.5, -1.0}, kBodyHalf_m));
  CHECK(body_intersects(pillar, 0.0, WorldVec{0.65, 0.0, -1.0}, kBodyHalf_m));  // face-on, 0.45 from the axis
  CHECK_FALSE(body_intersects(pillar, 0.0, WorldVec{0.75, 0.0, -1.0}, kBodyHalf_m));
}

TEST_CASE("world: under a hanging obstacle is free, at its height is not") {
  SceneObject hanging = box_at(5.0, 0.0, 1.5, WorldVec{0.3, 3.0, 0.8});
  hanging.obstacle_class = ObstacleClass::kHanging;
  CHECK_FALSE(body_intersects(hanging, 0.0, WorldVec{5.0, 0.0, -1.0}, kBodyHalf_m));  // 1.0 m up: under it
  CHECK(body_intersects(hanging, 0.0, WorldVec{5.0, 0.0, -1.8}, kBodyHalf_m));
  CHECK_FALSE(body_intersects(hanging, 0.0, WorldVec{5.0, 0.0, -2.5}, kBodyHalf_m));  // over it
}

TEST_CASE("world: a tree blocks at crown height beside its trunk, not below the crown") {
  const SceneObject tree = tree_at(0.0, 0.0);
  CHECK(body_intersects(tree, 0.0, WorldVec{1.0, 0.0, -3.5}, kBodyHalf_m));        // in the crown
  CHECK_FALSE(body_intersects(tree, 0.0, WorldVec{1.0, 0.0, -1.0}, kBodyHalf_m));  // beside the trunk
  CHECK(body_intersects(tree, 0.0, WorldVec{0.2, 0.0, -1.0}, kBodyHalf_m));        // on the trunk
}

TEST_CASE("world: a moving obstacle collides where its motion has taken it") {
  SceneObject walker = box_at(10.0, -3.0, 0.0, WorldVec{0.3, 0.5, 1.7});
  walker.velocity_mps = WorldVec{0.0, 1.0, 0.0};
  walker.motion_start_s = 1.0;
  const WorldVec on_path{10.0, 0.0, -1.0};
  CHECK_FALSE(body_intersects(walker, 0.0, on_path, kBodyHalf_m));
  CHECK_FALSE(body_intersects(walker, 3.0, on_path, kBodyHalf_m));  // 2 s walked: y = -1
  CHECK(body_intersects(walker, 4.0, on_path, kBodyHalf_m));        // 3 s walked: y = 0
}

TEST_CASE("world: distance to an object's surface, 0 inside") {
  const SceneObject box = box_at(5.0, 0.0, 0.0, WorldVec{1.0, 1.0, 1.0});
  CHECK(distance_to_object_m(box, 0.0, WorldVec{3.5, 0.0, -0.5}) == doctest::Approx(1.0));
  CHECK(distance_to_object_m(box, 0.0, WorldVec{5.0, 0.0, -0.5}) == doctest::Approx(0.0));
  CHECK(distance_to_object_m(box, 0.0, WorldVec{3.5, 1.5, -0.5}) == doctest::Approx(std::sqrt(2.0)));
  const SceneObject pillar = pillar_at(0.0, 0.0, 1.0, 3.0);
  CHECK(distance_to_object_m(pillar, 0.0, WorldVec{2.0, 2.0, -1.0}) == doctest::Approx(std::sqrt(8.0) - 0.5));
  CHECK(distance_to_object_m(pillar, 0.0, WorldVec{0.0, 0.0, -4.0}) == doctest::Approx(1.0));  // above its top
}

TEST_CASE("world: a ray enters a box through the face it meets first and a cylinder at its radius") {
  const WorldVec origin{0.0, 0.0, -0.5};
  const WorldVec forward{1.0, 1e-12, 1e-12};
  const WorldVec inv{1.0 / forward.x, 1.0 / forward.y, 1.0 / forward.z};
  ObjectPart parts[kMaxObjectParts];
  object_parts(box_at(5.0, 0.0, 0.0, WorldVec{1.0, 1.0, 1.0}), 0.0, parts);
  RayHit hit;
  REQUIRE(intersect_ray(parts[0], origin, forward, inv, &hit));
  CHECK(hit.t == doctest::Approx(4.5));
  CHECK(hit.face == kFaceMinusX);

  object_parts(pillar_at(5.0, 0.0, 1.0, 3.0), 0.0, parts);
  REQUIRE(intersect_ray(parts[0], origin, forward, inv, &hit));
  CHECK(hit.t == doctest::Approx(4.5));
  CHECK(hit.face == kFaceCylinderSide);

  // Looking down at the pillar's top from above it.
  const WorldVec above{5.0, 0.0, -5.0};
  const WorldVec down{1e-12, 1e-12, 1.0};
  REQUIRE(intersect_ray(parts[0], above, down, WorldVec{1e12, 1e12, 1.0}, &hit));
  CHECK(hit.t == doctest::Approx(2.0));
  CHECK(hit.face == kFaceMinusZ);

  // A ray starting inside a part does not hit it; one passing above misses.
  CHECK_FALSE(intersect_ray(parts[0], WorldVec{5.0, 0.0, -1.0}, forward, inv, &hit));
  CHECK_FALSE(intersect_ray(parts[0], WorldVec{0.0, 0.0, -3.5}, forward, inv, &hit));
}
