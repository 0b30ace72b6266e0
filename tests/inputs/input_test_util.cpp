#include "inputs/input_test_util.hpp"

#include <cmath>
#include <fstream>
#include <iterator>

namespace lvo::test {

SamplePcap lb_n3(const std::filesystem::path& data) {
  return {data / "pcaps" / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap", data / "pcaps" / "OS-1-128_v2.3.0_1024x10.json"};
}

std::vector<LidarScan> read_all_scans(ScanSource& source, std::size_t limit) {
  std::vector<LidarScan> out;
  while (out.size() < limit) {
    auto s = source.next();
    if (!s) break;
    out.push_back(std::move(*s));
  }
  return out;
}

std::vector<LidarScan> read_all_scans(const std::string& input, const SourceOptions& options) {
  auto source = open_scan_source(input, options);
  return read_all_scans(*source);
}

void expect_same_scan(const LidarScan& e, const LidarScan& a, float tol) {
  ASSERT_EQ(e.height, a.height);
  ASSERT_EQ(e.width, a.width);
  EXPECT_EQ(e.range_m, a.range_m);
  EXPECT_EQ(e.valid, a.valid);
  EXPECT_EQ(e.signal, a.signal);
  EXPECT_EQ(e.near_ir, a.near_ir);
  EXPECT_EQ(e.reflectivity, a.reflectivity);
  EXPECT_EQ(e.column_timestamp_ns, a.column_timestamp_ns);
  ASSERT_EQ(e.xyz_m.size(), a.xyz_m.size());
  std::size_t xyz_bad = 0;
  for (std::size_t i = 0; i < e.xyz_m.size(); ++i)
    if (!(std::abs(e.xyz_m[i] - a.xyz_m[i]) <= tol)) ++xyz_bad;
  EXPECT_EQ(xyz_bad, 0u) << "xyz differs (tolerance " << tol << " m)";
  std::size_t cols_bad = 0;
  for (int m = 0; m < e.width; ++m) {
    bool any = false;
    for (int u = 0; u < e.height; ++u) {
      const int shift = e.sensor ? e.sensor->pixel_shift_by_row[static_cast<std::size_t>(u)] : 0;
      const int v = ((m + shift) % e.width + e.width) % e.width;  // destaggered column of firing column m
      any = any || e.valid[static_cast<std::size_t>(u) * e.width + v];
    }
    if (any && e.column_valid[m] != a.column_valid[m]) ++cols_bad;
  }
  EXPECT_EQ(cols_bad, 0u);
}

std::vector<uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace lvo::test
