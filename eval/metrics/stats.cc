#include "eval/metrics/stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ffd::eval {
namespace {

void CheckCounts(int64_t k, int64_t n, const char* what) {
  if (n < 0 || k < 0 || k > n)
    throw std::invalid_argument(std::string(what) + ": expected 0 <= successes <= n, got " +
                                std::to_string(k) + " of " + std::to_string(n));
}

double LogChoose(int64_t n, int64_t k) {
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
}

}  // namespace

Interval WilsonInterval(int64_t successes, int64_t n, double z) {
  CheckCounts(successes, n, "Wilson interval");
  if (n == 0) return {0, 1};
  const double p = static_cast<double>(successes) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
  // Exact ends at p = 0 or 1 (the formula gives them up to the last bit).
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == n ? 1.0 : std::min(1.0, centre + half)};
}

double BinomialCdf(int64_t k, int64_t n, double p) {
  if (n < 0) throw std::invalid_argument("binomial: n must be >= 0, got " + std::to_string(n));
  if (k < 0) return 0;
  if (k >= n) return 1;
  if (p <= 0) return 1;
  if (p >= 1) return 0;
  double sum = 0;
  for (int64_t i = 0; i <= k; ++i)
    sum += std::exp(LogChoose(n, i) + i * std::log(p) + (n - i) * std::log1p(-p));
  return std::min(1.0, sum);
}

double FisherLowerPValue(int64_t cand_successes, int64_t cand_n, int64_t base_successes,
                         int64_t base_n) {
  CheckCounts(cand_successes, cand_n, "Fisher test (candidate)");
  CheckCounts(base_successes, base_n, "Fisher test (baseline)");
  if (cand_n == 0 || base_n == 0) return 1;
  const int64_t total = cand_n + base_n, successes = cand_successes + base_successes;
  const int64_t lo = std::max<int64_t>(0, cand_n - (total - successes));
  const double log_denominator = LogChoose(total, cand_n);
  double p = 0;
  for (int64_t x = lo; x <= cand_successes; ++x)
    p += std::exp(LogChoose(successes, x) + LogChoose(total - successes, cand_n - x) -
                  log_denominator);
  return std::min(1.0, p);
}

}  // namespace ffd::eval
