// SPDX-License-Identifier: BSD-3-Clause
// Physics against closed forms and invariants (spec §10.6): small-amplitude roll and pitch
// periods at zero speed, the steady roll angle that balances the propeller torque, energy and
// momentum of the torque-free rigid body, NPS AUV II's steady surge speed.
#include <gtest/gtest.h>

#include <cmath>

#include "io/maneuver_io.h"
#include "model/simulator.h"
#include "test_util.h"

namespace subsim {
namespace {

Maneuver at_rest(double duration, double dt, double output_dt) {
  Maneuver m;
  m.name = "test";
  m.duration = duration;
  m.dt = dt;
  m.output_dt = output_dt;
  m.initial.rpm = 0.0;
  return m;
}

// A vehicle with every hydrodynamic term off except the diagonal added masses, the CG at the
// origin and the CB `bg` above it, no propulsor: a pendulum in roll and pitch.
Vehicle pendulum(double bg) {
  Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));
  for (int i = 0; i < term_count(); ++i) {
    const auto& t = term_table()[i];
    const bool diagonal = t.name == "XUDOT" || t.name == "YVDOT" || t.name == "ZWDOT" || t.name == "KPDOT" ||
                          t.name == "MQDOT" || t.name == "NRDOT";
    if (!diagonal) v.prime[i] = 0.0;
  }
  convert_primes(v);
  v.cg = {0, 0, 0};
  v.cb = {0, 0, -bg};
  v.ixy = v.iyz = v.ixz = 0;
  v.propulsion.kind = PropulsionKind::None;
  return v;
}

// Mean period from the first to the last upward zero crossing of column `col`.
double period(const Trajectory<double>& tr, int col) {
  std::vector<double> ups;
  for (size_t i = 1; i < tr.rows.size(); ++i) {
    const double a = tr.rows[i - 1][col], b = tr.rows[i][col];
    if (a < 0 && b >= 0) {
      const double t0 = tr.rows[i - 1][cT], t1 = tr.rows[i][cT];
      ups.push_back(t0 + (t1 - t0) * (-a) / (b - a));
    }
  }
  if (ups.size() < 3) return NAN;
  return (ups.back() - ups.front()) / (ups.size() - 1);
}

TEST(ClosedForm, SmallAmplitudeRollPeriodAtZeroSpeed) {
  const double bg = 0.061;
  const Vehicle v = pendulum(bg);
  Maneuver m = at_rest(60.0, 0.01, 0.01);
  m.initial.phi = 2.0 * kDegToRad;
  const auto tr = simulate(v, m, SimSettings{});
  const double expect = 2.0 * kPi * std::sqrt((v.ixx - v.coefficient("KPDOT")) / (bg * v.weight));  // 7.12 s
  const double measured = period(tr, cPhi);
  EXPECT_NEAR(measured, expect, 1e-3 * expect) << "measured " << measured << " s";
}

TEST(ClosedForm, SmallAmplitudePitchPeriodAtZeroSpeed) {
  const double bg = 0.061;
  const Vehicle v = pendulum(bg);
  Maneuver m = at_rest(150.0, 0.02, 0.02);
  m.initial.theta = 2.0 * kDegToRad;
  const auto tr = simulate(v, m, SimSettings{});
  const double expect = 2.0 * kPi * std::sqrt((v.iyy - v.coefficient("MQDOT")) / (bg * v.weight));  // 24.6 s
  const double measured = period(tr, cTheta);
  EXPECT_NEAR(measured, expect, 1e-3 * expect) << "measured " << measured << " s";
}

TEST(ClosedForm, ListingModeHasTheSameRollPeriod) {
  const double bg = 0.061;
  const Vehicle v = pendulum(bg);
  Maneuver m = at_rest(60.0, 0.01, 0.01);
  m.initial.phi = 2.0 * kDegToRad;
  SimSettings s;
  s.mode = Mode::Listing;
  const auto tr = simulate(v, m, s);
  const double expect = 2.0 * kPi * std::sqrt((v.ixx - v.coefficient("KPDOT")) / (bg * v.weight));
  EXPECT_NEAR(period(tr, cPhi), expect, 1e-3 * expect);
}

// Straight run with the propeller's torque: the steady roll angle balances it,
// prop_torque_sign·Q = (z_G W − z_B B) cos θ sin φ (W = B, spec §2.4, §5.4).
TEST(ClosedForm, SteadyRollBalancesThePropellerTorque) {
  Vehicle v = load_vehicle(test::vehicle_path("uuv_representative"));
  Maneuver m = load_maneuver(test::maneuver_path("zigzag10"), v);
  m.zigzag.reset();
  m.duration = 200.0;
  m.output_dt = 1.0;
  const auto tr = simulate(v, m, SimSettings{});
  const auto& e = tr.rows.back();
  const double phi = e[cPhi] * kDegToRad, theta = e[cTheta] * kDegToRad;
  const double q = v.options.prop_torque_sign * e[cQprop];
  const double bgw = v.cg[2] * v.weight - v.cb[2] * v.buoyancy;
  ASSERT_GT(std::abs(phi), 0.05 * kDegToRad) << "the test needs a visible roll";
  EXPECT_NEAR(std::sin(phi), q / (bgw * std::cos(theta)), 2e-3 * std::abs(std::sin(phi)))
      << "phi = " << e[cPhi] << " deg, Q = " << q;
  EXPECT_LT(std::abs(e[cP]), 1e-4);  // settled
}

TEST(Invariant, TorqueFreeRigidBodyConservesEnergyAndMomentum) {
  Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));
  test::zero_groups(
      v, {Group::AddedMass, Group::Hull, Group::Eta, Group::HighAngle, Group::Race, Group::Vortex, Group::Crossflow});
  v.propulsion.kind = PropulsionKind::None;
  v.cg = {0.1, 0.05, 0.061};  // off the origin, so that every rigid-body term works
  v.cb = v.cg;                // no hydrostatic moment
  v.buoyancy = v.weight;
  v.ixy = 150.0, v.iyz = -90.0, v.ixz = 210.0;
  Maneuver m = at_rest(20.0, 0.01, 0.1);
  auto& s = m.initial;
  s.u = 1.0, s.v = 0.3, s.w = -0.2, s.p = 0.4, s.q = -0.3, s.r = 0.5;
  const Dynamics<double> d(v, v.options, v.dimensional, MotorCommand::Rpm);
  const Eigen::Matrix<double, 6, 6> A = d.mass_matrix();
  ASSERT_LT((A - A.transpose()).norm(), 1e-9);  // rigid body only: symmetric
  const auto tr = simulate(v, m, SimSettings{});
  auto energy = [&](const std::array<double, kColumnCount>& r) {
    Eigen::Matrix<double, 6, 1> nu;
    nu << r[cU], r[cV], r[cW], r[cP] * kDegToRad, r[cQ] * kDegToRad, r[cR] * kDegToRad;
    return 0.5 * nu.dot(A * nu);
  };
  auto momentum = [&](const std::array<double, kColumnCount>& r) {
    Eigen::Matrix3d R;
    rotation_from_euler(r[cPhi] * kDegToRad, r[cTheta] * kDegToRad, r[cPsi] * kDegToRad, R);
    const Eigen::Vector3d vb(r[cU], r[cV], r[cW]);
    const Eigen::Vector3d w(r[cP] * kDegToRad, r[cQ] * kDegToRad, r[cR] * kDegToRad);
    const Eigen::Vector3d rg(v.cg[0], v.cg[1], v.cg[2]);
    return Eigen::Vector3d(R * (v.mass() * (vb + w.cross(rg))));
  };
  const double e0 = energy(tr.rows.front());
  const Eigen::Vector3d p0 = momentum(tr.rows.front());
  double worst_e = 0, worst_p = 0;
  for (const auto& r : tr.rows) {
    worst_e = std::max(worst_e, std::abs(energy(r) - e0) / e0);
    worst_p = std::max(worst_p, (momentum(r) - p0).norm() / p0.norm());
  }
  EXPECT_LT(worst_e, 1e-9);
  EXPECT_LT(worst_p, 1e-9);
  // The quaternion stays unit without renormalisation (RK4 drift only).
  EXPECT_NEAR(tr.rows.back()[cQuatNorm], 1.0, 1e-9);
}

// Healey & Lienard's η-model: X_prop vanishes at η = 1, so the steady surge speed is
// u = 0.012·n (n in rad/s).
TEST(PublishedValue, NpsAuv2SteadySurgeSpeedIs0Point012N) {
  const Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));
  for (double rpm : {600.0, 1000.0, 1500.0}) {
    Maneuver m = at_rest(400.0, 0.05, 1.0);
    m.initial.u = 0.5;
    m.initial.rpm = rpm;
    const auto tr = simulate(v, m, SimSettings{});
    const double n = rpm * 2.0 * kPi / 60.0;
    EXPECT_NEAR(tr.rows.back()[cU], 0.012 * n, 0.005 * 0.012 * n) << rpm << " rpm";
  }
}

// A RIHSIM vehicle at the steady rpm of its self-propulsion table keeps its speed: the table's
// EHP drag equals the open-water thrust at that rpm (both built from one resistance curve).
TEST(Consistency, RihsimSteadyRpmHoldsTheSpeed) {
  const Vehicle v = load_vehicle(test::vehicle_path("uuv_representative"));
  Maneuver m = at_rest(200.0, 0.05, 1.0);
  m.initial.u = 10.0 * v.constants.knot;
  m.initial.rpm.reset();  // steady rpm from the table
  const auto tr = simulate(v, m, SimSettings{});
  EXPECT_NEAR(tr.rows.back()[cU], m.initial.u, 0.01 * m.initial.u);
}

// At every row of the self-propulsion table the simulator's own readings balance: the thrust of
// the open-water table (KTT interpolated in JB) at the table's rpm equals the EHP drag at the
// table's speed, to 1e-6 of the thrust (scripts/make_vehicles.py solves with the same
// interpolation).
TEST(Consistency, SelfPropulsionTableBalancesInTheSimulatorsInterpolation) {
  const Vehicle v = load_vehicle(test::vehicle_path("uuv_representative"));
  Dynamics<double> d(v, v.options, v.dimensional, MotorCommand::Rpm);
  const auto& pr = v.propulsion.rihsim;
  double worst = 0;
  for (size_t i = 1; i < pr.sp_speed_kt.size(); ++i) {
    const double u = pr.sp_speed_kt[i] * v.constants.knot, rpm = pr.sp_rpm[i];
    const auto o = d.propulsion({u, 0, 0, 0, 0, 0}, 0.0, rpm);
    worst = std::max(worst, std::abs(o.fxp) / o.thrust);
  }
  std::printf("self-propulsion rows: worst |thrust - drag| / thrust = %.2e\n", worst);
  EXPECT_LT(worst, 1e-6);
}

}  // namespace
}  // namespace subsim

namespace subsim {
namespace {

// Feldman's command-speed F_xp (spec §5.5, PROPOPT 4), written out here independently.
TEST(CommandSpeed, FxpFollowsFeldmansFormulaInEachEtaBand) {
  const Vehicle v = load_vehicle(test::data_path("command_speed_vehicle.yaml"));
  const auto& p = v.propulsion.rihsim;
  ASSERT_TRUE(p.has_fxp);
  Dynamics<double> d(v, v.options, v.dimensional, MotorCommand::Speed);
  const double u = 2.0;
  for (double uc : {4.0, 2.5, 1.5, 0.5}) {  // η = 2, 1.25, 0.75, 0.25: one per band
    const auto o = d.propulsion({u, 0, 0, 0, 0, 0}, 0.0, uc);
    const double eta = uc / u;
    const int i = eta >= 1.5 ? 0 : eta >= 1.0 ? 1 : eta >= 0.5 ? 2 : 3;
    const double dx = 0.0001 + 0.02 / std::pow(2.0 + std::log10(u), 2);
    const double C = 1.0 + 1.0 * std::sqrt(std::abs(0.04 - 2.0 * dx));
    const double r2 = 0.5 * v.constants.rho * v.length * v.length;
    const double a[4] = {-0.004, -0.003, -0.002, -0.001}, b[4] = {0.001, 0.002, 0.003, 0.004},
                 c[4] = {0.0030, 0.0025, 0.0020, 0.0015};
    const double fxp = r2 * ((a[i] + dx) * u * u + b[i] * C * u * uc + c[i] * C * C * uc * uc);
    EXPECT_NEAR(o.fxp, fxp, 1e-9 * std::abs(fxp)) << "eta = " << eta;
    EXPECT_NEAR(o.eta, eta, 1e-12);
    EXPECT_NEAR(o.eta_factor, eta - 1.0, 1e-12);
  }
}

// The shaft driven by a torque command settles where the propeller absorbs it, in both modes
// (the listing's two-point shaft rule and the consistent mode's integrated rps).
TEST(Shaft, TorqueCommandSettlesAtTheSameRpmInBothModes) {
  const Vehicle v = load_vehicle(test::vehicle_path("uuv_representative"));
  Maneuver m = load_maneuver(test::maneuver_path("zigzag10"), v);
  m.zigzag.reset();
  m.duration = 300;
  m.output_dt = 5;
  // The torque that the table's propeller absorbs at 10 kt and 316.9 rpm, from a steady run.
  SimSettings s;
  Maneuver steady = m;
  steady.duration = 20;
  const double q = simulate(v, steady, s).rows.back()[cQprop];
  m.motor = MotorCommand::Torque;
  m.command = Schedule(q / v.propulsion.rihsim.shaft_efficiency);
  m.initial.rpm = 250.0;  // start the shaft slow
  const auto a = simulate(v, m, s);
  s.mode = Mode::Listing;
  const auto b = simulate(v, m, s);
  EXPECT_NEAR(a.rows.back()[cRpm], 316.878, 0.01 * 316.878);
  EXPECT_NEAR(b.rows.back()[cRpm], a.rows.back()[cRpm], 1e-3 * a.rows.back()[cRpm]);
  EXPECT_NEAR(b.rows.back()[cU], a.rows.back()[cU], 1e-3 * a.rows.back()[cU]);
}

}  // namespace
}  // namespace subsim
