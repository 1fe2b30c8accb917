// How one grasp attempt ended. The list is defined once, here (FFD_CONTROLLER_OUTCOMES); the enum,
// the names and the count are generated from it, and eval/ counts attempts by these names.
#pragma once

#include <optional>
#include <ostream>
#include <string_view>

namespace ffd::controller {

// X(enumerator, name)
#define FFD_CONTROLLER_OUTCOMES(X)                                                            \
  X(kSuccess, "success")               /* fruit carried and released over the bin */          \
  X(kNoDetection, "no_detection")      /* the search ended without a confirmed fruit */       \
  X(kLostTrack, "lost_track")          /* the target went unseen too long on approach */      \
  X(kUnreachable, "unreachable")       /* no collision-free corridor or no IK solution */     \
  X(kMissedGrasp, "missed_grasp")      /* the fingers closed without touching the fruit */    \
  X(kSlipped, "slipped")               /* touch lost while pulling or carrying */             \
  X(kStemNotBroken, "stem_not_broken") /* pull aborted above the force or time limit */       \
  X(kCollision, "collision")           /* an impact felt by the IMU */                        \
  X(kCrash, "crash")                   /* attitude or altitude out of the flyable range */    \
  X(kTimeout, "timeout")               /* the attempt took longer than allowed */             \
  X(kKnockedOff, "knocked_off")        /* the stem broke before the fingers held the fruit */ \
  X(kSimFault, "sim_fault")            /* the simulation faulted while the attempt was open */

enum class Outcome {
#define FFD_OUTCOME_ENUM(e, name) e,
  FFD_CONTROLLER_OUTCOMES(FFD_OUTCOME_ENUM)
#undef FFD_OUTCOME_ENUM
};

inline constexpr int kNumOutcomes = 0
#define FFD_OUTCOME_COUNT(e, name) +1
    FFD_CONTROLLER_OUTCOMES(FFD_OUTCOME_COUNT)
#undef FFD_OUTCOME_COUNT
    ;

// The outcome's snake_case name, as written in results files.
const char* OutcomeName(Outcome outcome);
// The outcome with that name; nullopt for an unknown name.
std::optional<Outcome> OutcomeFromName(std::string_view name);
inline std::ostream& operator<<(std::ostream& os, Outcome o) { return os << OutcomeName(o); }

}  // namespace ffd::controller
