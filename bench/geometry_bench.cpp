// Geometry kernels: lifting 1000 matches through the organized scans, RANSAC on them with 30 %
// injected outliers, Umeyama on the inliers. Matches are pixel-exact for the yawed copy.
#include <benchmark/benchmark.h>

#include <random>

#include "bench_data.hpp"
#include "lvo/geometry/abi_points.hpp"
#include "lvo/geometry/ransac.hpp"
#include "lvo/geometry/umeyama.hpp"
#include "lvo/lift.hpp"

namespace {

using namespace lvo;

// 1000 pixel matches spread over the image: prev (u, v) <-> cur (u + kYawPx, v), 30 % of them
// pointing at a random other pixel.
std::vector<lvo_correspondence_2d> make_matches(const LidarScan& s) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.f, static_cast<float>(s.width)), v(0.f, static_cast<float>(s.height));
  std::vector<lvo_correspondence_2d> m;
  for (int i = 0; i < 1000; ++i) {
    const float up = u(rng), vp = v(rng);
    const bool outlier = i % 10 < 3;
    float uc = up + microbench::kYawPx, vc = vp;
    if (outlier) {
      uc = u(rng);
      vc = v(rng);
    }
    if (uc >= s.width) uc -= static_cast<float>(s.width);
    m.push_back({up, vp, uc, vc, 1.f});
  }
  return m;
}

void BM_Lift1000(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  const auto matches = make_matches(d->scan);
  std::vector<lvo_correspondence_3d> out;
  for (auto _ : state) {
    lift_correspondences(d->scan, d->scan_yawed, matches.data(), matches.size(), LiftOptions{}, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["lifted"] = static_cast<double>(out.size());
}
BENCHMARK(BM_Lift1000)->Unit(benchmark::kMicrosecond);

struct Lifted {
  std::vector<lvo_correspondence_3d> c;
  geometry::AbiPointBuffer buffer;
  geometry::PointPairs pairs;
};

Lifted& lifted(const microbench::SampleData& d) {
  static Lifted l = [&] {
    Lifted x;
    const auto matches = make_matches(d.scan);
    lift_correspondences(d.scan, d.scan_yawed, matches.data(), matches.size(), LiftOptions{}, x.c);
    return x;
  }();
  l.pairs = l.buffer.assign(l.c.data(), l.c.size());
  return l;
}

void BM_Ransac(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  Lifted& l = lifted(*d);
  geometry::RigidRansac ransac{geometry::RansacOptions{}};
  geometry::RansacResult result;
  for (auto _ : state) {
    ransac.estimate(l.pairs, std::nullopt, result);
    benchmark::DoNotOptimize(result.inliers.data());
  }
  state.counters["pairs"] = static_cast<double>(l.pairs.size());
  state.counters["inliers"] = static_cast<double>(result.inliers.size());
  state.counters["iterations"] = result.iterations;
}
BENCHMARK(BM_Ransac)->Unit(benchmark::kMicrosecond);

void BM_Umeyama(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  Lifted& l = lifted(*d);
  geometry::RigidRansac ransac{geometry::RansacOptions{}};
  geometry::RansacResult result;
  ransac.estimate(l.pairs, std::nullopt, result);
  for (auto _ : state) benchmark::DoNotOptimize(geometry::fit_umeyama(l.pairs, result.inliers, true).num_used);
  state.counters["inliers"] = static_cast<double>(result.inliers.size());
}
BENCHMARK(BM_Umeyama)->Unit(benchmark::kMicrosecond);

}  // namespace
