#include "controller/outcome.h"

namespace ffd::controller {
namespace {

constexpr const char* kNames[] = {
#define FFD_OUTCOME_NAME(e, name) name,
    FFD_CONTROLLER_OUTCOMES(FFD_OUTCOME_NAME)
#undef FFD_OUTCOME_NAME
};
static_assert(sizeof(kNames) / sizeof(kNames[0]) == kNumOutcomes);

}  // namespace

const char* OutcomeName(Outcome outcome) {
  const int i = static_cast<int>(outcome);
  return i >= 0 && i < kNumOutcomes ? kNames[i] : "unknown";
}

std::optional<Outcome> OutcomeFromName(std::string_view name) {
  for (int i = 0; i < kNumOutcomes; ++i) {
    if (name == kNames[i]) return static_cast<Outcome>(i);
  }
  return std::nullopt;
}

}  // namespace ffd::controller
