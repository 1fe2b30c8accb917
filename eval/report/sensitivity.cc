#include "eval/report/sensitivity.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "common/quantile.h"
#include "eval/metrics/stats.h"

namespace ffd::eval::report {
namespace {

double Sigmoid(double z) { return 1 / (1 + std::exp(-z)); }

// Penalised IRLS for binomial counts; column 0 of `x` is the intercept (not penalised).
// `weight` multiplies each row (bootstrap multiplicities).
Eigen::VectorXd FitLogistic(const Eigen::MatrixXd& x, const Eigen::VectorXd& successes,
                            const Eigen::VectorXd& attempts, const Eigen::VectorXd& weight,
                            double ridge) {
  const Eigen::Index p = x.cols();
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(p);
  Eigen::MatrixXd penalty = ridge * Eigen::MatrixXd::Identity(p, p);
  penalty(0, 0) = 0;
  for (int iter = 0; iter < 100; ++iter) {
    const Eigen::VectorXd mu = (x * beta).unaryExpr(&Sigmoid);
    Eigen::VectorXd w(x.rows()), g(x.rows());
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      w(i) = weight(i) * attempts(i) * std::max(mu(i) * (1 - mu(i)), 1e-10);
      g(i) = weight(i) * (successes(i) - attempts(i) * mu(i));
    }
    const Eigen::MatrixXd hessian = x.transpose() * w.asDiagonal() * x + penalty;
    const Eigen::VectorXd gradient = x.transpose() * g - penalty * beta;
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    beta += step;
    if (step.cwiseAbs().maxCoeff() < 1e-9) break;
  }
  return beta;
}

// Mean predicted success over episodes (weighted by attempts) with column `j` set to `value`
// (standardised).
double MeanPrediction(const Eigen::MatrixXd& x, const Eigen::VectorXd& attempts,
                      const Eigen::VectorXd& beta, Eigen::Index j, double value) {
  double sum = 0, n = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    Eigen::RowVectorXd row = x.row(i);
    row(j) = value;
    sum += attempts(i) * Sigmoid(row.dot(beta));
    n += attempts(i);
  }
  return sum / n;
}

}  // namespace

SensitivityResult AnalyseSensitivity(const SensitivityInput& in, const SensitivityOptions& opt) {
  const size_t n = in.x.size();
  if (in.successes.size() != n || in.attempts.size() != n)
    throw std::invalid_argument("sensitivity: " + std::to_string(n) +
                                " episodes of conditions but " +
                                std::to_string(in.successes.size()) + " success and " +
                                std::to_string(in.attempts.size()) + " attempt counts");
  for (const auto& row : in.x)
    if (row.size() != in.names.size())
      throw std::invalid_argument("sensitivity: a row has " + std::to_string(row.size()) +
                                  " conditions, expected " + std::to_string(in.names.size()));
  SensitivityResult result;
  result.bootstrap = opt.bootstrap;
  std::vector<size_t> rows;  // episodes with attempts
  for (size_t i = 0; i < n; ++i) {
    if (in.attempts[i] <= 0) continue;
    rows.push_back(i);
    ++result.episodes;
    result.attempts += in.attempts[i];
    result.successes += in.successes[i];
  }
  if (rows.empty()) throw std::invalid_argument("sensitivity: no episode has a grasp attempt");

  // Conditions that vary, and are not the same as (perfectly correlated with) an earlier one.
  std::vector<size_t> kept;
  std::vector<ConditionEffect> effects;
  for (size_t j = 0; j < in.names.size(); ++j) {
    ConditionEffect e;
    e.name = in.names[j];
    e.min = INFINITY, e.max = -INFINITY;
    for (size_t i : rows) {
      e.mean += in.x[i][j] / static_cast<double>(rows.size());
      e.min = std::min(e.min, in.x[i][j]);
      e.max = std::max(e.max, in.x[i][j]);
    }
    for (size_t i : rows)
      e.sd += std::pow(in.x[i][j] - e.mean, 2) / static_cast<double>(rows.size());
    e.sd = std::sqrt(e.sd);
    if (!(e.sd > 1e-12 * std::max(1.0, std::abs(e.mean)))) {
      result.dropped.push_back(e.name + ": constant");
      continue;
    }
    std::string same;
    for (size_t k = 0; k < kept.size() && same.empty(); ++k) {
      double cov = 0;
      for (size_t i : rows) cov += (in.x[i][j] - e.mean) * (in.x[i][kept[k]] - effects[k].mean);
      cov /= static_cast<double>(rows.size()) * e.sd * effects[k].sd;
      if (std::abs(cov) > 0.9999) same = effects[k].name;
    }
    if (!same.empty()) {
      result.dropped.push_back(e.name + ": moves with " + same);
      continue;
    }
    kept.push_back(j);
    effects.push_back(e);
  }

  const Eigen::Index m = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index p = static_cast<Eigen::Index>(kept.size()) + 1;
  Eigen::MatrixXd x(m, p);
  Eigen::VectorXd s(m), a(m);
  for (Eigen::Index r = 0; r < m; ++r) {
    const size_t i = rows[static_cast<size_t>(r)];
    x(r, 0) = 1;
    for (size_t k = 0; k < kept.size(); ++k)
      x(r, static_cast<Eigen::Index>(k) + 1) = (in.x[i][kept[k]] - effects[k].mean) / effects[k].sd;
    s(r) = static_cast<double>(in.successes[i]);
    a(r) = static_cast<double>(in.attempts[i]);
  }
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m);
  const Eigen::VectorXd beta = FitLogistic(x, s, a, ones, opt.ridge);

  // Bootstrap over episodes: multiplicities from a portable generator (raw mt19937_64 draws).
  std::mt19937_64 rng(opt.seed);
  std::vector<Eigen::VectorXd> boot;
  for (int b = 0; b < opt.bootstrap; ++b) {
    Eigen::VectorXd weight = Eigen::VectorXd::Zero(m);
    for (Eigen::Index r = 0; r < m; ++r)
      weight(static_cast<Eigen::Index>(rng() % static_cast<uint64_t>(m))) += 1;
    boot.push_back(FitLogistic(x, s, a, weight, opt.ridge));
  }
  for (size_t k = 0; k < effects.size(); ++k) {
    const Eigen::Index j = static_cast<Eigen::Index>(k) + 1;
    effects[k].coefficient = beta(j);
    std::vector<double> draws;
    for (const auto& bb : boot) draws.push_back(bb(j));
    effects[k].lo = draws.empty() ? beta(j) : Quantile(draws, 0.025);
    effects[k].hi = draws.empty() ? beta(j) : Quantile(draws, 0.975);
    const double z_lo = (effects[k].min - effects[k].mean) / effects[k].sd;
    const double z_hi = (effects[k].max - effects[k].mean) / effects[k].sd;
    effects[k].swing = MeanPrediction(x, a, beta, j, z_hi) - MeanPrediction(x, a, beta, j, z_lo);
  }
  std::vector<size_t> order(effects.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t l, size_t r) {
    return std::abs(effects[l].coefficient) > std::abs(effects[r].coefficient);
  });
  for (size_t k : order) result.ranked.push_back(effects[k]);

  // Partial dependence of the top conditions.
  for (size_t t = 0; t < order.size() && static_cast<int>(t) < opt.top; ++t) {
    const size_t k = order[t];
    const ConditionEffect& e = effects[k];
    const Eigen::Index j = static_cast<Eigen::Index>(k) + 1;
    PartialDependence pd;
    pd.name = e.name;
    constexpr int kGrid = 12;
    for (int g = 0; g < kGrid; ++g) {
      const double v = e.min + (e.max - e.min) * g / (kGrid - 1);
      const double z = (v - e.mean) / e.sd;
      pd.x.push_back(v);
      pd.y.push_back(MeanPrediction(x, a, beta, j, z));
      std::vector<double> draws;
      for (const auto& bb : boot) draws.push_back(MeanPrediction(x, a, bb, j, z));
      pd.lo.push_back(draws.empty() ? pd.y.back() : Quantile(draws, 0.025));
      pd.hi.push_back(draws.empty() ? pd.y.back() : Quantile(draws, 0.975));
    }
    // Observed rates in (up to) 5 quantile bins of the condition.
    std::vector<size_t> by_value(static_cast<size_t>(m));
    for (size_t r = 0; r < by_value.size(); ++r) by_value[r] = r;
    std::stable_sort(by_value.begin(), by_value.end(), [&](size_t l, size_t r) {
      return x(static_cast<Eigen::Index>(l), j) < x(static_cast<Eigen::Index>(r), j);
    });
    const size_t bins = std::min<size_t>(5, by_value.size());
    for (size_t b = 0; b < bins; ++b) {
      const size_t from = b * by_value.size() / bins, to = (b + 1) * by_value.size() / bins;
      double sum_x = 0, succ = 0, att = 0;
      for (size_t q = from; q < to; ++q) {
        const Eigen::Index r = static_cast<Eigen::Index>(by_value[q]);
        sum_x += x(r, j) * e.sd + e.mean;
        succ += s(r);
        att += a(r);
      }
      const Interval ci = WilsonInterval(static_cast<int64_t>(succ), static_cast<int64_t>(att));
      pd.bin_x.push_back(sum_x / static_cast<double>(to - from));
      pd.bin_rate.push_back(succ / att);
      pd.bin_lo.push_back(ci.lo);
      pd.bin_hi.push_back(ci.hi);
      pd.bin_attempts.push_back(static_cast<int64_t>(att));
    }
    result.dependence.push_back(pd);
  }
  return result;
}

std::string FormatSensitivity(const SensitivityResult& r) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "sensitivity    %lld episodes, %lld attempts, %lld successes; logistic regression, "
                "%d bootstrap resamples\n",
                static_cast<long long>(r.episodes), static_cast<long long>(r.attempts),
                static_cast<long long>(r.successes), r.bootstrap);
  out += buf;
  std::snprintf(buf, sizeof(buf), "%-4s %-36s %9s %22s %8s %s\n", "rank", "condition", "log-odds",
                "95 % interval", "swing", "");
  out += buf;
  for (size_t k = 0; k < r.ranked.size(); ++k) {
    const ConditionEffect& e = r.ranked[k];
    std::snprintf(buf, sizeof(buf), "%-4zu %-36s %+9.3f   [%+8.3f, %+8.3f] %+8.3f %s\n", k + 1,
                  e.name.c_str(), e.coefficient, e.lo, e.hi, e.swing,
                  e.Significant()
                      ? (e.coefficient < 0 ? "failure rises with it" : "failure falls with it")
                      : "no clear effect");
    out += buf;
  }
  for (const std::string& d : r.dropped) out += "not fitted     " + d + "\n";
  out +=
      "log-odds: change of the log-odds of success per standard deviation of the condition; "
      "swing: model success at the condition's largest value minus at its smallest\n";
  return out;
}

}  // namespace ffd::eval::report
