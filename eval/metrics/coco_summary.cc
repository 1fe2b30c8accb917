#include "eval/metrics/coco_summary.h"

#include <cstdio>

namespace ffd::eval {

double NumpyPairwiseSum(const double* a, size_t n) {
  // numpy/core/src/umath/loops_utils.h.src, pairwise_sum with PW_BLOCKSIZE 128 and 8 accumulators.
  if (n < 8) {
    double res = 0.;
    for (size_t i = 0; i < n; ++i) res += a[i];
    return res;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    size_t i = 8;
    for (; i < n - (n % 8); i += 8) {
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    }
    double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) res += a[i];
    return res;
  }
  size_t n2 = n / 2;
  n2 -= n2 % 8;
  return NumpyPairwiseSum(a, n2) + NumpyPairwiseSum(a + n2, n - n2);
}

double SummarizeAverage(const EvalResult& result, bool precision, std::optional<double> iou,
                        const std::string& bucket, int max_dets) {
  std::vector<int> t_list, a_list, m_list;
  for (int t = 0; t < result.T(); ++t) {
    if (!iou || result.params.iou_thresholds[t] == *iou) t_list.push_back(t);
  }
  for (int a = 0; a < result.A(); ++a) {
    if (result.buckets[a].name == bucket) a_list.push_back(a);
  }
  for (int m = 0; m < result.M(); ++m) {
    if (result.params.max_dets[m] == max_dets) m_list.push_back(m);
  }
  // s[t][r][k][a][m] (or s[t][k][a][m]) flattened in C order, then s[s > -1].
  std::vector<double> kept;
  for (int t : t_list) {
    for (int r = 0; r < (precision ? result.R() : 1); ++r) {
      for (int k = 0; k < result.K(); ++k) {
        for (int a : a_list) {
          for (int m : m_list) {
            const double v =
                precision ? result.Precision(t, r, k, a, m) : result.Recall(t, k, a, m);
            if (v > -1) kept.push_back(v);
          }
        }
      }
    }
  }
  if (kept.empty()) return -1;
  return NumpyPairwiseSum(kept.data(), kept.size()) / static_cast<double>(kept.size());
}

std::vector<SummaryLine> Summarize(const EvalResult& result) {
  const auto& md = result.params.max_dets;
  const int headline = result.params.headline_max_dets_100 ? 100 : md[2];
  std::vector<SummaryLine> lines = {
      {"AP", true, std::nullopt, "all", headline},
      {"AP50", true, 0.5, "all", md[2]},
      {"AP75", true, 0.75, "all", md[2]},
      {"AP_S", true, std::nullopt, "small", md[2]},
      {"AP_M", true, std::nullopt, "medium", md[2]},
      {"AP_L", true, std::nullopt, "large", md[2]},
      {"AR" + std::to_string(md[0]), false, std::nullopt, "all", md[0]},
      {"AR" + std::to_string(md[1]), false, std::nullopt, "all", md[1]},
      {"AR" + std::to_string(md[2]), false, std::nullopt, "all", md[2]},
      {"AR_S", false, std::nullopt, "small", md[2]},
      {"AR_M", false, std::nullopt, "medium", md[2]},
      {"AR_L", false, std::nullopt, "large", md[2]},
  };
  for (auto& line : lines)
    line.value = SummarizeAverage(result, line.precision, line.iou, line.bucket, line.max_dets);
  return lines;
}

std::string FormatSummaryLine(const EvalResult& result, const SummaryLine& line) {
  // ' {:<18} {} @[ IoU={:<9} | area={:>6s} | maxDets={:>3d} ] = {:0.3f}'
  char iou[64];
  if (line.iou) {
    std::snprintf(iou, sizeof(iou), "%0.2f", *line.iou);
  } else {
    std::snprintf(iou, sizeof(iou), "%0.2f:%0.2f", result.params.iou_thresholds.front(),
                  result.params.iou_thresholds.back());
  }
  char text[256];
  std::snprintf(text, sizeof(text), " %-18s %s @[ IoU=%-9s | area=%6s | maxDets=%3d ] = %0.3f",
                line.precision ? "Average Precision" : "Average Recall",
                line.precision ? "(AP)" : "(AR)", iou, line.bucket.c_str(), line.max_dets,
                line.value);
  return text;
}

std::string FormatSummary(const EvalResult& result, const std::vector<SummaryLine>& lines) {
  std::string text;
  for (const auto& line : lines) text += FormatSummaryLine(result, line) + "\n";
  return text;
}

double CategoryAp(const EvalResult& result, int k, int a, int m) {
  std::vector<double> kept;
  for (int t = 0; t < result.T(); ++t) {
    for (int r = 0; r < result.R(); ++r) {
      const double v = result.Precision(t, r, k, a, m);
      if (v > -1) kept.push_back(v);
    }
  }
  if (kept.empty()) return -1;
  return NumpyPairwiseSum(kept.data(), kept.size()) / static_cast<double>(kept.size());
}

std::vector<BinScore> Breakdown(const EvalResult& result, BucketAttribute attribute) {
  std::vector<BinScore> scores;
  const int max_dets = result.params.max_dets[2];
  for (int a = 0; a < result.A(); ++a) {
    const Bucket& bucket = result.buckets[a];
    if (bucket.attribute != attribute) continue;
    BinScore score;
    score.name = bucket.name;
    score.interval = bucket.IntervalString();
    for (int k = 0; k < result.K(); ++k) score.num_gt += result.NumGt(k, a);
    score.ap = SummarizeAverage(result, true, std::nullopt, bucket.name, max_dets);
    score.ap50 = SummarizeAverage(result, true, 0.5, bucket.name, max_dets);
    score.ar = SummarizeAverage(result, false, std::nullopt, bucket.name, max_dets);
    scores.push_back(score);
  }
  return scores;
}

}  // namespace ffd::eval
