// The dense point-to-plane solver (issue 8) on one simulated urban step (nominal OS-1-128,
// 1024x128, range noise on): a full solve from a seed a few cm / half a degree off, and its
// per-scan pieces (beam model fit, association pass). Needs no recording: the simulator renders
// the two scans once.
#include <benchmark/benchmark.h>

#include <memory>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "lvo/ouster/scan_builder.hpp"
#include "lvo/ouster/xyz_lut.hpp"
#include "lvo/p2plane/point_to_plane_solver.hpp"
#include "lvo/sim/scene_builders.hpp"
#include "lvo/sim/sensor_metadata.hpp"
#include "lvo/sim/sensor_model.hpp"
#include "lvo/sim/trajectory.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct UrbanStep {
  lvo::LidarScan prev, cur;
  lvo::geometry::RigidMotion truth, seed;
  std::vector<Eigen::Vector3d> p_prev_m, p_cur_m;
  std::vector<double> weight;
  std::vector<uint32_t> indices;
};

lvo::LidarScan render(const lvo::sim::Scene& scene, const Eigen::Isometry3d& T_world_sensor, uint64_t seed) {
  const auto sensor = std::make_shared<const lvo::SensorInfo>(lvo::sim::nominal_os1_128());
  const lvo::sim::Trajectory still = lvo::sim::static_trajectory(T_world_sensor);
  lvo::sim::SensorModelOptions o;
  o.ambient_rays = 1;
  const lvo::sim::SensorModel model(sensor, scene, still, o, seed);
  return lvo::ouster::make_lidar_scan(model.simulate_frame(0), sensor, lvo::ouster::make_xyz_lut(*sensor), 0);
}

const UrbanStep& urban_step() {
  static const UrbanStep step = [] {
    UrbanStep s;
    const auto scene = lvo::sim::build_scene(lvo::sim::SceneKind::Urban, 1);
    const Eigen::Isometry3d T_world_prev = lvo::sim::make_trajectory(lvo::sim::TrajectoryKind::Walk, *scene, 10.0, 1).T_world_sensor(2.0);
    Eigen::Isometry3d T_prev_cur = Eigen::Isometry3d::Identity();
    T_prev_cur.linear() = Eigen::AngleAxisd(1.0 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_prev_cur.translation() = Eigen::Vector3d(0.12, 0.04, 0.01);
    s.prev = render(*scene, T_world_prev, 7);
    s.cur = render(*scene, T_world_prev * T_prev_cur, 8);
    s.truth.R_prev_cur = T_prev_cur.rotation();
    s.truth.t_prev_cur = T_prev_cur.translation();
    s.seed = s.truth;
    s.seed.R_prev_cur = Eigen::AngleAxisd(0.5 * kDeg, Eigen::Vector3d(1, -1, 1).normalized()).toRotationMatrix() * s.seed.R_prev_cur;
    s.seed.t_prev_cur += Eigen::Vector3d(0.03, -0.02, 0.015);
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<std::size_t> pixel(0, s.cur.valid.size() - 1);
    std::normal_distribution<double> noise(0.0, 0.03);
    while (s.p_cur_m.size() < 400) {
      const std::size_t i = pixel(rng);
      if (!s.cur.valid[i] || s.cur.range_m[i] < 1.0f) continue;
      const Eigen::Vector3d p(s.cur.xyz_m[3 * i], s.cur.xyz_m[3 * i + 1], s.cur.xyz_m[3 * i + 2]);
      s.p_cur_m.push_back(p);
      s.p_prev_m.push_back(s.truth.apply(p) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
      s.weight.push_back(1.0);
      s.indices.push_back(static_cast<uint32_t>(s.indices.size()));
    }
    return s;
  }();
  return step;
}

lvo::p2plane::OrganizedCloud cloud_of(const lvo::LidarScan& s) {
  return {s.height, s.width, s.xyz_m.data(), s.range_m.data(), s.valid.data()};
}

void BM_P2PlaneSolve(benchmark::State& state) {
  const UrbanStep& s = urban_step();
  lvo::p2plane::SolverOptions options;
  options.samples.col_stride = static_cast<int>(state.range(0));
  options.window_rows = static_cast<int>(state.range(1));
  options.window_cols = static_cast<int>(state.range(2));
  lvo::p2plane::PointToPlaneSolver solver(options);
  const lvo::p2plane::FeatureTerms features{{s.p_prev_m, s.p_cur_m, s.weight}, s.indices};
  lvo::p2plane::DenseResult r;
  for (auto _ : state) {
    r = solver.solve(cloud_of(s.prev), cloud_of(s.cur), features, s.seed);
    benchmark::DoNotOptimize(r.T_prev_cur.t_prev_cur.data());
  }
  state.counters["iterations"] = r.iterations;
  state.counters["associations"] = static_cast<double>(r.associations);
  state.counters["err_mm"] = 1e3 * (r.T_prev_cur.t_prev_cur - s.truth.t_prev_cur).norm();
}
// Args: col_stride, window_rows, window_cols.
BENCHMARK(BM_P2PlaneSolve)->Args({4, 0, 1})->Args({8, 0, 1})->Args({4, 1, 2})->Unit(benchmark::kMillisecond);

// The same with continuous time (zero applied sweep velocity: the solver still estimates it).
void BM_P2PlaneSolveContinuousTime(benchmark::State& state) {
  const UrbanStep& s = urban_step();
  lvo::p2plane::PointToPlaneSolver solver{lvo::p2plane::SolverOptions{}};
  const double applied[6] = {0, 0, 0, 0, 0, 0};
  lvo::p2plane::CurrentSweep sweep;
  sweep.set(applied, nullptr, s.cur.column_timestamp_ns.data(), s.cur.sensor->pixel_shift_by_row.data(), s.cur.height, s.cur.width);
  std::vector<double> times_s(s.p_cur_m.size(), 0.05);
  lvo::p2plane::FeatureTerms features{{s.p_prev_m, s.p_cur_m, s.weight}, s.indices, times_s};
  lvo::p2plane::DenseResult r;
  for (auto _ : state) {
    r = solver.solve(cloud_of(s.prev), cloud_of(s.cur), features, s.seed, nullptr, &sweep);
    benchmark::DoNotOptimize(r.T_prev_cur.t_prev_cur.data());
  }
  state.counters["iterations"] = r.iterations;
  state.counters["err_mm"] = 1e3 * (r.T_prev_cur.t_prev_cur - s.truth.t_prev_cur).norm();
}
BENCHMARK(BM_P2PlaneSolveContinuousTime)->Unit(benchmark::kMillisecond);

void BM_P2PlaneBeamModelFit(benchmark::State& state) {
  const UrbanStep& s = urban_step();
  lvo::p2plane::BeamModel model;
  for (auto _ : state) benchmark::DoNotOptimize(model.fit(cloud_of(s.prev)));
}
BENCHMARK(BM_P2PlaneBeamModelFit)->Unit(benchmark::kMicrosecond);

}  // namespace
