#pragma once
// RANSAC over 3D-3D correspondences with a 3-point rigid model (Fischler & Bolles 1981;
// adaptive sample count as in Hartley & Zisserman, "Multiple View Geometry", 2nd ed., sec. 4.7.1).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "lvo/geometry/rigid_motion.hpp"

namespace lvo::geometry {

struct RansacOptions {
  /// Pair i is an inlier of (R, t) if |p_prev - (R p_cur + t)| < threshold_m + fraction * |p_cur|
  /// (lifted points get noisier with range: angular quantisation of the pixel grid).
  double inlier_threshold_m = 0.1;
  double inlier_threshold_range_fraction = 0.01;
  /// Probability of drawing at least one all-inlier sample; drives the adaptive sample count.
  double confidence = 0.999;
  uint32_t max_iterations = 2000;
  uint64_t seed = 1;
  std::size_t min_inliers = 8;
};

enum class RansacStatus {
  ok,
  too_few_usable,  ///< fewer than 3 correspondences with finite coordinates
  no_consensus,    ///< the best model has fewer than min_inliers inliers
};

struct RansacResult {
  RansacStatus status = RansacStatus::no_consensus;
  std::string message;            ///< why, with the numbers (failures only)
  RigidMotion T_prev_cur;         ///< model the inliers agree with (status ok)
  std::vector<uint32_t> inliers;  ///< ascending; reuse the result object to reuse its capacity
  uint32_t iterations = 0;        ///< random minimal samples drawn (the hint is not counted)
  uint32_t best_iteration = 0;    ///< 1-based sample that gave the best hypothesis (0: the hint)
  std::size_t usable = 0;         ///< correspondences with finite coordinates
  bool hint_was_best = false;     ///< the motion hint beat every random sample
};

/// N = log(1 - confidence) / log(1 - w^3) samples give an all-inlier 3-sample with probability
/// `confidence` when a fraction w of the data are inliers (H&Z eq. 4.18), capped at max.
uint32_t required_iterations(double inlier_ratio, double confidence, uint32_t max_iterations);

class RigidRansac {
 public:
  explicit RigidRansac(const RansacOptions& options) : options_(options) {}

  /// Deterministic: the generator restarts from options.seed on every call, so a result depends
  /// on its input only (not on earlier calls). `hint`, if given, is scored first as one extra
  /// hypothesis. Buffers are reused across calls.
  void estimate(const PointPairs& pairs, const std::optional<RigidMotion>& hint, RansacResult& result);

  const RansacOptions& options() const { return options_; }

 private:
  struct Score {
    std::size_t inliers = 0;
    double cost = 0.0;  ///< sum over inliers of (|r| / tolerance)^2, breaks ties (MSAC-like)
    bool better_than(const Score& o) const { return inliers > o.inliers || (inliers == o.inliers && cost < o.cost); }
  };

  void collect_usable(const PointPairs& pairs);
  std::array<uint32_t, 3> draw_sample(std::mt19937_64& rng) const;
  std::optional<RigidMotion> solve_minimal_sample(const PointPairs& pairs, const std::array<uint32_t, 3>& sample) const;
  Score score_hypothesis(const PointPairs& pairs, const RigidMotion& T, std::size_t inliers_to_beat) const;
  void classify(const PointPairs& pairs, const RigidMotion& T, std::vector<uint32_t>& inliers) const;
  void refit_and_reclassify(const PointPairs& pairs, RansacResult& result);

  RansacOptions options_;
  std::vector<uint32_t> usable_;         ///< indices with finite coordinates, ascending
  std::vector<double> tolerance_m_;      ///< inlier tolerance per usable_ entry
  std::vector<uint32_t> refit_inliers_;  ///< scratch for the re-classification
};

}  // namespace lvo::geometry
