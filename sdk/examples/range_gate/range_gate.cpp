// Example plugin (outlier rejector "range_gate"): keeps a 3D correspondence only if the two
// points' ranges differ by less than max_range_change_m. Between consecutive scans the sensor
// moves little, so a match whose range jumps by metres is almost surely wrong. A complete plugin
// in ~50 lines: parameters with units and bounds, state owned by the instance, errors as
// exceptions (the SDK turns them into status codes; nothing crosses the C boundary).
#include <cmath>
#include <string>
#include <vector>

#include <lvo/sdk/plugin.hpp>

namespace {

class RangeGate final : public lvo::sdk::OutlierRejector {
 public:
  static constexpr const char* kName = "range_gate";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Keeps correspondences whose range changes by less than a gate.";

  static std::vector<lvo::sdk::ParamSpec> parameters() {
    return {lvo::sdk::ParamSpec::Double("max_range_change_m", 1.0, 0.0, 100.0, "m",
                                        "Largest range change between the two scans for a kept correspondence."),
            lvo::sdk::ParamSpec::Int("min_kept", 3, 0, 1000000, "",
                                     "Fewer kept correspondences than this is reported as insufficient data.")};
  }

  explicit RangeGate(const lvo::sdk::Params& params)
      : max_change_m_(params.get_double("max_range_change_m")), min_kept_(params.get_int("min_kept")) {}

  void reject(const lvo_reject_input& input, lvo_inliers_out& out) override {
    kept_.clear();
    for (uint64_t i = 0; i < input.count; ++i) {
      const lvo_correspondence_3d& c = input.correspondences[i];
      const double r_prev = std::sqrt(c.p_prev[0] * c.p_prev[0] + c.p_prev[1] * c.p_prev[1] + c.p_prev[2] * c.p_prev[2]);
      const double r_cur = std::sqrt(c.p_cur[0] * c.p_cur[0] + c.p_cur[1] * c.p_cur[1] + c.p_cur[2] * c.p_cur[2]);
      if (std::abs(r_prev - r_cur) < max_change_m_) kept_.push_back(static_cast<uint32_t>(i));
    }
    if (static_cast<int64_t>(kept_.size()) < min_kept_)
      throw lvo::sdk::InsufficientData("range_gate kept " + std::to_string(kept_.size()) + " of " +
                                       std::to_string(input.count) + " correspondences");
    out.indices = kept_.data();  // owned by this instance, valid until the next call
    out.count = kept_.size();
    out.has_model = 0;
  }

 private:
  double max_change_m_;
  int64_t min_kept_;
  std::vector<uint32_t> kept_;
};

}  // namespace

LVO_PLUGIN_LIBRARY("example_range_gate", lvo::sdk::describe<RangeGate>())
