// Determinism: a recording is a pure function of its parameters and seed: the same seed gives
// bit-identical frames whatever the number of threads and byte-identical files; another seed
// gives another scene.
#include <fstream>

#include <gtest/gtest.h>

#include "lvo/sim/recording.hpp"
#include "sim_test_helpers.hpp"
#include "support/test_data.hpp"

namespace {

using namespace lvo;
using namespace lvo::sim;

ouster::RawFrame frame_of(SceneKind kind, uint64_t seed, int threads, uint64_t k) {
  const auto scene = build_scene(kind, seed);
  const Trajectory traj = make_trajectory(TrajectoryKind::Walk, *scene, 10.0, seed);
  SensorModelOptions o;
  o.threads = threads;
  const SensorModel model(lvo::sim::test::nominal_sensor(), *scene, traj, o, seed);
  return model.simulate_frame(k);
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(SimDeterminism, SameSeedSameFramesWhateverTheThreads) {
  const ouster::RawFrame a = frame_of(SceneKind::Urban, 7, 1, 3), b = frame_of(SceneKind::Urban, 7, 3, 3);
  EXPECT_EQ(a.range_mm, b.range_mm);
  EXPECT_EQ(a.signal, b.signal);
  EXPECT_EQ(a.reflectivity, b.reflectivity);
  EXPECT_EQ(a.near_ir, b.near_ir);
  EXPECT_EQ(a.timestamp_ns, b.timestamp_ns);
}

TEST(SimDeterminism, AnotherSeedGivesAnotherSceneAndNoise) {
  for (const SceneKind kind : {SceneKind::Urban, SceneKind::Corridor, SceneKind::Field}) {
    SCOPED_TRACE(to_string(kind));
    const auto s1 = build_scene(kind, 1), s1_again = build_scene(kind, 1), s2 = build_scene(kind, 2);
    ASSERT_EQ(s1->primitives().size(), s1_again->primitives().size());
    for (std::size_t i = 0; i < s1->primitives().size(); ++i)
      ASSERT_EQ(s1->primitives()[i].bounds.min, s1_again->primitives()[i].bounds.min);
    bool differs = s1->primitives().size() != s2->primitives().size();
    for (std::size_t i = 0; !differs && i < s1->primitives().size(); ++i)
      differs = s1->primitives()[i].bounds.min != s2->primitives()[i].bounds.min;
    // The corridor's layout is fixed; its doors, posters and the noise are not.
    const ouster::RawFrame f1 = frame_of(kind, 1, 2, 0), f2 = frame_of(kind, 2, 2, 0);
    EXPECT_TRUE(differs || f1.near_ir != f2.near_ir);
    EXPECT_NE(f1.range_mm, f2.range_mm);
  }
}

TEST(SimDeterminism, SameOptionsWriteByteIdenticalRecordings) {
  lvo::test::TempDir dir("lvo_sim_determinism");
  SimOptions o;
  o.scene = SceneKind::Field;
  o.trajectory = TrajectoryKind::Crawl;
  o.scans = 2;
  o.seed = 99;
  o.output_dir = (dir.path() / "a").string();
  const SimSummary a = write_recording(o);
  o.sensor.threads = 1;
  o.output_dir = (dir.path() / "b").string();
  const SimSummary b = write_recording(o);
  EXPECT_EQ(file_bytes(a.files.pcap), file_bytes(b.files.pcap));
  EXPECT_EQ(file_bytes(a.files.json), file_bytes(b.files.json));
  EXPECT_EQ(file_bytes(a.files.gt_tum), file_bytes(b.files.gt_tum));
  EXPECT_EQ(file_bytes(a.files.gt_kitti), file_bytes(b.files.gt_kitti));
  EXPECT_TRUE(recording_is_complete((dir.path() / "a").string(), o));
  o.seed = 100;
  EXPECT_FALSE(recording_is_complete((dir.path() / "a").string(), o)) << "other parameters: not this recording";
}

}  // namespace
