// MergeSweep: results files -> sweep.csv and the plots (eval/experiment/sweep.h).
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>

#include "common/file_io.h"
#include "common/quantile.h"
#include "eval/experiment/episode_summary.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/results_log.h"
#include "eval/experiment/sweep.h"
#include "eval/experiment/sweep_metrics.h"
#include "eval/experiment/sweep_plot.h"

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

std::vector<std::string> SweepResultFiles(const std::string& out_dir) {
  std::vector<std::string> files;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(out_dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("results-", 0) == 0 && entry.path().extension() == ".jsonl")
      files.push_back(entry.path().string());
  }
  if (error) throw std::runtime_error(out_dir + ": cannot list: " + error.message());
  std::sort(files.begin(), files.end());
  return files;
}

MergedSweepResults ReadMergedSweepResults(const std::string& out_dir) {
  const std::string path = SafeJoin(out_dir, kMergedResultsFile);
  if (!fs::exists(path))
    throw std::runtime_error(out_dir + ": no " + kMergedResultsFile +
                             " (the sweep was never merged); run `ffdtb sweep SWEEP --out " +
                             out_dir + " --merge-only` first");
  MergedSweepResults merged;
  const std::string where = path + ": ";
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadFile(path));
    merged.counts.expected = j.at("expected").get<int64_t>();
    merged.counts.found = j.at("found").get<int64_t>();
    merged.counts.duplicates = j.at("duplicates").get<int64_t>();
    merged.counts.stale = j.at("stale").get<int64_t>();
    for (const nlohmann::json& entry : j.at("results"))
      merged.entries[entry.at("id").get<std::string>()] = entry;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where + "not a merge's results (" + e.what() +
                             "); merge again with --merge-only");
  }
  return merged;
}

namespace {

// Every results line of the plan's runs in out_dir, each checked to belong to this definition;
// counts in *result. Missing runs are an error unless allow_partial.
std::vector<std::pair<const SweepRun*, nlohmann::json>> ReadPlanResults(const SweepPlan& plan,
                                                                        const std::string& out_dir,
                                                                        bool allow_partial,
                                                                        SweepMergeResult* result) {
  const std::vector<std::string> files = SweepResultFiles(out_dir);
  std::map<std::string, const SweepRun*> by_id;
  for (const SweepRun& run : plan.runs) by_id[run.id] = &run;
  const std::vector<RunIdentity> identities = PlanIdentities(plan);
  const char* payload = plan.DetectorOnly() ? "detectors" : "episode";
  const char* other = plan.DetectorOnly() ? "episode" : "detectors";
  // A line counts only when its fingerprint is this plan's run's: an edited base scenario,
  // detector list or axis leaves stale lines, never mixed ones. Results of the other kind of
  // sweep (episodes where detector results are asked for, or the reverse) are no stale version
  // of this one: the folder is another sweep's.
  const auto accept = [&](const nlohmann::json& entry) {
    const auto it = by_id.find(entry.at("id").get<std::string>());
    if (it != by_id.end() && !entry.contains(payload) && entry.contains(other))
      throw std::runtime_error(out_dir + ": result '" + it->first + "' holds " +
                               (plan.DetectorOnly() ? "episode" : "detector-only") +
                               " results, not this sweep's; use a new --out folder");
    if (it == by_id.end() || !entry.contains(payload)) return false;
    const SweepRun& run = *it->second;
    return RerunReason(entry, FingerprintJson(identities[static_cast<size_t>(run.point)], run.seed),
                       false)
        .empty();
  };
  ReadResultsStats read;
  const auto entries = ReadResults(files, accept, &read);
  result->duplicates = read.duplicates;
  result->stale = read.stale;
  std::vector<std::pair<const SweepRun*, nlohmann::json>> out;
  for (const auto& [id, entry] : entries) out.emplace_back(by_id.at(id), entry);
  result->expected = static_cast<int64_t>(plan.runs.size());
  result->found = static_cast<int64_t>(entries.size());
  if (result->found == result->expected || allow_partial) {
    // What this merge accepted, for the report: it reads no results file itself, so it shows
    // exactly the runs sweep.csv counts (no stale line of an edited sweep, no duplicate).
    nlohmann::json merged = {{"sweep", plan.name},     {"expected", result->expected},
                             {"found", result->found}, {"duplicates", result->duplicates},
                             {"stale", result->stale}, {"results", nlohmann::json::array()}};
    for (const auto& [id, entry] : entries) merged["results"].push_back(entry);
    const std::string path = SafeJoin(out_dir, kMergedResultsFile);
    WriteFileAtomic(path, merged.dump() + "\n");
    result->files.push_back(path);
  }
  if (result->found < result->expected && !allow_partial)
    throw std::runtime_error(
        out_dir + ": " + std::to_string(result->found) + " of " + std::to_string(result->expected) +
        " runs have results" +
        (result->stale ? " (" + std::to_string(result->stale) +
                             " stale lines of an edited sweep, scenario, detector or build left "
                             "out; running the sweep again replaces them)"
                       : "") +
        "; run the missing shards or merge with --partial");
  return out;
}

// Records in seed order: the merge does not depend on completion order.
void SortBySeed(std::vector<EpisodeRecord>* records) {
  std::sort(records->begin(), records->end(),
            [](const EpisodeRecord& a, const EpisodeRecord& b) { return a.seed < b.seed; });
}

std::string MedianText(const std::vector<double>& v) { return v.empty() ? "-1" : Num(Median(v)); }

// Writes sweep.csv, then with `plots` plots/<metric>__<axis>.png of each metric: one line per
// entry of `lines` (lines[l][point]: the records of that point; a single line has no legend),
// marginal over the other axes. `frame` fills a plot's title and axis labels for a metric.
void WriteCsvAndPlots(const SweepPlan& plan, const std::string& out_dir, const std::string& csv,
                      bool plots, const std::vector<std::vector<std::vector<EpisodeRecord>>>& lines,
                      const std::vector<std::string>& labels,
                      const std::vector<std::string>& metrics,
                      const std::function<void(const std::string&, PlotSeries*)>& frame,
                      SweepMergeResult* result) {
  const std::string csv_path = SafeJoin(out_dir, "sweep.csv");
  WriteFileAtomic(csv_path, csv);
  result->files.push_back(csv_path);
  if (!plots) return;
  const std::string plot_dir = SafeJoin(out_dir, "plots");
  EnsureDirectory(plot_dir);
  for (size_t a = 0; a < plan.axes.size(); ++a) {
    // Marginal over the other axes: every record whose point has this axis value.
    const std::vector<std::string> values = AxisValues(plan, a);
    std::vector<std::vector<GroupMetrics>> groups(lines.size());  // [line][value]
    for (size_t l = 0; l < lines.size(); ++l)
      for (const std::string& value : values) {
        std::vector<const EpisodeRecord*> group;
        for (size_t p = 0; p < plan.points.size(); ++p)
          if (plan.points[p].values[a] == value)
            for (const auto& e : lines[l][p]) group.push_back(&e);
        groups[l].push_back(ComputeGroupMetrics(group));
      }
    for (const std::string& metric : metrics) {
      PlotSeries series;
      series.x_label = plan.axes[a].key;
      series.x_text = values;
      frame(metric, &series);
      series.title =
          metric + " vs " + plan.axes[a].key + " (" + plan.name + ", " + series.title + ")";
      std::vector<PlotLine> drawn;
      for (size_t l = 0; l < lines.size(); ++l) {
        drawn.push_back({lines.size() > 1 ? labels[l] : "", {}});
        for (const GroupMetrics& g : groups[l]) drawn.back().y.push_back(Metric(g, metric));
      }
      const std::string path = SafeJoin(plot_dir, metric + "__" + plan.axes[a].key + ".png");
      WriteFileAtomic(path, RenderMetricPlot(series, drawn));
      result->files.push_back(path);
    }
  }
}

// A detector-only plan: rows per (point, detector), plots with one line per detector.
SweepMergeResult MergeDetectorSweep(const SweepPlan& plan, const std::string& out_dir,
                                    bool allow_partial, bool plots) {
  SweepMergeResult result;
  const size_t n_det = plan.detectors.size();
  std::vector<std::vector<std::vector<EpisodeRecord>>> records(  // [detector][point]
      n_det, std::vector<std::vector<EpisodeRecord>>(plan.points.size()));
  std::vector<std::string> labels;
  for (const SweepDetector& d : plan.detectors) labels.push_back(d.label);
  for (const auto& [run, entry] : ReadPlanResults(plan, out_dir, allow_partial, &result)) {
    const nlohmann::json& by_label = entry.at("detectors");
    for (size_t d = 0; d < n_det; ++d) {
      if (!by_label.contains(labels[d]))
        throw std::runtime_error(out_dir + ": result '" + run->id + "' has no detector '" +
                                 labels[d] +
                                 "' (detectors edited since it ran?); use a new --out folder");
      records[d][static_cast<size_t>(run->point)].push_back(
          EpisodeRecordFromJson(by_label.at(labels[d]), out_dir + " " + run->id + " " + labels[d]));
    }
  }
  std::string csv = "point";
  for (const SweepAxis& axis : plan.axes) csv += "," + CsvField(axis.key);
  csv +=
      ",detector,runs,exceptions,images,gt,detections,AP,AP_lo,AP_hi,AP_S,AP_S_lo,AP_S_hi,AP50,"
      "AP50_lo,AP50_hi,latency_ms_median\n";
  for (size_t p = 0; p < plan.points.size(); ++p)
    for (size_t d = 0; d < n_det; ++d) {
      SortBySeed(&records[d][p]);
      std::vector<const EpisodeRecord*> group;
      int64_t exceptions = 0, images = 0, gt = 0, detections = 0;
      std::vector<double> latency;
      for (const EpisodeRecord& r : records[d][p]) {
        group.push_back(&r);
        exceptions += r.status != "ok";
        images += static_cast<int64_t>(r.frames.size());
        for (const FrameRecord& f : r.frames) {
          for (const GroundTruthBox& g : f.gt) gt += !g.ignore && !g.iscrowd;
          detections += static_cast<int64_t>(f.detections.size());
        }
        latency.insert(latency.end(), r.detector_latency_ms.begin(), r.detector_latency_ms.end());
      }
      const GroupMetrics g = ComputeGroupMetrics(group);
      csv += std::to_string(p);
      for (const std::string& v : plan.points[p].values) csv += "," + CsvField(v);
      csv += "," + CsvField(labels[d]);
      for (int64_t n : {static_cast<int64_t>(group.size()), exceptions, images, gt, detections})
        csv += "," + std::to_string(n);
      for (const MetricValue* m : {&g.ap, &g.ap_s, &g.ap50})
        csv += "," + Num(m->value) + "," + Num(m->lo) + "," + Num(m->hi);
      csv += "," + MedianText(latency) + "\n";
    }
  WriteCsvAndPlots(
      plan, out_dir, csv, plots, records, labels, DetectorSweepMetricNames(),
      [](const std::string& metric, PlotSeries* series) {
        series->title = "95 % bootstrap band over runs";
        series->y_label = metric + " (paper sizes)";
      },
      &result);
  return result;
}

}  // namespace

SweepMergeResult MergeSweep(const SweepPlan& plan, const std::string& out_dir, bool allow_partial,
                            bool plots) {
  if (plan.DetectorOnly()) return MergeDetectorSweep(plan, out_dir, allow_partial, plots);
  SweepMergeResult result;
  std::vector<std::vector<EpisodeRecord>> per_point(plan.points.size());
  for (const auto& [run, entry] : ReadPlanResults(plan, out_dir, allow_partial, &result))
    per_point[static_cast<size_t>(run->point)].push_back(
        EpisodeRecordFromJson(entry.at("episode"), out_dir + " " + run->id));
  for (auto& episodes : per_point) SortBySeed(&episodes);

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
  WriteCsvAndPlots(
      plan, out_dir, csv, plots, {per_point}, {""}, SweepMetricNames(),
      [](const std::string& metric, PlotSeries* series) {
        series->title =
            std::string("95 % ") + (metric == "success" ? "Wilson" : "bootstrap") + " band";
        series->y_label = metric == "success" ? "success rate" : metric + " (paper sizes)";
      },
      &result);
  return result;
}

}  // namespace ffd::eval
