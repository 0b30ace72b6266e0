// The passive near-IR ("ambient") light of a surface point or a sky pixel.
#include <algorithm>
#include <cmath>

#include "lvo/sim/scene.hpp"
#include "lvo/sim/textures.hpp"

namespace lvo::sim {

namespace {
constexpr double kSurfaceOffset_m = 2e-3;   // secondary rays start off the surface (no self-hit)
constexpr double kSunRayLength_m = 250.0;
constexpr double kSkyRayLength_m = 60.0;
constexpr double kLampReach_m = 8.0;        // lamps further away add little and would need long shadow rays
}  // namespace

double ambient_photons(const Scene& scene, const SurfacePoint& point, const SurfaceSample& sample, RayScratch& scratch) {
  const Illumination& L = scene.illumination;
  const Eigen::Vector3d& n = point.normal;
  const Eigen::Vector3d origin = point.position + kSurfaceOffset_m * n;
  double irradiance = L.bounce_photons;

  // Sunlight on the front, or through a translucent surface (a leaf) from behind.
  const double facing = n.dot(L.sun_direction);
  const double cos_sun = facing > 0 ? facing : -facing * sample.translucency;
  if (cos_sun > 0 && L.sun_photons > 0) {
    const Eigen::Vector3d start = facing > 0 ? origin : Eigen::Vector3d(point.position - kSurfaceOffset_m * n);
    Ray shadow{start, L.sun_direction};
    if (!scene.occluded(shadow, 0.0, kSunRayLength_m, scratch)) irradiance += L.sun_photons * cos_sun;
  }
  // Sky light: one visibility ray half-way between the normal and the zenith stands in for the
  // hemisphere integral (open street: lit; under a tree, a car or a ceiling: bounce light only).
  const double sky_weight = 0.5 + 0.5 * n.z();
  if (sky_weight > 0.05 && L.sky_photons > 0) {
    Ray up{origin, (n + Eigen::Vector3d::UnitZ()).normalized()};
    if (!scene.occluded(up, 0.0, kSkyRayLength_m, scratch)) irradiance += L.sky_photons * sky_weight;
  }
  for (const PointLight& lamp : L.lamps) {
    const Eigen::Vector3d to_lamp = lamp.position - point.position;
    const double d2 = to_lamp.squaredNorm();
    if (d2 > kLampReach_m * kLampReach_m) continue;
    const double d = std::sqrt(d2);
    const double cos_lamp = n.dot(to_lamp) / d;
    if (cos_lamp <= 0) continue;
    Ray shadow{origin, to_lamp / d};
    if (!scene.occluded(shadow, 0.0, d - 0.1, scratch)) irradiance += lamp.photons_at_1m * cos_lamp / std::max(d2, 0.25);
  }
  return sample.ambient_albedo() * irradiance + sample.emission;
}

double sky_photons(const Illumination& L, const Eigen::Vector3d& dir) {
  const double elevation = std::asin(std::clamp(dir.z(), -1.0, 1.0));
  const double haze = std::pow(1.0 - std::clamp(elevation / 1.5708, 0.0, 1.0), 4.0);
  double radiance = L.sky_radiance_photons * (1.0 + 1.5 * haze);
  // Clouds on a plane 1.5 km up, seen through the direction.
  const double z = std::max(dir.z(), 0.04);
  const double cu = dir.x() / z * 1.5, cv = dir.y() / z * 1.5;  // km
  const double cloud = texture::fbm(L.seed, cu * 1.2, cv * 1.2, 5);
  const double cover = std::clamp((cloud - (1.0 - L.cloud_cover)) / 0.15, 0.0, 1.0);
  radiance += cover * (L.cloud_photons - radiance) * (0.7 + 0.3 * cloud);
  radiance += 0.5 * L.sun_photons * std::pow(std::max(0.0, dir.dot(L.sun_direction)), 64.0);
  return radiance;
}

}  // namespace lvo::sim
