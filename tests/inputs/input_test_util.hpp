#pragma once
// Shared helpers of the input tests: reading every scan of a source, comparing scans field by
// field, and the real sample recording most tests convert.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lvo/lidar_scan.hpp"
#include "lvo/scan_source.hpp"

namespace lvo::test {

/// The 3-scan OS-1-128 RNG19 capture and its metadata (under the Ouster data folder).
struct SamplePcap {
  std::filesystem::path pcap, json;
};
SamplePcap lb_n3(const std::filesystem::path& data);

std::vector<LidarScan> read_all_scans(ScanSource& source, std::size_t limit = 1000);
std::vector<LidarScan> read_all_scans(const std::string& input, const SourceOptions& options = {});

/// Every per-pixel and per-column channel equal (xyz within xyz_tolerance_m, exact if 0).
/// column_valid is compared only where the scan has a return (a cloud cannot carry the status of
/// an empty column).
void expect_same_scan(const LidarScan& expected, const LidarScan& actual, float xyz_tolerance_m = 0.0f);

std::vector<uint8_t> read_bytes(const std::filesystem::path& path);
void write_bytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);

}  // namespace lvo::test
