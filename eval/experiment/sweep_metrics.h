// The metrics a sweep plots and tabulates for a group of episodes, each with a 95 % interval:
// success rate (Wilson, on attempts), AP, AP_S and AP50 (paper sizes) pooled over the group's
// frames with a percentile bootstrap over episodes (kBootstrapResamples draws, a fixed seed:
// deterministic). Detector-only sweeps use the same groups with one record per run.
#pragma once

#include <string>
#include <vector>

#include "eval/experiment/episode_record.h"

namespace ffd::eval {

inline constexpr int kBootstrapResamples = 200;

struct MetricValue {
  double value = -1, lo = -1, hi = -1;  // -1: undefined (no attempts / no ground truth)
};

struct GroupMetrics {
  int64_t episodes = 0, attempts = 0, successes = 0;
  MetricValue success, ap, ap_s, ap50;
};

// The plotted metrics, in order: "success", "AP", "AP_S"; of detector-only sweeps: "AP", "AP_S",
// "AP50".
const std::vector<std::string>& SweepMetricNames();
const std::vector<std::string>& DetectorSweepMetricNames();
const MetricValue& Metric(const GroupMetrics& g, const std::string& name);

GroupMetrics ComputeGroupMetrics(const std::vector<const EpisodeRecord*>& episodes);

}  // namespace ffd::eval
