// Pose solver "p2plane": the feature estimate (Umeyama on the RANSAC inliers, or the runner's
// motion hint with `seed: hint`) refined by dense point-to-plane alignment of the two organized
// scans with projective data association (lvo/p2plane/point_to_plane_solver.hpp), with the
// feature inliers kept in the cost.
//
// Never worse than the seed: when the dense part cannot work (no scans, too few associations, a
// result far from the seed) from the feature seed nor (retry_from_hint) from the runner's
// prediction, the feature solution is returned as umeyama would return it. The two
// cases are told apart by the pose: dense -> rmse_m is the point-to-plane RMS (mm level),
// num_used = dense residuals + feature pairs, condition from the combined normal matrix;
// fallback -> rmse_m is the feature point-to-point RMS, num_used = feature pairs, condition the
// feature spread's. INSUFFICIENT_DATA only when no seed exists (degenerate features and no
// usable hint) or when the dense part failed without a feature solution to fall back to.
//
// T_prev_cur_init is not used: Umeyama on the inliers is the least-squares optimum of the same
// pairs RANSAC's model was fitted to.
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "lvo/geometry/abi_points.hpp"
#include "lvo/geometry/abi_solve_input.hpp"
#include "lvo/geometry/umeyama.hpp"
#include "lvo/p2plane/point_to_plane_solver.hpp"
#include "lvo/sdk/eigen.hpp"
#include "lvo/sdk/plugin.hpp"

namespace {

using lvo::sdk::ParamSpec;
constexpr double kDegToRad = std::numbers::pi / 180.0;

class PointToPlaneSolverPlugin final : public lvo::sdk::PoseSolver {
 public:
  static constexpr const char* kName = "p2plane";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Feature seed refined by dense point-to-plane Gauss-Newton on the organized range images (projective association, "
      "robust kernel, feature terms kept in the cost).";

  static std::vector<ParamSpec> parameters() {
    return {
        ParamSpec::String("seed", "features", "features|hint",
                          "Start from Umeyama on the feature inliers, or from the runner's constant-velocity hint "
                          "(geometry-only demos; the features are then only the fallback)."),
        ParamSpec::Bool("retry_from_hint", true,
                        "When the dense alignment from the feature seed fails (too few inliers, or it ends too far from the "
                        "seed), try once more from the runner's motion prediction before returning the feature solution."),
        ParamSpec::Int("row_stride", 2, 1, 64, "px", "Dense term uses every row_stride-th row of the current scan."),
        ParamSpec::Int("col_stride", 4, 1, 256, "px", "... and every col_stride-th column; larger is faster, noisier."),
        ParamSpec::Int("window_rows", 0, 0, 8, "px",
                       "Association window: +-rows searched around the projected pixel for the point nearest to the "
                       "ray; the beam model maps undistorted points to their own pixel, widen it for deskewed input."),
        ParamSpec::Int("window_cols", 1, 0, 16, "px", "Association window: +-columns."),
        ParamSpec::Double("min_range_m", 1.0, 0.0, 1000.0, "m",
                          "Nearer current-scan pixels are skipped (a handheld sensor's operator moves with it)."),
        ParamSpec::Double("max_range_m", 150.0, 0.1, 10000.0, "m", "Further current-scan pixels are skipped."),
        ParamSpec::Double("max_distance_m", 1.5, 1e-3, 100.0, "m",
                          "Associations whose points are further apart are dropped; above the seed's error."),
        ParamSpec::String("robust_kernel", "geman_mcclure", "geman_mcclure|huber", "Kernel of the point-to-plane residuals."),
        ParamSpec::Double("kernel_scale_start_m", 0.4, 1e-4, 10.0, "m",
                          "Kernel scale of the first iteration, halved every iteration: the seed's error it can still pull in "
                          "(a feature seed is sometimes a degree off: 17 cm at 10 m)."),
        ParamSpec::Double("kernel_scale_end_m", 0.02, 1e-4, 10.0, "m",
                          "Final kernel scale; about the range noise (also the inlier gate of rmse_m / 3)."),
        ParamSpec::Int("max_iterations", 8, 1, 100, "", "Gauss-Newton iterations at most (associations redone while the steps are large)."),
        ParamSpec::Double("convergence_translation_m", 1e-4, 0.0, 1.0, "m",
                          "Stop once a step translates less than this and rotates less than convergence_rotation_deg."),
        ParamSpec::Double("convergence_rotation_deg", 5e-4, 0.0, 10.0, "deg", "See convergence_translation_m."),
        ParamSpec::Int("min_associations", 300, 6, 100000000, "",
                       "Fewer dense residuals: the feature solution is returned instead."),
        ParamSpec::Int("normal_step_px", 1, 1, 8, "px",
                       "Neighbour distance of the image-neighbourhood normals (larger: smoother, blurs edges)."),
        ParamSpec::Double("normal_min_baseline_m", 0.0, 0.0, 10.0, "m",
                          "Normals from neighbours at least this far apart (the pixel step grows at short range, up to 8 px): "
                          "near the sensor adjacent pixels are millimetres apart and their range noise scatters the normals; 0 = normal_step_px everywhere."),
        ParamSpec::Double("max_depth_jump_fraction", 0.1, 0.0, 10.0, "",
                          "Neighbouring ranges differing by more than this fraction are a depth edge (no normal, no sample)."),
        ParamSpec::Double("plane_tolerance_m", 0.02, 0.0, 10.0, "m",
                          "A normal's neighbours must lie this close to its plane (plus plane_tolerance_fraction)."),
        ParamSpec::Double("plane_tolerance_fraction", 0.15, 0.0, 10.0, "",
                          "... plus this fraction of their distance; rejects corners and clutter."),
        ParamSpec::Double("feature_weight", 0.1, 0.0, 1e6, "",
                          "Weight of one feature pair relative to one dense residual: lifted features are noisier (cm) than "
                          "the dense points and only have to hold what the geometry cannot observe; 0 = point-to-plane alone."),
        ParamSpec::Double("feature_kernel_scale_m", 0.05, 1e-4, 10.0, "m", "Huber scale of the feature residuals."),
        ParamSpec::Bool("use_weights", true, "Weight each feature pair by its weight field (lifting confidence)."),
        ParamSpec::Double("degenerate_eigenvalue_ratio", 1e-5, 0.0, 1.0, "",
                          "Directions with less information than this fraction of the best one keep the seed (numerically "
                          "singular ones; with continuous time a rotation against the angular velocity sits at 1e-3..3e-3)."),
        ParamSpec::Double("max_correction_m", 0.5, 0.0, 100.0, "m",
                          "A dense result further from the seed is not trusted (feature solution instead)."),
        ParamSpec::Double("max_correction_deg", 5.0, 0.0, 180.0, "deg", "... or turned more than this."),
        ParamSpec::Bool("continuous_time", true,
                        "With runner.deskew: also estimate the current sweep's velocity (what the host's guess missed: "
                        "a hand-held sensor pitches and rolls within one sweep) and report it back."),
        ParamSpec::Double("sweep_prior_deg_per_s", 30.0, 0.01, 1e4, "deg/s",
                          "Continuous time: how far the sweep's angular velocity may leave the host's guess without evidence."),
        ParamSpec::Double("sweep_prior_m_per_s", 0.05, 1e-6, 100.0, "m/s",
                          "... and its linear velocity (small: within one sweep it trades off against the step's translation)."),
        ParamSpec::Int("min_correspondences", 6, 3, 1000000, "",
                       "Feature seed: fewer usable pairs is no seed (as umeyama)."),
        ParamSpec::Double("min_condition", 1e-3, 0.0, 1.0, "",
                          "Feature seed: smallest accepted spread condition (l0+l1)/(l1+l2) (as umeyama)."),
        ParamSpec::Double("min_relative_spread", 0.02, 0.0, 10.0, "",
                          "Feature seed: smallest accepted lever arm / RMS range (as umeyama)."),
    };
  }

  explicit PointToPlaneSolverPlugin(const lvo::sdk::Params& params)
      : seed_from_hint_(params.get_string("seed") == "hint"),
        retry_from_hint_(params.get_bool("retry_from_hint")),
        continuous_time_(params.get_bool("continuous_time")),
        use_weights_(params.get_bool("use_weights")),
        limits_(lvo::geometry::degeneracy_limits_from(params)),
        solver_(options_from(params)) {}

  void solve(const lvo_solve_input& input, lvo_pose_out& out) override {
    check_input(input);
    const lvo::geometry::PointPairs pairs = points_.assign(input.correspondences, input.count);
    select_usable(input, pairs);
    const lvo::geometry::UmeyamaFit fit = lvo::geometry::fit_umeyama(pairs, subset_, use_weights_);
    const std::optional<std::string> feature_problem = lvo::geometry::degeneracy_reason(fit, limits_);
    const std::optional<lvo::geometry::RigidMotion> hint = usable_hint(input);

    lvo::geometry::RigidMotion seed;
    if (seed_from_hint_ && hint) seed = *hint;
    else if (!feature_problem) seed = fit.T_prev_cur;
    else throw lvo::sdk::InsufficientData("p2plane: no seed: " + *feature_problem);

    set_sweeps(input, out);
    lvo::p2plane::FeatureTerms features{pairs, subset_};
    if (cur_sweep_.active()) features.time_cur_s = std::span<const double>(input.time_cur_s, input.count);
    lvo::p2plane::DenseResult dense =
        solver_.solve(cloud_of(input.scan_prev), cloud_of(input.scan_cur), features, seed, &prev_sweep_, &cur_sweep_);
    // A feature seed can be far off when RANSAC settled on outliers (half the matches on a
    // corridor corner); the host's constant-velocity prediction is a second, independent seed.
    if (!dense.dense_ok && retry_from_hint_ && hint && !seed_from_hint_) {
      lvo::p2plane::DenseResult retry =
          solver_.solve(cloud_of(input.scan_prev), cloud_of(input.scan_cur), features, *hint, &prev_sweep_, &cur_sweep_);
      if (retry.dense_ok) dense = std::move(retry);
    }
    if (dense.dense_ok) {
      lvo::sdk::to_array(dense.T_prev_cur.matrix(), out.T_prev_cur);
      out.rmse_m = dense.rmse_m;
      out.condition = dense.condition;
      out.num_used = dense.associations + dense.features_used;
      if (dense.has_sweep_velocity) {
        out.has_sweep_velocity = 1;
        for (int k = 0; k < 3; ++k) {
          out.sweep_velocity_correction[k] = dense.angular_correction_rad_per_s[k];
          out.sweep_velocity_correction[3 + k] = dense.linear_correction_m_per_s[k];
        }
        if (dense.has_deskew_response && LVO_HAS_FIELD(&out, lvo_pose_out, deskew_response)) {
          out.has_deskew_response = 1;
          Eigen::Map<Eigen::Matrix<double, 12, 18, Eigen::RowMajor>>(out.deskew_response) = dense.deskew_response;
        }
      }
      return;
    }
    if (feature_problem)
      throw lvo::sdk::InsufficientData("p2plane: dense alignment failed (" + dense.failure + ") and no feature solution (" +
                                       *feature_problem + ")");
    lvo::sdk::to_array(fit.T_prev_cur.matrix(), out.T_prev_cur);
    out.rmse_m = lvo::geometry::rmse_m(pairs, subset_, fit.T_prev_cur);
    out.condition = fit.spread.shape_condition;
    out.num_used = fit.num_used;
  }

 private:
  static lvo::p2plane::SolverOptions options_from(const lvo::sdk::Params& params) {
    lvo::p2plane::SolverOptions o;
    o.samples.row_stride = static_cast<int>(params.get_int("row_stride"));
    o.samples.col_stride = static_cast<int>(params.get_int("col_stride"));
    o.samples.min_range_m = params.get_double("min_range_m");
    o.samples.max_range_m = params.get_double("max_range_m");
    o.samples.max_depth_jump_fraction = params.get_double("max_depth_jump_fraction");
    o.normals.step_px = static_cast<int>(params.get_int("normal_step_px"));
    o.normals.min_baseline_m = params.get_double("normal_min_baseline_m");
    o.normals.max_depth_jump_fraction = params.get_double("max_depth_jump_fraction");
    o.normals.plane_tolerance_m = params.get_double("plane_tolerance_m");
    o.normals.plane_tolerance_fraction = params.get_double("plane_tolerance_fraction");
    o.window_rows = static_cast<int>(params.get_int("window_rows"));
    o.window_cols = static_cast<int>(params.get_int("window_cols"));
    o.max_distance_m = params.get_double("max_distance_m");
    const std::string kernel = params.get_string("robust_kernel");
    if (kernel == "geman_mcclure") o.kernel = lvo::p2plane::DenseKernel::geman_mcclure;
    else if (kernel == "huber") o.kernel = lvo::p2plane::DenseKernel::huber;
    else throw lvo::sdk::BadParameter("p2plane: unknown robust_kernel '" + kernel + "'");
    o.kernel_scale_start_m = params.get_double("kernel_scale_start_m");
    o.kernel_scale_end_m = params.get_double("kernel_scale_end_m");
    if (o.kernel_scale_end_m > o.kernel_scale_start_m)
      throw lvo::sdk::BadParameter("p2plane: kernel_scale_end_m must not exceed kernel_scale_start_m");
    o.max_iterations = static_cast<int>(params.get_int("max_iterations"));
    o.convergence_translation_m = params.get_double("convergence_translation_m");
    o.convergence_rotation_rad = params.get_double("convergence_rotation_deg") * kDegToRad;
    o.min_associations = static_cast<std::size_t>(params.get_int("min_associations"));
    o.feature_weight = params.get_double("feature_weight");
    o.feature_kernel_scale_m = params.get_double("feature_kernel_scale_m");
    o.use_feature_weights = params.get_bool("use_weights");
    o.degenerate_eigenvalue_ratio = params.get_double("degenerate_eigenvalue_ratio");
    o.max_correction_m = params.get_double("max_correction_m");
    o.max_correction_rad = params.get_double("max_correction_deg") * kDegToRad;
    o.sweep_prior_angular_rad_per_s = params.get_double("sweep_prior_deg_per_s") * kDegToRad;
    o.sweep_prior_linear_m_per_s = params.get_double("sweep_prior_m_per_s");
    return o;
  }

  static void check_input(const lvo_solve_input& input) { lvo::geometry::check_solve_input(input, "p2plane"); }

  void select_usable(const lvo_solve_input& input, const lvo::geometry::PointPairs& pairs) {
    lvo::geometry::select_usable_pairs(input, pairs, use_weights_, subset_);
  }

  /// The runner's prediction (ABI 1.1 field; older hosts do not have it), if finite.
  static std::optional<lvo::geometry::RigidMotion> usable_hint(const lvo_solve_input& input) {
    if (!LVO_HAS_FIELD(&input, lvo_solve_input, hint) || input.hint == nullptr) return std::nullopt;
    const lvo_motion_hint& h = *input.hint;
    if (!LVO_HAS_FIELD(&h, lvo_motion_hint, T_prev_cur) || h.has_prediction == 0) return std::nullopt;
    const Eigen::Matrix4d T = lvo::sdk::to_matrix(h.T_prev_cur);
    if (!T.allFinite()) return std::nullopt;
    return lvo::geometry::RigidMotion::from_matrix(T);
  }

  /// How the host deskewed the scans (ABI 1.1 deskew_velocity_prev / _cur, given with
  /// time_cur_s only when it did); the current sweep is estimated only if continuous_time and
  /// the host can take the correction back (lvo_pose_out.sweep_velocity_correction).
  void set_sweeps(const lvo_solve_input& input, const lvo_pose_out& out) {
    prev_sweep_.clear();
    cur_sweep_.clear();
    if (!LVO_HAS_FIELD(&input, lvo_solve_input, deskew_velocity_prev) || input.time_cur_s == nullptr) return;
    const lvo_scan_view* prev = input.scan_prev;
    const lvo_scan_view* cur = input.scan_cur;
    const bool has_change = LVO_HAS_FIELD(&input, lvo_solve_input, deskew_change_prev);  // ABI 1.2
    if (prev && LVO_HAS_FIELD(prev, lvo_scan_view, pixel_shift_by_row))
      prev_sweep_.set(input.deskew_velocity_prev, has_change ? input.deskew_change_prev : nullptr,
                      prev->column_timestamp_ns, prev->pixel_shift_by_row, prev->height, prev->width);
    if (continuous_time_ && cur && LVO_HAS_FIELD(cur, lvo_scan_view, pixel_shift_by_row) &&
        LVO_HAS_FIELD(&out, lvo_pose_out, sweep_velocity_correction))
      cur_sweep_.set(input.deskew_velocity_cur, has_change ? input.deskew_change_cur : nullptr, cur->column_timestamp_ns,
                     cur->pixel_shift_by_row, cur->height, cur->width);
  }

  /// The organized view of a scan, or an unusable one (null, empty, missing xyz/valid).
  static lvo::p2plane::OrganizedCloud cloud_of(const lvo_scan_view* scan) {
    lvo::p2plane::OrganizedCloud c;
    if (scan == nullptr || !LVO_HAS_FIELD(scan, lvo_scan_view, valid)) return c;
    if (scan->height <= 0 || scan->width <= 0 || !scan->xyz_m || !scan->valid) return c;
    c.height = scan->height;
    c.width = scan->width;
    c.xyz_m = scan->xyz_m;
    c.range_m = scan->range_m;
    c.valid = scan->valid;
    return c;
  }

  bool seed_from_hint_;
  bool retry_from_hint_;
  bool continuous_time_;
  bool use_weights_;
  lvo::geometry::DegeneracyLimits limits_;
  lvo::p2plane::PointToPlaneSolver solver_;
  lvo::p2plane::SweepUndo prev_sweep_;
  lvo::p2plane::CurrentSweep cur_sweep_;
  lvo::geometry::AbiPointBuffer points_;
  std::vector<uint32_t> subset_;
};

}  // namespace

LVO_PLUGIN_LIBRARY("solver_p2plane", lvo::sdk::describe<PointToPlaneSolverPlugin>())
