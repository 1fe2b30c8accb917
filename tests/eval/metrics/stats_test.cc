#include "eval/metrics/stats.h"

#include <gtest/gtest.h>

namespace ffd::eval {
namespace {

// Reference values computed by hand from the closed forms (exact integer arithmetic in Python).
TEST(StatsTest, WilsonIntervalMatchesKnownValues) {
  Interval ci = WilsonInterval(8, 10);
  EXPECT_NEAR(ci.lo, 0.4901625, 1e-6);
  EXPECT_NEAR(ci.hi, 0.9433178, 1e-6);
  ci = WilsonInterval(0, 10);
  EXPECT_EQ(ci.lo, 0);
  EXPECT_NEAR(ci.hi, 0.2775328, 1e-6);
  ci = WilsonInterval(10, 10);
  EXPECT_NEAR(ci.lo, 0.7224672, 1e-6);
  EXPECT_EQ(ci.hi, 1);
  ci = WilsonInterval(0, 0);
  EXPECT_EQ(ci.lo, 0);
  EXPECT_EQ(ci.hi, 1);
  EXPECT_THROW(WilsonInterval(3, 2), std::invalid_argument);
}

TEST(StatsTest, BinomialCdfMatchesHandComputedValues) {
  EXPECT_NEAR(BinomialCdf(2, 10, 0.5), 56.0 / 1024, 1e-12);  // (1 + 10 + 45) / 2^10
  EXPECT_NEAR(BinomialCdf(0, 3, 0.2), 0.512, 1e-12);
  EXPECT_EQ(BinomialCdf(5, 5, 0.3), 1);
  EXPECT_EQ(BinomialCdf(-1, 5, 0.3), 0);
}

TEST(StatsTest, FisherLowerTailMatchesTheLadyTastingTea) {
  // 1 of 4 against 3 of 4: P(X <= 1) = (1 + 16) / 70.
  EXPECT_NEAR(FisherLowerPValue(1, 4, 3, 4), 17.0 / 70, 1e-12);
  // Equal rates are never significant; more successes even less.
  EXPECT_GT(FisherLowerPValue(10, 20, 10, 20), 0.5);
  EXPECT_EQ(FisherLowerPValue(20, 20, 10, 20), 1.0);
  // 5 of 20 against 15 of 20: sum_{x<=5} C(20,x) C(20,20-x) / C(40,20), summed exactly in Python.
  EXPECT_NEAR(FisherLowerPValue(5, 20, 15, 20), 0.0019237636541887641, 1e-10);
  EXPECT_EQ(FisherLowerPValue(0, 0, 5, 10), 1.0);  // no evidence
}

}  // namespace
}  // namespace ffd::eval
