// run_pipelined: every item consumed in order on 1 or 2 threads, and OpenCV's pool sized by the
// stages' CPU time in the first items: 1 unless the consuming stage is much the longer.
#include <gtest/gtest.h>

#include <vector>

#include <opencv2/core.hpp>

#include "bench/process_stats.hpp"
#include "runner/pipelined_run.hpp"

namespace {

void burn_cpu(double seconds) {
  const double t0 = lvo::bench::thread_cpu_seconds();
  while (lvo::bench::thread_cpu_seconds() - t0 < seconds) {
  }
}

struct Outcome {
  lvo::StageCpu cpu;
  std::vector<int> consumed;
};

Outcome run(int threads, int items, double produce_s, double consume_s) {
  Outcome o;
  int next = 0;
  o.cpu = lvo::run_pipelined<int>(
      threads,
      [&]() -> std::optional<int> {
        if (next >= items) return std::nullopt;
        burn_cpu(produce_s);
        return next++;
      },
      [&](int&& i) {
        burn_cpu(consume_s);
        o.consumed.push_back(i);
      });
  return o;
}

void expect_all_in_order(const Outcome& o, int items) {
  ASSERT_EQ(o.consumed.size(), static_cast<size_t>(items));
  for (int i = 0; i < items; ++i) EXPECT_EQ(o.consumed[static_cast<size_t>(i)], i);
}

TEST(PipelinedRun, OneThreadIsOneCore) {
  const Outcome o = run(1, 30, 0.0002, 0.002);
  expect_all_in_order(o, 30);
  EXPECT_EQ(o.cpu.opencv_threads, 1);
  EXPECT_EQ(cv::getNumThreads(), 1);
}

TEST(PipelinedRun, ALongConsumingStageGetsThePool) {
  const Outcome o = run(2, 30, 0.0002, 0.002);
  expect_all_in_order(o, 30);
  EXPECT_EQ(o.cpu.opencv_threads, 2);
  EXPECT_EQ(cv::getNumThreads(), 2);
  EXPECT_GT(o.cpu.consume_s, 5 * o.cpu.produce_s);
}

TEST(PipelinedRun, BalancedStagesKeepThePoolAtOne) {
  for (double produce_s : {0.001, 0.002}) {  // balanced, and a longer producing stage
    const Outcome o = run(2, 30, produce_s, 0.001);
    expect_all_in_order(o, 30);
    EXPECT_EQ(o.cpu.opencv_threads, 1) << produce_s;
    EXPECT_EQ(cv::getNumThreads(), 1);
  }
}

TEST(PipelinedRun, FewerItemsThanTheCalibrationNeedsStayAtOne) {
  const Outcome o = run(2, lvo::kPoolCalibrationItems - 3, 0.0002, 0.002);
  expect_all_in_order(o, lvo::kPoolCalibrationItems - 3);
  EXPECT_EQ(o.cpu.opencv_threads, 1);
}

}  // namespace
