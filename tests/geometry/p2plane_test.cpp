// The dense point-to-plane solver (plugins/solver_p2plane) on scans rendered by the simulator at
// two KNOWN poses (static sensor, so no motion distortion): it must recover the motion from a
// perturbed seed, keep what the geometry cannot observe where the features are switched off
// (a corridor's axis), and fail cleanly on degenerate input.
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/geometry/umeyama.hpp"
#include "lvo/host/plugin_instance.hpp"
#include "lvo/host/plugin_registry.hpp"
#include "lvo/ouster/scan_builder.hpp"
#include "lvo/ouster/xyz_lut.hpp"
#include "lvo/p2plane/point_to_plane_solver.hpp"
#include "lvo/pipeline/deskew.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "lvo/sdk/eigen.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/sensor_metadata.hpp"
#include "lvo/sim/sensor_model.hpp"
#include "lvo/sim/trajectory.hpp"

namespace {

using lvo::geometry::RigidMotion;
using lvo::p2plane::DenseResult;
using lvo::p2plane::OrganizedCloud;
using lvo::p2plane::PointToPlaneSolver;
using lvo::p2plane::SolverOptions;
constexpr double kDeg = std::numbers::pi / 180.0;

RigidMotion motion_of(const Eigen::Isometry3d& T) {
  RigidMotion m;
  m.R_prev_cur = T.rotation();
  m.t_prev_cur = T.translation();
  return m;
}

Eigen::Isometry3d isometry(const Eigen::Vector3d& rotation_vector_rad, const Eigen::Vector3d& t_m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (rotation_vector_rad.norm() > 0) T.linear() = Eigen::AngleAxisd(rotation_vector_rad.norm(), rotation_vector_rad.normalized()).toRotationMatrix();
  T.translation() = t_m;
  return T;
}

/// One scan of the nominal OS-1-128 standing still at T_world_sensor in `scene`, decoded exactly
/// as `lvo run` decodes a recording (reader look-up table, destaggered).
lvo::LidarScan render(const lvo::sim::Scene& scene, const Eigen::Isometry3d& T_world_sensor, bool noise, uint64_t seed = 3) {
  static const auto sensor = std::make_shared<const lvo::SensorInfo>(lvo::sim::nominal_os1_128());
  static const lvo::ouster::XyzLut lut = lvo::ouster::make_xyz_lut(*sensor);
  const lvo::sim::Trajectory still = lvo::sim::static_trajectory(T_world_sensor);
  lvo::sim::SensorModelOptions o;
  o.noise = noise;
  o.ambient_rays = 1;  // the solver does not look at the near-IR
  const lvo::sim::SensorModel model(sensor, scene, still, o, seed);
  return lvo::ouster::make_lidar_scan(model.simulate_frame(0), sensor, lut, 0);
}

OrganizedCloud cloud_of(const lvo::LidarScan& s) {
  return {s.height, s.width, s.xyz_m.data(), s.range_m.data(), s.valid.data()};
}

/// Feature correspondences as the lifting would give them: xyz of current-scan pixels and the
/// same points in the previous frame through the true motion, with isotropic noise.
struct FeatureSet {
  std::vector<Eigen::Vector3d> p_prev_m, p_cur_m;
  std::vector<double> weight;
  std::vector<uint32_t> indices;
  lvo::p2plane::FeatureTerms terms() const { return {{p_prev_m, p_cur_m, weight}, indices}; }
};
FeatureSet features_of(const lvo::LidarScan& cur, const RigidMotion& T_prev_cur, int count, double noise_m, uint64_t seed) {
  FeatureSet f;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pixel(0, cur.valid.size() - 1);
  std::normal_distribution<double> gauss(0.0, noise_m);
  while (static_cast<int>(f.p_cur_m.size()) < count) {
    const std::size_t i = pixel(rng);
    if (!cur.valid[i] || cur.range_m[i] < 1.0f) continue;
    const Eigen::Vector3d p(cur.xyz_m[3 * i], cur.xyz_m[3 * i + 1], cur.xyz_m[3 * i + 2]);
    f.p_cur_m.push_back(p);
    f.p_prev_m.push_back(T_prev_cur.apply(p) + Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)));
    f.weight.push_back(1.0);
    f.indices.push_back(static_cast<uint32_t>(f.indices.size()));
  }
  return f;
}

double translation_error_m(const RigidMotion& a, const RigidMotion& b) { return (a.t_prev_cur - b.t_prev_cur).norm(); }
double rotation_error_deg(const RigidMotion& a, const RigidMotion& b) {
  return lvo::geometry::rotation_angle_between(a.R_prev_cur, b.R_prev_cur) / kDeg;
}

/// The seed error of the issue: a few cm and about half a degree.
RigidMotion perturbed(const RigidMotion& T) {
  return motion_of(isometry(Eigen::Vector3d(0.2, -0.3, 0.35) * kDeg, Eigen::Vector3d(0.03, -0.02, 0.015)) *
                   isometry(Eigen::AngleAxisd(T.R_prev_cur).angle() * Eigen::AngleAxisd(T.R_prev_cur).axis(), T.t_prev_cur));
}

/// A handheld step of the urban walk: the walk's pose at 2 s, then 0.13 m mostly forward, a
/// degree of yaw, a little pitch and roll.
struct UrbanPair {
  std::unique_ptr<lvo::sim::Scene> scene = lvo::sim::build_scene(lvo::sim::SceneKind::Urban, 1);
  Eigen::Isometry3d T_world_prev = lvo::sim::make_trajectory(lvo::sim::TrajectoryKind::Walk, *scene, 10.0, 1).T_world_sensor(2.0);
  Eigen::Isometry3d T_prev_cur = isometry(Eigen::Vector3d(0.15, -0.1, 1.0) * kDeg, Eigen::Vector3d(0.12, 0.04, 0.01));
};

TEST(P2PlaneSolver, RecoversTheMotionFromAPerturbedSeedOnANoiseFreeUrbanScene) {
  const UrbanPair pair;
  const lvo::LidarScan prev = render(*pair.scene, pair.T_world_prev, false);
  const lvo::LidarScan cur = render(*pair.scene, pair.T_world_prev * pair.T_prev_cur, false);
  const RigidMotion truth = motion_of(pair.T_prev_cur), seed = perturbed(truth);
  ASSERT_GT(translation_error_m(seed, truth), 0.03);
  ASSERT_GT(rotation_error_deg(seed, truth), 0.4);
  const FeatureSet features = features_of(cur, truth, 300, 0.0, 5);

  PointToPlaneSolver solver{SolverOptions{}};
  const DenseResult r = solver.solve(cloud_of(prev), cloud_of(cur), features.terms(), seed);
  std::printf("noise-free urban: %.3f mm, %.4f deg, %d iterations, %zu associations, rmse %.2f mm, condition %.3f\n",
              1e3 * translation_error_m(r.T_prev_cur, truth), rotation_error_deg(r.T_prev_cur, truth), r.iterations,
              r.associations, 1e3 * r.rmse_m, r.condition);
  ASSERT_TRUE(r.dense_ok) << r.failure;
  EXPECT_LT(translation_error_m(r.T_prev_cur, truth), 0.002);
  EXPECT_LT(rotation_error_deg(r.T_prev_cur, truth), 0.01);
  EXPECT_GT(r.associations, 5000u);
  EXPECT_LT(r.rmse_m, 0.005);
  EXPECT_GT(r.condition, 0.01) << "a street pins every direction down";
}

// The simulated OS-1's range noise is 8 mm at strong returns, more on weak and slanted ones
// (the point-to-plane RMS is ~2 cm); 10^4 residuals average it down to the millimetre. The
// bound is the per-step budget with margin (3 mm, 0.03 deg); a typical result is ~1 mm.
TEST(P2PlaneSolver, StaysWithinThreeMillimetresWithTheSensorsRangeNoise) {
  const UrbanPair pair;
  const lvo::LidarScan prev = render(*pair.scene, pair.T_world_prev, true, 7);
  const lvo::LidarScan cur = render(*pair.scene, pair.T_world_prev * pair.T_prev_cur, true, 8);
  const RigidMotion truth = motion_of(pair.T_prev_cur), seed = perturbed(truth);
  // Features as noisy as lifted KLT tracks (a few cm).
  const FeatureSet features = features_of(cur, truth, 300, 0.03, 6);
  PointToPlaneSolver solver{SolverOptions{}};
  const DenseResult r = solver.solve(cloud_of(prev), cloud_of(cur), features.terms(), seed);
  std::printf("noisy urban: %.3f mm, %.4f deg, %d iterations, %zu associations, rmse %.2f mm, condition %.3f\n",
              1e3 * translation_error_m(r.T_prev_cur, truth), rotation_error_deg(r.T_prev_cur, truth), r.iterations,
              r.associations, 1e3 * r.rmse_m, r.condition);
  ASSERT_TRUE(r.dense_ok) << r.failure;
  EXPECT_LT(translation_error_m(r.T_prev_cur, truth), 0.003);
  EXPECT_LT(rotation_error_deg(r.T_prev_cur, truth), 0.03);
}

/// A step along the straight south corridor of the ring (its axis is the world x axis); the
/// walls, floor and ceiling say nothing about the motion along it.
struct CorridorPair {
  std::unique_ptr<lvo::sim::Scene> scene = lvo::sim::build_scene(lvo::sim::SceneKind::Corridor, 1);
  Eigen::Isometry3d T_world_prev = isometry(Eigen::Vector3d(0, 0, 0.3) * kDeg, Eigen::Vector3d(2.0, -10.9, 1.3));
  Eigen::Isometry3d T_prev_cur = isometry(Eigen::Vector3d(0.1, 0.1, 0.8) * kDeg, Eigen::Vector3d(0.13, 0.01, 0.005));
  /// The corridor axis in the previous sensor frame.
  Eigen::Vector3d axis_prev() const { return T_world_prev.rotation().transpose() * Eigen::Vector3d::UnitX(); }
};

TEST(P2PlaneSolver, InACorridorGeometryAloneKeepsTheAxialErrorAndTheFeaturesRecoverIt) {
  const CorridorPair pair;
  const lvo::LidarScan prev = render(*pair.scene, pair.T_world_prev, true, 9);
  const lvo::LidarScan cur = render(*pair.scene, pair.T_world_prev * pair.T_prev_cur, true, 10);
  const RigidMotion truth = motion_of(pair.T_prev_cur);
  const Eigen::Vector3d axis = pair.axis_prev();
  constexpr double kAxialOffsetM = 0.2;
  RigidMotion hint = truth;  // a constant-velocity prediction that is wrong along the axis only
  hint.t_prev_cur += kAxialOffsetM * axis;
  const FeatureSet features = features_of(cur, truth, 200, 0.02, 11);

  SolverOptions geometry_only;
  geometry_only.feature_weight = 0.0;
  PointToPlaneSolver geometry{geometry_only};
  const DenseResult g = geometry.solve(cloud_of(prev), cloud_of(cur), features.terms(), hint);
  const Eigen::Vector3d e_g = g.T_prev_cur.t_prev_cur - truth.t_prev_cur;
  std::printf("corridor geometry-only: axial %.1f mm, across %.2f mm, %.4f deg, condition %.2e, %zu degenerate\n",
              1e3 * e_g.dot(axis), 1e3 * (e_g - e_g.dot(axis) * axis).norm(), rotation_error_deg(g.T_prev_cur, truth),
              g.condition, g.degenerate_directions);
  ASSERT_TRUE(g.dense_ok) << g.failure;
  EXPECT_GT(e_g.dot(axis), 0.5 * kAxialOffsetM) << "plain walls cannot observe the axial motion";
  EXPECT_LT((e_g - e_g.dot(axis) * axis).norm(), 0.003) << "but they pin the other directions";
  // The door frames, associated a decimetre off along the axis, tilt the rotation a little.
  EXPECT_LT(rotation_error_deg(g.T_prev_cur, truth), 0.05);

  // The default (as the plugin runs it): seeded by Umeyama on the features, which also stay in
  // the cost, so the axis keeps the features' precision and the walls refine the rest.
  const lvo::geometry::UmeyamaFit fit = lvo::geometry::fit_umeyama(features.terms().pairs, features.indices, true);
  PointToPlaneSolver combined{SolverOptions{}};
  const DenseResult c = combined.solve(cloud_of(prev), cloud_of(cur), features.terms(), fit.T_prev_cur);
  const Eigen::Vector3d e_c = c.T_prev_cur.t_prev_cur - truth.t_prev_cur;
  std::printf("corridor with features: axial %.1f mm, across %.2f mm, %.4f deg, condition %.2e\n", 1e3 * e_c.dot(axis),
              1e3 * (e_c - e_c.dot(axis) * axis).norm(), rotation_error_deg(c.T_prev_cur, truth), c.condition);
  ASSERT_TRUE(c.dense_ok) << c.failure;
  EXPECT_LT(std::abs(e_c.dot(axis)), 0.005) << "the features hold the axis";
  EXPECT_LT((e_c - e_c.dot(axis) * axis).norm(), 0.003);
  EXPECT_LT(rotation_error_deg(c.T_prev_cur, truth), 0.03);
}

}  // namespace

namespace {

TEST(P2PlaneBeamModel, MapsThePointOfEveryPixelBackToItsPixel) {
  const UrbanPair pair;
  const lvo::LidarScan scan = render(*pair.scene, pair.T_world_prev, true);
  lvo::p2plane::BeamModel model;
  ASSERT_TRUE(model.fit(cloud_of(scan)));
  std::size_t valid = 0, exact = 0, within_one = 0;
  int worst_row = 0, worst_col = 0;
  for (int row = 0; row < scan.height; ++row) {
    for (int col = 0; col < scan.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * scan.width + col;
      if (!scan.valid[i] || scan.range_m[i] < 1.0f) continue;
      ++valid;
      int r = -1, c = -1;
      if (!model.project(Eigen::Vector3d(scan.xyz_m[3 * i], scan.xyz_m[3 * i + 1], scan.xyz_m[3 * i + 2]), r, c)) continue;
      int dc = std::abs(c - col);
      dc = std::min(dc, scan.width - dc);
      const int dr = std::abs(r - row);
      worst_row = std::max(worst_row, dr);
      worst_col = std::max(worst_col, dc);
      exact += (dr == 0 && dc == 0);
      within_one += (dr <= 1 && dc <= 1);
    }
  }
  std::printf("beam model: %zu pixels, %.4f exact, %.5f within one, worst %d rows %d columns\n", valid,
              static_cast<double>(exact) / valid, static_cast<double>(within_one) / valid, worst_row, worst_col);
  EXPECT_GT(static_cast<double>(exact) / valid, 0.95);
  EXPECT_GT(static_cast<double>(within_one) / valid, 0.999);
}

}  // namespace

// ------------------------------------------------------------------------------------------
// The plugin as the host loads it: parameters, seed from the hint, fallback and statuses.

namespace {

const lvo::host::PluginInfo& p2plane_info() {
  static lvo::host::PluginRegistry registry = [] {
    lvo::host::PluginRegistry r;
    r.load_directories(lvo::host::PluginRegistry::search_dirs({}));
    return r;
  }();
  const lvo::host::PluginInfo* info = registry.find(LVO_KIND_POSE_SOLVER, "p2plane");
  if (!info) throw std::runtime_error("plugin p2plane not found: build the solver_p2plane target");
  return *info;
}

/// The plugin with its declared defaults, then `overrides` (as the YAML layer fills them).
std::unique_ptr<lvo::host::SolverInstance> make_p2plane(const std::vector<std::pair<std::string, std::string>>& strings = {},
                                                        const std::vector<std::pair<std::string, double>>& numbers = {},
                                                        const std::vector<std::pair<std::string, bool>>& bools = {}) {
  const lvo::host::PluginInfo& info = p2plane_info();
  lvo::host::ParamValues v;
  for (const auto& q : info.params) {
    if (q.type == LVO_PARAM_BOOL) v.set_bool(q.name, q.default_number != 0);
    else if (q.type == LVO_PARAM_INT) v.set_int(q.name, static_cast<int64_t>(q.default_number));
    else if (q.type == LVO_PARAM_DOUBLE) v.set_double(q.name, q.default_number);
    else v.set_string(q.name, q.default_string);
  }
  for (const auto& [name, value] : strings) v.set_string(name, value);
  for (const auto& [name, value] : numbers) v.set_double(name, value);
  for (const auto& [name, value] : bools) v.set_bool(name, value);
  return std::make_unique<lvo::host::SolverInstance>(info, v);
}

std::vector<lvo_correspondence_3d> abi_pairs(const FeatureSet& f) {
  std::vector<lvo_correspondence_3d> out;
  for (std::size_t i = 0; i < f.p_cur_m.size(); ++i) {
    lvo_correspondence_3d c{};
    for (int k = 0; k < 3; ++k) c.p_prev[k] = f.p_prev_m[i][k], c.p_cur[k] = f.p_cur_m[i][k];
    c.weight = f.weight[i];
    out.push_back(c);
  }
  return out;
}

struct SolveCall {
  std::vector<lvo_correspondence_3d> pairs;
  lvo_scan_view prev{}, cur{};
  lvo_motion_hint hint{};
  lvo_solve_input input{};
  SolveCall(const std::vector<lvo_correspondence_3d>& p, const lvo_scan_view* prev_view, const lvo_scan_view* cur_view,
            const RigidMotion* hint_motion)
      : pairs(p) {
    input.struct_size = sizeof(input);
    input.correspondences = pairs.data();
    input.count = pairs.size();
    if (prev_view) prev = *prev_view, input.scan_prev = &prev;
    if (cur_view) cur = *cur_view, input.scan_cur = &cur;
    if (hint_motion) {
      hint.struct_size = sizeof(hint);
      hint.has_prediction = 1;
      lvo::sdk::to_array(hint_motion->matrix(), hint.T_prev_cur);
      input.hint = &hint;
    }
  }
};

RigidMotion pose_of(const lvo_pose_out& out) { return RigidMotion::from_matrix(lvo::sdk::to_matrix(out.T_prev_cur)); }

TEST(P2PlanePlugin, SeedsFromTheHintWhenAskedAndFromTheFeaturesByDefault) {
  const CorridorPair pair;
  const lvo::LidarScan prev = render(*pair.scene, pair.T_world_prev, true, 9);
  const lvo::LidarScan cur = render(*pair.scene, pair.T_world_prev * pair.T_prev_cur, true, 10);
  const lvo_scan_view prev_view = lvo::make_scan_view(prev), cur_view = lvo::make_scan_view(cur);
  const RigidMotion truth = motion_of(pair.T_prev_cur);
  RigidMotion hint = truth;
  hint.t_prev_cur += 0.2 * pair.axis_prev();
  const auto pairs = abi_pairs(features_of(cur, truth, 200, 0.02, 11));

  SolveCall call(pairs, &prev_view, &cur_view, &hint);
  lvo_pose_out geometry{}, features{};
  make_p2plane({{"seed", "hint"}}, {{"feature_weight", 0.0}})->solve(call.input, geometry);
  make_p2plane()->solve(call.input, features);
  const double axial_geometry_m = (pose_of(geometry).t_prev_cur - truth.t_prev_cur).dot(pair.axis_prev());
  const double axial_features_m = (pose_of(features).t_prev_cur - truth.t_prev_cur).dot(pair.axis_prev());
  EXPECT_GT(axial_geometry_m, 0.1);
  EXPECT_LT(std::abs(axial_features_m), 0.005);
  EXPECT_GT(geometry.num_used, pairs.size()) << "the dense part ran";
  EXPECT_LT(geometry.rmse_m, 0.05);
  EXPECT_GE(geometry.condition, 0.0);
  EXPECT_LE(geometry.condition, 1.0);

  // No hint (first step, or an ABI 1.0 host): seed: hint starts from the features instead.
  SolveCall no_hint(pairs, &prev_view, &cur_view, nullptr);
  no_hint.input.struct_size = offsetof(lvo_solve_input, hint);
  lvo_pose_out out{};
  make_p2plane({{"seed", "hint"}}, {{"feature_weight", 0.0}})->solve(no_hint.input, out);
  EXPECT_LT(std::abs((pose_of(out).t_prev_cur - truth.t_prev_cur).dot(pair.axis_prev())), 0.005);
}

// RANSAC can settle on outliers (half the matches on a corridor corner): the feature seed is
// then degrees off, and the dense alignment from it is refused when it ends beyond
// max_correction_deg (here 2 deg, and feature_weight 0 so that nothing holds the dense part at
// the wrong seed). The runner's prediction is a second, independent seed to try before
// returning the feature solution.
TEST(P2PlanePlugin, RetriesFromTheHintWhenTheDenseAlignmentFromTheFeatureSeedIsRefused) {
  const UrbanPair pair;
  const lvo::LidarScan prev = render(*pair.scene, pair.T_world_prev, true, 7);
  const lvo::LidarScan cur = render(*pair.scene, pair.T_world_prev * pair.T_prev_cur, true, 8);
  const lvo_scan_view prev_view = lvo::make_scan_view(prev), cur_view = lvo::make_scan_view(cur);
  const RigidMotion truth = motion_of(pair.T_prev_cur);
  const RigidMotion wrong = motion_of(isometry(Eigen::Vector3d(0.0, 0.0, 3.0) * kDeg, Eigen::Vector3d(0.1, 0.0, 0.0)) *
                                      pair.T_prev_cur);  // features that agree on a wrong motion
  const auto pairs = abi_pairs(features_of(cur, wrong, 200, 0.02, 12));
  const RigidMotion hint = perturbed(truth);  // a constant-velocity prediction: half a degree off
  SolveCall call(pairs, &prev_view, &cur_view, &hint);
  const std::vector<std::pair<std::string, double>> strict = {{"feature_weight", 0.0}, {"max_correction_deg", 2.0}};

  lvo_pose_out retried{}, features_only{};
  make_p2plane({}, strict)->solve(call.input, retried);
  make_p2plane({}, strict, {{"retry_from_hint", false}})->solve(call.input, features_only);
  std::printf("feature seed 3 deg off: with the retry %.4f deg / %.2f mm from the truth (rmse %.1f mm); without %.2f deg "
              "(rmse %.1f mm)\n",
              rotation_error_deg(pose_of(retried), truth), 1e3 * translation_error_m(pose_of(retried), truth),
              1e3 * retried.rmse_m, rotation_error_deg(pose_of(features_only), truth), 1e3 * features_only.rmse_m);
  EXPECT_LT(rotation_error_deg(pose_of(retried), truth), 0.05);
  EXPECT_LT(translation_error_m(pose_of(retried), truth), 0.005);
  EXPECT_GT(retried.num_used, pairs.size()) << "the dense result (dense residuals + feature pairs)";
  EXPECT_GT(rotation_error_deg(pose_of(features_only), truth), 2.5) << "without it: the feature solution";
  EXPECT_LE(features_only.num_used, pairs.size());
}

TEST(P2PlanePlugin, DegenerateScansFallBackToTheFeatureSolutionAndNoSeedIsInsufficientData) {
  const lvo::LidarScan room = render(*lvo::sim::build_scene(lvo::sim::SceneKind::Corridor, 1),
                                     isometry(Eigen::Vector3d::Zero(), Eigen::Vector3d(2.0, -10.9, 1.3)), false);
  const RigidMotion truth = motion_of(isometry(Eigen::Vector3d(0.1, 0.2, 0.5) * kDeg, Eigen::Vector3d(0.1, 0.02, 0.0)));
  const auto pairs = abi_pairs(features_of(room, truth, 100, 0.0, 12));
  const std::vector<lvo_correspondence_3d> none;

  lvo::LidarScan invalid = room;
  std::fill(invalid.valid.begin(), invalid.valid.end(), 0);
  lvo::LidarScan empty;
  const lvo_scan_view room_view = lvo::make_scan_view(room), invalid_view = lvo::make_scan_view(invalid),
                      empty_view = lvo::make_scan_view(empty);
  struct Case {
    const char* what;
    const lvo_scan_view* prev;
    const lvo_scan_view* cur;
  };
  const Case cases[] = {{"null scans", nullptr, nullptr},
                        {"null previous scan", nullptr, &room_view},
                        {"empty scans", &empty_view, &empty_view},
                        {"all pixels invalid", &invalid_view, &invalid_view},
                        {"current scan invalid", &room_view, &invalid_view}};
  const auto solver = make_p2plane();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    SolveCall call(pairs, c.prev, c.cur, &truth);
    lvo_pose_out out{};
    ASSERT_NO_THROW(solver->solve(call.input, out));
    EXPECT_LT(translation_error_m(pose_of(out), truth), 1e-6) << "exact features: the feature solution";
    EXPECT_EQ(out.num_used, pairs.size()) << "a fallback uses the feature pairs only";
    EXPECT_TRUE(std::isfinite(out.rmse_m) && std::isfinite(out.condition));
    SolveCall no_features(none, c.prev, c.cur, nullptr);
    EXPECT_THROW(solver->solve(no_features.input, out), lvo::StepFailure) << "no seed at all";
  }
  // The dense part works, but no features and no hint: still no seed.
  SolveCall no_seed(none, &room_view, &room_view, nullptr);
  lvo_pose_out out{};
  EXPECT_THROW(solver->solve(no_seed.input, out), lvo::StepFailure);
  // With a hint and seed: hint, the dense part needs no features at all.
  const auto from_hint = make_p2plane({{"seed", "hint"}}, {{"feature_weight", 0.0}});
  SolveCall hint_only(none, &room_view, &room_view, &truth);
  ASSERT_NO_THROW(from_hint->solve(hint_only.input, out));
  EXPECT_GT(out.num_used, 1000u);
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Motion deskew: the host undistorts both scans; the solver must find each point's MEASURED pixel.

namespace {

void as_array(const lvo::SweepVelocity& velocity, double v[6]) {
  for (int k = 0; k < 3; ++k) v[k] = velocity.angular_rad_per_s[k], v[3 + k] = velocity.linear_m_per_s[k];
}

/// Two consecutive scans of a sensor walking at 1.3 m/s and turning at 30 deg/s through the
/// urban scene, fired column by column (motion distortion), deskewed by the host's deskew with
/// the exact sweep velocity.
struct SweepPair {
  std::unique_ptr<lvo::sim::Scene> scene = lvo::sim::build_scene(lvo::sim::SceneKind::Urban, 1);
  Eigen::Isometry3d T_world_0;
  lvo::SweepVelocity velocity;
  lvo::LidarScan prev, cur, prev_raw, cur_raw;  ///< *_raw: as measured (distorted)
  RigidMotion truth;

  SweepPair() {
    const Eigen::Isometry3d walk = lvo::sim::make_trajectory(lvo::sim::TrajectoryKind::Walk, *scene, 10.0, 1).T_world_sensor(2.0);
    const double yaw = std::atan2(walk.linear()(1, 0), walk.linear()(0, 0));
    T_world_0 = isometry(Eigen::Vector3d(0, 0, yaw), walk.translation());  // yaw only: the body rate is exactly (0, 0, rate)
    const Eigen::Vector3d v_world = T_world_0.rotation() * Eigen::Vector3d(1.3, 0.1, 0.0);
    const double yaw_rate = 30.0 * kDeg;
    const lvo::sim::Trajectory traj = lvo::sim::constant_velocity_trajectory(T_world_0, v_world, yaw_rate);
    static const auto sensor = std::make_shared<const lvo::SensorInfo>(lvo::sim::nominal_os1_128());
    lvo::sim::SensorModelOptions o;
    o.ambient_rays = 1;
    const lvo::sim::SensorModel model(sensor, *scene, traj, o, 21);
    const lvo::ouster::XyzLut lut = lvo::ouster::make_xyz_lut(*sensor);
    velocity.linear_m_per_s = Eigen::Vector3d(1.3, 0.1, 0.0);
    velocity.angular_rad_per_s = Eigen::Vector3d(0, 0, yaw_rate);
    prev_raw = lvo::ouster::make_lidar_scan(model.simulate_frame(0), sensor, lut, 0);
    lvo::deskew_scan(prev_raw, velocity, prev);
    cur_raw = lvo::ouster::make_lidar_scan(model.simulate_frame(1), sensor, lut, 1);
    lvo::deskew_scan(cur_raw, velocity, cur);
    const double dt_s = 1.0 / sensor->frame_rate_hz;
    truth = motion_of(traj.T_world_sensor(0.0).inverse() * traj.T_world_sensor(dt_s));
  }

  lvo::p2plane::SweepUndo undo_of(const lvo::LidarScan& scan) const {
    double v[6];
    as_array(velocity, v);
    lvo::p2plane::SweepUndo undo;
    undo.set(v, nullptr, scan.column_timestamp_ns.data(), scan.sensor->pixel_shift_by_row.data(), scan.height, scan.width);
    return undo;
  }
};

/// Fraction of valid pixels (range >= 1 m) whose deskewed point the model maps back to the pixel.
double own_pixel_fraction(const lvo::LidarScan& scan, const lvo::p2plane::SweepUndo* undo) {
  lvo::p2plane::BeamModel model;
  if (!model.fit(cloud_of(scan), 8, undo)) return 0.0;
  std::size_t valid = 0, exact = 0;
  for (int row = 0; row < scan.height; ++row) {
    for (int col = 0; col < scan.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * scan.width + col;
      if (!scan.valid[i] || scan.range_m[i] < 1.0f) continue;
      ++valid;
      Eigen::Vector3f p(scan.xyz_m[3 * i], scan.xyz_m[3 * i + 1], scan.xyz_m[3 * i + 2]);
      if (undo) p = undo->fired(p, row, col);
      int r = -1, c = -1;
      exact += model.project(p.cast<double>(), r, c) && r == row && c == col;
    }
  }
  return static_cast<double>(exact) / static_cast<double>(valid);
}

TEST(P2PlaneSweep, UndoingTheHostsDeskewMapsEveryPointBackToTheDeskewedPixel) {
  const SweepPair pair;
  const lvo::p2plane::SweepUndo undo = pair.undo_of(pair.prev);
  ASSERT_TRUE(undo.active());
  const double with_undo = own_pixel_fraction(pair.prev, &undo), without = own_pixel_fraction(pair.prev, nullptr);
  std::printf("deskewed scan: %.4f of the points on their own pixel with the deskew undone, %.4f without\n", with_undo,
              without);
  EXPECT_GT(with_undo, 0.99);
  EXPECT_LT(without, 0.9) << "deskewing moves points off their pixel's ray by several columns";
}

// ABI 1.2: the host's deskew may bend the sweep (a velocity changing within it); the undo must
// take the same change to find the pixels.
TEST(P2PlaneSweep, TheUndoTakesTheVelocityChangeWithinTheSweep) {
  const SweepPair pair;
  lvo::SweepVelocity bent = pair.velocity;
  bent.angular_change_rad_per_s2 = Eigen::Vector3d(1.0, 10.0, -3.0);  // 0.7 deg of pitch mid-sweep
  bent.linear_change_m_per_s2 = Eigen::Vector3d(0.5, 0.0, 2.0);
  lvo::LidarScan deskewed;
  lvo::deskew_scan(pair.cur_raw, bent, deskewed);
  double v[6], c[6];
  as_array(bent, v);
  for (int k = 0; k < 3; ++k) c[k] = bent.angular_change_rad_per_s2[k], c[3 + k] = bent.linear_change_m_per_s2[k];
  const auto* shift = deskewed.sensor->pixel_shift_by_row.data();
  lvo::p2plane::SweepUndo with_change, without_change;
  with_change.set(v, c, deskewed.column_timestamp_ns.data(), shift, deskewed.height, deskewed.width);
  without_change.set(v, nullptr, deskewed.column_timestamp_ns.data(), shift, deskewed.height, deskewed.width);
  const double exact = own_pixel_fraction(deskewed, &with_change), mean_only = own_pixel_fraction(deskewed, &without_change);
  std::printf("bent deskew: %.4f of the points on their own pixel with the change undone, %.4f without\n", exact, mean_only);
  EXPECT_GT(exact, 0.99);
  EXPECT_LT(mean_only, 0.9);
}

TEST(P2PlaneSweep, RecoversTheMotionBetweenDeskewedScans) {
  const SweepPair pair;
  const lvo::p2plane::SweepUndo undo = pair.undo_of(pair.prev);
  const RigidMotion seed = perturbed(pair.truth);
  const FeatureSet features = features_of(pair.cur, pair.truth, 300, 0.03, 22);
  PointToPlaneSolver solver{SolverOptions{}};
  const DenseResult r = solver.solve(cloud_of(pair.prev), cloud_of(pair.cur), features.terms(), seed, &undo);
  std::printf("deskewed urban walk: %.3f mm, %.4f deg, %zu associations, rmse %.2f mm\n",
              1e3 * translation_error_m(r.T_prev_cur, pair.truth), rotation_error_deg(r.T_prev_cur, pair.truth),
              r.associations, 1e3 * r.rmse_m);
  ASSERT_TRUE(r.dense_ok) << r.failure;
  EXPECT_LT(translation_error_m(r.T_prev_cur, pair.truth), 0.003);
  EXPECT_LT(rotation_error_deg(r.T_prev_cur, pair.truth), 0.03);
}

}  // namespace

namespace {

/// The solution as a 12-vector relative to `base`: the left increment of the pose (T = Exp(xi) base)
/// and the sweep velocity correction.
Eigen::Matrix<double, 12, 1> state_of(const DenseResult& r, const RigidMotion& base) {
  Eigen::Matrix<double, 12, 1> x;
  const Eigen::Matrix3d dR = r.T_prev_cur.R_prev_cur * base.R_prev_cur.transpose();
  const Eigen::AngleAxisd aa(dR);
  x.head<3>() = aa.angle() * aa.axis();
  x.segment<3>(3) = r.T_prev_cur.t_prev_cur - dR * base.t_prev_cur;
  x.segment<3>(6) = r.angular_correction_rad_per_s;
  x.segment<3>(9) = r.linear_correction_m_per_s;
  return x;
}

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Solves the sweep pair with both scans deskewed with the true velocity bent by `change_prev` /
/// `change_cur` (angular rad/s^2, linear m/s^2) and the current one's velocity off by
/// `shift_cur` (rad/s, m/s: the guess its correction is relative to), continuous time.
DenseResult solve_bent(const SweepPair& pair, const Vector6d& change_prev, const Vector6d& change_cur,
                       const Vector6d& shift_cur) {
  const auto bent = [&](const Vector6d& c) {
    lvo::SweepVelocity v = pair.velocity;
    v.angular_change_rad_per_s2 = c.head<3>();
    v.linear_change_m_per_s2 = c.tail<3>();
    return v;
  };
  const lvo::SweepVelocity v_prev = bent(change_prev);
  lvo::SweepVelocity v_cur = bent(change_cur);
  v_cur.angular_rad_per_s += shift_cur.head<3>();
  v_cur.linear_m_per_s += shift_cur.tail<3>();
  lvo::LidarScan prev, cur;
  lvo::deskew_scan(pair.prev_raw, v_prev, prev);
  lvo::deskew_scan(pair.cur_raw, v_cur, cur);
  double applied_prev[6], applied_cur[6];
  as_array(v_prev, applied_prev);
  as_array(v_cur, applied_cur);
  const auto* shift = pair.cur_raw.sensor->pixel_shift_by_row.data();
  lvo::p2plane::SweepUndo undo;
  undo.set(applied_prev, change_prev.data(), prev.column_timestamp_ns.data(), shift, prev.height, prev.width);
  lvo::p2plane::CurrentSweep sweep;
  sweep.set(applied_cur, change_cur.data(), cur.column_timestamp_ns.data(), shift, cur.height, cur.width);
  PointToPlaneSolver solver{SolverOptions{}};
  return solver.solve(cloud_of(prev), cloud_of(cur), lvo::p2plane::FeatureTerms{}, pair.truth, &undo, &sweep);
}

// ABI 1.3 deskew_response: fixed-lag smoothing moves a step by it instead of solving it again once
// the neighbouring sweeps tell how the motion went through the step's two sweeps. It must predict
// what the second solve gives: bend each scan's deskew (0.06 deg of pitch mid-sweep), or shift
// the current scan's deskew velocity (the prior's centre), solve again, compare the moves.
TEST(P2PlaneSweep, TheDeskewResponsePredictsHowTheSolutionMovesWithAnotherDeskew) {
  const SweepPair pair;
  const Vector6d zero = Vector6d::Zero();
  const DenseResult base = solve_bent(pair, zero, zero, zero);
  ASSERT_TRUE(base.dense_ok) << base.failure;
  ASSERT_TRUE(base.has_deskew_response);
  Vector6d change, shift;
  change << 0.3, 1.0, -0.5, 0.1, 0.0, 0.3;
  shift << 0.02, 0.05, -0.03, 0.1, 0.05, 0.1;
  const char* names[] = {"bent previous deskew", "bent current deskew", "current deskew velocity shifted"};
  for (int column_block = 0; column_block < 3; ++column_block) {
    const DenseResult moved = column_block == 0   ? solve_bent(pair, change, zero, zero)
                              : column_block == 1 ? solve_bent(pair, zero, change, zero)
                                                  : solve_bent(pair, zero, zero, shift);
    ASSERT_TRUE(moved.dense_ok) << moved.failure;
    Eigen::Matrix<double, 12, 1> actual = state_of(moved, base.T_prev_cur);
    actual.tail<6>() -= state_of(base, base.T_prev_cur).tail<6>();
    // The correction is relative to the deskew velocity, and the points are redone from it: a
    // shift d moves the sweep's motion (deskew + correction) only as far as the prior pulls it.
    if (column_block == 2) actual.tail<6>() += shift;
    const Eigen::Matrix<double, 12, 1> predicted =
        base.deskew_response.middleCols<6>(6 * column_block) * (column_block == 2 ? shift : change);
    // Rotation as metres at 10 m (a typical lever arm), velocities as metres over half a sweep.
    const auto metres = [](Eigen::Matrix<double, 12, 1> x) {
      x.head<3>() *= 10.0;
      x.segment<3>(6) *= 10.0 * 0.05;
      x.tail<3>() *= 0.05;
      return x;
    };
    const double moved_m = metres(actual).norm(), miss_m = metres(actual - predicted).norm();
    std::printf("%s: the solution moved %.2f mm (rotation at 10 m, velocities over half a sweep), the response "
                "predicts it to %.2f mm; pitch %.4f deg predicted %.4f, pitch rate %.3f deg/s predicted %.3f\n",
                names[column_block], 1e3 * moved_m, 1e3 * miss_m, actual[1] / kDeg, predicted[1] / kDeg,
                actual[7] / kDeg, predicted[7] / kDeg);
    EXPECT_GT(moved_m, 0.002) << names[column_block] << ": it must move the solution for the test to mean anything";
    // First order over a solve that re-associates: measured 25 %, 15 % and 36 % of the move off
    // (no response: 100 %, the wrong sign: 200 %).
    EXPECT_LT(miss_m, 0.4 * moved_m) << names[column_block];
  }
}

/// The host deskews the current scan with a guess (the last sweep's velocity); a hand-held sensor
/// pitches within the sweep, so the guess misses ~20 deg/s (`missed_*`). Features as the lift
/// gives them: the guess-deskewed current point, its firing time, and the true point in the
/// previous frame.
struct BentSweep {
  SweepPair pair;
  const Eigen::Vector3d missed_angular{0.05, 0.35, -0.1}, missed_linear{0.0, 0.0, 0.05};
  lvo::LidarScan cur_guess;
  lvo::p2plane::CurrentSweep sweep;
  FeatureSet features;
  std::vector<double> times_s;
  lvo::p2plane::SweepUndo undo;

  BentSweep() {
    lvo::SweepVelocity guess = pair.velocity;
    guess.angular_rad_per_s -= missed_angular;
    guess.linear_m_per_s -= missed_linear;
    lvo::deskew_scan(pair.cur_raw, guess, cur_guess);
    double applied[6];
    as_array(guess, applied);
    sweep.set(applied, nullptr, cur_guess.column_timestamp_ns.data(), cur_guess.sensor->pixel_shift_by_row.data(),
              cur_guess.height, cur_guess.width);
    std::mt19937_64 rng(31);
    std::uniform_int_distribution<std::size_t> pixel(0, cur_guess.valid.size() - 1);
    std::normal_distribution<double> noise(0.0, 0.02);
    FeatureSet& f = features;
    while (f.p_cur_m.size() < 300) {
      const std::size_t i = pixel(rng);
      if (!cur_guess.valid[i] || cur_guess.range_m[i] < 1.0f) continue;
      const int row = static_cast<int>(i / cur_guess.width), col = static_cast<int>(i % cur_guess.width);
      f.p_cur_m.emplace_back(cur_guess.xyz_m[3 * i], cur_guess.xyz_m[3 * i + 1], cur_guess.xyz_m[3 * i + 2]);
      const Eigen::Vector3d p_true(pair.cur.xyz_m[3 * i], pair.cur.xyz_m[3 * i + 1], pair.cur.xyz_m[3 * i + 2]);
      f.p_prev_m.push_back(pair.truth.apply(p_true) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
      f.weight.push_back(1.0);
      f.indices.push_back(static_cast<uint32_t>(f.indices.size()));
      times_s.push_back(sweep.tau_s(sweep.column(row, col)));
    }
    undo = pair.undo_of(pair.prev);
  }

  lvo::p2plane::FeatureTerms terms() const {
    lvo::p2plane::FeatureTerms t = features.terms();
    t.time_cur_s = times_s;
    return t;
  }
};

// Continuous time estimates the miss with the pose; a rigid fit of the bent scan cannot.
TEST(P2PlaneSweep, EstimatesWhatTheHostsSweepVelocityGuessMissed) {
  BentSweep bent;
  ASSERT_TRUE(bent.sweep.active());
  const SweepPair& pair = bent.pair;
  const lvo::LidarScan& cur_guess = bent.cur_guess;
  const lvo::p2plane::FeatureTerms terms = bent.terms();
  const lvo::p2plane::SweepUndo& undo = bent.undo;
  lvo::p2plane::CurrentSweep& sweep = bent.sweep;
  const Eigen::Vector3d& missed_angular = bent.missed_angular;
  const RigidMotion seed = perturbed(pair.truth);

  PointToPlaneSolver rigid{SolverOptions{}};
  const DenseResult r0 = rigid.solve(cloud_of(pair.prev), cloud_of(cur_guess), terms, seed, &undo, nullptr);
  PointToPlaneSolver continuous{SolverOptions{}};
  const DenseResult r = continuous.solve(cloud_of(pair.prev), cloud_of(cur_guess), terms, seed, &undo, &sweep);
  std::printf("bent current scan: rigid %.2f mm %.4f deg; continuous time %.2f mm %.4f deg, missed (%.3f %.3f %.3f) rad/s "
              "estimated (%.3f %.3f %.3f), linear (%.3f %.3f %.3f) m/s\n",
              1e3 * translation_error_m(r0.T_prev_cur, pair.truth), rotation_error_deg(r0.T_prev_cur, pair.truth),
              1e3 * translation_error_m(r.T_prev_cur, pair.truth), rotation_error_deg(r.T_prev_cur, pair.truth),
              missed_angular.x(), missed_angular.y(), missed_angular.z(), r.angular_correction_rad_per_s.x(),
              r.angular_correction_rad_per_s.y(), r.angular_correction_rad_per_s.z(), r.linear_correction_m_per_s.x(),
              r.linear_correction_m_per_s.y(), r.linear_correction_m_per_s.z());
  ASSERT_TRUE(r.dense_ok) << r.failure;
  ASSERT_TRUE(r.has_sweep_velocity);
  // A 20 deg/s miss: within the budget for translation, close to it for rotation.
  EXPECT_LT(translation_error_m(r.T_prev_cur, pair.truth), 0.004);
  EXPECT_LT(rotation_error_deg(r.T_prev_cur, pair.truth), 0.05);
  EXPECT_LT((r.angular_correction_rad_per_s - missed_angular).norm(), 0.05);
  EXPECT_GT(rotation_error_deg(r0.T_prev_cur, pair.truth), 2.0 * rotation_error_deg(r.T_prev_cur, pair.truth))
      << "the rigid fit of the bent scan is worse";
}

// Problem 9 of docs/ACCURACY.md: with continuous time the weakest direction of the system is the
// pose's rotation traded against the sweep's angular velocity (pivoting the sweep about its
// middle), a few 1e-3 of the strongest. It is observed, so it must be solved, not frozen as
// degenerate: degenerate_eigenvalue_ratio has to sit far below it (at 1e-3 it was dropped on
// some steps, keeping the seed's error there: loop ATE 0.150 -> 0.040 m once solved).
TEST(P2PlaneSweep, TheRotationAgainstTheSweepRateIsSolvedNotFrozenAsDegenerate) {
  BentSweep bent;
  const SolverOptions defaults;
  PointToPlaneSolver solver{defaults};
  const DenseResult r =
      solver.solve(cloud_of(bent.pair.prev), cloud_of(bent.cur_guess), bent.terms(), perturbed(bent.pair.truth), &bent.undo,
                   &bent.sweep);
  std::printf("bent current scan, continuous time: weakest / largest eigenvalue %.2e, %zu degenerate (threshold %.0e)\n",
              r.weakest_eigenvalue_ratio, r.degenerate_directions, defaults.degenerate_eigenvalue_ratio);
  ASSERT_TRUE(r.dense_ok) << r.failure;
  EXPECT_EQ(r.degenerate_directions, 0u);
  EXPECT_GT(r.weakest_eigenvalue_ratio, 50.0 * defaults.degenerate_eigenvalue_ratio)
      << "the threshold must leave a wide margin below the continuous-time system's weakest direction";
  // The same scene without continuous time: a well-conditioned rigid system.
  PointToPlaneSolver rigid{defaults};
  const DenseResult r0 = rigid.solve(cloud_of(bent.pair.prev), cloud_of(bent.pair.cur), bent.features.terms(),
                                     perturbed(bent.pair.truth), &bent.undo, nullptr);
  std::printf("the same pair, rigid: weakest / largest eigenvalue %.2e\n", r0.weakest_eigenvalue_ratio);
  ASSERT_TRUE(r0.dense_ok) << r0.failure;
  EXPECT_GT(r0.weakest_eigenvalue_ratio, 10.0 * r.weakest_eigenvalue_ratio) << "the weak direction is the sweep's";
}

}  // namespace

namespace {

/// `scan` with independent Gaussian range noise of sigma_m on every return, along its ray: the
/// same statistics at every pixel (unlike the simulator's incidence- and signal-dependent noise).
lvo::LidarScan with_range_noise(const lvo::LidarScan& scan, double sigma_m, uint64_t seed, double sign = 1.0) {
  lvo::LidarScan noisy = scan;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, sigma_m);
  for (std::size_t i = 0; i < noisy.range_m.size(); ++i) {
    if (!noisy.valid[i]) continue;
    const float range = noisy.range_m[i], noisy_range = range + static_cast<float>(sign * gauss(rng));
    if (!(noisy_range > 0.5f)) continue;
    for (int k = 0; k < 3; ++k) noisy.xyz_m[3 * i + k] *= noisy_range / range;
    noisy.range_m[i] = noisy_range;
  }
  return noisy;
}

// The Jacobian's lever arm must not carry the range noise of the residual it multiplies: with
// the lever at the current point s = s0 + e d (d the ray), the residual's gradient holds
// e^2 (d x n)(n . d), which cancels around a rigid sweep but, weighted by the firing time, adds up
// to an angular velocity, and the pose pivots against it (ACCURACY.md problems 8 and 13). A STATIC
// sensor, iid range noise of the same size on both scans; each pair is solved again with the
// noise negated (antithetic draws: the response linear in the noise cancels, a bias does not).
TEST(P2PlaneSweep, RangeNoiseOnBothScansDoesNotTurnIntoASweepRate) {
  std::unique_ptr<lvo::sim::Scene> scene = lvo::sim::build_scene(lvo::sim::SceneKind::Urban, 1);
  const lvo::sim::Trajectory walk = lvo::sim::make_trajectory(lvo::sim::TrajectoryKind::Walk, *scene, 30.0, 1);
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  SolverOptions options;
  options.feature_weight = 0.0;  // the dense term alone
  options.normals.min_baseline_m = 0.1;  // as in default.yaml
  constexpr double kSigmaM = 0.08;
  constexpr int kPlaces = 36, kDraws = 3;
  auto rate_of = [&](const lvo::LidarScan& prev, const lvo::LidarScan& cur) {
    lvo::p2plane::SweepUndo undo;
    undo.set(zero, nullptr, prev.column_timestamp_ns.data(), prev.sensor->pixel_shift_by_row.data(), prev.height, prev.width);
    lvo::p2plane::CurrentSweep sweep;
    sweep.set(zero, nullptr, cur.column_timestamp_ns.data(), cur.sensor->pixel_shift_by_row.data(), cur.height, cur.width);
    PointToPlaneSolver solver{options};
    const DenseResult r = solver.solve(cloud_of(prev), cloud_of(cur), lvo::p2plane::FeatureTerms{}, RigidMotion{}, &undo, &sweep);
    EXPECT_TRUE(r.dense_ok) << r.failure;
    return r.angular_correction_rad_per_s;
  };
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  int n = 0;
  for (int place = 0; place < kPlaces; ++place) {
    const lvo::LidarScan clean = render(*scene, walk.T_world_sensor(1.0 + 0.75 * place), false);
    for (int draw = 0; draw < kDraws; ++draw) {
      const uint64_t seed_a = 1000 * place + 2 * draw, seed_b = seed_a + 1;
      const Eigen::Vector3d rate_bias =
          0.5 * (rate_of(with_range_noise(clean, kSigmaM, seed_a), with_range_noise(clean, kSigmaM, seed_b)) +
                 rate_of(with_range_noise(clean, kSigmaM, seed_a, -1.0), with_range_noise(clean, kSigmaM, seed_b, -1.0)));
      sum += rate_bias;
      sum_sq += rate_bias.cwiseAbs2();
      ++n;
    }
  }
  const Eigen::Vector3d mean = sum / n, se = ((sum_sq / n - mean.cwiseAbs2()) / n).cwiseSqrt();
  std::printf("static sensor, %.0f mm iid range noise on both scans, %d pairs (each also with the noise negated): "
              "sweep rate bias (%.5f %.5f %.5f) rad/s, standard error (%.5f %.5f %.5f)\n",
              1e3 * kSigmaM, n, mean.x(), mean.y(), mean.z(), se.x(), se.y(), se.z());
  // Measured: roll -0.0017 rad/s (3 standard errors) with the lever at s, -0.0003 at the midpoint.
  EXPECT_LT(std::abs(mean.x()), 0.0009) << "the range noise biases the roll rate";
}

}  // namespace
