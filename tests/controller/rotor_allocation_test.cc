#include "controller/rotor_allocation.h"

#include <gtest/gtest.h>

#include <random>

namespace ffd::controller {
namespace {

constexpr double kHoverRotor = 2.308 * 9.81 / 4;  // N per rotor at hover

TEST(RotorAllocationTest, InvertsTheMixerForFeasibleWrenches) {
  const VehicleParams params;
  RotorAllocator allocator(params);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> thrust(0.5, 13.5), offset(-0.03, 0.03);
  for (int trial = 0; trial < 200; ++trial) {
    // The centre of mass moves with the arm: the inverse must hold for any offset.
    allocator.SetCentreOfMass({offset(rng), offset(rng), offset(rng)});
    const RotorThrusts f(thrust(rng), thrust(rng), thrust(rng), thrust(rng));
    const AllocationResult r = allocator.Allocate(allocator.Mix(f));
    EXPECT_EQ(r.status, AllocationStatus::kExact);
    EXPECT_LT((r.thrusts - f).norm(), 1e-9) << "trial " << trial;
  }
}

TEST(RotorAllocationTest, MixerMatchesRotorGeometry) {
  RotorAllocator allocator{VehicleParams{}};
  // Front rotors alone pitch the nose up (negative torque about body y), left rotors roll right.
  const Wrench front = allocator.Mix({1, 1, 0, 0});
  EXPECT_NEAR(front[0], 2, 1e-12);
  EXPECT_LT(front[2], 0);
  const Wrench left = allocator.Mix({1, 0, 1, 0});
  EXPECT_GT(left[1], 0);
  // fl and br spin to give +z reaction torque.
  EXPECT_GT(allocator.Mix({1, 0, 0, 1})[3], 0);
}

TEST(RotorAllocationTest, DropsYawBeforeRollAndPitch) {
  RotorAllocator allocator{VehicleParams{}};
  const Wrench request(4 * kHoverRotor, 0.5, -0.3, 0.5);  // yaw far beyond what fits
  const AllocationResult r = allocator.Allocate(request);
  EXPECT_EQ(r.status, AllocationStatus::kYawReduced);
  EXPECT_NEAR(r.achieved[0], request[0], 1e-9);
  EXPECT_NEAR(r.achieved[1], request[1], 1e-9);
  EXPECT_NEAR(r.achieved[2], request[2], 1e-9);
  EXPECT_GT(r.achieved[3], 0);  // as much yaw as fits, same sign
  EXPECT_LT(r.achieved[3], request[3]);
}

TEST(RotorAllocationTest, ShiftsThrustToKeepRollNearFullThrottle) {
  RotorAllocator allocator{VehicleParams{}};
  const Wrench request(4 * 13.5, 1.0, 0, 0);  // roll needs 1.39 N per rotor either way
  const AllocationResult r = allocator.Allocate(request);
  EXPECT_EQ(r.status, AllocationStatus::kThrustShifted);
  EXPECT_NEAR(r.achieved[1], 1.0, 1e-9);
  EXPECT_LT(r.achieved[0], request[0]);
  EXPECT_LE(r.thrusts.maxCoeff(), 14 + 1e-9);
}

TEST(RotorAllocationTest, SaturatesGracefullyForImpossibleRequests) {
  RotorAllocator allocator{VehicleParams{}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> big(-20, 20);
  for (int trial = 0; trial < 200; ++trial) {
    const Wrench request(std::abs(big(rng)) * 4, big(rng), big(rng), big(rng));
    const AllocationResult r = allocator.Allocate(request);
    EXPECT_GE(r.thrusts.minCoeff(), 0.0);
    EXPECT_LE(r.thrusts.maxCoeff(), 14.0);
    // Roll and pitch keep their direction (scaled together), so the vehicle still turns the way
    // the controller asked.
    const Eigen::Vector2d want = request.segment<2>(1), got = r.achieved.segment<2>(1);
    if (got.norm() > 1e-6) {
      EXPECT_GT(want.normalized().dot(got.normalized()), 1 - 1e-6);
    }
  }
}

}  // namespace
}  // namespace ffd::controller
