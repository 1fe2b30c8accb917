#include "eval/experiment/sweep_metrics.h"

#include <algorithm>
#include <stdexcept>

#include "common/quantile.h"
#include "eval/experiment/episode_summary.h"
#include "eval/metrics/stats.h"
#include "scenes/rng.h"
#include "scenes/seeds.h"

namespace ffd::eval {
namespace {

// Percentile bootstrap over episodes of the AP values at once (one resample feeds all).
void BootstrapAp(const std::vector<const EpisodeRecord*>& episodes,
                 const std::vector<MetricValue*>& metrics) {
  if (episodes.size() < 2) return;  // no spread to resample
  scenes::Rng rng(scenes::DeriveSeed(0, "sweep_bootstrap"));
  std::vector<std::vector<double>> draws(metrics.size());
  std::vector<const EpisodeRecord*> sample(episodes.size());
  for (int b = 0; b < kBootstrapResamples; ++b) {
    for (auto& e : sample)
      e = episodes[rng.UniformInt(0, static_cast<int64_t>(episodes.size()) - 1)];
    const ApValues v = PooledAp(sample, SizePreset::kPaper);
    const double values[] = {v.ap, v.ap_s, v.ap50};  // the order of ComputeGroupMetrics' list
    for (size_t m = 0; m < metrics.size(); ++m)
      if (values[m] >= 0) draws[m].push_back(values[m]);
  }
  for (size_t m = 0; m < metrics.size(); ++m) {
    if (metrics[m]->value < 0 || draws[m].empty()) continue;
    metrics[m]->lo = Quantile(draws[m], 0.025);
    metrics[m]->hi = Quantile(draws[m], 0.975);
  }
}

}  // namespace

const std::vector<std::string>& SweepMetricNames() {
  static const std::vector<std::string> kNames = {"success", "AP", "AP_S"};
  return kNames;
}

const std::vector<std::string>& DetectorSweepMetricNames() {
  static const std::vector<std::string> kNames = {"AP", "AP_S", "AP50"};
  return kNames;
}

const MetricValue& Metric(const GroupMetrics& g, const std::string& name) {
  if (name == "success") return g.success;
  if (name == "AP") return g.ap;
  if (name == "AP_S") return g.ap_s;
  if (name == "AP50") return g.ap50;
  throw std::invalid_argument("unknown sweep metric '" + name +
                              "'; valid: success, AP, AP_S, AP50");
}

GroupMetrics ComputeGroupMetrics(const std::vector<const EpisodeRecord*>& episodes) {
  GroupMetrics g;
  g.episodes = static_cast<int64_t>(episodes.size());
  for (const EpisodeRecord* e : episodes)
    for (const AttemptSummary& a : e->attempts) {
      ++g.attempts;
      g.successes += a.success;
    }
  if (g.attempts > 0) {
    const Interval ci = WilsonInterval(g.successes, g.attempts);
    g.success = {static_cast<double>(g.successes) / g.attempts, ci.lo, ci.hi};
  }
  const ApValues v = PooledAp(episodes, SizePreset::kPaper);
  g.ap = {v.ap, v.ap, v.ap};
  g.ap_s = {v.ap_s, v.ap_s, v.ap_s};
  g.ap50 = {v.ap50, v.ap50, v.ap50};
  BootstrapAp(episodes, {&g.ap, &g.ap_s, &g.ap50});
  return g;
}

}  // namespace ffd::eval
