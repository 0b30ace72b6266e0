#include "projector_params.hpp"

#include <stdexcept>

namespace lvo::image {

using lvo::sdk::ParamSpec;

namespace {

void add_auto_exposure_specs(std::vector<ParamSpec>& specs) {
  specs.push_back(ParamSpec::Double("ae_lo_percent", 10.0, 0.0, 45.0, "%",
                                    "Percent of valid pixels at the dark end mapped below the stretch (SDK AutoExposure lo_percentile x 100)."));
  specs.push_back(ParamSpec::Double("ae_hi_percent", 10.0, 0.0, 45.0, "%",
                                    "Percent of valid pixels at the bright end mapped above the stretch (SDK AutoExposure hi_percentile x 100)."));
  specs.push_back(ParamSpec::Double("ae_damping", 0.9, 0.0, 0.99, "",
                                    "Per-frame low-pass factor on the percentiles; 0 stretches every frame on its own, higher is steadier."));
  specs.push_back(ParamSpec::Int("ae_update_every_frames", 3, 1, 1000, "frames",
                                 "Recompute the percentiles every this many frames (the damped state is applied every frame)."));
}

void add_tone_specs(std::vector<ParamSpec>& specs, double default_gamma) {
  specs.push_back(ParamSpec::Double("gamma", default_gamma, 0.1, 4.0, "",
                                    "Exponent applied to the [0,1] image before quantisation; 0.5 = sqrt (ouster-ros), 1 = linear."));
  specs.push_back(ParamSpec::Bool("clahe", false,
                                  "Apply contrast-limited adaptive histogram equalisation to the U8 image (helps flat, low-contrast scenes)."));
  specs.push_back(ParamSpec::Double("clahe_clip_limit", 2.0, 0.1, 40.0, "",
                                    "CLAHE clip limit as a multiple of the mean histogram bin; larger = stronger local contrast and noise."));
  specs.push_back(ParamSpec::Int("clahe_tile_px", 32, 4, 4096, "px",
                                 "Edge length of the square CLAHE tiles in pixels."));
}

ToneConfig tone_config(const lvo::sdk::Params& p) {
  ToneConfig t;
  t.gamma = p.get_double("gamma");
  t.clahe = p.get_bool("clahe");
  t.clahe_clip_limit = p.get_double("clahe_clip_limit");
  t.clahe_tile_px = static_cast<int>(p.get_int("clahe_tile_px"));
  return t;
}

}  // namespace

std::vector<ParamSpec> photon_projector_param_specs(PhotonChannel channel) {
  std::vector<ParamSpec> specs;
  add_auto_exposure_specs(specs);
  // Photon counts are shot-noise dominated: sqrt evens out the noise across grey levels.
  // Reflectivity is already a calibrated, roughly perceptual scale, so it stays linear.
  add_tone_specs(specs, channel == PhotonChannel::kReflectivity ? 1.0 : 0.5);
  if (channel == PhotonChannel::kNearIr)
    specs.push_back(ParamSpec::Bool("beam_uniformity", true,
                                    "Remove each beam's dark-count offset (SDK BeamUniformityCorrector) so rows do not form stripes."));
  return specs;
}

PhotonProjectorConfig photon_projector_config(const lvo::sdk::Params& p, PhotonChannel channel) {
  PhotonProjectorConfig c;
  c.auto_exposure.lo_fraction = p.get_double("ae_lo_percent") / 100.0;
  c.auto_exposure.hi_fraction = p.get_double("ae_hi_percent") / 100.0;
  c.auto_exposure.damping = p.get_double("ae_damping");
  c.auto_exposure.update_every = static_cast<int>(p.get_int("ae_update_every_frames"));
  c.tone = tone_config(p);
  c.beam_uniformity = channel == PhotonChannel::kNearIr && p.get_bool("beam_uniformity");
  return c;
}

std::vector<ParamSpec> range_projector_param_specs() {
  std::vector<ParamSpec> specs;
  specs.push_back(ParamSpec::String("range_mapping", "log", "log|inverse",
                                    "Grey-value curve: log spreads contrast evenly over depth, inverse favours near structure."));
  specs.push_back(ParamSpec::Double("min_range_m", 0.5, 0.01, 1000.0, "m",
                                    "Closer returns are masked out (sensor housing, blind zone); the curve starts here."));
  specs.push_back(ParamSpec::Double("max_range_m", 100.0, 0.1, 10000.0, "m",
                                    "Farther returns are masked out; the curve ends here."));
  add_tone_specs(specs, 1.0);
  return specs;
}

RangeProjectorConfig range_projector_config(const lvo::sdk::Params& p) {
  RangeProjectorConfig c;
  try {
    c.mapping.curve = parse_range_curve(p.get_string("range_mapping"));
  } catch (const std::invalid_argument& e) {
    throw lvo::sdk::BadParameter(e.what());
  }
  c.mapping.min_range_m = p.get_double("min_range_m");
  c.mapping.max_range_m = p.get_double("max_range_m");
  if (!(c.mapping.max_range_m > c.mapping.min_range_m))
    throw lvo::sdk::BadParameter("max_range_m must be larger than min_range_m");
  c.tone = tone_config(p);
  return c;
}

PhotonProjector make_photon_projector(const lvo::sdk::Params& params, PhotonChannel channel) {
  const PhotonProjectorConfig config = photon_projector_config(params, channel);
  try {
    return PhotonProjector(channel, config);
  } catch (const std::invalid_argument& e) {
    throw lvo::sdk::BadParameter(e.what());
  }
}

RangeProjector make_range_projector(const lvo::sdk::Params& params) {
  const RangeProjectorConfig config = range_projector_config(params);
  try {
    return RangeProjector(config);
  } catch (const std::invalid_argument& e) {
    throw lvo::sdk::BadParameter(e.what());
  }
}

}  // namespace lvo::image
