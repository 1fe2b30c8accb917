#include "eval/experiment/output_paths.h"

#include <filesystem>
#include <stdexcept>

namespace ffd::eval {

namespace fs = std::filesystem;

std::string SanitizeName(const std::string& name) {
  std::string out;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    out += ok ? c : '_';
  }
  const size_t first = out.find_first_not_of('.');
  out = first == std::string::npos ? "" : out.substr(first);
  if (out.size() > 100) out.resize(100);
  return out.empty() ? "unnamed" : out;
}

std::string SafeJoin(const std::string& dir, const std::string& name) {
  const fs::path base = fs::path(dir).lexically_normal();
  const fs::path joined = (base / SanitizeName(name)).lexically_normal();
  const fs::path rel = joined.lexically_relative(base);
  if (rel.empty() || *rel.begin() == "..")
    throw std::runtime_error("output name '" + name + "' would leave the folder " + dir);
  return joined.string();
}

void EnsureDirectory(const std::string& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::runtime_error(dir + ": cannot create directory: " + error.message());
}

}  // namespace ffd::eval
