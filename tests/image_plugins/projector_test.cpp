// The projector algorithms: beam uniformity, range/tone mapping, and the projectors end to end on
// synthetic lvo_scan_views (layout, mask, missing channels, state across frames).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "beam_uniformity.hpp"
#include "default_params.hpp"
#include "projector_params.hpp"
#include "range_mapping.hpp"
#include "synthetic_scene.hpp"
#include "tone_mapping.hpp"

namespace {

using namespace lvo::image;
using lvo::test::DefaultParams;
using lvo::test::ScanBuffers;

// Rows that differ only by per-beam offsets on top of one column profile.
cv::Mat striped_image(const std::vector<double>& offsets, int width) {
  cv::Mat m(static_cast<int>(offsets.size()), width, CV_32FC1);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < width; ++c)
      m.at<float>(r, c) = static_cast<float>(200.0 + 50.0 * std::sin(c * 0.05) + offsets[static_cast<size_t>(r)]);
  return m;
}

TEST(BeamUniformity, RecoversPerBeamOffsetsUpToATrend) {
  std::vector<double> offsets = {0, 30, 5, 22, 0, 41, 3, 17, 9, 26};
  const std::vector<double> dc = compute_dark_count(striped_image(offsets, 300));
  ASSERT_EQ(dc.size(), offsets.size());
  // dc = offsets - best line - min: check offsets - dc is a straight line.
  std::vector<double> diff;
  for (size_t i = 0; i < dc.size(); ++i) diff.push_back(offsets[i] - dc[i]);
  for (size_t i = 2; i < diff.size(); ++i) EXPECT_NEAR(diff[i] - diff[i - 1], diff[1] - diff[0], 1e-3) << i;
  EXPECT_NEAR(*std::min_element(dc.begin(), dc.end()), 0.0, 1e-9);
}

TEST(BeamUniformity, IgnoresColumnsWithoutDataAndDampsUpdates) {
  // Symmetric offsets have no least-squares trend, so the dark count is the offsets minus their min.
  std::vector<double> a = {0, 20, 0, 0, 20, 0}, b = {0, 0, 0, 0, 0, 0};
  cv::Mat img_a = striped_image(a, 100);
  img_a.colRange(50, 100).setTo(0.0f);  // outside the azimuth window: must not dilute the medians
  EXPECT_NEAR(compute_dark_count(img_a)[1] - compute_dark_count(img_a)[0], 20.0, 1e-3);

  BeamUniformityCorrector buc;  // damping 0.92, update every 8 frames
  cv::Mat frame = striped_image(a, 100);
  buc.apply(frame);
  const std::vector<double> first = buc.dark_count();
  EXPECT_NEAR(frame.at<float>(1, 10), frame.at<float>(0, 10), 1e-3);  // stripes gone
  for (int i = 1; i < 8; ++i) {
    frame = striped_image(b, 100);
    buc.apply(frame);
    EXPECT_EQ(buc.dark_count(), first) << "frame " << i << " is not an update frame";
  }
  frame = striped_image(b, 100);
  buc.apply(frame);  // frame 8: dc = 0.92 dc + 0.08 * 0
  for (size_t i = 0; i < first.size(); ++i) EXPECT_NEAR(buc.dark_count()[i], 0.92 * first[i], 1e-9);
  buc.reset();
  EXPECT_TRUE(buc.dark_count().empty());
}

TEST(RangeMapping, LogAndInverseCurvesAndTheirMask) {
  const float ranges[6] = {1.0f, 10.0f, 100.0f, 0.0f, 0.5f, 200.0f};
  cv::Mat mask(1, 6, CV_8UC1, cv::Scalar(255));
  RangeMappingConfig c{RangeCurve::kLog, 1.0, 100.0};
  cv::Mat log_img = map_range(ranges, 1, 6, c, mask);
  EXPECT_NEAR(log_img.at<float>(0, 0), 0.0, 1e-6);
  EXPECT_NEAR(log_img.at<float>(0, 1), 0.5, 1e-6);  // geometric mean of min and max
  EXPECT_NEAR(log_img.at<float>(0, 2), 1.0, 1e-6);
  EXPECT_NEAR(log_img.at<float>(0, 3), 1.0, 1e-6);  // no return: continues the far background
  EXPECT_NEAR(log_img.at<float>(0, 5), 1.0, 1e-6);  // clamped
  const std::vector<uint8_t> expected_mask = {255, 255, 255, 0, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(mask.at<uint8_t>(0, i), expected_mask[static_cast<size_t>(i)]) << i;

  cv::Mat mask2(1, 6, CV_8UC1, cv::Scalar(255));
  c.curve = RangeCurve::kInverse;
  cv::Mat inv = map_range(ranges, 1, 6, c, mask2);
  EXPECT_NEAR(inv.at<float>(0, 0), 1.0, 1e-6);
  EXPECT_NEAR(inv.at<float>(0, 1), (0.1 - 0.01) / (1.0 - 0.01), 1e-6);
  EXPECT_NEAR(inv.at<float>(0, 2), 0.0, 1e-6);
  EXPECT_NEAR(inv.at<float>(0, 3), 0.0, 1e-6);
  EXPECT_THROW(parse_range_curve("linear"), std::invalid_argument);
}

TEST(ToneMapping, GammaAndQuantisation) {
  cv::Mat unit = (cv::Mat_<float>(1, 4) << 0.0f, 0.25f, 1.0f, 2.0f);
  cv::Mat u8 = tone_map_to_u8(unit, ToneConfig{0.5, false, 2.0, 32});
  EXPECT_EQ(u8.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(u8.at<uint8_t>(0, 1), 128);  // sqrt(0.25) * 255 = 127.5
  EXPECT_EQ(u8.at<uint8_t>(0, 2), 255);
  EXPECT_EQ(u8.at<uint8_t>(0, 3), 255);
  cv::Mat linear = tone_map_to_u8(unit, ToneConfig{1.0, false, 2.0, 32});
  EXPECT_EQ(linear.at<uint8_t>(0, 1), 64);
}

TEST(ToneMapping, ClaheIsContinuousAcrossTheSeam) {
  // Rotating the input by whole tiles must rotate the output: the seam is not special.
  lvo::test::SyntheticScene scene({256, 64, 5.0, 3});
  cv::Mat img = scene.render(0, 0);
  img.colRange(0, 128) /= 3;  // very different statistics on the two sides of the seam
  cv::Mat rotated;
  cv::hconcat(img.colRange(32, 256), img.colRange(0, 32), rotated);
  const cv::Mat out = clahe_wrapped(img, 2.0, 32);
  const cv::Mat out_rotated = clahe_wrapped(rotated, 2.0, 32);
  cv::Mat expected;
  cv::hconcat(out.colRange(32, 256), out.colRange(0, 32), expected);
  EXPECT_EQ(cv::norm(expected, out_rotated, cv::NORM_INF), 0.0);
}

TEST(Projectors, OutputIsTheScanGridWithValidReturnsAsMask) {
  cv::Mat img(16, 64, CV_8UC1, cv::Scalar(20));
  img.at<uint8_t>(3, 50) = 250;  // one bright pixel at row 3, column 50
  ScanBuffers scan = lvo::test::make_scan(img);
  scan.valid[static_cast<size_t>(5 * 64 + 7)] = 0;
  for (PhotonChannel ch : {PhotonChannel::kSignal, PhotonChannel::kNearIr, PhotonChannel::kReflectivity}) {
    DefaultParams p(photon_projector_param_specs(ch));
    PhotonProjector projector = make_photon_projector(p.params(), ch);
    const ProjectedImage& out = projector.project(scan.view());
    ASSERT_EQ(out.image.rows, 16);
    ASSERT_EQ(out.image.cols, 64);
    ASSERT_EQ(out.image.type(), CV_8UC1);
    ASSERT_EQ(out.mask.type(), CV_8UC1);
    cv::Point brightest;
    cv::minMaxLoc(out.image, nullptr, nullptr, nullptr, &brightest);
    EXPECT_EQ(brightest, cv::Point(50, 3)) << projector_name(ch);
    EXPECT_EQ(out.mask.at<uint8_t>(5, 7), 0);
    EXPECT_EQ(cv::countNonZero(out.mask), 16 * 64 - 1);
  }
}

TEST(Projectors, MissingSignalNamesTheProfileAndTheAlternatives) {
  ScanBuffers scan = lvo::test::make_scan(cv::Mat(8, 32, CV_8UC1, cv::Scalar(10)));
  scan.signal.clear();
  scan.udp_profile = "RNG15_RFL8_NIR8";
  DefaultParams p(photon_projector_param_specs(PhotonChannel::kSignal));
  PhotonProjector intensity = make_photon_projector(p.params(), PhotonChannel::kSignal);
  try {
    intensity.project(scan.view());
    FAIL() << "expected MissingChannel";
  } catch (const lvo::sdk::MissingChannel& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.status(), LVO_ERROR_MISSING_CHANNEL);
    EXPECT_NE(msg.find("RNG15_RFL8_NIR8"), std::string::npos) << msg;
    EXPECT_NE(msg.find("signal"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'reflectivity'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'ambient'"), std::string::npos) << msg;
  }
  scan.near_ir.clear();
  DefaultParams pa(photon_projector_param_specs(PhotonChannel::kNearIr));
  PhotonProjector ambient = make_photon_projector(pa.params(), PhotonChannel::kNearIr);
  EXPECT_THROW(ambient.project(scan.view()), lvo::sdk::MissingChannel);
  scan.range_m.clear();
  DefaultParams pr(range_projector_param_specs());
  RangeProjector range = make_range_projector(pr.params());
  EXPECT_THROW(range.project(scan.view()), lvo::sdk::MissingChannel);
  // Reflectivity is still there: that projector works on the same scan.
  scan.valid.clear();
  DefaultParams pf(photon_projector_param_specs(PhotonChannel::kReflectivity));
  PhotonProjector reflectivity = make_photon_projector(pf.params(), PhotonChannel::kReflectivity);
  EXPECT_NO_THROW(reflectivity.project(scan.view()));
}

TEST(Projectors, ResetClearsTheExposureState) {
  lvo::test::SyntheticScene scene({128, 32, 5.0, 5});
  const cv::Mat base = scene.render(0, 0);
  const ScanBuffers dark = lvo::test::make_scan(base, 1.0), bright = lvo::test::make_scan(base, 8.0);
  DefaultParams p(photon_projector_param_specs(PhotonChannel::kSignal));
  PhotonProjector used = make_photon_projector(p.params(), PhotonChannel::kSignal);
  PhotonProjector fresh = make_photon_projector(p.params(), PhotonChannel::kSignal);
  used.project(dark.view());
  const cv::Mat damped = used.project(bright.view()).image.clone();  // remembers the dark frame
  const cv::Mat first = fresh.project(bright.view()).image.clone();
  EXPECT_GT(cv::norm(damped, first, cv::NORM_INF), 10.0);
  used.reset();
  EXPECT_EQ(cv::norm(used.project(bright.view()).image, first, cv::NORM_INF), 0.0);
}

TEST(Projectors, AmbientRemovesBeamStripes) {
  cv::Mat texture(32, 256, CV_8UC1);
  for (int c = 0; c < 256; ++c) texture.col(c).setTo(60 + 40 * std::sin(c * 0.1));
  ScanBuffers scan = lvo::test::make_scan(texture, 4.0);
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 256; ++c) scan.near_ir[static_cast<size_t>(r * 256 + c)] += static_cast<uint16_t>((r % 3) * 40);
  DefaultParams on(photon_projector_param_specs(PhotonChannel::kNearIr));
  DefaultParams off(photon_projector_param_specs(PhotonChannel::kNearIr), {{"beam_uniformity", 0}});
  PhotonProjector with_buc = make_photon_projector(on.params(), PhotonChannel::kNearIr);
  PhotonProjector without = make_photon_projector(off.params(), PhotonChannel::kNearIr);
  auto stripe_energy = [](const cv::Mat& img) {
    cv::Mat rows;
    cv::reduce(img, rows, 1, cv::REDUCE_AVG, CV_64F);
    double e = 0;
    for (int r = 1; r < rows.rows; ++r) e += std::abs(rows.at<double>(r) - rows.at<double>(r - 1));
    return e;
  };
  const double striped = stripe_energy(without.project(scan.view()).image);
  EXPECT_GT(striped, 100.0);
  EXPECT_LT(stripe_energy(with_buc.project(scan.view()).image), 0.1 * striped);
}

TEST(Projectors, RangeImageFollowsTheCurveAndMasksOutOfRange) {
  ScanBuffers scan = lvo::test::make_scan(cv::Mat(4, 8, CV_8UC1, cv::Scalar(1)));
  scan.range_m = {0.5f, 100.0f, 7.0710678f, 0.1f, 150.0f, 0.0f, 3.0f, 30.0f};
  scan.range_m.resize(32, 10.0f);
  DefaultParams p(range_projector_param_specs());  // log, 0.5 .. 100 m
  RangeProjector projector = make_range_projector(p.params());
  const ProjectedImage& out = projector.project(scan.view());
  EXPECT_EQ(out.image.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(out.image.at<uint8_t>(0, 1), 255);
  EXPECT_EQ(out.mask.at<uint8_t>(0, 3), 0);  // closer than min_range_m
  EXPECT_EQ(out.mask.at<uint8_t>(0, 4), 0);  // farther than max_range_m
  EXPECT_NE(out.mask.at<uint8_t>(0, 6), 0);
  EXPECT_LT(out.image.at<uint8_t>(0, 6), out.image.at<uint8_t>(0, 7));  // log: far is brighter
}

TEST(Projectors, EmptyScansAndBadViews) {
  DefaultParams p(photon_projector_param_specs(PhotonChannel::kSignal));
  PhotonProjector projector = make_photon_projector(p.params(), PhotonChannel::kSignal);
  lvo_scan_view empty{};
  empty.struct_size = sizeof(lvo_scan_view);
  const ProjectedImage& out = projector.project(empty);  // no channel pointers needed for 0 x 0
  EXPECT_TRUE(out.image.empty());
  lvo_scan_view negative = empty;
  negative.height = -1;
  EXPECT_THROW(projector.project(negative), lvo::sdk::InvalidInput);
  ScanBuffers one = lvo::test::make_scan(cv::Mat(1, 1, CV_8UC1, cv::Scalar(9)));
  EXPECT_EQ(projector.project(one.view()).image.size(), cv::Size(1, 1));
}

TEST(ProjectorParams, SchemasAreDocumentedBoundedAndNamedAfterTheirUnits) {
  std::vector<std::vector<lvo::sdk::ParamSpec>> all = {photon_projector_param_specs(PhotonChannel::kSignal),
                                                       photon_projector_param_specs(PhotonChannel::kNearIr),
                                                       photon_projector_param_specs(PhotonChannel::kReflectivity),
                                                       range_projector_param_specs()};
  const std::map<std::string, std::string> suffix = {{"px", "_px"}, {"m", "_m"}, {"%", "_percent"}, {"frames", "_frames"}};
  for (const auto& specs : all) {
    for (const auto& s : specs) {
      EXPECT_FALSE(s.doc.empty()) << s.name;
      if (s.type == LVO_PARAM_INT || s.type == LVO_PARAM_DOUBLE) {
        EXPECT_TRUE(std::isfinite(s.min_value) && std::isfinite(s.max_value)) << s.name;
        EXPECT_GE(s.default_number, s.min_value) << s.name;
        EXPECT_LE(s.default_number, s.max_value) << s.name;
      }
      if (auto it = suffix.find(s.unit); it != suffix.end()) {
        EXPECT_TRUE(s.name.ends_with(it->second)) << s.name << " [" << s.unit << "]";
      }
    }
  }
  DefaultParams bad(range_projector_param_specs(), {{"min_range_m", 50.0}, {"max_range_m", 10.0}});
  EXPECT_THROW(make_range_projector(bad.params()), lvo::sdk::BadParameter);
}

}  // namespace
