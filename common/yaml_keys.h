// Duplicate mapping keys, which yaml-cpp accepts silently (a lookup sees only one of them): every
// YAML loader of ours refuses them. Header-only (needs yaml-cpp), for every module.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>

namespace ffd {

// The first key (in document order) that repeats a key of its mapping, anywhere under `node`;
// nullopt when none does. Nesting is bounded by yaml-cpp's parser.
inline std::optional<YAML::Node> FindDuplicateKey(const YAML::Node& node) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second) return kv.first;
      if (auto inner = FindDuplicateKey(kv.second)) return inner;
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node)
      if (auto inner = FindDuplicateKey(item)) return inner;
  }
  return std::nullopt;
}

// "key 'k' given twice (line L)" for the first duplicate key under `node`, else "".
inline std::string DuplicateKeyError(const YAML::Node& node) {
  const std::optional<YAML::Node> key = FindDuplicateKey(node);
  if (!key) return "";
  return "line " + std::to_string(key->Mark().line + 1) + ": key '" + key->Scalar() +
         "' given twice";
}

}  // namespace ffd
