// Pose solver "umeyama": closed-form weighted least-squares rigid alignment (Umeyama 1991 /
// Kabsch with the reflection fix) on the inliers, a degeneracy check on the point spread, and an
// optional robust Levenberg-Marquardt refinement. The math lives in lvo_geometry_common.
//
// T_prev_cur_init is not used: the closed form is the global least-squares optimum and the
// refinement starts from it.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "lvo/geometry/abi_points.hpp"
#include "lvo/geometry/robust_refine.hpp"
#include "lvo/geometry/umeyama.hpp"
#include "lvo/sdk/eigen.hpp"
#include "lvo/sdk/plugin.hpp"

namespace {

using lvo::sdk::ParamSpec;

class UmeyamaSolver final : public lvo::sdk::PoseSolver {
 public:
  static constexpr const char* kName = "umeyama";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Closed-form SVD rigid alignment (Umeyama/Kabsch) with degeneracy check and optional robust LM refinement.";

  static std::vector<ParamSpec> parameters() {
    return {
        ParamSpec::Bool("use_weights", true, "Weight each correspondence by its weight field (lifting confidence)."),
        ParamSpec::Int("min_correspondences", 6, 3, 1000000, "",
                       "Fewer usable correspondences than this is reported as insufficient data."),
        ParamSpec::Double("min_condition", 1e-3, 0.0, 1.0, "",
                          "Smallest accepted spread condition (l0+l1)/(l1+l2); 0 = collinear points."),
        ParamSpec::Double("min_relative_spread", 0.02, 0.0, 10.0, "",
                          "Smallest accepted lever arm / RMS range; rejects small far patches."),
        ParamSpec::Int("refine_iterations", 0, 0, 1000, "",
                       "Robust Levenberg-Marquardt steps after the closed form; 0 = off."),
        ParamSpec::String("robust_kernel", "huber", "none|huber|cauchy", "Kernel of the refinement."),
        ParamSpec::Double("robust_scale_m", 0.1, 1e-6, 100.0, "m",
                          "Residual norm where the kernel stops being quadratic; about the inlier noise."),
    };
  }

  explicit UmeyamaSolver(const lvo::sdk::Params& params)
      : use_weights_(params.get_bool("use_weights")), limits_(limits_from(params)), refine_(refine_from(params)) {}

  void solve(const lvo_solve_input& input, lvo_pose_out& out) override {
    check_input(input);
    const lvo::geometry::PointPairs pairs = points_.assign(input.correspondences, input.count);
    select_usable(input, pairs);
    const lvo::geometry::UmeyamaFit fit = lvo::geometry::fit_umeyama(pairs, subset_, use_weights_);
    out.condition = fit.spread.shape_condition;
    out.num_used = fit.num_used;
    if (const auto reason = lvo::geometry::degeneracy_reason(fit, limits_))
      throw lvo::sdk::InsufficientData("umeyama: " + *reason);
    lvo::geometry::RigidMotion T = fit.T_prev_cur;
    if (refine_.max_iterations > 0) T = lvo::geometry::refine_levenberg_marquardt(pairs, subset_, T, refine_);
    lvo::sdk::to_array(T.matrix(), out.T_prev_cur);
    out.rmse_m = lvo::geometry::rmse_m(pairs, subset_, T);
  }

 private:
  static lvo::geometry::DegeneracyLimits limits_from(const lvo::sdk::Params& params) {
    lvo::geometry::DegeneracyLimits l;
    l.min_correspondences = static_cast<std::size_t>(params.get_int("min_correspondences"));
    l.min_shape_condition = params.get_double("min_condition");
    l.min_relative_spread = params.get_double("min_relative_spread");
    return l;
  }

  static lvo::geometry::RefineOptions refine_from(const lvo::sdk::Params& params) {
    lvo::geometry::RefineOptions r;
    r.max_iterations = static_cast<int>(params.get_int("refine_iterations"));
    const std::string kernel = params.get_string("robust_kernel");
    const auto parsed = lvo::geometry::robust_kernel_from_string(kernel);
    if (!parsed) throw lvo::sdk::BadParameter("umeyama: unknown robust_kernel '" + kernel + "'");
    r.kernel = *parsed;
    r.kernel_scale_m = params.get_double("robust_scale_m");
    r.use_weights = params.get_bool("use_weights");
    return r;
  }

  static void check_input(const lvo_solve_input& input) {
    if (input.count > 0 && input.correspondences == nullptr)
      throw lvo::sdk::InvalidInput("umeyama: correspondences is NULL with count > 0");
    if (input.count > std::numeric_limits<uint32_t>::max())
      throw lvo::sdk::InvalidInput("umeyama: more correspondences than 32-bit indices can address");
    if (input.indices == nullptr) return;
    for (uint64_t k = 0; k < input.index_count; ++k)
      if (input.indices[k] >= input.count)
        throw lvo::sdk::InvalidInput("umeyama: index " + std::to_string(input.indices[k]) + " >= count " +
                                     std::to_string(input.count));
  }

  /// input.indices (or all), minus pairs with non-finite coordinates or, when weighting, a
  /// non-finite or non-positive weight.
  void select_usable(const lvo_solve_input& input, const lvo::geometry::PointPairs& pairs) {
    subset_.clear();
    const uint64_t n = input.indices ? input.index_count : input.count;
    subset_.reserve(n);
    for (uint64_t k = 0; k < n; ++k) {
      const uint32_t i = input.indices ? input.indices[k] : static_cast<uint32_t>(k);
      if (!pairs.p_prev_m[i].allFinite() || !pairs.p_cur_m[i].allFinite()) continue;
      if (use_weights_ && !(std::isfinite(pairs.weight[i]) && pairs.weight[i] > 0.0)) continue;
      subset_.push_back(i);
    }
  }

  bool use_weights_;
  lvo::geometry::DegeneracyLimits limits_;
  lvo::geometry::RefineOptions refine_;
  lvo::geometry::AbiPointBuffer points_;
  std::vector<uint32_t> subset_;
};

}  // namespace

LVO_PLUGIN_LIBRARY("solver_umeyama", lvo::sdk::describe<UmeyamaSolver>())
