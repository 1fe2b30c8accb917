#include "controller/outcome.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace ffd::controller {
namespace {

TEST(OutcomeTest, EveryOutcomeHasOneUniqueNameThatRoundTrips) {
  EXPECT_EQ(kNumOutcomes, 11);
  std::set<std::string> names;
  for (int i = 0; i < kNumOutcomes; ++i) {
    const Outcome o = static_cast<Outcome>(i);
    const std::string name = OutcomeName(o);
    EXPECT_TRUE(names.insert(name).second) << "duplicate " << name;
    EXPECT_EQ(OutcomeFromName(name), o);
  }
  EXPECT_STREQ(OutcomeName(Outcome::kSuccess), "success");
  EXPECT_STREQ(OutcomeName(Outcome::kStemNotBroken), "stem_not_broken");
  EXPECT_FALSE(OutcomeFromName("teleported").has_value());
}

}  // namespace
}  // namespace ffd::controller
