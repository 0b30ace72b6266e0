#include "lvo/sim/materials.hpp"

#include <algorithm>
#include <cmath>

#include "lvo/sim/textures.hpp"

namespace lvo::sim::material {

using texture::cell_random;
using texture::fbm;
using texture::value_noise;

namespace {
double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
// World coordinates along a surface for textures that must not depend on the primitive's own
// frame (pavement continuing across several boxes).
Eigen::Vector2d world_xy(const SurfacePoint& s) { return s.position.head<2>(); }
}  // namespace

Shader uniform(double albedo) {
  return [albedo](const SurfacePoint&) { return SurfaceSample{albedo}; };
}

Shader asphalt(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    // Aggregate speckle, large-scale wear and the odd darker repair patch.
    double a = 0.09 + 0.05 * fbm(seed, p.x() * 0.7, p.y() * 0.7, 3) + 0.03 * (value_noise(seed + 1, p.x() * 9, p.y() * 9) - 0.5);
    if (value_noise(seed + 2, p.x() * 0.15, p.y() * 0.15) > 0.78) a *= 0.65;
    return SurfaceSample{clamp01(a)};
  };
}

Shader concrete(uint64_t seed, double albedo) {
  return [seed, albedo](const SurfacePoint& s) {
    const double n = fbm(seed, s.uv.x() * 1.3, s.uv.y() * 1.3, 4);
    return SurfaceSample{clamp01(albedo * (0.8 + 0.4 * n))};
  };
}

Shader paving(uint64_t seed, double tile_m, double albedo) {
  return [seed, tile_m, albedo](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    if (texture::on_grid_line(p.x(), tile_m, 0.012) || texture::on_grid_line(p.y(), tile_m, 0.012))
      return SurfaceSample{albedo * 0.55};
    const auto i = static_cast<int64_t>(std::floor(p.x() / tile_m)), j = static_cast<int64_t>(std::floor(p.y() / tile_m));
    const double tile = 0.85 + 0.3 * cell_random(seed, i, j);
    const double stain = 0.85 + 0.3 * fbm(seed + 3, p.x() * 0.5, p.y() * 0.5, 3);
    return SurfaceSample{clamp01(albedo * tile * stain)};
  };
}

Shader glass() {
  // Clear glass transmits 865 nm into a dark interior: almost no return; it mirrors some sky.
  return [](const SurfacePoint&) { return SurfaceSample{0.02, 0.0, 0.12}; };
}

Shader foliage(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const double n = value_noise(seed, s.position.x() * 3.0 + s.position.z(), s.position.y() * 3.0);
    SurfaceSample leaf{clamp01(0.42 + 0.2 * n)};  // chlorophyll is bright in the near-IR
    leaf.translucency = 0.4;                      // and leaves transmit it
    return leaf;
  };
}

Shader bark(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    return SurfaceSample{clamp01(0.16 + 0.08 * value_noise(seed, s.uv.x() * 12.0, s.uv.y() * 3.0))};
  };
}

Shader grass(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    double a = 0.34 + 0.18 * fbm(seed, p.x() * 0.2, p.y() * 0.2, 4) + 0.06 * (value_noise(seed + 5, p.x() * 4, p.y() * 4) - 0.5);
    if (value_noise(seed + 9, p.x() * 0.05, p.y() * 0.05) > 0.7) a *= 0.6;  // dry / bare patches
    return SurfaceSample{clamp01(a)};
  };
}

Shader dirt(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    return SurfaceSample{clamp01(0.17 + 0.1 * fbm(seed, p.x() * 0.8 + s.position.z(), p.y() * 0.8, 4))};
  };
}

Shader retro_sign(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    // Symbols: a few dark blocks on the sheeting, different per sign (the sign's position).
    const auto cx = static_cast<int64_t>(std::floor(s.uv.x() / 0.12)), cy = static_cast<int64_t>(std::floor(s.uv.y() / 0.12));
    const uint64_t sign = static_cast<uint64_t>(std::llround(s.position.x() * 3.0) * 131 + std::llround(s.position.y() * 3.0));
    if (cell_random(seed + sign, cx, cy) < 0.3) return SurfaceSample{0.05};
    return SurfaceSample{0.7, 300.0};
  };
}

Shader paint(uint64_t seed, double albedo) {
  return [seed, albedo](const SurfacePoint& s) {
    return SurfaceSample{clamp01(albedo * (0.92 + 0.16 * value_noise(seed, s.uv.x() * 2.0, s.uv.y() * 2.0)))};
  };
}

Shader lamp(double emission_photons) {
  return [emission_photons](const SurfacePoint&) { return SurfaceSample{0.75, 0.0, 0.75, emission_photons}; };
}

Shader poster(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const double u = s.uv.x(), v = s.uv.y();
    // Blocks of 0.2 m (pictures) and text-like strokes of 2.5 cm.
    const auto bi = static_cast<int64_t>(std::floor(u / 0.2)), bj = static_cast<int64_t>(std::floor(v / 0.2));
    const double block = cell_random(seed, bi, bj);
    if (block < 0.35) return SurfaceSample{0.08 + 0.5 * cell_random(seed + 1, bi, bj)};
    const auto ti = static_cast<int64_t>(std::floor(u / 0.025)), tj = static_cast<int64_t>(std::floor(v / 0.04));
    return SurfaceSample{cell_random(seed + 2, ti, tj) < 0.35 ? 0.1 : 0.75};
  };
}

Shader wood(uint64_t seed, double albedo) {
  return [seed, albedo](const SurfacePoint& s) {
    const double grain = value_noise(seed, s.uv.x() * 1.5, s.uv.y() * 25.0);
    return SurfaceSample{clamp01(albedo * (0.8 + 0.4 * grain))};
  };
}

Shader ceiling_tiles(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    if (texture::on_grid_line(p.x(), 0.6, 0.025) || texture::on_grid_line(p.y(), 0.6, 0.025)) return SurfaceSample{0.35};
    return SurfaceSample{clamp01(0.72 + 0.06 * (value_noise(seed, p.x() * 30, p.y() * 30) - 0.5))};
  };
}

Shader floor_tiles(uint64_t seed) {
  return [seed](const SurfacePoint& s) {
    const Eigen::Vector2d p = world_xy(s);
    if (texture::on_grid_line(p.x(), 0.5, 0.006) || texture::on_grid_line(p.y(), 0.5, 0.006)) return SurfaceSample{0.18};
    const double speck = value_noise(seed, p.x() * 40, p.y() * 40);
    return SurfaceSample{clamp01(0.33 + 0.05 * speck + 0.04 * (fbm(seed + 1, p.x() * 0.3, p.y() * 0.3, 2) - 0.5))};
  };
}

namespace {

double wall_albedo(uint64_t seed, const FacadeStyle& st, double u, double v) {
  switch (st.wall) {
    case FacadeStyle::Wall::Brick: {
      const texture::BrickCell b = texture::bricks({u, v}, 0.24, 0.075, 0.012);
      if (b.mortar) return st.wall_albedo * 1.5;
      return st.wall_albedo * (0.75 + 0.5 * cell_random(seed, b.column, b.row));
    }
    case FacadeStyle::Wall::Panels: {
      if (texture::on_grid_line(u, 1.5, 0.02) || texture::on_grid_line(v, 1.2, 0.02)) return st.wall_albedo * 0.4;
      const auto i = static_cast<int64_t>(std::floor(u / 1.5)), j = static_cast<int64_t>(std::floor(v / 1.2));
      return st.wall_albedo * (0.85 + 0.3 * cell_random(seed, i, j));
    }
    case FacadeStyle::Wall::Plaster:
      break;
  }
  const double dirt = v < 0.6 ? 0.75 : 1.0;  // splash zone along the street
  return st.wall_albedo * dirt * (0.85 + 0.3 * fbm(seed, u * 0.6, v * 0.6, 4));
}

}  // namespace

Shader facade(uint64_t seed, const FacadeStyle& st) {
  return [seed, st](const SurfacePoint& s) {
    if (s.face >= 4) return SurfaceSample{clamp01(st.wall_albedo * 0.8)};  // roof / underside
    const double u = s.uv.x(), v = s.position.z() - st.ground_level_m;
    texture::OpeningGrid windows;
    windows.pitch_u_m = st.window_pitch_m;
    windows.pitch_v_m = st.floor_height_m;
    windows.width_m = st.window_width_m;
    windows.height_m = st.window_height_m;
    windows.u0_m = 0.5 * (st.window_pitch_m - st.window_width_m);
    windows.v0_m = st.sill_height_m + (st.shop_front ? st.floor_height_m : 0.0);
    if (st.shop_front && v < st.floor_height_m) {
      // Shop fronts: wide glazing 0.5..2.8 m with mullions every 2 m, and a fascia above.
      if (v > 0.5 && v < 2.8) {
        if (texture::on_grid_line(u, 2.0, 0.08)) return SurfaceSample{0.25};
        return SurfaceSample{0.02, 0.0, 0.1};
      }
      if (v > 2.85 && v < 3.1) return SurfaceSample{0.55};
    }
    const texture::OpeningCell w = texture::openings({u, v}, windows);
    if (w.frame) return SurfaceSample{0.45};
    if (w.inside) {
      // Behind the glass: blinds or curtains in some windows (returns), dark rooms in the others.
      const double r = cell_random(seed + 17, w.column, w.row);
      if (r < 0.3) return SurfaceSample{clamp01(0.2 + 0.4 * cell_random(seed + 18, w.column, w.row))};
      return SurfaceSample{0.02, 0.0, 0.1};
    }
    return SurfaceSample{clamp01(wall_albedo(seed, st, u, v))};
  };
}

}  // namespace lvo::sim::material
