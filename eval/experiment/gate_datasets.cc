#include "eval/experiment/gate_datasets.h"

#include <cstdio>
#include <filesystem>
#include <set>

#include "common/config_fields.h"
#include "eval/experiment/regress.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

std::string Value(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", x);
  return buf;
}

// A failing row for a dataset that only one side has.
GateRow Missing(const std::string& name, const std::string& note) {
  GateRow row;
  row.scenario = name;
  row.metric = "-";
  row.failed = true;
  row.note = note;
  return row;
}

}  // namespace

std::vector<GateDataset> LoadGateDatasets(const YAML::Node& suite_root, const std::string& path) {
  std::vector<GateDataset> out;
  const YAML::Node list = suite_root["datasets"];
  if (!list) return out;
  if (!list.IsSequence())
    throw ConfigError(Where(path, list) +
                      ": datasets: expected a list of {name, folder, detector, "
                      "weights, config}");
  const fs::path dir = fs::path(path).parent_path();
  auto resolve = [&](const std::string& p) {
    return p.empty() || fs::path(p).is_absolute() ? p : (dir / p).lexically_normal().string();
  };
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    GateDataset d;
    LoadFields(list[i], path, "datasets[" + std::to_string(i) + "].", [&](FieldVisitor& v) {
      v.Text("name", d.name, {}, "keys the baseline");
      v.Text("folder", d.folder, {}, "COCO folder, relative to the suite file");
      v.Text("detector", d.detector, {}, "registered detector name");
      v.Text("weights", d.weights, {}, "weights file, relative to the suite file");
      v.Text("config", d.config, {}, "inline key=value detector config");
    });
    if (d.name.empty() || d.folder.empty() || d.detector.empty())
      throw ConfigError(Where(path, list[i]) + ": datasets[" + std::to_string(i) +
                        "]: name, folder and detector are required");
    if (!names.insert(d.name).second)
      throw ConfigError(Where(path, list[i]) + ": datasets: the name '" + d.name +
                        "' appears twice; names key the baseline");
    d.folder = resolve(d.folder);
    d.weights = resolve(d.weights);
    out.push_back(std::move(d));
  }
  return out;
}

DatasetScores ScoreDatasets(const std::vector<GateDataset>& datasets, const DatasetScoreFn& fn) {
  DatasetScores out;
  for (const GateDataset& d : datasets) out.emplace_back(d.name, fn(d));
  return out;
}

void CompareDatasets(const DatasetScores& scores, const nlohmann::json& baseline, double margin,
                     GateReport* report) {
  const nlohmann::json empty = nlohmann::json::object();
  const nlohmann::json& base = baseline.contains("datasets") && baseline["datasets"].is_object()
                                   ? baseline["datasets"]
                                   : empty;
  for (const auto& [name, score] : scores) {
    if (!base.contains(name)) {
      report->rows.push_back(
          Missing(name, "dataset not in the baseline (run with --update to add it)"));
      continue;
    }
    for (const auto& [metric, cand] : {std::pair<const char*, double>{"AP", score.ap},
                                       {"AP50", score.ap50},
                                       {"AP_S", score.ap_s}}) {
      GateRow row;
      row.scenario = name;
      row.metric = metric;
      const double b = base[name].value(metric, -1.0);
      row.baseline = Value(b);
      row.candidate = Value(cand);
      row.drop = b - std::max(0.0, cand);
      row.failed = b >= 0 && row.drop > margin;
      if (row.failed) row.note = "dropped by more than the margin " + Value(margin);
      report->rows.push_back(row);
    }
  }
  for (const auto& [name, entry] : base.items()) {
    bool present = false;
    for (const auto& s : scores) present = present || s.first == name;
    if (!present)
      report->rows.push_back(Missing(name, "dataset in the baseline but not in the suite"));
  }
  for (const GateRow& row : report->rows) report->failed = report->failed || row.failed;
}

nlohmann::json DatasetScoresJson(const DatasetScores& scores) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, s] : scores)
    out[name] = {{"images", s.images},
                 {"annotations", s.annotations},
                 {"AP", s.ap},
                 {"AP50", s.ap50},
                 {"AP_S", s.ap_s}};
  return out;
}

}  // namespace ffd::eval
