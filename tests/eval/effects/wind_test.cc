#include "eval/effects/wind.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ffd::eval {
namespace {

TEST(WindTest, CalmAirGivesNoForce) {
  WindProcess wind(WindParams{}, 1);
  for (double t : {0.0, 0.3, 10.0}) {
    const auto f = wind.Force(t);
    EXPECT_EQ(f[0], 0);
    EXPECT_EQ(f[1], 0);
    EXPECT_EQ(f[2], 0);
  }
}

TEST(WindTest, SteadyWindIsQuadraticDragAlongItsDirection) {
  WindParams p;
  p.mean_speed = 4;
  p.direction_deg = 90;  // towards +y
  WindProcess wind(p, 1);
  const auto f = wind.Force(2.0);
  EXPECT_NEAR(f[0], 0, 1e-12);
  EXPECT_NEAR(f[1], 0.5 * 1.225 * 0.06 * 16, 1e-12);  // N
}

TEST(WindTest, SameSeedSameForcesWhateverTheQueryPattern) {
  WindParams p;
  p.mean_speed = 2;
  p.turbulence = 1.5;
  p.gust_rate = 0.5;
  WindProcess coarse(p, 9), fine(p, 9), other(p, 10);
  for (int i = 0; i < 2000; ++i) fine.Force(i * 0.001);  // query densely first
  for (double t : {0.0, 0.5, 1.234, 1.9}) {
    const auto a = coarse.Force(t), b = fine.Force(t);
    EXPECT_DOUBLE_EQ(a[0], b[0]);
    EXPECT_DOUBLE_EQ(a[1], b[1]);
  }
  EXPECT_NE(coarse.Force(1.0)[0], other.Force(1.0)[0]);
}

TEST(WindTest, TurbulenceHasTheRequestedSpread) {
  WindParams p;
  p.turbulence = 2.0;
  p.turbulence_time = 0.5;
  WindProcess wind(p, 3);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (double t = 0; t < 2000; t += 0.5) {  // about one sample per correlation time
    const double w = wind.Velocity(t)[0];
    sum += w;
    sum2 += w * w;
    ++n;
  }
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  // 4000 samples correlated at lag 1 by exp(-1): standard error of the std about 0.04 m/s.
  EXPECT_NEAR(mean, 0, 0.2);
  EXPECT_NEAR(stddev, 2.0, 0.15);
}

TEST(WindTest, GustsRiseToTheirPeakSpeed) {
  WindParams p;
  p.gust_rate = 0.2;
  p.gust_speed = 5;
  p.gust_duration = 2;
  WindProcess wind(p, 4);
  double peak = 0;
  for (double t = 0; t < 200; t += 0.01) {
    const auto w = wind.Velocity(t);
    peak = std::max(peak, std::hypot(w[0], w[1]));
  }
  EXPECT_GE(peak, 4.9);  // a lone gust reaches its peak; overlaps may exceed it
}

TEST(WindTest, NegativeTimeIsAnError) {
  WindProcess wind(WindParams{}, 0);
  EXPECT_THROW(wind.Force(-1), std::invalid_argument);
}

}  // namespace
}  // namespace ffd::eval
