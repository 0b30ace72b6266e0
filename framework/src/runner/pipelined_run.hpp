#pragma once
// The scan loop of `lvo run` and `lvo bench` on 1 or 2 threads, with OpenCV's thread pool sized
// to fit. 1 thread: pool 1, so it is one core. 2 threads: the pipelined stages (decode, projection
// and the frontends' prepare on one thread; matching .. solver on the other) already keep both
// cores busy when they take about as long, and then OpenCV splitting its loops over a pool only
// competes with the other stage (ORB on the simulated walk: 1.7x with pool 1, 1.55x with pool 2).
// When the second stage is much longer (KLT: Lucas-Kanade), the first leaves a core idle that the
// pool's split loops use. So the first items run with pool 1 and their per-stage CPU time
// decides. Results never depend on the pool size.
#include <functional>
#include <optional>

#include <opencv2/core.hpp>

#include "bench/process_stats.hpp"
#include "lvo/runner/odometry.hpp"

namespace lvo {

/// CPU seconds each stage spent on its own thread (OpenCV pool workers not included).
struct StageCpu {
  double produce_s = 0;
  double consume_s = 0;
  int opencv_threads = 1;  ///< the pool size the loop settled on
};

inline constexpr int kPoolCalibrationItems = 10;  // the first scan has no step: a few more than needed
inline constexpr double kConsumerBoundRatio = 1.5;  // consume/produce CPU above this: the pool gets the idle core

/// run_two_stage(threads, produce, consume) with OpenCV's pool chosen as above.
template <class T>
StageCpu run_pipelined(int threads, const std::function<std::optional<T>()>& produce, const std::function<void(T&&)>& consume) {
  StageCpu cpu;
  bool exhausted = false;
  int limit = threads >= 2 ? kPoolCalibrationItems : -1;  // -1: no limit
  int produced = 0;
  const std::function<std::optional<T>()> timed_produce = [&]() -> std::optional<T> {
    if (limit >= 0 && produced >= limit) return std::nullopt;
    const double t0 = bench::thread_cpu_seconds();
    std::optional<T> item = produce();
    cpu.produce_s += bench::thread_cpu_seconds() - t0;
    if (!item)
      exhausted = true;
    else
      ++produced;
    return item;
  };
  const std::function<void(T&&)> timed_consume = [&](T&& item) {
    const double t0 = bench::thread_cpu_seconds();
    consume(std::move(item));
    cpu.consume_s += bench::thread_cpu_seconds() - t0;
  };
  cv::setNumThreads(1);
  run_two_stage<T>(threads, timed_produce, timed_consume);
  if (threads >= 2 && !exhausted) {
    // Both threads are joined: a safe point to resize the pool.
    cpu.opencv_threads = cpu.consume_s > kConsumerBoundRatio * cpu.produce_s ? 2 : 1;
    cv::setNumThreads(cpu.opencv_threads);
    limit = -1;
    run_two_stage<T>(threads, timed_produce, timed_consume);
  }
  return cpu;
}

}  // namespace lvo
