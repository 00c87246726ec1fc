// The one quantile of the host tools' reports: nearest rank, the value at
// sorted index round(q * (n - 1)), so the median of an even count is the
// upper middle value and p90 of 10 values is the ninth. 0 when empty.
#pragma once
#include <vector>

namespace loom::host {

// `sorted` ascending.
double quantile_of_sorted(const std::vector<double>& sorted, double q);
// Sorts a copy.
double quantile_of(std::vector<double> values, double q);

}  // namespace loom::host
