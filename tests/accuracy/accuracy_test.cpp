// Accuracy regression (issue 8): every shipped config, run through the CLI on a short simulated
// urban walk, keeps its per-step error (docs/METRICS.md section 5) within a bound of the value
// measured when the bound was set; in the simulated corridor ring, geometry alone and the feature
// pipelines keep their measured along-corridor error; in the simulated hallway (flat in geometry,
// textured for the images) geometry alone slides along the axis and the image-feature pipelines
// do not. Simulated data only (cached in
// LVO_ACCURACY_DATA_DIR); timing is never asserted. A new config needs a row in kMeasured: the
// failure message prints it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "e2e/cli_runner.hpp"
#include "lvo/eval/evaluation.hpp"
#include "lvo/eval/trajectory.hpp"
#include "lvo/graph/pipeline_config.hpp"
#include "lvo/host/plugin_registry.hpp"
#include "lvo/pose_time.hpp"
#include "lvo/runner/odometry.hpp"
#include "lvo/scan_source.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/trajectory.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using lvo::test::run_lvo;

namespace {

constexpr int kWalkScans = 40;      // urban walk: 4 s from standing, 4.4 m
constexpr int kCorridorScans = 60;  // corridor walk: straight down the south corridor, 7.2 m
constexpr int kHallwayScans = 40;   // hallway walk: 4 s from standing straight down the hallway, 4.4 m

// Bound = kFactor x measured + floor (the floors absorb the run-to-run jitter of a near-zero error).
constexpr double kFactor = 1.5, kFloorT_m = 0.003, kFloorR_deg = 0.03;

// Per-step RMSE on the urban walk (`lvo sim --scene urban --trajectory walk --scans 40 --seed 1`).
// Measured 2026-12-14 03:40 UTC with the trajectory at the scans' pose times (lvo/pose_time.hpp;
// the earlier rows, at the scan times, are in the git history) with `LVO_ACCURACY_PRINT=1
// build/bin/lvo_accuracy_tests --gtest_filter='Configs/Shipped.*'` (prints these rows), Release build.
struct Measured {
  const char* config;
  double t_rmse_m, r_rmse_deg;
};
constexpr Measured kMeasured[] = {
    {"brisk_ambient", 0.0238, 0.358},
    {"brisk_intensity", 0.0188, 0.499},
    {"brisk_range", 0.0415, 0.597},
    {"combined", 0.0048, 0.046},
    {"default", 0.0021, 0.028},
    {"geometry_only", 0.0036, 0.043},
    {"klt_ambient", 0.0226, 0.397},
    {"klt_ambient_p2plane", 0.0026, 0.040},
    {"klt_intensity", 0.0230, 0.387},
    {"klt_range", 0.0483, 0.319},
    {"orb_ambient", 0.0230, 0.345},
    {"orb_intensity", 0.0229, 0.434},
    {"orb_range", 0.0389, 1.425},
};

/// Part of the cache's folder names: bump it when `lvo sim`'s output changes, so a build folder
/// with older recordings simulates them again (2: the walker's height follows a continuous ground;
/// 3: the ground truth at each scan's pose time).
constexpr const char* kSimulatorRevision = "r3";

/// The sequence `lvo sim --scene S --trajectory T --scans N --seed 1`, simulated once into the
/// cache (a private folder renamed into place, so concurrent tests never see half a recording).
fs::path sequence(const std::string& scene, const std::string& trajectory, int scans) {
  const fs::path root(LVO_ACCURACY_DATA_DIR);
  const fs::path dir = root / (scene + "-" + trajectory + "-" + std::to_string(scans) + "-s1-" + kSimulatorRevision);
  if (fs::exists(dir / "scan.pcap") && fs::exists(dir / "gt.tum")) return dir;
  fs::create_directories(root);
  const fs::path tmp = root / (dir.filename().string() + ".tmp" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  const auto r = run_lvo({"sim", "--scene", scene, "--trajectory", trajectory, "--scans", std::to_string(scans),
                          "--seed", "1", "-o", tmp.string(), "--log-level", "warn"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::error_code ec;
  if (r.exit_code == 0) fs::rename(tmp, dir, ec);  // fails if another test got there first: theirs is as good
  fs::remove_all(tmp, ec);
  return dir;
}

struct RunResult {
  bool ok = false;
  lvo::eval::Evaluation e;
  double along_m = 0;  ///< sum of the steps' x error (body x = walking direction)
  double path_m = 0;   ///< ground-truth path length
};

RunResult run_config(const fs::path& config, const fs::path& seq) {
  RunResult res;
  lvo::test::TempDir out("lvo_accuracy");
  const auto r = run_lvo({"run", "-c", config.string(), "-i", (seq / "scan.pcap").string(), "-o", out.path().string(),
                          "--no-progress", "--log-level", "warn"});
  EXPECT_EQ(r.exit_code, 0) << config << "\n" << r.err;
  if (r.exit_code != 0) return res;
  const auto gt = lvo::eval::read_trajectory((seq / "gt.tum").string());
  const auto est = lvo::eval::read_trajectory((out.path() / "trajectory.tum").string());
  EXPECT_EQ(est.size(), gt.size()) << config << ": every scan has a pose";
  res.e = lvo::eval::evaluate(gt, est, lvo::eval::EvalOptions{});
  for (const auto& c : res.e.step.components) res.along_m += c[0];
  for (std::size_t i = 1; i < gt.T_world_body.size(); ++i)
    res.path_m += (gt.T_world_body[i].topRightCorner<3, 1>() - gt.T_world_body[i - 1].topRightCorner<3, 1>()).norm();
  res.ok = true;
  return res;
}

std::vector<fs::path> shipped_configs() {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(lvo::test::source_dir() / "configs"))
    if (entry.path().extension() == ".yaml") out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

class Shipped : public ::testing::TestWithParam<fs::path> {};

TEST_P(Shipped, PerStepErrorWithinBoundOfMeasured) {
  const fs::path config = GetParam();
  const std::string name = config.stem().string();
  const RunResult r = run_config(config, sequence("urban", "walk", kWalkScans));
  ASSERT_TRUE(r.ok);
  const double t = r.e.step.t_rmse_m, rot = r.e.step.r_rmse_deg;
  char row[160];
  std::snprintf(row, sizeof(row), "    {\"%s\", %.4f, %.3f},", name.c_str(), t, rot);
  if (std::getenv("LVO_ACCURACY_PRINT")) std::printf("%s\n", row);
  const Measured* m = nullptr;
  for (const Measured& k : kMeasured)
    if (name == k.config) m = &k;
  ASSERT_NE(m, nullptr) << "configs/" << name << ".yaml has no measured row in kMeasured "
                        << "(tests/accuracy/accuracy_test.cpp); this run gives:\n" << row;
  const double bound_t = kFactor * m->t_rmse_m + kFloorT_m, bound_r = kFactor * m->r_rmse_deg + kFloorR_deg;
  EXPECT_LE(t, bound_t) << name << ": per-step translation RMSE " << t << " m, measured " << m->t_rmse_m;
  EXPECT_LE(rot, bound_r) << name << ": per-step rotation RMSE " << rot << " deg, measured " << m->r_rmse_deg;
  std::printf("%s: step RMSE %.4f m (bound %.4f), %.3f deg (bound %.3f)\n", name.c_str(), t, bound_t, rot, bound_r);
}

std::string test_name(const ::testing::TestParamInfo<fs::path>& info) {
  std::string s = info.param.stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Configs, Shipped, ::testing::ValuesIn(shipped_configs()), test_name);

// The corridor ring (`lvo sim --scene corridor --trajectory walk --scans 60 --seed 1`): straight
// down a 2.2 m wide corridor from standing. Along-corridor error = sum of the steps' x error [m]
// (body x = walking direction; negative = the estimate moved less). In this corridor geometry
// alone does not slide (door recesses, window piers, radiators, lamps and the end walls in view
// pin the axis; docs/ACCURACY.md), so every config listed is held to its measured along-corridor
// error. The sliding is asserted on the hallway below.
// Measured 2026-12-14 03:40 UTC (trajectory at the pose times; earlier rows in the git history),
// --gtest_filter='Configs/Corridor.*'.
constexpr double kFloorAlong_m = 0.02;
constexpr Measured kCorridorMeasured[] = {
    {"geometry_only", -0.0887, 0},
    {"klt_ambient_p2plane", -0.0000, 0},
    {"combined", -0.3387, 0},
    {"default", -0.0019, 0},
};

class Corridor : public ::testing::TestWithParam<fs::path> {};

TEST_P(Corridor, AlongCorridorErrorWithinBoundOfMeasured) {
  const fs::path config = GetParam();
  const std::string name = config.stem().string();
  const RunResult r = run_config(config, sequence("corridor", "walk", kCorridorScans));
  ASSERT_TRUE(r.ok);
  char row[160];
  std::snprintf(row, sizeof(row), "    {\"%s\", %.4f, 0},", name.c_str(), r.along_m);
  if (std::getenv("LVO_ACCURACY_PRINT")) std::printf("%s\n", row);
  const Measured* m = nullptr;
  for (const Measured& k : kCorridorMeasured)
    if (name == k.config) m = &k;
  ASSERT_NE(m, nullptr) << name << " has no row in kCorridorMeasured; this run gives:\n" << row;
  const double bound = kFactor * std::abs(m->t_rmse_m) + kFloorAlong_m;
  EXPECT_LE(std::abs(r.along_m), bound) << name << ": along-corridor error " << r.along_m << " m, measured "
                                        << m->t_rmse_m;
  std::printf("%s: along-corridor error %+.4f m (bound +-%.4f)\n", name.c_str(), r.along_m, bound);
}

std::vector<fs::path> corridor_configs() {  // geometry alone against the image-feature pipelines
  std::vector<fs::path> out;
  for (const char* c : {"geometry_only", "klt_ambient_p2plane", "combined", "default"})
    if (const fs::path p = lvo::test::source_dir() / "configs" / (std::string(c) + ".yaml"); fs::exists(p))
      out.push_back(p);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Configs, Corridor, ::testing::ValuesIn(corridor_configs()), test_name);

// The hallway (`lvo sim --scene hallway --trajectory walk --scans 40 --seed 1`): 4 s from
// standing down a straight 2.4 m wide corridor whose cross-section is the same everywhere (flat
// walls, floor and ceiling; doors, posters, paint and lamps only in the texture; end walls beyond
// the maximum range). Geometry cannot observe the motion along it: geometry_only (p2plane,
// feature_weight 0, seeded by constant velocity) must lose more than kSlideFraction of the path
// along the axis, while the image-feature pipelines keep their measured along-axis error (bound
// as for the ring: 1.5 x |measured| + 0.02 m). Measured 2026-12-14 03:40 UTC (trajectory at the pose
// times; earlier rows in the git history) with LVO_ACCURACY_PRINT=1 --gtest_filter='Configs/Hallway.*',
// Release build; GT path 4.43 m.
// geometry_only's row is for the record: it is held to the fraction (measured -92.4 %: it keeps
// the near-zero speed of the first steps from standing), not to the row.
constexpr double kSlideFraction = 0.5;
constexpr Measured kHallwayMeasured[] = {
    {"geometry_only", -4.0935, 0},  // -92.4 % of 4.43 m
    {"klt_ambient_p2plane", -0.0453, 0},  // -1.0 % of 4.43 m
    {"combined", -0.0532, 0},  // -1.2 % of 4.43 m
    {"default", -0.0759, 0},  // -1.7 % of 4.43 m
};

class Hallway : public ::testing::TestWithParam<fs::path> {};

TEST_P(Hallway, GeometryAloneSlidesAlongTheAxisImageFeaturesDoNot) {
  const fs::path config = GetParam();
  const std::string name = config.stem().string();
  const RunResult r = run_config(config, sequence("hallway", "walk", kHallwayScans));
  ASSERT_TRUE(r.ok);
  ASSERT_GT(r.path_m, 1.0);
  const double fraction = r.along_m / r.path_m;
  char row[160];
  std::snprintf(row, sizeof(row), "    {\"%s\", %.4f, 0},  // %+.1f %% of %.2f m", name.c_str(), r.along_m, 100 * fraction,
                r.path_m);
  if (std::getenv("LVO_ACCURACY_PRINT")) std::printf("%s\n", row);
  if (name == "geometry_only") {
    EXPECT_LT(fraction, -kSlideFraction) << "geometry alone should slide along the hallway: along-axis error "
                                         << r.along_m << " m of " << r.path_m << " m";
    std::printf("%s: along-axis error %+.4f m = %+.1f %% of the path (must be below %+.0f %%)\n", name.c_str(),
                r.along_m, 100 * fraction, -100 * kSlideFraction);
    return;
  }
  const Measured* m = nullptr;
  for (const Measured& k : kHallwayMeasured)
    if (name == k.config) m = &k;
  ASSERT_NE(m, nullptr) << name << " has no row in kHallwayMeasured; this run gives:\n" << row;
  const double bound = kFactor * std::abs(m->t_rmse_m) + kFloorAlong_m;
  EXPECT_LE(std::abs(r.along_m), bound) << name << ": along-axis error " << r.along_m << " m, measured " << m->t_rmse_m;
  std::printf("%s: along-axis error %+.4f m = %+.1f %% of the path (bound +-%.4f m)\n", name.c_str(), r.along_m,
              100 * fraction, bound);
}

INSTANTIATE_TEST_SUITE_P(Configs, Hallway, ::testing::ValuesIn(corridor_configs()), test_name);


// The first scan has no estimate of its own sweep velocity: before the host deskewed it with the
// first step's motion and solved that step again, the first step of the default pipeline was off
// by 0.51 deg on the 100-scan walk (the hand-held sensor pitches within the sweep) while the
// others were below 0.15 deg (0.507 deg on the 40-scan walk). After the fix: 0.076 deg (0.071 with
// normal_min_baseline_m 0.1).
TEST(FirstStep, DefaultFirstStepIsAsGoodAsTheOthers) {
  const RunResult r = run_config(lvo::test::source_dir() / "configs" / "default.yaml", sequence("urban", "walk", kWalkScans));
  ASSERT_TRUE(r.ok);
  ASSERT_FALSE(r.e.step.components.empty());
  const auto& c = r.e.step.components.front();
  const double first_deg = std::sqrt(c[3] * c[3] + c[4] * c[4] + c[5] * c[5]);
  std::printf("default: first step rotation error %.3f deg (step RMSE %.3f deg)\n", first_deg, r.e.step.r_rmse_deg);
  EXPECT_LT(first_deg, 0.2) << "the first step should be solved against a deskewed first scan";
}


/// configs/default.yaml with `text` replaced by `replacement`, written into `dir` as `name`;
/// empty (and a failure) if default.yaml does not contain `text`.
fs::path default_replacing(const lvo::test::TempDir& dir, const std::string& text, const std::string& replacement,
                           const std::string& name) {
  std::string yaml = lvo::test::read_text((lvo::test::source_dir() / "configs" / "default.yaml").string());
  const auto at = yaml.find(text);
  EXPECT_NE(at, std::string::npos) << "configs/default.yaml should contain '" << text << "'";
  if (at == std::string::npos) return {};
  yaml.replace(at, text.size(), replacement);
  const fs::path config = dir.path() / name;
  std::ofstream(config) << yaml;
  return config;
}

const std::string kAnchoringOn = "keyframe_anchoring: true";
const std::string kSmoothingOn = "fixed_lag_smoothing: true\n  smoothing_solve_again: false";

/// configs/default.yaml with its `keyframe_anchoring: true` replaced by `replacement`.
fs::path default_without_anchoring(const lvo::test::TempDir& dir, const std::string& replacement, const std::string& name) {
  return default_replacing(dir, kAnchoringOn, replacement, name);
}

/// configs/default.yaml without its fixed-lag smoothing (each pose final once its scan is
/// solved), plus the runner lines `extra`.
fs::path causal_default(const lvo::test::TempDir& dir, const std::string& extra, const std::string& name) {
  return default_replacing(dir, kSmoothingOn, "fixed_lag_smoothing: false" + (extra.empty() ? "" : "\n  " + extra), name);
}

// runner.deskew_two_pass (both scans deskewed again with the solved step and the velocity change
// within each sweep, the step solved again) cuts the per-step rotation error of the default graph
// without smoothing. Measured on the 40-scan walk (2026-12-14 03:40 UTC, trajectory at the pose
// times): 0.040 -> 0.029 deg, 2.6 -> 2.7 mm (at the scan times, before: 0.080 -> 0.062 deg);
// asserted: at least 15 % lower rotation error. (Over the 1240-scan loop it also lowers the
// per-step error, 0.138 -> 0.111 deg, but the corridor loop drifts more: docs/ACCURACY.md.)
TEST(TwoPassDeskew, LowersTheCausalPerStepRotationError) {
  const fs::path seq = sequence("urban", "walk", kWalkScans);
  lvo::test::TempDir dir("lvo_two_pass");
  const fs::path causal = causal_default(dir, "", "causal.yaml");
  const fs::path two_pass = causal_default(dir, "deskew_two_pass: true", "two_pass.yaml");
  ASSERT_FALSE(causal.empty() || two_pass.empty());
  const RunResult plain = run_config(causal, seq), variant = run_config(two_pass, seq);
  ASSERT_TRUE(plain.ok && variant.ok);
  std::printf("without smoothing: step RMSE %.4f m / %.3f deg; with deskew_two_pass %.4f m / %.3f deg\n",
              plain.e.step.t_rmse_m, plain.e.step.r_rmse_deg, variant.e.step.t_rmse_m, variant.e.step.r_rmse_deg);
  EXPECT_LT(variant.e.step.r_rmse_deg, 0.85 * plain.e.step.r_rmse_deg);
  EXPECT_LT(variant.e.step.t_rmse_m, 1.2 * plain.e.step.t_rmse_m);
}

// runner.fixed_lag_smoothing (on in default.yaml): once the next scan is solved, each step is
// corrected for how the motion went through its two sweeps, by the solver's deskew response
// (smoothing_solve_again: false, as default.yaml) or by solving it again (true); the trajectory
// still has one pose per scan (run_config checks) although each is written a scan late. Measured
// on the 40-scan walk (2026-12-14 06:00 UTC): without smoothing 0.040 deg / 2.6 mm, with the
// response 0.028 / 2.1, solved again 0.022 / 2.2; asserted: at least 20 % (response) and 30 %
// (second solve) lower rotation error, translation not more than 10 % higher.
TEST(FixedLagSmoothing, LowersThePerStepRotationErrorByResponseOrSecondSolve) {
  const fs::path seq = sequence("urban", "walk", kWalkScans);
  lvo::test::TempDir dir("lvo_smoothing");
  const fs::path causal = causal_default(dir, "", "causal.yaml");
  const fs::path solved_again =
      default_replacing(dir, kSmoothingOn, "fixed_lag_smoothing: true\n  smoothing_solve_again: true", "again.yaml");
  ASSERT_FALSE(causal.empty() || solved_again.empty());
  const RunResult plain = run_config(causal, seq);
  const RunResult response = run_config(lvo::test::source_dir() / "configs" / "default.yaml", seq);
  const RunResult again = run_config(solved_again, seq);
  ASSERT_TRUE(plain.ok && response.ok && again.ok);
  std::printf("40-scan walk: step RMSE %.4f m / %.3f deg without smoothing, %.4f m / %.3f deg smoothed by the "
              "response, %.4f m / %.3f deg solved again\n",
              plain.e.step.t_rmse_m, plain.e.step.r_rmse_deg, response.e.step.t_rmse_m, response.e.step.r_rmse_deg,
              again.e.step.t_rmse_m, again.e.step.r_rmse_deg);
  EXPECT_LT(response.e.step.r_rmse_deg, 0.8 * plain.e.step.r_rmse_deg);
  EXPECT_LT(response.e.step.t_rmse_m, 1.1 * plain.e.step.t_rmse_m);
  EXPECT_LT(again.e.step.r_rmse_deg, 0.7 * plain.e.step.r_rmse_deg);
  EXPECT_LT(again.e.step.t_rmse_m, 1.1 * plain.e.step.t_rmse_m);
}

// runner.smoothing_solve_again: false needs a solver that reports its deskew response; umeyama
// does not, so its steps are solved again exactly as with true (the trajectories are identical),
// and they are smoothed (not the causal trajectory).
TEST(FixedLagSmoothing, ASolverWithoutADeskewResponseIsSolvedAgain) {
  const fs::path seq = sequence("urban", "walk", kWalkScans);
  lvo::test::TempDir dir("lvo_smoothing_umeyama");
  const std::string base = lvo::test::read_text((lvo::test::source_dir() / "configs" / "klt_ambient.yaml").string());
  ASSERT_NE(base.find("plugin: umeyama"), std::string::npos);
  ASSERT_NE(base.find("\nrunner:\n"), std::string::npos);
  const auto variant = [&](const std::string& name, const std::string& runner_lines) {
    std::string yaml = base;
    yaml.insert(yaml.find("\nrunner:\n") + 9, runner_lines);
    const fs::path path = dir.path() / name;
    std::ofstream(path) << yaml;
    return path;
  };
  const auto trajectory = [&](const fs::path& config) {
    const fs::path out = dir.path() / (config.stem().string() + "_out");
    const auto r = run_lvo({"run", "-c", config.string(), "-i", (seq / "scan.pcap").string(), "-o", out.string(),
                            "--no-progress", "--log-level", "warn"});
    EXPECT_EQ(r.exit_code, 0) << config << "\n" << r.err;
    return lvo::test::read_text((out / "trajectory.tum").string());
  };
  const std::string causal = trajectory(variant("causal.yaml", "  deskew: true\n"));
  const std::string response = trajectory(
      variant("response.yaml", "  deskew: true\n  fixed_lag_smoothing: true\n  smoothing_solve_again: false\n"));
  const std::string again = trajectory(
      variant("again.yaml", "  deskew: true\n  fixed_lag_smoothing: true\n  smoothing_solve_again: true\n"));
  ASSERT_FALSE(causal.empty());
  EXPECT_EQ(response, again) << "without a deskew response the step is solved again";
  EXPECT_NE(response, causal) << "the steps are smoothed";
}

}  // namespace

namespace {

// runner.keyframe_anchoring (on in default.yaml: the scan-to-scan steps pulled towards
// registrations against a keyframe every 4 scans) must cut the rotational drift of the scan-to-scan
// chain without costing per-step accuracy. On a 150-scan walk (18.9 m: drift over 10..20 m
// segments). Measured (2026-12-14 06:00 UTC, default.yaml with its fixed-lag smoothing): drift
// 0.0137 -> 0.0090 deg/m, 0.213 -> 0.143 %, per step 2.36 -> 2.34 mm (before the smoothing: 0.0141
// -> 0.0109 deg/m; at the scan times: 0.0281 -> 0.0156 deg/m); asserted: at least 15 % less rotational drift, drift in % not higher by more than
// 10 %, per-step translation at most 10 % higher.
constexpr int kAnchoringWalkScans = 150;
TEST(KeyframeAnchoring, LowersTheRotationalDriftOfTheScanToScanChain) {
  const fs::path seq = sequence("urban", "walk", kAnchoringWalkScans);
  lvo::test::TempDir dir("lvo_anchoring");
  const fs::path chain_only = default_without_anchoring(dir, "keyframe_anchoring: false", "default_without_anchoring.yaml");
  ASSERT_FALSE(chain_only.empty());
  const RunResult anchored = run_config(lvo::test::source_dir() / "configs" / "default.yaml", seq);
  const RunResult chained = run_config(chain_only, seq);
  ASSERT_TRUE(anchored.ok && chained.ok);
  std::printf("150-scan walk: drift %.3f %% / %.4f deg/m, %.2f mm per step with anchoring; %.3f %% / %.4f deg/m, "
              "%.2f mm without\n",
              anchored.e.drift.t_pct, anchored.e.drift.r_deg_per_m, 1e3 * anchored.e.step.t_rmse_m, chained.e.drift.t_pct,
              chained.e.drift.r_deg_per_m, 1e3 * chained.e.step.t_rmse_m);
  EXPECT_LT(anchored.e.drift.r_deg_per_m, 0.85 * chained.e.drift.r_deg_per_m);
  EXPECT_LT(anchored.e.drift.t_pct, 1.1 * chained.e.drift.t_pct);
  EXPECT_LT(anchored.e.step.t_rmse_m, 1.1 * chained.e.step.t_rmse_m);
}

}  // namespace

namespace {

// The trajectory holds each scan's pose at its pose time (lvo/pose_time.hpp), 0.211 of the way
// into its sweep, not at its scan time (column 0): scan to scan the continuous-time fit is a
// line through how the two sweeps' poses differ, and the hand-held sensor's pitch and yaw change
// within a sweep, which the line misses most at the sweep's start. On the 40-scan walk, default.yaml's
// steps as solved (before its fixed-lag smoothing revises them) between pose times against the
// ground truth at the pose times, and its steps between scan times (what the stages work with)
// against it at the scan times. Measured (2026-12-14 03:35 UTC): 0.040 deg / 2.6 mm between pose times against 0.081 deg /
// 4.8 mm between scan times; asserted: at most 0.6 of the rotation error, translation not higher.
TEST(PoseTime, TheStepsBetweenPoseTimesMissTheMotionWithinTheSweepLessThanBetweenScanTimes) {
  const fs::path seq = sequence("urban", "walk", kWalkScans);
  lvo::host::PluginRegistry registry;
  const lvo::PipelineConfig config =
      lvo::load_pipeline_config((lvo::test::source_dir() / "configs" / "default.yaml").string(), registry);
  lvo::Odometry odometry(config);
  const auto source = lvo::open_scan_source((seq / "scan.pcap").string(), lvo::SourceOptions{});
  // The simulated walk itself (as `lvo sim` made it): its pose at any time.
  const auto scene = lvo::sim::build_scene(lvo::sim::SceneKind::Urban, 1);
  const lvo::sim::Trajectory walk =
      lvo::sim::make_trajectory(lvo::sim::TrajectoryKind::Walk, *scene, kWalkScans / 10.0, 1);
  std::optional<int64_t> t_first_ns;
  const auto T_world_sensor = [&](int64_t t_ns) -> Eigen::Matrix4d {
    return walk.T_world_sensor(static_cast<double>(t_ns - *t_first_ns) * 1e-9).matrix();
  };
  const auto error = [](const Eigen::Matrix4d& T_gt, const Eigen::Matrix4d& T_est) {
    const Eigen::Matrix4d E = T_gt.inverse() * T_est;
    const double c = std::clamp((E.topLeftCorner<3, 3>().trace() - 1.0) / 2.0, -1.0, 1.0);
    return std::make_pair(std::acos(c) * 180.0 / M_PI, E.topRightCorner<3, 1>().norm());
  };
  double sum_r_scan = 0, sum_r_pose = 0, sum_t_scan = 0, sum_t_pose = 0;
  int steps = 0;
  int64_t scan_time_prev_ns = 0, pose_time_prev_ns = 0;
  while (std::optional<lvo::LidarScan> scan = source->next()) {
    if (!t_first_ns) t_first_ns = scan->timestamp_ns();
    const int64_t scan_time_ns = scan->timestamp_ns(), pose_time = lvo::pose_time_ns(*scan);
    const lvo::ScanRecord rec = odometry.process(std::make_shared<const lvo::LidarScan>(std::move(*scan)));
    if (rec.status == "ok") {
      const auto [r_scan, t_scan] =
          error(T_world_sensor(scan_time_prev_ns).inverse() * T_world_sensor(scan_time_ns), rec.step.T_prev_cur);
      const auto [r_pose, t_pose] =
          error(T_world_sensor(pose_time_prev_ns).inverse() * T_world_sensor(pose_time), rec.step.T_prev_cur_at_pose_time);
      sum_r_scan += r_scan * r_scan;
      sum_r_pose += r_pose * r_pose;
      sum_t_scan += t_scan * t_scan;
      sum_t_pose += t_pose * t_pose;
      ++steps;
    }
    scan_time_prev_ns = scan_time_ns;
    pose_time_prev_ns = pose_time;
  }
  ASSERT_EQ(steps, kWalkScans - 1) << "every step is solved";
  const double r_scan = std::sqrt(sum_r_scan / steps), r_pose = std::sqrt(sum_r_pose / steps);
  const double t_scan = std::sqrt(sum_t_scan / steps), t_pose = std::sqrt(sum_t_pose / steps);
  std::printf("40-scan walk, default.yaml: step RMSE %.4f deg / %.2f mm between pose times, %.4f deg / %.2f mm between "
              "scan times\n", r_pose, 1e3 * t_pose, r_scan, 1e3 * t_scan);
  EXPECT_LT(r_pose, 0.6 * r_scan);
  EXPECT_LT(t_pose, t_scan);
}

}  // namespace

namespace {

// runner.pose_time_fraction: 0 puts the poses at the scan times (column 0), e.g. for a ground
// truth stamped there: then the trajectory is the chain of the stages' own scan-time steps.
TEST(PoseTime, FractionZeroGivesTheScanTimeChain) {
  const fs::path seq = sequence("urban", "walk", kWalkScans);
  lvo::test::TempDir dir("lvo_pose_time");
  // (anchoring corrects only the output chain: off)
  const fs::path path = default_without_anchoring(dir, "keyframe_anchoring: false\n  pose_time_fraction: 0", "scan_times.yaml");
  ASSERT_FALSE(path.empty());
  lvo::host::PluginRegistry registry;
  const lvo::PipelineConfig config = lvo::load_pipeline_config(path.string(), registry);
  ASSERT_EQ(config.runner.pose_time_fraction, 0.0);
  lvo::Odometry odometry(config);
  const auto source = lvo::open_scan_source((seq / "scan.pcap").string(), lvo::SourceOptions{});
  int steps = 0;
  while (std::optional<lvo::LidarScan> scan = source->next()) {
    const double scan_time_s = static_cast<double>(scan->timestamp_ns()) * 1e-9;
    const lvo::ScanRecord rec = odometry.process(std::make_shared<const lvo::LidarScan>(std::move(*scan)));
    EXPECT_EQ(rec.timestamp_s, scan_time_s);
    if (rec.status != "ok") continue;
    ++steps;
    EXPECT_LT((rec.step.T_prev_cur_at_pose_time - rec.step.T_prev_cur).norm(), 1e-12) << "scan " << rec.scan_index;
  }
  EXPECT_EQ(steps, kWalkScans - 1);
}

}  // namespace
