#pragma once
// What one Ouster pixel reports for what its beam met: the photon budget of the laser return
// (reflectivity, incidence angle, range), detection against the ambient background, photon
// (shot) noise, detector saturation, range noise, and the passive near-IR count with its
// per-beam dark count. Units: photons per pixel per frame, metres.
#include <cstdint>

#include "lvo/sim/materials.hpp"
#include "lvo/sim/random.hpp"

namespace lvo::sim {

struct RadiometryParams {
  /// Laser photons back from a white (albedo 1) Lambertian target at 1 m, normal incidence.
  /// With the threshold below: ~120 m range at 80 % and ~42 m at 10 % reflectivity (the order of
  /// an OS-1's specification).
  double signal_photons_at_1m = 1.08e5;
  double detection_threshold_photons = 6.0;
  /// Sunlight raises the detection threshold (background shot noise): += factor * sqrt(ambient).
  double ambient_threshold_factor = 0.08;
  double min_range_m = 0.3;
  double max_range_m = 150.0;
  /// The SPAD detector saturates softly: measured = S * (1 - exp(-true / S)).
  double saturation_photons = 30000.0;
  double range_noise_floor_m = 0.008;   ///< 1-sigma at strong returns
  double range_noise_weak_m = 0.02;     ///< additional 1-sigma at the detection threshold
  double beam_divergence_rad = 0.0031;  ///< footprint spread: range noise on slanted surfaces
  double nir_read_noise_photons = 3.0;
};

struct PixelMeasurement {
  uint32_t range_mm = 0;  ///< 0: no return
  uint16_t signal = 0;
  uint8_t reflectivity = 0;
  uint16_t near_ir = 0;
};

/// The pixel of a beam that met a surface at range_m (beam origin to hit plus the beam-origin
/// offset, as the sensor reports it). cos_incidence = |normal . beam|. ambient: near-IR photons
/// from the point (scene light), dark: this beam's dark count. noise == nullptr: an ideal sensor
/// (expected photon counts, no range noise, deterministic detection).
PixelMeasurement measure_surface(double range_m, double cos_incidence, const SurfaceSample& surface,
                                 double ambient_photons, double dark_count_photons, const RadiometryParams& params,
                                 KeyedRng* noise);

/// The pixel of a beam that met nothing (sky, or beyond the scene): no range, ambient only.
PixelMeasurement measure_no_surface(double ambient_photons, double dark_count_photons, const RadiometryParams& params,
                                    KeyedRng* noise);

/// Ouster's reflectivity scale: 0..100 linear for Lambertian targets, 101..255 logarithmic for
/// retroreflectors; `relative` = returned photons * range^2 / signal_photons_at_1m.
uint8_t reflectivity_value(double relative);

}  // namespace lvo::sim
