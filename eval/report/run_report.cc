// The report of one `ffdtb run` folder.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "common/file_io.h"
#include "common/machine_info.h"
#include "eval/experiment/episode_summary.h"
#include "eval/experiment/output_paths.h"
#include "eval/metrics/coco_evaluator.h"
#include "eval/metrics/coco_summary.h"
#include "eval/metrics/pr_curves.h"
#include "eval/report/failure_chain.h"
#include "eval/report/html.h"
#include "eval/report/report.h"

extern char** environ;

namespace ffd::eval::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json ReadJson(const fs::path& path) {
  try {
    return json::parse(ReadFile(path.string()));
  } catch (const json::exception& e) {
    throw std::runtime_error(path.string() + ": not JSON: " + e.what());
  }
}

// Runs argv[0] (looked up on PATH) with stdout and stderr discarded; true on exit status 0.
bool RunQuietly(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int error = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return false;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// One frame of `video` at time `t` (s) as JPEG bytes, 640 px wide; "" when ffmpeg cannot.
std::string VideoFrameJpeg(const fs::path& video, double t, const fs::path& scratch) {
  char ss[32];
  std::snprintf(ss, sizeof(ss), "%.3f", std::max(0.0, t));
  const fs::path out = scratch / ("frame_" + std::to_string(::getpid()) + ".jpg");
  const bool ok = RunQuietly({"ffmpeg", "-nostdin", "-y", "-ss", ss, "-i", video.string(),
                              "-frames:v", "1", "-vf", "scale=640:-2", "-q:v", "5", out.string()});
  std::string bytes;
  if (ok && fs::exists(out)) bytes = ReadFile(out.string());
  std::error_code ignored;
  fs::remove(out, ignored);
  return bytes;
}

// The frame's boxes as a small SVG: ground truth magenta, detections green (no picture).
std::string BoxesSvg(const FrameRecord& f, int64_t width, int64_t height) {
  const double scale = 320.0 / static_cast<double>(std::max<int64_t>(1, width));
  const int w = 320, h = static_cast<int>(std::lround(static_cast<double>(height) * scale));
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(w) +
                  "\" height=\"" + std::to_string(h) + "\" style=\"background:#333\">";
  auto rect = [&](const Box& b, const char* colour, int stroke) {
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
                  "stroke=\"%s\" stroke-width=\"%d\"/>",
                  b.x0 * scale, b.y0 * scale, b.Width() * scale, b.Height() * scale, colour,
                  stroke);
    s += buf;
  };
  for (const GroundTruthBox& g : f.gt)
    if (!g.ignore) rect(g.bbox, "#ff40ff", 1);
  for (const Detection& d : f.detections) rect(d.bbox, "#40ff40", 2);
  return s + "</svg>";
}

std::string IdentitySection(const json& resolved, const json& summary,
                            const std::vector<EpisodeRecord>& episodes) {
  Table t;
  t.header = {"what", "value"};
  const json det = resolved.value("detector", json::object());
  const json scene = resolved.value("scene", json::object());
  t.rows.push_back({"scenario", Escape(resolved.value("name", "?")) + " <span class=\"muted\">" +
                                    Escape(resolved.value("source", "")) + "</span>"});
  t.rows.push_back({"scene", Escape(scene.value("type", "")) + " " +
                                 Escape(scene.value("spec", "")) +
                                 (scene.contains("overrides") && !scene["overrides"].empty()
                                      ? " overrides " + Escape(scene["overrides"].dump())
                                      : "")});
  std::string detector = Escape(det.value("name", "?"));
  const std::string weights = det.value("weights", "");
  detector += weights.empty() && det.value("name", "") == "ffd" ? ", shipped weights"
              : weights.empty()                                 ? ""
                                                                : ", weights " + Escape(weights);
  detector += ", score threshold " + Fixed(det.value("score_threshold", 0.0), 2);
  if (!det.value("config", "").empty()) detector += ", config " + Escape(det.value("config", ""));
  t.rows.push_back({"detector", detector});
  // Identity fields a run may record (weights digest, build, machine, fingerprint).
  bool machine = false;
  for (const json* j : {&summary, &resolved})
    for (const char* key : {"identity", "fingerprint", "weights_digest", "build", "machine"})
      if (j->contains(key)) {
        t.rows.push_back({Escape(key), "<code>" + Escape((*j)[key].dump()) + "</code>"});
        machine = machine || std::string(key) == "machine" || std::string(key) == "identity";
      }
  t.rows.push_back(
      {"versions",
       "<code>" + Escape(summary.value("versions", json::object()).dump()) + "</code>"});
  if (!machine)
    t.rows.push_back({"machine", Escape(Describe(CurrentMachine())) +
                                     " <span class=\"muted\">(the machine this report was "
                                     "written on; the run records none)</span>"});
  std::string seeds;
  for (const EpisodeRecord& e : episodes)
    seeds += (seeds.empty() ? "" : ", ") + std::to_string(e.seed);
  t.rows.push_back({"episode seeds", seeds});
  return "<h2>Identity</h2>" + t.Html();
}

std::string SummarySection(const EpisodeAggregate& a) {
  Table t;
  t.header = {"metric", "value", "95 % interval"};
  t.rows.push_back({"episodes", std::to_string(a.episodes), ""});
  std::string statuses;
  for (const auto& [s, n] : a.statuses) statuses += s + " " + std::to_string(n) + "  ";
  t.rows.push_back({"statuses", Escape(statuses), ""});
  t.rows.push_back({"grasp success",
                    std::to_string(a.successes) + " / " + std::to_string(a.attempts) +
                        " attempts = " + Fixed(a.success_rate),
                    "[" + Fixed(a.success_ci.lo) + ", " + Fixed(a.success_ci.hi) + "] Wilson"});
  t.rows.push_back({"picked",
                    std::to_string(std::min(a.picked, a.target_fruit)) + " / " +
                        std::to_string(a.target_fruit) + " target fruit = " + Fixed(a.picked_rate),
                    "[" + Fixed(a.picked_ci.lo) + ", " + Fixed(a.picked_ci.hi) + "] Wilson"});
  t.rows.push_back({"passed over as unreachable",
                    std::to_string(a.skipped_unreachable) + " = " + Fixed(a.skipped_share) +
                        " of the fruit selected",
                    std::to_string(a.skipped_pickable) + " = " + Fixed(a.skipped_pickable_share) +
                        " at a pickable fruit"});
  t.rows.push_back({"time per pick", a.time_per_pick >= 0 ? Seconds(a.time_per_pick) : "n/a", ""});
  t.rows.push_back({"AP (paper sizes)",
                    Fixed(a.ap_paper.ap) + "  AP50 " + Fixed(a.ap_paper.ap50) + "  AP_S " +
                        Fixed(a.ap_paper.ap_s),
                    "over " + std::to_string(a.frames) + " in-loop frames"});
  t.rows.push_back(
      {"AP (COCO sizes)", Fixed(a.ap_coco.ap) + "  AP_S " + Fixed(a.ap_coco.ap_s), ""});
  std::string outcomes;
  for (const auto& [o, n] : a.outcomes)
    if (n > 0) outcomes += o + " " + std::to_string(n) + "  ";
  t.rows.push_back({"outcomes", Escape(outcomes), ""});
  t.rows.push_back(
      {"detector latency",
       Fixed(a.latency_mean_ms, 2) + " ms mean, " + Fixed(a.latency_p95_ms, 2) + " ms p95", ""});
  const auto rtf = a.real_time_factor.find("total");
  t.rows.push_back({"real time", rtf == a.real_time_factor.end() ? "n/a" : "x" + Fixed(rtf->second),
                    "simulated s per wall s"});
  return "<h2>Summary</h2>" + t.Html();
}

std::string Badge(const AttemptSummary& a) {
  return std::string("<span class=\"badge ") + (a.success ? "success" : "fail") + "\">" +
         Escape(a.outcome) + "</span>";
}

std::string EpisodesSection(const std::vector<EpisodeRecord>& episodes, const fs::path& dir) {
  Table t;
  t.header = {"seed", "status", "attempts", "sim time", "sim health", "recordings"};
  for (const EpisodeRecord& r : episodes) {
    const std::string sub = "episode_" + std::to_string(r.seed);
    const fs::path ep = dir / sub;
    std::string attempts;
    for (const AttemptSummary& a : r.attempts) attempts += Badge(a);
    if (attempts.empty()) attempts = "<span class=\"muted\">none</span>";
    std::string health = r.status == "ok" ? "ok" : Escape(r.status + ": " + r.message);
    if (fs::exists(ep / "episode.json")) {
      const json e = ReadJson(ep / "episode.json");
      health += " <span class=\"muted\">end " + Escape(e.value("end", "")) + ", " +
                Escape(e.value("health", json::object()).dump()) + "</span>";
    }
    std::string links;
    std::error_code error;
    if (fs::exists(ep / "episode.mp4"))
      links += "<a href=\"" + Escape(sub) + "/episode.mp4\">video</a> ";
    if (fs::is_directory(ep, error)) {
      std::vector<std::string> files;
      for (const auto& entry : fs::recursive_directory_iterator(ep, error))
        if (entry.path().extension() == ".png")
          files.push_back(fs::relative(entry.path(), dir).string());
      std::sort(files.begin(), files.end());
      for (const std::string& f : files)
        links += "<a href=\"" + Escape(f) + "\">" + Escape(fs::path(f).stem().string()) + "</a> ";
    }
    if (links.empty()) links = "<span class=\"muted\">not recorded</span>";
    t.rows.push_back(
        {std::to_string(r.seed), Escape(r.status), attempts, Seconds(r.sim_time), health, links});
    t.classes.push_back(r.status != "ok" ? "fail" : "");
  }
  return "<h2>Episodes</h2>" + t.Html();
}

std::string FailureGallery(const std::vector<EpisodeRecord>& episodes, const fs::path& dir,
                           const ReportOptions& options) {
  std::string out = "<h2>Failure gallery</h2>";
  int shown = 0, failed = 0;
  for (const EpisodeRecord& r : episodes) {
    const std::string sub = "episode_" + std::to_string(r.seed);
    const fs::path ep = dir / sub;
    const std::vector<json> details = ReadJsonLines((ep / "attempts.jsonl").string());
    for (size_t i = 0; i < r.attempts.size(); ++i) {
      const AttemptSummary& a = r.attempts[i];
      if (a.success) continue;
      ++failed;
      if (shown >= options.max_failures) continue;
      ++shown;
      const double end = a.start_time + a.duration;
      out += "<div class=\"gallery\"><h3>seed " + std::to_string(r.seed) + ", attempt " +
             std::to_string(i) + ": " + Badge(a) + " at " + Seconds(end) + "</h3>";
      out += "<ol class=\"events\">";
      for (const ChainEvent& e :
           AttemptChain(r, i, i < details.size() ? details[i] : json(), ep.string()))
        out +=
            "<li>" + Seconds(e.time) + ": " + Escape(e.text) +
            (e.snapshot.empty() ? "" : " (<a href=\"" + Escape(e.snapshot) + "\">snapshot</a>)") +
            "</li>";
      out += "</ol><div class=\"frames\">";
      const fs::path video = ep / "episode.mp4";
      bool pictures = false;
      if (options.failure_frames && fs::exists(video)) {
        // The composed video frame: chase camera, and the onboard view with the boxes drawn.
        // 3 s and 1.5 s before the end, and the last frame (a video ending with the attempt has
        // no frame at its very end).
        for (double dt : {-3.0, -1.5, -0.1}) {
          const double t = std::max(a.start_time, end + dt);
          const std::string jpeg = VideoFrameJpeg(video, t, dir);
          if (jpeg.empty()) continue;
          pictures = true;
          out += "<figure><img alt=\"seed " + std::to_string(r.seed) + " at " + Seconds(t) +
                 "\" src=\"" + DataUri(jpeg, "image/jpeg") + "\"><figcaption>" + Seconds(t) +
                 ": chase camera | onboard view, detections green, ground truth magenta" +
                 "</figcaption></figure>";
        }
        out += "<figure><video controls preload=\"metadata\" width=\"380\" src=\"" + Escape(sub) +
               "/episode.mp4#t=" + Fixed(a.start_time, 2) + "," + Fixed(end + 0.5, 2) +
               "\"></video><figcaption>the attempt in the episode's video</figcaption></figure>";
      }
      if (!pictures) {
        // No video: the boxes of the last labelled frames of the attempt.
        std::vector<const FrameRecord*> frames;
        for (const FrameRecord& f : r.frames)
          if (f.time >= a.start_time && f.time <= end) frames.push_back(&f);
        const size_t from = frames.size() > 3 ? frames.size() - 3 : 0;
        for (size_t k = from; k < frames.size(); ++k)
          out += "<figure>" + BoxesSvg(*frames[k], r.image_width, r.image_height) +
                 "<figcaption>frame " + std::to_string(frames[k]->frame) + " at " +
                 Seconds(frames[k]->time) + ": " + std::to_string(frames[k]->detections.size()) +
                 " detections (green), ground truth magenta</figcaption></figure>";
        if (frames.empty())
          out +=
              "<p class=\"muted\">no labelled frame in this attempt (record.video: true "
              "keeps the episode's video)</p>";
      }
      out += "</div></div>";
    }
  }
  if (failed == 0) out += "<p>No failed attempt.</p>";
  if (failed > shown)
    out += "<p class=\"muted\">" + std::to_string(failed - shown) +
           " more failed attempts not shown.</p>";
  return out;
}

std::string DetectionSection(const std::vector<EpisodeRecord>& episodes) {
  std::vector<const EpisodeRecord*> pointers;
  for (const EpisodeRecord& e : episodes) pointers.push_back(&e);
  int64_t frames = 0;
  const EvalResult result = PooledEvaluation(pointers, SizePreset::kPaper, &frames);
  std::string out = "<h2>Detection in the loop</h2>";
  if (frames == 0) return out + "<p>No labelled frames (record.ground_truth_every: 0).</p>";
  out += "<p>" + std::to_string(frames) +
         " labelled frames, pooled; paper size ranges; detections after the score threshold "
         "(what the controller got), so curves end at that threshold's recall.</p>";
  const std::vector<PrCurveSet> curves = PrCurves(result);
  out += "<div class=\"plots\">";
  if (!curves.empty()) {
    const PrCurveSet& all = curves.back();
    SvgPlotFrame frame;
    frame.title = "precision-recall, " + all.title;
    frame.x_label = "recall";
    frame.y_label = "precision";
    std::vector<SvgLine> lines;
    for (size_t t = 0; t < all.precision.size(); ++t) {
      const double iou = result.params.iou_thresholds[t];
      if (std::abs(iou - 0.5) > 1e-9 && std::abs(iou - 0.75) > 1e-9 && std::abs(iou - 0.9) > 1e-9)
        continue;
      SvgLine line;
      line.label = "IoU " + Fixed(iou, 2);
      for (size_t k = 0; k < all.precision[t].size(); ++k)
        if (all.precision[t][k] >= 0) {
          line.x.push_back(result.params.recall_thresholds[k]);
          line.y.push_back(all.precision[t][k]);
        }
      if (!line.x.empty()) lines.push_back(line);
    }
    out += SvgPlot(frame, lines);
  }
  for (const auto& [attribute, title, label] :
       {std::tuple{BucketAttribute::kVisibleFraction, "AP by occlusion", "visible fraction"},
        std::tuple{BucketAttribute::kDistance, "AP by distance", "distance (m)"}}) {
    Table t;
    t.header = {Escape(label), "ground truth", "AP", "AP50", "AR"};
    for (const BinScore& b : Breakdown(result, attribute))
      t.rows.push_back(
          {Escape(b.interval), std::to_string(b.num_gt), Fixed(b.ap), Fixed(b.ap50), Fixed(b.ar)});
    out += std::string("<div><h3>") + title + "</h3>" + t.Html() + "</div>";
  }
  return out + "</div>";
}

}  // namespace

std::string RunReportHtml(const std::string& dir_text, const ReportOptions& options) {
  const fs::path dir(dir_text);
  const json resolved = ReadJson(dir / "resolved.json");
  const json summary =
      fs::exists(dir / "summary.json") ? ReadJson(dir / "summary.json") : json::object();
  const std::vector<EpisodeRecord> episodes = RunEpisodes(dir_text);
  const std::string name = resolved.value("name", dir.filename().string());
  std::string body = "<h1>Run: " + Escape(name) + "</h1><p class=\"muted\">" +
                     Escape(fs::absolute(dir).lexically_normal().string()) + "</p>";
  body += SummarySection(Aggregate(episodes));
  body += IdentitySection(resolved, summary, episodes);
  body += EpisodesSection(episodes, dir);
  body += FailureGallery(episodes, dir, options);
  body += DetectionSection(episodes);
  return Page("run " + name, body);
}

}  // namespace ffd::eval::report
