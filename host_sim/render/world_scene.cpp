// Geometry of the world's objects (see world_scene.hpp): their solid parts
// at time t, the collision test against the vehicle's body box, the
// distance to a point and the ray entry used by the renderer. Everything is
// computed from the same parts, so what the camera sees is what the vehicle
// hits.
#include "host_sim/render/world_scene.hpp"

#include <algorithm>
#include <cmath>

namespace loom::host {
namespace {

// A start-up epsilon for rays: hits closer than this are the ray's own
// origin surface (or numerical noise), not an obstacle in front.
constexpr double kMinRayT = 1e-9;

WorldVec displacement_at(const SceneObject& object, double t_s) {
  double moving_s = std::max(0.0, t_s - object.motion_start_s);
  if (object.motion_duration_s > 0.0) moving_s = std::min(moving_s, object.motion_duration_s);
  return WorldVec{object.velocity_mps.x * moving_s, object.velocity_mps.y * moving_s,
                  object.velocity_mps.z * moving_s};
}

// The box of footprint half sizes (hx, hy) centred at (x, y), from height
// bottom_m up to top_m above the ground (NED: z = -height).
WorldBox footprint_box(double x_m, double y_m, double hx_m, double hy_m, double bottom_m, double top_m) {
  return WorldBox{WorldVec{x_m - hx_m, y_m - hy_m, -top_m}, WorldVec{x_m + hx_m, y_m + hy_m, -bottom_m}};
}

// Distance from `value` to the interval [lo, hi] (0 inside).
double outside_by(double value, double lo, double hi) { return std::max({lo - value, 0.0, value - hi}); }

double distance_to_part_m(const ObjectPart& part, const WorldVec& p) {
  const double dz = outside_by(p.z, part.box.min.z, part.box.max.z);
  if (part.cylinder) {
    const double radius_m = 0.5 * (part.box.max.x - part.box.min.x);
    const double radial_m = std::hypot(p.x - 0.5 * (part.box.min.x + part.box.max.x),
                                       p.y - 0.5 * (part.box.min.y + part.box.max.y));
    return std::hypot(std::max(0.0, radial_m - radius_m), dz);
  }
  const double dx = outside_by(p.x, part.box.min.x, part.box.max.x);
  const double dy = outside_by(p.y, part.box.min.y, part.box.max.y);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Open-interval overlap: touching surfaces are not a collision.
bool overlaps(double lo_a, double hi_a, double lo_b, double hi_b) { return lo_a < hi_b && lo_b < hi_a; }

bool part_intersects_body(const ObjectPart& part, const WorldVec& c, const WorldVec& h) {
  if (!overlaps(part.box.min.z, part.box.max.z, c.z - h.z, c.z + h.z)) return false;
  if (!overlaps(part.box.min.x, part.box.max.x, c.x - h.x, c.x + h.x)) return false;
  if (!overlaps(part.box.min.y, part.box.max.y, c.y - h.y, c.y + h.y)) return false;
  if (!part.cylinder) return true;
  // The circle against the body's rectangle: the rectangle's point nearest
  // to the axis is inside the circle.
  const double radius_m = 0.5 * (part.box.max.x - part.box.min.x);
  const double ax = 0.5 * (part.box.min.x + part.box.max.x);
  const double ay = 0.5 * (part.box.min.y + part.box.max.y);
  const double dx = outside_by(ax, c.x - h.x, c.x + h.x);
  const double dy = outside_by(ay, c.y - h.y, c.y + h.y);
  return dx * dx + dy * dy < radius_m * radius_m;
}

bool intersect_box(const WorldBox& box, const WorldVec& o, const WorldVec& inv, RayHit* hit) {
  const double tx0 = (box.min.x - o.x) * inv.x;
  const double tx1 = (box.max.x - o.x) * inv.x;
  const double ty0 = (box.min.y - o.y) * inv.y;
  const double ty1 = (box.max.y - o.y) * inv.y;
  const double tz0 = (box.min.z - o.z) * inv.z;
  const double tz1 = (box.max.z - o.z) * inv.z;
  const double near_x = std::min(tx0, tx1);
  const double near_y = std::min(ty0, ty1);
  const double near_z = std::min(tz0, tz1);
  const double t_far = std::min({std::max(tx0, tx1), std::max(ty0, ty1), std::max(tz0, tz1)});
  double t_near = near_x;
  int face = inv.x >= 0.0 ? kFaceMinusX : kFacePlusX;
  if (near_y > t_near) {
    t_near = near_y;
    face = inv.y >= 0.0 ? kFaceMinusY : kFacePlusY;
  }
  if (near_z > t_near) {
    t_near = near_z;
    face = inv.z >= 0.0 ? kFaceMinusZ : kFacePlusZ;
  }
  if (!(t_near <= t_far) || !(t_near > kMinRayT)) return false;
  hit->t = t_near;
  hit->face = face;
  return true;
}

bool intersect_cylinder(const WorldBox& box, const WorldVec& o, const WorldVec& d, const WorldVec& inv,
                        RayHit* hit) {
  const double radius_m = 0.5 * (box.max.x - box.min.x);
  const double ox = o.x - 0.5 * (box.min.x + box.max.x);
  const double oy = o.y - 0.5 * (box.min.y + box.max.y);
  const double r2 = radius_m * radius_m;
  double best_t = 1e300;
  int best_face = -1;
  // Round side: |(ox, oy) + t (dx, dy)| = r, the entering root.
  const double a = d.x * d.x + d.y * d.y;
  if (a > 1e-18) {
    const double b = ox * d.x + oy * d.y;
    const double c = ox * ox + oy * oy - r2;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o.z + t * d.z;
      if (t > kMinRayT && z >= box.min.z && z <= box.max.z) {
        best_t = t;
        best_face = kFaceCylinderSide;
      }
    }
  }
  // Caps: the top (z = min.z) seen from above, the bottom from below.
  const bool down = d.z > 0.0;
  const double cap_t = ((down ? box.min.z : box.max.z) - o.z) * inv.z;
  if (cap_t > kMinRayT && cap_t < best_t) {
    const double px = ox + cap_t * d.x;
    const double py = oy + cap_t * d.y;
    if (px * px + py * py <= r2) {
      best_t = cap_t;
      best_face = down ? kFaceMinusZ : kFacePlusZ;
    }
  }
  if (best_face < 0) return false;
  hit->t = best_t;
  hit->face = best_face;
  return true;
}

}  // namespace

int object_parts(const SceneObject& object, double t_s, ObjectPart parts[kMaxObjectParts]) {
  const WorldVec moved = displacement_at(object, t_s);
  const double x_m = object.x_m + moved.x;
  const double y_m = object.y_m + moved.y;
  const double bottom_m = object.bottom_m - moved.z;  // NED: +z velocity is downwards
  const double top_m = bottom_m + object.size_m.z;
  switch (object.shape) {
    case ShapeKind::kPanel:
    case ShapeKind::kBox:
      parts[0] = ObjectPart{false, footprint_box(x_m, y_m, 0.5 * object.size_m.x, 0.5 * object.size_m.y, bottom_m, top_m)};
      return 1;
    case ShapeKind::kCylinder: {
      const double radius_m = 0.5 * object.size_m.x;
      parts[0] = ObjectPart{true, footprint_box(x_m, y_m, radius_m, radius_m, bottom_m, top_m)};
      return 1;
    }
    case ShapeKind::kTree: {
      // The trunk stops where the crown starts (a crown as tall as the
      // whole tree leaves no trunk).
      const double crown_m = std::clamp(object.crown_height_m, 0.0, object.size_m.z);
      const double trunk_radius_m = 0.5 * object.size_m.x;
      const double crown_half_m = 0.5 * object.crown_diameter_m;
      int n = 0;
      if (top_m - crown_m > bottom_m) {
        parts[n++] = ObjectPart{true, footprint_box(x_m, y_m, trunk_radius_m, trunk_radius_m, bottom_m, top_m - crown_m)};
      }
      if (crown_m > 0.0 && crown_half_m > 0.0) {
        parts[n++] = ObjectPart{false, footprint_box(x_m, y_m, crown_half_m, crown_half_m, top_m - crown_m, top_m)};
      }
      if (n == 0) {  // a degenerate tree: keep at least its trunk line
        parts[n++] = ObjectPart{true, footprint_box(x_m, y_m, trunk_radius_m, trunk_radius_m, bottom_m, top_m)};
      }
      return n;
    }
  }
  return 0;
}

WorldBox object_bounds(const SceneObject& object, double t_s) {
  ObjectPart parts[kMaxObjectParts];
  const int n = object_parts(object, t_s, parts);
  WorldBox bounds = parts[0].box;
  for (int i = 1; i < n; ++i) {
    bounds.min.x = std::min(bounds.min.x, parts[i].box.min.x);
    bounds.min.y = std::min(bounds.min.y, parts[i].box.min.y);
    bounds.min.z = std::min(bounds.min.z, parts[i].box.min.z);
    bounds.max.x = std::max(bounds.max.x, parts[i].box.max.x);
    bounds.max.y = std::max(bounds.max.y, parts[i].box.max.y);
    bounds.max.z = std::max(bounds.max.z, parts[i].box.max.z);
  }
  return bounds;
}

bool body_intersects(const SceneObject& object, double t_s, const WorldVec& centre, const WorldVec& half_extent_m) {
  ObjectPart parts[kMaxObjectParts];
  const int n = object_parts(object, t_s, parts);
  for (int i = 0; i < n; ++i) {
    if (part_intersects_body(parts[i], centre, half_extent_m)) return true;
  }
  return false;
}

double distance_to_object_m(const SceneObject& object, double t_s, const WorldVec& point) {
  ObjectPart parts[kMaxObjectParts];
  const int n = object_parts(object, t_s, parts);
  double best_m = distance_to_part_m(parts[0], point);
  for (int i = 1; i < n; ++i) best_m = std::min(best_m, distance_to_part_m(parts[i], point));
  return best_m;
}

bool intersect_ray(const ObjectPart& part, const WorldVec& origin, const WorldVec& direction,
                   const WorldVec& inverse_direction, RayHit* hit) {
  return part.cylinder ? intersect_cylinder(part.box, origin, direction, inverse_direction, hit)
                       : intersect_box(part.box, origin, inverse_direction, hit);
}

}  // namespace loom::host
