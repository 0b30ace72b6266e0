// BriskDetector must find exactly cv::BRISK's keypoints (positions, sizes, scores, layers,
// order; angles are left to cv::BRISK::compute), on synthetic and real LiDAR images, so the
// brisk frontend's features, descriptors and matches are those of cv::BRISK.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "brisk_detection.hpp"
#include "default_params.hpp"
#include "descriptor_frontend.hpp"
#include "feature_detectors.hpp"
#include "frontend_params.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "lvo/scan_source.hpp"
#include "photon_projector.hpp"
#include "projector_params.hpp"
#include "range_projector.hpp"
#include "support/test_data.hpp"
#include "synthetic_scene.hpp"
#include "wrap_padding.hpp"

namespace {

using namespace lvo::image;

cv::Ptr<cv::BRISK> cv_brisk(const BriskConfig& c) {
  return cv::BRISK::create(c.threshold, c.n_octaves, static_cast<float>(c.pattern_scale));
}

void expect_same(const std::vector<cv::KeyPoint>& got, const std::vector<cv::KeyPoint>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].pt, want[i].pt) << i;
    ASSERT_EQ(got[i].response, want[i].response) << i;
    ASSERT_EQ(got[i].size, want[i].size) << i;
    ASSERT_EQ(got[i].octave, want[i].octave) << i;
    ASSERT_EQ(got[i].class_id, want[i].class_id) << i;
  }
}

// The frame as the brisk frontend detects on it: wrap-padded, mask eroded by 1 pixel.
PaddedFrame padded_for_brisk(const FrameImage& frame, const BriskConfig& c) {
  const int band = brisk_band_px(c);
  return pad_for_wrap(frame.image, erode_mask_wrapped(frame.mask, 1), band, band);
}

// Detection as cv::BRISK, and the description (make_brisk's) as cv::BRISK's.
void expect_cv_brisk_keypoints(const PaddedFrame& f, const BriskConfig& c, size_t min_keypoints) {
  std::vector<cv::KeyPoint> want, got;
  cv_brisk(c)->detect(f.image, want, f.pick_mask);
  BriskDetector detector(c);
  detector.detect(f.image, f.pick_mask, got);
  EXPECT_GE(want.size(), min_keypoints);
  expect_same(got, want);
  detector.detect(f.image, f.pick_mask, got);  // buffers reused: the same again
  expect_same(got, want);

  std::vector<cv::KeyPoint> described = got, cv_described = want;
  cv::Mat descriptors, cv_descriptors;
  make_brisk(c)->compute(f.image, described, descriptors);
  cv_brisk(c)->compute(f.image, cv_described, cv_descriptors);
  ASSERT_EQ(described.size(), cv_described.size());
  for (size_t i = 0; i < described.size(); ++i) ASSERT_EQ(described[i].angle, cv_described[i].angle) << i;
  ASSERT_EQ(descriptors.size(), cv_descriptors.size());
  EXPECT_EQ(cv::norm(descriptors, cv_descriptors, cv::NORM_HAMMING), 0.0);
}

// AGAST at threshold t finds exactly the pixels whose score is >= t, with that score as the
// response: over all t this pins every pixel's score. Only pixels at least `border_px` inside
// are compared (cv::BRISK ignores AGAST 5-8 scores within 2 pixels of the border).
void expect_scores_of_agast(cv::AgastFeatureDetector::DetectorType type, void (*scores_of)(const cv::Mat&, cv::Mat&),
                            int border_px) {
  lvo::test::SyntheticScene scene({160, 48, 40.0, 3});
  cv::Mat image = scene.render(0.3, 0.1, 6.0, 11);
  cv::Mat noise(image.size(), CV_8UC1);
  cv::randu(noise, 0, 256);
  noise(cv::Rect(0, 0, 40, 48)).copyTo(image(cv::Rect(0, 0, 40, 48)));  // every score occurs
  cv::Mat scores;
  scores_of(image, scores);
  const cv::Rect inside(border_px, border_px, image.cols - 2 * border_px, image.rows - 2 * border_px);
  double max_score = 0;
  cv::minMaxLoc(scores, nullptr, &max_score);
  EXPECT_GT(max_score, 100);
  EXPECT_EQ(cv::countNonZero(scores) - cv::countNonZero(scores(inside)), 0) << "scores on the border";
  for (int t = 1; t <= 254; ++t) {
    std::vector<cv::KeyPoint> corners;
    cv::AgastFeatureDetector::create(t, false, type)->detect(image, corners);
    cv::Mat found = cv::Mat::zeros(image.size(), CV_8UC1);
    for (const cv::KeyPoint& k : corners) {
      const cv::Point p(static_cast<int>(k.pt.x), static_cast<int>(k.pt.y));
      if (!inside.contains(p)) continue;
      ASSERT_EQ(k.response, scores.at<uchar>(p)) << "t " << t << " at " << p;
      found.at<uchar>(p) = 255;
    }
    cv::Mat expected;
    cv::threshold(scores, expected, t - 1, 255, cv::THRESH_BINARY);
    ASSERT_EQ(cv::countNonZero(found(inside) != expected(inside)), 0) << "t " << t;
    if (corners.empty()) break;
  }
}

TEST(BriskDetection, OastScoreIsTheLargestThresholdAtWhichAgastFindsTheCorner) {
  expect_scores_of_agast(cv::AgastFeatureDetector::OAST_9_16, oast_9_16_scores, 3);
}

TEST(BriskDetection, Agast58ScoreIsTheLargestThresholdAtWhichAgastFindsTheCorner) {
  expect_scores_of_agast(cv::AgastFeatureDetector::AGAST_5_8, agast_5_8_scores, 2);
}

TEST(BriskDetection, BorderIsTheOneCvBriskComputeApplies) {
  // For keypoints of every pattern scale, cv::BRISK::compute keeps exactly those at least
  // brisk_border_px from each edge.
  const cv::Mat image(200, 300, CV_8UC1, cv::Scalar(90));
  for (const BriskConfig c : {BriskConfig{}, BriskConfig{20, 3, 1.7}, BriskConfig{20, 3, 0.6}}) {
    const cv::Ptr<cv::BRISK> brisk = cv_brisk(c);
    for (float size = 7.2f; size < 240.0f; size *= 1.031f) {
      const int border = brisk_border_px(c, size);
      ASSERT_GT(border, 0);
      std::vector<cv::KeyPoint> kps;
      for (float d : {-0.5f, -0.01f, 0.0f, 0.5f}) {
        const float p = static_cast<float>(border) + d;
        kps.emplace_back(p, 100.0f, size);
        kps.emplace_back(150.0f, p, size);
        kps.emplace_back(300.0f - p - 0.01f, 100.0f, size);
        kps.emplace_back(300.0f - p, 100.0f, size);
        kps.emplace_back(150.0f, 200.0f - p, size);
      }
      size_t inside = 0;
      for (const cv::KeyPoint& k : kps)
        inside += k.pt.x >= border && k.pt.y >= border && k.pt.x < 300.0f - border && k.pt.y < 200.0f - border;
      if (2 * border >= 200) break;
      cv::Mat descriptors;
      brisk->compute(image, kps, descriptors);
      ASSERT_EQ(kps.size(), inside) << "size " << size << " border " << border;
    }
  }
}

struct Case {
  BriskConfig brisk;
  double dropout;
  double noise;
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << "threshold " << c.brisk.threshold << ", octaves " << c.brisk.n_octaves << ", pattern " << c.brisk.pattern_scale
      << ", dropout " << c.dropout << ", noise " << c.noise;
}

class BriskDetection : public ::testing::TestWithParam<Case> {};

TEST_P(BriskDetection, FindsExactlyTheKeypointsOfCvBriskOnAPaddedMaskedFrame) {
  const Case& c = GetParam();
  lvo::test::SyntheticScene scene({1024, 128, 5.0, 21});
  FrameImage frame = lvo::test::make_frame(1, scene.render(0.3, 0.2, c.noise, 5));
  lvo::test::add_dropouts(frame, c.dropout, 9);
  const PaddedFrame padded = padded_for_brisk(frame, c.brisk);
  expect_cv_brisk_keypoints(padded, c.brisk, 100);
  // Without a mask too.
  std::vector<cv::KeyPoint> want, got;
  cv_brisk(c.brisk)->detect(padded.image, want);
  BriskDetector(c.brisk).detect(padded.image, cv::Mat(), got);
  expect_same(got, want);
}

INSTANTIATE_TEST_SUITE_P(Configs, BriskDetection,
                         ::testing::Values(Case{BriskConfig{}, 0.0, 2.0}, Case{BriskConfig{}, 0.05, 5.0},
                                           Case{BriskConfig{5, 1, 1.0}, 0.02, 3.0},
                                           Case{BriskConfig{20, 0, 1.0}, 0.02, 5.0},
                                           Case{BriskConfig{10, 2, 1.0}, 0.02, 5.0},
                                           Case{BriskConfig{30, 3, 1.3}, 0.0, 8.0},
                                           Case{BriskConfig{12, 4, 0.7}, 0.01, 4.0}));

TEST(BriskDetection, NoiseImagesFullOfTiesGiveCvBrisksKeypoints) {
  // Quantised noise makes equal neighbouring scores common: the tie rules and the replayed
  // score cache decide many keypoints here.
  std::mt19937 rng(3);
  for (int levels : {2, 3, 5, 256}) {
    cv::Mat image(96, 200, CV_8UC1);
    std::uniform_int_distribution<int> value(0, levels - 1);
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x) image.at<uchar>(y, x) = static_cast<uchar>(value(rng) * 255 / (levels - 1));
    cv::GaussianBlur(image, image, cv::Size(3, 3), levels == 256 ? 1.0 : 0.0);
    for (const BriskConfig c : {BriskConfig{}, BriskConfig{20, 0, 1.0}, BriskConfig{40, 2, 1.0}}) {
      std::vector<cv::KeyPoint> want, got;
      cv_brisk(c)->detect(image, want);
      BriskDetector(c).detect(image, cv::Mat(), got);
      EXPECT_GT(want.size(), 10u) << levels;
      expect_same(got, want);
    }
  }
}

// ---- real Ouster scans ----

lvo::LidarScan first_scan(const std::filesystem::path& data, const char* pcap, const char* json) {
  lvo::SourceOptions options;
  options.metadata_path = (data / json).string();
  auto source = lvo::open_scan_source((data / pcap).string(), options);
  auto scan = source->next();
  if (!scan) throw std::runtime_error(std::string("no scan in ") + pcap);
  return std::move(*scan);
}

FrameImage photon_frame(const lvo::LidarScan& scan, PhotonChannel channel) {
  lvo::test::DefaultParams p(photon_projector_param_specs(channel));
  PhotonProjector projector = make_photon_projector(p.params(), channel);
  const ProjectedImage& out = projector.project(lvo::make_scan_view(scan));
  return lvo::test::make_frame(1, out.image.clone(), out.mask.clone());
}

FrameImage range_frame(const lvo::LidarScan& scan) {
  lvo::test::DefaultParams p(range_projector_param_specs());
  RangeProjector projector = make_range_projector(p.params());
  const ProjectedImage& out = projector.project(lvo::make_scan_view(scan));
  return lvo::test::make_frame(1, out.image.clone(), out.mask.clone());
}

TEST(BriskDetectionRealData, FindsExactlyCvBrisksKeypointsOnRealOusterImages) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const lvo::LidarScan os2 = first_scan(data, "pcaps/OS-2-128-U1_v2.3.0_1024x10.pcap", "pcaps/OS-2-128-U1_v2.3.0_1024x10.json");
  const lvo::LidarScan os1 = first_scan(data, "pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap", "pcaps/OS-1-128_v2.3.0_1024x10.json");
  const std::vector<std::pair<const char*, FrameImage>> frames = {
      {"OS-2 intensity", photon_frame(os2, PhotonChannel::kSignal)},
      {"OS-2 ambient", photon_frame(os2, PhotonChannel::kNearIr)},
      {"OS-2 range", range_frame(os2)},
      {"OS-1 ambient", photon_frame(os1, PhotonChannel::kNearIr)},
      {"OS-1 reflectivity", photon_frame(os1, PhotonChannel::kReflectivity)},
      {"OS-1 range", range_frame(os1)}};
  for (const auto& [name, frame] : frames) {
    for (const BriskConfig c : {BriskConfig{}, BriskConfig{10, 2, 1.0}}) {
      SCOPED_TRACE(name);
      expect_cv_brisk_keypoints(padded_for_brisk(frame, c), c, 200);
    }
  }
}

TEST(BriskDetectionRealData, BriskFrontendFeaturesAreThoseOfCvBrisk) {
  // The frontend as the plugin builds it against one built on plain cv::BRISK: same features
  // and descriptors, frame by frame.
  LVO_REQUIRE_OUSTER_DATA(data);
  const lvo::LidarScan os2 = first_scan(data, "pcaps/OS-2-128-U1_v2.3.0_1024x10.pcap", "pcaps/OS-2-128-U1_v2.3.0_1024x10.json");
  const FrameImage frame = photon_frame(os2, PhotonChannel::kSignal);
  lvo::test::DefaultParams p(brisk_param_specs());
  DescriptorFrontend frontend = make_brisk_frontend(p.params());
  const BriskConfig c = brisk_config(p.params());
  DescriptorFrontend reference(cv_brisk(c), brisk_band_px(c), descriptor_frontend_config(p.params()));
  const FeatureSet got = frontend.detect_and_describe(frame), want = reference.detect_and_describe(frame);
  EXPECT_GE(want.keypoints.size(), 900u);
  ASSERT_EQ(got.keypoints.size(), want.keypoints.size());
  for (size_t i = 0; i < got.keypoints.size(); ++i) {
    ASSERT_EQ(got.keypoints[i].pt, want.keypoints[i].pt) << i;
    ASSERT_EQ(got.keypoints[i].angle, want.keypoints[i].angle) << i;
  }
  EXPECT_EQ(cv::norm(got.descriptors, want.descriptors, cv::NORM_HAMMING), 0.0);
}

}  // namespace
