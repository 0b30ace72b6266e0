#pragma once
// Materials: what a surface point looks like to the sensor at its 865 nm wavelength, as a
// function of the hit point (procedural textures). The laser return uses `albedo` (and
// `retro_gain` for retroreflective sheeting), the passive near-IR image uses `nir_albedo` under
// the scene's sun/sky/lamps, plus `emission` for light sources.
#include <cstdint>
#include <functional>

#include <Eigen/Core>

namespace lvo::sim {

struct SurfacePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world, metres
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< world, facing the viewer
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();        ///< surface coordinates, metres
  int face = 0;                                        ///< see SurfaceHit::face
  /// Size of the pixel's footprint on the surface (metres): textures are box-filtered over it.
  double footprint_m = 0.0;
};

struct SurfaceSample {
  double albedo = 0.3;       ///< diffuse (Lambertian) reflectance at 865 nm, 0..1
  double retro_gain = 0.0;   ///< > 0: retroreflector returning this many times a white Lambertian target
  double nir_albedo = -1.0;  ///< reflectance for sunlight/lamps; < 0: same as albedo
  double emission = 0.0;     ///< self-emitted near-IR photons per pixel (lamps)
  double translucency = 0.0; ///< share of light from behind that comes through (leaves: ~0.4 in the near-IR)
  double ambient_albedo() const { return nir_albedo < 0 ? albedo : nir_albedo; }
};

using Shader = std::function<SurfaceSample(const SurfacePoint&)>;

/// Linear blend a + t (b - a) of two samples (texture coverage between two materials).
SurfaceSample blend(const SurfaceSample& a, const SurfaceSample& b, double t);

/// The material library the scene builders use. Albedos are typical 865 nm values: vegetation is
/// bright in the near-IR (~0.5), asphalt dark (~0.1), glass transmits (almost no return).
namespace material {

Shader uniform(double albedo);
Shader asphalt(uint64_t seed);
Shader concrete(uint64_t seed, double albedo = 0.32);
/// Square pavement tiles with darker joints.
Shader paving(uint64_t seed, double tile_m, double albedo = 0.30);
Shader glass();
Shader foliage(uint64_t seed);
Shader bark(uint64_t seed);
Shader grass(uint64_t seed);
Shader dirt(uint64_t seed);
/// Retroreflective sign face with dark symbols on it.
Shader retro_sign(uint64_t seed);
/// Painted metal/plastic: uniform with slight mottling.
Shader paint(uint64_t seed, double albedo);
/// A light fitting: the laser sees a diffuser, the ambient image sees the emitted light.
Shader lamp(double emission_photons);
/// Posters, notice boards, graffiti: high-contrast rectangles and text-like strokes.
Shader poster(uint64_t seed);
Shader wood(uint64_t seed, double albedo = 0.28);
Shader ceiling_tiles(uint64_t seed);
Shader floor_tiles(uint64_t seed);

/// Building facade: a wall texture (bricks, plaster or concrete panels) with a grid of windows
/// per floor, and optional shop windows and signage on the ground floor. Applies on the box's
/// vertical faces; roofs (face +z) are plain.
struct FacadeStyle {
  enum class Wall { Brick, Plaster, Panels } wall = Wall::Brick;
  double wall_albedo = 0.30;
  double floor_height_m = 3.2;
  double window_pitch_m = 3.0;
  double window_width_m = 1.4;
  double window_height_m = 1.7;
  double sill_height_m = 0.9;     ///< above each floor
  double ground_level_m = 0.0;    ///< z of the street at the facade
  bool shop_front = false;        ///< large ground-floor windows
};
Shader facade(uint64_t seed, const FacadeStyle& style);

}  // namespace material

}  // namespace lvo::sim
