// Projectors and frontends on real Ouster recordings (skipped when the sample data is absent).
// Matches are checked in 3D: lifted with each scan's xyz and compared through the reference
// motion of the recording, which is independent of any 2D model of the image motion.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <Eigen/Core>
#include <Eigen/LU>

#include "default_params.hpp"
#include "frontend_params.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "lvo/scan_source.hpp"
#include "projector_params.hpp"
#include "support/test_data.hpp"
#include "synthetic_scene.hpp"
#include "wrap_padding.hpp"

namespace fs = std::filesystem;

namespace {

using namespace lvo::image;
using lvo::test::DefaultParams;

constexpr const char* kRecording = "pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap";  // RNG15_RFL8_NIR8, 3 scans
constexpr const char* kMetadata = "pcaps/OS-1-128_v2.3.0_1024x10.json";
constexpr const char* kPoses = "pcaps/OS-1-128_v2.3.0_1024x10_lb_n3_poses_kitti.txt";

std::vector<lvo::LidarScan> read_scans(const fs::path& data) {
  lvo::SourceOptions options;
  options.metadata_path = (data / kMetadata).string();
  auto source = lvo::open_scan_source((data / kRecording).string(), options);
  std::vector<lvo::LidarScan> scans;
  while (auto s = source->next()) scans.push_back(std::move(*s));
  return scans;
}

std::vector<Eigen::Matrix4d> read_poses(const fs::path& file) {
  std::vector<Eigen::Matrix4d> poses;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) ss >> T(r, c);
    poses.push_back(T);
  }
  return poses;
}

Eigen::Vector3d xyz_at(const lvo::LidarScan& scan, cv::Point2f p) {
  const cv::Point2f w = wrap_point(p, scan.width);
  const int col = std::clamp(cvRound(w.x), 0, scan.width - 1), row = std::clamp(cvRound(p.y), 0, scan.height - 1);
  const size_t i = 3 * (static_cast<size_t>(row) * static_cast<size_t>(scan.width) + static_cast<size_t>(col));
  return {scan.xyz_m[i], scan.xyz_m[i + 1], scan.xyz_m[i + 2]};
}

// Fraction of matches whose lifted points agree with the reference motion. Lifting takes the
// nearest pixel's xyz, so a correct match can be off by about a pixel's footprint at its range:
// tolerance = 0.1 m + 2 pixels' worth of angle (2 * 2 pi / W rad) times the range.
double fraction_consistent(const std::vector<PixelMatch>& matches, const lvo::LidarScan& prev, const lvo::LidarScan& cur,
                           const Eigen::Matrix4d& T_prev_cur) {
  if (matches.empty()) return 0.0;
  const double pixel_rad = 2.0 * M_PI / prev.width;
  size_t good = 0;
  for (const PixelMatch& m : matches) {
    const Eigen::Vector3d p = xyz_at(prev, m.prev), c = xyz_at(cur, m.cur);
    const double tol_m = 0.1 + 2.0 * pixel_rad * p.norm();
    good += (p - (T_prev_cur.topLeftCorner<3, 3>() * c + T_prev_cur.topRightCorner<3, 1>())).norm() < tol_m ? 1 : 0;
  }
  return static_cast<double>(good) / static_cast<double>(matches.size());
}

TEST(RealData, ProjectorsKeepTheScanGridAndReportTheMissingSignal) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto scans = read_scans(data);
  ASSERT_FALSE(scans.empty());
  const lvo::LidarScan& scan = scans[0];
  const lvo_scan_view view = lvo::make_scan_view(scan);
  const int valid = cv::countNonZero(cv::Mat(scan.height, scan.width, CV_8UC1, const_cast<uint8_t*>(scan.valid.data())));

  DefaultParams ps(photon_projector_param_specs(PhotonChannel::kSignal));
  PhotonProjector intensity = make_photon_projector(ps.params(), PhotonChannel::kSignal);
  try {
    intensity.project(view);
    FAIL() << "this recording has no signal channel";
  } catch (const lvo::sdk::MissingChannel& e) {
    EXPECT_NE(std::string(e.what()).find("RNG15_RFL8_NIR8"), std::string::npos) << e.what();
  }
  for (PhotonChannel ch : {PhotonChannel::kNearIr, PhotonChannel::kReflectivity}) {
    DefaultParams p(photon_projector_param_specs(ch));
    PhotonProjector projector = make_photon_projector(p.params(), ch);
    const ProjectedImage& out = projector.project(view);
    EXPECT_EQ(out.image.size(), cv::Size(scan.width, scan.height));
    EXPECT_EQ(cv::countNonZero(out.mask), valid);
    cv::Scalar mean, stddev;
    cv::meanStdDev(out.image, mean, stddev, out.mask);
    EXPECT_GT(stddev[0], 20.0) << projector_name(ch) << ": the stretch should use the grey range";
  }
  DefaultParams pr(range_projector_param_specs());
  RangeProjector range = make_range_projector(pr.params());
  const ProjectedImage& out = range.project(view);
  EXPECT_EQ(out.image.size(), cv::Size(scan.width, scan.height));
  EXPECT_LE(cv::countNonZero(out.mask), valid);
  EXPECT_GT(cv::countNonZero(out.mask), valid * 9 / 10);
}

struct RealCase {
  const char* frontend;
  std::function<std::vector<lvo::sdk::ParamSpec>()> specs;
};
void PrintTo(const RealCase& c, std::ostream* os) { *os << c.frontend; }

class RealFrontend : public ::testing::TestWithParam<RealCase> {};

TEST_P(RealFrontend, ConsecutiveScanMatchesAgreeWithTheReferenceMotion) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto scans = read_scans(data);
  const auto poses = read_poses(data / kPoses);
  ASSERT_EQ(scans.size(), 3u);
  ASSERT_EQ(poses.size(), 3u);
  DefaultParams pp(photon_projector_param_specs(PhotonChannel::kNearIr));
  PhotonProjector ambient = make_photon_projector(pp.params(), PhotonChannel::kNearIr);
  std::vector<FrameImage> frames;
  for (size_t i = 0; i < scans.size(); ++i) {
    const ProjectedImage& out = ambient.project(lvo::make_scan_view(scans[i]));
    frames.push_back(lvo::test::make_frame(i + 1, out.image.clone(), out.mask.clone()));
  }
  DefaultParams p(GetParam().specs());
  const std::string name = GetParam().frontend;
  auto run = [&](auto frontend) {
    for (size_t i = 1; i < frames.size(); ++i) {
      const auto& matches = frontend.match(frames[i - 1], frames[i]);
      const Eigen::Matrix4d T_prev_cur = poses[i - 1].inverse() * poses[i];
      const double ok = fraction_consistent(matches, scans[i - 1], scans[i], T_prev_cur);
      std::printf("[ real ] %s step %zu: %zu matches, %.1f %% agree with the reference motion in 3D\n", name.c_str(), i,
                  matches.size(), 100.0 * ok);
      EXPECT_GE(matches.size(), 100u) << "step " << i;
      EXPECT_GT(ok, 0.7) << "step " << i;
    }
  };
  if (name == "orb") run(make_orb_frontend(p.params()));
  if (name == "brisk") run(make_brisk_frontend(p.params()));
  if (name == "klt") run(make_klt_tracker(p.params()));
}

INSTANTIATE_TEST_SUITE_P(Frontends, RealFrontend,
                         ::testing::Values(RealCase{"orb", orb_param_specs}, RealCase{"brisk", brisk_param_specs},
                                           RealCase{"klt", klt_param_specs}),
                         [](const auto& info) { return std::string(info.param.frontend); });

}  // namespace
