#pragma once
// Where tests find real recordings and build outputs.
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace lvo::test {

/// The folder holding the Ouster SDK sample data (metadata/, pcaps/, bags/, osfs/):
/// $LVO_DATA_DIR/ouster-sdk if LVO_DATA_DIR is set, else <checkout>/../shared/data/ouster-sdk.
/// nullopt when neither exists.
std::optional<std::filesystem::path> ouster_data_dir();

/// Message used when the data is absent, naming where it was looked for.
std::string ouster_data_missing_message();

std::filesystem::path source_dir();   ///< the checkout
std::filesystem::path binary_dir();   ///< the CMake build tree
std::filesystem::path plugin_build_dir();  ///< build/lib/lvo/plugins
std::filesystem::path lvo_executable();    ///< build/bin/lvo

/// A fresh, empty directory under the system temp dir, removed when the object dies.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "lvo_test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace lvo::test

/// Declares `const std::filesystem::path VAR` = the Ouster data folder, or skips the test
/// with a clear message when it is absent.
#define LVO_REQUIRE_OUSTER_DATA(VAR)                                        \
  const auto VAR##_optional = ::lvo::test::ouster_data_dir();              \
  if (!VAR##_optional) GTEST_SKIP() << ::lvo::test::ouster_data_missing_message(); \
  const std::filesystem::path VAR = *VAR##_optional
