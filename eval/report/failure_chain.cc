#include "eval/report/failure_chain.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/file_io.h"
#include "eval/experiment/results_log.h"
#include "eval/report/html.h"

namespace ffd::eval::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// What the controller made of the boxes delivered during the attempt (frames.jsonl's "boxes",
// logged since issue 17): how often the target's track was fed, its longest gap, and which tests
// refused boxes.
void BoxEvents(const std::vector<json>& frames, double start, double end, int64_t target,
               std::vector<ChainEvent>* events) {
  int64_t delivered = 0, fed = 0, fed_by_bearing = 0, boxes = 0;
  std::map<std::string, int64_t> refused;
  double first_refusal = -1;
  struct Gap {
    int64_t frames = 0;
    double from = 0, to = 0;
  } gap, longest;
  for (const json& f : frames) {
    if (!f.contains("boxes")) continue;
    const double t = f.value("delivered", f.value("time", 0.0));
    if (t < start || t > end) continue;
    ++delivered;
    bool feeds = false, by_bearing = false;
    for (const json& b : f["boxes"]) {
      ++boxes;
      const std::string status = b.value("status", "");
      const bool to_target = target >= 0 && b.value("track", int64_t{-1}) == target;
      if (status == "accepted") {
        feeds = feeds || to_target;
      } else {
        // Refused for its depth, it may still have fed the track as a bearing.
        by_bearing = by_bearing || (to_target && b.value("bearing", false));
        if (first_refusal < 0) first_refusal = t;
        ++refused[status];
      }
    }
    if (feeds || by_bearing) {
      ++fed;
      fed_by_bearing += !feeds;
      gap = Gap{};
    } else {
      if (gap.frames == 0) gap.from = t;
      gap.to = t;
      if (++gap.frames > longest.frames) longest = gap;
    }
  }
  if (delivered == 0) return;
  const auto add = [events](double t, const std::string& text) {
    events->push_back({t, text, ""});
  };
  if (target >= 0) {
    add(start,
        "the target's track #" + std::to_string(target) + " was fed by " + std::to_string(fed) +
            " of " + std::to_string(delivered) + " delivered frames" +
            (fed_by_bearing > 0 ? " (" + std::to_string(fed_by_bearing) + " by a bearing only)"
                                : ""));
    if (longest.frames >= 3)
      add(longest.from, "no box fed the target for " + std::to_string(longest.frames) +
                            " delivered frames in a row (" + Seconds(longest.from) + " to " +
                            Seconds(longest.to) + ")");
  }
  if (!refused.empty()) {
    std::vector<std::pair<std::string, int64_t>> by_count(refused.begin(), refused.end());
    std::stable_sort(by_count.begin(), by_count.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    std::string text = "boxes refused during the attempt:";
    for (const auto& [status, n] : by_count) text += " " + status + " " + std::to_string(n) + ",";
    text.back() = ' ';
    add(first_refusal, text + "(of " + std::to_string(boxes) + " boxes)");
  }
}

}  // namespace

std::vector<json> ReadJsonLines(const std::string& path) {
  std::vector<json> out;
  if (!fs::exists(path)) return out;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    try {
      out.push_back(json::parse(line));
    } catch (const json::exception&) {
    }
  }
  return out;
}

std::vector<ChainEvent> AttemptChain(const EpisodeRecord& r, size_t index, const json& detail,
                                     const std::string& episode_dir_text) {
  const fs::path episode_dir(episode_dir_text);
  const AttemptSummary& a = r.attempts.at(index);
  const double start = a.start_time, end = a.start_time + a.duration;
  std::vector<ChainEvent> events;
  std::string target = "attempt " + std::to_string(index) + " starts";
  int64_t target_track = -1;
  if (detail.is_object()) {
    target_track = detail.value("track_id", int64_t{-1});
    target += ": track #" + std::to_string(target_track);
    if (detail.contains("target")) target += ", target at " + detail["target"].dump() + " m";
    if (detail.contains("fruit")) target += " (nearest fruit " + detail["fruit"].dump() + ")";
  }
  events.push_back({start, target, ""});
  // Phase changes: snapshot names (t0012.34_grasp.png) and frames.jsonl when logged.
  const fs::path snapshots = episode_dir / "snapshots";
  std::error_code error;
  if (fs::is_directory(snapshots, error))
    for (const auto& entry : fs::directory_iterator(snapshots, error)) {
      const std::string name = entry.path().stem().string();
      double t = 0;
      char phase[64] = {0};
      if (std::sscanf(name.c_str(), "t%lf_%63s", &t, phase) == 2 && t >= start - 1e-3 &&
          t <= end + 1e-3)
        events.push_back(
            {t, std::string("mission enters ") + phase,
             (fs::path(episode_dir.filename()) / "snapshots" / entry.path().filename()).string()});
    }
  const std::vector<json> frames = ReadJsonLines((episode_dir / "frames.jsonl").string());
  std::string last_phase;
  for (const json& f : frames) {
    const double t = f.value("time", 0.0);
    const std::string phase = f.value("phase", "");
    if (phase != last_phase && t >= start && t <= end)
      events.push_back({t, "phase " + phase + " (frames.jsonl)", ""});
    last_phase = phase;
  }
  BoxEvents(frames, start, end, target_track, &events);
  // Detection drop-outs in the labelled frames of the attempt.
  int64_t blind = 0, labelled = 0;
  double blind_from = -1, blind_to = -1;
  const FrameRecord* last = nullptr;
  for (const FrameRecord& f : r.frames) {
    if (f.time < start || f.time > end) continue;
    int64_t visible = 0;
    for (const GroundTruthBox& g : f.gt) visible += !g.ignore;
    ++labelled;
    last = &f;
    if (visible > 0 && f.detections.empty()) {
      if (blind_from < 0) blind_from = f.time;
      blind_to = f.time;
      ++blind;
    }
  }
  if (blind > 0)
    events.push_back({blind_from,
                      "detector found no fruit in " + std::to_string(blind) + " of " +
                          std::to_string(labelled) + " labelled frames with fruit in view (" +
                          Seconds(blind_from) + " to " + Seconds(blind_to) + ")",
                      ""});
  if (last) {
    int64_t visible = 0;
    for (const GroundTruthBox& g : last->gt) visible += !g.ignore;
    events.push_back({last->time,
                      "last labelled frame " + std::to_string(last->frame) + ": " +
                          std::to_string(last->detections.size()) + " boxes, " +
                          std::to_string(visible) + " fruit in view",
                      ""});
  }
  std::string verdict = "attempt ends: " + a.outcome;
  if (detail.is_object()) {
    auto yes_no = [&](const char* key) { return detail.value(key, false) ? "yes" : "no"; };
    verdict += std::string(" (stem released ") + yes_no("stem_released");
    // Logs since issue 17 say whether a hold began in the attempt and whether the fruit was
    // brushed off its stem before any hold.
    if (detail.contains("held")) verdict += std::string(", held ") + yes_no("held");
    if (detail.value("knocked_off", false)) verdict += ", knocked off before any hold";
    verdict += std::string(", picked ") + yes_no("picked") + ", in bin " + yes_no("in_bin");
    if (detail.contains("target_error"))
      verdict += ", target error " + Fixed(detail.value("target_error", 0.0)) + " m";
    verdict += ")";
  }
  events.push_back({end, verdict, ""});
  std::stable_sort(events.begin(), events.end(),
                   [](const ChainEvent& l, const ChainEvent& r2) { return l.time < r2.time; });
  return events;
}

std::vector<EpisodeRecord> RunEpisodes(const std::string& dir) {
  const std::string path = (fs::path(dir) / "episodes.jsonl").string();
  if (!fs::exists(path))
    throw std::runtime_error(dir + ": no episodes.jsonl (not the output folder of ffdtb run)");
  std::vector<EpisodeRecord> episodes;
  for (const auto& [id, line] : ReadResults({path}))
    episodes.push_back(EpisodeRecordFromJson(line, path + " " + id));
  std::sort(episodes.begin(), episodes.end(),
            [](const EpisodeRecord& a, const EpisodeRecord& b) { return a.seed < b.seed; });
  return episodes;
}

std::string FailureChainsText(const std::string& dir, std::optional<uint64_t> seed) {
  std::string out;
  int64_t attempts = 0, failed = 0;
  std::map<std::string, int64_t> by_outcome;
  bool seed_found = false;
  for (const EpisodeRecord& r : RunEpisodes(dir)) {
    if (seed && r.seed != *seed) continue;
    seed_found = true;
    const fs::path ep = fs::path(dir) / ("episode_" + std::to_string(r.seed));
    const std::vector<json> details = ReadJsonLines((ep / "attempts.jsonl").string());
    for (size_t i = 0; i < r.attempts.size(); ++i) {
      const AttemptSummary& a = r.attempts[i];
      ++attempts;
      if (a.success) continue;
      ++failed;
      ++by_outcome[a.outcome];
      out += "seed " + std::to_string(r.seed) + ", attempt " + std::to_string(i) + ": " +
             a.outcome + " at " + Seconds(a.start_time + a.duration) + "\n";
      for (const ChainEvent& e :
           AttemptChain(r, i, i < details.size() ? details[i] : json(), ep.string())) {
        char time[32];
        std::snprintf(time, sizeof(time), "%9.2f s  ", e.time);
        out += time + e.text + (e.snapshot.empty() ? "" : " [" + e.snapshot + "]") + "\n";
      }
      out += "\n";
    }
  }
  if (seed && !seed_found)
    throw std::invalid_argument(dir + ": no episode of seed " + std::to_string(*seed));
  out += std::to_string(failed) + " of " + std::to_string(attempts) + " attempts failed";
  std::string outcomes;
  for (const auto& [outcome, n] : by_outcome)
    outcomes += (outcomes.empty() ? "" : ", ") + outcome + " " + std::to_string(n);
  return out + (outcomes.empty() ? "" : ": " + outcomes) + "\n";
}

}  // namespace ffd::eval::report
