#include "graph/suggest.hpp"

#include <algorithm>

namespace lvo::graph {

namespace {
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, word.size() / 3) + 1;  // beyond this it is not a typo
  for (const std::string& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates, bool list_all) {
  std::string out;
  const std::string best = closest_name(word, candidates);
  if (!best.empty()) out += " (did you mean '" + best + "'?)";
  if (list_all) {
    out += candidates.empty() ? "; none available" : "; expected one of: ";
    for (size_t i = 0; i < candidates.size(); ++i) out += (i ? ", " : "") + candidates[i];
  }
  return out;
}

}  // namespace lvo::graph
