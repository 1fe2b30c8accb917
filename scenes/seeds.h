// Seeds: one documented derivation function and the seed ranges reserved for each use, so dataset
// images never come from the scenes the evaluation scenarios are scored on (ARCHITECTURE.md:
// "derived seeds come from one documented function").
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace ffd::scenes {

// DeriveSeed(base, stream, index) = SplitMix64(SplitMix64(base ^ Fnv1a64(stream)) + index).
// `stream` names what the seed is for ("leaves", "fruit", "viewpoint", ...), so adding a consumer
// never shifts the random numbers another one sees; `index` numbers items within a stream.
std::uint64_t DeriveSeed(std::uint64_t base, std::string_view stream, std::uint64_t index = 0);
// One SplitMix64 step (Steele et al. 2014): a bijective 64-bit mixer.
std::uint64_t SplitMix64(std::uint64_t x);
// FNV-1a, 64 bit, of the bytes of `text`.
std::uint64_t Fnv1a64(std::string_view text);

// A half-open range [begin, end) of scene seeds.
struct SeedRange {
  std::uint64_t begin = 0, end = 0;
  std::uint64_t size() const { return end - begin; }
  bool Contains(std::uint64_t seed) const { return seed >= begin && seed < end; }
};

// Scene seeds of evaluation scenarios (eval/ scenario files use these): [0, 1'000'000).
constexpr SeedRange kEvaluationSeeds{0, 1'000'000};
// Dataset scene seeds per split, disjoint from each other and from kEvaluationSeeds.
constexpr SeedRange kTrainSeeds{1'000'000'000, 1'001'000'000};
constexpr SeedRange kValSeeds{2'000'000'000, 2'001'000'000};
constexpr SeedRange kTestSeeds{3'000'000'000, 3'001'000'000};

// "train", "val" or "test" to its range; throws std::invalid_argument listing the splits.
SeedRange DatasetSeeds(const std::string& split);

}  // namespace ffd::scenes
