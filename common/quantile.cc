#include "common/quantile.h"

#include <algorithm>
#include <string>

#include "common/check.h"

namespace ffd {

double Quantile(std::vector<double> values, double q) {
  FFD_CHECK(!values.empty(), "quantile of no values");
  FFD_CHECK(q >= 0 && q <= 1, "quantile " + std::to_string(q) + " is outside [0, 1]");
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  if (i + 1 >= values.size()) return values.back();
  return values[i] + (pos - static_cast<double>(i)) * (values[i + 1] - values[i]);
}

}  // namespace ffd
