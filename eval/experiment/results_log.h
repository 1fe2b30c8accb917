// JSON Lines results, one object per episode with an "id", appended, flushed and synced as each
// episode ends, so a killed run resumes without losing or repeating an episode: opening the log
// reads the complete lines already there (a torn last line from a kill is cut off) and Find(id)
// gives what may be reused. An episode run again (its record was stale or it threw) appends a new
// line for its id; the last line of an id wins. Append is thread-safe.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace ffd::eval {

class ResultsLog {
 public:
  // Opens (creating) `path` for appending; throws std::runtime_error naming it.
  explicit ResultsLog(const std::string& path);
  ~ResultsLog();
  ResultsLog(const ResultsLog&) = delete;
  ResultsLog& operator=(const ResultsLog&) = delete;

  bool Has(const std::string& id) const;
  // The entry of `id`, if logged.
  std::optional<nlohmann::json> Find(const std::string& id) const;
  // Writes one line (`entry` must hold a string "id"; it supersedes an earlier entry of that id),
  // flushes and fsyncs it.
  void Append(const nlohmann::json& entry);
  // Every entry by id (those read at open and those appended since).
  std::map<std::string, nlohmann::json> Entries() const;

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  mutable std::mutex mutex_;
  std::map<std::string, nlohmann::json> entries_;
};

struct ReadResultsStats {
  int64_t duplicates = 0;  // accepted entries of an id already read from an earlier file
  int64_t stale = 0;       // entries `accept` refused (an edited sweep's)
};

// Reads the complete lines of JSON Lines files (in each file the last line of an id wins). Entries
// that `accept` (when set) refuses are dropped and counted stale; of the rest, the first file's
// entry of an id wins (a shard run twice) and later ones are counted duplicates. Throws
// std::runtime_error on a malformed complete line (path and line number).
std::map<std::string, nlohmann::json> ReadResults(
    const std::vector<std::string>& paths,
    const std::function<bool(const nlohmann::json&)>& accept = nullptr,
    ReadResultsStats* stats = nullptr);

}  // namespace ffd::eval
