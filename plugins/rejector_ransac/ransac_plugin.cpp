// Outlier rejector "ransac": 3-point rigid RANSAC with an adaptive sample count, a range-scaled
// inlier threshold, the motion hint as an extra hypothesis, and a least-squares refit on the
// consensus set. The math lives in lvo_geometry_common (lvo/geometry/ransac.hpp).
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "lvo/geometry/abi_points.hpp"
#include "lvo/geometry/ransac.hpp"
#include "lvo/sdk/eigen.hpp"
#include "lvo/sdk/plugin.hpp"

namespace {

using lvo::sdk::ParamSpec;

class RansacRejector final : public lvo::sdk::OutlierRejector {
 public:
  static constexpr const char* kName = "ransac";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "3-point rigid RANSAC (adaptive iterations, range-scaled threshold, hint hypothesis, inlier refit).";

  static std::vector<ParamSpec> parameters() {
    return {
        ParamSpec::Double("inlier_threshold_m", 0.1, 0.0, 100.0, "m",
                          "Fixed part of the inlier distance |p_prev - T p_cur|; raise for noisy lifting."),
        ParamSpec::Double("inlier_threshold_range_fraction", 0.01, 0.0, 1.0, "",
                          "Range-proportional part: tolerance += fraction * |p_cur| (angular error grows with range)."),
        ParamSpec::Double("confidence", 0.999, 0.5, 0.999999, "",
                          "Probability of drawing one all-inlier sample; sets the adaptive iteration count."),
        ParamSpec::Int("max_iterations", 2000, 1, 1000000, "",
                       "Upper bound on random 3-point samples (80% outliers at 0.999 needs ~860)."),
        ParamSpec::Int("min_inliers", 8, 3, 1000000, "",
                       "Fewer inliers than this in the best model is reported as insufficient data."),
        ParamSpec::Int("seed", 1, 0, std::numeric_limits<int32_t>::max(), "",
                       "Random seed; every call restarts from it, so results are reproducible per frame."),
        ParamSpec::Bool("use_motion_hint", true, "Score the host's predicted motion as one extra hypothesis."),
    };
  }

  explicit RansacRejector(const lvo::sdk::Params& params)
      : ransac_(options_from(params)), use_motion_hint_(params.get_bool("use_motion_hint")) {}

  void reject(const lvo_reject_input& input, lvo_inliers_out& out) override {
    out.indices = nullptr;
    out.count = 0;
    out.has_model = 0;
    out.iterations = 0;
    check_input(input);
    const lvo::geometry::PointPairs pairs = points_.assign(input.correspondences, input.count);
    ransac_.estimate(pairs, hint_of(input), result_);
    out.iterations = result_.iterations;
    if (result_.status != lvo::geometry::RansacStatus::ok) throw lvo::sdk::InsufficientData(result_.message);
    out.indices = result_.inliers.data();
    out.count = result_.inliers.size();
    out.has_model = 1;
    lvo::sdk::to_array(result_.T_prev_cur.matrix(), out.T_prev_cur);
  }

 private:
  static lvo::geometry::RansacOptions options_from(const lvo::sdk::Params& params) {
    lvo::geometry::RansacOptions o;
    o.inlier_threshold_m = params.get_double("inlier_threshold_m");
    o.inlier_threshold_range_fraction = params.get_double("inlier_threshold_range_fraction");
    o.confidence = params.get_double("confidence");
    o.max_iterations = static_cast<uint32_t>(params.get_int("max_iterations"));
    o.min_inliers = static_cast<std::size_t>(params.get_int("min_inliers"));
    o.seed = static_cast<uint64_t>(params.get_int("seed"));
    if (!(o.inlier_threshold_m > 0.0) && !(o.inlier_threshold_range_fraction > 0.0))
      throw lvo::sdk::BadParameter(
          "ransac: inlier_threshold_m and inlier_threshold_range_fraction are both 0: nothing could be an inlier");
    return o;
  }

  static void check_input(const lvo_reject_input& input) {
    if (input.count > 0 && input.correspondences == nullptr)
      throw lvo::sdk::InvalidInput("ransac: correspondences is NULL with count > 0");
    if (input.count > std::numeric_limits<uint32_t>::max())
      throw lvo::sdk::InvalidInput("ransac: more correspondences than 32-bit inlier indices can address");
  }

  std::optional<lvo::geometry::RigidMotion> hint_of(const lvo_reject_input& input) const {
    if (!use_motion_hint_) return std::nullopt;
    if (!LVO_HAS_FIELD(&input, lvo_reject_input, hint) || input.hint == nullptr) return std::nullopt;
    const lvo_motion_hint& h = *input.hint;
    if (!LVO_HAS_FIELD(&h, lvo_motion_hint, T_prev_cur) || h.has_prediction == 0) return std::nullopt;
    const Eigen::Matrix4d T = lvo::sdk::to_matrix(h.T_prev_cur);
    if (!T.allFinite()) return std::nullopt;
    return lvo::geometry::RigidMotion::from_matrix(T);
  }

  lvo::geometry::RigidRansac ransac_;
  bool use_motion_hint_;
  lvo::geometry::AbiPointBuffer points_;
  lvo::geometry::RansacResult result_;
};

}  // namespace

LVO_PLUGIN_LIBRARY("rejector_ransac", lvo::sdk::describe<RansacRejector>())
