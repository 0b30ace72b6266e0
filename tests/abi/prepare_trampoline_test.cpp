// The SDK wrapper's ABI 1.1 frontend entry prepare(): present in every FeatureFrontend's table,
// forwarding to the class, and never writing last_error (it may run concurrently with match(),
// which owns it): a failure only leaves the frame unprepared.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "lvo/sdk/plugin.hpp"

namespace {

class CountingFrontend final : public lvo::sdk::FeatureFrontend {
 public:
  static constexpr const char* kName = "counting";
  static constexpr const char* kVersion = "0.0.1";
  static constexpr const char* kDescription = "prepare() test frontend";
  static std::vector<lvo::sdk::ParamSpec> parameters() { return {}; }
  explicit CountingFrontend(const lvo::sdk::Params&) {}
  void match(const lvo_frame_view&, const lvo_frame_view&, const lvo_motion_hint*, lvo_correspondences_2d_out&) override {
    throw lvo::sdk::InsufficientData("match failed on purpose");
  }
  void prepare(const lvo_frame_view& frame) override {
    if (frame.frame_id == 13) throw std::runtime_error("prepare failed on purpose");
    last_prepared = frame.frame_id;
  }
  uint64_t last_prepared = 0;
};

class PlainFrontend final : public lvo::sdk::FeatureFrontend {  // no prepare(): the default
 public:
  static constexpr const char* kName = "plain";
  static constexpr const char* kVersion = "0.0.1";
  static constexpr const char* kDescription = "frontend without prepare()";
  static std::vector<lvo::sdk::ParamSpec> parameters() { return {}; }
  explicit PlainFrontend(const lvo::sdk::Params&) {}
  void match(const lvo_frame_view&, const lvo_frame_view&, const lvo_motion_hint*, lvo_correspondences_2d_out&) override {}
};

template <class T>
lvo_instance create() {
  lvo_instance instance{};
  instance.struct_size = sizeof(lvo_instance);
  char error[256] = {0};
  EXPECT_EQ(lvo::sdk::describe<T>()->create(nullptr, 0, &instance, error, sizeof(error)), LVO_OK) << error;
  return instance;
}

const lvo_frontend_vtable& table(const lvo_instance& i) { return *static_cast<const lvo_frontend_vtable*>(i.vtable); }

lvo_frame_view frame(uint64_t id) {
  lvo_frame_view f{};
  f.struct_size = sizeof(lvo_frame_view);
  f.frame_id = id;
  return f;
}

TEST(PrepareTrampoline, IsInTheTableAndForwardsToTheClass) {
  const lvo_instance i = create<CountingFrontend>();
  const lvo_frontend_vtable& vt = table(i);
  ASSERT_TRUE(LVO_HAS_FIELD(&vt.base, lvo_frontend_vtable, prepare));
  ASSERT_NE(vt.prepare, nullptr);
  const lvo_frame_view f = frame(7);
  EXPECT_EQ(vt.prepare(i.self, &f), LVO_OK);
  EXPECT_EQ(static_cast<CountingFrontend*>(i.self)->last_prepared, 7u);
  EXPECT_EQ(vt.prepare(i.self, nullptr), LVO_ERROR_INVALID_INPUT);
  vt.base.destroy(i.self);
}

TEST(PrepareTrampoline, AFailureIsNotReportedAndLeavesMatchsErrorAlone) {
  const lvo_instance i = create<CountingFrontend>();
  const lvo_frontend_vtable& vt = table(i);
  const lvo_frame_view a = frame(1), b = frame(2), unlucky = frame(13);
  lvo_correspondences_2d_out out{};
  out.struct_size = sizeof(out);
  EXPECT_EQ(vt.match(i.self, &a, &b, nullptr, &out), LVO_ERROR_INSUFFICIENT_DATA);
  EXPECT_EQ(vt.prepare(i.self, &unlucky), LVO_OK);
  EXPECT_EQ(std::string(vt.base.last_error(i.self)), "match failed on purpose");
  EXPECT_EQ(static_cast<CountingFrontend*>(i.self)->last_prepared, 0u);
  vt.base.destroy(i.self);
}

TEST(PrepareTrampoline, AFrontendWithoutPrepareGetsANoOp) {
  const lvo_instance i = create<PlainFrontend>();
  const lvo_frontend_vtable& vt = table(i);
  ASSERT_NE(vt.prepare, nullptr);
  const lvo_frame_view f = frame(3);
  EXPECT_EQ(vt.prepare(i.self, &f), LVO_OK);
  vt.base.destroy(i.self);
}

}  // namespace
