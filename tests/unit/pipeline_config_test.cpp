// The pipeline YAML is validated completely before the first scan, and every error names the
// file, the line, the YAML path and what was expected.
#include <regex>

#include <gtest/gtest.h>

#include "lvo/errors.hpp"
#include "lvo/graph/pipeline_config.hpp"

namespace {

const char* kValid = R"(# a complete, valid pipeline
nodes:
  image:
    kind: projector
    plugin: intensity
  features:
    kind: frontend
    plugin: orb
    inputs: {image: image}
  lifted:
    kind: lift
    params: {max_range_m: 120}
    inputs: {matches: features}
  inliers:
    kind: rejector
    plugin: ransac
    inputs: {correspondences: lifted}
  pose:
    kind: solver
    plugin: umeyama
    inputs: {inliers: inliers.inliers}
runner:
  min_inliers: 12
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the base config";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string error_of(const std::string& yaml) {
  lvo::host::PluginRegistry registry;
  try {
    lvo::parse_pipeline_config(yaml, "configs/broken.yaml", registry);
  } catch (const lvo::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PipelineConfig, ValidConfigLoadsWithDefaultsInTopologicalOrder) {
  lvo::host::PluginRegistry registry;
  const lvo::PipelineConfig cfg = lvo::parse_pipeline_config(kValid, "configs/valid.yaml", registry);
  ASSERT_EQ(cfg.nodes.size(), 5u);
  EXPECT_EQ(cfg.nodes.front().name, "image");
  EXPECT_EQ(cfg.nodes.back().name, "pose");
  EXPECT_EQ(cfg.output_node, "pose");
  EXPECT_EQ(cfg.runner.min_inliers, 12);
  EXPECT_EQ(cfg.node("pose").inputs.at("inliers"), std::vector<std::string>{"inliers"});  // "node.port" resolved
  EXPECT_EQ(cfg.node("image").inputs.at("scan"), std::vector<std::string>{"scan"});      // default binding
  // Every declared parameter of the plugin reaches it, defaults filled in.
  EXPECT_EQ(cfg.node("features").params.values().size(), cfg.node("features").plugin_info->params.size());
  const std::string lift = cfg.node("lifted").params.describe();
  EXPECT_NE(lift.find("max_range_m=120"), std::string::npos) << lift;
  EXPECT_NE(lift.find("min_range_m=0.5"), std::string::npos) << lift;
}

struct BrokenCase {
  const char* name;
  std::string from, to;
  std::vector<std::string> expected;  // substrings of the message
};

class BrokenConfig : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(BrokenConfig, IsRejectedWithPathAndExpectation) {
  const BrokenCase& c = GetParam();
  const std::string msg = error_of(c.from.empty() ? c.to : replace(kValid, c.from, c.to));
  ASSERT_FALSE(msg.empty()) << c.name << ": accepted";
  EXPECT_TRUE(std::regex_search(msg, std::regex("^configs/broken\\.yaml(:[0-9]+)*: "))) << msg;
  for (const std::string& e : c.expected) EXPECT_NE(msg.find(e), std::string::npos) << c.name << ": '" << e << "' not in: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Table, BrokenConfig,
    ::testing::Values(
        BrokenCase{"unknown_plugin", "plugin: orb", "plugin: orbb",
                   {":8: nodes.features.plugin:", "unknown frontend plugin 'orbb'", "did you mean 'orb'?", "expected one of"}},
        BrokenCase{"wrong_kind", "plugin: orb", "plugin: ransac", {"nodes.features.plugin", "'ransac' is a rejector plugin, not a frontend"}},
        BrokenCase{"unknown_kind", "kind: projector", "kind: projecter", {"nodes.image.kind", "did you mean 'projector'?"}},
        BrokenCase{"unknown_param", "{max_range_m: 120}", "{max_range: 120}",
                   {"nodes.lifted.params.max_range:", "unknown parameter", "did you mean 'max_range_m'?"}},
        BrokenCase{"unknown_plugin_param", "inputs: {correspondences: lifted}", "inputs: {correspondences: lifted}\n    params: {no_such_param: 1}",
                   {"nodes.inliers.params.no_such_param", "unknown parameter of rejector plugin 'ransac'"}},
        BrokenCase{"mistyped_param", "{max_range_m: 120}", "{max_range_m: far}", {"nodes.lifted.params.max_range_m", "expected number", "got 'far'"}},
        BrokenCase{"mistyped_bool", "{max_range_m: 120}", "{subpixel: yes}", {"nodes.lifted.params.subpixel", "expected bool"}},
        BrokenCase{"out_of_range_param", "{max_range_m: 120}", "{max_depth_jump_fraction: 3}",
                   {"nodes.lifted.params.max_depth_jump_fraction", "out of range", "in [0, 1]"}},
        BrokenCase{"out_of_range_runner", "min_inliers: 12", "min_inliers: 1", {"runner.min_inliers", "out of range"}},
        BrokenCase{"duplicate_runner_key", "min_inliers: 12", "min_inliers: 12\n  deskew: true\n  min_inliers: 30",
                   {":25: runner.min_inliers:", "given twice"}},
        BrokenCase{"duplicate_param", "{max_range_m: 120}", "{max_range_m: 120, max_range_m: 80}",
                   {"nodes.lifted.params.max_range_m", "given twice"}},
        BrokenCase{"duplicate_node", "  pose:\n", "  features:\n    kind: frontend\n    plugin: klt\n  pose:\n",
                   {"nodes.features", "given twice"}},
        BrokenCase{"duplicate_top_level_key", "runner:", "output: pose\noutput: inliers\nrunner:", {":23: output", "given twice"}},
        BrokenCase{"anchoring_without_dense_solver", "min_inliers: 12", "keyframe_anchoring: true",
                   {"runner.keyframe_anchoring", "needs a dense pose solver", "'umeyama'"}},
        BrokenCase{"anchoring_with_keyframes", "min_inliers: 12", "keyframe_anchoring: true\n  keyframes: true",
                   {"runner.keyframe_anchoring", "cannot be combined with runner.keyframes"}},
        BrokenCase{"dangling_port", "{correspondences: lifted}", "{correspondences: liftd}",
                   {"nodes.inliers.inputs.correspondences", "no node named 'liftd'", "did you mean 'lifted'?"}},
        BrokenCase{"unknown_port", "inputs: {image: image}", "inputs: {img: image}", {"nodes.features.inputs.img", "unknown key", "did you mean 'image'?"}},
        BrokenCase{"wrong_output_port", "inliers.inliers", "inliers.pose", {"nodes.pose.inputs.inliers", "has no output port 'pose'"}},
        BrokenCase{"missing_input", "    inputs: {image: image}\n", "", {"nodes.features.inputs.image", "needs its 'image' input"}},
        BrokenCase{"type_mismatch", "{inliers: inliers.inliers}", "{inliers: lifted}",
                   {"nodes.pose.inputs.inliers", "'lifted' produces 3D correspondences, but this port expects inliers"}},
        BrokenCase{"cycle", "    plugin: intensity\n", "    plugin: intensity\n    inputs: {scan: pose}\n", {"cycle through", "image", "pose"}},
        BrokenCase{"unused_node", "runner:", "  extra:\n    kind: projector\n    plugin: range\nrunner:",
                   {"nodes.extra", "not connected to the output 'pose'"}},
        BrokenCase{"no_solver", "", "nodes:\n  image: {kind: projector, plugin: intensity}\n", {"output", "no solver node"}},
        BrokenCase{"unknown_top_level_key", "runner:", "runer:", {"runer", "unknown key", "did you mean 'runner'?"}},
        BrokenCase{"reserved_name", "  image:\n", "  scan:\n", {"nodes.scan", "reserved"}},
        BrokenCase{"bad_yaml_syntax", "", "nodes:\n  image: {kind: projector\n  bad: [\n", {"YAML syntax error"}},
        BrokenCase{"not_a_map", "", "- just\n- a list\n", {"expected a map with 'nodes'"}}),
    [](const ::testing::TestParamInfo<BrokenCase>& info) { return std::string(info.param.name); });

TEST(PipelineConfig, MissingFileIsAClearError) {
  lvo::host::PluginRegistry registry;
  try {
    lvo::load_pipeline_config("/nonexistent/pipeline.yaml", registry);
    FAIL();
  } catch (const lvo::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/pipeline.yaml: cannot open"), std::string::npos) << e.what();
  }
}
