// SPDX-License-Identifier: BSD-3-Clause
// The listing mode: the thesis program as printed (§9.1, §9.2). Euler angles, PROP and CROSFLOW
// once per step with the start-of-step state, the controls held over the step, RK4 as in MOTION,
// the zig-zag tested after each step and not located.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "model/control_channels.h"
#include "model/errors.h"
#include "model/output_rows.h"
#include "model/run_context.h"
#include "model/step_inputs.h"
#include "model/vortex.h"

namespace subsim {
namespace detail {

template <typename T>
class ListingRunner {
 public:
  ListingRunner(const Vehicle& v, const Maneuver& m, const SimSettings& s, const std::vector<T>& coef)
      : c_(v, m, s, coef), ch_(v, m, c_.rpm0, c_.clock.duration(), c_.zz) {
    if (m.autopilot)
      throw InputError({m.file + ": an autopilot runs in the consistent mode only (the listing mode is the "
                                 "thesis program as printed, which has none)"});
  }

  size_t expected_rows() const { return c_.clock.expected_rows(); }
  void run(Trajectory<T>& tr);

 private:
  using Vec12 = std::array<T, 12>;  // E = (u, v, w, p, q, r), P = (x, y, z, φ, θ, ψ)
  static std::array<T, 6> nu_of(const Vec12& st) { return {st[0], st[1], st[2], st[3], st[4], st[5]}; }
  ControlInputs<T> controls(double t) const { return ch_.controls(step_inputs(c_.v, c_.m, t), T(t)); }
  void stage(double t, const Vec12& st, const ControlInputs<T>& c, const BuoyancyState& b, Vec12& ds,
             std::array<T, 6>* rhs_out, const Aero<T>& ae, EffectiveAngles<T>* eff = nullptr) const;
  void record(double t, const Vec12& st, Trajectory<T>& tr);

  RunContext<T> c_;
  ControlChannels<T> ch_;  // none actuated: the tables and the zig-zag
  VortexDelayLine<T> line_;
  bool shaft_ = false, vortex_ = false;
  T rps_{}, rpsdot_old_{}, qprop_old_{};
  PropulsionOut<T> held_prop_;
  Aero<T> held_aero_, prev_aero_;
  VortexOut<T> held_vort_;
};

// One right-hand side of the 12 states, with the step's held propulsion, race and vortex.
template <typename T>
void ListingRunner<T>::stage(double t, const Vec12& st, const ControlInputs<T>& c, const BuoyancyState& b, Vec12& ds,
                             std::array<T, 6>* rhs_out, const Aero<T>& ae, EffectiveAngles<T>* eff) const {
  using std::cos;
  using std::sin;
  using std::tan;
  const auto nu = nu_of(st);
  const T &phi = st[9], &th = st[10];
  if (std::abs(std::cos(value_of(th))) < 1e-6)
    throw DivergenceError(t, "listing mode: pitch reached ±90° at t = " + std::to_string(t) +
                                 " s, where the Euler-angle kinematics are singular; use "
                                 "--mode consistent (quaternions)");
  const std::array<T, 3> gb = {-sin(th), cos(th) * sin(phi), cos(th) * cos(phi)};
  std::array<T, 6> rhs, acc;
  c_.dyn.body_rhs(nu, gb, c, b, held_prop_, ae, rhs, vortex_ ? &held_vort_ : nullptr, eff);
  c_.dyn.accelerations(rhs, acc);
  Eigen::Matrix<T, 3, 3> R;
  rotation_from_euler(st[9], st[10], st[11], R);
  for (int i = 0; i < 6; ++i) ds[i] = acc[i];
  for (int i = 0; i < 3; ++i) ds[6 + i] = R(i, 0) * nu[0] + R(i, 1) * nu[1] + R(i, 2) * nu[2] + c_.m.current[i];
  const T &p = nu[3], &q = nu[4], &r = nu[5];
  const T tt = tan(th), ct = cos(th), sp = sin(phi), cp = cos(phi);
  ds[9] = p + sp * tt * q + cp * tt * r;
  ds[10] = cp * q - sp * r;
  ds[11] = sp / ct * q + cp / ct * r;
  if (rhs_out) *rhs_out = rhs;
}

// A row: the diagnostics of the state with its own propulsion and race (not the held ones).
template <typename T>
void ListingRunner<T>::record(double t, const Vec12& st, Trajectory<T>& tr) {
  const StepInputs in = step_inputs(c_.v, c_.m, t);
  const ControlInputs<T> c = ch_.controls(in, T(t));
  Diagnostics<T> d;
  c_.dyn.diagnostics_common(nu_of(st), d);
  const PropulsionOut<T> pr = c_.dyn.propulsion(nu_of(st), rps_, c.command);
  d.thrust = pr.thrust, d.drag = pr.drag, d.fxp = pr.fxp, d.qprop = pr.qprop;
  d.eta = pr.eta, d.eta_factor = pr.eta_factor, d.rpm = 60.0 * pr.rps;
  const Aero<T> ae = c_.dyn.aero(nu_of(st), pr, true);
  d.cross = ae.cross, d.lofrac = ae.lofrac, d.upfrac = ae.upfrac, d.race = ae.race;
  std::tie(d.gv, d.gh) = c_.dyn.race_indices(nu_of(st), ae.race);
  const PropulsionOut<T> keep = held_prop_;
  held_prop_ = pr;
  Vec12 ds;
  stage(t, st, c, in.buoyancy, ds, &d.rhs, ae, &d.eff);
  held_prop_ = keep;
  d.w_minus_b = c_.v.weight - in.buoyancy.b;
  State<T> x{};
  for (int i = 0; i < 6; ++i) x[i] = st[i];
  push_row(t, {st[6], st[7], st[8]}, {st[9], st[10], st[11]}, x, c, d, T(1.0), tr);
}

template <typename T>
void ListingRunner<T>::run(Trajectory<T>& tr) {
  tr.mode = Mode::Listing;
  const Vehicle& v = c_.v;
  const Maneuver& m = c_.m;
  const auto& s0 = m.initial;
  Vec12 s;
  const double init[12] = {s0.u, s0.v, s0.w, s0.p, s0.q, s0.r, s0.x, s0.y, s0.z, s0.phi, s0.theta, s0.psi};
  for (int i = 0; i < 12; ++i) s[i] = T(init[i]);
  rps_ = T(c_.rpm0 / 60.0), rpsdot_old_ = T(0.0), qprop_old_ = T(0.0);
  shaft_ = v.propulsion.kind == PropulsionKind::Rihsim &&
           (m.motor == MotorCommand::Torque || m.motor == MotorCommand::Power);
  double t = 0.0;
  c_.zz.start_run();
  // PROP initialisation before the first RHS (AMBIG-25): the held values at t = 0.
  qprop_old_ = c_.dyn.propulsion(nu_of(s), rps_, controls(t).command).qprop;
  vortex_ = c_.dyn.vortex_on();
  if (vortex_) line_.init(v.sail, s0.u, c_.clock.dt());
  // PROP and CROSFLOW before the first RHS (AMBIG-25): the race of t = 0 is steady.
  held_prop_ = c_.dyn.propulsion(nu_of(s), rps_, controls(t).command);
  held_aero_ = c_.dyn.aero(nu_of(s), held_prop_);
  record(t, s, tr);
  const double none = std::numeric_limits<double>::infinity();  // no actuator, no autopilot
  while (c_.clock.before_end(t)) {
    const double t1 = c_.clock.next_stop(t, none);
    const double h = t1 - t;
    const StepInputs in = step_inputs(v, m, t);
    const ControlInputs<T> c = ch_.controls(in, T(t));  // held over the step (AMBIG-42)
    // Once per step, with the start-of-step state (§9.2): PROP (shaft by the two-point rule
    // with the previous step's torque), CROSFLOW.
    if (shaft_) {
      const auto& pr = v.propulsion.rihsim;
      const T rpsdot =
          (pr.shaft_efficiency * c_.dyn.motor_torque(c.command, rps_) - qprop_old_) / (2.0 * kPi * pr.shaft_inertia);
      rps_ = rps_ + (rpsdot + rpsdot_old_) * (0.5 * h);
      rpsdot_old_ = rpsdot;
    }
    held_prop_ = c_.dyn.propulsion(nu_of(s), rps_, c.command);
    if (!shaft_) rps_ = held_prop_.rps;
    qprop_old_ = held_prop_.qprop;
    prev_aero_ = held_aero_;
    held_aero_ = c_.dyn.aero(nu_of(s), held_prop_);
    // Stage 1 sees the previous step's race (the listing's ordering, AMBIG-53).
    Aero<T> stage1 = held_aero_;
    if (c_.opt.listing_stage1_lag) stage1.race = prev_aero_.race;
    if (vortex_)
      held_vort_ = line_.step(nu_of(s), c_.opt.vortex_mode, c_.dyn.beta_abs(nu_of(s)), c_.opt.vortex_listing_quirks);
    // RK4 as in MOTION.
    Vec12 k1, k2, k3, k4, y;
    stage(t, s, c, in.buoyancy, k1, nullptr, stage1);
    for (int i = 0; i < 12; ++i) y[i] = s[i] + (0.5 * h) * k1[i];
    stage(t, y, c, in.buoyancy, k2, nullptr, held_aero_);
    for (int i = 0; i < 12; ++i) y[i] = s[i] + (0.5 * h) * k2[i];
    stage(t, y, c, in.buoyancy, k3, nullptr, held_aero_);
    for (int i = 0; i < 12; ++i) y[i] = s[i] + h * k3[i];
    stage(t, y, c, in.buoyancy, k4, nullptr, held_aero_);
    for (int i = 0; i < 12; ++i) s[i] = s[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    t = t1;
    std::array<double, 12> sv;
    for (int i = 0; i < 12; ++i) sv[i] = value_of(s[i]);
    c_.guard.check(t, sv);
    // Zig-zag logic after the step (§9.4), unlocated as in the listing.
    if (c_.zz.on() && c_.zz.active() && c_.zz.g(sv[c_.zz.vertical() ? 10 : 11]) >= 0.0) {
      c_.zz.flip();
      tr.event_times.push_back(t);
    }
    c_.zz.activate_after(t);
    if (c_.clock.is_output_time(t)) record(t, s, tr);
  }
}

}  // namespace detail
}  // namespace subsim
