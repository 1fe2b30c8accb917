#include "common/quantile.h"

#include <gtest/gtest.h>

#include "common/check.h"

namespace ffd {
namespace {

// Worked by hand, as numpy.quantile(v, q) (linear interpolation) gives them.
TEST(QuantileTest, InterpolatesBetweenClosestRanks) {
  const std::vector<double> v = {4, 1, 3, 2};  // sorted: 1 2 3 4
  EXPECT_DOUBLE_EQ(Quantile(v, 0), 1);
  EXPECT_DOUBLE_EQ(Quantile(v, 1), 4);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 2.5);  // the mean of the middle two
  EXPECT_DOUBLE_EQ(Quantile(v, 0.9), 3.7);  // position 2.7: 3 + 0.7 * (4 - 3)
  EXPECT_DOUBLE_EQ(Median({5, 1, 3}), 3);
  EXPECT_DOUBLE_EQ(Median({7}), 7);
}

TEST(QuantileDeathTest, NoValuesIsABug) {
  EXPECT_DEATH(Median({}), "invariant broken: !values.empty\\(\\): quantile of no values");
  EXPECT_DEATH(Quantile({1, 2}, 1.5), "outside \\[0, 1\\]");
}

TEST(CheckDeathTest, AbortsWithWhereAndWhat) {
  const int frames = 3;
  EXPECT_DEATH(FFD_CHECK(frames == 4, "frames = " + std::to_string(frames)),
               "quantile_test.cc:[0-9]+: invariant broken: frames == 4: frames = 3");
}

}  // namespace
}  // namespace ffd
