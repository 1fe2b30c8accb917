#include "eval/runner/episode_log.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "common/file_io.h"
#include "controller/outcome.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

std::ofstream OpenTruncated(const fs::path& path) {
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return out;
}

}  // namespace

nlohmann::json Rounded(double x, double scale) { return std::round(x * scale) / scale; }
nlohmann::json Rounded(const Eigen::Vector3d& p, double scale) {
  return {Rounded(p.x(), scale), Rounded(p.y(), scale), Rounded(p.z(), scale)};
}

nlohmann::json OutcomeCountsToJson(const OutcomeCounts& counts) {
  nlohmann::json j = nlohmann::json::object();  // names sorted, as the map before wrote them
  for (int o = 0; o < controller::kNumOutcomes; ++o) {
    const auto outcome = static_cast<controller::Outcome>(o);
    if (counts[outcome] > 0) j[controller::OutcomeName(outcome)] = counts[outcome];
  }
  return j;
}

nlohmann::json AttemptToJson(const AttemptRecord& a) {
  return {{"index", a.index},
          {"outcome", controller::OutcomeName(a.outcome)},
          {"track_id", a.track_id},
          {"target", Rounded(a.target)},
          {"start_time", Rounded(a.start_time)},
          {"end_time", Rounded(a.end_time)},
          {"fruit", a.fruit},
          {"target_error", Rounded(a.target_error, 1e4)},
          {"fruit_pickable", a.fruit_pickable},
          {"stem_released", a.stem_released},
          {"held", a.held},
          {"knocked_off", a.knocked_off},
          {"picked", a.picked},
          {"in_bin", a.in_bin},
          {"fruit_end", Rounded(a.fruit_end)},
          {"success", a.success}};
}

nlohmann::json EpisodeResultToJson(const EpisodeResult& r, const EpisodeConfig& c) {
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, seconds] : r.stages.Named()) {
    stages[name] = {{"wall_s", Rounded(seconds)},
                    {"real_time_factor", Rounded(r.RealTimeFactor(seconds), 100)}};
  }
  nlohmann::json attempts = nlohmann::json::array();
  for (const AttemptRecord& a : r.attempts) attempts.push_back(AttemptToJson(a));
  nlohmann::json skipped = nlohmann::json::array();
  for (const EpisodeResult::Skipped& k : r.skipped)
    skipped.push_back({{"track_id", k.track_id},
                       {"time", Rounded(k.time)},
                       {"target", Rounded(k.target)},
                       {"fruit", k.fruit},
                       {"fruit_pickable", k.fruit_pickable}});
  return {{"scene", r.scene},
          {"seed", r.seed},
          {"spawn", c.spawn},
          {"detector", r.detector},
          {"detector_uses_ground_truth", r.detector_uses_ground_truth},
          {"targets", c.targets},
          {"time_limit", c.time_limit},
          {"physics_hz", c.physics_hz},
          {"camera_hz", c.camera_hz},
          {"image", {c.width, c.height}},
          {"backend", c.backend},
          {"end", EpisodeEndName(r.end)},
          {"attempts", attempts},
          {"num_attempts", r.attempts.size()},
          {"successes", r.successes},
          {"picked", r.picked},
          {"outcome_counts", OutcomeCountsToJson(r.outcome_counts)},
          {"skipped_unreachable", r.skipped_unreachable},
          {"skipped_pickable", r.skipped_pickable},
          {"skipped", skipped},
          {"retried_outcomes", OutcomeCountsToJson(r.retried_outcomes)},
          {"attachment_violations", r.attachment_violations},
          {"health",
           {{"unstable_steps", r.health.unstable_steps},
            {"bad_state_steps", r.health.bad_state_steps},
            {"contact_overflow", r.health.contact_overflow},
            {"bad_ctrl_steps", r.health.bad_ctrl_steps}}},
          {"sim_time", Rounded(r.sim_time)},
          {"wall_time", Rounded(r.wall_time)},
          {"setup_time", Rounded(r.setup_time)},
          {"real_time_factor", Rounded(r.RealTimeFactor(r.wall_time), 100)},
          {"physics_steps", r.physics_steps},
          {"frames", r.frames},
          {"detector_latency_ms",
           {{"mean", Rounded(r.detector_latency_ms)}, {"max", Rounded(r.detector_latency_max_ms)}}},
          {"detection_delay_ms", Rounded(r.detection_delay_ms)},
          {"odometry_degradation",
           {{"mean", Rounded(r.odometry_degradation_mean, 100)},
            {"max", Rounded(r.odometry_degradation_max, 100)},
            {"frames_degraded", r.odometry_degraded_frames}}},
          {"frames_dropped", r.frames_dropped},
          {"stages", stages}};
}

EpisodeLog::EpisodeLog(const std::string& out_dir, bool log_frames) : out_dir_(out_dir) {
  if (out_dir_.empty()) return;
  fs::create_directories(out_dir_);
  if (log_frames) frames_ = OpenTruncated(fs::path(out_dir_) / "frames.jsonl");
  attempts_ = OpenTruncated(fs::path(out_dir_) / "attempts.jsonl");
}

void EpisodeLog::Frame(int index, double time, double delivered,
                       const std::vector<ffd::Detection>& detections,
                       const scenes::GroundTruth* truth, double latency_ms,
                       const std::string& phase,
                       const std::vector<controller::BoxDiagnostic>* boxes) {
  if (!frames_.is_open()) return;
  nlohmann::json dets = nlohmann::json::array();
  for (const ffd::Detection& d : detections) {
    dets.push_back({Rounded(d.box.x0, 100), Rounded(d.box.y0, 100), Rounded(d.box.x1, 100),
                    Rounded(d.box.y1, 100), Rounded(d.score, 1e4)});
  }
  nlohmann::json line = {
      {"frame", index}, {"time", Rounded(time, 1e4)},        {"delivered", Rounded(delivered, 1e4)},
      {"phase", phase}, {"latency_ms", Rounded(latency_ms)}, {"detections", dets}};
  if (boxes) {
    nlohmann::json b = nlohmann::json::array();
    for (const controller::BoxDiagnostic& d : *boxes) {
      b.push_back({{"status", d.status}, {"track", d.track_id}});
      if (d.bearing) b.back()["bearing"] = true;
      if (d.layered) b.back()["layered"] = true;
    }
    line["boxes"] = b;
  }
  if (truth) {
    nlohmann::json gt = nlohmann::json::array();
    for (const scenes::FruitLabel& l : truth->fruit) {
      if (l.visible_pixels == 0) continue;
      gt.push_back({{"fruit", l.fruit},
                    {"box", {l.box.x0, l.box.y0, l.box.x1, l.box.y1}},
                    {"visible_pixels", l.visible_pixels},
                    {"visible_fraction", Rounded(l.visible_fraction)},
                    {"distance", Rounded(l.distance)},
                    {"on_ground", l.on_ground},
                    {"truncated", l.truncated},
                    {"ignore", l.ignore}});
    }
    line["ground_truth"] = gt;
  }
  frames_ << line.dump() << "\n";
  frames_.flush();
}

void EpisodeLog::Attempt(const AttemptRecord& attempt) {
  if (!attempts_.is_open()) return;
  attempts_ << AttemptToJson(attempt).dump() << "\n";
  attempts_.flush();
}

void EpisodeLog::Summary(const EpisodeResult& result, const EpisodeConfig& config) {
  if (out_dir_.empty()) return;
  WriteFileAtomic((fs::path(out_dir_) / "episode.json").string(),
                  EpisodeResultToJson(result, config).dump(2) + "\n");
}

}  // namespace ffd::eval
