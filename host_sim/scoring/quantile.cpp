// See quantile.hpp.
#include "host_sim/scoring/quantile.hpp"

#include <algorithm>
#include <cstddef>

namespace loom::host {

double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto i = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * double(sorted.size() - 1) + 0.5);
  return sorted[std::min(i, sorted.size() - 1)];
}

double quantile_of(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return quantile_of_sorted(values, q);
}

}  // namespace loom::host
