// The identity of an episode's result: a fingerprint of everything that determines it, so that a
// resumed run, a sweep and the gate reuse a record only when it would come out the same.
//   scenario  digest of the resolved scenario (its fields and the resolved scene spec), without
//             what does not change an episode: name, source path, the seed list, the recording
//             options (video, sample frames) and the detector section (next)
//   detector  digest of the detector's name, score threshold, config (inline text or the file's
//             bytes) and weights file bytes
//   build     the ffdtb version
//   seed      the episode seed
// Digests are FNV-1a 64 (scenes/seeds.h), written "fnv1a64:<16 hex digits>".
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "eval/experiment/scenario.h"

namespace ffd::eval {

struct RunIdentity {
  std::string scenario, detector, build;
};

// The weights file a detector section runs with: `weights`, or the shipped FFD default for ffd.
std::string DetectorWeightsFile(const DetectorSection& detector);
// Digest of a detector section (reads its config and weights files; a missing file digests as
// its path, the episode reports it).
std::string DetectorDigest(const DetectorSection& detector);
// The identity of a scenario's episodes (reads the detector's files once).
RunIdentity IdentityOf(const ResolvedScenario& scenario);

// {"scenario", "detector", "build", "seed"}.
nlohmann::json FingerprintJson(const RunIdentity& identity, uint64_t seed);

// Whether a results line (with "fingerprint" and "tries") stands for the episode `want`
// describes: "" to reuse it, else why it runs again. `threw`: the line's episode threw; such a
// line is retried once ("tries" counts the runs that made it).
std::string RerunReason(const nlohmann::json& line, const nlohmann::json& want, bool threw);
inline constexpr int64_t kMaxTries = 2;  // a throwing episode runs at most twice
inline constexpr const char* kRetryReason = "threw last time: retried once";

// What a resumed run did, for the one line the tools print.
struct ResumeStats {
  int64_t total = 0;                       // episodes (runs) asked for
  int64_t skipped = 0;                     // reused from the results file
  int64_t ran = 0;                         // run now
  int64_t failed = 0;                      // of all asked for: status other than ok after this run
  std::map<std::string, int64_t> reasons;  // why each of `ran` ran: reason -> count
};
// "4 episodes: 1 reused, 3 run now (2 new, 1 the scenario changed)".
std::string DescribeResume(const ResumeStats& stats, const std::string& unit = "episodes");

}  // namespace ffd::eval
