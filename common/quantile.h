// The one median and percentile (STYLE.md rule 12): linear interpolation between the closest
// ranks, numpy's default, so the median of an even count is the mean of the middle two. Every
// table, benchmark line and summary uses these.
#pragma once

#include <utility>
#include <vector>

namespace ffd {

// The q-quantile, q in [0, 1], of `values` (taken by value: sorted here). Empty `values` or q
// outside [0, 1] is a bug in the caller (FFD_CHECK aborts).
double Quantile(std::vector<double> values, double q);
inline double Median(std::vector<double> values) { return Quantile(std::move(values), 0.5); }

}  // namespace ffd
