#include "lvo/sim/radiometry.hpp"

#include <algorithm>
#include <cmath>

namespace lvo::sim {

uint8_t reflectivity_value(double relative) {
  if (!(relative > 0)) return 0;
  const double v = relative <= 1.0 ? 100.0 * relative : 100.0 + 40.0 * std::log2(relative);
  return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

namespace {

uint16_t near_ir_count(double ambient_photons, double dark_count_photons, const RadiometryParams& p, KeyedRng* noise) {
  double n = ambient_photons;
  if (noise) n = noise->poisson(ambient_photons + dark_count_photons) + p.nir_read_noise_photons * noise->normal();
  return static_cast<uint16_t>(std::clamp(std::lround(n), 0L, 65535L));
}

}  // namespace

PixelMeasurement measure_no_surface(double ambient_photons, double dark_count_photons, const RadiometryParams& p,
                                    KeyedRng* noise) {
  PixelMeasurement m;
  m.near_ir = near_ir_count(ambient_photons, dark_count_photons, p, noise);
  return m;
}

PixelMeasurement measure_surface(double range_m, double cos_incidence, const SurfaceSample& s, double ambient_photons,
                                 double dark_count_photons, const RadiometryParams& p, KeyedRng* noise) {
  PixelMeasurement m;
  m.near_ir = near_ir_count(ambient_photons, dark_count_photons, p, noise);
  const double c = std::clamp(cos_incidence, 0.0, 1.0);
  // Lambertian part falls with the cosine; retroreflective sheeting returns towards the source
  // over a wide range of angles.
  const double reflect = s.albedo * c + s.retro_gain * (0.3 + 0.7 * c);
  const double r_eff = std::max(range_m, 0.5);  // the receiver optics do not focus closer
  double expected = p.signal_photons_at_1m * reflect / (r_eff * r_eff);
  expected = p.saturation_photons * (1.0 - std::exp(-expected / p.saturation_photons));
  // Measured photons: shot noise of the return plus the background's variance.
  double signal = expected;
  if (noise) signal = std::max(0.0, noise->poisson(expected) + std::sqrt(0.02 * ambient_photons) * noise->normal());
  const double threshold = p.detection_threshold_photons + p.ambient_threshold_factor * std::sqrt(ambient_photons);
  if (signal < threshold || range_m < p.min_range_m || range_m > p.max_range_m) return m;

  double measured_range_m = range_m;
  if (noise) {
    const double weak = p.range_noise_weak_m * std::sqrt(threshold / std::max(signal, threshold));
    const double sigma_timing = p.range_noise_floor_m + weak;
    // The footprint of a divergent beam on a slanted surface spans a range interval.
    const double tan_incidence = std::sqrt(std::max(0.0, 1.0 - c * c)) / std::max(c, 1e-3);
    const double sigma_footprint = std::min(0.3, 0.5 * p.beam_divergence_rad * range_m * tan_incidence);
    measured_range_m += std::hypot(sigma_timing, sigma_footprint) * noise->normal();
  }
  if (measured_range_m < p.min_range_m) return m;
  m.range_mm = static_cast<uint32_t>(std::lround(measured_range_m * 1000.0));
  m.signal = static_cast<uint16_t>(std::clamp(std::lround(signal), 1L, 65535L));
  // The sensor's reflectivity: signal corrected for range (not for incidence), per Ouster.
  m.reflectivity = reflectivity_value(signal * measured_range_m * measured_range_m / p.signal_photons_at_1m);
  return m;
}

}  // namespace lvo::sim
