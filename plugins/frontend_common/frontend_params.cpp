#include "frontend_params.hpp"

#include <memory>
#include <stdexcept>

#include "orb_detection.hpp"

namespace lvo::image {

using lvo::sdk::ParamSpec;

namespace {

int int_param(const lvo::sdk::Params& p, const char* name) { return static_cast<int>(p.get_int(name)); }

void add_spreading_specs(std::vector<ParamSpec>& s) {
  s.push_back(ParamSpec::Int("bucket_cell_px", 32, 4, 4096, "px",
                             "Edge of the square grid cells features are spread over (each cell gives its best first)."));
  s.push_back(ParamSpec::Int("mask_erosion_px", 1, 0, 16, "px",
                             "Features keep this distance from invalid pixels, whose dark holes create fake corners."));
}

void add_descriptor_specs(std::vector<ParamSpec>& s) {
  s.push_back(ParamSpec::Int("n_features", 1000, 1, 100000, "",
                             "Features kept per frame after grid bucketing."));
  add_spreading_specs(s);
  s.push_back(ParamSpec::Double("ratio", 0.8, 0.1, 1.0, "",
                                "Lowe ratio test: best Hamming distance must be below ratio x second best; 1 disables it."));
  s.push_back(ParamSpec::Bool("cross_check", true,
                              "Keep a match only if it is also the best match in the cur -> prev direction."));
  s.push_back(ParamSpec::Double("max_displacement_px", 0.0, 0.0, 100000.0, "px",
                                "If > 0, only pairs at most this far apart (circularly in columns) are candidates."));
  s.push_back(ParamSpec::Double("search_radius_px", 32.0, 0.0, 100000.0, "px",
                                "With the host's motion prediction, compare each feature only with those within this many "
                                "pixels (per axis) of its predicted position; 0 = always all pairs."));
  s.push_back(ParamSpec::Bool("subpixel", true,
                              "Refine keypoints to sub-pixel corner positions; off = positions on the detector's pyramid grid."));
}

}  // namespace

std::vector<ParamSpec> orb_param_specs() {
  std::vector<ParamSpec> s;
  add_descriptor_specs(s);
  s.push_back(ParamSpec::Int("fast_threshold", 10, 1, 254, "grey levels",
                             "FAST corner threshold; lower finds more, weaker corners in flat LiDAR images."));
  s.push_back(ParamSpec::Int("n_levels", 4, 1, 12, "", "ORB pyramid levels."));
  s.push_back(ParamSpec::Double("scale_factor", 1.2, 1.05, 2.0, "", "ORB pyramid decimation ratio between levels."));
  s.push_back(ParamSpec::Int("patch_size_px", 19, 5, 63, "px",
                             "ORB descriptor patch edge (and edge threshold); smaller suits the few rows of a LiDAR image."));
  return s;
}

OrbConfig orb_config(const lvo::sdk::Params& p) {
  OrbConfig c;
  c.fast_threshold = int_param(p, "fast_threshold");
  c.n_levels = int_param(p, "n_levels");
  c.scale_factor = p.get_double("scale_factor");
  c.patch_size_px = int_param(p, "patch_size_px");
  return c;
}

std::vector<ParamSpec> brisk_param_specs() {
  std::vector<ParamSpec> s;
  add_descriptor_specs(s);
  s.push_back(ParamSpec::Int("threshold", 20, 1, 254, "grey levels", "AGAST detection threshold of BRISK."));
  // One octave by default: consecutive 10 Hz scans barely change scale, a 128-row image has
  // little room for coarse octaves, and each octave costs detection time and a wider seam band.
  s.push_back(ParamSpec::Int("n_octaves", 1, 0, 6, "", "BRISK scale-space octaves (0 = single scale)."));
  s.push_back(ParamSpec::Double("pattern_scale", 1.0, 0.5, 4.0, "", "Scale of the BRISK sampling pattern."));
  return s;
}

BriskConfig brisk_config(const lvo::sdk::Params& p) {
  BriskConfig c;
  c.threshold = int_param(p, "threshold");
  c.n_octaves = int_param(p, "n_octaves");
  c.pattern_scale = p.get_double("pattern_scale");
  return c;
}

DescriptorFrontendConfig descriptor_frontend_config(const lvo::sdk::Params& p) {
  DescriptorFrontendConfig c;
  c.max_features = int_param(p, "n_features");
  c.bucket_cell_px = int_param(p, "bucket_cell_px");
  c.mask_erosion_px = int_param(p, "mask_erosion_px");
  c.matching.ratio = p.get_double("ratio");
  c.matching.cross_check = p.get_bool("cross_check");
  c.matching.max_displacement_px = p.get_double("max_displacement_px");
  c.matching.search_radius_px = p.get_double("search_radius_px");
  c.subpixel = p.get_bool("subpixel");
  return c;
}

std::vector<ParamSpec> klt_param_specs() {
  std::vector<ParamSpec> s;
  s.push_back(ParamSpec::Int("max_tracks", 1000, 1, 100000, "", "Tracks are topped up to this many."));
  s.push_back(ParamSpec::Int("min_tracks", 500, 0, 100000, "",
                             "New corners are detected when fewer tracks survive (must not exceed max_tracks)."));
  s.push_back(ParamSpec::Int("win_size_px", 21, 5, 101, "px", "Lucas-Kanade window edge at each pyramid level."));
  s.push_back(ParamSpec::Int("pyramid_levels", 3, 0, 6, "",
                             "Pyramid levels above full resolution; each doubles the motion LK can follow."));
  s.push_back(ParamSpec::Int("predicted_pyramid_levels", 0, 0, 6, "",
                             "Pyramid levels when the host predicts the motion (LK starts at the predicted position); "
                             "if most tracks are lost, they are tracked again with pyramid_levels."));
  s.push_back(ParamSpec::Int("max_iterations", 30, 1, 1000, "", "Lucas-Kanade iterations per pyramid level."));
  s.push_back(ParamSpec::Double("fb_max_error_px", 0.5, 0.01, 10.0, "px",
                                "Forward-backward check: tracking cur -> prev must return within this distance."));
  s.push_back(ParamSpec::Double("min_distance_px", 8.0, 1.0, 256.0, "px",
                                "New corners keep this distance from each other and from live tracks."));
  s.push_back(ParamSpec::Double("quality_level", 0.01, 0.0001, 1.0, "",
                                "Shi-Tomasi corner strength a new corner needs, relative to the frame's strongest."));
  add_spreading_specs(s);
  return s;
}

KltConfig klt_config(const lvo::sdk::Params& p) {
  KltConfig c;
  c.max_tracks = int_param(p, "max_tracks");
  c.min_tracks = int_param(p, "min_tracks");
  if (c.min_tracks > c.max_tracks) throw lvo::sdk::BadParameter("min_tracks must not exceed max_tracks");
  c.win_size_px = int_param(p, "win_size_px");
  c.pyramid_levels = int_param(p, "pyramid_levels");
  c.predicted_pyramid_levels = int_param(p, "predicted_pyramid_levels");
  c.max_iterations = int_param(p, "max_iterations");
  c.fb_max_error_px = p.get_double("fb_max_error_px");
  c.min_distance_px = p.get_double("min_distance_px");
  c.quality_level = p.get_double("quality_level");
  c.bucket_cell_px = int_param(p, "bucket_cell_px");
  c.mask_erosion_px = int_param(p, "mask_erosion_px");
  return c;
}

template <class F>
auto rejecting_as_bad_parameter(F&& build) {
  try {
    return build();
  } catch (const std::invalid_argument& e) {
    throw lvo::sdk::BadParameter(e.what());
  }
}

DescriptorFrontend make_orb_frontend(const lvo::sdk::Params& params) {
  const OrbConfig orb = orb_config(params);
  const DescriptorFrontendConfig frontend = descriptor_frontend_config(params);
  return rejecting_as_bad_parameter([&] {
    const int detections = frontend.max_features * frontend.detect_oversample;
    // Detection is OrbDetector's (same keypoints, FAST only where the mask allows keypoints),
    // and so is the description of the kept ones where it can (cv::ORB's descriptors, on the
    // pyramid detection built, orientations only for the kept keypoints). One detector per
    // frontend: detection runs under the frame cache's lock, description on match()'s thread.
    auto detector = std::make_shared<OrbDetector>(orb, detections);
    const bool describes = detector->can_describe();
    DescriptorFrontend::PyramidDescriber describer;
    if (describes) {
      describer.take = [detector] { return detector->take_pyramid(); };
      describer.describe = [detector](const std::vector<cv::Mat>& pyramid, std::vector<cv::KeyPoint>& keypoints,
                                      cv::Mat& descriptors) { detector->describe(pyramid, keypoints, descriptors); };
    }
    return DescriptorFrontend(make_orb(orb, detections), orb_band_px(orb), frontend,
                              [detector, describes](const cv::Mat& image, const cv::Mat& mask,
                                                    std::vector<cv::KeyPoint>& keypoints) {
                                detector->detect(image, mask, keypoints, !describes);
                              },
                              std::move(describer));
  });
}

DescriptorFrontend make_brisk_frontend(const lvo::sdk::Params& params) {
  const BriskConfig brisk = brisk_config(params);
  const DescriptorFrontendConfig frontend = descriptor_frontend_config(params);
  return rejecting_as_bad_parameter(
      [&] { return DescriptorFrontend(make_brisk(brisk), brisk_band_px(brisk), frontend); });
}

KltTracker make_klt_tracker(const lvo::sdk::Params& params) {
  const KltConfig config = klt_config(params);
  return rejecting_as_bad_parameter([&] { return KltTracker(config); });
}

}  // namespace lvo::image
