// SPDX-License-Identifier: BSD-3-Clause
// Unit and property tests of the building blocks: rotations, mass matrix, Simpson weights, the
// crossflow integral on a cylinder, tables and schedules.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/dynamics.h"
#include "model/schedule.h"
#include "model/table.h"
#include "test_util.h"

namespace subsim {
namespace {

TEST(Rotation, EulerMatrixIsOrthonormalWithUnitDeterminant) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> a(-3.0, 3.0), th(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    Eigen::Matrix3d R;
    rotation_from_euler(a(rng), th(rng), a(rng), R);
    EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
}

TEST(Rotation, QuaternionAndEulerAgree) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> a(-3.0, 3.0), th(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const double phi = a(rng), theta = th(rng), psi = a(rng);
    Eigen::Matrix3d Re, Rq;
    rotation_from_euler(phi, theta, psi, Re);
    const auto q = quaternion_from_euler(phi, theta, psi);
    rotation_from_quaternion(q[0], q[1], q[2], q[3], Rq);
    EXPECT_LT((Re - Rq).norm(), 1e-12);
    const auto e = euler_from_rotation(Rq);
    EXPECT_NEAR(e[0], phi, 1e-9);
    EXPECT_NEAR(e[1], theta, 1e-9);
    EXPECT_NEAR(e[2], psi, 1e-9);
  }
}

TEST(MassMatrix, InverseTimesAIsIdentity) {
  for (const char* name : {"nps_auv2", "uuv_representative", "remus100", "suboff"}) {
    const Vehicle v = load_vehicle(test::vehicle_path(name));
    Dynamics<double> d(v, v.options, v.dimensional, MotorCommand::Rpm);
    const Eigen::Matrix<double, 6, 6> A = d.mass_matrix();
    const Eigen::Matrix<double, 6, 6> I = A.inverse() * A;
    EXPECT_LT((I - Eigen::Matrix<double, 6, 6>::Identity()).norm(), 1e-10) << name;
  }
}

TEST(Simpson, ExactForQuadraticsOnANonUniformGrid) {
  const std::vector<double> x = {0.0, 0.3, 1.0, 1.2, 2.5, 3.0, 4.1};  // 6 intervals
  const auto w = simpson_weights(x);
  auto f = [](double t) { return 2.0 - 3.0 * t + 0.7 * t * t; };
  double s = 0;
  for (size_t i = 0; i < x.size(); ++i) s += w[i] * f(x[i]);
  const double a = 0, b = 4.1;
  const double exact = 2.0 * (b - a) - 1.5 * (b * b - a * a) + 0.7 / 3.0 * (b * b * b - a * a * a);
  EXPECT_NEAR(s, exact, 1e-12);
}

TEST(Simpson, TrapezoidOnTheOddLastInterval) {
  const std::vector<double> x = {0.0, 1.0, 2.0, 3.0};  // 3 intervals: Simpson + trapezoid
  const auto w = simpson_weights(x);
  double s = 0;
  for (size_t i = 0; i < x.size(); ++i) s += w[i] * x[i];  // linear: exact
  EXPECT_NEAR(s, 4.5, 1e-12);
}

// Spec §4.5: for a cylinder of constant diameter D and C_D, pure heave w gives
// Z = −(ρ/2) C_D D w|w| L (and the pitch moment vanishes about the mid-length).
TEST(Crossflow, CylinderInPureHeave) {
  Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));  // block body 0.53 m over 5.3 m
  Dynamics<double> d(v, v.options, v.dimensional, MotorCommand::Rpm);
  for (double w : {0.3, -1.7}) {
    const auto c = d.crossflow({0.0, 0.0, w, 0.0, 0.0, 0.0});
    const double expect = -0.5 * v.constants.rho * 0.6 * 0.53 * w * std::abs(w) * 5.3;
    EXPECT_NEAR(c[2], expect, 1e-9 * std::abs(expect));
    EXPECT_NEAR(c[4], 0.0, 1e-9 * std::abs(expect));
    EXPECT_EQ(c[1], 0.0);
  }
  // Pure sway: Y = −(ρ/2) C_DY D v|v| L.
  const auto c = d.crossflow({0.0, 0.8, 0.0, 0.0, 0.0, 0.0});
  EXPECT_NEAR(c[1], -0.5 * v.constants.rho * 0.5 * 0.53 * 0.64 * 5.3, 1e-9);
}

// Pure yaw rate: v(x) = x r, so Y ∝ ∫x|x| = 0 and N = −(ρ/2)C_D D r|r| ∫x²|x| dx = −(ρ/2)C_D D r|r| L⁴/32.
TEST(Crossflow, CylinderInPureYawRate) {
  Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));
  // Fine uniform stations so that Simpson integrates x²|x| (not a polynomial at 0) closely.
  v.hull.clear();
  std::vector<double> xs;
  for (int i = 0; i <= 200; ++i) {
    const double x = -2.65 + 5.3 * i / 200.0;
    v.hull.push_back({x, 0.53, 0.53});
    xs.push_back(x);
  }
  v.simpson_weights = simpson_weights(xs);
  Dynamics<double> d(v, v.options, v.dimensional, MotorCommand::Rpm);
  const double r = 0.2;
  const auto c = d.crossflow({0.0, 0.0, 0.0, 0.0, 0.0, r});
  const double expect = -0.5 * v.constants.rho * 0.5 * 0.53 * r * r * std::pow(5.3, 4) / 32.0;
  EXPECT_NEAR(c[5], expect, 1e-6 * std::abs(expect));
  EXPECT_NEAR(c[1], 0.0, 1e-12);
}

TEST(Table, InterpolatesAndClamps) {
  Table1D t({0.0, 1.0, 3.0}, {1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(t(0.5), 2.0);
  EXPECT_DOUBLE_EQ(t(2.0), 2.5);
  EXPECT_DOUBLE_EQ(t(-5.0), 1.0);
  EXPECT_DOUBLE_EQ(t(9.0), 2.0);
  EXPECT_THROW(Table1D({0.0, 0.0}, {1.0, 2.0}), std::invalid_argument);
}

TEST(Schedule, StepsAreRightContinuousAndPiecesHoldAcrossAStep) {
  Schedule s({0.0, 10.0, 10.0, 20.0}, {0.0, 5.0, -5.0, -5.0});
  EXPECT_DOUBLE_EQ(s(5.0), 2.5);
  EXPECT_DOUBLE_EQ(s(10.0), -5.0);  // after the jump
  // A step from 9.9 to 10.0 keeps the left piece at its end (the stage that lands on the jump).
  const int piece = s.piece(9.9);
  EXPECT_DOUBLE_EQ(s.eval(piece, 10.0), 5.0);
  EXPECT_DOUBLE_EQ(s(25.0), -5.0);
  EXPECT_DOUBLE_EQ(s(-1.0), 0.0);
  EXPECT_THROW(Schedule({0.0, 2.0, 1.0}, {0, 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace subsim
