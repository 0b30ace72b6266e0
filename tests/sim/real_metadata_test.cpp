// Real sensors' metadata (32/64/128 beams, 512/1024/2048 columns, 10/20 Hz, column windows,
// FW 1.13 files without a data format): the simulation reads back exactly and looks like a scan.
// Skips when ../shared/data/ouster-sdk is absent.
#include <gtest/gtest.h>

#include "lvo/ouster/metadata_json.hpp"
#include "lvo/sim/recording.hpp"
#include "sim_test_helpers.hpp"
#include "support/test_data.hpp"

namespace {

using namespace lvo;
using namespace lvo::sim;

class RealMetadata : public ::testing::TestWithParam<const char*> {};

TEST_P(RealMetadata, SimulatesAndReadsBackExactly) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const std::filesystem::path meta = data / GetParam();
  lvo::test::TempDir dir("lvo_sim_real_meta");
  SimOptions o;
  o.scene = SceneKind::Field;
  o.trajectory = TrajectoryKind::Walk;
  o.scans = 2;
  o.metadata_path = meta.string();
  o.output_dir = dir.path().string();
  const SimSummary s = write_recording(o);
  const SensorInfo original = ouster::parse_metadata_file(meta.string());
  const SensorInfo written = ouster::parse_metadata_file(s.files.json);
  EXPECT_EQ(written.pixels_per_column, original.pixels_per_column);
  EXPECT_EQ(written.columns_per_frame, original.columns_per_frame);
  EXPECT_EQ(written.pixel_shift_by_row, original.pixel_shift_by_row);
  EXPECT_EQ(written.beam_altitude_angles_deg, original.beam_altitude_angles_deg);
  EXPECT_EQ(written.column_window, original.column_window);
  EXPECT_EQ(written.udp_profile, original.udp_profile) << "the metadata's profile unless --profile is given";
  EXPECT_DOUBLE_EQ(written.frame_rate_hz, original.frame_rate_hz);

  const auto sensor = std::make_shared<const SensorInfo>(recording_sensor(o));
  const auto scene = build_scene(o.scene, o.seed);
  const Trajectory traj = make_trajectory(o.trajectory, *scene, 0.2, o.seed);
  const SensorModel model(sensor, *scene, traj, o.sensor, o.seed);
  const auto frames = lvo::sim::test::read_raw_frames(s.files.pcap, s.files.json);
  ASSERT_EQ(frames.size(), 2u);
  const int W = original.columns_per_frame;
  for (uint64_t k = 0; k < 2; ++k) {
    const ouster::RawFrame expected = model.simulate_frame(k);
    EXPECT_EQ(frames[k].range_mm, expected.range_mm);
    EXPECT_EQ(frames[k].near_ir, expected.near_ir);
    EXPECT_EQ(frames[k].timestamp_ns, expected.timestamp_ns);
    EXPECT_EQ(frames[k].status, expected.status);
    // Columns outside the window are sent invalid and empty; inside, most beams return.
    std::size_t window_pixels = 0, returns = 0;
    for (int m = 0; m < W; ++m) {
      EXPECT_EQ(frames[k].column_ok(m), original.in_column_window(m)) << "column " << m;
      for (int i = 0; i < original.pixels_per_column; ++i) {
        const uint32_t r = frames[k].range_mm[static_cast<std::size_t>(i) * W + m];
        if (!original.in_column_window(m)) {
          ASSERT_EQ(r, 0u);
          continue;
        }
        ++window_pixels;
        returns += r > 0;
      }
    }
    EXPECT_GT(static_cast<double>(returns) / window_pixels, 0.25);
  }
  const double column_ns = 1e9 / (original.frame_rate_hz * W);
  EXPECT_NEAR(static_cast<double>(frames[1].timestamp_ns[0] - frames[0].timestamp_ns[0]), column_ns * W, 1.0);
}

INSTANTIATE_TEST_SUITE_P(
    Sensors, RealMetadata,
    ::testing::Values("pcaps/OS-1-32-G_v2.1.1_1024x10.json",                      // 32 beams, LEGACY
                      "metadata/2_1_2_os1-991913000010-64.json",                  // 64 beams
                      "metadata/1_13_os1-991913000010-64.json",                   // FW 1.13: no data format
                      "metadata/2_0_rc2_os-992011000121-32U0_legacy.json",        // 512 columns, legacy dialect
                      "metadata/2_0_0_os1-992008000494-128_col_win_legacy.json",  // 2048 columns, column window
                      "pcaps/OS-2-32-U0_v2.0.0_1024x10.json",                     // 20 Hz
                      "pcaps/windowed_frame2_0.json",                             // window wrapping past W-1
                      "pcaps/OS-0-128-U1_v2.3.0_1024x10.json"),                   // OS-0, RNG15
    [](const auto& info) {
      std::string name = std::filesystem::path(info.param).stem().string();
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

}  // namespace
