// Where the repository's assets/ folder is, so tools and tests run from any directory without an
// install step.
#pragma once

#include <string>

namespace ffd {

// assets/ of the source tree this binary was built from (compiled in), or $FFDTB_ASSETS when set.
std::string AssetsDir();
// `path` as given if it exists, else relative to AssetsDir()'s parent (the repository root), else
// `path` unchanged so the loader reports the path the user gave.
std::string ResolveAssetPath(const std::string& path);

}  // namespace ffd
