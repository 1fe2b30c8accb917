// The chain of events behind a failed grasp attempt, from what a run folder logs (episodes.jsonl,
// each episode's attempts.jsonl, frames.jsonl and snapshots/): the attempt's start and target,
// the mission's phases, what the controller made of the boxes it got (which tests refused them,
// how long no box fed the target's track), the detector's drop-outs on labelled frames, and the
// judge's verdict. `ffdtb why` prints it; the run report's failure gallery shows it.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "eval/experiment/episode_record.h"

namespace ffd::eval::report {

struct ChainEvent {
  double time = 0;       // s, simulated
  std::string text;      // plain text
  std::string snapshot;  // a snapshot of this moment, relative to the run folder; "" if none
};

// What the logs of `episode_dir` (the episode's folder) and its record `r` say about attempt
// `index`, in time order. `detail` is that attempt's attempts.jsonl line (null when not logged).
std::vector<ChainEvent> AttemptChain(const EpisodeRecord& r, size_t index,
                                     const nlohmann::json& detail, const std::string& episode_dir);

// The episodes of a run folder (episodes.jsonl), in seed order; throws std::runtime_error naming
// the file when it is missing or malformed.
std::vector<EpisodeRecord> RunEpisodes(const std::string& dir);

// The complete lines of a JSON Lines log; a torn last line (a killed writer) and a missing file
// give nothing.
std::vector<nlohmann::json> ReadJsonLines(const std::string& path);

// Every failed attempt of the run folder `dir` (of one seed when given), each with its chain of
// events, as text; ends with a count of the failures by outcome.
std::string FailureChainsText(const std::string& dir, std::optional<uint64_t> seed = {});

}  // namespace ffd::eval::report
