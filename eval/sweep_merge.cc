// MergeSweep: results files -> sweep.csv and the plots (eval/sweep.h).
#include <filesystem>
#include <map>
#include <stdexcept>

#include "eval/coco_io.h"
#include "eval/episode_summary.h"
#include "eval/output_paths.h"
#include "eval/results_log.h"
#include "eval/sweep.h"
#include "eval/sweep_metrics.h"
#include "eval/sweep_plot.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

// The value order of an axis for plotting: numeric values ascending, else first appearance.
std::vector<std::string> AxisValues(const SweepPlan& plan, size_t axis) {
  std::vector<std::string> values;
  for (const SweepPoint& p : plan.points)
    if (std::find(values.begin(), values.end(), p.values[axis]) == values.end())
      values.push_back(p.values[axis]);
  return values;
}

}  // namespace

SweepMergeResult MergeSweep(const SweepPlan& plan, const std::string& out_dir, bool allow_partial,
                            bool plots) {
  SweepMergeResult result;
  std::vector<std::string> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(out_dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("results-", 0) == 0 && entry.path().extension() == ".jsonl")
      files.push_back(entry.path().string());
  }
  if (error) throw std::runtime_error(out_dir + ": cannot list: " + error.message());
  std::sort(files.begin(), files.end());
  const auto entries = ReadResults(files, &result.duplicates);

  std::map<std::string, const SweepRun*> by_id;
  for (const SweepRun& run : plan.runs) by_id[run.id] = &run;
  std::vector<std::vector<EpisodeRecord>> per_point(plan.points.size());
  for (const auto& [id, entry] : entries) {
    const auto it = by_id.find(id);
    const SweepPlan* p = &plan;
    if (it == by_id.end() ||
        entry.value("values", nlohmann::json()) != SweepResultLine(*p, *it->second, {})["values"])
      throw std::runtime_error(out_dir + ": result '" + id +
                               "' does not belong to this sweep definition (edited since it ran?); "
                               "use a new --out folder");
    per_point[static_cast<size_t>(it->second->point)].push_back(
        EpisodeRecordFromJson(entry.at("episode"), out_dir + " " + id));
  }
  result.expected = static_cast<int64_t>(plan.runs.size());
  result.found = static_cast<int64_t>(entries.size());
  if (result.found < result.expected && !allow_partial)
    throw std::runtime_error(out_dir + ": " + std::to_string(result.found) + " of " +
                             std::to_string(result.expected) +
                             " runs have results; run the missing shards or merge with --partial");
  // Episodes in seed order within a point: the merge does not depend on completion order.
  for (auto& episodes : per_point)
    std::sort(episodes.begin(), episodes.end(),
              [](const EpisodeRecord& a, const EpisodeRecord& b) { return a.seed < b.seed; });

  std::string csv = "point";
  for (const SweepAxis& axis : plan.axes) csv += "," + CsvField(axis.key);
  csv +=
      ",episodes,ok,exception,unstable,nan,attempts,successes,success_rate,success_lo,"
      "success_hi,picked,target_fruit,picked_rate,picked_lo,picked_hi,AP,AP_lo,AP_hi,AP_S,"
      "AP_S_lo,AP_S_hi,time_per_pick_s\n";
  for (size_t p = 0; p < plan.points.size(); ++p) {
    std::vector<const EpisodeRecord*> group;
    for (const auto& e : per_point[p]) group.push_back(&e);
    const EpisodeAggregate a = Aggregate(group);
    const GroupMetrics g = ComputeGroupMetrics(group);
    csv += std::to_string(p);
    for (const std::string& v : plan.points[p].values) csv += "," + CsvField(v);
    for (int64_t n : {a.episodes, a.statuses.at("ok"), a.statuses.at("exception"),
                      a.statuses.at("unstable"), a.statuses.at("nan"), a.attempts, a.successes})
      csv += "," + std::to_string(n);
    csv += "," + Num(g.success.value) + "," + Num(g.success.lo) + "," + Num(g.success.hi);
    csv += "," + std::to_string(std::min(a.picked, a.target_fruit)) + "," +
           std::to_string(a.target_fruit) + "," + Num(a.picked_rate) + "," + Num(a.picked_ci.lo) +
           "," + Num(a.picked_ci.hi);
    for (const MetricValue* m : {&g.ap, &g.ap_s})
      csv += "," + Num(m->value) + "," + Num(m->lo) + "," + Num(m->hi);
    csv += "," + Num(a.time_per_pick) + "\n";
  }
  const std::string csv_path = SafeJoin(out_dir, "sweep.csv");
  WriteFileAtomic(csv_path, csv);
  result.files.push_back(csv_path);

  if (!plots) return result;
  const std::string plot_dir = SafeJoin(out_dir, "plots");
  EnsureDirectory(plot_dir);
  for (size_t a = 0; a < plan.axes.size(); ++a) {
    // Marginal over the other axes: every episode whose point has this axis value.
    const std::vector<std::string> values = AxisValues(plan, a);
    std::vector<GroupMetrics> metrics;
    for (const std::string& value : values) {
      std::vector<const EpisodeRecord*> group;
      for (size_t p = 0; p < plan.points.size(); ++p)
        if (plan.points[p].values[a] == value)
          for (const auto& e : per_point[p]) group.push_back(&e);
      metrics.push_back(ComputeGroupMetrics(group));
    }
    for (const std::string& metric : SweepMetricNames()) {
      PlotSeries series;
      series.title = metric + " vs " + plan.axes[a].key + " (" + plan.name + ", 95 % " +
                     (metric == "success" ? "Wilson" : "bootstrap") + " band)";
      series.x_label = plan.axes[a].key;
      series.y_label = metric == "success" ? "success rate" : metric + " (paper sizes)";
      series.x_text = values;
      for (const GroupMetrics& g : metrics) series.y.push_back(Metric(g, metric));
      const std::string path = SafeJoin(plot_dir, metric + "__" + plan.axes[a].key + ".png");
      WriteFileAtomic(path, RenderMetricPlot(series));
      result.files.push_back(path);
    }
  }
  return result;
}

}  // namespace ffd::eval
