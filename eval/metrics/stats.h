// Statistics of grasp counts: the Wilson score interval, and the one-sided tests the regression
// gate uses. Every function is exact (no simulation) and deterministic.
#pragma once

#include <cstdint>

namespace ffd::eval {

struct Interval {
  double lo = 0, hi = 1;
};

// z of a two-sided 95 % interval (the 0.975 standard-normal quantile).
inline constexpr double kZ95 = 1.959963984540054;

// Wilson score interval of a proportion `successes` / `n` at normal quantile `z`; [0, 1] when
// n = 0. Throws std::invalid_argument unless 0 <= successes <= n.
Interval WilsonInterval(int64_t successes, int64_t n, double z = kZ95);

// P(X <= k) for X ~ Binomial(n, p).
double BinomialCdf(int64_t k, int64_t n, double p);

// One-sided Fisher exact test that the candidate's success rate is lower than the baseline's:
// with both margins of the 2x2 table fixed, the candidate's successes X are hypergeometric
// (population base_n + cand_n, base_successes + cand_successes of them successes, cand_n draws),
// and the p-value is P(X <= cand_successes). Small p: fewer successes than chance explains.
// Returns 1 when either n is 0 (no evidence).
double FisherLowerPValue(int64_t cand_successes, int64_t cand_n, int64_t base_successes,
                         int64_t base_n);

}  // namespace ffd::eval
