#include "lvo/sim/materials.hpp"

#include <algorithm>
#include <cmath>

#include "lvo/sim/textures.hpp"

namespace lvo::sim {

SurfaceSample blend(const SurfaceSample& a, const SurfaceSample& b, double t) {
  if (t <= 0) return a;
  if (t >= 1) return b;
  SurfaceSample s;
  s.albedo = a.albedo + t * (b.albedo - a.albedo);
  s.retro_gain = a.retro_gain + t * (b.retro_gain - a.retro_gain);
  s.nir_albedo = a.ambient_albedo() + t * (b.ambient_albedo() - a.ambient_albedo());
  s.emission = a.emission + t * (b.emission - a.emission);
  s.translucency = a.translucency + t * (b.translucency - a.translucency);
  return s;
}

namespace material {

using texture::cell_random;
using texture::detail_weight;
using texture::fbm;
using texture::line_coverage;
using texture::value_noise;

namespace {
double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
// World coordinates along a surface for textures that must not depend on the primitive's own
// frame (pavement continuing across several boxes).
Eigen::Vector2d world_xy(const SurfacePoint& s) { return s.position.head<2>(); }
/// A per-cell random value in [0, 1) that fades to 0.5 when the cells are below the footprint.
double cell_value(uint64_t seed, int64_t i, int64_t j, double cell_m, double footprint) {
  return 0.5 + detail_weight(cell_m, footprint) * (cell_random(seed, i, j) - 0.5);
}
/// Coverage of a square grid of lines (tile joints) at a point.
double grid_coverage(const Eigen::Vector2d& p, double period, double width, double footprint) {
  const double a = line_coverage(p.x(), period, width, footprint), b = line_coverage(p.y(), period, width, footprint);
  return 1.0 - (1.0 - a) * (1.0 - b);
}
}  // namespace

Shader uniform(double albedo) {
  return [albedo](const SurfacePoint&) { return SurfaceSample{albedo}; };
}

Shader asphalt(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    const double f = s.footprint_m;
    // Aggregate speckle, large-scale wear and the odd darker repair patch.
    double a = 0.09 + 0.05 * fbm(seed, p.x() * 0.7, p.y() * 0.7, 3, f * 0.7) +
               0.03 * (value_noise(seed + 1, p.x() * 9, p.y() * 9, f * 9) - 0.5);
    const double patch = std::clamp((value_noise(seed + 2, p.x() * 0.15, p.y() * 0.15, f * 0.15) - 0.76) / 0.04, 0.0, 1.0);
    a *= 1.0 - 0.35 * patch;
    return SurfaceSample{clamp01(a)};
  };
}

Shader concrete(uint64_t seed, double albedo) {
  return [seed, albedo](const SurfacePoint& s) {
    const double n = fbm(seed, s.uv.x() * 1.3, s.uv.y() * 1.3, 4, s.footprint_m * 1.3);
    return SurfaceSample{clamp01(albedo * (0.8 + 0.4 * n))};
  };
}

Shader paving(uint64_t seed, double tile_m, double albedo) {
  return [seed, tile_m, albedo](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    const double f = s.footprint_m;
    const auto i = static_cast<int64_t>(std::floor(p.x() / tile_m)), j = static_cast<int64_t>(std::floor(p.y() / tile_m));
    const double tile = 0.85 + 0.3 * cell_value(seed, i, j, tile_m, f);
    const double stain = 0.85 + 0.3 * fbm(seed + 3, p.x() * 0.5, p.y() * 0.5, 3, f * 0.5);
    const double joint = grid_coverage(p, tile_m, 0.012, f);
    return SurfaceSample{clamp01(albedo * tile * stain * (1.0 - 0.45 * joint))};
  };
}

Shader glass() {
  // Clear glass transmits 865 nm into a dark interior: almost no return; it mirrors some sky.
  return [](const SurfacePoint&) { return SurfaceSample{0.02, 0.0, 0.12}; };
}

Shader foliage(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const double n = value_noise(seed, s.position.x() * 3.0 + s.position.z(), s.position.y() * 3.0, s.footprint_m * 3.0);
    SurfaceSample leaf{clamp01(0.42 + 0.2 * n)};  // chlorophyll is bright in the near-IR
    leaf.translucency = 0.4;                      // and leaves transmit it
    return leaf;
  };
}

Shader bark(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    return SurfaceSample{clamp01(0.16 + 0.08 * value_noise(seed, s.uv.x() * 12.0, s.uv.y() * 3.0, s.footprint_m * 12.0))};
  };
}

Shader grass(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    const double f = s.footprint_m;
    double a = 0.34 + 0.18 * fbm(seed, p.x() * 0.2, p.y() * 0.2, 4, f * 0.2) +
               0.06 * (value_noise(seed + 5, p.x() * 4, p.y() * 4, f * 4) - 0.5);
    const double dry = std::clamp((value_noise(seed + 9, p.x() * 0.05, p.y() * 0.05, f * 0.05) - 0.68) / 0.04, 0.0, 1.0);
    a *= 1.0 - 0.4 * dry;  // dry / bare patches
    return SurfaceSample{clamp01(a)};
  };
}

Shader dirt(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    return SurfaceSample{clamp01(0.17 + 0.1 * fbm(seed, p.x() * 0.8 + s.position.z(), p.y() * 0.8, 4, s.footprint_m * 0.8))};
  };
}

Shader retro_sign(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    // Symbols: dark blocks of 12 cm on the sheeting, a different layout per sign.
    const auto cx = static_cast<int64_t>(std::floor(s.uv.x() / 0.12)), cy = static_cast<int64_t>(std::floor(s.uv.y() / 0.12));
    const uint64_t sign = static_cast<uint64_t>(std::llround(s.position.x() * 3.0) * 131 + std::llround(s.position.y() * 3.0));
    const double dark = cell_random(seed + sign, cx, cy) < 0.3 ? 1.0 : 0.0;
    const double share = 0.3 + detail_weight(0.12, s.footprint_m) * (dark - 0.3);
    return blend(SurfaceSample{0.7, 300.0}, SurfaceSample{0.05}, share);
  };
}

Shader paint(uint64_t seed, double albedo) {
  return [seed, albedo](const SurfacePoint& s) {
    return SurfaceSample{
        clamp01(albedo * (0.92 + 0.16 * value_noise(seed, s.uv.x() * 2.0, s.uv.y() * 2.0, s.footprint_m * 2.0)))};
  };
}

Shader lamp(double emission_photons) {
  return [emission_photons](const SurfacePoint&) { return SurfaceSample{0.75, 0.0, 0.75, emission_photons}; };
}

Shader poster(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const double u = s.uv.x(), v = s.uv.y(), f = s.footprint_m;
    // Blocks of 0.2 m (pictures) and text-like strokes of 2.5 x 4 cm.
    const auto bi = static_cast<int64_t>(std::floor(u / 0.2)), bj = static_cast<int64_t>(std::floor(v / 0.2));
    const double picture = 0.08 + 0.5 * cell_value(seed + 1, bi, bj, 0.2, f);
    const auto ti = static_cast<int64_t>(std::floor(u / 0.025)), tj = static_cast<int64_t>(std::floor(v / 0.04));
    const double ink = cell_random(seed + 2, ti, tj) < 0.35 ? 1.0 : 0.0;
    const double text = 0.75 - 0.65 * (0.35 + detail_weight(0.025, f) * (ink - 0.35));
    const double is_picture = 0.35 + detail_weight(0.2, f) * ((cell_random(seed, bi, bj) < 0.35 ? 1.0 : 0.0) - 0.35);
    return SurfaceSample{clamp01(text + is_picture * (picture - text))};
  };
}

Shader wood(uint64_t seed, double albedo) {
  return [seed, albedo](const SurfacePoint& s) {
    const double grain = value_noise(seed, s.uv.x() * 1.5, s.uv.y() * 25.0, s.footprint_m * 25.0);
    return SurfaceSample{clamp01(albedo * (0.8 + 0.4 * grain))};
  };
}

Shader ceiling_tiles(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    const double tile = 0.72 + 0.06 * (value_noise(seed, p.x() * 30, p.y() * 30, s.footprint_m * 30) - 0.5);
    return SurfaceSample{clamp01(tile + grid_coverage(p, 0.6, 0.025, s.footprint_m) * (0.35 - tile))};
  };
}

Shader floor_tiles(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    const double f = s.footprint_m;
    const double tile = 0.33 + 0.05 * value_noise(seed, p.x() * 40, p.y() * 40, f * 40) +
                        0.04 * (fbm(seed + 1, p.x() * 0.3, p.y() * 0.3, 2, f * 0.3) - 0.5);
    return SurfaceSample{clamp01(tile + grid_coverage(p, 0.5, 0.006, f) * (0.18 - tile))};
  };
}

namespace {

double wall_albedo(uint64_t seed, const FacadeStyle& st, double u, double v, double f) {
  switch (st.wall) {
    case FacadeStyle::Wall::Brick: {
      const texture::BrickCell b = texture::bricks({u, v}, 0.24, 0.075, 0.012, f);
      const double brick = st.wall_albedo * (0.75 + 0.5 * (0.5 + b.detail * (cell_random(seed, b.column, b.row) - 0.5)));
      return brick + b.mortar * (st.wall_albedo * 1.5 - brick);
    }
    case FacadeStyle::Wall::Panels: {
      const auto i = static_cast<int64_t>(std::floor(u / 1.5)), j = static_cast<int64_t>(std::floor(v / 1.2));
      const double panel = st.wall_albedo * (0.85 + 0.3 * cell_value(seed, i, j, 1.2, f));
      const double seam = 1.0 - (1.0 - line_coverage(u, 1.5, 0.02, f)) * (1.0 - line_coverage(v, 1.2, 0.02, f));
      return panel + seam * (st.wall_albedo * 0.4 - panel);
    }
    case FacadeStyle::Wall::Plaster:
      break;
  }
  const double splash = 1.0 - 0.25 * texture::interval_coverage(v, -1e9, 0.6, f);  // dirt along the street
  return st.wall_albedo * splash * (0.85 + 0.3 * fbm(seed, u * 0.6, v * 0.6, 4, f * 0.6));
}

}  // namespace

Shader facade(uint64_t seed, const FacadeStyle& st) {
  return [seed, st](const SurfacePoint& s) {
    if (s.face >= 4) return SurfaceSample{clamp01(st.wall_albedo * 0.8)};  // roof / underside
    const double u = s.uv.x(), v = s.position.z() - st.ground_level_m, f = s.footprint_m;
    const SurfaceSample dark_glass{0.02, 0.0, 0.1};
    SurfaceSample out{clamp01(wall_albedo(seed, st, u, v, f))};
    if (st.shop_front) {
      // Ground floor: shop glazing 0.5..2.8 m with mullions every 2 m, a fascia above it.
      const double glazing = texture::interval_coverage(v, 0.5, 2.8, f);
      const double mullion = line_coverage(u, 2.0, 0.08, f);
      const SurfaceSample shop = blend(dark_glass, SurfaceSample{0.25}, mullion);
      out = blend(out, shop, glazing);
      out = blend(out, SurfaceSample{0.55}, texture::interval_coverage(v, 2.85, 3.1, f));
    }
    texture::OpeningGrid windows;
    windows.pitch_u_m = st.window_pitch_m;
    windows.pitch_v_m = st.floor_height_m;
    windows.width_m = st.window_width_m;
    windows.height_m = st.window_height_m;
    windows.u0_m = 0.5 * (st.window_pitch_m - st.window_width_m);
    windows.v0_m = st.sill_height_m + (st.shop_front ? st.floor_height_m : 0.0);
    const texture::OpeningCell w = texture::openings({u, v}, windows, f);
    // Behind the glass: blinds or curtains in some windows (returns), dark rooms in the others.
    const bool blinds = cell_random(seed + 17, w.column, w.row) < 0.3;
    const SurfaceSample inside =
        blinds ? SurfaceSample{clamp01(0.2 + 0.4 * cell_random(seed + 18, w.column, w.row))} : dark_glass;
    // wall (1 - frame - glass) + frame + glass: the glass first, scaled to what the frame leaves.
    out = blend(out, inside, std::min(1.0, w.glass / std::max(1e-9, 1.0 - w.frame)));
    return blend(out, SurfaceSample{0.45}, w.frame);
  };
}

}  // namespace material

}  // namespace lvo::sim
