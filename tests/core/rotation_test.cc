#include "core/rotation.h"

#include <random>

#include <gtest/gtest.h>

#include "core/conventions.h"
#include "core/units.h"
#include "sim/random.h"
#include "tests/test_util/draw.h"

namespace bridgenav {
namespace {

TEST(RotationTest, SkewIsCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((Skew(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(RotationTest, ExpLogRoundTripIncludingTinyAndNearPi) {
  std::mt19937_64 gen(12345);
  bridgenav::sim::Normal n(0.0, 1.0);
  for (double angle : {0.0, 1e-12, 1e-6, 0.1, 1.0, 3.0, kPi - 1e-9}) {
    for (int i = 0; i < 20; ++i) {
      Eigen::Vector3d axis = bridgenav::testing::Draw3(n, gen);
      axis.normalize();
      const Eigen::Vector3d rv = axis * angle;
      const Eigen::Vector3d back = QuaternionLog(QuaternionExp(rv));
      EXPECT_LT((back - rv).norm(), 1e-9) << "angle " << angle;
      // The exponential equals Eigen's angle-axis rotation.
      const Eigen::Matrix3d R_ref = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      EXPECT_LT((RotationExp(rv) - R_ref).norm(), 1e-14);
    }
  }
}

TEST(RotationTest, AttitudeDefinitionMatchesConventions) {
  // Heading 90 deg (east), level: body forward (y) points east.
  const Eigen::Matrix3d C = AttitudeToCnb(0.0, 0.0, DegToRad(90.0));
  EXPECT_LT((C * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  // Pitch up 10 deg, heading north: forward axis has a positive up component.
  const Eigen::Matrix3d Cp = AttitudeToCnb(0.0, DegToRad(10.0), 0.0);
  EXPECT_NEAR((Cp * Eigen::Vector3d::UnitY()).z(), std::sin(DegToRad(10.0)), 1e-15);
  // Roll right-side-down 5 deg: the right axis (x) has a negative up component.
  const Eigen::Matrix3d Cr = AttitudeToCnb(DegToRad(5.0), 0.0, 0.0);
  EXPECT_NEAR((Cr * Eigen::Vector3d::UnitX()).z(), -std::sin(DegToRad(5.0)), 1e-15);
}

TEST(RotationTest, AttitudeRoundTrip) {
  for (double r : {-1.0, -0.1, 0.0, 0.4}) {
    for (double p : {-1.2, 0.0, 0.3, 1.5}) {
      for (double h : {0.0, 0.5, 3.0, 6.2}) {
        const Eigen::Vector3d att = CnbToAttitude(AttitudeToCnb(r, p, h));
        EXPECT_NEAR(att.x(), r, 1e-12);
        EXPECT_NEAR(att.y(), p, 1e-12);
        EXPECT_NEAR(att.z(), h, 1e-12);
      }
    }
  }
}

TEST(RotationTest, NedFrdAttitudeIsTheSamePhysicalAttitude) {
  // The same roll/pitch/heading numbers in the aerospace NED/FRD convention
  // must give the same physical attitude as in ENU/RFU.
  for (double r : {-0.3, 0.2}) {
    for (double p : {-0.4, 0.1}) {
      for (double h : {0.3, 2.5, 5.0}) {
        const Eigen::Matrix3d C_ned_frd = EulerZyxToDcm(r, p, h);
        const Eigen::Matrix3d C_nb = CnbFromCnedFrd(C_ned_frd);
        EXPECT_LT((C_nb - AttitudeToCnb(r, p, h)).norm(), 1e-14);
        EXPECT_LT((CnedFrdFromCnb(C_nb) - C_ned_frd).norm(), 1e-14);
        const Eigen::Vector3d e = DcmToEulerZyx(C_ned_frd);
        EXPECT_NEAR(e.x(), r, 1e-12);
        EXPECT_NEAR(e.y(), p, 1e-12);
        EXPECT_NEAR(WrapPi(e.z() - h), 0.0, 1e-12);
      }
    }
  }
}

TEST(RotationTest, GrovesEulerToCtmFirstRow) {
  // Groves' Euler_to_CTM first row is [cos(p)cos(y), cos(p)sin(y), -sin(p)].
  const double r = 0.2, p = -0.3, y = 1.1;
  const Eigen::Matrix3d C = GrovesEulerToCtm(r, p, y);
  EXPECT_NEAR(C(0, 0), std::cos(p) * std::cos(y), 1e-15);
  EXPECT_NEAR(C(0, 1), std::cos(p) * std::sin(y), 1e-15);
  EXPECT_NEAR(C(0, 2), -std::sin(p), 1e-15);
}

TEST(RotationTest, WrapPi) {
  EXPECT_NEAR(WrapPi(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapPi(-kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(WrapPi(2 * kPi + 0.1), 0.1, 1e-12);
}

}  // namespace
}  // namespace bridgenav
