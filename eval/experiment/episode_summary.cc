#include "eval/experiment/episode_summary.h"

#include <algorithm>
#include <cstdio>

#include "common/quantile.h"
#include "controller/outcome.h"
#include "eval/experiment/scenario.h"
#include "eval/metrics/coco_evaluator.h"
#include "eval/metrics/coco_summary.h"

namespace ffd::eval {
namespace {

using nlohmann::json;

json ApJson(const ApValues& v) {
  return {{"AP", v.ap},     {"AP50", v.ap50}, {"AP75", v.ap75},
          {"AP_S", v.ap_s}, {"AP_M", v.ap_m}, {"AP_L", v.ap_l}};
}

}  // namespace

EvalResult PooledEvaluation(const std::vector<const EpisodeRecord*>& episodes, SizePreset preset,
                            int64_t* frames) {
  EvalParams params;
  params.area_buckets = AreaBuckets(preset);
  Evaluator evaluator(params);
  int64_t pooled = 0;
  for (size_t e = 0; e < episodes.size(); ++e) {
    for (const FrameRecord& f : episodes[e]->frames) {
      const int64_t id = ImageId(static_cast<int64_t>(e), f.frame);
      std::vector<GroundTruthBox> gt = f.gt;
      std::vector<Detection> dt = f.detections;
      for (auto& g : gt) g.image_id = id;
      for (auto& d : dt) d.image_id = id;
      evaluator.AddFrame(id, gt, dt);
      ++pooled;
    }
  }
  if (frames) *frames = pooled;
  return evaluator.Evaluate();
}

ApValues PooledAp(const std::vector<const EpisodeRecord*>& episodes, SizePreset preset) {
  const EvalResult result = PooledEvaluation(episodes, preset);
  ApValues v;
  for (const SummaryLine& line : Summarize(result)) {
    if (line.key == "AP") v.ap = line.value;
    if (line.key == "AP50") v.ap50 = line.value;
    if (line.key == "AP75") v.ap75 = line.value;
    if (line.key == "AP_S") v.ap_s = line.value;
    if (line.key == "AP_M") v.ap_m = line.value;
    if (line.key == "AP_L") v.ap_l = line.value;
  }
  return v;
}

EpisodeAggregate Aggregate(const std::vector<const EpisodeRecord*>& episodes) {
  EpisodeAggregate a;
  for (const auto& s : EpisodeStatuses()) a.statuses[s] = 0;
  for (int o = 0; o < controller::kNumOutcomes; ++o)
    a.outcomes[controller::OutcomeName(static_cast<controller::Outcome>(o))] = 0;
  std::vector<double> latencies, pick_times;
  for (const EpisodeRecord* r : episodes) {
    ++a.episodes;
    ++a.statuses[r->status];
    a.target_fruit += r->target_fruit;
    a.frames += static_cast<int64_t>(r->frames.size());
    a.sim_time += r->sim_time;
    a.skipped_unreachable += r->skipped_unreachable;
    a.skipped_pickable += r->skipped_pickable;
    for (const AttemptSummary& at : r->attempts) {
      ++a.attempts;
      ++a.outcomes[at.outcome];
      a.successes += at.success;
      a.picked += at.picked;
      if (at.success) pick_times.push_back(at.duration);
    }
    latencies.insert(latencies.end(), r->detector_latency_ms.begin(), r->detector_latency_ms.end());
    for (const auto& [stage, seconds] : r->stage_seconds) a.stage_seconds[stage] += seconds;
  }
  // Picks beyond the target (a run that goes on) still count once each, capped for the rate.
  const int64_t picked_capped = std::min(a.picked, a.target_fruit);
  a.success_rate = a.attempts ? static_cast<double>(a.successes) / a.attempts : 0;
  a.picked_rate = a.target_fruit ? static_cast<double>(picked_capped) / a.target_fruit : 0;
  a.success_ci = WilsonInterval(a.successes, a.attempts);
  a.picked_ci = WilsonInterval(picked_capped, a.target_fruit);
  if (const int64_t selected = a.attempts + a.skipped_unreachable; selected > 0) {
    a.skipped_share = static_cast<double>(a.skipped_unreachable) / selected;
    a.skipped_pickable_share = static_cast<double>(a.skipped_pickable) / selected;
  }
  if (!pick_times.empty()) {
    double sum = 0;
    for (double t : pick_times) sum += t;
    a.time_per_pick = sum / pick_times.size();
  }
  if (!latencies.empty()) {
    double sum = 0;
    for (double l : latencies) sum += l;
    a.latency_mean_ms = sum / latencies.size();
    a.latency_median_ms = Quantile(latencies, 0.5);
    a.latency_p95_ms = Quantile(latencies, 0.95);
  }
  double total = 0;
  for (const auto& [stage, seconds] : a.stage_seconds) {
    total += seconds;
    if (seconds > 0) a.real_time_factor[stage] = a.sim_time / seconds;
  }
  if (total > 0) a.real_time_factor["total"] = a.sim_time / total;
  a.ap_paper = PooledAp(episodes, SizePreset::kPaper);
  a.ap_coco = PooledAp(episodes, SizePreset::kCoco);
  return a;
}

EpisodeAggregate Aggregate(const std::vector<EpisodeRecord>& episodes) {
  std::vector<const EpisodeRecord*> ptrs;
  for (const auto& e : episodes) ptrs.push_back(&e);
  return Aggregate(ptrs);
}

json AggregateToJson(const EpisodeAggregate& a) {
  return {
      {"episodes", a.episodes},
      {"statuses", a.statuses},
      {"attempts", a.attempts},
      {"successes", a.successes},
      {"picked", a.picked},
      {"target_fruit", a.target_fruit},
      {"success_rate", {{"value", a.success_rate}, {"ci95", {a.success_ci.lo, a.success_ci.hi}}}},
      {"picked_rate", {{"value", a.picked_rate}, {"ci95", {a.picked_ci.lo, a.picked_ci.hi}}}},
      {"time_per_pick_s", a.time_per_pick},
      {"skipped_unreachable", {{"count", a.skipped_unreachable}, {"share", a.skipped_share}}},
      {"skipped_pickable", {{"count", a.skipped_pickable}, {"share", a.skipped_pickable_share}}},
      {"outcomes", a.outcomes},
      {"ap", {{"paper", ApJson(a.ap_paper)}, {"coco", ApJson(a.ap_coco)}}},
      {"frames", a.frames},
      {"detector_latency_ms",
       {{"mean", a.latency_mean_ms}, {"median", a.latency_median_ms}, {"p95", a.latency_p95_ms}}},
      {"sim_time_s", a.sim_time},
      {"stage_seconds", a.stage_seconds},
      {"real_time_factor", a.real_time_factor},
  };
}

json SummaryJson(const ResolvedScenario& scenario, const std::vector<EpisodeRecord>& episodes) {
  json j = AggregateToJson(Aggregate(episodes));
  j["scenario"] = scenario.name;
  j["source"] = scenario.source;
  j["seeds"] = scenario.seeds;
  j["versions"] = VersionsJson();
  j["notes"] = {
      {"success_rate", "successful attempts / attempts, Wilson 95 % interval"},
      {"picked_rate", "fruit detached / target fruit, Wilson 95 % interval"},
      {"ap", "pooled over every in-loop frame; paper sizes 10^2 / 30^2, coco 32^2 / 96^2"},
      {"real_time_factor", "simulated seconds per wall second of each stage"}};
  return j;
}

std::string FormatSummaryTable(const EpisodeAggregate& a) {
  char buf[256];
  std::string out;
  auto line = [&](const char* fmt, auto... args) {
    std::snprintf(buf, sizeof(buf), fmt, args...);
    out += buf;
  };
  line("episodes       %lld (ok %lld, exception %lld, unstable %lld, nan %lld)\n",
       static_cast<long long>(a.episodes), static_cast<long long>(a.statuses.at("ok")),
       static_cast<long long>(a.statuses.at("exception")),
       static_cast<long long>(a.statuses.at("unstable")),
       static_cast<long long>(a.statuses.at("nan")));
  line("success        %lld / %lld attempts = %.3f  [%.3f, %.3f]\n",
       static_cast<long long>(a.successes), static_cast<long long>(a.attempts), a.success_rate,
       a.success_ci.lo, a.success_ci.hi);
  line("picked         %lld / %lld target fruit = %.3f  [%.3f, %.3f]\n",
       static_cast<long long>(std::min(a.picked, a.target_fruit)),
       static_cast<long long>(a.target_fruit), a.picked_rate, a.picked_ci.lo, a.picked_ci.hi);
  line(
      "unreachable    %lld passed over = %.3f of the fruit selected; %lld at a pickable fruit = "
      "%.3f\n",
      static_cast<long long>(a.skipped_unreachable), a.skipped_share,
      static_cast<long long>(a.skipped_pickable), a.skipped_pickable_share);
  if (a.time_per_pick >= 0) {
    line("time per pick  %.2f s\n", a.time_per_pick);
  } else {
    out += "time per pick  n/a (no successful attempt)\n";
  }
  line("AP (paper)     %.3f   AP_S %.3f   AP50 %.3f   over %lld frames\n", a.ap_paper.ap,
       a.ap_paper.ap_s, a.ap_paper.ap50, static_cast<long long>(a.frames));
  line("AP (coco)      %.3f   AP_S %.3f\n", a.ap_coco.ap, a.ap_coco.ap_s);
  line("detector       %.2f ms mean, %.2f ms p95\n", a.latency_mean_ms, a.latency_p95_ms);
  std::string outcomes;
  for (const auto& [name, n] : a.outcomes)
    if (n > 0) outcomes += " " + name + " " + std::to_string(n);
  line("outcomes      %s\n", outcomes.empty() ? " none" : outcomes.c_str());
  if (a.real_time_factor.count("total"))
    line("real time      x%.3f overall\n", a.real_time_factor.at("total"));
  return out;
}

}  // namespace ffd::eval
