// Sweeps: a base scenario, axes that vary scenario fields, and repetitions over seeds, expanded
// into one deterministic ordered list of runs (one episode each) with stable ids; shards; a
// resumable parallel runner writing JSON Lines; and the merge into one CSV.
//
// Sweep YAML (version 1):
//   base: orchard_pick.yaml          # scenario, relative to the sweep file
//   mode: grid                       # grid (cartesian product) or random
//   axes:                            # dotted scenario keys, in file order
//     sensor.gaussian_noise: [0, 4, 8]                      # a list
//     detector.score_threshold: {start: 0.1, stop: 0.5, step: 0.2}   # a range, stop included
//     world.light_scale: {uniform: [0.3, 1.5]}              # random mode only
//   samples: 20                      # random mode: points drawn
//   sample_seed: 0                   # random mode: the draw's seed
//   seeds: {first: 0, count: 5}      # or a list; absent: the base scenario's seeds
//   detectors: [{name: ffd}, {name: color, label: colour}]   # a detector-only sweep (below)
//   eval_set: {preset: tree, views_per_scene: 4}              # detector-only: the images
// With `detectors`, a run renders views_per_scene images of the point's scene (its seed's scene,
// the base scenario's scene spec after overrides and world effects, fruit static), from the
// preset's viewpoints at its resolution, applies the point's sensor effects and runs every listed
// detector on the same images: no controller, no physics. Axes may then vary only scene.*,
// world.* and sensor.* (not motion blur: the views are static).
// Point order: grid points with the last axis varying fastest, or samples in draw order; runs
// are point-major, then seeds in order. Run id "p<point>-s<seed>".
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "eval/experiment/episode_record.h"
#include "eval/experiment/run_identity.h"
#include "eval/experiment/scenario.h"

namespace ffd::eval {

struct SweepAxis {
  std::string key;                 // dotted scenario key
  std::vector<YAML::Node> values;  // list or range values
  double uniform_lo = 0, uniform_hi = 0;
  bool uniform = false;  // random mode: continuous in [lo, hi]
};

struct SweepPoint {
  int64_t index = 0;
  std::vector<std::string> values;  // one per axis, as text (CSV, plots)
  ResolvedScenario scenario;
  // The point's conditions: every scenario field and resolved scene-spec key ("sensor.*",
  // "world.*", "wind.*", "scene_spec.lighting.sun_intensity", ...) whose value differs between
  // the plan's points, flattened to dotted keys with number, bool or text values.
  nlohmann::json conditions = nlohmann::json::object();
};

struct SweepRun {
  int64_t index = 0;  // in the ordered list
  std::string id;     // "p0003-s12"
  int64_t point = 0;
  uint64_t seed = 0;
};

// A detector of a detector-only sweep: the scenario's detector section (weights and config
// relative to the sweep file; score_threshold defaults to 0.05 as in `ffdtb detect`, since AP
// needs the low-scored boxes) and the label its CSV rows and plot lines carry (default: name).
struct SweepDetector {
  std::string label;
  DetectorSection detector;
};

// The images of a detector-only run: a render-dataset preset's viewpoints and image size.
struct EvalSetSpec {
  std::string preset;           // "" = by scene type: orchard -> tree, farm -> harvest
  int64_t views_per_scene = 0;  // images per run (seed); 0 = the preset's
};

struct SweepPlan {
  std::string source;  // the sweep file
  std::string name;    // sanitised, for the output folder
  std::string mode = "grid";
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;
  std::vector<SweepRun> runs;
  std::vector<SweepDetector> detectors;  // non-empty: a detector-only sweep
  EvalSetSpec eval_set;                  // resolved (preset and views set) when detector-only

  bool DetectorOnly() const { return !detectors.empty(); }
};

// Loads a sweep and resolves every point's scenario (all are checked before anything runs);
// throws ConfigError naming the file, line and key (or the point and axis values).
SweepPlan LoadSweep(const std::string& path);
SweepPlan SweepFromYaml(const std::string& yaml, const std::string& name,
                        const std::string& base_dir);

struct Shard {
  int64_t index = 0, count = 1;  // shard i of n, 0 <= i < n
};
// Parses "i/n"; throws ConfigError on anything else.
Shard ParseShard(const std::string& text);
// Runs of shard i of n: every run whose index % n == i (round robin spreads slow axis values).
std::vector<SweepRun> ShardRuns(const SweepPlan& plan, const Shard& shard);
// results-<i>-of-<n>.jsonl
std::string ShardResultsName(const Shard& shard);
// Every shard's results file in `out_dir` (results-*.jsonl), sorted; throws std::runtime_error
// naming the folder when it cannot be listed.
std::vector<std::string> SweepResultFiles(const std::string& out_dir);

struct SweepRunOptions {
  std::string out_dir;  // the sweep's output folder
  Shard shard;
  int jobs = 1;               // worker threads, one EpisodeFn call each
  int64_t max_episodes = -1;  // stop after this many new episodes (-1: all); tests simulate a kill
  std::function<void(int64_t done, int64_t total)> progress;  // may be empty
  // Hears each run that ended with a status other than ok: its id and results line.
  std::function<void(const std::string& id, const nlohmann::json& line)> failed;
  std::function<bool()> stop;  // as RunOptions::stop
};

// Runs of the shard: total, reused (skipped), run now and why, failed.
using SweepRunStats = ResumeStats;

// The identity (eval/experiment/run_identity.h) of each point's runs, by point index; a
// detector-only plan's detector part covers every listed detector and the eval set.
std::vector<RunIdentity> PlanIdentities(const SweepPlan& plan);

// Runs the shard's runs that its results file cannot stand for (no line, a line of another
// definition, detector, weights or build, or one that threw and was not yet retried), appending
// one line per episode with its "fingerprint" and "tries".
SweepRunStats RunSweep(const SweepPlan& plan, const EpisodeFn& fn, const SweepRunOptions& options);

// A detector-only run: the records (one per plan.detectors entry, in order; frames = the rendered
// images with their ground truth and that detector's boxes, no attempts) of one seed of a point.
using DetectorSetFn = std::function<std::vector<EpisodeRecord>(
    const ResolvedScenario& scenario, uint64_t seed, const SweepPlan& plan)>;
// The same runner for a detector-only plan: one results line per run holding every detector's
// record. An exception from `fn` gives every detector an "exception" record (the sweep goes on).
SweepRunStats RunDetectorSweep(const SweepPlan& plan, const DetectorSetFn& fn,
                               const SweepRunOptions& options);

// One results line: run id, point, axis values, the point's conditions, seed and the episode
// record.
nlohmann::json SweepResultLine(const SweepPlan& plan, const SweepRun& run,
                               const EpisodeRecord& record);

struct SweepMergeResult {
  int64_t expected = 0, found = 0, duplicates = 0;
  int64_t stale = 0;               // lines of another definition (edited since they ran), left out
  std::vector<std::string> files;  // written
};

// Reads every results-*.jsonl in out_dir, and writes sweep.csv (one row per point: axis values,
// episodes, statuses, success and picked rates with Wilson intervals, AP and AP_S with bootstrap
// intervals, time per pick) and, with `plots`, plots/<metric>__<axis>.png. Only lines whose
// fingerprint matches the plan count; the others are stale and left out. Missing runs are an
// error unless `allow_partial`. A detector-only plan writes one row per (point, detector): runs,
// images, ground truth, detections, exceptions, AP, AP_S and AP50 with bootstrap intervals over
// runs, median latency; its plots draw one line per detector.
SweepMergeResult MergeSweep(const SweepPlan& plan, const std::string& out_dir, bool allow_partial,
                            bool plots);

// The results lines a merge accepted, with its counts: MergeSweep writes them to
// out_dir/merged_results.json (atomically, when it writes sweep.csv), so the report shows the
// runs the CSV counts and never reads a stale line itself.
inline constexpr const char* kMergedResultsFile = "merged_results.json";
struct MergedSweepResults {
  std::map<std::string, nlohmann::json> entries;  // by run id
  SweepMergeResult counts;                        // expected, found, duplicates, stale
};
// Throws std::runtime_error naming the file when it is missing (never merged) or malformed.
MergedSweepResults ReadMergedSweepResults(const std::string& out_dir);

}  // namespace ffd::eval
