#include "eval/experiment/run_outputs.h"

#include <algorithm>
#include <mutex>

#include "common/file_io.h"
#include "common/parallel_for.h"
#include "eval/experiment/episode_summary.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/results_log.h"
#include "eval/metrics/coco_io.h"

namespace ffd::eval {
namespace {

using nlohmann::json;

std::string EpisodeId(uint64_t seed) { return "s" + std::to_string(seed); }

json Xywh(const Box& b) { return json::array({b.x0, b.y0, b.Width(), b.Height()}); }

}  // namespace

std::vector<EpisodeRecord> RunScenario(const ResolvedScenario& scenario, const EpisodeFn& fn,
                                       const RunOptions& options) {
  EnsureDirectory(options.out_dir);
  ResultsLog log(SafeJoin(options.out_dir, "episodes.jsonl"));
  std::vector<uint64_t> pending;
  for (uint64_t seed : scenario.seeds)
    if (!log.Has(EpisodeId(seed))) pending.push_back(seed);
  if (options.max_episodes >= 0 && static_cast<int64_t>(pending.size()) > options.max_episodes)
    pending.resize(static_cast<size_t>(options.max_episodes));
  const int64_t total = static_cast<int64_t>(scenario.seeds.size());
  int64_t done = total - static_cast<int64_t>(pending.size());
  std::mutex mutex;
  ParallelFor(pending.size(), options.jobs, [&](size_t i) {
    EpisodeRecord record = RunEpisodeSafely(fn, scenario, pending[i]);
    json line = EpisodeRecordToJson(record);
    line["id"] = EpisodeId(pending[i]);
    log.Append(line);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (options.progress) options.progress(done, total);
  });
  std::vector<EpisodeRecord> records;
  const auto entries = log.Entries();
  for (uint64_t seed : scenario.seeds) {
    const auto it = entries.find(EpisodeId(seed));
    if (it != entries.end())
      records.push_back(
          EpisodeRecordFromJson(it->second, options.out_dir + " episode " + it->first));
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
  const std::vector<std::pair<std::string, std::string>> files = {
      {"resolved.json", ResolvedScenarioToJson(scenario).dump(2) + "\n"},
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
