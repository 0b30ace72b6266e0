#include "lvo/sim/scene.hpp"

#include <algorithm>
#include <stdexcept>

namespace lvo::sim {

uint16_t Scene::add_material(Shader shader) {
  if (shaders_.size() >= 0xFFFF) throw std::length_error("scene: too many materials");
  shaders_.push_back(std::move(shader));
  return static_cast<uint16_t>(shaders_.size() - 1);
}

uint32_t Scene::add(const Primitive& primitive) {
  if (primitive.material >= shaders_.size()) throw std::out_of_range("scene: primitive uses an unknown material");
  primitives_.push_back(primitive);
  built_ = false;
  return static_cast<uint32_t>(primitives_.size() - 1);
}

void Scene::build_acceleration(double cell_m) {
  grid_.build(primitives_, cell_m);
  built_ = true;
}

RayScratch Scene::make_scratch() const {
  RayScratch s;
  s.stamp.assign(primitives_.size(), 0);
  return s;
}

namespace {
/// Next mailbox stamp; on wrap-around every stamp is cleared so no primitive is skipped wrongly.
uint32_t next_stamp(RayScratch& s, std::size_t primitives) {
  if (s.stamp.size() != primitives) s.stamp.assign(primitives, 0);
  if (++s.ray == 0) {
    std::fill(s.stamp.begin(), s.stamp.end(), 0u);
    s.ray = 1;
  }
  return s.ray;
}
}  // namespace

bool Scene::intersect(const Ray& ray, double t_min, double t_max, SurfaceHit& hit, RayScratch& scratch) const {
  if (!built_) throw std::logic_error("scene: build_acceleration() was not called");
  const uint32_t stamp = next_stamp(scratch, primitives_.size());
  double best = t_max;
  bool found = false;
  SurfaceHit candidate;
  grid_.walk(ray, t_max, [&](std::span<const uint32_t> cell, double t_exit) {
    for (const uint32_t i : cell) {
      if (scratch.stamp[i] == stamp) continue;
      scratch.stamp[i] = stamp;
      if (sim::intersect(primitives_[i], ray, t_min, best, candidate)) {
        best = candidate.t;
        hit = candidate;
        hit.primitive = i;
        found = true;
      }
    }
    // Primitives of later cells lie beyond t_exit: a hit before it is final.
    return found && best <= t_exit;
  });
  return found;
}

bool Scene::occluded(const Ray& ray, double t_min, double t_max, RayScratch& scratch) const {
  if (!built_) throw std::logic_error("scene: build_acceleration() was not called");
  const uint32_t stamp = next_stamp(scratch, primitives_.size());
  bool blocked = false;
  SurfaceHit candidate;
  grid_.walk(ray, t_max, [&](std::span<const uint32_t> cell, double) {
    for (const uint32_t i : cell) {
      if (scratch.stamp[i] == stamp) continue;
      scratch.stamp[i] = stamp;
      if (sim::intersect(primitives_[i], ray, t_min, t_max, candidate)) {
        blocked = true;
        return true;
      }
    }
    return false;
  });
  return blocked;
}

SurfaceSample Scene::shade(const Ray& ray, const SurfaceHit& hit, double footprint_m) const {
  SurfacePoint p;
  p.footprint_m = footprint_m;
  p.position = ray.origin + hit.t * ray.dir;
  p.normal = hit.normal;
  p.uv = hit.uv;
  p.face = hit.face;
  return shaders_[hit.material](p);
}

}  // namespace lvo::sim
