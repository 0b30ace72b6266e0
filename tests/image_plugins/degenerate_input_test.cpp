// Every frontend on inputs at the edge of the contract: nothing to see, tiny, huge, repeated,
// mismatched. Zero matches is a fine answer; a crash or a wrong exception is not.
#include <gtest/gtest.h>

#include <functional>

#include "default_params.hpp"
#include "frontend_params.hpp"
#include "synthetic_scene.hpp"

namespace {

using namespace lvo::image;
using lvo::test::make_frame;

// The three frontends behind one call signature.
struct AnyFrontend {
  std::function<const std::vector<PixelMatch>&(const FrameImage&, const FrameImage&)> match;
  std::function<void()> reset;
};

struct Maker {
  const char* name;
  std::function<AnyFrontend()> make;
};

void PrintTo(const Maker& m, std::ostream* os) { *os << m.name; }

template <class T>
AnyFrontend wrap(std::shared_ptr<T> impl) {
  return {[impl](const FrameImage& a, const FrameImage& b) -> const std::vector<PixelMatch>& { return impl->match(a, b); },
          [impl] { impl->reset(); }};
}

AnyFrontend orb() {
  lvo::test::DefaultParams p(orb_param_specs());
  return wrap(std::make_shared<DescriptorFrontend>(make_orb_frontend(p.params())));
}
AnyFrontend brisk() {
  lvo::test::DefaultParams p(brisk_param_specs());
  return wrap(std::make_shared<DescriptorFrontend>(make_brisk_frontend(p.params())));
}
AnyFrontend klt() {
  lvo::test::DefaultParams p(klt_param_specs());
  return wrap(std::make_shared<KltTracker>(make_klt_tracker(p.params())));
}

class DegenerateInput : public ::testing::TestWithParam<Maker> {};

TEST_P(DegenerateInput, EmptyImages) {
  AnyFrontend f = GetParam().make();
  const cv::Mat empty(0, 0, CV_8UC1);
  EXPECT_TRUE(f.match(make_frame(1, empty), make_frame(2, empty)).empty());
  EXPECT_TRUE(f.match(make_frame(2, empty), make_frame(3, empty)).empty());
}

TEST_P(DegenerateInput, TinyAndThinImages) {
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(2, 2), cv::Size(1, 128), cv::Size(1024, 1), cv::Size(5, 3)}) {
    AnyFrontend f = GetParam().make();
    cv::Mat a(size, CV_8UC1), b(size, CV_8UC1);
    cv::randu(a, 0, 255);
    cv::randu(b, 0, 255);
    EXPECT_NO_THROW(f.match(make_frame(1, a), make_frame(2, b))) << size;
    EXPECT_NO_THROW(f.match(make_frame(2, b), make_frame(3, a))) << size;
  }
}

TEST_P(DegenerateInput, NothingValidOrNothingToSee) {
  AnyFrontend f = GetParam().make();
  lvo::test::SyntheticScene scene({256, 32, 5.0, 4});
  const cv::Mat none = cv::Mat::zeros(32, 256, CV_8UC1);
  EXPECT_TRUE(f.match(make_frame(1, scene.render(0, 0), none), make_frame(2, scene.render(1, 0), none)).empty());
  const cv::Mat flat(32, 256, CV_8UC1, cv::Scalar(128));
  EXPECT_TRUE(f.match(make_frame(3, flat), make_frame(4, flat)).empty());
  // Valid again afterwards: the frontend recovers.
  EXPECT_FALSE(f.match(make_frame(5, scene.render(0, 0, 1.0, 5)), make_frame(6, scene.render(1, 0, 1.0, 6))).empty());
}

TEST_P(DegenerateInput, SixteenBeamsAndAHugeImage) {
  AnyFrontend f = GetParam().make();
  lvo::test::SyntheticScene os16({1024, 16, 5.0, 8});  // OS1-16: fewer rows than a KLT window
  EXPECT_FALSE(f.match(make_frame(1, os16.render(0, 0, 1.0, 1)), make_frame(2, os16.render(1, 0, 1.0, 2))).empty());
  lvo::test::SyntheticScene huge({4096, 512, 5.0, 9});
  const auto& m = f.match(make_frame(3, huge.render(0, 0, 1.0, 3)), make_frame(4, huge.render(3, 1, 1.0, 4)));
  EXPECT_GT(lvo::test::displacement_stats(m, 3.0, 1.0, 1.0, 4096).fraction(), 0.9);
}

TEST_P(DegenerateInput, RepeatedCallsSameFrameAndReset) {
  AnyFrontend f = GetParam().make();
  lvo::test::SyntheticScene scene({512, 64, 5.0, 6});
  const auto a = make_frame(1, scene.render(0, 0, 1.0, 1)), b = make_frame(2, scene.render(2, 0, 1.0, 2));
  const size_t first = f.match(a, b).size();
  for (int i = 0; i < 3; ++i) EXPECT_NO_THROW(f.match(a, b));  // the same pair again (KLT: restarts on a)
  EXPECT_GT(f.match(a, b).size(), first / 2);
  const auto& same = f.match(b, b);  // prev == cur
  EXPECT_GT(lvo::test::displacement_stats(same, 0.0, 0.0, 0.1, 512).fraction(), 0.99);
  f.reset();
  f.reset();
  EXPECT_EQ(f.match(a, b).size(), first);  // after reset: exactly like a fresh instance
}

TEST_P(DegenerateInput, SizeMismatchIsAContractViolation) {
  AnyFrontend f = GetParam().make();
  EXPECT_THROW(f.match(make_frame(1, cv::Mat(32, 256, CV_8UC1, cv::Scalar(1))), make_frame(2, cv::Mat(32, 255, CV_8UC1))),
               lvo::sdk::InvalidInput);
}

INSTANTIATE_TEST_SUITE_P(Frontends, DegenerateInput,
                         ::testing::Values(Maker{"orb", orb}, Maker{"brisk", brisk}, Maker{"klt", klt}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
