// The `lvo compare` tables built from synthetic metric rows.
#include <gtest/gtest.h>

#include "lvo/eval/comparison.hpp"

namespace lvo::test {
namespace {

eval::ComparisonRow row(const std::string& label, double x_mean, double x_std, double drift, double ate, double inliers,
                        double ms) {
  eval::ComparisonRow r;
  r.label = label;
  eval::AccuracySummary a;
  a.step_axis[0] = {x_mean, x_std};
  a.drift_t_pct = drift;
  a.ate_rmse_m = ate;
  r.accuracy = a;
  eval::RunSpeed s;
  s.inliers_per_scan = inliers;
  s.matches_per_scan = 2 * inliers;
  s.inlier_ratio = 0.5;
  s.ms_per_scan = ms;
  r.speed = s;
  return r;
}

const eval::ComparisonColumn& column(const eval::ComparisonTable& t, const std::string& key) {
  for (const auto& c : t.columns)
    if (c.key == key) return c;
  throw std::runtime_error("no column " + key);
}

TEST(Comparison, BestValuesFollowTheColumnsDirection) {
  const std::vector<eval::ComparisonRow> rows = {row("orb_intensity", -0.001, 0.05, 2.0, 0.5, 100, 20),
                                                 row("klt_ambient", 0.004, 0.02, 1.5, 0.7, 300, 12),
                                                 row("brisk_range", 0.002, 0.03, 3.0, 0.4, 200, 30)};
  const eval::ComparisonTable t = eval::build_comparison_table(rows);
  EXPECT_EQ(column(t, "step_x_mean_m").best, 0u);   // smallest |mean|: -0.001
  EXPECT_EQ(column(t, "step_x_std_m").best, 1u);    // smallest std
  EXPECT_EQ(column(t, "drift_t_pct").best, 1u);
  EXPECT_EQ(column(t, "ate_rmse_m").best, 2u);
  EXPECT_EQ(column(t, "inliers_per_scan").best, 1u);  // larger is better
  EXPECT_EQ(column(t, "ms_per_scan").best, 1u);
  EXPECT_EQ(column(t, "inlier_ratio").best, 0u);    // tie: the first ...
  EXPECT_EQ(column(t, "inlier_ratio").is_best, (std::vector<bool>{true, true, true}));  // ... and all are marked
  EXPECT_EQ(column(t, "ate_rmse_m").is_best, (std::vector<bool>{false, false, true}));

  const std::string md = eval::comparison_markdown(t, "test");
  EXPECT_NE(md.find("| orb_intensity | **-0.0010** |"), std::string::npos) << md;
  EXPECT_NE(md.find("**300.0**"), std::string::npos) << md;
  EXPECT_NE(md.find("## Per-step error"), std::string::npos);
  EXPECT_NE(md.find("## Relative drift"), std::string::npos);
  EXPECT_NE(md.find("## Matching and speed"), std::string::npos);

  const std::string csv = eval::comparison_csv(t);
  EXPECT_EQ(csv.rfind("config,status,step_x_mean_m,step_x_std_m,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\nklt_ambient,ok,0.004,0.02,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nbest,,orb_intensity,klt_ambient,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",orb_intensity;klt_ambient;brisk_range,"), std::string::npos) << csv;  // the inlier-ratio tie
}

TEST(Comparison, MethodByDataLabelsAlsoGiveGridTables) {
  const std::vector<eval::ComparisonRow> rows = {row("orb_intensity", 0, 0, 2.0, 0.5, 1, 20), row("orb_range", 0, 0, 3.0, 0.5, 1, 20),
                                                 row("klt_intensity", 0, 0, 1.0, 0.5, 1, 20), row("klt_range", 0, 0, 4.0, 0.5, 1, 20)};
  const std::string md = eval::comparison_markdown(eval::build_comparison_table(rows), "grid");
  EXPECT_NE(md.find("## Method x data grid"), std::string::npos) << md;
  EXPECT_NE(md.find("| method / data | intensity | range |\n|---|---:|---:|\n| orb | 2.00 | 3.00 |\n| klt | **1.00** | 4.00 |"),
            std::string::npos)
      << md;
  // A plain list of names is no grid.
  const std::vector<eval::ComparisonRow> list = {row("fast", 0, 0, 1, 1, 1, 1), row("slow", 0, 0, 2, 1, 1, 1)};
  EXPECT_EQ(eval::comparison_markdown(eval::build_comparison_table(list), "list").find("grid"), std::string::npos);
}

TEST(Comparison, WithoutGroundTruthOnlySpeedAndMatchingAreCompared) {
  std::vector<eval::ComparisonRow> rows = {row("a", 0, 0, 0, 0, 10, 5), row("b", 0, 0, 0, 0, 20, 8)};
  for (auto& r : rows) r.accuracy.reset();
  const eval::ComparisonTable t = eval::build_comparison_table(rows);
  for (const auto& c : t.columns) EXPECT_EQ(c.group, eval::ColumnGroup::Matching) << c.key;
  EXPECT_EQ(column(t, "ms_per_scan").best, 0u);
  const std::string md = eval::comparison_markdown(t, "no gt");
  EXPECT_EQ(md.find("## Per-step error"), std::string::npos);
  EXPECT_NE(md.find("## Matching and speed"), std::string::npos);
}

TEST(Comparison, FailedRunsAreListedAndNeverBest) {
  std::vector<eval::ComparisonRow> rows = {row("good", 0.01, 0.1, 5, 1, 10, 50), row("broken", 0, 0, 0, 0, 0, 0)};
  rows[1].accuracy.reset();
  rows[1].speed.reset();
  rows[1].error = "input error: no complete scan";
  const eval::ComparisonTable t = eval::build_comparison_table(rows);
  for (const auto& c : t.columns) {
    EXPECT_FALSE(c.values[1].has_value()) << c.key;
    EXPECT_EQ(c.best, 0u) << c.key;
  }
  const std::string md = eval::comparison_markdown(t, "x");
  EXPECT_NE(md.find("| broken | n/a |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Failed runs\n\n- broken: input error: no complete scan"), std::string::npos) << md;
  EXPECT_NE(eval::comparison_csv(t).find("\nbroken,failed: input error: no complete scan,,"), std::string::npos);
}

TEST(Comparison, NonFiniteValuesAreNotAvailable) {
  std::vector<eval::ComparisonRow> rows = {row("short", 0, 0, std::nan(""), 1, 1, 1), row("long", 0, 0, 4, 1, 1, 1)};
  const eval::ComparisonTable t = eval::build_comparison_table(rows);
  EXPECT_FALSE(column(t, "drift_t_pct").values[0].has_value());
  EXPECT_EQ(column(t, "drift_t_pct").best, 1u);
}

}  // namespace
}  // namespace lvo::test
