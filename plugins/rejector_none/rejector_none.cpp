// Outlier rejector "none": every correspondence is an inlier. The baseline that shows what
// RANSAC buys, and the choice for frontends whose matches are already verified.
#include <numeric>
#include <vector>

#include "lvo/sdk/plugin.hpp"

namespace {

class NoRejection final : public lvo::sdk::OutlierRejector {
 public:
  static constexpr const char* kName = "none";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Keeps every correspondence (no outlier rejection).";
  static std::vector<lvo::sdk::ParamSpec> parameters() { return {}; }

  explicit NoRejection(const lvo::sdk::Params&) {}

  void reject(const lvo_reject_input& input, lvo_inliers_out& out) override {
    indices_.resize(input.count);
    std::iota(indices_.begin(), indices_.end(), 0u);
    out.indices = indices_.data();
    out.count = indices_.size();
    out.has_model = 0;
    out.iterations = 0;
  }

 private:
  std::vector<uint32_t> indices_;
};

}  // namespace

LVO_PLUGIN_LIBRARY("rejector_none", lvo::sdk::describe<NoRejection>())
