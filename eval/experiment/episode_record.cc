#include "eval/experiment/episode_record.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controller/outcome.h"
#include "eval/experiment/scenario.h"

namespace ffd::eval {
namespace {

using nlohmann::json;

json BoxJson(const Box& b) { return json::array({b.x0, b.y0, b.x1, b.y1}); }

Box BoxFrom(const json& j) {
  if (!j.is_array() || j.size() != 4) throw std::invalid_argument("expected [x0, y0, x1, y1]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>(), j[3].get<double>()};
}

}  // namespace

const std::vector<std::string>& EpisodeStatuses() {
  static const std::vector<std::string> kStatuses = {"ok", "exception", "unstable", "nan"};
  return kStatuses;
}

void ValidateEpisodeRecord(const EpisodeRecord& r) {
  const auto& statuses = EpisodeStatuses();
  if (std::find(statuses.begin(), statuses.end(), r.status) == statuses.end())
    throw std::invalid_argument("episode " + std::to_string(r.seed) + ": status '" + r.status +
                                "' is not one of ok, exception, unstable, nan");
  for (size_t i = 0; i < r.attempts.size(); ++i) {
    const AttemptSummary& a = r.attempts[i];
    const std::string where = "episode " + std::to_string(r.seed) + " attempt " + std::to_string(i);
    if (!controller::OutcomeFromName(a.outcome))
      throw std::invalid_argument(where + ": unknown outcome '" + a.outcome + "'");
    if (a.success && !a.picked)
      throw std::invalid_argument(where + ": a success must also be picked");
    if (!(a.duration >= 0) || !(a.start_time >= 0))
      throw std::invalid_argument(where + ": times must be >= 0");
  }
  if (r.skipped_unreachable < 0)
    throw std::invalid_argument("episode " + std::to_string(r.seed) +
                                ": skipped_unreachable must be >= 0");
  if (r.skipped_pickable < 0 || r.skipped_pickable > r.skipped_unreachable)
    throw std::invalid_argument("episode " + std::to_string(r.seed) +
                                ": skipped_pickable must be in [0, skipped_unreachable]");
  if (!(r.sim_time >= 0) || !std::isfinite(r.sim_time))
    throw std::invalid_argument("episode sim_time must be finite and >= 0");
  // JSON has no NaN or infinity (nlohmann writes null, which no resume reads back): a record
  // holding one is refused here, before it is written.
  const auto finite_box = [](const Box& b) {
    return std::isfinite(b.x0) && std::isfinite(b.y0) && std::isfinite(b.x1) && std::isfinite(b.y1);
  };
  for (const FrameRecord& f : r.frames) {
    const std::string where =
        "episode " + std::to_string(r.seed) + " frame " + std::to_string(f.frame);
    if (!std::isfinite(f.time)) throw std::invalid_argument(where + ": time is not finite");
    for (const Detection& d : f.detections)
      if (!std::isfinite(d.score) || !finite_box(d.bbox))
        throw std::invalid_argument(where + ": a detection with a non-finite score or box (score " +
                                    std::to_string(d.score) + ")");
    for (const GroundTruthBox& g : f.gt)
      if (!finite_box(g.bbox))
        throw std::invalid_argument(where + ": a non-finite ground truth box");
  }
  for (double ms : r.detector_latency_ms)
    if (!std::isfinite(ms)) throw std::invalid_argument("a detector latency is not finite");
  for (const auto& [stage, seconds] : r.stage_seconds)
    if (!std::isfinite(seconds))
      throw std::invalid_argument("stage time '" + stage + "' is not finite");
}

EpisodeRecord RunEpisodeSafely(const EpisodeFn& fn, const ResolvedScenario& scenario,
                               uint64_t seed) {
  EpisodeRecord record;
  try {
    record = fn(scenario, seed);
    ValidateEpisodeRecord(record);
  } catch (const std::exception& e) {
    record = EpisodeRecord{};
    record.status = "exception";
    record.message = e.what();
  }
  record.seed = seed;
  record.scene_seed = scenario.SceneSeed(seed);
  if (record.target_fruit == 0) record.target_fruit = scenario.scenario.task.target_fruit;
  return record;
}

json EpisodeRecordToJson(const EpisodeRecord& r) {
  json attempts = json::array();
  for (const auto& a : r.attempts)
    attempts.push_back({{"outcome", a.outcome},
                        {"success", a.success},
                        {"picked", a.picked},
                        {"start_time", a.start_time},
                        {"duration", a.duration}});
  json frames = json::array();
  for (const auto& f : r.frames) {
    json gt = json::array(), dt = json::array();
    for (const auto& g : f.gt) {
      json e = {{"box", BoxJson(g.bbox)}, {"category_id", g.category_id}};
      if (g.area) e["area"] = *g.area;
      if (g.iscrowd) e["iscrowd"] = true;
      if (g.ignore) e["ignore"] = true;
      if (g.visible_fraction) e["visible_fraction"] = *g.visible_fraction;
      if (g.distance_m) e["distance_m"] = *g.distance_m;
      gt.push_back(e);
    }
    for (const auto& d : f.detections)
      dt.push_back({{"box", BoxJson(d.bbox)}, {"category_id", d.category_id}, {"score", d.score}});
    frames.push_back({{"frame", f.frame}, {"time", f.time}, {"gt", gt}, {"dt", dt}});
  }
  return {{"status", r.status},
          {"message", r.message},
          {"seed", r.seed},
          {"scene_seed", r.scene_seed},
          {"target_fruit", r.target_fruit},
          {"sim_time", r.sim_time},
          {"image_width", r.image_width},
          {"image_height", r.image_height},
          {"attempts", attempts},
          {"skipped_unreachable", r.skipped_unreachable},
          {"skipped_pickable", r.skipped_pickable},
          {"frames", frames},
          {"detector_latency_ms", r.detector_latency_ms},
          {"stage_seconds", r.stage_seconds}};
}

EpisodeRecord EpisodeRecordFromJson(const json& j, const std::string& where) {
  try {
    EpisodeRecord r;
    r.status = j.at("status").get<std::string>();
    r.message = j.value("message", "");
    r.seed = j.at("seed").get<uint64_t>();
    r.scene_seed = j.at("scene_seed").get<uint64_t>();
    r.target_fruit = j.at("target_fruit").get<int64_t>();
    r.sim_time = j.at("sim_time").get<double>();
    r.image_width = j.value("image_width", int64_t{0});
    r.image_height = j.value("image_height", int64_t{0});
    for (const auto& a : j.at("attempts"))
      r.attempts.push_back({a.at("outcome").get<std::string>(), a.at("success").get<bool>(),
                            a.at("picked").get<bool>(), a.at("start_time").get<double>(),
                            a.at("duration").get<double>()});
    r.skipped_unreachable = j.value("skipped_unreachable", int64_t{0});  // absent before 2026-12-18
    // Absent before the twelfth session: every track passed over is taken as a pickable fruit.
    r.skipped_pickable = j.value("skipped_pickable", r.skipped_unreachable);
    for (const auto& f : j.at("frames")) {
      FrameRecord frame;
      frame.frame = f.at("frame").get<int64_t>();
      frame.time = f.at("time").get<double>();
      for (const auto& g : f.at("gt")) {
        GroundTruthBox box;
        box.bbox = BoxFrom(g.at("box"));
        box.category_id = g.value("category_id", int64_t{1});
        if (g.contains("area")) box.area = g["area"].get<double>();
        box.iscrowd = g.value("iscrowd", false);
        box.ignore = g.value("ignore", false);
        if (g.contains("visible_fraction"))
          box.visible_fraction = g["visible_fraction"].get<double>();
        if (g.contains("distance_m")) box.distance_m = g["distance_m"].get<double>();
        frame.gt.push_back(box);
      }
      for (const auto& d : f.at("dt")) {
        Detection det;
        det.bbox = BoxFrom(d.at("box"));
        det.category_id = d.value("category_id", int64_t{1});
        det.score = d.at("score").get<double>();
        frame.detections.push_back(det);
      }
      r.frames.push_back(std::move(frame));
    }
    r.detector_latency_ms = j.at("detector_latency_ms").get<std::vector<double>>();
    r.stage_seconds = j.at("stage_seconds").get<std::map<std::string, double>>();
    ValidateEpisodeRecord(r);
    return r;
  } catch (const json::exception& e) {
    throw std::invalid_argument(where + ": malformed episode record: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

}  // namespace ffd::eval
