#pragma once
// Scene primitives of the simulator and their exact ray intersections: oriented boxes (walls,
// buildings, cars, steps, ramps), vertical capped cylinders (trunks, poles), ellipsoids (solid or
// a foliage volume a ray can enter before it scatters) and triangles (terrain). All in world
// coordinates, metres.
#include <cstdint>

#include <Eigen/Core>

namespace lvo::sim {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir = Eigen::Vector3d::UnitX();  ///< unit length
};

struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(1e300), max = Eigen::Vector3d::Constant(-1e300);
  void extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
};

enum class PrimitiveKind : uint8_t { Box, Cylinder, Ellipsoid, Triangle };

/// One primitive. The meaning of the geometry fields depends on the kind (see the make_*).
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::Box;
  uint16_t material = 0;
  /// Foliage: the ray travels an exponentially distributed depth (this mean) inside before it
  /// hits a leaf, and passes through when that depth exceeds the volume. 0 = solid surface.
  float mean_free_path_m = 0.0f;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_world_local = Eigen::Matrix3d::Identity();  ///< boxes only
  bool axis_aligned = true;  ///< boxes: R_world_local is the identity (most walls): skip rotating rays
  Aabb bounds;
};

/// Box of half extents half_m around center, rotated by R_world_local.
Primitive make_box(const Eigen::Vector3d& center, const Eigen::Vector3d& half_m, const Eigen::Matrix3d& R_world_local,
                   uint16_t material);
/// Axis-aligned-in-z box rotated by yaw about its vertical axis.
Primitive make_box_yaw(const Eigen::Vector3d& center, const Eigen::Vector3d& half_m, double yaw_rad, uint16_t material);
/// Box between two corners (axis aligned).
Primitive make_box_between(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, uint16_t material);
/// Vertical cylinder with caps, z from z0_m to z1_m.
Primitive make_cylinder(const Eigen::Vector2d& center_xy, double radius_m, double z0_m, double z1_m, uint16_t material);
/// Axis-aligned ellipsoid; mean_free_path_m > 0 makes it a foliage volume.
Primitive make_ellipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& radii_m, uint16_t material,
                         double mean_free_path_m = 0.0);
Primitive make_triangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                        uint16_t material);

/// Where a ray hit a primitive, with what the material needs to shade it.
struct SurfaceHit {
  double t = 0;                      ///< distance along the ray, metres
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, facing the ray's origin
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();       ///< surface coordinates in metres (texture space)
  int face = 0;        ///< box: 0..5 = -x,+x,-y,+y,-z,+z of its local frame; cylinder: 0 side, 1 cap
  uint32_t primitive = 0;
  uint16_t material = 0;
};

/// Closest intersection with t in (t_min, t_max); fills `hit` (all but `primitive`) if found.
bool intersect(const Primitive& p, const Ray& ray, double t_min, double t_max, SurfaceHit& hit);

}  // namespace lvo::sim
