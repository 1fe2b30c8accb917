#include "eval/experiment/run_outputs.h"

#include <algorithm>
#include <mutex>
#include <optional>
#include <set>

#include "common/file_io.h"
#include "common/parallel_for.h"
#include "eval/experiment/episode_summary.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/results_log.h"
#include "eval/metrics/coco_io.h"

namespace ffd::eval {
namespace {

using nlohmann::json;

json Xywh(const Box& b) { return json::array({b.x0, b.y0, b.Width(), b.Height()}); }

}  // namespace

std::string EpisodeId(uint64_t seed) { return "s" + std::to_string(seed); }

std::vector<EpisodeRecord> RunScenario(const ResolvedScenario& scenario, const EpisodeFn& fn,
                                       const RunOptions& options, ResumeStats* stats) {
  ResumeStats local;
  if (!stats) stats = &local;
  *stats = ResumeStats{};
  std::set<uint64_t> unique(scenario.seeds.begin(), scenario.seeds.end());
  if (unique.size() != scenario.seeds.size())
    throw std::invalid_argument(scenario.source + ": episodes.seeds: a seed is listed twice");
  EnsureDirectory(options.out_dir);
  ResultsLog log(SafeJoin(options.out_dir, "episodes.jsonl"));
  const RunIdentity identity = IdentityOf(scenario);
  struct Pending {
    uint64_t seed;
    int64_t tries;  // runs of this episode before this one
  };
  std::vector<Pending> pending;
  std::vector<std::string> reasons;
  for (uint64_t seed : scenario.seeds) {
    const std::optional<json> line = log.Find(EpisodeId(seed));
    std::string reason = line ? RerunReason(*line, FingerprintJson(identity, seed),
                                            line->value("status", "") == "exception")
                              : "new";
    if (reason.empty()) {
      try {
        EpisodeRecordFromJson(*line, "");
      } catch (const std::invalid_argument&) {
        reason = "its record does not read back";
      }
    }
    if (reason.empty()) {
      ++stats->skipped;
      continue;
    }
    const bool retry = line && reason == kRetryReason;
    pending.push_back({seed, retry ? line->value("tries", int64_t{1}) : 0});
    reasons.push_back(reason);
  }
  if (options.max_episodes >= 0 && static_cast<int64_t>(pending.size()) > options.max_episodes) {
    pending.resize(static_cast<size_t>(options.max_episodes));
    reasons.resize(pending.size());
  }
  stats->total = static_cast<int64_t>(scenario.seeds.size());
  int64_t done = stats->skipped;
  std::mutex mutex;
  ParallelFor(pending.size(), options.jobs, [&](size_t i) {
    if (options.stop && options.stop()) return;  // not started: it stays pending
    const uint64_t seed = pending[i].seed;
    const EpisodeRecord record = RunEpisodeSafely(fn, scenario, seed);
    json line = EpisodeRecordToJson(record);
    line["id"] = EpisodeId(seed);
    line["fingerprint"] = FingerprintJson(identity, seed);
    line["tries"] = pending[i].tries + 1;
    log.Append(line);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    ++stats->ran;
    ++stats->reasons[reasons[i]];
    if (record.status != "ok" && options.failed) options.failed(EpisodeId(seed), record);
    if (options.progress) options.progress(done, stats->total);
  });
  std::vector<EpisodeRecord> records;
  const auto entries = log.Entries();
  for (uint64_t seed : scenario.seeds) {
    const auto it = entries.find(EpisodeId(seed));
    if (it == entries.end()) continue;
    // A line not run again (a stop, max_episodes) that is another scenario's or does not read
    // back is no record of this run: left out, it runs on the next resume.
    if (!RerunReason(it->second, FingerprintJson(identity, seed), false).empty()) continue;
    try {
      records.push_back(EpisodeRecordFromJson(it->second, options.out_dir + " " + it->first));
    } catch (const std::invalid_argument&) {
      continue;
    }
    stats->failed += EpisodeFailed(records.back());
  }
  return records;
}

json CocoGroundTruthJson(const std::vector<EpisodeRecord>& episodes) {
  json images = json::array(), annotations = json::array();
  int64_t next_id = 1;
  for (size_t e = 0; e < episodes.size(); ++e) {
    const EpisodeRecord& r = episodes[e];
    for (const FrameRecord& f : r.frames) {
      const int64_t image_id = ImageId(static_cast<int64_t>(e), f.frame);
      images.push_back({{"id", image_id},
                        {"width", r.image_width},
                        {"height", r.image_height},
                        {"file_name", "episode_" + std::to_string(r.seed) + "/frame_" +
                                          std::to_string(f.frame) + ".png"},
                        {"episode_seed", r.seed},
                        {"time", f.time}});
      for (const GroundTruthBox& g : f.gt) {
        json a = {
            {"id", next_id++},           {"image_id", image_id},   {"category_id", g.category_id},
            {"bbox", Xywh(g.bbox)},      {"area", g.BucketArea()}, {"iscrowd", g.iscrowd ? 1 : 0},
            {"ignore", g.ignore ? 1 : 0}};
        if (g.visible_fraction) a["visible_fraction"] = *g.visible_fraction;
        if (g.distance_m) a["distance_m"] = *g.distance_m;
        annotations.push_back(a);
      }
    }
  }
  return {{"images", images},
          {"annotations", annotations},
          {"categories", json::array({{{"id", 1}, {"name", "fruit"}}})}};
}

json CocoResultsJson(const std::vector<EpisodeRecord>& episodes) {
  json results = json::array();
  for (size_t e = 0; e < episodes.size(); ++e)
    for (const FrameRecord& f : episodes[e].frames)
      for (const Detection& d : f.detections)
        results.push_back({{"image_id", ImageId(static_cast<int64_t>(e), f.frame)},
                           {"category_id", d.category_id},
                           {"bbox", Xywh(d.bbox)},
                           {"score", d.score}});
  return results;
}

std::string AttemptsJsonl(const std::vector<EpisodeRecord>& episodes) {
  std::string out;
  for (const EpisodeRecord& r : episodes)
    for (size_t i = 0; i < r.attempts.size(); ++i) {
      const AttemptSummary& a = r.attempts[i];
      out += json({{"episode_seed", r.seed},
                   {"attempt", i},
                   {"outcome", a.outcome},
                   {"success", a.success},
                   {"picked", a.picked},
                   {"start_time", a.start_time},
                   {"duration", a.duration}})
                 .dump() +
             "\n";
    }
  return out;
}

std::vector<std::string> WriteRunOutputs(const std::string& out_dir,
                                         const ResolvedScenario& scenario,
                                         const std::vector<EpisodeRecord>& episodes) {
  EnsureDirectory(out_dir);
  // Render everything before writing anything.
  nlohmann::json resolved = ResolvedScenarioToJson(scenario);
  const RunIdentity identity = IdentityOf(scenario);
  resolved["identity"] = {
      {"scenario", identity.scenario}, {"detector", identity.detector}, {"build", identity.build}};
  const std::vector<std::pair<std::string, std::string>> files = {
      {"resolved.json", resolved.dump(2) + "\n"},
      {"ground_truth.json", CocoGroundTruthJson(episodes).dump() + "\n"},
      {"detections.json", CocoResultsJson(episodes).dump() + "\n"},
      {"attempts.jsonl", AttemptsJsonl(episodes)},
      {"summary.json", SummaryJson(scenario, episodes).dump(2) + "\n"},
  };
  std::vector<std::string> paths;
  for (const auto& [name, bytes] : files) {
    paths.push_back(SafeJoin(out_dir, name));
    WriteFileAtomic(paths.back(), bytes);
  }
  return paths;
}

}  // namespace ffd::eval
