#pragma once
// Header-only checks every pose solver applies to its lvo_solve_input (plugins only: it throws
// the SDK's exceptions, which the plugin wrapper turns into status codes).
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "lvo/geometry/rigid_motion.hpp"
#include "lvo/geometry/umeyama.hpp"
#include "lvo/sdk/plugin.hpp"

namespace lvo::geometry {

/// Throws InvalidInput (message starting with `solver`) for a null array with a count, more
/// correspondences than 32-bit indices address, or an index out of range.
inline void check_solve_input(const lvo_solve_input& input, const std::string& solver) {
  if (input.count > 0 && input.correspondences == nullptr)
    throw lvo::sdk::InvalidInput(solver + ": correspondences is NULL with count > 0");
  if (input.count > std::numeric_limits<uint32_t>::max())
    throw lvo::sdk::InvalidInput(solver + ": more correspondences than 32-bit indices can address");
  if (input.indices == nullptr) return;
  for (uint64_t k = 0; k < input.index_count; ++k)
    if (input.indices[k] >= input.count)
      throw lvo::sdk::InvalidInput(solver + ": index " + std::to_string(input.indices[k]) + " >= count " +
                                   std::to_string(input.count));
}

/// input.indices (or all), minus pairs with non-finite coordinates or, when weighting, a
/// non-finite or non-positive weight.
inline void select_usable_pairs(const lvo_solve_input& input, const PointPairs& pairs, bool use_weights,
                                std::vector<uint32_t>& subset) {
  subset.clear();
  const uint64_t n = input.indices ? input.index_count : input.count;
  subset.reserve(n);
  for (uint64_t k = 0; k < n; ++k) {
    const uint32_t i = input.indices ? input.indices[k] : static_cast<uint32_t>(k);
    if (!pairs.p_prev_m[i].allFinite() || !pairs.p_cur_m[i].allFinite()) continue;
    if (use_weights && !(std::isfinite(pairs.weight[i]) && pairs.weight[i] > 0.0)) continue;
    subset.push_back(i);
  }
}

/// The degeneracy limits from a solver's min_correspondences / min_condition / min_relative_spread.
inline DegeneracyLimits degeneracy_limits_from(const lvo::sdk::Params& params) {
  DegeneracyLimits l;
  l.min_correspondences = static_cast<std::size_t>(params.get_int("min_correspondences"));
  l.min_shape_condition = params.get_double("min_condition");
  l.min_relative_spread = params.get_double("min_relative_spread");
  return l;
}

}  // namespace lvo::geometry
