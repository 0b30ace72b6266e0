// BRISK on the real OS-2-128 intensity frame, padded and masked as the brisk frontend does
// (issue 7): cv::BRISK's detect against BriskDetector's (same keypoints), AGAST alone, the
// description of the kept features, and the whole frontend per scan on plain cv::BRISK (the
// frontend as the plugin builds it is BM_BriskFrontendPerScan in image_bench.cpp).
#include <benchmark/benchmark.h>

#include <opencv2/features2d.hpp>

#include "bench_data.hpp"
#include "descriptor_frontend.hpp"
#include "feature_detectors.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "photon_projector.hpp"
#include "wrap_padding.hpp"

namespace {

using namespace lvo;
using namespace lvo::image;

const PaddedFrame& padded_frame(const microbench::SampleData& d) {
  static const PaddedFrame padded = [&] {
    PhotonProjector projector(PhotonChannel::kSignal, PhotonProjectorConfig{});
    const ProjectedImage& p = projector.project(make_scan_view(d.scan));
    const int band = brisk_band_px(BriskConfig{});
    return pad_for_wrap(p.image, erode_mask_wrapped(p.mask, DescriptorFrontendConfig{}.mask_erosion_px), band, band);
  }();
  return padded;
}

void BM_CvBriskDetect(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  const BriskConfig c;
  auto brisk = cv::BRISK::create(c.threshold, c.n_octaves, static_cast<float>(c.pattern_scale));
  const PaddedFrame& f = padded_frame(*d);
  std::vector<cv::KeyPoint> kps;
  for (auto _ : state) brisk->detect(f.image, kps, f.pick_mask);
  state.counters["keypoints"] = static_cast<double>(kps.size());
}
BENCHMARK(BM_CvBriskDetect)->Unit(benchmark::kMillisecond);

void BM_CvAgastLayer0(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  auto agast = cv::AgastFeatureDetector::create(BriskConfig{}.threshold, false, cv::AgastFeatureDetector::OAST_9_16);
  const PaddedFrame& f = padded_frame(*d);
  std::vector<cv::KeyPoint> kps;
  for (auto _ : state) agast->detect(f.image, kps);
  state.counters["corners"] = static_cast<double>(kps.size());
}
BENCHMARK(BM_CvAgastLayer0)->Unit(benchmark::kMillisecond);

void BM_BriskDetect(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  auto brisk = make_brisk(BriskConfig{});
  const PaddedFrame& f = padded_frame(*d);
  std::vector<cv::KeyPoint> kps;
  for (auto _ : state) brisk->detect(f.image, kps, f.pick_mask);
  state.counters["keypoints"] = static_cast<double>(kps.size());
}
BENCHMARK(BM_BriskDetect)->Unit(benchmark::kMillisecond);

void BM_BriskCompute1000(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  auto brisk = make_brisk(BriskConfig{});
  const PaddedFrame& f = padded_frame(*d);
  std::vector<cv::KeyPoint> all, kps;
  brisk->detect(f.image, all, f.pick_mask);
  all.resize(std::min<size_t>(all.size(), 1000));
  cv::Mat descriptors;
  for (auto _ : state) {
    kps = all;
    brisk->compute(f.image, kps, descriptors);
  }
  state.counters["keypoints"] = static_cast<double>(kps.size());
}
BENCHMARK(BM_BriskCompute1000)->Unit(benchmark::kMillisecond);

void BM_CvBriskFrontendPerScan(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  cv::setNumThreads(1);
  const BriskConfig c;
  DescriptorFrontend frontend(cv::BRISK::create(c.threshold, c.n_octaves, static_cast<float>(c.pattern_scale)),
                              brisk_band_px(c), DescriptorFrontendConfig{});
  PhotonProjector projector(PhotonChannel::kSignal, PhotonProjectorConfig{});
  auto frame = [&](const LidarScan& scan, uint64_t id) {
    const ProjectedImage& p = projector.project(make_scan_view(scan));
    return FrameImage{id, p.image.clone(), p.mask.clone()};
  };
  FrameImage prev = frame(d->scan, 1), cur = frame(d->scan_yawed, 2);
  uint64_t id = 10;
  for (auto _ : state) {  // a new cur each call, as in a sequence
    cur.id = id++;
    benchmark::DoNotOptimize(frontend.match(prev, cur).size());
    std::swap(prev, cur);
  }
}
BENCHMARK(BM_CvBriskFrontendPerScan)->Unit(benchmark::kMillisecond);

}  // namespace
