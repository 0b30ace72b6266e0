// The round trip: `lvo sim` output read back by the pcap reader gives exactly the
// simulated channels and timestamps, in every profile; the metadata JSON reads back as written.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "lvo/eval/trajectory.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/pose_time.hpp"
#include "lvo/sim/recording.hpp"
#include "lvo/sim/sensor_metadata.hpp"
#include "sim_test_helpers.hpp"
#include "support/test_data.hpp"

namespace {

using namespace lvo;
using namespace lvo::sim;

/// The frames write_recording encoded, recomputed from the same options (the sensor model is
/// deterministic, see determinism_test).
std::vector<ouster::RawFrame> simulated_frames(const SimOptions& o) {
  const auto sensor = std::make_shared<const SensorInfo>(recording_sensor(o));
  const auto scene = build_scene(o.scene, o.seed);
  const Trajectory traj = make_trajectory(o.trajectory, *scene, static_cast<double>(o.scans) / sensor->frame_rate_hz, o.seed);
  const SensorModel model(sensor, *scene, traj, o.sensor, o.seed);
  std::vector<ouster::RawFrame> frames;
  for (uint64_t k = 0; k < o.scans; ++k) frames.push_back(model.simulate_frame(k));
  return frames;
}

class SimRoundTrip : public ::testing::TestWithParam<UdpProfile> {};

TEST_P(SimRoundTrip, ReaderGivesExactlyTheSimulatedChannelsAndTimestamps) {
  lvo::test::TempDir dir("lvo_sim_roundtrip");
  SimOptions o;
  o.scene = SceneKind::Urban;
  o.trajectory = TrajectoryKind::Walk;
  o.scans = 2;
  o.profile = GetParam();
  o.seed = 11;
  o.output_dir = dir.path().string();
  const SimSummary summary = write_recording(o);
  EXPECT_EQ(summary.packets, 2u * 1024u / 16u);

  const auto expected = simulated_frames(o);
  const auto frames = lvo::sim::test::read_raw_frames(summary.files.pcap, summary.files.json);
  ASSERT_EQ(frames.size(), expected.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    SCOPED_TRACE("scan " + std::to_string(k));
    EXPECT_EQ(frames[k].frame_id, expected[k].frame_id);
    EXPECT_EQ(frames[k].range_mm, expected[k].range_mm);
    EXPECT_EQ(frames[k].signal, expected[k].signal);
    EXPECT_EQ(frames[k].reflectivity, expected[k].reflectivity);
    EXPECT_EQ(frames[k].near_ir, expected[k].near_ir);
    EXPECT_EQ(frames[k].timestamp_ns, expected[k].timestamp_ns);
    EXPECT_EQ(frames[k].measurement_id, expected[k].measurement_id);
    EXPECT_EQ(frames[k].status, expected[k].status);
    EXPECT_EQ(frames[k].encoder_count, expected[k].encoder_count);
    // A real scene, not an empty one: most pixels return, and the profile's channels are there.
    const auto returns = std::count_if(frames[k].range_mm.begin(), frames[k].range_mm.end(), [](uint32_t r) { return r > 0; });
    EXPECT_GT(static_cast<double>(returns) / static_cast<double>(frames[k].range_mm.size()), 0.5);
    EXPECT_EQ(frames[k].signal.empty(), !profile_has_signal(GetParam()));
  }
  // The GT is stamped with each scan's pose time as the reader's scan gives it (what lvo run
  // stamps its poses with).
  const auto scans = lvo::sim::test::read_scans(summary.files.pcap, summary.files.json);
  const eval::Trajectory gt = eval::read_trajectory(summary.files.gt_tum);
  ASSERT_EQ(scans.size(), gt.size());
  for (std::size_t k = 0; k < scans.size(); ++k) {
    EXPECT_EQ(scans[k].timestamp_ns(), static_cast<int64_t>(expected[k].timestamp_ns[0]));
    EXPECT_NEAR(gt.timestamps_s[k], pose_time_ns(scans[k]) * 1e-9, 1e-9);
    for (int m = 0; m < scans[k].width; ++m)
      ASSERT_EQ(scans[k].column_timestamp_ns[m], static_cast<int64_t>(expected[k].timestamp_ns[m]));
  }
}

INSTANTIATE_TEST_SUITE_P(Profiles, SimRoundTrip,
                         ::testing::Values(UdpProfile::Rng19Rfl8Sig16Nir16, UdpProfile::Legacy, UdpProfile::Rng15Rfl8Nir8,
                                           UdpProfile::Rng19Rfl8Sig16Nir16Dual, UdpProfile::Rng15Rfl8Nir8Dual),
                         [](const auto& info) {
                           std::string name = to_string(info.param);
                           for (char& c : name)
                             if (c == '_') c = 'x';
                           return name;
                         });

TEST(SimTimestamps, ColumnsAreEvenlySpacedAtTheFrameRate) {
  const auto scene = lvo::sim::test::room_scene({}, 0.5);
  const auto sensor = lvo::sim::test::nominal_sensor();
  const Trajectory traj = static_trajectory(Eigen::Isometry3d::Identity());
  const SensorModel model(sensor, *scene, traj, SensorModelOptions{}, 1);
  EXPECT_EQ(model.column_timestamp_ns(0, 0), SensorModelOptions{}.start_timestamp_ns);
  EXPECT_EQ(model.column_timestamp_ns(3, 0) - model.column_timestamp_ns(2, 0), 100'000'000u);  // 10 Hz
  // 1024 columns per 100 ms: 97656.25 ns apart, rounded per column.
  EXPECT_EQ(model.column_timestamp_ns(0, 4) - model.column_timestamp_ns(0, 0), 390'625u);
  EXPECT_EQ(model.column_timestamp_ns(1, 0) - model.column_timestamp_ns(0, 1023), 97'656u);
  EXPECT_DOUBLE_EQ(model.trajectory_time_s(model.column_timestamp_ns(5, 512)), 0.55);
}

TEST(NominalSensor, IsAConsistentOs1_128) {
  const SensorInfo s = nominal_os1_128();
  ASSERT_EQ(s.pixels_per_column, 128);
  ASSERT_EQ(s.columns_per_frame, 1024);
  EXPECT_NEAR(s.beam_altitude_angles_deg.front(), 22.5, 0.1);
  EXPECT_NEAR(s.beam_altitude_angles_deg.back(), -22.5, 0.1);
  for (int i = 1; i < 128; ++i) EXPECT_LT(s.beam_altitude_angles_deg[i], s.beam_altitude_angles_deg[i - 1]);
  // Not exactly uniform, as real units.
  EXPECT_NE(s.beam_altitude_angles_deg[1] - s.beam_altitude_angles_deg[0], s.beam_altitude_angles_deg[2] - s.beam_altitude_angles_deg[1]);
  const int shifts[4] = {12, 4, -4, -12};
  for (int i = 0; i < 128; ++i) EXPECT_EQ(s.pixel_shift_by_row[i], shifts[i % 4]);
  // Destaggering lines the beams up to within half a column (FORMATS.md 3.1 relation).
  EXPECT_LT(destagger_misalignment_columns(s), 0.5);
  SensorInfo wrong = s;
  wrong.pixel_shift_by_row[0] = 24;  // FW 2.2 convention without matching azimuths
  EXPECT_GT(destagger_misalignment_columns(wrong), 5.0);
}

TEST(NominalSensor, MetadataJsonReadsBackIntoTheSameSensor) {
  SensorInfo s = nominal_os1_128();
  s.udp_profile = UdpProfile::Rng15Rfl8Nir8;
  const std::string text = metadata_json(s, "a \"quoted\" note\\");
  const SensorInfo r = ouster::parse_metadata_text(text, "nominal.json");
  EXPECT_EQ(r.prod_line, s.prod_line);
  EXPECT_EQ(r.prod_sn, s.prod_sn);
  EXPECT_EQ(r.initialization_id, s.initialization_id);
  EXPECT_EQ(r.pixels_per_column, s.pixels_per_column);
  EXPECT_EQ(r.columns_per_frame, s.columns_per_frame);
  EXPECT_EQ(r.columns_per_packet, s.columns_per_packet);
  EXPECT_EQ(r.lidar_mode, s.lidar_mode);
  EXPECT_DOUBLE_EQ(r.frame_rate_hz, s.frame_rate_hz);
  EXPECT_EQ(r.column_window, s.column_window);
  EXPECT_EQ(r.pixel_shift_by_row, s.pixel_shift_by_row);
  EXPECT_EQ(r.beam_altitude_angles_deg, s.beam_altitude_angles_deg);  // bit-exact: shortest round-trip text
  EXPECT_EQ(r.beam_azimuth_angles_deg, s.beam_azimuth_angles_deg);
  EXPECT_EQ(r.lidar_origin_to_beam_origin_mm, s.lidar_origin_to_beam_origin_mm);
  EXPECT_EQ(r.beam_to_lidar_transform, s.beam_to_lidar_transform);
  EXPECT_EQ(r.lidar_to_sensor_transform, s.lidar_to_sensor_transform);
  EXPECT_EQ(r.imu_to_sensor_transform, s.imu_to_sensor_transform);
  EXPECT_EQ(r.udp_profile, s.udp_profile);
  EXPECT_EQ(r.udp_port_lidar, 7502);
  EXPECT_EQ(r.udp_port_imu, 7503);
}

}  // namespace
