#include "common/assets.h"

#include <cstdlib>
#include <filesystem>

namespace ffd {

std::string AssetsDir() {
  if (const char* env = std::getenv("FFDTB_ASSETS")) return env;
  return FFDTB_SOURCE_DIR "/assets";
}

std::string ResolveAssetPath(const std::string& path) {
  namespace fs = std::filesystem;
  if (fs::exists(path)) return path;
  const fs::path from_root = fs::path(AssetsDir()).parent_path() / path;
  if (fs::exists(from_root)) return from_root.string();
  return path;
}

}  // namespace ffd
