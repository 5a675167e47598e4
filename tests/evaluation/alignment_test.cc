#include "evaluation/alignment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "tests/evaluation/straight_line.h"

namespace bridgenav::evaluation {
namespace {

using testing::Displaced;
using testing::StraightLine;

constexpr double kDeg = M_PI / 180.0;

TEST(AlignmentTest, KnownOffsetIsRecoveredInTheReferenceEnu) {
  const Trajectory ref = StraightLine(100);
  const Eigen::Vector3d offset(1.0, -2.0, 0.5);
  const Trajectory sol = Displaced(ref, [&](size_t) { return offset; });
  const StatusOr<Alignment> a = AlignToReference(sol, ref);
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->epochs.size(), 100u);
  EXPECT_EQ(a->thinned, 0);
  EXPECT_EQ(a->outside_reference, 0);
  for (const AlignedEpoch& e : a->epochs) {
    // OffsetLla and EnuDifference are exact inverses through ECEF; their
    // round-off is a few ulps of 6.4e6 m (measured up to 2e-9 m): 1e-8 m.
    EXPECT_NEAR((e.pos_error - offset).norm(), 0.0, 1e-8);
    EXPECT_NEAR(e.vel_error.norm(), 0.0, 1e-12);
    EXPECT_NEAR(e.att_error.norm(), 0.0, 1e-9);
  }
}

TEST(AlignmentTest, LeverArmThatCancelsTheOffsetGivesZeroError) {
  // The reference is the antenna, the solution the IMU, lever arm l in the
  // body frame: the IMU sits at r_ant - C_nb l.
  const Trajectory ref = StraightLine(50);
  const Eigen::Vector3d l_b(0.5, 1.0, 1.5);
  const Eigen::Vector3d l_n = ref[0].state.q_nb.toRotationMatrix() * l_b;
  const Trajectory sol = Displaced(ref, [&](size_t) { return Eigen::Vector3d(-l_n); });
  AlignmentOptions options;
  const StatusOr<Alignment> without = AlignToReference(sol, ref, options);
  ASSERT_TRUE(without.ok()) << without.status().message();
  EXPECT_NEAR(without->epochs[10].pos_error.norm(), l_b.norm(), 1e-6);
  options.lever_arm_b_m = l_b;
  const StatusOr<Alignment> with = AlignToReference(sol, ref, options);
  ASSERT_TRUE(with.ok()) << with.status().message();
  for (const AlignedEpoch& e : with->epochs) {
    // The two offsets are applied in ENU frames ~1.9 m apart (3e-7 rad), so
    // they cancel to ~1.9 m * 3e-7 = 6e-7 m, not to round-off.
    EXPECT_LT(e.pos_error.norm(), 1e-5);
  }
}

TEST(AlignmentTest, HeadingErrorWrapsAcrossNorth) {
  const Trajectory ref = StraightLine(20, 10.0, 359.0 * kDeg);
  Trajectory sol = ref;
  for (TrajectoryPoint& p : sol) p.state.q_nb = AttitudeToQnb(0.0, 0.0, 1.0 * kDeg);
  StatusOr<Alignment> a = AlignToReference(sol, ref);
  ASSERT_TRUE(a.ok()) << a.status().message();
  // 1e-9 rad: quaternion -> Euler round-off is ~1e-15 rad.
  EXPECT_NEAR(a->epochs[5].att_error.z(), 2.0 * kDeg, 1e-9);
  a = AlignToReference(ref, sol);  // 359 against 1 deg: -2 deg
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_NEAR(a->epochs[5].att_error.z(), -2.0 * kDeg, 1e-9);
}

TEST(AlignmentTest, WrapAngleIsHalfOpenAtMinusPi) {
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(1.5 * M_PI), -0.5 * M_PI);
  EXPECT_NEAR(WrapAngle(-358.0 * kDeg), 2.0 * kDeg, 1e-15);  // 2 pi subtracted: round-off
  EXPECT_DOUBLE_EQ(WrapAngle(0.25), 0.25);
}

TEST(AlignmentTest, ThinsA100HzSolutionToTheTenHzGrid) {
  const Trajectory ref = StraightLine(101);          // 10 s at 10 Hz
  const Trajectory sol = StraightLine(1001, 100.0);  // same path at 100 Hz
  const StatusOr<Alignment> a = AlignToReference(sol, ref);
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_EQ(a->epochs.size(), 101u);
  EXPECT_EQ(a->thinned, 900);
  for (size_t k = 0; k < a->epochs.size(); ++k) {
    EXPECT_NEAR(a->epochs[k].t - testing::kT0, 0.1 * static_cast<double>(k), 1e-6);
  }
  AlignmentOptions every;
  every.eval_rate_hz = 0.0;
  const StatusOr<Alignment> all = AlignToReference(sol, ref, every);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->epochs.size(), 1001u);
}

TEST(AlignmentTest, EpochsOutsideTheReferenceAndInItsGapsAreSkippedAndCounted) {
  Trajectory ref = StraightLine(101);
  // Remove 3.0 s < t < 5.0 s: a 2 s gap between the epochs at 3.0 and 5.0.
  ref.erase(ref.begin() + 31, ref.begin() + 50);
  const Trajectory sol = StraightLine(121);  // 2 s beyond the reference end
  const StatusOr<Alignment> a = AlignToReference(sol, ref);
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->outside_reference, 20);
  EXPECT_EQ(a->skipped_reference_gap, 19);  // 3.1 ... 4.9 s
  EXPECT_EQ(a->epochs.size(), 101u - 19u);
  AlignmentOptions lenient;
  lenient.max_reference_gap_s = 2.5;
  const StatusOr<Alignment> b = AlignToReference(sol, ref, lenient);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->skipped_reference_gap, 0);
}

TEST(AlignmentTest, RejectsUnorderedInputAndBadOptions) {
  Trajectory ref = StraightLine(10);
  std::swap(ref[3], ref[4]);
  EXPECT_FALSE(AlignToReference(StraightLine(10), ref).ok());
  AlignmentOptions bad;
  bad.max_reference_gap_s = 0.0;
  EXPECT_FALSE(AlignToReference(StraightLine(10), StraightLine(10), bad).ok());
  EXPECT_FALSE(AlignToReference(StraightLine(10), StraightLine(1)).ok());
}

}  // namespace
}  // namespace bridgenav::evaluation
