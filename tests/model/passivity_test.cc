// SPDX-License-Identifier: BSD-3-Clause
// Passivity of the consistent mode (docs/model.md, "Passivity"): with the propulsor stopped, the
// controls at zero, the star terms zero and the sail vortex off, the mechanical energy
// E = ½ νᵀ M ν + U never increases along a trajectory, beyond the integrator's error. A property
// test: 200 seeded random initial states per shipped vehicle and model, covering ahead, astern,
// pure sway and heave, high angle and fast roll, each run for 20 s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "datasets/catalog.h"
#include "model/energy.h"
#include "model/simulator.h"
#include "test_util.h"

namespace subsim {
namespace {

// A portable uniform generator (the same numbers on every standard library).
struct Uniform {
  std::uint64_t s;
  double operator()(double lo, double hi) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * static_cast<double>(s >> 11) * 0x1.0p-53;
  }
};

// The passive configuration of a shipped vehicle: stars, vortex and propulsor torque-free.
Vehicle passive(const std::string& name, bool augmented) {
  Vehicle v = load_vehicle(test::vehicle_path(name));
  for (const char* n : {"YSTAR", "ZSTAR", "KSTAR", "MSTAR", "NSTAR"}) v.prime[term_id_or_die(n)] = 0;
  convert_primes(v);
  v.options.vortex_mode = VortexMode::Off;
  if (augmented && !(v.propulsion.kind == PropulsionKind::Rihsim && v.race.present)) {
    v.options.race_model = false;  // the zero-speed crossflow without the race
    v.options.race_set = true;
  }
  return v;
}

// Random initial states of six kinds, speeds scaled by U = 0.4 lengths/s (at least 1 speed unit).
InitialState random_state(Uniform& g, int kind, double U, double L) {
  InitialState s;
  const double rate = U / L;
  s.phi = g(-kPi, kPi), s.theta = g(-1.2, 1.2), s.psi = g(-kPi, kPi);
  s.z = 100.0;
  switch (kind) {
    case 0:  // ahead, small angles
      s.u = g(0.3, 1.5) * U, s.v = g(-0.1, 0.1) * U, s.w = g(-0.1, 0.1) * U;
      s.p = g(-0.5, 0.5) * rate, s.q = g(-0.5, 0.5) * rate, s.r = g(-0.5, 0.5) * rate;
      break;
    case 1:  // astern
      s.u = -g(0.3, 1.5) * U, s.v = g(-0.2, 0.2) * U, s.w = g(-0.2, 0.2) * U;
      s.p = g(-1, 1) * rate, s.q = g(-1, 1) * rate, s.r = g(-1, 1) * rate;
      break;
    case 2:  // pure sway or heave
      (g(0, 1) < 0.5 ? s.v : s.w) = g(-1.5, 1.5) * U;
      break;
    case 3:  // high angle: any direction
      s.u = g(-1, 1) * U, s.v = g(-1, 1) * U, s.w = g(-1, 1) * U;
      s.p = g(-1, 1) * rate, s.q = g(-2, 2) * rate, s.r = g(-2, 2) * rate;
      break;
    case 4:  // fast roll
      s.u = g(-1, 1.5) * U, s.v = g(-0.3, 0.3) * U, s.w = g(-0.3, 0.3) * U;
      s.p = g(-20, 20) * rate;
      break;
    default:  // everything at once
      s.u = g(-1.5, 1.5) * U, s.v = g(-1.5, 1.5) * U, s.w = g(-1.5, 1.5) * U;
      s.p = g(-10, 10) * rate, s.q = g(-3, 3) * rate, s.r = g(-3, 3) * rate;
  }
  s.rpm = 0.0;
  return s;
}

struct Worst {
  double rise = -1e300;  // largest increase of E over any earlier value, / largest kinetic energy
  int state = -1;
};

Worst passivity(const Vehicle& v, ModelKind model, int n_states, std::uint64_t seed) {
  Uniform g{seed};
  const double U = std::max(0.4 * v.length, 1.0), L = v.length;
  const auto M = energy_mass_matrix(v);
  Worst worst;
  for (int k = 0; k < n_states; ++k) {
    Maneuver m;
    m.name = "passivity";
    m.duration = 20.0, m.dt = 0.02, m.output_dt = 0.02;
    m.initial = random_state(g, k % 6, U, L);
    SimSettings s;
    s.model = model;
    s.diagnostics = false;
    Trajectory<double> tr;
    try {
      tr = simulate(v, m, s);
    } catch (const DivergenceError& e) {
      std::printf("  state %d (kind %d) diverged: %s\n", k, k % 6, e.what());
      worst.rise = INFINITY, worst.state = k;
      continue;
    }
    // The scale: the largest kinetic energy along the run (a start from rest at a tilt gains its
    // kinetic energy from the potential).
    double t0 = 0;
    for (const auto& r : tr.rows) {
      Eigen::Matrix<double, 6, 1> n;
      for (int i = 0; i < 6; ++i) n[i] = r[cU + i] * (i < 3 ? 1.0 : kDegToRad);
      t0 = std::max(t0, 0.5 * n.dot(M * n));
    }
    const std::array<double, 3> moment = {v.cb[0] * v.buoyancy, v.cb[1] * v.buoyancy, v.cb[2] * v.buoyancy};
    double lowest = 1e300;
    for (const auto& r : tr.rows) {
      // Output rows hold angles and rates in degrees.
      const std::array<double, 6> nu = {r[cU], r[cV], r[cW], r[cP] * kDegToRad, r[cQ] * kDegToRad, r[cR] * kDegToRad};
      const double e = mechanical_energy(v, nu, r[cZ], r[cPhi] * kDegToRad, r[cTheta] * kDegToRad, v.buoyancy, moment);
      lowest = std::min(lowest, e);
      const double rise = (e - lowest) / t0;
      if (rise > worst.rise) worst.rise = rise, worst.state = k;
    }
  }
  return worst;
}

// Under AddressSanitizer the property runs on 30 states per vehicle and model (five of each
// kind, the same code paths) instead of 200: the full count costs minutes there.
constexpr int kStates = test::kAsan ? 30 : 200;

void expect_passive(double bound, ModelOptions edit(ModelOptions), const char* what) {
  for (const auto& entry : shipped_vehicles()) {
    for (ModelKind model : {ModelKind::Revised, ModelKind::Augmented}) {
      Vehicle v = passive(entry.name, model == ModelKind::Augmented);
      v.options = edit(v.options);
      const Worst w = passivity(v, model, kStates, 20261215);
      std::printf("%-22s %-9s %s: worst rise of E / max kinetic energy = %.3e (state %d)\n", entry.name.c_str(),
                  model == ModelKind::Revised ? "revised" : "augmented", what, w.rise, w.state);
      EXPECT_LT(w.rise, bound) << entry.name;
    }
  }
}

TEST(Passivity, EnergyNeverIncreasesOnEveryShippedVehicle) {
  expect_passive(
      1e-9, [](ModelOptions o) { return o; }, "consistent");
}

// The power limit is a guard for coefficient sets that would deliver power; the shipped sets
// nearly dissipate through their own terms (|u| damping, symmetric added mass, Kirchhoff terms
// unblended, axial drag kept, astern folded to low angle): only NPS AUV II's cross terms make a
// little power in fast roll.
TEST(Passivity, TheShippedSetsNearlyDissipateWithoutThePowerLimit) {
  expect_passive(
      1e-4,
      [](ModelOptions o) {
        o.power_limit = false;
        return o;
      },
      "no power limit");
}

// The test can fail: the unchanged equations (passive: false) make energy on SUBOFF and the
// representative UUV, as docs/model.md reports.
TEST(Passivity, TheUnchangedEquationsMakeEnergy) {
  for (const char* name : {"suboff", "uuv_representative"}) {
    Vehicle v = passive(name, false);
    v.options.passive = false, v.options.passive_set = true;
    const Worst w = passivity(v, ModelKind::Revised, kStates, 20261215);
    std::printf("%-22s revised passive: false: worst rise = %.3e (state %d)\n", name, w.rise, w.state);
    EXPECT_GT(w.rise, 0.1) << name;
  }
}

// An ideal fluid (added mass only, asymmetric as measured, CG at the CB): the consistent mode
// conserves E to the integrator's error at any angle, through the blending's Kirchhoff terms;
// the unchanged equations, with the measured asymmetric A, do not.
TEST(Passivity, AnIdealFluidConservesEnergy) {
  Vehicle v = load_vehicle(test::vehicle_path("uuv_representative"));
  for (int i = 0; i < term_count(); ++i)
    if (term_table()[i].group != Group::AddedMass) v.prime[i] = 0.0;
  v.prime[term_id_or_die("ZQDOT")] = -0.0003, v.prime[term_id_or_die("MWDOT")] = -0.0012;
  convert_primes(v);
  v.hull.clear(), v.simpson_weights.clear();  // no crossflow
  v.cb = v.cg;
  v.buoyancy = v.weight;
  v.propulsion.kind = PropulsionKind::None;
  v.options.race_model = false, v.options.race_set = true;
  v.options.vortex_mode = VortexMode::Off;
  auto drift = [&](bool passive_mode) {
    Vehicle w = v;
    w.options.passive = passive_mode, w.options.passive_set = true;
    Maneuver m;
    m.name = "ideal";
    m.duration = 30.0, m.dt = 0.01, m.output_dt = 0.01;
    m.initial.u = 6.0, m.initial.w = 8.0, m.initial.q = 0.05, m.initial.r = 0.04, m.initial.p = 0.3;
    m.initial.rpm = 0.0;
    SimSettings s;
    s.model = ModelKind::Augmented;
    s.diagnostics = false;
    const auto tr = simulate(w, m, s);
    double lo = 1e300, hi = -1e300, e0 = 0;
    for (const auto& r : tr.rows) {
      const std::array<double, 6> nu = {r[cU], r[cV], r[cW], r[cP] * kDegToRad, r[cQ] * kDegToRad, r[cR] * kDegToRad};
      const double e = mechanical_energy(w, nu, 0.0, r[cPhi] * kDegToRad, r[cTheta] * kDegToRad, w.buoyancy,
                                         {w.cb[0] * w.buoyancy, w.cb[1] * w.buoyancy, w.cb[2] * w.buoyancy});
      if (&r == &tr.rows.front()) e0 = e;
      lo = std::min(lo, e), hi = std::max(hi, e);
    }
    return (hi - lo) / e0;
  };
  const double consistent = drift(true), unchanged = drift(false);
  std::printf(
      "ideal fluid, 30 s at 53 deg angle of attack: (max E - min E)/E0 = %.2e consistent, "
      "%.2e passive: false\n",
      consistent, unchanged);
  EXPECT_LT(consistent, 1e-7);
  EXPECT_GT(unchanged, 1e-3);
}

// A coefficient set that makes power (a positive Y_v: sway feeds itself): the power limit keeps
// the consistent mode passive; without it the energy grows.
TEST(Passivity, ThePowerLimitHoldsForANonPassiveSet) {
  Vehicle v = passive("nps_auv2", false);
  v.prime[term_id_or_die("YVU")] = 0.2;
  convert_primes(v);
  const Worst limited = passivity(v, ModelKind::Revised, 30, 7);
  v.options.power_limit = false;
  const Worst free = passivity(v, ModelKind::Revised, 30, 7);
  std::printf("nps_auv2 with Y'_v = +0.2: worst rise %.3e with the power limit, %.3e without\n", limited.rise,
              free.rise);
  EXPECT_LT(limited.rise, 1e-9);
  EXPECT_GT(free.rise, 1e-2);
}

}  // namespace
}  // namespace subsim
