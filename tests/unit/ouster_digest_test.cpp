// Decoded staggered fields vs. the Ouster SDK's own MD5 digests (FORMATS.md 3.6).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>

#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/pcap_scan_source.hpp"
#include "md5.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using lvo::test::md5_hex;

TEST(Md5, KnownVectors) {
  EXPECT_EQ(md5_hex("", 0), "d41d8cd98f00b204e9800998ecf8427e");
  EXPECT_EQ(md5_hex("abc", 3), "900150983cd24fb0d6963f7d28e17f72");
  const std::string long_text = "12345678901234567890123456789012345678901234567890123456789012345678901234567890";
  EXPECT_EQ(md5_hex(long_text.data(), long_text.size()), "57edf4a22be3c955ac49da2e2107b67a");
  lvo::test::Md5 split;  // streaming across block boundaries must equal one-shot
  split.update(long_text.data(), 7);
  split.update(long_text.data() + 7, long_text.size() - 7);
  EXPECT_EQ(split.hex_digest(), "57edf4a22be3c955ac49da2e2107b67a");
}

namespace {

template <typename T>
std::string md5_of(const std::vector<T>& v) {
  return md5_hex(v.data(), v.size() * sizeof(T));
}

std::map<std::string, std::string> field_digests(const lvo::ouster::RawFrame& f) {
  std::map<std::string, std::string> out{
      {"RANGE", md5_of(f.range_mm)},           {"TIMESTAMP", md5_of(f.timestamp_ns)},
      {"MEASUREMENT_ID", md5_of(f.measurement_id)}, {"STATUS", md5_of(f.status)},
      {"ENCODER_COUNT", md5_of(f.encoder_count)},   {"FRAME_ID", std::to_string(f.frame_id)}};
  if (!f.signal.empty()) out["SIGNAL"] = md5_of(f.signal);
  if (!f.reflectivity.empty()) out["REFLECTIVITY"] = md5_of(f.reflectivity);
  if (!f.near_ir.empty()) out["NEAR_IR"] = md5_of(f.near_ir);
  return out;
}

}  // namespace

TEST(OusterDigest, StaggeredFieldsMatchSdkBitForBit) {
  LVO_REQUIRE_OUSTER_DATA(data);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(data / "pcaps")) {
    const std::string name = entry.path().filename().string();
    const std::string suffix = "_digest.json";
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const std::string stem = name.substr(0, name.size() - suffix.size());
    SCOPED_TRACE(stem);
    ++files;
    const YAML::Node digest = YAML::LoadFile(entry.path().string());
    auto sensor = std::make_shared<const lvo::SensorInfo>(
        lvo::ouster::parse_metadata_file((data / "pcaps" / (stem + ".json")).string()));
    lvo::ouster::PcapScanSource source((data / "pcaps" / (stem + ".pcap")).string(), sensor, {});
    const YAML::Node scans = digest["scans"];
    ASSERT_TRUE(scans.IsSequence());
    std::size_t i = 0;
    while (auto frame = source.next_raw()) {
      ASSERT_LT(i, scans.size()) << "more complete scans than the SDK found";
      const auto ours = field_digests(*frame);
      int checked = 0;
      for (const auto& kv : scans[i]) {
        const std::string field = kv.first.as<std::string>();
        if (field.find('2') != std::string::npos) continue;  // second return: not decoded (first return only)
        auto it = ours.find(field);
        ASSERT_NE(it, ours.end()) << "field " << field << " is in the digest but not decoded";
        EXPECT_EQ(it->second, kv.second.as<std::string>()) << "field " << field << " of scan " << i;
        ++checked;
      }
      EXPECT_EQ(checked, static_cast<int>(ours.size())) << "decoded a field the SDK does not have";
      ++i;
    }
    EXPECT_EQ(i, scans.size());
  }
  EXPECT_EQ(files, 5) << "expected the five *_digest.json sample files";
}
