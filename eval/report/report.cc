// WriteReport's dispatch, and the gate's page.
#include "eval/report/report.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "common/file_io.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/scenario.h"
#include "eval/experiment/sweep.h"
#include "eval/report/html.h"

namespace ffd::eval::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Rate(const json& tally, const char* num, const char* den) {
  if (!tally.is_object() || !tally.contains(num) || !tally.contains(den)) return "-";
  const int64_t n = tally[num].get<int64_t>(), d = tally[den].get<int64_t>();
  return std::to_string(n) + " / " + std::to_string(d) +
         (d > 0 ? " = " + Fixed(static_cast<double>(std::min(n, d)) / static_cast<double>(d)) : "");
}

// A number of a tally or a dataset's scores ("AP", "AP_S", ...), as the baseline file names it.
std::string Value(const json& scores, const std::string& key) {
  if (scores.is_object() && scores.contains(key) && scores[key].is_number())
    return Fixed(scores[key].get<double>());
  return "-";
}

std::string Signed(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%+.3f", x);
  return buf;
}

}  // namespace

OutputKind DetectOutputKind(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": no such folder");
  if (fs::exists(fs::path(dir) / "gate.json")) return OutputKind::kGate;
  if (fs::exists(fs::path(dir) / "episodes.jsonl") && fs::exists(fs::path(dir) / "resolved.json"))
    return OutputKind::kRun;
  if (!SweepResultFiles(dir).empty()) return OutputKind::kSweep;
  throw std::runtime_error(dir +
                           ": not an output folder of ffdtb run (episodes.jsonl and "
                           "resolved.json), sweep (results-*.jsonl) or regress (gate.json)");
}

std::string WriteReport(const std::string& dir, const ReportOptions& options) {
  std::string html;
  switch (DetectOutputKind(dir)) {
    case OutputKind::kRun:
      html = RunReportHtml(dir, options);
      break;
    case OutputKind::kSweep:
      html = SweepReportHtml(dir);
      break;
    case OutputKind::kGate:
      html = GateReportHtml(dir);
      break;
  }
  const std::string path = SafeJoin(dir, "report.html");
  WriteFileAtomic(path, html);
  return path;
}

json GateJson(const Suite& suite, const std::string& baseline_path, const json& baseline,
              const std::vector<std::pair<std::string, ScenarioTally>>& results,
              const DatasetScores& datasets, const GateReport& report) {
  json rows = json::array();
  for (const GateRow& r : report.rows)
    rows.push_back({{"scenario", r.scenario},
                    {"metric", r.metric},
                    {"baseline", r.baseline},
                    {"candidate", r.candidate},
                    {"p_value", r.p_value},
                    {"drop", r.drop},
                    {"failed", r.failed},
                    {"note", r.note}});
  json sources = json::object();
  for (const ResolvedScenario& s : suite.scenarios) sources[s.name] = s.source;
  return {{"suite", suite.name},
          {"source", suite.source},
          {"alpha", suite.alpha},
          {"ap_margin", suite.ap_margin},
          {"baseline_path", baseline_path},
          {"failed", report.failed},
          {"rows", rows},
          {"scenarios", sources},
          {"candidate", BaselineJson(suite, results)["scenarios"]},
          {"baseline", baseline.value("scenarios", json::object())},
          {"candidate_datasets", DatasetScoresJson(datasets)},
          {"baseline_datasets", baseline.value("datasets", json::object())},
          {"baseline_versions", baseline.value("versions", json::object())},
          {"versions", VersionsJson()}};
}

std::string GateReportHtml(const std::string& dir) {
  const std::string file = SafeJoin(dir, "gate.json");
  json g;
  try {
    g = json::parse(ReadFile(file));
  } catch (const json::exception& e) {
    throw std::runtime_error(file + ": not JSON: " + e.what());
  }
  const bool failed = g.value("failed", true);
  std::string body = "<h1>Regression gate: " + Escape(g.value("suite", "?")) + "</h1>";
  body += std::string("<p><span class=\"verdict ") + (failed ? "fail\">FAILED" : "ok\">passed") +
          "</span></p>";
  body += "<p>Suite <code>" + Escape(g.value("source", "")) + "</code> against baseline <code>" +
          Escape(g.value("baseline_path", "")) + "</code>. A count check fails when a one-sided " +
          "Fisher exact test gives p &lt; alpha = " + Fixed(g.value("alpha", 0.05), 2) +
          "; AP checks fail on a drop of more than " + Fixed(g.value("ap_margin", 0.05), 2) +
          " (docs/scenarios.md, \"The regression gate\").</p>";
  body += "<h2>Checks</h2>";
  Table checks;
  checks.header = {"", "scenario", "metric", "baseline", "this run", "drop", "p", "note"};
  for (const json& r : g.value("rows", json::array())) {
    const bool f = r.value("failed", false);
    const double p = r.value("p_value", -1.0);
    checks.rows.push_back({f ? "FAIL" : "ok", Escape(r.value("scenario", "")),
                           Escape(r.value("metric", "")), Escape(r.value("baseline", "")),
                           Escape(r.value("candidate", "")), Signed(r.value("drop", 0.0)),
                           p >= 0 ? Fixed(p, 4) : "", Escape(r.value("note", ""))});
    checks.classes.push_back(f ? "fail" : "ok");
  }
  body += checks.Html();
  body += "<h2>Baseline beside this run</h2>";
  Table side;
  side.header = {"scenario",           "source",
                 "success (baseline)", "success (this run)",
                 "picked (baseline)",  "picked (this run)",
                 "AP (baseline)",      "AP (this run)",
                 "AP_S (baseline)",    "AP_S (this run)",
                 "failed episodes"};
  const json candidate = g.value("candidate", json::object());
  const json baseline = g.value("baseline", json::object());
  const json sources = g.value("scenarios", json::object());
  for (const auto& [name, c] : candidate.items()) {
    const json b = baseline.value(name, json());
    side.rows.push_back({Escape(name), "<code>" + Escape(sources.value(name, "")) + "</code>",
                         Rate(b, "successes", "attempts"), Rate(c, "successes", "attempts"),
                         Rate(b, "picked", "target_fruit"), Rate(c, "picked", "target_fruit"),
                         Value(b, "AP"), Value(c, "AP"), Value(b, "AP_S"), Value(c, "AP_S"),
                         std::to_string(c.value("failed_episodes", 0))});
  }
  body += side.Html();
  const json candidate_sets = g.value("candidate_datasets", json::object());
  const json baseline_sets = g.value("baseline_datasets", json::object());
  if (!candidate_sets.empty() || !baseline_sets.empty()) {
    body += "<h2>Datasets: the detector on fixed images</h2>";
    Table sets;
    sets.header = {"dataset",         "images",          "AP (baseline)",   "AP (this run)",
                   "AP50 (baseline)", "AP50 (this run)", "AP_S (baseline)", "AP_S (this run)"};
    json names = candidate_sets;
    names.update(baseline_sets);  // a dataset either side lacks still gets its row
    for (const auto& [name, unused] : names.items()) {
      const json b = baseline_sets.value(name, json()), c = candidate_sets.value(name, json());
      const json& either = c.is_object() ? c : b;
      sets.rows.push_back({Escape(name), std::to_string(either.value("images", int64_t{0})),
                           Value(b, "AP"), Value(c, "AP"), Value(b, "AP50"), Value(c, "AP50"),
                           Value(b, "AP_S"), Value(c, "AP_S")});
    }
    body += sets.Html();
  }
  body += "<p class=\"muted\">This run: ffdtb " +
          Escape(g.value("versions", json::object()).value("ffdtb", "?")) + "; baseline: ffdtb " +
          Escape(g.value("baseline_versions", json::object()).value("ffdtb", "?")) + ".</p>";
  return Page("gate " + g.value("suite", std::string("?")), body);
}

}  // namespace ffd::eval::report
