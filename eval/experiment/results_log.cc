#include "eval/experiment/results_log.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "eval/metrics/coco_io.h"

namespace ffd::eval {
namespace {

// Parses the complete lines of `path` into `out` (the last line of an id wins); returns the byte
// length of the complete part.
size_t ReadLines(const std::string& path, std::map<std::string, nlohmann::json>* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  size_t at = 0;
  int64_t line_number = 0;
  while (at < complete) {
    const size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    ++line_number;
    if (line.empty()) continue;
    const nlohmann::json entry = ParseJson(line, path + ":" + std::to_string(line_number));
    if (!entry.is_object() || !entry.contains("id") || !entry["id"].is_string())
      throw std::runtime_error(path + ":" + std::to_string(line_number) +
                               ": a results line needs a string \"id\"");
    const std::string id = entry["id"].get<std::string>();
    (*out)[id] = entry;
  }
  return complete;
}

}  // namespace

ResultsLog::ResultsLog(const std::string& path) : path_(path) {
  // Locked before reading: a second process on the same log would interleave lines.
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path + ": cannot open for appending");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw std::runtime_error(path +
                             ": another ffdtb process is writing it; wait for that one to end or "
                             "use another --out folder");
  }
  const size_t complete = ReadLines(path, &entries_);
  struct stat st = {};
  if (::fstat(fd, &st) == 0 && static_cast<size_t>(st.st_size) > complete &&
      ::ftruncate(fd, static_cast<off_t>(complete)) != 0) {  // drop the torn line of a kill
    ::close(fd);
    throw std::runtime_error(path + ": cannot truncate a torn last line");
  }
  file_ = ::fdopen(fd, "ab");
  if (!file_) {
    ::close(fd);
    throw std::runtime_error(path + ": cannot open for appending");
  }
}

ResultsLog::~ResultsLog() {
  if (file_) std::fclose(file_);
}

bool ResultsLog::Has(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.count(id) > 0;
}

std::optional<nlohmann::json> ResultsLog::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = entries_.find(id);
  if (it == entries_.end()) return std::nullopt;
  return it->second;
}

void ResultsLog::Append(const nlohmann::json& entry) {
  const std::string id = entry.at("id").get<std::string>();
  const std::string line = entry.dump() + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0 ||
      ::fsync(::fileno(file_)) != 0)
    throw std::runtime_error(path_ + ": write failed");
  entries_[id] = entry;
}

std::map<std::string, nlohmann::json> ResultsLog::Entries() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_;
}

std::map<std::string, nlohmann::json> ReadResults(
    const std::vector<std::string>& paths, const std::function<bool(const nlohmann::json&)>& accept,
    ReadResultsStats* stats) {
  ReadResultsStats local;
  if (!stats) stats = &local;
  std::map<std::string, nlohmann::json> out;
  for (const auto& path : paths) {
    std::map<std::string, nlohmann::json> file;
    ReadLines(path, &file);
    for (auto& [id, entry] : file) {
      if (accept && !accept(entry)) {
        ++stats->stale;
      } else if (out.count(id)) {
        ++stats->duplicates;
      } else {
        out[id] = std::move(entry);
      }
    }
  }
  return out;
}

}  // namespace ffd::eval
