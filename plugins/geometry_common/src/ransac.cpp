#include "lvo/geometry/ransac.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Geometry>

#include "lvo/geometry/umeyama.hpp"

namespace lvo::geometry {

namespace {

bool is_finite(const Eigen::Vector3d& p) { return p.allFinite(); }

/// Smallest height of triangle (a, b, c) = 2 area / longest side; 0 if degenerate.
double smallest_triangle_height_m(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double twice_area = (b - a).cross(c - a).norm();
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  return longest > 0.0 ? twice_area / longest : 0.0;
}

}  // namespace

uint32_t required_iterations(double inlier_ratio, double confidence, uint32_t max_iterations) {
  const double w = std::clamp(inlier_ratio, 0.0, 1.0);
  const double p_good_sample = w * w * w;
  if (p_good_sample >= 1.0) return std::min<uint32_t>(1, max_iterations);
  if (p_good_sample <= 0.0) return max_iterations;
  // log1p keeps precision when w^3 is tiny (log(1 - 1e-9) would round to 0 -> infinity).
  const double n = std::log(1.0 - confidence) / std::log1p(-p_good_sample);
  if (!(n < static_cast<double>(max_iterations))) return max_iterations;
  return std::max<uint32_t>(1, static_cast<uint32_t>(std::ceil(n)));
}

void RigidRansac::collect_usable(const PointPairs& pairs) {
  usable_.clear();
  tolerance_m_.clear();
  usable_.reserve(pairs.size());
  tolerance_m_.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (!is_finite(pairs.p_prev_m[i]) || !is_finite(pairs.p_cur_m[i])) continue;
    usable_.push_back(static_cast<uint32_t>(i));
    tolerance_m_.push_back(options_.inlier_threshold_m +
                           options_.inlier_threshold_range_fraction * pairs.p_cur_m[i].norm());
  }
}

std::array<uint32_t, 3> RigidRansac::draw_sample(std::mt19937_64& rng) const {
  // Positions into usable_, pairwise distinct. mt19937_64's output sequence is fixed by the
  // standard, and so is `% n` (unlike std::uniform_int_distribution): same seed, same samples
  // on every platform. The modulo bias is < n / 2^64.
  const uint64_t n = usable_.size();
  std::array<uint32_t, 3> s{};
  s[0] = static_cast<uint32_t>(rng() % n);
  do s[1] = static_cast<uint32_t>(rng() % n);
  while (s[1] == s[0]);
  do s[2] = static_cast<uint32_t>(rng() % n);
  while (s[2] == s[0] || s[2] == s[1]);
  return s;
}

std::optional<RigidMotion> RigidRansac::solve_minimal_sample(const PointPairs& pairs,
                                                             const std::array<uint32_t, 3>& sample) const {
  std::array<uint32_t, 3> idx{};
  std::array<double, 3> tol{};
  for (int k = 0; k < 3; ++k) {
    idx[k] = usable_[sample[k]];
    tol[k] = tolerance_m_[sample[k]];
  }
  // Rigid motions preserve distances: two inliers i, j satisfy
  // | |p_prev_i - p_prev_j| - |p_cur_i - p_cur_j| | < tol_i + tol_j (triangle inequality).
  // A sample failing this holds an outlier; skip it before solving.
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const double d_prev = (pairs.p_prev_m[idx[a]] - pairs.p_prev_m[idx[b]]).norm();
    const double d_cur = (pairs.p_cur_m[idx[a]] - pairs.p_cur_m[idx[b]]).norm();
    if (std::abs(d_prev - d_cur) >= tol[a] + tol[b]) return std::nullopt;
  }
  // Nearly collinear samples leave the rotation about their line undetermined to within
  // ~tolerance / height radians: require a height above the largest tolerance in both clouds.
  const double min_height_m = std::max({tol[0], tol[1], tol[2]});
  if (smallest_triangle_height_m(pairs.p_prev_m[idx[0]], pairs.p_prev_m[idx[1]], pairs.p_prev_m[idx[2]]) < min_height_m ||
      smallest_triangle_height_m(pairs.p_cur_m[idx[0]], pairs.p_cur_m[idx[1]], pairs.p_cur_m[idx[2]]) < min_height_m)
    return std::nullopt;
  return fit_umeyama(pairs, IndexSpan(idx), /*use_weights=*/false).T_prev_cur;
}

RigidRansac::Score RigidRansac::score_hypothesis(const PointPairs& pairs, const RigidMotion& T,
                                                 std::size_t inliers_to_beat) const {
  Score s;
  const std::size_t n = usable_.size();
  for (std::size_t k = 0; k < n; ++k) {
    // Stop once even all remaining pairs could not reach the count to beat (ties still finish,
    // the cost decides them).
    if (s.inliers + (n - k) < inliers_to_beat) break;
    const uint32_t i = usable_[k];
    const double r2 = (pairs.p_prev_m[i] - T.apply(pairs.p_cur_m[i])).squaredNorm();
    const double tol2 = tolerance_m_[k] * tolerance_m_[k];
    if (r2 < tol2) {
      ++s.inliers;
      s.cost += r2 / tol2;
    }
  }
  return s;
}

void RigidRansac::classify(const PointPairs& pairs, const RigidMotion& T, std::vector<uint32_t>& inliers) const {
  inliers.clear();
  for (std::size_t k = 0; k < usable_.size(); ++k) {
    const uint32_t i = usable_[k];
    // Same test as score_hypothesis (squared), so counts agree exactly.
    const double r2 = (pairs.p_prev_m[i] - T.apply(pairs.p_cur_m[i])).squaredNorm();
    if (r2 < tolerance_m_[k] * tolerance_m_[k]) inliers.push_back(i);
  }
}

void RigidRansac::refit_and_reclassify(const PointPairs& pairs, RansacResult& result) {
  // Least squares on all inliers of the best sample, then one re-classification with it. Keep
  // the refit unless it explains fewer pairs than the sample model did (e.g. it was pulled by a
  // structured group of near-threshold outliers).
  classify(pairs, result.T_prev_cur, result.inliers);
  if (result.inliers.size() < 3) return;
  const UmeyamaFit refit = fit_umeyama(pairs, IndexSpan(result.inliers), /*use_weights=*/false);
  classify(pairs, refit.T_prev_cur, refit_inliers_);
  if (refit_inliers_.size() >= result.inliers.size()) {
    result.T_prev_cur = refit.T_prev_cur;
    result.inliers.swap(refit_inliers_);
  }
}

void RigidRansac::estimate(const PointPairs& pairs, const std::optional<RigidMotion>& hint, RansacResult& result) {
  result.status = RansacStatus::no_consensus;
  result.message.clear();
  result.inliers.clear();
  result.iterations = 0;
  result.best_iteration = 0;
  result.hint_was_best = false;
  result.T_prev_cur = RigidMotion{};

  collect_usable(pairs);
  result.usable = usable_.size();
  char msg[256];
  if (usable_.size() < 3) {
    std::snprintf(msg, sizeof msg, "ransac: %zu usable correspondences (%zu given, %zu non-finite), at least 3 needed",
                  usable_.size(), pairs.size(), pairs.size() - usable_.size());
    result.status = RansacStatus::too_few_usable;
    result.message = msg;
    return;
  }

  Score best;
  bool have_model = false;
  if (hint) {
    best = score_hypothesis(pairs, *hint, 0);
    result.T_prev_cur = *hint;
    result.hint_was_best = have_model = best.inliers > 0;
  }
  const double n_usable = static_cast<double>(usable_.size());
  uint32_t needed = required_iterations(best.inliers / n_usable, options_.confidence, options_.max_iterations);
  if (!have_model) needed = options_.max_iterations;

  std::mt19937_64 rng(options_.seed);
  while (result.iterations < needed) {
    ++result.iterations;
    const auto model = solve_minimal_sample(pairs, draw_sample(rng));
    if (!model) continue;
    const Score s = score_hypothesis(pairs, *model, best.inliers);
    if (!s.better_than(best)) continue;
    best = s;
    have_model = true;
    result.T_prev_cur = *model;
    result.best_iteration = result.iterations;
    result.hint_was_best = false;
    needed = required_iterations(best.inliers / n_usable, options_.confidence, options_.max_iterations);
  }

  if (have_model) refit_and_reclassify(pairs, result);
  if (!have_model || result.inliers.size() < options_.min_inliers) {
    std::snprintf(msg, sizeof msg,
                  "ransac: best consensus %zu of %zu usable correspondences is below min_inliers=%zu "
                  "(%u samples, threshold %.3g m + %.3g x range)",
                  result.inliers.size(), usable_.size(), options_.min_inliers, result.iterations,
                  options_.inlier_threshold_m, options_.inlier_threshold_range_fraction);
    result.status = RansacStatus::no_consensus;
    result.message = msg;
    result.inliers.clear();
    return;
  }
  result.status = RansacStatus::ok;
}

}  // namespace lvo::geometry
