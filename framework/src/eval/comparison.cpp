#include "lvo/eval/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

namespace lvo::eval {

namespace {

ComparisonColumn column(const std::vector<ComparisonRow>& rows, std::string key, std::string header, ColumnGroup group,
                        Better better, int decimals, const std::function<std::optional<double>(const ComparisonRow&)>& get) {
  ComparisonColumn c;
  c.key = std::move(key);
  c.header = std::move(header);
  c.group = group;
  c.better = better;
  c.decimals = decimals;
  for (const ComparisonRow& r : rows) {
    std::optional<double> v = get(r);
    if (v && !std::isfinite(*v)) v.reset();
    c.values.push_back(v);
  }
  return c;
}

double badness(double v, Better better) {
  switch (better) {
    case Better::Lower: return v;
    case Better::Higher: return -v;
    case Better::LowerAbsolute: return std::abs(v);
  }
  return v;
}

void mark_best(ComparisonColumn& c) {
  for (size_t r = 0; r < c.values.size(); ++r) {
    if (!c.values[r]) continue;
    if (!c.best || badness(*c.values[r], c.better) < badness(*c.values[*c.best], c.better)) c.best = r;
  }
  c.is_best.assign(c.values.size(), false);
  if (!c.best) return;
  const double best = badness(*c.values[*c.best], c.better);
  for (size_t r = 0; r < c.values.size(); ++r)  // equal values are equally good: mark every one
    c.is_best[r] = c.values[r] && badness(*c.values[r], c.better) <= best + 1e-12 * std::max(1.0, std::abs(best));
}

void add_accuracy_columns(const std::vector<ComparisonRow>& rows, std::vector<ComparisonColumn>& out) {
  for (size_t a = 0; a < 6; ++a) {
    const std::string name = kAxisNames[a], unit = kAxisUnits[a];
    const int decimals = a < 3 ? 4 : 3;
    out.push_back(column(rows, "step_" + name + "_mean_" + unit, name + " mean [" + unit + "]", ColumnGroup::StepError,
                         Better::LowerAbsolute, decimals, [a](const ComparisonRow& r) -> std::optional<double> {
                           if (!r.accuracy) return std::nullopt;
                           return r.accuracy->step_axis[a].mean;
                         }));
    out.push_back(column(rows, "step_" + name + "_std_" + unit, name + " std [" + unit + "]", ColumnGroup::StepError,
                         Better::Lower, decimals, [a](const ComparisonRow& r) -> std::optional<double> {
                           if (!r.accuracy) return std::nullopt;
                           return r.accuracy->step_axis[a].std;
                         }));
  }
  const auto acc = [](double AccuracySummary::*field) {
    return [field](const ComparisonRow& r) -> std::optional<double> {
      if (!r.accuracy) return std::nullopt;
      return (*r.accuracy).*field;
    };
  };
  out.push_back(column(rows, "step_t_rmse_m", "step t RMSE [m]", ColumnGroup::StepError, Better::Lower, 4, acc(&AccuracySummary::step_t_rmse_m)));
  out.push_back(column(rows, "step_r_rmse_deg", "step r RMSE [deg]", ColumnGroup::StepError, Better::Lower, 3, acc(&AccuracySummary::step_r_rmse_deg)));
  out.push_back(column(rows, "drift_t_pct", "drift t [%]", ColumnGroup::Drift, Better::Lower, 2, acc(&AccuracySummary::drift_t_pct)));
  out.push_back(column(rows, "drift_r_deg_per_m", "drift r [deg/m]", ColumnGroup::Drift, Better::Lower, 4, acc(&AccuracySummary::drift_r_deg_per_m)));
  out.push_back(column(rows, "ate_rmse_m", "ATE RMSE [m]", ColumnGroup::Drift, Better::Lower, 3, acc(&AccuracySummary::ate_rmse_m)));
}

void add_speed_columns(const std::vector<ComparisonRow>& rows, std::vector<ComparisonColumn>& out) {
  const auto spd = [](double RunSpeed::*field) {
    return [field](const ComparisonRow& r) -> std::optional<double> {
      if (!r.speed) return std::nullopt;
      return (*r.speed).*field;
    };
  };
  out.push_back(column(rows, "matches_per_scan", "matches/scan", ColumnGroup::Matching, Better::Higher, 1, spd(&RunSpeed::matches_per_scan)));
  out.push_back(column(rows, "inliers_per_scan", "inliers/scan", ColumnGroup::Matching, Better::Higher, 1, spd(&RunSpeed::inliers_per_scan)));
  out.push_back(column(rows, "inlier_ratio", "inlier ratio (TP rate)", ColumnGroup::Matching, Better::Higher, 3, spd(&RunSpeed::inlier_ratio)));
  out.push_back(column(rows, "fallbacks", "fallbacks", ColumnGroup::Matching, Better::Lower, 0,
                       [](const ComparisonRow& r) -> std::optional<double> {
                         if (!r.speed) return std::nullopt;
                         return static_cast<double>(r.speed->fallbacks);
                       }));
  out.push_back(column(rows, "ms_per_scan", "ms/scan", ColumnGroup::Matching, Better::Lower, 2, spd(&RunSpeed::ms_per_scan)));
}

std::string format_value(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

const char* group_title(ColumnGroup g) {
  switch (g) {
    case ColumnGroup::StepError: return "Per-step error E_i = (Q_i^-1 Q_i+1)^-1 (P_i^-1 P_i+1): mean and std per axis";
    case ColumnGroup::Drift: return "Relative drift (KITTI devkit procedure) and ATE (SE(3)-aligned)";
    case ColumnGroup::Matching: return "Matching and speed (per scan with a step; ms = pipeline time)";
  }
  return "";
}

/// "<method>_<data>" labels (the seed's grid, e.g. klt_ambient) as (method, data); nullopt when
/// some label has no '_' or a cell would be filled twice.
struct Grid {
  std::vector<std::string> methods, data;
  std::map<std::pair<std::string, std::string>, size_t> row_of;
};
std::optional<Grid> method_data_grid(const std::vector<std::string>& labels) {
  Grid g;
  for (size_t r = 0; r < labels.size(); ++r) {
    const size_t cut = labels[r].find('_');
    if (cut == std::string::npos || cut == 0 || cut + 1 == labels[r].size()) return std::nullopt;
    const std::string method = labels[r].substr(0, cut), data = labels[r].substr(cut + 1);
    if (!g.row_of.emplace(std::make_pair(method, data), r).second) return std::nullopt;
    if (std::find(g.methods.begin(), g.methods.end(), method) == g.methods.end()) g.methods.push_back(method);
    if (std::find(g.data.begin(), g.data.end(), data) == g.data.end()) g.data.push_back(data);
  }
  if (g.methods.size() < 2 || g.data.size() < 2) return std::nullopt;  // a list, not a grid
  return g;
}

/// One metric laid out as rows = methods, columns = data (images), best in bold.
std::string grid_table(const ComparisonColumn& c, const Grid& g) {
  std::string md = "\n### " + c.header + "\n\n| method / data |";
  for (const std::string& d : g.data) md += " " + d + " |";
  md += "\n|---|";
  for (size_t k = 0; k < g.data.size(); ++k) md += "---:|";
  md += "\n";
  for (const std::string& m : g.methods) {
    md += "| " + m + " |";
    for (const std::string& d : g.data) {
      const auto it = g.row_of.find({m, d});
      if (it == g.row_of.end()) {
        md += " |";
      } else if (!c.values[it->second]) {
        md += " n/a |";
      } else {
        const std::string v = format_value(*c.values[it->second], c.decimals);
        md += c.is_best[it->second] ? " **" + v + "** |" : " " + v + " |";
      }
    }
    md += "\n";
  }
  return md;
}

}  // namespace

AccuracySummary summarize_accuracy(const Evaluation& e) {
  AccuracySummary s;
  s.num_poses = e.poses.size();
  s.step_axis = e.step.axis;
  s.step_t_rmse_m = e.step.t_rmse_m;
  s.step_r_rmse_deg = e.step.r_rmse_deg;
  s.drift_t_pct = e.drift.t_pct;
  s.drift_r_deg_per_m = e.drift.r_deg_per_m;
  s.ate_rmse_m = e.ape.t.rmse;
  return s;
}

ComparisonTable build_comparison_table(const std::vector<ComparisonRow>& rows) {
  ComparisonTable t;
  bool any_accuracy = false, any_speed = false;
  for (const ComparisonRow& r : rows) {
    t.labels.push_back(r.label);
    t.errors.push_back(r.error);
    any_accuracy |= r.accuracy.has_value();
    any_speed |= r.speed.has_value();
  }
  if (any_accuracy) add_accuracy_columns(rows, t.columns);
  if (any_speed) add_speed_columns(rows, t.columns);
  for (ComparisonColumn& c : t.columns) mark_best(c);
  return t;
}

std::string comparison_markdown(const ComparisonTable& table, const std::string& title) {
  std::string md = "# " + title + "\n\nBest value of each column in **bold**, ties all marked (mean: smallest magnitude; std, RMSE, drift, "
                   "ATE, fallbacks, ms: smallest; matches, inliers, inlier ratio: largest). Definitions: docs/METRICS.md.\n";
  for (ColumnGroup g : {ColumnGroup::StepError, ColumnGroup::Drift, ColumnGroup::Matching}) {
    std::vector<const ComparisonColumn*> cols;
    for (const ComparisonColumn& c : table.columns)
      if (c.group == g) cols.push_back(&c);
    if (cols.empty()) continue;
    md += std::string("\n## ") + group_title(g) + "\n\n| config |";
    for (const ComparisonColumn* c : cols) md += " " + c->header + " |";
    md += "\n|---|";
    for (size_t k = 0; k < cols.size(); ++k) md += "---:|";
    md += "\n";
    for (size_t r = 0; r < table.labels.size(); ++r) {
      md += "| " + table.labels[r] + " |";
      for (const ComparisonColumn* c : cols) {
        if (!c->values[r]) {
          md += " n/a |";
          continue;
        }
        const std::string v = format_value(*c->values[r], c->decimals);
        md += c->is_best[r] ? " **" + v + "** |" : " " + v + " |";
      }
      md += "\n";
    }
  }
  if (const std::optional<Grid> grid = method_data_grid(table.labels)) {
    md += "\n## Method x data grid\n";
    for (const ComparisonColumn& c : table.columns)
      for (const char* key : {"drift_t_pct", "drift_r_deg_per_m", "ate_rmse_m", "inlier_ratio", "ms_per_scan"})
        if (c.key == key) md += grid_table(c, *grid);
  }
  std::string failures;
  for (size_t r = 0; r < table.labels.size(); ++r)
    if (!table.errors[r].empty()) failures += "- " + table.labels[r] + ": " + table.errors[r] + "\n";
  if (!failures.empty()) md += "\n## Failed runs\n\n" + failures;
  return md;
}

std::string comparison_csv(const ComparisonTable& table) {
  const auto quote = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
  };
  std::string csv = "config,status";
  for (const ComparisonColumn& c : table.columns) {
    csv += ',';
    csv += c.key;
  }
  csv += "\n";
  for (size_t r = 0; r < table.labels.size(); ++r) {
    std::string status = "ok";
    if (!table.errors[r].empty()) {
      status = "failed: ";  // built in steps: GCC 12 warns (-Wrestrict, falsely) on "literal" + string&&
      status += table.errors[r];
    }
    csv += quote(table.labels[r]) + "," + quote(status);
    for (const ComparisonColumn& c : table.columns) {
      csv += ',';
      if (c.values[r]) {
        char buf[40];
        std::snprintf(buf, sizeof(buf), "%.10g", *c.values[r]);
        csv += buf;
      }
    }
    csv += "\n";
  }
  csv += "best,";
  for (const ComparisonColumn& c : table.columns) {
    csv += ',';
    std::string names;
    for (size_t r = 0; r < c.is_best.size(); ++r)
      if (c.is_best[r]) names += (names.empty() ? "" : ";") + table.labels[r];
    csv += quote(names);
  }
  return csv + "\n";
}

}  // namespace lvo::eval
