// The runner on simulated data: on a noise-free sequence of the static urban scene with a pure
// translation, the default pipeline's steps agree with the ground truth (a sanity bound; the
// accuracy targets belong to the accuracy issue).
#include <cmath>

#include <gtest/gtest.h>

#include "lvo/eval/evaluation.hpp"
#include "lvo/graph/pipeline_config.hpp"
#include "lvo/runner/runner.hpp"
#include "lvo/sim/recording.hpp"
#include "sim_test_helpers.hpp"
#include "support/test_data.hpp"

namespace {

using namespace lvo;
using namespace lvo::sim;

TEST(SimRunner, DefaultPipelineFollowsANoiseFreeTranslation) {
  const auto scene = build_scene(SceneKind::Urban, 1);
  // On the south sidewalk of the central block, walking east at 1.2 m/s (no bob, no turns).
  const Eigen::Isometry3d start = lvo::sim::test::pose(-2.0, -17.0, 0.15 + 1.5, 0.0);
  const Trajectory traj = constant_velocity_trajectory(start, {1.2, 0.0, 0.0});
  SensorModelOptions o;
  o.noise = false;
  const SensorModel model(lvo::sim::test::nominal_sensor(), *scene, traj, o, 1);
  lvo::test::TempDir dir("lvo_sim_runner");
  const SimSummary s = write_simulated_recording(model, 10, (dir.path() / "rec").string(), "runner test");

  host::PluginRegistry registry;
  const PipelineConfig config =
      load_pipeline_config((lvo::test::source_dir() / "configs" / "default.yaml").string(), registry);
  RunOptions run;
  run.input_path = s.files.pcap;
  run.output_dir = (dir.path() / "run").string();
  const RunSummary r = run_odometry(config, run);
  EXPECT_EQ(r.scans, 10u);
  EXPECT_EQ(r.fallbacks, 0u);

  const eval::Evaluation e = eval::evaluate(eval::read_trajectory(s.files.gt_tum),
                                            eval::read_trajectory(run.output_dir + "/trajectory.tum"), {});
  ASSERT_EQ(e.poses.size(), 10u) << "every estimate pairs with a GT pose by timestamp";
  RecordProperty("step_t_rmse_m", std::to_string(e.step.t_rmse_m));
  RecordProperty("step_r_rmse_deg", std::to_string(e.step.r_rmse_deg));
  EXPECT_LT(e.step.t_rmse_m, 0.03) << "per-step translation error of 0.12 m steps";
  EXPECT_LT(e.step.r_rmse_deg, 0.5);
  // 9 steps of 0.12 m straight ahead (+x of the first scan's frame).
  const Eigen::Vector3d travelled = e.poses.T_world_est.back().topRightCorner<3, 1>();
  EXPECT_NEAR(travelled.norm(), 1.08, 0.15);
  EXPECT_GT(travelled.normalized().x(), std::cos(10.0 * M_PI / 180.0)) << "in the direction of travel";
}

}  // namespace
