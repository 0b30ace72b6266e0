// The host refuses misbehaving plugin libraries with a message naming the file and the reason,
// and never unloads a library while an instance made from it is alive.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/host/plugin_instance.hpp"
#include "lvo/host/plugin_registry.hpp"
#include "lvo/sdk/plugin.hpp"
#include "support/test_data.hpp"

namespace {

std::string fixture(const std::string& dir) { return std::string(LVO_FIXTURE_DIR) + "/" + dir + "/fixture.so"; }

std::string refusal_of(const std::string& dir) {
  lvo::host::PluginRegistry registry;
  EXPECT_FALSE(registry.load_file(fixture(dir)));
  EXPECT_EQ(registry.problems().size(), 1u);
  return registry.problems().empty() ? "" : registry.problems().front();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Abi, WrongMajorIsRefused) {
  const std::string msg = refusal_of("wrong_major");
  EXPECT_NE(msg.find(fixture("wrong_major")), std::string::npos) << msg;
  EXPECT_NE(msg.find("ABI major version mismatch"), std::string::npos) << msg;
  EXPECT_NE(msg.find("built for ABI " + std::to_string(LVO_ABI_MAJOR + 1) + ".0"), std::string::npos) << msg;
}

TEST(Abi, NewerMinorIsRefused) {
  const std::string msg = refusal_of("newer_minor");
  EXPECT_NE(msg.find("needs a newer host"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(LVO_ABI_MAJOR) + "." + std::to_string(LVO_ABI_MINOR + 1)), std::string::npos) << msg;
}

TEST(Abi, MissingEntryPointIsRefused) {
  const std::string msg = refusal_of("no_entry");
  EXPECT_NE(msg.find("no exported entry point 'lvo_plugin_library'"), std::string::npos) << msg;
}

TEST(Abi, NotASharedLibraryIsRefused) {
  lvo::test::TempDir dir;
  const std::string path = (dir.path() / "garbage.so").string();
  std::ofstream(path) << "this is not an ELF file";
  lvo::host::PluginRegistry registry;
  EXPECT_FALSE(registry.load_file(path));
  ASSERT_EQ(registry.problems().size(), 1u);
  EXPECT_NE(registry.problems()[0].find("cannot load shared library"), std::string::npos) << registry.problems()[0];
}

TEST(Abi, ThrowingCreateBecomesAConfigErrorWithTheMessage) {
  lvo::host::PluginRegistry registry;
  ASSERT_TRUE(registry.load_file(fixture("throwing_create")));
  const lvo::host::PluginInfo* info = registry.find(LVO_KIND_PROJECTOR, "fixture_throws");
  ASSERT_NE(info, nullptr);
  lvo::host::ParamValues params;
  params.set_double("gain", 1.0);
  try {
    lvo::host::ProjectorInstance instance(*info, params);
    FAIL() << "create should have failed";
  } catch (const lvo::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("create failed"), std::string::npos) << msg;
    EXPECT_NE(msg.find("fixture: create refuses on purpose"), std::string::npos) << msg;
    EXPECT_NE(msg.find(fixture("throwing_create")), std::string::npos) << msg;
  }
}

TEST(Abi, DuplicateKindAndNameIsRefusedNamingBothFiles) {
  lvo::host::PluginRegistry registry;
  EXPECT_TRUE(registry.load_file(fixture("dup_a")));
  EXPECT_FALSE(registry.load_file(fixture("dup_b")));
  ASSERT_EQ(registry.problems().size(), 1u);
  const std::string msg = registry.problems()[0];
  EXPECT_NE(msg.find("duplicate projector plugin 'fixture_dup'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(fixture("dup_a")), std::string::npos) << msg;
  EXPECT_NE(msg.find(fixture("dup_b")), std::string::npos) << msg;
  EXPECT_EQ(registry.find(LVO_KIND_PROJECTOR, "fixture_dup")->file, fixture("dup_a"));  // first in search order wins
}

TEST(Abi, ExceptionInACallBecomesStatusAndMessage) {
  lvo::host::PluginRegistry registry;
  ASSERT_TRUE(registry.load_file(fixture("good")));
  lvo::host::ParamValues params;
  params.set_double("gain", 3.0);
  lvo::host::ProjectorInstance projector(*registry.find(LVO_KIND_PROJECTOR, "fixture_good"), params);
  lvo_scan_view scan{};
  scan.struct_size = sizeof(scan);
  scan.width = 4;
  scan.height = 2;
  lvo_image_view image{}, mask{};
  projector.project(scan, image, mask);
  ASSERT_EQ(image.width, 4);
  EXPECT_EQ(static_cast<const uint8_t*>(image.data)[7], 3);  // the parameter reached the plugin
  scan.width = 13;
  try {
    projector.project(scan, image, mask);
    FAIL() << "the plugin's exception should surface as PluginError";
  } catch (const lvo::PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("fixture: width 13 is unlucky"), std::string::npos) << e.what();
  }
}

TEST(Abi, AnAbi10FrontendWithoutPrepareLoadsAndMatches) {
  lvo::host::PluginRegistry registry;
  ASSERT_TRUE(registry.load_file(fixture("abi10_frontend"))) << (registry.problems().empty() ? "" : registry.problems()[0]);
  const lvo::host::PluginInfo* info = registry.find(LVO_KIND_FEATURE_FRONTEND, "fixture_abi10");
  ASSERT_NE(info, nullptr);
  lvo::host::FrontendInstance frontend(*info, lvo::host::ParamValues{});
  EXPECT_FALSE(frontend.has_prepare());
  lvo_frame_view frame{};
  frame.struct_size = sizeof(frame);
  frontend.prepare(frame);  // a no-op: the host must not read past the 1.0 table
  lvo_correspondences_2d_out out{};
  frontend.match(frame, frame, nullptr, out);
  ASSERT_EQ(out.count, 1u);
  EXPECT_FLOAT_EQ(out.data[0].u_cur, 3.5f);
}

TEST(Abi, InstanceIsDestroyedBeforeItsLibraryIsUnloaded) {
  lvo::test::TempDir dir;
  const std::string log = (dir.path() / "events.log").string();
  ::setenv("LVO_FIXTURE_LOG", log.c_str(), 1);
  {
    std::unique_ptr<lvo::host::ProjectorInstance> instance;
    {
      lvo::host::PluginRegistry registry;
      ASSERT_TRUE(registry.load_file(fixture("good")));
      lvo::host::ParamValues params;
      params.set_double("gain", 1.0);
      instance = std::make_unique<lvo::host::ProjectorInstance>(*registry.find(LVO_KIND_PROJECTOR, "fixture_good"), params);
    }  // the registry is gone; the instance alone keeps the library loaded
    EXPECT_EQ(read_file(log), "create\n");
  }
  ::unsetenv("LVO_FIXTURE_LOG");
  EXPECT_EQ(read_file(log), "create\ndestroy\nunload\n");
}
