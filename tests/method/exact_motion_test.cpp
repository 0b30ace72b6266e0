// Whole pipelines on real Ouster scans with known motion.
//  1. A pure yaw of the sensor by k columns is exactly a circular shift of the destaggered images
//     by k columns and a rotation of the xyz by 2*pi*k/W: every frontend + ransac + umeyama must
//     recover that yaw (features crossing the 0/W-1 seam included).
//  2. The three consecutive real OS-1-128 scans: each step must agree with the reference poses.
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lvo/graph/pipeline_config.hpp"
#include "lvo/pipeline/pipeline.hpp"
#include "lvo/scan_source.hpp"
#include "support/synthetic_scan.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

std::string pipeline_yaml(const std::string& projector, const std::string& frontend) {
  return "nodes:\n"
         "  image: {kind: projector, plugin: " + projector + "}\n"
         "  features: {kind: frontend, plugin: " + frontend + ", inputs: {image: image}}\n"
         "  lifted: {kind: lift, inputs: {matches: features}}\n"
         "  inliers: {kind: rejector, plugin: ransac, inputs: {correspondences: lifted}}\n"
         "  pose: {kind: solver, plugin: umeyama, inputs: {inliers: inliers}}\n";
}

std::vector<lvo::LidarScan> read_scans(const fs::path& pcap, const fs::path& meta, size_t max_scans) {
  lvo::SourceOptions options;
  options.metadata_path = meta.string();
  auto source = lvo::open_scan_source(pcap.string(), options);
  std::vector<lvo::LidarScan> scans;
  while (scans.size() < max_scans)
    if (auto s = source->next()) scans.push_back(std::move(*s));
    else break;
  return scans;
}

double yaw_rad(const Eigen::Matrix4d& T) { return std::atan2(T(1, 0), T(0, 0)); }
double angle_deg(const Eigen::Matrix3d& R) { return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI; }

lvo::StepResult run_pair(const std::string& yaml, const lvo::LidarScan& a, const lvo::LidarScan& b) {
  lvo::host::PluginRegistry registry;
  const lvo::PipelineConfig cfg = lvo::parse_pipeline_config(yaml, "test.yaml", registry);
  lvo::Pipeline pipeline(cfg);
  pipeline.process(a, std::nullopt);
  return pipeline.process(b, std::nullopt);
}

struct ShiftCase {
  std::string recording, meta, projector;
};

// KLT tracks small motions (its pyramid covers tens of pixels); ORB/BRISK match anywhere.
int shift_for(const std::string& frontend) { return frontend == "klt" ? 9 : 37; }

}  // namespace

class YawShift : public ::testing::TestWithParam<std::tuple<ShiftCase, std::string>> {};

TEST_P(YawShift, RecoversTheYawOfACircularColumnShift) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto& [c, frontend] = GetParam();
  const auto scans = read_scans(data / "pcaps" / c.recording, data / "pcaps" / c.meta, 1);
  ASSERT_EQ(scans.size(), 1u);
  const lvo::LidarScan& scan = scans[0];
  const int k = shift_for(frontend);
  const lvo::LidarScan shifted = lvo::test::shift_columns(scan, k);
  const lvo::StepResult r = run_pair(pipeline_yaml(c.projector, frontend), scan, shifted);
  ASSERT_TRUE(r.ok) << r.failure;
  const double expected_yaw = 2.0 * M_PI * k / scan.width;  // p_prev = Rz(+2 pi k / W) p_cur
  const double yaw_error_deg = std::abs(yaw_rad(r.T_prev_cur) - expected_yaw) * 180.0 / M_PI;
  Eigen::Matrix3d R_expected = Eigen::AngleAxisd(expected_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double rotation_error_deg = angle_deg(R_expected.transpose() * r.T_prev_cur.topLeftCorner<3, 3>());
  const double translation_m = r.T_prev_cur.topRightCorner<3, 1>().norm();
  RecordProperty("yaw_error_deg", std::to_string(yaw_error_deg));
  std::printf("%s %s k=%d: %zu matches, %zu inliers, yaw error %.4f deg, rotation error %.4f deg, translation %.4f m\n",
              c.recording.c_str(), frontend.c_str(), k, r.num_matches, r.num_inliers, yaw_error_deg, rotation_error_deg,
              translation_m);
  EXPECT_LT(rotation_error_deg, 0.03) << "the shift is exact; only estimation noise remains";
  EXPECT_LT(translation_m, 0.005);
  EXPECT_GE(r.num_inliers, 50u);
}

INSTANTIATE_TEST_SUITE_P(
    RealScans, YawShift,
    ::testing::Combine(::testing::Values(ShiftCase{"OS-1-128_v2.3.0_1024x10_lb_n3.pcap", "OS-1-128_v2.3.0_1024x10.json", "ambient"},
                                         ShiftCase{"OS-1-128_v2.3.0_1024x10_lb_n3.pcap", "OS-1-128_v2.3.0_1024x10.json", "reflectivity"},
                                         ShiftCase{"OS-2-128-U1_v2.3.0_1024x10.pcap", "OS-2-128-U1_v2.3.0_1024x10.json", "intensity"}),
                       ::testing::Values("orb", "brisk", "klt")),
    [](const auto& info) {
      const ShiftCase& c = std::get<0>(info.param);
      std::string sensor;
      for (char ch : c.recording.substr(0, 8))
        if (std::isalnum(static_cast<unsigned char>(ch))) sensor += ch;
      return sensor + "_" + c.projector + "_" + std::get<1>(info.param);
    });

class RealSequence : public ::testing::TestWithParam<std::string> {};

TEST_P(RealSequence, StepsAgreeWithTheReferencePoses) {
  LVO_REQUIRE_OUSTER_DATA(data);
  const auto scans = read_scans(data / "pcaps/OS-1-128_v2.3.0_1024x10_lb_n3.pcap", data / "pcaps/OS-1-128_v2.3.0_1024x10.json", 3);
  ASSERT_EQ(scans.size(), 3u);
  std::vector<Eigen::Matrix4d> ref;
  std::ifstream in(data / "pcaps/OS-1-128_v2.3.0_1024x10_lb_n3_poses_kitti.txt");
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 4; ++col) ss >> T(r, col);
    ref.push_back(T);
  }
  ASSERT_EQ(ref.size(), 3u);
  lvo::host::PluginRegistry registry;
  const lvo::PipelineConfig cfg = lvo::parse_pipeline_config(pipeline_yaml("ambient", GetParam()), "test.yaml", registry);
  lvo::Pipeline pipeline(cfg);
  pipeline.process(scans[0], std::nullopt);
  for (size_t i = 1; i < 3; ++i) {
    const lvo::StepResult r = pipeline.process(scans[i], std::nullopt);
    ASSERT_TRUE(r.ok) << r.failure;
    const Eigen::Matrix4d step_ref = ref[i - 1].inverse() * ref[i];
    const Eigen::Matrix4d E = step_ref.inverse() * r.T_prev_cur;
    const double t_err = E.topRightCorner<3, 1>().norm(), r_err = angle_deg(E.topLeftCorner<3, 3>());
    std::printf("%s step %zu: reference %.3f m, error %.4f m, %.4f deg\n", GetParam().c_str(), i,
                step_ref.topRightCorner<3, 1>().norm(), t_err, r_err);
    EXPECT_LT(t_err, 0.05) << "step " << i;
    EXPECT_LT(r_err, 0.25) << "step " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Frontends, RealSequence, ::testing::Values("orb", "brisk", "klt"));
