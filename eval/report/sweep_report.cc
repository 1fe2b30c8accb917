// The report of one `ffdtb sweep` folder, and its sensitivity input.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/file_io.h"
#include "eval/experiment/episode_summary.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/sweep.h"
#include "eval/report/html.h"
#include "eval/report/report.h"

namespace ffd::eval::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// CSV rows; fields may be quoted with "" escapes (as the merge writes them).
std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      rows.back().push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      rows.back().push_back(cell);
      cell.clear();
      rows.emplace_back();
    } else {
      cell += c;
    }
  }
  if (!cell.empty() || !rows.back().empty()) rows.back().push_back(cell);
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

bool ParseNumber(const std::string& text, double* out) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0') return false;
  *out = x;
  return true;
}

std::string SensitivitySection(const SensitivityResult& r) {
  std::string out = "<h2>Which conditions predict failure</h2>";
  out += "<p>Logistic regression of each episode's successful attempts out of its attempts (" +
         std::to_string(r.episodes) + " episodes, " + std::to_string(r.attempts) + " attempts, " +
         std::to_string(r.successes) +
         " successes) on the conditions that varied, each standardised: a coefficient is the "
         "change of the log-odds of success per standard deviation of that condition (negative: "
         "failures rise with it), with a 95 % percentile-bootstrap interval over episodes (" +
         std::to_string(r.bootstrap) +
         " resamples). Swing: the model's success at the condition's largest value minus at its "
         "smallest, the others as they were.</p>";
  Table t;
  t.header = {"rank", "condition", "log-odds / sd", "95 % interval", "swing", "range", "verdict"};
  for (size_t k = 0; k < r.ranked.size(); ++k) {
    const ConditionEffect& e = r.ranked[k];
    char coef[32], lo[32], hi[32], swing[32];
    std::snprintf(coef, sizeof(coef), "%+.3f", e.coefficient);
    std::snprintf(lo, sizeof(lo), "%+.3f", e.lo);
    std::snprintf(hi, sizeof(hi), "%+.3f", e.hi);
    std::snprintf(swing, sizeof(swing), "%+.3f", e.swing);
    char range[64];
    std::snprintf(range, sizeof(range), "%.3g to %.3g", e.min, e.max);
    t.rows.push_back({std::to_string(k + 1), "<code>" + Escape(e.name) + "</code>", coef,
                      std::string("[") + lo + ", " + hi + "]", swing, range,
                      e.Significant()
                          ? (e.coefficient < 0 ? "failure rises with it" : "failure falls with it")
                          : "no clear effect"});
    t.classes.push_back(e.Significant() && e.coefficient < 0 ? "fail" : "");
  }
  out += t.Html();
  if (!r.dropped.empty()) {
    out += "<p class=\"muted\">Not fitted: ";
    for (size_t k = 0; k < r.dropped.size(); ++k) out += (k ? "; " : "") + Escape(r.dropped[k]);
    out += ".</p>";
  }
  out += "<h3>Partial dependence of the top conditions</h3><div class=\"plots\">";
  for (const PartialDependence& pd : r.dependence) {
    SvgPlotFrame frame;
    frame.title = "success vs " + pd.name;
    frame.x_label = pd.name;
    frame.y_label = "grasp success";
    SvgLine model{"model (95 % band)", pd.x, pd.y, pd.lo, pd.hi, false};
    SvgLine observed{"observed, quantile bins", pd.bin_x, pd.bin_rate, pd.bin_lo, pd.bin_hi, true};
    out += SvgPlot(frame, {model, observed});
  }
  return out + "</div>";
}

}  // namespace

SensitivityInput SweepSensitivityInput(const std::string& dir) {
  const std::map<std::string, json> entries = ReadMergedSweepResults(dir).entries;
  std::vector<json> conditions;
  std::set<std::string> axes;  // fitted first: a condition moving with an axis is named by it
  SensitivityInput in;
  for (const auto& [id, line] : entries) {
    const json values = line.value("values", json::object());
    for (const auto& [key, v] : values.items()) axes.insert(key);
    if (!line.contains("episode"))
      throw std::runtime_error(dir + ": result '" + id +
                               "' has no episode (a detector-only sweep has no grasp attempts to "
                               "analyse)");
    const EpisodeRecord r = EpisodeRecordFromJson(line["episode"], dir + " " + id);
    int64_t successes = 0;
    for (const AttemptSummary& a : r.attempts) successes += a.success;
    in.successes.push_back(successes);
    in.attempts.push_back(static_cast<int64_t>(r.attempts.size()));
    json c = line.value("conditions", json::object());
    if (c.empty()) c = line.value("values", json::object());  // written before conditions were
    conditions.push_back(c);
  }
  // Columns: numbers (and number-like text, bools) as they are; other text one-hot.
  std::map<std::string, std::map<std::string, int>> levels;  // text key -> value -> count
  std::set<std::string> numeric;
  for (const json& c : conditions)
    for (const auto& [key, value] : c.items()) {
      double x = 0;
      if (value.is_number() || value.is_boolean() ||
          (value.is_string() && ParseNumber(value.get<std::string>(), &x)))
        numeric.insert(key);
      else
        ++levels[key][value.is_string() ? value.get<std::string>() : value.dump()];
    }
  for (const auto& [key, count] : levels) numeric.erase(key);
  std::vector<std::pair<std::string, std::string>> one_hot;  // (key, value)
  for (const auto& [key, count] : levels) {
    std::string most = count.begin()->first;
    for (const auto& [value, n] : count)
      if (n > count.at(most)) most = value;
    for (const auto& [value, n] : count)
      if (value != most) one_hot.push_back({key, value});
  }
  std::vector<std::string> columns;
  for (const std::string& key : numeric)
    if (axes.count(key)) columns.push_back(key);
  for (const std::string& key : numeric)
    if (!axes.count(key)) columns.push_back(key);
  for (const std::string& key : columns) in.names.push_back(key);
  for (const auto& [key, value] : one_hot) in.names.push_back(key + "=" + value);
  for (const json& c : conditions) {
    std::vector<double> row;
    for (const std::string& key : columns) {
      const json v = c.value(key, json());
      double x = 0;
      if (v.is_number())
        x = v.get<double>();
      else if (v.is_boolean())
        x = v.get<bool>() ? 1 : 0;
      else if (!v.is_string() || !ParseNumber(v.get<std::string>(), &x))
        throw std::runtime_error(dir + ": condition '" + key +
                                 "' missing or not a number in a "
                                 "result; the sweep's results mix definitions");
      row.push_back(x);
    }
    for (const auto& [key, value] : one_hot) {
      const json v = c.value(key, json());
      row.push_back((v.is_string() ? v.get<std::string>() : v.dump()) == value ? 1 : 0);
    }
    in.x.push_back(row);
  }
  return in;
}

std::string SweepReportHtml(const std::string& dir_text) {
  const fs::path dir(dir_text);
  const MergedSweepResults merged = ReadMergedSweepResults(dir_text);
  const std::map<std::string, json>& entries = merged.entries;
  const int64_t duplicates = merged.counts.duplicates, stale = merged.counts.stale;
  const std::string name = dir.filename().string();
  std::string body = "<h1>Sweep: " + Escape(name) + "</h1><p class=\"muted\">" +
                     Escape(fs::absolute(dir).lexically_normal().string()) + "</p>";
  bool detector_only = false;
  std::vector<EpisodeRecord> episodes;
  std::set<int64_t> points;
  std::set<std::string> axes;
  for (const auto& [id, line] : entries) {
    points.insert(line.value("point", int64_t{-1}));
    const json values = line.value("values", json::object());
    for (const auto& [key, v] : values.items()) axes.insert(key);
    if (line.contains("detectors")) detector_only = true;
    if (line.contains("episode"))
      episodes.push_back(EpisodeRecordFromJson(line["episode"], dir_text + " " + id));
  }
  std::string axis_list;
  for (const std::string& a : axes) axis_list += (axis_list.empty() ? "" : ", ") + a;
  body += "<h2>Summary</h2>";
  Table s;
  s.header = {"what", "value"};
  s.rows.push_back(
      {"kind", detector_only ? "detector-only (AP per detector, no controller)" : "episodes"});
  s.rows.push_back(
      {"runs with results",
       std::to_string(entries.size()) + " of " + std::to_string(merged.counts.expected) +
           (duplicates ? ", " + std::to_string(duplicates) + " duplicates ignored" : "") +
           (stale ? ", " + std::to_string(stale) + " stale lines of an edited sweep left out"
                  : "")});
  s.rows.push_back({"points", std::to_string(points.size())});
  s.rows.push_back({"axes", "<code>" + Escape(axis_list) + "</code>"});
  if (!episodes.empty()) {
    const EpisodeAggregate a = Aggregate(episodes);
    s.rows.push_back({"grasp success, all points",
                      std::to_string(a.successes) + " / " + std::to_string(a.attempts) + " = " +
                          WithInterval(a.success_rate, a.success_ci.lo, a.success_ci.hi) +
                          " (Wilson 95 %)"});
    s.rows.push_back({"AP (paper), all points", Fixed(a.ap_paper.ap)});
  }
  body += s.Html();

  const fs::path csv = dir / "sweep.csv";
  body += "<h2>Points (sweep.csv)</h2>";
  if (fs::exists(csv)) {
    const auto rows = ParseCsv(ReadFile(csv.string()));
    Table t;
    if (!rows.empty()) {
      for (const std::string& h : rows[0]) t.header.push_back(Escape(h));
      for (size_t r = 1; r < rows.size(); ++r) {
        std::vector<std::string> cells;
        for (const std::string& c : rows[r]) cells.push_back(Escape(c));
        t.rows.push_back(cells);
      }
    }
    body += "<div class=\"scroll\">" + t.Html() + "</div>";
  } else {
    body += "<p>No sweep.csv yet: merge first (<code>ffdtb sweep SWEEP --merge-only</code>).</p>";
  }

  std::vector<fs::path> plots;
  if (fs::is_directory(dir / "plots"))
    for (const auto& entry : fs::directory_iterator(dir / "plots"))
      if (entry.path().extension() == ".png") plots.push_back(entry.path());
  std::sort(plots.begin(), plots.end());
  body += "<h2>Plots</h2>";
  if (plots.empty()) body += "<p>No plots (merged with --no-plots?).</p>";
  body += "<div class=\"plots\">";
  for (const fs::path& p : plots)
    body += "<figure><img alt=\"" + Escape(p.stem().string()) + "\" src=\"" +
            DataUri(ReadFile(p.string()), "image/png") + "\"><figcaption>" +
            Escape(p.filename().string()) + "</figcaption></figure>";
  body += "</div>";

  if (!detector_only && !episodes.empty()) {
    const SensitivityInput in = SweepSensitivityInput(dir_text);
    int64_t attempts = 0;
    for (int64_t n : in.attempts) attempts += n;
    if (in.names.empty() || attempts == 0) {
      body += "<h2>Which conditions predict failure</h2><p>Nothing to analyse: " +
              std::string(in.names.empty() ? "no condition varies between the points"
                                           : "no grasp attempts") +
              ".</p>";
    } else {
      const SensitivityResult r = AnalyseSensitivity(in);
      body += r.ranked.empty() ? "<h2>Which conditions predict failure</h2><p>No condition "
                                 "varies between the episodes.</p>"
                               : SensitivitySection(r);
    }
  }
  return Page("sweep " + name, body);
}

}  // namespace ffd::eval::report
