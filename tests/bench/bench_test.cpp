// The benchmark harness: its statistics and JSON, the two-stage (pipelined) runner, and the
// promise of --threads 2: exactly the single-thread results.
#include <gtest/gtest.h>

#include <stdexcept>

#include "lvo/bench/bench.hpp"
#include "lvo/graph/pipeline_config.hpp"
#include "lvo/runner/odometry.hpp"
#include "support/synthetic_scan.hpp"
#include "support/test_data.hpp"

namespace {

TEST(BenchStats, MedianNearestRankP95AndMean) {
  std::vector<double> v;
  for (int i = 1; i <= 20; ++i) v.push_back(i);
  const lvo::bench::Stat s = lvo::bench::stat_of(v);
  EXPECT_DOUBLE_EQ(s.median_ms, 10.5);
  EXPECT_DOUBLE_EQ(s.p95_ms, 19.0);  // ceil(0.95 * 20) = 19th value
  EXPECT_DOUBLE_EQ(s.mean_ms, 10.5);
  EXPECT_EQ(s.count, 20u);
  EXPECT_DOUBLE_EQ(lvo::bench::stat_of({3.0}).p95_ms, 3.0);
  EXPECT_EQ(lvo::bench::stat_of({}).count, 0u);
}

TEST(BenchJson, HasTheDocumentedKeys) {
  lvo::bench::BenchResult r;
  r.stages["total"] = lvo::bench::stat_of({1, 2, 3});
  r.stages["decode"] = lvo::bench::stat_of({0.5});
  const std::string j = lvo::bench::bench_json(r);
  for (const char* key : {"\"total_ms_median\": 2.000", "\"total_ms_p95\": 3.000", "\"decode_ms_median\": 0.500",
                          "\"scans_per_s\"", "\"peak_rss_mb\"", "\"stages\"", "\"project\"", "\"detect\"", "\"match\"",
                          "\"lift\"", "\"reject\"", "\"solve\"", "\"cpu_ms_per_scan\"", "\"threads\""})
    EXPECT_NE(j.find(key), std::string::npos) << key << " missing in\n" << j;
}

TEST(TwoStage, ConsumesEveryItemInOrderWithOneOrTwoThreads) {
  for (int threads : {1, 2}) {
    int next = 0;
    std::vector<int> seen;
    lvo::run_two_stage<int>(threads, [&]() -> std::optional<int> { return next < 100 ? std::optional<int>(next++) : std::nullopt; },
                            [&](int&& x) { seen.push_back(x); });
    ASSERT_EQ(seen.size(), 100u) << threads;
    for (int i = 0; i < 100; ++i) EXPECT_EQ(seen[static_cast<size_t>(i)], i);
  }
}

TEST(TwoStage, AProducerErrorArrivesAfterTheItemsBeforeIt) {
  int next = 0;
  std::vector<int> seen;
  EXPECT_THROW(lvo::run_two_stage<int>(2, [&]() -> std::optional<int> {
    if (next == 5) throw std::runtime_error("bad input");
    return next++;
  }, [&](int&& x) { seen.push_back(x); }), std::runtime_error);
  EXPECT_EQ(seen.size(), 5u);
}

TEST(TwoStage, AConsumerErrorStopsTheProducer) {
  int produced = 0;
  EXPECT_THROW(lvo::run_two_stage<int>(2, [&]() -> std::optional<int> { return produced++; },
                                       [&](int&& x) { if (x == 3) throw std::runtime_error("step failed"); }),
               std::runtime_error);
  EXPECT_LT(produced, 10) << "the producer runs at most `depth` items ahead";
}

TEST(YawSequence, RotatesColumnsAndXyzAndAdvancesTime) {
  lvo::test::SyntheticScanOptions o;
  const lvo::LidarScan scan = lvo::test::make_room_scan(o);
  const auto seq = lvo::bench::make_yaw_sequence(scan, 5, 3);
  ASSERT_EQ(seq.size(), 3u);
  const lvo::LidarScan expected = lvo::test::shift_columns(scan, 10);
  EXPECT_EQ(seq[2]->range_m, expected.range_m);
  for (size_t i = 0; i < expected.xyz_m.size(); ++i) ASSERT_NEAR(seq[2]->xyz_m[i], expected.xyz_m[i], 1e-4f);
  EXPECT_GT(seq[1]->timestamp_ns(), seq[0]->timestamp_ns());
  EXPECT_EQ(seq[2]->scan_index, 2u);
}

std::string pipeline_yaml(const std::string& frontend) {
  return "nodes:\n"
         "  image: {kind: projector, plugin: ambient}\n"
         "  features: {kind: frontend, plugin: " + frontend + ", inputs: {image: image}}\n"
         "  lifted: {kind: lift, inputs: {matches: features}}\n"
         "  inliers: {kind: rejector, plugin: ransac, inputs: {correspondences: lifted}}\n"
         "  pose: {kind: solver, plugin: umeyama, inputs: {inliers: inliers}}\n";
}

std::vector<lvo::ScanRecord> run_threads(const lvo::PipelineConfig& cfg, const std::vector<std::shared_ptr<const lvo::LidarScan>>& scans,
                                         int threads, int passes) {
  lvo::Odometry odometry(cfg);
  std::vector<lvo::ScanRecord> out;
  for (int pass = 0; pass < passes; ++pass) {
    odometry.reset();
    size_t next = 0;
    lvo::run_two_stage<lvo::ProjectedScan>(threads, [&]() -> std::optional<lvo::ProjectedScan> {
      if (next >= scans.size()) return std::nullopt;
      return odometry.prepare(scans[next++]);
    }, [&](lvo::ProjectedScan&& p) { out.push_back(odometry.finish(std::move(p))); });
  }
  return out;
}

class Threads : public ::testing::TestWithParam<std::string> {};

TEST_P(Threads, TwoThreadsGiveExactlyTheSingleThreadResults) {
  LVO_REQUIRE_OUSTER_DATA(data);
  lvo::SourceOptions options;
  options.metadata_path = (data / "pcaps/OS-1-128_v2.3.0_1024x10.json").string();
  const lvo::bench::PreloadedInput in =
      lvo::bench::preload((data / "pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap").string(), options, 0);
  ASSERT_EQ(in.scans.size(), 3u);
  EXPECT_GE(in.decode_ms.size(), 30u) << "a short recording is decoded again for enough decode samples";
  lvo::host::PluginRegistry registry;
  const lvo::PipelineConfig cfg = lvo::parse_pipeline_config(pipeline_yaml(GetParam()), "test.yaml", registry);
  const auto one = run_threads(cfg, in.scans, 1, 2), two = run_threads(cfg, in.scans, 2, 2);
  ASSERT_EQ(one.size(), 6u);
  ASSERT_EQ(two.size(), one.size());
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].status, two[i].status) << i;
    EXPECT_EQ(one[i].step.num_matches, two[i].step.num_matches) << i;
    EXPECT_EQ(one[i].step.num_inliers, two[i].step.num_inliers) << i;
    EXPECT_TRUE(one[i].T_world_sensor == two[i].T_world_sensor) << i << "\n" << one[i].T_world_sensor << "\n" << two[i].T_world_sensor;
  }
  // Each pass is its own sequence: the reset makes pass 2 repeat pass 1.
  EXPECT_EQ(one[3].status, "first");
  EXPECT_TRUE(one[5].T_world_sensor == one[2].T_world_sensor);
  EXPECT_GT(one[1].step.times.detect_ms, 0.0) << "the frontend reports its detection time";
}

INSTANTIATE_TEST_SUITE_P(Frontends, Threads, ::testing::Values("orb", "brisk", "klt"));

TEST(RunBench, PreloadedAndStreamedOnTheRealRecording) {
  LVO_REQUIRE_OUSTER_DATA(data);
  lvo::host::PluginRegistry registry;
  const lvo::PipelineConfig cfg = lvo::parse_pipeline_config(pipeline_yaml("klt"), "test.yaml", registry);
  for (bool stream : {false, true}) {
    lvo::bench::BenchOptions o;
    o.input_path = (data / "pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap").string();
    o.source.metadata_path = (data / "pcaps/OS-1-128_v2.3.0_1024x10.json").string();
    o.repeat = 2;
    o.stream = stream;
    o.threads = stream ? 2 : 1;
    const lvo::bench::BenchResult r = lvo::bench::run_bench(cfg, o);
    EXPECT_EQ(r.scans, 6u);
    EXPECT_EQ(r.steps, 4u);
    EXPECT_EQ(r.fallbacks, 0u);
    EXPECT_EQ(r.stages.at("total").count, 4u);
    if (stream) EXPECT_EQ(r.stages.at("decode").count, 6u);
    else EXPECT_GE(r.stages.at("decode").count, 30u);
    EXPECT_GT(r.stages.at("decode").median_ms, 0.0);
    EXPECT_GT(r.scans_per_s, 0.0);
    EXPECT_GT(r.peak_rss_mb, 0.0);
    EXPECT_EQ(r.opencv_threads, 1) << "one thread, or 3 scans: shorter than the pool calibration";
  }
}

}  // namespace
