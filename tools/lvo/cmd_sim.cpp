// `lvo sim`: writes a synthetic Ouster recording with exact ground truth (framework/sim):
// DIR/scan.pcap + DIR/scan.json + DIR/gt.tum + DIR/gt.kitti, ready for `lvo run` and `lvo eval`.
#include <cstdio>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/sim/recording.hpp"

namespace lvo::cli {

namespace {

const std::vector<OptionSpec>& sim_options() {
  static const std::vector<OptionSpec> specs = {
      {"scene", 0, true, "urban | corridor | field | hallway (default urban)", "NAME"},
      {"trajectory", 0, true, "walk | loop | crawl | spin (default walk)", "NAME"},
      {"scans", 'n', true, "number of scans (default 100; 10 per second at 1024x10)", "N"},
      {"profile", 0, true,
       "UDP profile: RNG19_RFL8_SIG16_NIR16, LEGACY, RNG15_RFL8_NIR8, ... (default: the metadata's; "
       "RNG19_RFL8_SIG16_NIR16 for the nominal sensor)", "P"},
      {"meta", 'm', true, "sensor metadata JSON to simulate (default: a nominal OS-1-128)", "JSON"},
      {"seed", 's', true, "seed of the scene, trajectory and noise (default 1)", "S"},
      {"output", 'o', true, "output folder (created): scan.pcap, scan.json, gt.tum, gt.kitti, sim.json", "DIR"},
      {"no-noise", 0, false, "an ideal sensor: no photon/range noise, no dark counts (values still quantised)", ""},
      {"no-operator", 0, false, "handheld trajectories: leave out the operator's body", ""},
      {"no-sweep-motion", 0, false, "fire every column from its scan's column-0 pose (no motion distortion; unrealistic)", ""},
      {"pose-time-fraction", 0, true,
       "when in each sweep the ground truth holds the pose, as a fraction of the sweep after column 0 (default "
       "0.2113, lvo run's runner.pose_time_fraction; 0 = the scan time)", "F"},
      {"ambient-rays", 0, true, "rays per pixel for the near-IR channel (default 3; 1 = point sampling, faster)", "N"},
      {"threads", 'j', true, "ray casting threads (default 2)", "N"},
      {"help", 'h', false, "this help", ""},
  };
  return specs;
}

long long bounded_int(const Args& args, const std::string& name, long long fallback, long long lo, long long hi) {
  const long long v = args.get_int(name, fallback);
  if (v < lo || v > hi)
    throw UsageError{"--" + name + " must be in " + std::to_string(lo) + ".." + std::to_string(hi) + " (got " +
                     std::to_string(v) + ")"};
  return v;
}

sim::SimOptions sim_options_from(const Args& args) {
  sim::SimOptions o;
  const std::string scene = args.get("scene").value_or("urban");
  const auto scene_kind = sim::scene_kind_from_string(scene);
  if (!scene_kind) throw UsageError{"--scene: unknown scene '" + scene + "' (one of " + sim::scene_kind_names() + ")"};
  o.scene = *scene_kind;
  const std::string traj = args.get("trajectory").value_or("walk");
  const auto traj_kind = sim::trajectory_kind_from_string(traj);
  if (!traj_kind)
    throw UsageError{"--trajectory: unknown trajectory '" + traj + "' (one of " + sim::trajectory_kind_names() + ")"};
  o.trajectory = *traj_kind;
  o.scans = static_cast<uint64_t>(bounded_int(args, "scans", 100, 1, 100000));
  if (const auto p = args.get("profile")) {
    o.profile = udp_profile_from_string(*p);
    if (!o.profile) throw UsageError{"--profile: unknown profile '" + *p + "' (one of " + supported_udp_profiles() + ")"};
  }
  o.metadata_path = args.get("meta").value_or("");
  o.seed = static_cast<uint64_t>(bounded_int(args, "seed", 1, 0, (1LL << 53)));
  o.output_dir = args.require("output");
  o.sensor.noise = !args.has("no-noise");
  o.sensor.operator_body = !args.has("no-operator");
  o.sensor.motion_during_sweep = !args.has("no-sweep-motion");
  o.sensor.threads = static_cast<int>(bounded_int(args, "threads", 2, 1, 16));
  o.sensor.ambient_rays = static_cast<int>(bounded_int(args, "ambient-rays", 3, 1, 16));
  o.sensor.pose_time_fraction = args.get_double("pose-time-fraction", kPoseTimeSweepFraction);
  if (!(o.sensor.pose_time_fraction >= 0.0 && o.sensor.pose_time_fraction <= 1.0))
    throw UsageError{"--pose-time-fraction must be in 0..1 (got " + std::to_string(o.sensor.pose_time_fraction) + ")"};
  return o;
}

}  // namespace

int cmd_sim(const std::vector<std::string>& argv) {
  const Args args(argv, sim_options());
  if (args.has("help")) {
    std::printf("usage: lvo sim [--scene S] [--trajectory T] [--scans N] [--profile P] [--meta SENSOR.json] [--seed S] "
                "-o DIR\n\nA synthetic Ouster recording with exact ground truth. Then:\n"
                "  lvo run -c CONFIG -i DIR/scan.pcap -o OUT && lvo eval --gt DIR/gt.tum --est OUT/trajectory.tum\n\n%s",
                format_options(sim_options()).c_str());
    return 0;
  }
  if (!args.positionals().empty()) throw UsageError{"unexpected argument '" + args.positionals().front() + "'"};
  const sim::SimOptions options = sim_options_from(args);
  const bool tty = ::isatty(STDERR_FILENO);
  const sim::SimSummary s = sim::write_recording(options, [tty](uint64_t done, uint64_t total) {
    if (tty) std::fprintf(stderr, "\rsimulating scan %llu/%llu", static_cast<unsigned long long>(done),
                          static_cast<unsigned long long>(total));
  });
  if (tty) std::fprintf(stderr, "\n");
  spdlog::info("sensor: {} {}x{} {} ({}), {} packets", s.sensor.prod_line, s.sensor.columns_per_frame,
               s.sensor.pixels_per_column, to_string(s.sensor.udp_profile),
               options.metadata_path.empty() ? "nominal model" : options.metadata_path, s.packets);
  spdlog::info("{} scans ({:.1f} s of {} {}), GT path {:.1f} m, {:.1f}% of pixels with a return", s.scans, s.duration_s,
               sim::to_string(options.scene), sim::to_string(options.trajectory), s.path_length_m,
               100.0 * s.return_fraction);
  spdlog::info("took {:.1f} s ({:.1f} scans/s): scene {:.2f} s, sensor model {:.1f} s on {} threads, encode+write {:.1f} s",
               s.seconds_total, s.scans / s.seconds_total, s.seconds_scene, s.seconds_sensor, options.sensor.threads,
               s.seconds_total - s.seconds_scene - s.seconds_sensor);
  std::printf("%s\n%s\n%s\n%s\n", s.files.pcap.c_str(), s.files.json.c_str(), s.files.gt_tum.c_str(),
              s.files.gt_kitti.c_str());
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("sim", lvo::cli::cmd_sim,
                     "write a synthetic Ouster recording (pcap + metadata) with exact ground truth (gt.tum/.kitti)");
