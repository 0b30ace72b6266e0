// Prints how fast the simulator runs on this machine (never asserted: machines differ).
#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "lvo/sim/recording.hpp"
#include "support/test_data.hpp"

namespace {

TEST(SimSpeed, PrintsScansPerSecondOf1024x128Urban) {
  lvo::test::TempDir dir("lvo_sim_speed");
  lvo::sim::SimOptions o;
  o.scans = 10;
  o.output_dir = dir.path().string();
  const lvo::sim::SimSummary s = lvo::sim::write_recording(o);
  ASSERT_EQ(s.scans, 10u);
  ASSERT_GT(s.return_fraction, 0.5);
  const double per_100 = s.seconds_total * 100.0 / s.scans;
  std::printf("[ sim speed ] %llu scans of %dx%d urban walk in %.2f s on %d threads (sensor model %.2f s): "
              "%.1f s per 100 scans\n",
              static_cast<unsigned long long>(s.scans), s.sensor.columns_per_frame, s.sensor.pixels_per_column,
              s.seconds_total, o.sensor.threads, s.seconds_sensor, per_100);
  RecordProperty("seconds_per_100_scans", std::to_string(per_100));
}

}  // namespace
