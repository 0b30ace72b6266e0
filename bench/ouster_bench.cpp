// Reader kernels: packets -> staggered frame, destagger, XYZ, and the whole decode (the
// "pcap decode + destagger + XYZ <= 1.5 ms per scan" target of issue 7).
#include <benchmark/benchmark.h>

#include "bench_data.hpp"
#include "lvo/ouster/destagger.hpp"
#include "lvo/ouster/scan_batcher.hpp"
#include "lvo/ouster/scan_builder.hpp"
#include "lvo/ouster/xyz_lut.hpp"

namespace {

using namespace lvo;

ouster::RawFrame decode_frame(const microbench::SampleData& d) {
  ouster::ScanBatcher batcher(d.sensor, 0.1);
  std::vector<ouster::RawFrame> done;
  for (const auto& p : d.packets) batcher.add_packet(p, done);
  if (auto last = batcher.flush()) done.push_back(std::move(*last));
  return std::move(done.front());
}

void BM_PacketsToFrame(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  for (auto _ : state) benchmark::DoNotOptimize(decode_frame(*d));
  state.counters["packets"] = static_cast<double>(d->packets.size());
}
BENCHMARK(BM_PacketsToFrame)->Unit(benchmark::kMillisecond);

void BM_FrameToScan(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  const ouster::RawFrame raw = decode_frame(*d);
  const ouster::XyzLut lut = ouster::make_xyz_lut(*d->sensor);
  for (auto _ : state) benchmark::DoNotOptimize(ouster::make_lidar_scan(raw, d->sensor, lut, 0));
}
BENCHMARK(BM_FrameToScan)->Unit(benchmark::kMillisecond);

void BM_DecodeTotal(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  const ouster::XyzLut lut = ouster::make_xyz_lut(*d->sensor);
  for (auto _ : state) benchmark::DoNotOptimize(ouster::make_lidar_scan(decode_frame(*d), d->sensor, lut, 0));
}
BENCHMARK(BM_DecodeTotal)->Unit(benchmark::kMillisecond);

void BM_DestaggerRange(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  const LidarScan& s = d->scan;
  std::vector<float> out(s.range_m.size());
  for (auto _ : state) {
    ouster::destagger<float>(s.range_m, out, s.height, s.width, d->sensor->pixel_shift_by_row);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DestaggerRange)->Unit(benchmark::kMicrosecond);

void BM_DestaggerXyz(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  const LidarScan& s = d->scan;
  std::vector<float> out(s.xyz_m.size());
  for (auto _ : state) {
    ouster::destagger<float>(s.xyz_m, out, s.height, s.width, d->sensor->pixel_shift_by_row, 3);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DestaggerXyz)->Unit(benchmark::kMicrosecond);

void BM_Xyz(benchmark::State& state) {
  LVO_BENCH_REQUIRE_DATA(state, d);
  const ouster::RawFrame raw = decode_frame(*d);
  const ouster::XyzLut lut = ouster::make_xyz_lut(*d->sensor);
  std::vector<float> xyz(raw.range_mm.size() * 3);
  for (auto _ : state) {
    ouster::cartesian(lut, raw.range_mm, xyz);
    benchmark::DoNotOptimize(xyz.data());
  }
}
BENCHMARK(BM_Xyz)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
