#include "eval/experiment/regress.h"

#include <cstdio>
#include <filesystem>
#include <set>

#include "common/file_io.h"
#include "common/parallel_for.h"
#include "eval/experiment/episode_summary.h"
#include "eval/metrics/stats.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Rate(int64_t k, int64_t n) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%lld/%lld = %.3f", static_cast<long long>(k),
                static_cast<long long>(n), n ? static_cast<double>(k) / n : 0.0);
  return buf;
}

std::string Ap(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", x);
  return buf;
}

json TallyJson(const ScenarioTally& t) {
  return {{"episodes", t.episodes},
          {"attempts", t.attempts},
          {"successes", t.successes},
          {"picked", t.picked},
          {"target_fruit", t.target_fruit},
          {"AP", t.ap},
          {"AP_S", t.ap_s},
          {"failed_episodes", t.failed_episodes}};
}

ScenarioTally TallyFromJson(const json& j, const std::string& where) {
  try {
    ScenarioTally t;
    t.episodes = j.at("episodes").get<int64_t>();
    t.attempts = j.at("attempts").get<int64_t>();
    t.successes = j.at("successes").get<int64_t>();
    t.picked = j.at("picked").get<int64_t>();
    t.target_fruit = j.at("target_fruit").get<int64_t>();
    t.ap = j.at("AP").get<double>();
    t.ap_s = j.at("AP_S").get<double>();
    t.failed_episodes = j.value("failed_episodes", int64_t{0});
    return t;
  } catch (const json::exception& e) {
    throw std::runtime_error(where + ": malformed baseline entry: " + e.what());
  }
}

GateRow CountRow(const std::string& scenario, const std::string& metric, int64_t base_k,
                 int64_t base_n, int64_t cand_k, int64_t cand_n, double alpha) {
  GateRow row;
  row.scenario = scenario;
  row.metric = metric;
  row.baseline = Rate(base_k, base_n);
  row.candidate = Rate(cand_k, cand_n);
  row.p_value = FisherLowerPValue(cand_k, cand_n, base_k, base_n);
  const double base_rate = base_n ? static_cast<double>(base_k) / base_n : 0;
  const double cand_rate = cand_n ? static_cast<double>(cand_k) / cand_n : 0;
  row.drop = base_rate - cand_rate;
  row.failed = row.p_value < alpha;
  if (row.failed) row.note = "lower than chance explains (p < " + Ap(alpha) + ")";
  if (cand_n == 0 && base_n > 0) {
    row.failed = true;
    row.note = "no " + std::string(metric == "success" ? "attempts" : "target fruit") +
               " (baseline had " + std::to_string(base_n) + ")";
  }
  return row;
}

GateRow ApRow(const std::string& scenario, const std::string& metric, double base, double cand,
              double margin) {
  GateRow row;
  row.scenario = scenario;
  row.metric = metric;
  row.baseline = Ap(base);
  row.candidate = Ap(cand);
  if (base < 0) {
    row.note = "no ground truth in the baseline";
    return row;
  }
  row.drop = base - (cand < 0 ? 0 : cand);
  row.failed = row.drop > margin;
  if (row.failed) row.note = "dropped by more than the margin " + Ap(margin);
  return row;
}

}  // namespace

Suite LoadSuite(const std::string& path) {
  const YAML::Node root = ParseYamlFile(path);
  Suite suite;
  suite.source = path;
  int64_t version = 1;
  std::string name;
  std::vector<std::string> files;
  YAML::Node fields = YAML::Clone(root);
  if (fields.IsMap()) fields.remove("datasets");  // its own loader, below
  LoadFields(fields, path, "", [&](FieldVisitor& v) {
    v.Integer("version", version, 1, 1, "suite format version");
    v.Text("name", name, {}, "suite name (baseline file name)");
    v.Number("alpha", suite.alpha, 1e-6, 0.5, "", "significance of the one-sided count tests");
    v.Number("ap_margin", suite.ap_margin, 0, 1, "", "allowed absolute AP drop");
    v.TextList("scenarios", files, "scenario files, relative to the suite file");
  });
  if (!root["version"]) throw ConfigError(path + ": version: missing; expected version: 1");
  if (files.empty()) throw ConfigError(path + ": scenarios: expected at least one scenario file");
  suite.name = name.empty() ? fs::path(path).stem().string() : name;
  const fs::path dir = fs::path(path).parent_path();
  std::set<std::string> names;
  for (size_t i = 0; i < files.size(); ++i) {
    const fs::path file = fs::path(files[i]).is_absolute() ? fs::path(files[i]) : dir / files[i];
    ResolvedScenario scenario = LoadScenario(file.lexically_normal().string());
    if (!names.insert(scenario.name).second)
      throw ConfigError(Where(path, root["scenarios"][i]) + ": scenarios: the name '" +
                        scenario.name + "' appears twice; names key the baseline");
    suite.scenarios.push_back(std::move(scenario));
  }
  suite.datasets = LoadGateDatasets(root, path);
  return suite;
}

ScenarioTally Tally(const std::vector<EpisodeRecord>& episodes) {
  const EpisodeAggregate a = Aggregate(episodes);
  ScenarioTally t;
  t.episodes = a.episodes;
  t.attempts = a.attempts;
  t.successes = a.successes;
  t.picked = std::min(a.picked, a.target_fruit);
  t.target_fruit = a.target_fruit;
  t.ap = a.ap_paper.ap;
  t.ap_s = a.ap_paper.ap_s;
  t.failed_episodes = a.episodes - a.statuses.at("ok");
  return t;
}

std::vector<std::pair<std::string, ScenarioTally>> RunSuite(const Suite& suite, const EpisodeFn& fn,
                                                            int jobs) {
  struct Job {
    size_t scenario;
    uint64_t seed;
  };
  std::vector<Job> work;
  for (size_t s = 0; s < suite.scenarios.size(); ++s)
    for (uint64_t seed : suite.scenarios[s].seeds) work.push_back({s, seed});
  std::vector<EpisodeRecord> records(work.size());
  ParallelFor(work.size(), jobs, [&](size_t i) {
    records[i] = RunEpisodeSafely(fn, suite.scenarios[work[i].scenario], work[i].seed);
  });
  std::vector<std::pair<std::string, ScenarioTally>> out;
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    std::vector<EpisodeRecord> mine;
    for (size_t i = 0; i < work.size(); ++i)
      if (work[i].scenario == s) mine.push_back(records[i]);
    out.emplace_back(suite.scenarios[s].name, Tally(mine));
  }
  return out;
}

GateReport CompareToBaseline(const Suite& suite,
                             const std::vector<std::pair<std::string, ScenarioTally>>& results,
                             const json& baseline) {
  GateReport report;
  ScenarioTally base_total, cand_total;  // over the scenarios both sides have
  int compared = 0;
  if (!baseline.is_object() || !baseline.contains("scenarios") ||
      !baseline["scenarios"].is_object())
    throw std::runtime_error("baseline: expected {\"scenarios\": {NAME: {...}}}");
  for (const auto& [name, cand] : results) {
    if (!baseline["scenarios"].contains(name)) {
      GateRow row;
      row.scenario = name;
      row.metric = "-";
      row.note = "new scenario: not in the baseline (run with --update to add it)";
      report.rows.push_back(row);
      continue;
    }
    const ScenarioTally base = TallyFromJson(baseline["scenarios"][name], "baseline " + name);
    ++compared;
    for (auto [total, t] : {std::pair{&base_total, &base}, std::pair{&cand_total, &cand}}) {
      total->attempts += t->attempts;
      total->successes += t->successes;
      total->picked += t->picked;
      total->target_fruit += t->target_fruit;
    }
    report.rows.push_back(CountRow(name, "success", base.successes, base.attempts, cand.successes,
                                   cand.attempts, suite.alpha));
    report.rows.push_back(CountRow(name, "picked", base.picked, base.target_fruit, cand.picked,
                                   cand.target_fruit, suite.alpha));
    report.rows.push_back(ApRow(name, "AP", base.ap, cand.ap, suite.ap_margin));
    report.rows.push_back(ApRow(name, "AP_S", base.ap_s, cand.ap_s, suite.ap_margin));
  }
  // Pooled counts: more power than any one short scenario (docs/scenarios.md).
  if (compared >= 2) {
    report.rows.push_back(CountRow("(all)", "success", base_total.successes, base_total.attempts,
                                   cand_total.successes, cand_total.attempts, suite.alpha));
    report.rows.push_back(CountRow("(all)", "picked", base_total.picked, base_total.target_fruit,
                                   cand_total.picked, cand_total.target_fruit, suite.alpha));
  }
  for (const auto& [name, entry] : baseline["scenarios"].items()) {
    bool present = false;
    for (const auto& r : results) present = present || r.first == name;
    if (present) continue;
    GateRow row;
    row.scenario = name;
    row.metric = "-";
    row.note = "in the baseline but not in the suite";
    report.rows.push_back(row);
  }
  for (const GateRow& row : report.rows) report.failed = report.failed || row.failed;
  return report;
}

json ReadBaseline(const std::string& path) {
  if (!fs::exists(path))
    throw std::runtime_error(path + ": no baseline; create it deliberately with --update");
  try {
    return json::parse(ReadFile(path));
  } catch (const json::parse_error& e) {
    throw std::runtime_error(path + ": malformed baseline JSON: " + e.what());
  }
}

json BaselineJson(const Suite& suite,
                  const std::vector<std::pair<std::string, ScenarioTally>>& results) {
  json scenarios = json::object();
  for (const auto& [name, tally] : results) scenarios[name] = TallyJson(tally);
  json seeds = json::object();
  for (const auto& s : suite.scenarios) seeds[s.name] = s.seeds;
  return {{"version", 1},          {"suite", suite.name},
          {"alpha", suite.alpha},  {"ap_margin", suite.ap_margin},
          {"seeds", seeds},        {"versions", VersionsJson()},
          {"scenarios", scenarios}};
}

std::string FormatGateReport(const GateReport& report) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%-4s  %-24s %-8s %-20s %-20s %8s  %s\n", "", "scenario",
                "metric", "baseline", "candidate", "p", "note");
  out += buf;
  for (const GateRow& r : report.rows) {
    std::snprintf(buf, sizeof(buf), "%-4s  %-24s %-8s %-20s %-20s %8s  %s\n",
                  r.failed ? "FAIL" : "ok", r.scenario.c_str(), r.metric.c_str(),
                  r.baseline.c_str(), r.candidate.c_str(),
                  r.p_value >= 0 ? Ap(r.p_value).c_str() : "", r.note.c_str());
    out += buf;
  }
  out += report.failed ? "regression gate: FAILED\n" : "regression gate: passed\n";
  return out;
}

}  // namespace ffd::eval
