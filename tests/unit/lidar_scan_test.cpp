#include <gtest/gtest.h>

#include "lvo/lidar_scan.hpp"

TEST(LidarScan, PixelTimestampFollowsDestaggerShift) {
  auto sensor = std::make_shared<lvo::SensorInfo>();
  sensor->pixel_shift_by_row = {3, -2};
  lvo::LidarScan scan;
  scan.height = 2;
  scan.width = 8;
  scan.sensor = sensor;
  for (int m = 0; m < 8; ++m) scan.column_timestamp_ns.push_back(1000 + 10 * m);
  // Row 0, destaggered column 0 came from staggered column (0 - 3) mod 8 = 5.
  EXPECT_EQ(scan.pixel_timestamp_ns(0, 0), 1050);
  // Row 1, destaggered column 7 came from staggered column (7 + 2) mod 8 = 1.
  EXPECT_EQ(scan.pixel_timestamp_ns(1, 7), 1010);
  EXPECT_EQ(scan.timestamp_ns(), 1000);
}
