// Pose solver "umeyama": closed-form weighted least-squares rigid alignment (Umeyama 1991 /
// Kabsch with the reflection fix) on the inliers, a degeneracy check on the point spread, and an
// optional robust Levenberg-Marquardt refinement. The math lives in lvo_geometry_common.
//
// T_prev_cur_init is not used: the closed form is the global least-squares optimum and the
// refinement starts from it. When the host deskews the scans and gives the points' firing times,
// the step is refined together with the current sweep's velocity (sweep_velocity_refine.hpp).
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "lvo/geometry/abi_points.hpp"
#include "lvo/geometry/abi_solve_input.hpp"
#include "lvo/geometry/robust_refine.hpp"
#include "lvo/geometry/umeyama.hpp"
#include "lvo/sdk/eigen.hpp"
#include "lvo/sdk/plugin.hpp"
#include "lvo/geometry/sweep_velocity_refine.hpp"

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
        ParamSpec::Bool("continuous_time", true,
                        "With runner.deskew: also estimate the sensor's velocity during the current sweep from the "
                        "points' firing times (a hand-held sensor's pitch and roll change within one sweep)."),
        ParamSpec::Double("sweep_point_sigma_m", 0.03, 1e-4, 10.0, "m",
                          "Continuous-time fit: correspondence noise (Huber threshold)."),
        ParamSpec::Double("sweep_prior_deg_per_s", 30.0, 0.01, 1e4, "deg/s",
                          "Continuous-time fit: how far the sweep's angular velocity may leave the host's guess without evidence."),
        ParamSpec::Double("sweep_prior_m_per_s", 0.01, 1e-6, 100.0, "m/s",
                          "Continuous-time fit: the same for the linear velocity. Small because a walker's or vehicle's speed "
                          "changes little within one sweep, and a free linear term trades off against the step's translation."),
    };
  }

  explicit UmeyamaSolver(const lvo::sdk::Params& params)
      : use_weights_(params.get_bool("use_weights")),
        continuous_time_(params.get_bool("continuous_time")),
        limits_(lvo::geometry::degeneracy_limits_from(params)),
        refine_(refine_from(params)) {
    sweep_.point_sigma_m = params.get_double("sweep_point_sigma_m");
    sweep_.prior_sigma_angular_rad_per_s = params.get_double("sweep_prior_deg_per_s") * M_PI / 180.0;
    sweep_.use_weights = use_weights_;
    sweep_.prior_sigma_linear_m_per_s = params.get_double("sweep_prior_m_per_s");
  }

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
    out.rmse_m = lvo::geometry::rmse_m(pairs, subset_, T);
    const bool has_times = LVO_HAS_FIELD(&input, lvo_solve_input, time_cur_s) && input.time_cur_s != nullptr;
    if (continuous_time_ && has_times && LVO_HAS_FIELD(&out, lvo_pose_out, sweep_velocity_correction)) {
      const Eigen::Vector3d applied_angular(input.deskew_velocity_cur[0], input.deskew_velocity_cur[1],
                                            input.deskew_velocity_cur[2]);
      const Eigen::Vector3d applied_linear(input.deskew_velocity_cur[3], input.deskew_velocity_cur[4],
                                           input.deskew_velocity_cur[5]);
      const auto fit_ct = lvo::geometry::refine_with_sweep_velocity(
          pairs, subset_, std::span<const double>(input.time_cur_s, input.count), applied_angular, applied_linear, T,
          sweep_);
      if (fit_ct.T_prev_cur.matrix().allFinite() && fit_ct.angular_correction_rad_per_s.allFinite() &&
          fit_ct.linear_correction_m_per_s.allFinite()) {
        T = fit_ct.T_prev_cur;
        out.rmse_m = fit_ct.rmse_m;
        out.has_sweep_velocity = 1;
        for (int k = 0; k < 3; ++k) {
          out.sweep_velocity_correction[k] = fit_ct.angular_correction_rad_per_s[k];
          out.sweep_velocity_correction[3 + k] = fit_ct.linear_correction_m_per_s[k];
        }
      }
    }
    lvo::sdk::to_array(T.matrix(), out.T_prev_cur);
  }

 private:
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

  static void check_input(const lvo_solve_input& input) { lvo::geometry::check_solve_input(input, "umeyama"); }

  void select_usable(const lvo_solve_input& input, const lvo::geometry::PointPairs& pairs) {
    lvo::geometry::select_usable_pairs(input, pairs, use_weights_, subset_);
  }

  bool use_weights_;
  bool continuous_time_;
  lvo::geometry::SweepRefineOptions sweep_;
  lvo::geometry::DegeneracyLimits limits_;
  lvo::geometry::RefineOptions refine_;
  lvo::geometry::AbiPointBuffer points_;
  std::vector<uint32_t> subset_;
};

}  // namespace

LVO_PLUGIN_LIBRARY("solver_umeyama", lvo::sdk::describe<UmeyamaSolver>())
