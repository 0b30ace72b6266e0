#include "support/test_data.hpp"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <system_error>

#include <unistd.h>

namespace fs = std::filesystem;

namespace lvo::test {

std::optional<fs::path> ouster_data_dir() {
  if (const char* env = std::getenv("LVO_DATA_DIR"); env && *env) {
    fs::path p = fs::path(env) / "ouster-sdk";
    if (fs::is_directory(p)) return p;
    return std::nullopt;
  }
  fs::path p = source_dir().parent_path() / "shared" / "data" / "ouster-sdk";
  if (fs::is_directory(p)) return p;
  return std::nullopt;
}

std::string ouster_data_missing_message() {
  return "real Ouster sample data not found (set LVO_DATA_DIR to the folder holding ouster-sdk/, or place "
         "shared/data/ouster-sdk next to the checkout at " +
         (source_dir().parent_path() / "shared" / "data").string() + ")";
}

fs::path source_dir() { return fs::path(LVO_SOURCE_DIR); }
fs::path binary_dir() { return fs::path(LVO_BINARY_DIR); }
fs::path plugin_build_dir() { return binary_dir() / "lib" / "lvo" / "plugins"; }
fs::path lvo_executable() { return binary_dir() / "bin" / "lvo"; }

TempDir::TempDir(const std::string& prefix) {
  static std::atomic<int> counter{0};
  const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
  path_ = fs::temp_directory_path() /
          (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(stamp) + "_" +
           std::to_string(counter++));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace lvo::test
