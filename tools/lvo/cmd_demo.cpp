// `lvo demo`: the README's first command ends here. Runs the default pipeline on the real
// 3-scan OS-1-128 recording from the Ouster SDK samples and compares each step with the
// reference poses shipped next to it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>
#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/errors.hpp"
#include "lvo/graph/pipeline_config.hpp"
#include "lvo/runner/runner.hpp"

namespace fs = std::filesystem;

namespace lvo::cli {

namespace {

/// $LVO_DATA_DIR/ouster-sdk, else ../shared/data/ouster-sdk next to the checkout.
fs::path find_sample_data() {
  if (const char* env = std::getenv("LVO_DATA_DIR"); env && *env) return fs::path(env) / "ouster-sdk";
  return fs::path(LVO_SOURCE_DIR).parent_path() / "shared" / "data" / "ouster-sdk";
}

std::vector<Eigen::Matrix4d> read_kitti(const fs::path& path) {
  std::vector<Eigen::Matrix4d> poses;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) ss >> T(r, c);
    if (!ss) throw InputError(path.string() + ": expected 12 numbers per line");
    poses.push_back(T);
  }
  return poses;
}

double angle_deg(const Eigen::Matrix3d& R) { return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI; }

}  // namespace

int cmd_demo(const std::vector<std::string>& argv) {
  static const std::vector<OptionSpec> specs = {
      {"config", 'c', true, "pipeline YAML (default: configs/default.yaml of this checkout)", "FILE"},
      {"output", 'o', true, "output folder (default: out/demo)", "DIR"},
      {"help", 'h', false, "this help", ""},
  };
  const Args args(argv, specs);
  if (args.has("help")) {
    std::printf("usage: lvo demo [-c CONFIG] [-o DIR]\n\n%s", format_options(specs).c_str());
    return 0;
  }
  const fs::path data = find_sample_data();
  const fs::path pcap = data / "pcaps" / "OS-1-128_v2.3.0_1024x10_lb_n3.pcap";
  const fs::path meta = data / "pcaps" / "OS-1-128_v2.3.0_1024x10.json";
  const fs::path reference = data / "pcaps" / "OS-1-128_v2.3.0_1024x10_lb_n3_poses_kitti.txt";
  if (!fs::exists(pcap))
    throw InputError(pcap.string() + ": the demo recording (Ouster SDK sample data) is not there; set LVO_DATA_DIR "
                     "to the folder holding ouster-sdk/");
  const std::string config_path = args.get("config").value_or((fs::path(LVO_SOURCE_DIR) / "configs" / "default.yaml").string());
  RunOptions options;
  options.input_path = pcap.string();
  options.source.metadata_path = meta.string();
  options.output_dir = args.get("output").value_or("out/demo");
  options.progress = true;

  host::PluginRegistry registry;
  const PipelineConfig config = load_pipeline_config(config_path, registry);
  const RunSummary s = run_odometry(config, options);

  // Steps against the reference trajectory (same os_sensor frame, same scans).
  const std::vector<Eigen::Matrix4d> ref = read_kitti(reference);
  const std::vector<Eigen::Matrix4d> est = read_kitti(fs::path(options.output_dir) / "trajectory.kitti");
  std::printf("\nlidarvo demo: %s on %s (%llu scans, %llu ok, %llu fallback)\n", config_path.c_str(), pcap.filename().c_str(),
              static_cast<unsigned long long>(s.scans), static_cast<unsigned long long>(s.steps_ok),
              static_cast<unsigned long long>(s.fallbacks));
  std::printf("%6s %12s %12s %14s %14s\n", "step", "ref_t_m", "est_t_m", "err_t_m", "err_r_deg");
  for (size_t i = 1; i < std::min(ref.size(), est.size()); ++i) {
    const Eigen::Matrix4d dref = ref[i - 1].inverse() * ref[i], dest = est[i - 1].inverse() * est[i];
    const Eigen::Matrix4d E = dref.inverse() * dest;
    std::printf("%6zu %12.4f %12.4f %14.4f %14.4f\n", i, dref.topRightCorner<3, 1>().norm(), dest.topRightCorner<3, 1>().norm(),
                E.topRightCorner<3, 1>().norm(), angle_deg(E.topLeftCorner<3, 3>()));
  }
  const double ms = s.scans ? s.pipeline_ms_total / s.scans : 0.0;
  std::printf("speed: %.2f ms per scan after decode (%.0f scans/s)\noutput: %s\n", ms, ms > 0 ? 1000.0 / ms : 0.0,
              options.output_dir.c_str());
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("demo", lvo::cli::cmd_demo, "run the default pipeline on the bundled demo recording and score it");
