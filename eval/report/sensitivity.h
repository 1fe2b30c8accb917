// Which conditions predict grasp failure, and how strongly: a binomial logistic regression of each
// episode's successes out of its attempts on the episode's conditions (standardised, so every
// coefficient is the change of log-odds of success per standard deviation of that condition),
// with 95 % percentile-bootstrap intervals over episodes, and partial-dependence curves (the
// model's mean success when one condition is set to a value for every episode) beside the
// observed success rate in quantile bins.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ffd::eval::report {

struct SensitivityInput {
  std::vector<std::string> names;            // conditions
  std::vector<std::vector<double>> x;        // [episode][condition]
  std::vector<int64_t> successes, attempts;  // per episode
};

struct ConditionEffect {
  std::string name;
  double coefficient = 0;  // log-odds of success per standard deviation (negative: failure rises)
  double lo = 0, hi = 0;   // 95 % bootstrap interval of the coefficient
  double mean = 0, sd = 0, min = 0, max = 0;  // of the condition over episodes
  double swing = 0;  // partial-dependence success at max minus at min (probability)
  bool Significant() const { return lo > 0 || hi < 0; }
};

struct PartialDependence {
  std::string name;
  std::vector<double> x, y, lo, hi;  // model: mean predicted success, bootstrap band
  // Observed: success rate of the episodes in each quantile bin, Wilson 95 % interval.
  std::vector<double> bin_x, bin_rate, bin_lo, bin_hi;
  std::vector<int64_t> bin_attempts;
};

struct SensitivityResult {
  int64_t episodes = 0, attempts = 0, successes = 0;
  int bootstrap = 0;
  std::vector<ConditionEffect> ranked;        // by |coefficient|, largest first
  std::vector<PartialDependence> dependence;  // the top conditions, in rank order
  std::vector<std::string> dropped;  // "name: why" (constant, or moves with another condition)
};

struct SensitivityOptions {
  int bootstrap = 200;  // resamples of episodes
  uint64_t seed = 1;    // of the resampling: results are deterministic
  int top = 3;          // partial-dependence curves for this many conditions
  double ridge = 0.1;   // L2 penalty on the standardised coefficients (keeps separable data finite)
};

// Throws std::invalid_argument when the input's sizes disagree or no episode has an attempt.
SensitivityResult AnalyseSensitivity(const SensitivityInput& input,
                                     const SensitivityOptions& options = {});

// The ranked conditions as a text table (what `ffdtb sensitivity` prints).
std::string FormatSensitivity(const SensitivityResult& result);

}  // namespace ffd::eval::report
