#include "lvo/sim/primitives.hpp"

#include <bit>
#include <cmath>

#include <Eigen/Geometry>

#include "lvo/sim/random.hpp"

namespace lvo::sim {

using Eigen::Vector3d;

Primitive make_box(const Vector3d& center, const Vector3d& half_m, const Eigen::Matrix3d& R_world_local,
                   uint16_t material) {
  Primitive p;
  p.kind = PrimitiveKind::Box;
  p.material = material;
  p.a = center;
  p.b = half_m.cwiseAbs();
  p.R_world_local = R_world_local;
  p.axis_aligned = R_world_local.isIdentity(0.0);
  // World bounds of a rotated box: |R| times the half extents.
  const Vector3d extent = R_world_local.cwiseAbs() * p.b;
  p.bounds.extend(center - extent);
  p.bounds.extend(center + extent);
  return p;
}

Primitive make_box_yaw(const Vector3d& center, const Vector3d& half_m, double yaw_rad, uint16_t material) {
  return make_box(center, half_m, Eigen::AngleAxisd(yaw_rad, Vector3d::UnitZ()).toRotationMatrix(), material);
}

Primitive make_box_between(const Vector3d& lo, const Vector3d& hi, uint16_t material) {
  return make_box(0.5 * (lo + hi), 0.5 * (hi - lo), Eigen::Matrix3d::Identity(), material);
}

Primitive make_cylinder(const Eigen::Vector2d& center_xy, double radius_m, double z0_m, double z1_m, uint16_t material) {
  Primitive p;
  p.kind = PrimitiveKind::Cylinder;
  p.material = material;
  p.a = Vector3d(center_xy.x(), center_xy.y(), radius_m);
  p.b = Vector3d(std::min(z0_m, z1_m), std::max(z0_m, z1_m), 0.0);
  p.bounds.extend(Vector3d(center_xy.x() - radius_m, center_xy.y() - radius_m, p.b.x()));
  p.bounds.extend(Vector3d(center_xy.x() + radius_m, center_xy.y() + radius_m, p.b.y()));
  return p;
}

Primitive make_ellipsoid(const Vector3d& center, const Vector3d& radii_m, uint16_t material, double mean_free_path_m) {
  Primitive p;
  p.kind = PrimitiveKind::Ellipsoid;
  p.material = material;
  p.mean_free_path_m = static_cast<float>(mean_free_path_m);
  p.a = center;
  p.b = radii_m.cwiseAbs();
  p.bounds.extend(center - p.b);
  p.bounds.extend(center + p.b);
  return p;
}

Primitive make_triangle(const Vector3d& p0, const Vector3d& p1, const Vector3d& p2, uint16_t material) {
  Primitive p;
  p.kind = PrimitiveKind::Triangle;
  p.material = material;
  p.a = p0;
  p.b = p1 - p0;
  p.c = p2 - p0;
  p.bounds.extend(p0);
  p.bounds.extend(p1);
  p.bounds.extend(p2);
  return p;
}

namespace {

bool intersect_box(const Primitive& p, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  const Vector3d o = p.axis_aligned ? Vector3d(ray.origin - p.a) : Vector3d(p.R_world_local.transpose() * (ray.origin - p.a));
  const Vector3d d = p.axis_aligned ? ray.dir : Vector3d(p.R_world_local.transpose() * ray.dir);
  double t_near = -1e300, t_far = 1e300;
  int axis_near = 0, axis_far = 0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) > p.b[k]) return false;  // parallel and outside this slab
      continue;
    }
    const double inv = 1.0 / d[k];
    double t0 = (-p.b[k] - o[k]) * inv, t1 = (p.b[k] - o[k]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) {
      t_near = t0;
      axis_near = k;
    }
    if (t1 < t_far) {
      t_far = t1;
      axis_far = k;
    }
    if (t_near > t_far) return false;
  }
  // From outside the box the entry face is seen; from inside (a ray starting on or in a wall) the
  // exit face, whose normal is then flipped to face the origin.
  double t = t_near;
  int axis = axis_near;
  if (t <= t_min) {
    t = t_far;
    axis = axis_far;
  }
  if (t <= t_min || t >= t_max) return false;
  Vector3d n_local = Vector3d::Zero();
  n_local[axis] = d[axis] > 0 ? -1.0 : 1.0;
  const Vector3d q = o + t * d + p.b;  // from the box's min corner
  hit.t = t;
  hit.normal = p.axis_aligned ? n_local : Vector3d(p.R_world_local * n_local);
  hit.face = 2 * axis + (n_local[axis] > 0 ? 1 : 0);
  hit.uv = axis == 0 ? Eigen::Vector2d(q.y(), q.z()) : axis == 1 ? Eigen::Vector2d(q.x(), q.z()) : Eigen::Vector2d(q.x(), q.y());
  hit.material = p.material;
  return true;
}

bool intersect_cylinder(const Primitive& p, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  const double cx = p.a.x(), cy = p.a.y(), r = p.a.z(), z0 = p.b.x(), z1 = p.b.y();
  const double ox = ray.origin.x() - cx, oy = ray.origin.y() - cy;
  const double dx = ray.dir.x(), dy = ray.dir.y();
  double best = t_max;
  bool found = false;
  const double a = dx * dx + dy * dy;
  if (a > 1e-18) {
    const double b = ox * dx + oy * dy, c = ox * ox + oy * oy - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double s = std::sqrt(disc);
      for (const double t : {(-b - s) / a, (-b + s) / a}) {
        if (t <= t_min || t >= best) continue;
        const double z = ray.origin.z() + t * ray.dir.z();
        if (z < z0 || z > z1) continue;
        best = t;
        found = true;
        const double hx = ox + t * dx, hy = oy + t * dy;
        hit.normal = Vector3d(hx / r, hy / r, 0.0);
        hit.uv = Eigen::Vector2d(std::atan2(hy, hx) * r, z - z0);
        hit.face = 0;
        break;
      }
    }
  }
  if (std::abs(ray.dir.z()) > 1e-15) {
    for (const double zc : {z0, z1}) {
      const double t = (zc - ray.origin.z()) / ray.dir.z();
      if (t <= t_min || t >= best) continue;
      const double hx = ox + t * dx, hy = oy + t * dy;
      if (hx * hx + hy * hy > r * r) continue;
      best = t;
      found = true;
      hit.normal = Vector3d(0, 0, zc == z1 ? 1.0 : -1.0);
      hit.uv = Eigen::Vector2d(hx, hy);
      hit.face = 1;
    }
  }
  if (!found) return false;
  if (hit.normal.dot(ray.dir) > 0) hit.normal = -hit.normal;
  hit.t = best;
  hit.material = p.material;
  return true;
}

bool intersect_ellipsoid(const Primitive& p, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  const Vector3d o = (ray.origin - p.a).cwiseQuotient(p.b);
  const Vector3d d = ray.dir.cwiseQuotient(p.b);
  const double a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  const double t_in = (-b - s) / a, t_out = (-b + s) / a;
  double t = 0;
  if (p.mean_free_path_m > 0.0f) {
    // Foliage: the leaf the ray meets is at an exponential depth inside the crown. The draw is a
    // function of where and in which direction the ray enters (4 cm, ~1 deg cells), not of
    // the scan: a static sensor sees the same leaves every scan, a moving one sees them change
    // as its beams sweep over them.
    const double entry = std::max(t_in, t_min);
    if (t_out <= entry) return false;
    const Vector3d at = ray.origin + entry * ray.dir;
    const auto cell = [](double v, double size) { return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v / size))); };
    KeyedRng rng(hash_keys({cell(at.x(), 0.04), cell(at.y(), 0.04), cell(at.z(), 0.04), cell(ray.dir.x(), 0.02),
                            cell(ray.dir.y(), 0.02), cell(ray.dir.z(), 0.02), std::bit_cast<uint64_t>(p.a.x())}));
    t = entry + rng.exponential(p.mean_free_path_m);
    if (t >= t_out || t >= t_max) return false;
    Vector3d n(rng.normal(), rng.normal(), rng.normal());  // leaves face every way
    hit.normal = n.normalized();
  } else {
    t = t_in > t_min ? t_in : t_out;
    if (t <= t_min || t >= t_max) return false;
    hit.normal = (o + t * d).cwiseQuotient(p.b).normalized();
  }
  if (hit.normal.dot(ray.dir) > 0) hit.normal = -hit.normal;
  const Vector3d w = ray.origin + t * ray.dir;
  hit.t = t;
  hit.uv = Eigen::Vector2d(w.x() + w.z(), w.y() + w.z());
  hit.face = 0;
  hit.material = p.material;
  return true;
}

bool intersect_triangle(const Primitive& p, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  // Moller-Trumbore.
  const Vector3d pv = ray.dir.cross(p.c);
  const double det = p.b.dot(pv);
  if (std::abs(det) < 1e-15) return false;
  const double inv = 1.0 / det;
  const Vector3d tv = ray.origin - p.a;
  const double u = tv.dot(pv) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Vector3d qv = tv.cross(p.b);
  const double v = ray.dir.dot(qv) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = p.c.dot(qv) * inv;
  if (t <= t_min || t >= t_max) return false;
  Vector3d n = p.b.cross(p.c).normalized();
  if (n.dot(ray.dir) > 0) n = -n;
  const Vector3d w = ray.origin + t * ray.dir;
  hit.t = t;
  hit.normal = n;
  hit.uv = Eigen::Vector2d(w.x(), w.y());
  hit.face = 0;
  hit.material = p.material;
  return true;
}

}  // namespace

bool intersect(const Primitive& p, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  switch (p.kind) {
    case PrimitiveKind::Box: return intersect_box(p, ray, t_min, t_max, hit);
    case PrimitiveKind::Cylinder: return intersect_cylinder(p, ray, t_min, t_max, hit);
    case PrimitiveKind::Ellipsoid: return intersect_ellipsoid(p, ray, t_min, t_max, hit);
    case PrimitiveKind::Triangle: return intersect_triangle(p, ray, t_min, t_max, hit);
  }
  return false;
}

}  // namespace lvo::sim
