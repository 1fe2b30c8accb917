#include "eval/experiment/results_log.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ffd::eval {
namespace {

// Parses the complete lines of `path` into `out`; returns the byte length of the complete part.
size_t ReadLines(const std::string& path, std::map<std::string, nlohmann::json>* out,
                 int64_t* duplicates) {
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
    nlohmann::json entry;
    try {
      entry = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(line_number) +
                               ": malformed JSON line: " + e.what());
    }
    if (!entry.is_object() || !entry.contains("id") || !entry["id"].is_string())
      throw std::runtime_error(path + ":" + std::to_string(line_number) +
                               ": a results line needs a string \"id\"");
    const std::string id = entry["id"].get<std::string>();
    if (out->count(id)) {
      if (duplicates) ++*duplicates;
      continue;
    }
    (*out)[id] = std::move(entry);
  }
  return complete;
}

}  // namespace

ResultsLog::ResultsLog(const std::string& path) : path_(path) {
  const size_t complete = ReadLines(path, &entries_, nullptr);
  std::error_code error;
  if (std::filesystem::exists(path, error) && std::filesystem::file_size(path, error) > complete)
    std::filesystem::resize_file(path, complete, error);  // drop the torn line of a kill
  if (error)
    throw std::runtime_error(path + ": cannot truncate a torn last line: " + error.message());
  file_ = std::fopen(path.c_str(), "ab");
  if (!file_) throw std::runtime_error(path + ": cannot open for appending");
}

ResultsLog::~ResultsLog() {
  if (file_) std::fclose(file_);
}

bool ResultsLog::Has(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.count(id) > 0;
}

void ResultsLog::Append(const nlohmann::json& entry) {
  const std::string id = entry.at("id").get<std::string>();
  const std::string line = entry.dump() + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (entries_.count(id)) throw std::logic_error(path_ + ": id '" + id + "' is already logged");
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0)
    throw std::runtime_error(path_ + ": write failed");
  entries_[id] = entry;
}

std::map<std::string, nlohmann::json> ResultsLog::Entries() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_;
}

std::map<std::string, nlohmann::json> ReadResults(const std::vector<std::string>& paths,
                                                  int64_t* duplicates) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& path : paths) ReadLines(path, &out, duplicates);
  return out;
}

}  // namespace ffd::eval
