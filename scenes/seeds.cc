#include "scenes/seeds.h"

#include <stdexcept>

namespace ffd::scenes {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t Fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t DeriveSeed(std::uint64_t base, std::string_view stream, std::uint64_t index) {
  return SplitMix64(SplitMix64(base ^ Fnv1a64(stream)) + index);
}

SeedRange DatasetSeeds(const std::string& split) {
  if (split == "train") return kTrainSeeds;
  if (split == "val") return kValSeeds;
  if (split == "test") return kTestSeeds;
  throw std::invalid_argument("Unknown dataset split '" + split + "'; valid: test, train, val");
}

}  // namespace ffd::scenes
