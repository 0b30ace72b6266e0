#pragma once
// A static simulated world: primitives with materials, the grid that accelerates ray casts,
// the light (sun, sky, lamps) the passive near-IR channel sees, and what trajectories need to
// move through it (walkable ground height, the routes of the scene).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lvo/sim/materials.hpp"
#include "lvo/sim/primitives.hpp"
#include "lvo/sim/uniform_grid.hpp"

namespace lvo::sim {

struct PointLight {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double photons_at_1m = 0;  ///< near-IR photons an albedo-1 surface facing it at 1 m sends to a pixel
};

/// Sun, sky and lamps, in near-IR photons per pixel per frame of the ambient channel.
struct Illumination {
  Eigen::Vector3d sun_direction = Eigen::Vector3d(0.4, -0.5, 0.77).normalized();  ///< towards the sun
  double sun_photons = 1400;     ///< albedo-1 surface facing the sun, unshadowed
  double sky_photons = 260;      ///< albedo-1 horizontal surface under the open sky
  double sky_radiance_photons = 90;  ///< a pixel looking at clear sky (blue sky is dark in the near-IR)
  double cloud_photons = 700;    ///< a pixel looking at a bright cloud
  double cloud_cover = 0.35;     ///< fraction of the sky covered
  double bounce_photons = 12;    ///< indirect light reaching every surface
  std::vector<PointLight> lamps;
  uint64_t seed = 0;             ///< cloud pattern
};

/// The routes trajectories follow, in the scene's x-y plane (metres).
struct ScenePaths {
  std::vector<Eigen::Vector2d> walk;  ///< a closed walking route (streets, turns, ramp/stairs)
  std::vector<Eigen::Vector2d> loop;  ///< a closed loop around a block / corridor ring
  Eigen::Vector2d spin_center = Eigen::Vector2d::Zero();
  double spin_heading_rad = 0;
  double corner_radius_m = 2.0;       ///< how wide the routes' corners are rounded
};

/// Per-thread state of ray casting: mailbox stamps so a primitive listed in several grid cells
/// is tested once per ray.
struct RayScratch {
  std::vector<uint32_t> stamp;
  uint32_t ray = 0;
};

class Scene {
 public:
  std::string name;
  Illumination illumination;
  ScenePaths paths;
  /// Height of the walkable ground under (x, y): where feet (or wheels) are.
  std::function<double(double x_m, double y_m)> ground_height_m = [](double, double) { return 0.0; };

  uint16_t add_material(Shader shader);
  uint32_t add(const Primitive& primitive);
  /// Builds the grid; call once after the last add() and before any ray cast.
  void build_acceleration(double cell_m = 2.0);

  /// Nearest hit with t in (t_min, t_max).
  bool intersect(const Ray& ray, double t_min, double t_max, SurfaceHit& hit, RayScratch& scratch) const;
  /// Whether anything lies on the ray in (t_min, t_max) (shadow rays).
  bool occluded(const Ray& ray, double t_min, double t_max, RayScratch& scratch) const;
  /// The material sample at a hit of `ray`, box-filtered over a footprint of footprint_m.
  SurfaceSample shade(const Ray& ray, const SurfaceHit& hit, double footprint_m = 0.0) const;

  const std::vector<Primitive>& primitives() const { return primitives_; }
  std::size_t material_count() const { return shaders_.size(); }
  const Aabb& bounds() const { return grid_.bounds(); }
  RayScratch make_scratch() const;

 private:
  std::vector<Primitive> primitives_;
  std::vector<Shader> shaders_;
  UniformGrid grid_;
  bool built_ = false;
};

/// Near-IR photons a surface point receives and sends back towards the sensor (sun with a
/// shadow ray, sky with a visibility ray, bounce light, lamps with inverse-square fall-off),
/// before sensor noise.
double ambient_photons(const Scene& scene, const SurfacePoint& point, const SurfaceSample& sample, RayScratch& scratch);
/// Near-IR photons of a pixel that sees no surface (sky with clouds) in world direction dir.
double sky_photons(const Illumination& light, const Eigen::Vector3d& dir);

}  // namespace lvo::sim
