// JSON Lines results, one object per episode with a unique "id", appended and flushed as each
// episode ends, so a killed run resumes without losing or repeating an episode: opening the log
// reads the complete lines already there (a torn last line from a kill is cut off) and Has(id)
// says what to skip. Append is thread-safe.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <mutex>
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
  // Writes one line (`entry` must hold a string "id" not yet in the log) and flushes it.
  void Append(const nlohmann::json& entry);
  // Every entry by id (those read at open and those appended since).
  std::map<std::string, nlohmann::json> Entries() const;

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  mutable std::mutex mutex_;
  std::map<std::string, nlohmann::json> entries_;
};

// Reads the complete lines of JSON Lines files; the first entry of an id wins (a shard run twice),
// later duplicates are counted in *duplicates. Throws std::runtime_error on a malformed complete
// line (path and line number).
std::map<std::string, nlohmann::json> ReadResults(const std::vector<std::string>& paths,
                                                  int64_t* duplicates = nullptr);

}  // namespace ffd::eval
