// Metadata JSON parser on every sample file: good ones parse plausibly, both dialects of one
// sensor agree, and each malformed file is rejected with a message saying what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using lvo::ouster::parse_metadata_file;
using lvo::ouster::parse_metadata_text;

namespace {

void expect_plausible(const lvo::SensorInfo& s) {
  const int H = s.pixels_per_column, W = s.columns_per_frame;
  EXPECT_TRUE(H == 16 || H == 32 || H == 64 || H == 128) << H;
  EXPECT_TRUE(W == 512 || W == 1024 || W == 2048 || W == 4096) << W;
  EXPECT_EQ(s.columns_per_packet, 16);
  EXPECT_TRUE(s.frame_rate_hz == 5 || s.frame_rate_hz == 10 || s.frame_rate_hz == 20) << s.frame_rate_hz;
  ASSERT_EQ(static_cast<int>(s.pixel_shift_by_row.size()), H);
  ASSERT_EQ(static_cast<int>(s.beam_altitude_angles_deg.size()), H);
  ASSERT_EQ(static_cast<int>(s.beam_azimuth_angles_deg.size()), H);
  // Row 0 is the top beam; the vertical field of view of any Ouster is within +-50 deg.
  EXPECT_GT(s.beam_altitude_angles_deg.front(), s.beam_altitude_angles_deg.back());
  for (double a : s.beam_altitude_angles_deg) EXPECT_LE(std::abs(a), 50.0);
  for (double a : s.beam_azimuth_angles_deg) EXPECT_LE(std::abs(a), 20.0);
  for (int shift : s.pixel_shift_by_row) EXPECT_LT(std::abs(shift), W / 8);
  EXPECT_GE(s.column_window_size(), 1);
  EXPECT_LE(s.column_window_size(), W);
  EXPECT_GE(s.lidar_origin_to_beam_origin_mm, 0.0);
  EXPECT_LT(s.lidar_origin_to_beam_origin_mm, 40.0);
  EXPECT_EQ(s.lidar_to_sensor_transform[15], 1.0);
  EXPECT_EQ(s.beam_to_lidar_transform[15], 1.0);
}

std::string error_of(const fs::path& p) {
  try {
    parse_metadata_file(p.string());
  } catch (const lvo::InputError& e) {
    return e.what();
  }
  return "<accepted>";
}

}  // namespace

TEST(OusterMetadata, EveryGoodSampleParsesPlausibly) {
  LVO_REQUIRE_OUSTER_DATA(data);
  int n = 0;
  for (const auto& dir : {data / "metadata", data / "pcaps"}) {
    for (const auto& e : fs::directory_iterator(dir)) {
      const auto name = e.path().filename().string();
      if (e.path().extension() != ".json" || name.find("digest") != std::string::npos) continue;
      if (name == "imu_zm_no_lidar_0.json") continue;  // ZONE16 profile: not decodable, tested below
      SCOPED_TRACE(name);
      lvo::SensorInfo s;
      ASSERT_NO_THROW(s = parse_metadata_file(e.path().string()));
      expect_plausible(s);
      ++n;
    }
  }
  EXPECT_GE(n, 40);
}

TEST(OusterMetadata, KnownValuesAndFallbacks) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto s = parse_metadata_file((data / "metadata" / "2_5_0_os-992146000760-128.json").string());
  EXPECT_EQ(s.prod_line, "OS-1-128");
  EXPECT_EQ(s.prod_sn, "992146000760");
  EXPECT_EQ(s.initialization_id, 8247301u);
  EXPECT_EQ(s.lidar_mode, "1024x10");
  EXPECT_EQ(s.udp_profile, lvo::UdpProfile::Rng19Rfl8Sig16Nir16);
  EXPECT_EQ(s.pixel_shift_by_row[0], 12);
  EXPECT_EQ(s.pixel_shift_by_row[3], -12);
  EXPECT_EQ(s.udp_port_lidar, 7502);

  // FW 1.12 nested dump with "error: Command not recognized." instead of lidar_data_format.
  const auto old = parse_metadata_file((data / "metadata" / "1_12_os1-991913000010-64.json").string());
  EXPECT_EQ(old.pixels_per_column, 64);
  EXPECT_EQ(old.columns_per_frame, 1024);
  EXPECT_EQ(old.udp_profile, lvo::UdpProfile::Legacy);
  EXPECT_EQ((std::vector<int>(old.pixel_shift_by_row.begin(), old.pixel_shift_by_row.begin() + 5)),
            (std::vector<int>{18, 12, 6, 0, 18}));
  EXPECT_EQ(old.column_window, (std::array<int, 2>{0, 1023}));
  EXPECT_DOUBLE_EQ(old.lidar_origin_to_beam_origin_mm, 15.806);  // OS-1- default
  EXPECT_DOUBLE_EQ(old.beam_to_lidar_transform[3], 15.806);

  // Reduced config: only angles and lidar_mode; no prod_line -> gen-1 beam origin.
  const auto reduced = parse_metadata_file((data / "metadata" / "ouster-studio-reduced-config-v1.json").string());
  EXPECT_EQ(reduced.columns_per_frame, 2048);
  EXPECT_EQ(reduced.pixel_shift_by_row[0], 36);
  EXPECT_DOUBLE_EQ(reduced.lidar_origin_to_beam_origin_mm, 12.163);
  EXPECT_DOUBLE_EQ(reduced.lidar_to_sensor_transform[11], 36.18);
  EXPECT_DOUBLE_EQ(reduced.imu_to_sensor_transform[7], -11.775);

  const auto fusa = parse_metadata_file((data / "pcaps" / "OS-1-128_767798045_1024x10_20230712_120049.json").string());
  EXPECT_EQ(fusa.udp_profile, lvo::UdpProfile::Rng15Rfl8Nir8Dual);
  const auto win = parse_metadata_file((data / "pcaps" / "windowed_frame2_0.json").string());
  EXPECT_EQ(win.column_window, (std::array<int, 2>{370, 85}));
  EXPECT_EQ(win.column_window_size(), 228);
  EXPECT_TRUE(win.in_column_window(0));
  EXPECT_FALSE(win.in_column_window(86));
  const auto g = parse_metadata_file((data / "pcaps" / "OS-2-32-U0_v2.0.0_1024x10.json").string());
  EXPECT_EQ(g.frame_rate_hz, 20.0);  // lidar_mode 1024x20
}

TEST(OusterMetadata, LegacyAndNestedDialectsOfOneSensorAgree) {
  LVO_REQUIRE_OUSTER_DATA(data);
  int pairs = 0;
  for (const auto& e : fs::directory_iterator(data / "metadata")) {
    const auto name = e.path().filename().string();
    const std::string suffix = "_legacy.json";
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const auto nested = data / "metadata" / (name.substr(0, name.size() - suffix.size()) + ".json");
    if (!fs::exists(nested)) continue;
    SCOPED_TRACE(name);
    ++pairs;
    const auto a = parse_metadata_file(e.path().string());
    const auto b = parse_metadata_file(nested.string());
    EXPECT_EQ(a.prod_line, b.prod_line);
    EXPECT_EQ(a.prod_sn, b.prod_sn);
    EXPECT_EQ(a.fw_rev, b.fw_rev);
    EXPECT_EQ(a.lidar_mode, b.lidar_mode);
    EXPECT_EQ(a.initialization_id, b.initialization_id);
    EXPECT_EQ(a.pixels_per_column, b.pixels_per_column);
    EXPECT_EQ(a.columns_per_frame, b.columns_per_frame);
    EXPECT_EQ(a.columns_per_packet, b.columns_per_packet);
    EXPECT_EQ(a.frame_rate_hz, b.frame_rate_hz);
    EXPECT_EQ(a.column_window, b.column_window);
    EXPECT_EQ(a.pixel_shift_by_row, b.pixel_shift_by_row);
    EXPECT_EQ(a.beam_altitude_angles_deg, b.beam_altitude_angles_deg);
    EXPECT_EQ(a.beam_azimuth_angles_deg, b.beam_azimuth_angles_deg);
    EXPECT_EQ(a.lidar_origin_to_beam_origin_mm, b.lidar_origin_to_beam_origin_mm);
    EXPECT_EQ(a.beam_to_lidar_transform, b.beam_to_lidar_transform);
    EXPECT_EQ(a.lidar_to_sensor_transform, b.lidar_to_sensor_transform);
    EXPECT_EQ(a.imu_to_sensor_transform, b.imu_to_sensor_transform);
    EXPECT_EQ(a.udp_profile, b.udp_profile);
    EXPECT_EQ(a.udp_port_lidar, b.udp_port_lidar);
    EXPECT_EQ(a.udp_port_imu, b.udp_port_imu);
  }
  EXPECT_EQ(pairs, 6);
}

TEST(OusterMetadata, EachMalformedFileIsRejectedSayingWhy) {
  LVO_REQUIRE_OUSTER_DATA(data);
  // file -> substrings the message must contain (what is wrong and what was expected)
  const std::map<std::string, std::vector<std::string>> expected = {
      {"complete_but_all_zeros_legacy.json", {"beam_altitude_angles", "all zeros"}},
      {"garbled_legacy_and_nonlegacy.json", {"mixes the two metadata dialects", "sensor_info"}},
      {"incomplete_data_format_legacy.json", {"data_format lacks columns_per_frame"}},
      {"incomplete_data_format_nonlegacy.json", {"lidar_data_format lacks pixels_per_column"}},
      {"incomplete_no_calref_nonlegacy.json", {"lacks calibration_status"}},
      {"incomplete_no_sensor_info_nonlegacy.json", {"lacks sensor_info"}},
      {"incorrect_nbeam_angles_legacy_113.json",
       {"beam_altitude_angles has 63 entries, expected pixels_per_column = 64"}},
      {"legacy_with_calibration_status.json", {"mixes the two metadata dialects", "calibration_status"}},
  };
  int n = 0;
  for (const auto& e : fs::directory_iterator(data / "metadata" / "malformed")) {
    const auto name = e.path().filename().string();
    SCOPED_TRACE(name);
    ++n;
    const auto msg = error_of(e.path());
    ASSERT_TRUE(expected.count(name)) << "new malformed sample, add its expectation: " << msg;
    EXPECT_EQ(msg.rfind(e.path().string() + ": ", 0), 0u) << "message must start with the file: " << msg;
    for (const auto& part : expected.at(name)) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
  EXPECT_EQ(n, 8);
}

TEST(OusterMetadata, SyntheticBadInputNeverCrashes) {
  const std::vector<std::string> bad = {
      "",
      "[1, 2, 3]",
      "{\"lidar_mode\": \"1024x10\", \"beam_altitude_angles\": \"oops\", \"beam_azimuth_angles\": []}",
      "{\"lidar_mode\": \"999x1\"}",
      "{\"data_format\": {\"pixels_per_column\": -3, \"columns_per_frame\": 1024}}",
      "{\"data_format\": {\"pixels_per_column\": 16, \"columns_per_frame\": 1024, \"column_window\": [0, 5000]}}",
      "{\"data_format\": {\"pixels_per_column\": 16, \"columns_per_frame\": 1024, \"udp_profile_lidar\": \"FOO\"}}",
      "{\"lidar_mode\": \"1024x10\", \"lidar_to_sensor_transform\": [1, 2, 3]}",
      "{\"lidar_mode\": \"1024x10\", \"udp_port_lidar\": 70000}",
      "{\"lidar_mode\": \"1024x10\"",  // unterminated
      "{\"data_format\": {\"pixels_per_column\": 1.5, \"columns_per_frame\": 1024}}",
  };
  for (const auto& text : bad) {
    SCOPED_TRACE(text);
    try {
      parse_metadata_text(text, "mem.json");
      ADD_FAILURE() << "accepted";
    } catch (const lvo::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("mem.json: ", 0), 0u) << e.what();
    }
  }
  // Tabs as JSON whitespace are fine.
  EXPECT_NO_THROW(parse_metadata_text("{\t\"lidar_mode\":\t\"512x10\"\n}", "tabs.json"));
}
