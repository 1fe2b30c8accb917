#include "eval/experiment/run_identity.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "common/assets.h"
#include "detector/detector_config.h"  // header-only: the inline config rule
#include "scenes/seeds.h"

#ifndef FFDTB_VERSION
#define FFDTB_VERSION "unknown"
#endif

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Digest(const std::string& bytes) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "fnv1a64:%016llx",
                static_cast<unsigned long long>(scenes::Fnv1a64(bytes)));
  return buf;
}

// Digest of a file's bytes, cached by path, size and modification time (weights are large and
// every sweep point names the same file).
std::string FileDigest(const std::string& path) {
  std::error_code error;
  const auto size = fs::file_size(path, error);
  const auto mtime = fs::last_write_time(path, error);
  if (error) return "missing:" + path;
  const std::string key =
      path + "|" + std::to_string(size) + "|" + std::to_string(mtime.time_since_epoch().count());
  static std::mutex mutex;
  static std::map<std::string, std::string> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string digest = in ? Digest(buffer.str()) : "unreadable:" + path;
  std::lock_guard<std::mutex> lock(mutex);
  return cache[key] = digest;
}

}  // namespace

std::string DetectorWeightsFile(const DetectorSection& d) {
  if (d.name == "ffd" && d.weights.empty())
    return ResolveAssetPath("assets/models/ffd_default.safetensors");
  return d.weights;
}

std::string DetectorDigest(const DetectorSection& d) {
  const std::string weights = DetectorWeightsFile(d);
  const json j = {{"name", d.name},
                  {"score_threshold", d.score_threshold},
                  {"config", detector::IsInlineDetectorConfig(d.config) || d.config.empty()
                                 ? d.config
                                 : FileDigest(d.config)},
                  {"weights", weights.empty() ? "" : FileDigest(weights)}};
  return Digest(j.dump());
}

RunIdentity IdentityOf(const ResolvedScenario& scenario) {
  json j = ResolvedScenarioToJson(scenario);
  for (const char* key : {"name", "source", "versions", "episodes", "detector"}) j.erase(key);
  j["scene"].erase("spec");  // a path; the resolved spec is in "resolved"
  j["record"].erase("video");
  j["record"].erase("sample_frames");
  j["record"].erase("diagnostics");
  j["resolved"].erase("seeds");
  j["resolved"].erase("scene_seeds");
  return {Digest(j.dump()), DetectorDigest(scenario.scenario.detector), FFDTB_VERSION};
}

json FingerprintJson(const RunIdentity& identity, uint64_t seed) {
  return {{"scenario", identity.scenario},
          {"detector", identity.detector},
          {"build", identity.build},
          {"seed", seed}};
}

std::string RerunReason(const json& line, const json& want, bool threw) {
  if (!line.contains("fingerprint")) return "no fingerprint (an older run)";
  const json& have = line["fingerprint"];
  if (have.value("seed", json()) != want["seed"]) return "a different seed";
  if (have.value("scenario", "") != want["scenario"]) return "the scenario changed";
  if (have.value("detector", "") != want["detector"])
    return "the detector, its config or weights changed";
  if (have.value("build", "") != want["build"])
    return "another build (" + have.value("build", std::string("?")) + ")";
  if (threw && line.value("tries", int64_t{1}) < kMaxTries) return kRetryReason;
  return "";
}

std::string DescribeResume(const ResumeStats& s, const std::string& unit) {
  std::string out = std::to_string(s.total) + " " + unit + ": " + std::to_string(s.skipped) +
                    " reused, " + std::to_string(s.ran) + " run now";
  std::string why;
  for (const auto& [reason, n] : s.reasons)
    why += (why.empty() ? "" : ", ") + std::to_string(n) + " " + reason;
  if (!why.empty()) out += " (" + why + ")";
  if (s.total > s.skipped + s.ran)
    out += ", " + std::to_string(s.total - s.skipped - s.ran) + " left";
  return out;
}

}  // namespace ffd::eval
