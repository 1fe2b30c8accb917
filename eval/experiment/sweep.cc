#include "eval/experiment/sweep.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "common/parallel_for.h"
#include "detector/detector_config.h"  // header-only: the inline config rule
#include "eval/experiment/output_paths.h"
#include "eval/experiment/results_log.h"
#include "eval/experiment/run_identity.h"
#include "scenes/dataset.h"
#include "scenes/rng.h"
#include "scenes/seeds.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kMaxAxisValues = 10000;
// Every point holds a resolved scenario and every run a line of the plan: both bounded before
// they are built (docs/reliability.md). A point costs about 0.8 ms to plan (4.5 ms under the
// sanitizers, where fuzzing allows 20 s an input); more than 1 000 is a campaign for several
// sweeps.
constexpr int64_t kMaxPoints = 1'000;
constexpr int64_t kMaxRuns = 1'000'000;  // points x seeds

struct SweepFields {
  int64_t version = 1;
  std::string name, base, mode = "grid";
  int64_t samples = 0, sample_seed = 0;
};

void VisitSweep(SweepFields& s, FieldVisitor& v) {
  v.Integer("version", s.version, 1, 1, "sweep format version");
  v.Text("name", s.name, {}, "sweep name for the output folder; \"\" = the file's stem");
  v.Text("base", s.base, {}, "base scenario, relative to the sweep file");
  v.Text("mode", s.mode, {"grid", "random"}, "cartesian product or random sampling");
  v.Integer("samples", s.samples, 0, kMaxPoints, "random mode: points drawn");
  v.Integer("sample_seed", s.sample_seed, 0, INT64_MAX, "random mode: seed of the draw");
}

std::string FormatValue(double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.10g", x);
  return buf;
}

double NumberAt(const YAML::Node& node, const std::string& file, const std::string& key) {
  try {
    if (node.IsScalar())
      if (const double x = node.as<double>(); std::isfinite(x)) return x;
  } catch (const YAML::Exception&) {
  }
  throw ConfigError(Where(file, node) + ": axes." + key + ": expected a finite number");
}

SweepAxis ParseAxis(const std::string& key, const YAML::Node& node, const std::string& file,
                    bool random) {
  SweepAxis axis;
  axis.key = key;
  const std::string where = Where(file, node) + ": axes." + key;
  if (node.IsSequence()) {
    for (const auto& item : node) axis.values.push_back(item);
  } else if (node.IsMap() && node["uniform"]) {
    if (!random) throw ConfigError(where + ": uniform sampling needs mode: random");
    if (node.size() != 1) throw ConfigError(where + ": uniform takes no other keys");
    const YAML::Node u = node["uniform"];
    if (!u.IsSequence() || u.size() != 2) throw ConfigError(where + ": expected uniform: [lo, hi]");
    axis.uniform = true;
    axis.uniform_lo = NumberAt(u[0], file, key);
    axis.uniform_hi = NumberAt(u[1], file, key);
    if (!(axis.uniform_lo <= axis.uniform_hi))
      throw ConfigError(where + ": uniform: expected lo <= hi, got [" +
                        FormatValue(axis.uniform_lo) + ", " + FormatValue(axis.uniform_hi) + "]");
  } else if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string k = kv.first.Scalar();
      if (k != "start" && k != "stop" && k != "step")
        throw ConfigError(Where(file, kv.first) + ": axes." + key + ": unknown key '" + k +
                          "'; a range has start, stop, step");
    }
    if (!node["start"] || !node["stop"] || !node["step"])
      throw ConfigError(where + ": a range needs start, stop and step");
    const double start = NumberAt(node["start"], file, key);
    const double stop = NumberAt(node["stop"], file, key);
    const double step = NumberAt(node["step"], file, key);
    if (!(step > 0) || !(stop >= start))
      throw ConfigError(where + ": a range needs step > 0 and stop >= start, got start " +
                        FormatValue(start) + ", stop " + FormatValue(stop) + ", step " +
                        FormatValue(step));
    const double n = std::floor((stop - start) / step + 1e-9) + 1;  // stop included
    if (n > kMaxAxisValues)
      throw ConfigError(where + ": " + FormatValue(n) + " values; at most " +
                        std::to_string(kMaxAxisValues));
    for (int64_t i = 0; i < static_cast<int64_t>(n); ++i)
      axis.values.push_back(YAML::Node(FormatValue(start + i * step)));
  } else {
    throw ConfigError(where + ": expected a list, {start, stop, step} or {uniform: [lo, hi]}");
  }
  if (!axis.uniform && axis.values.empty()) throw ConfigError(where + ": no values");
  return axis;
}

std::string ValueText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::vector<uint64_t> ParseSeeds(const YAML::Node& node, const std::string& file) {
  const int64_t max = static_cast<int64_t>(scenes::kEvaluationSeeds.end) - 1;
  std::vector<int64_t> list;
  if (node.IsSequence()) {
    for (const auto& item : node) {
      long long x = -1;
      try {
        x = item.as<long long>();
      } catch (const YAML::Exception&) {
      }
      if (x < 0 || x > max)
        throw ConfigError(Where(file, item) + ": seeds: expected an integer in [0, " +
                          std::to_string(max) + "], got '" + ValueText(item) + "'");
      list.push_back(x);
    }
  } else {
    int64_t first = 0, count = 1;
    LoadFields(node, file, "seeds.", [&](FieldVisitor& v) {
      v.Integer("first", first, 0, max, "first seed");
      v.Integer("count", count, 1, 100000, "seeds");
    });
    for (int64_t i = 0; i < count; ++i) list.push_back(first + i);
  }
  std::set<int64_t> seen;
  for (size_t i = 0; i < list.size(); ++i)
    if (!seen.insert(list[i]).second)
      throw ConfigError(Where(file, node.IsSequence() ? node[i] : node) +
                        ": seeds: " + std::to_string(list[i]) + " is listed twice");
  return {list.begin(), list.end()};
}

// detectors: a list of detector sections with an optional label each.
std::vector<SweepDetector> ParseDetectors(const YAML::Node& node, const std::string& file,
                                          const std::string& dir) {
  if (!node.IsSequence() || node.size() == 0)
    throw ConfigError(
        Where(file, node) +
        ": detectors: expected a list of detectors, e.g. [{name: ffd}, {name: color}]");
  std::vector<SweepDetector> out;
  std::set<std::string> labels;
  for (size_t i = 0; i < node.size(); ++i) {
    SweepDetector d;
    d.detector.score_threshold = 0.05;
    const std::string prefix = "detectors[" + std::to_string(i) + "].";
    if (!node[i].IsMap())
      throw ConfigError(Where(file, node[i]) + ": " + prefix.substr(0, prefix.size() - 1) +
                        ": expected a mapping {name: ..., label: ..., weights: ...}");
    if (!node[i]["name"])
      throw ConfigError(Where(file, node[i]) + ": " + prefix + "name: missing; expected one of " +
                        [] {
                          std::string names;
                          for (const auto& n : ScenarioDetectorNames())
                            names += (names.empty() ? "" : ", ") + n;
                          return names;
                        }());
    LoadFields(node[i], file, prefix, [&](FieldVisitor& v) {
      v.Text("label", d.label, {}, "CSV and plot label; \"\" = the name");
      VisitDetectorSection(d.detector, v);
    });
    if (d.label.empty()) d.label = d.detector.name;
    if (SanitizeName(d.label) != d.label)
      throw ConfigError(Where(file, node[i]) + ": " + prefix + "label: '" + d.label +
                        "': expected letters, digits, '-', '_' or '.' only");
    if (!labels.insert(d.label).second)
      throw ConfigError(Where(file, node[i]) + ": " + prefix + "label: '" + d.label +
                        "' is listed twice; give each entry a unique label");
    for (std::string* path : {&d.detector.weights, &d.detector.config}) {
      const bool inline_config =
          path == &d.detector.config && detector::IsInlineDetectorConfig(*path);
      if (!path->empty() && !inline_config && !fs::path(*path).is_absolute())
        *path = (fs::path(dir) / *path).lexically_normal().string();
    }
    out.push_back(d);
  }
  return out;
}

EvalSetSpec ParseEvalSet(const YAML::Node& node, const std::string& file,
                         const std::string& scene_type) {
  EvalSetSpec set;
  std::vector<std::string> presets;
  for (const auto& p : scenes::DatasetPresets()) presets.push_back(p.name);
  if (node)
    LoadFields(node, file, "eval_set.", [&](FieldVisitor& v) {
      v.Text("preset", set.preset, presets,
             "render-dataset preset for viewpoints and image size; absent = by scene type");
      v.Integer("views_per_scene", set.views_per_scene, 0, 10000,
                "images per run (seed); 0 = the preset's");
    });
  if (set.preset.empty()) {
    for (const auto& p : scenes::DatasetPresets())
      if (p.scene_type == scene_type) set.preset = p.name;
    if (set.preset.empty())
      throw ConfigError(file + ": eval_set.preset: no preset for scene type '" + scene_type +
                        "'; name one of the presets");
  }
  if (set.views_per_scene == 0)
    set.views_per_scene = scenes::FindDatasetPreset(set.preset).views_per_scene;
  return set;
}

// Axes a detector-only sweep can vary: what changes the rendered images.
void CheckDetectorAxis(const SweepAxis& axis, const std::string& file, const YAML::Node& node) {
  const std::string& k = axis.key;
  const bool image =
      k.rfind("scene.", 0) == 0 || k.rfind("world.", 0) == 0 || k.rfind("sensor.", 0) == 0;
  const bool blur =
      k == "sensor.motion_blur" || k == "sensor.shutter_fraction" || k == "sensor.blur_depth";
  if (!image || blur)
    throw ConfigError(Where(file, node) + ": axes." + k + ": a detector-only sweep (detectors: " +
                      "given) renders static views without the controller; its axes vary " +
                      "scene.*, world.* or sensor.* (not motion blur), and detectors are listed " +
                      "under detectors:");
}

// A scenario's scalar leaves under dotted keys (array items as key[i]), nulls left out, in the
// order of a depth-first walk: the same for every point of one base.
using FlatFields = std::vector<std::pair<std::string, nlohmann::json>>;

void Flatten(const nlohmann::json& j, const std::string& key, FlatFields* out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) Flatten(v, key.empty() ? k : key + "." + k, out);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) Flatten(j[i], key + "[" + std::to_string(i) + "]", out);
  } else if (!j.is_null()) {
    out->emplace_back(key, j);
  }
}

FlatFields FlatFieldsOf(const ResolvedScenario& scenario) {
  nlohmann::json j = ResolvedScenarioToJson(scenario);
  FlatFields f;
  Flatten(j["resolved"]["scene_spec"], "scene_spec", &f);
  for (const char* drop : {"resolved", "name", "source", "versions", "episodes"}) j.erase(drop);
  Flatten(j, "", &f);
  return f;
}

// Every point's conditions: the flattened fields that differ between points (and are set in all).
// Linear in points x fields: each point's fields are lined up with the first point's by position
// (looked up by key only where the walks part), since the largest plan must load in moments.
void SetConditions(std::vector<SweepPoint>* points) {
  FlatFields front;
  std::vector<std::vector<nlohmann::json>> values;  // per point, the value of each front key
  std::vector<char> everywhere, differs;
  for (const SweepPoint& point : *points) {
    FlatFields f = FlatFieldsOf(point.scenario);
    if (values.empty()) {
      front = f;
      everywhere.assign(front.size(), 1);
      differs.assign(front.size(), 0);
    }
    std::vector<nlohmann::json> aligned(front.size());  // null: the point lacks the key
    std::map<std::string, nlohmann::json*> by_key;      // built only when the walks part
    for (size_t i = 0; i < front.size(); ++i) {
      if (i < f.size() && f[i].first == front[i].first) {
        aligned[i] = std::move(f[i].second);
      } else {
        if (by_key.empty())
          for (auto& [k, v] : f) by_key.emplace(k, &v);
        const auto it = by_key.find(front[i].first);
        if (it != by_key.end()) aligned[i] = *it->second;
      }
      if (aligned[i].is_null())
        everywhere[i] = 0;
      else if (aligned[i] != front[i].second)
        differs[i] = 1;
    }
    values.push_back(std::move(aligned));
  }
  for (size_t i = 0; i < front.size(); ++i) {
    if (!everywhere[i] || !differs[i]) continue;
    for (size_t p = 0; p < points->size(); ++p)
      (*points)[p].conditions[front[i].first] = std::move(values[p][i]);
  }
}

SweepPlan BuildPlan(const YAML::Node& root, const std::string& file, const std::string& dir) {
  if (!root.IsMap()) throw ConfigError(file + ": a sweep must be a YAML mapping");
  const std::set<std::string> known = {"version",   "name",    "base",    "mode",
                                       "axes",      "seeds",   "samples", "sample_seed",
                                       "detectors", "eval_set"};
  YAML::Node scalars(YAML::NodeType::Map);
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (!known.count(key))
      throw ConfigError(Where(file, kv.first) + ": unknown key '" + key +
                        "'; valid keys: axes, base, detectors, eval_set, mode, name, sample_seed, "
                        "samples, seeds, version");
    if (key != "axes" && key != "seeds" && key != "detectors" && key != "eval_set")
      scalars.force_insert(kv.first, kv.second);
  }
  SweepFields f;
  LoadFields(scalars, file, "", [&](FieldVisitor& v) { VisitSweep(f, v); });
  if (!root["version"]) throw ConfigError(file + ": version: missing; expected version: 1");
  if (f.base.empty()) throw ConfigError(file + ": base: missing; name the base scenario file");
  const bool random = f.mode == "random";
  if (random && f.samples < 1)
    throw ConfigError(Where(file, root["mode"]) + ": mode: random needs samples >= 1");

  SweepPlan plan;
  plan.source = file;
  plan.mode = f.mode;
  if (!f.name.empty()) {
    try {
      CheckName(f.name, "name");
    } catch (const std::invalid_argument& e) {
      throw ConfigError(Where(file, root["name"]) + ": " + e.what());
    }
  }
  plan.name = SanitizeName(f.name.empty() ? fs::path(file).stem().string() : f.name);
  const YAML::Node axes = root["axes"];
  if (!axes || !axes.IsMap() || axes.size() == 0)
    throw ConfigError(Where(file, axes ? axes : root) +
                      ": axes: expected a mapping of scenario keys to values");
  for (const auto& kv : axes)
    plan.axes.push_back(ParseAxis(kv.first.Scalar(), kv.second, file, random));
  if (root["eval_set"] && !root["detectors"])
    throw ConfigError(Where(file, root["eval_set"]) +
                      ": eval_set: only for detector-only sweeps; list detectors: too");
  if (root["detectors"]) {
    plan.detectors = ParseDetectors(root["detectors"], file, dir);
    for (const auto& kv : axes)
      for (const SweepAxis& axis : plan.axes)
        if (axis.key == kv.first.Scalar()) CheckDetectorAxis(axis, file, kv.first);
  }

  const fs::path base_path =
      fs::path(f.base).is_absolute() ? fs::path(f.base) : fs::path(dir) / f.base;
  const YAML::Node base = ParseYamlFile(base_path.lexically_normal().string());
  const std::string base_dir = base_path.parent_path().string();
  std::vector<uint64_t> seeds;
  if (root["seeds"]) seeds = ParseSeeds(root["seeds"], file);

  // Every point as axis value nodes, in the documented order.
  std::vector<std::vector<YAML::Node>> points;
  if (random) {
    for (int64_t p = 0; p < f.samples; ++p) {
      scenes::Rng rng(scenes::DeriveSeed(static_cast<uint64_t>(f.sample_seed), "sweep_sample", p));
      std::vector<YAML::Node> point;
      for (const SweepAxis& axis : plan.axes) {
        if (axis.uniform)
          point.push_back(YAML::Node(FormatValue(rng.Uniform(axis.uniform_lo, axis.uniform_hi))));
        else
          point.push_back(
              axis.values[rng.UniformInt(0, static_cast<int64_t>(axis.values.size()) - 1)]);
      }
      points.push_back(point);
    }
  } else {
    double total = 1;
    for (const SweepAxis& axis : plan.axes) total *= static_cast<double>(axis.values.size());
    if (total > kMaxPoints)
      throw ConfigError(file + ": axes: " + FormatValue(total) +
                        " points (the product of the axis lengths); at most " +
                        std::to_string(kMaxPoints));
    std::vector<size_t> idx(plan.axes.size(), 0);
    for (int64_t p = 0; p < static_cast<int64_t>(total); ++p) {
      std::vector<YAML::Node> point;
      for (size_t a = 0; a < plan.axes.size(); ++a) point.push_back(plan.axes[a].values[idx[a]]);
      points.push_back(point);
      for (size_t a = plan.axes.size(); a-- > 0;) {  // last axis fastest
        if (++idx[a] < plan.axes[a].values.size()) break;
        idx[a] = 0;
      }
    }
  }

  if (!seeds.empty() &&
      static_cast<double>(points.size()) * static_cast<double>(seeds.size()) > kMaxRuns)
    throw ConfigError(file + ": " + std::to_string(points.size()) + " points x " +
                      std::to_string(seeds.size()) + " seeds exceed " + std::to_string(kMaxRuns) +
                      " runs; fewer points or seeds");
  int64_t runs = 0;
  for (size_t p = 0; p < points.size(); ++p) {
    SweepPoint point;
    point.index = static_cast<int64_t>(p);
    YAML::Node node = YAML::Clone(base);
    std::string label = base_path.string() + " (sweep " + file + " point " + std::to_string(p);
    for (size_t a = 0; a < plan.axes.size(); ++a) {
      point.values.push_back(ValueText(points[p][a]));
      label += (a ? ", " : ": ") + plan.axes[a].key + "=" + point.values.back();
      try {
        SetYamlPath(node, plan.axes[a].key, points[p][a]);
      } catch (const std::exception& e) {
        throw ConfigError(file + ": axes." + plan.axes[a].key + ": " + e.what());
      }
    }
    label += ")";
    point.scenario = ScenarioFromNode(node, label, base_dir.empty() ? "." : base_dir);
    if (!seeds.empty()) point.scenario.seeds = seeds;
    runs += static_cast<int64_t>(point.scenario.seeds.size());
    if (runs > kMaxRuns)
      throw ConfigError(file + ": " + std::to_string(points.size()) +
                        " points x their seeds exceed " + std::to_string(kMaxRuns) +
                        " runs (at point " + std::to_string(p) + "); fewer points or seeds");
    plan.points.push_back(std::move(point));
  }
  SetConditions(&plan.points);
  if (plan.DetectorOnly())
    plan.eval_set =
        ParseEvalSet(root["eval_set"], file, plan.points.front().scenario.scene_spec.type);
  for (const SweepPoint& point : plan.points) {
    for (uint64_t seed : point.scenario.seeds) {
      SweepRun run;
      run.index = static_cast<int64_t>(plan.runs.size());
      run.point = point.index;
      run.seed = seed;
      char id[64];
      std::snprintf(id, sizeof(id), "p%04lld-s%llu", static_cast<long long>(point.index),
                    static_cast<unsigned long long>(seed));
      run.id = id;
      plan.runs.push_back(run);
    }
  }
  return plan;
}

}  // namespace

SweepPlan LoadSweep(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  return BuildPlan(ParseYamlFile(path), path, dir.empty() ? "." : dir);
}

SweepPlan SweepFromYaml(const std::string& yaml, const std::string& name,
                        const std::string& base_dir) {
  return BuildPlan(ParseYaml(yaml, name), name, base_dir);
}

Shard ParseShard(const std::string& text) {
  long long i = -1, n = -1;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lld/%lld%c", &i, &n, &tail) != 2 || n < 1 || i < 0 || i >= n)
    throw ConfigError("--shard '" + text + "': expected i/n with 0 <= i < n, e.g. 0/4");
  return {i, n};
}

std::vector<SweepRun> ShardRuns(const SweepPlan& plan, const Shard& shard) {
  std::vector<SweepRun> runs;
  for (const SweepRun& run : plan.runs)
    if (run.index % shard.count == shard.index) runs.push_back(run);
  return runs;
}

std::vector<RunIdentity> PlanIdentities(const SweepPlan& plan) {
  std::string detectors;  // detector-only: every listed detector, in order
  for (const SweepDetector& d : plan.detectors)
    detectors += d.label + "=" + DetectorDigest(d.detector) + ";";
  std::vector<RunIdentity> out;
  for (const SweepPoint& point : plan.points) {
    out.push_back(IdentityOf(point.scenario));
    if (plan.DetectorOnly())
      out.back().detector = detectors + "views=" + plan.eval_set.preset + "/" +
                            std::to_string(plan.eval_set.views_per_scene);
  }
  return out;
}

std::string ShardResultsName(const Shard& shard) {
  return "results-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".jsonl";
}

nlohmann::json SweepResultLine(const SweepPlan& plan, const SweepRun& run,
                               const EpisodeRecord& record) {
  nlohmann::json values = nlohmann::json::object();
  const SweepPoint& point = plan.points.at(static_cast<size_t>(run.point));
  for (size_t a = 0; a < plan.axes.size(); ++a) values[plan.axes[a].key] = point.values[a];
  return {{"id", run.id},
          {"point", run.point},
          {"seed", run.seed},
          {"values", values},
          {"conditions", point.conditions},
          {"episode", EpisodeRecordToJson(record)}};
}

namespace {

// Whether a results line records an episode (or, detector-only, a detector) that threw.
bool LineThrew(const nlohmann::json& line) {
  if (line.contains("episode")) return line["episode"].value("status", "") == "exception";
  if (line.contains("detectors"))
    for (const auto& [label, record] : line["detectors"].items())
      if (record.value("status", "") == "exception") return true;
  return false;
}

// The shard's runs its results file cannot stand for (eval/experiment/run_identity.h), each turned
// into its results line by `line`.
SweepRunStats RunShard(const SweepPlan& plan, const SweepRunOptions& options,
                       const std::function<nlohmann::json(const SweepRun&)>& line) {
  EnsureDirectory(options.out_dir);
  ResultsLog log(SafeJoin(options.out_dir, ShardResultsName(options.shard)));
  const std::vector<SweepRun> runs = ShardRuns(plan, options.shard);
  const std::vector<RunIdentity> identities = PlanIdentities(plan);
  SweepRunStats stats;
  stats.total = static_cast<int64_t>(runs.size());
  struct Pending {
    SweepRun run;
    int64_t tries;  // runs of this one before this
  };
  std::vector<Pending> pending;
  std::vector<std::string> reasons;
  for (const SweepRun& run : runs) {
    const std::optional<nlohmann::json> entry = log.Find(run.id);
    const nlohmann::json want =
        FingerprintJson(identities[static_cast<size_t>(run.point)], run.seed);
    const std::string reason = entry ? RerunReason(*entry, want, LineThrew(*entry)) : "new";
    if (reason.empty()) {
      ++stats.skipped;
      continue;
    }
    pending.push_back({run, reason == kRetryReason ? entry->value("tries", int64_t{1}) : 0});
    reasons.push_back(reason);
  }
  if (options.max_episodes >= 0 && static_cast<int64_t>(pending.size()) > options.max_episodes) {
    pending.resize(static_cast<size_t>(options.max_episodes));
    reasons.resize(pending.size());
  }
  std::mutex progress_mutex;
  int64_t done = stats.skipped;
  ParallelFor(pending.size(), options.jobs, [&](size_t i) {
    if (options.stop && options.stop()) return;  // not started: it stays pending
    const SweepRun& run = pending[i].run;
    nlohmann::json entry = line(run);
    entry["fingerprint"] = FingerprintJson(identities[static_cast<size_t>(run.point)], run.seed);
    entry["tries"] = pending[i].tries + 1;
    log.Append(entry);
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    ++stats.ran;
    ++stats.reasons[reasons[i]];
    if (options.failed && LineThrew(entry)) options.failed(run.id, entry);
    if (options.progress) options.progress(done, stats.total);
  });
  for (const SweepRun& run : runs)
    if (const auto entry = log.Find(run.id); entry && LineThrew(*entry)) ++stats.failed;
  return stats;
}

}  // namespace

SweepRunStats RunSweep(const SweepPlan& plan, const EpisodeFn& fn, const SweepRunOptions& options) {
  if (plan.DetectorOnly())
    throw std::invalid_argument(plan.source +
                                ": a detector-only sweep runs through "
                                "RunDetectorSweep");
  return RunShard(plan, options, [&](const SweepRun& run) {
    const ResolvedScenario& scenario = plan.points.at(static_cast<size_t>(run.point)).scenario;
    return SweepResultLine(plan, run, RunEpisodeSafely(fn, scenario, run.seed));
  });
}

SweepRunStats RunDetectorSweep(const SweepPlan& plan, const DetectorSetFn& fn,
                               const SweepRunOptions& options) {
  if (!plan.DetectorOnly())
    throw std::invalid_argument(plan.source + ": not a detector-only sweep (no detectors:)");
  return RunShard(plan, options, [&](const SweepRun& run) {
    const ResolvedScenario& scenario = plan.points.at(static_cast<size_t>(run.point)).scenario;
    std::vector<EpisodeRecord> records;
    std::exception_ptr error;
    try {
      records = fn(scenario, run.seed, plan);
      if (records.size() != plan.detectors.size())
        throw std::logic_error("detector set returned " + std::to_string(records.size()) +
                               " records for " + std::to_string(plan.detectors.size()) +
                               " detectors");
    } catch (...) {
      error = std::current_exception();
    }
    // Each detector's record through the episode checks (validation, seeds, exception status).
    nlohmann::json line = SweepResultLine(plan, run, EpisodeRecord{});
    line.erase("episode");
    nlohmann::json& detectors = line["detectors"] = nlohmann::json::object();
    for (size_t d = 0; d < plan.detectors.size(); ++d) {
      const EpisodeFn one = [&](const ResolvedScenario&, uint64_t) {
        if (error) std::rethrow_exception(error);
        return records[d];
      };
      EpisodeRecord record = RunEpisodeSafely(one, scenario, run.seed);
      record.target_fruit = 0;  // no picking here
      detectors[plan.detectors[d].label] = EpisodeRecordToJson(record);
    }
    return line;
  });
}

}  // namespace ffd::eval
