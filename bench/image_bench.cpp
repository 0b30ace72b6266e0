// Image-side kernels on the real OS-2-128 scan: intensity projection, and each frontend's
// per-scan work in a sequence (new frame each call; alternating the scan and its yawed copy).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include <opencv2/core.hpp>

#include "bench_data.hpp"
#include "descriptor_frontend.hpp"
#include "feature_detectors.hpp"
#include "klt_tracker.hpp"
#include "orb_detection.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "photon_projector.hpp"

namespace {

using namespace lvo;
using namespace lvo::image;

struct Frames {
  FrameImage a, b;  // the scan and its yawed copy, intensity-projected
};

FrameImage project(const LidarScan& scan, uint64_t id) {
  PhotonProjector projector(PhotonChannel::kSignal, PhotonProjectorConfig{});
  const ProjectedImage& p = projector.project(make_scan_view(scan));
  return FrameImage{id, p.image.clone(), p.mask.clone()};
}

// The orb frontend as the plugin builds it: OrbDetector detects, cv::ORB describes.
DescriptorFrontend make_orb_frontend_default() {
  const OrbConfig orb;
  const DescriptorFrontendConfig config;
  const int detections = config.max_features * config.detect_oversample;
  auto detector = std::make_shared<OrbDetector>(orb, detections);
  return DescriptorFrontend(make_orb(orb, detections), orb_band_px(orb), config,
                            [detector](const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints) {
                              detector->detect(image, mask, keypoints);
                            });
}

const Frames& frames(const microbench::SampleData& d) {
  static const Frames f{project(d.scan, 1), project(d.scan_yawed, 2)};
  return f;
}

void BM_ProjectIntensity(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  PhotonProjector projector(PhotonChannel::kSignal, PhotonProjectorConfig{});
  const lvo_scan_view view = make_scan_view(d->scan);
  for (auto _ : state) benchmark::DoNotOptimize(projector.project(view).image.data);
}
BENCHMARK(BM_ProjectIntensity)->Unit(benchmark::kMillisecond);

// One call per scan of a sequence: frame ids increase, so only cur is new work.
template <class Frontend>
void run_sequence(benchmark::State& state, Frontend& frontend, const Frames& f) {
  uint64_t id = 10;
  FrameImage prev = f.a, cur = f.b;
  prev.id = id++;
  size_t matches = 0, calls = 0;
  for (auto _ : state) {
    cur.id = id++;
    matches += frontend.match(prev, cur).size();
    ++calls;
    std::swap(prev, cur);
  }
  state.counters["matches"] = calls ? static_cast<double>(matches) / static_cast<double>(calls) : 0.0;
}

void BM_OrbFrontendPerScan(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  DescriptorFrontend frontend = make_orb_frontend_default();
  run_sequence(state, frontend, frames(*d));
}
BENCHMARK(BM_OrbFrontendPerScan)->Unit(benchmark::kMillisecond);

void BM_BriskFrontendPerScan(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  const BriskConfig brisk;
  DescriptorFrontend frontend(make_brisk(brisk), brisk_band_px(brisk), DescriptorFrontendConfig{});
  run_sequence(state, frontend, frames(*d));
}
BENCHMARK(BM_BriskFrontendPerScan)->Unit(benchmark::kMillisecond);

void BM_KltFrontendPerScan(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  KltTracker tracker{KltConfig{}};
  run_sequence(state, tracker, frames(*d));
}
BENCHMARK(BM_KltFrontendPerScan)->Unit(benchmark::kMillisecond);

void BM_OrbDetectDescribe(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  DescriptorFrontend frontend = make_orb_frontend_default();
  for (auto _ : state) benchmark::DoNotOptimize(frontend.detect_and_describe(frames(*d).a).keypoints.size());
}
BENCHMARK(BM_OrbDetectDescribe)->Unit(benchmark::kMillisecond);

void BM_HammingMatch(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  const OrbConfig orb;
  const DescriptorFrontendConfig config;
  DescriptorFrontend frontend(make_orb(orb, config.max_features * config.detect_oversample), orb_band_px(orb), config);
  const FeatureSet a = frontend.detect_and_describe(frames(*d).a), b = frontend.detect_and_describe(frames(*d).b);
  for (auto _ : state) benchmark::DoNotOptimize(match_features(a, b, config.matching, frames(*d).a.image.cols).size());
}
BENCHMARK(BM_HammingMatch)->Unit(benchmark::kMillisecond);

// Windowed matching with the exact yaw as the prediction (what a sequence step does).
void BM_WindowedMatch(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  const OrbConfig orb;
  const DescriptorFrontendConfig config;
  DescriptorFrontend frontend(make_orb(orb, config.max_features * config.detect_oversample), orb_band_px(orb), config);
  const FeatureSet a = frontend.detect_and_describe(frames(*d).a), b = frontend.detect_and_describe(frames(*d).b);
  lvo_motion_hint hint{};
  hint.struct_size = sizeof(hint);
  hint.has_prediction = 1;
  const double yaw = 2.0 * M_PI * microbench::kYawPx / d->scan.width;
  const double T[16] = {std::cos(yaw), -std::sin(yaw), 0, 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  std::copy(T, T + 16, hint.T_prev_cur);
  const lvo_scan_view view = make_scan_view(d->scan);
  lvo_frame_view prev{};
  prev.struct_size = sizeof(prev);
  prev.image.width = d->scan.width;
  prev.image.height = d->scan.height;
  prev.scan = &view;
  const MotionPrediction prediction(prev, &hint);
  MatchingConfig matching = config.matching;
  matching.search_radius_px = 32;
  size_t n = 0;
  for (auto _ : state) n = match_features(a, b, matching, d->scan.width, prediction).size();
  state.counters["matches"] = static_cast<double>(n);
}
BENCHMARK(BM_WindowedMatch)->Unit(benchmark::kMicrosecond);

}  // namespace
