// SPDX-License-Identifier: BSD-3-Clause
// Template definitions of Dynamics<T>; included by dynamics.h. Dynamics<double> is
// instantiated once in dynamics.cc.
//
// The constructor builds the force parts (listed in model/dynamics.h); body_rhs() sums them in
// their fixed order, and derivative() solves A ν̇ = RHS and adds the kinematics.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <tuple>

#include "model/blending.h"
#include "model/race_eom.h"

namespace subsim {

template <typename T>
Dynamics<T>::Dynamics(const Vehicle& v, const ModelOptions& opt, std::vector<T> coef, MotorCommand motor)
    : veh_(&v), opt_(opt), coef_(std::move(coef)), motor_(motor) {
  if (static_cast<int>(coef_.size()) != term_count())
    throw std::logic_error("Dynamics: coefficient vector has the wrong size");
  prop_ = PropulsionForces(v, opt_, motor_);
  body_ = RigidBody<T>(v, opt_, coef_);
  statics_ = Hydrostatics(v);
  poly_ = PolynomialTerms<T>(v, opt_, coef_);
  race_ = RaceEom(v, opt_, poly_.values(), motor_);
  ki_id_ = term_id_or_die("KI");
  vortex_on_ = opt_.vortex_mode != VortexMode::Off && v.sail.present;
  crossflow_ = Crossflow(v);
}

template <typename T>
void Dynamics<T>::body_rhs(const std::array<T, 6>& nu, const std::array<T, 3>& gb, const ControlInputs<T>& c,
                           const BuoyancyState& b, const PropulsionOut<T>& prop, const Aero<T>& aero,
                           std::array<T, 6>& rhs, const VortexOut<T>* vort, EffectiveAngles<T>* eff_out) const {
  const Products<T> P(nu);
  body_.forces(P, rhs);
  statics_.forces(gb, b, rhs);
  rhs[0] += prop.fxp;
  rhs[3] += opt_.prop_torque_sign * prop.qprop;  // AMBIG-29
  // The hydrodynamic forces: fd the hull's own (crossflow, polynomial, race at zero deflection),
  // fc the control and star terms (the passive mode keeps them apart; otherwise fc stays 0).
  std::array<T, 6> fd = aero.cross, fc;
  for (auto& x : fc) x = T(0.0);
  poly_.forces(nu, P, c, coef_, prop.eta_factor, aero.lofrac, aero.upfrac, body_, fd, fc);
  if (aero.has_race && (opt_.race_model || eff_out)) {
    if (opt_.passive && opt_.race_model) {  // the fins' response to the flow alone is the hull's
      std::array<T, 6> r0;
      for (auto& x : r0) x = T(0.0);
      race_forces(nu, c, aero.race, fc, eff_out, &r0);
      for (int i = 0; i < 6; ++i) fd[i] += r0[i], fc[i] -= r0[i];
    } else {
      race_forces(nu, c, aero.race, opt_.passive ? fc : fd, eff_out);
    }
  }
  if (opt_.passive && opt_.power_limit) limit_power(nu, fd, c.power_branch, c.hull_power);
  for (int i = 0; i < 6; ++i) rhs[i] += fd[i] + fc[i];
  if (vort) {  // VORT in BRHS, K_i (u) v_FW(t − τ_T) in DRHS4 (AMBIG-27)
    for (int i = 0; i < 6; ++i) rhs[i] += vort->force[i];
    rhs[3] += coef_[ki_id_] * (opt_.ki_times_u ? T(nu[0] * vort->vattail) : vort->vattail);
  }
}

// Passive mode: the hull's own forces may not deliver power to the body. Where a coefficient set
// makes P = νᵀ f_d > 0, that power is taken out along the momentum M ν (the least change in the
// kinetic-energy metric): f_d ← f_d − (νᵀ f_d / νᵀ M ν) M ν. Where the set dissipates, nothing
// changes. The force is continuous where P changes sign but has a kink there; `branch` 0 or 1
// holds the choice fixed (an integrator that stops at the sign changes, docs/model.md).
template <typename T>
void Dynamics<T>::limit_power(const std::array<T, 6>& nu, std::array<T, 6>& fd, int branch, double* power_out) const {
  T pw = nu[0] * fd[0];
  for (int i = 1; i < 6; ++i) pw += nu[i] * fd[i];
  if (power_out) *power_out = value_of(pw);
  if (branch == 0 || (branch < 0 && !(value_of(pw) > 0.0))) return;
  const Eigen::Matrix<T, 6, 6>& a = body_.mass_matrix();
  std::array<T, 6> mv;
  T den(0.0);
  for (int i = 0; i < 6; ++i) {
    T s = a(i, 0) * nu[0];
    for (int j = 1; j < 6; ++j) s += a(i, j) * nu[j];
    mv[i] = s;
    den += nu[i] * s;
  }
  if (!(value_of(den) > 0.0)) return;
  const T lam = pw / den;
  for (int i = 0; i < 6; ++i) fd[i] -= lam * mv[i];
}

// α and β (§1.1), the one place their rules live. α (AMBIG-11): robust rule atan2(w, u) when
// √(u²+w²) > 0.01, listing rule only when |w| > 1e-11 and |u| > 0.01; with alpha_fold_astern,
// atan2(w, |u|). β = asin(−v/U) when |v| > 1e-21 and U > 0.01, else 0.
template <typename T>
FlowAngles<T> Dynamics<T>::flow_angles(const std::array<T, 6>& nu) const {
  using std::asin;
  const T &u = nu[0], &v = nu[1], &w = nu[2];
  FlowAngles<T> f;
  f.speed = hypot_s(u, v, w);
  const T ux = opt_.alpha_fold_astern ? abs_s(u) : u;
  if (opt_.alpha_rule == AlphaRule::Robust) {
    if (value_of(hypot_s(u, w)) > 0.01) f.alpha = atan2_s(w, ux);
  } else if (std::abs(value_of(w)) > 1e-11 && std::abs(value_of(u)) > 0.01) {
    f.alpha = atan2_s(w, ux);
  }
  if (std::abs(value_of(v)) > 1e-21 && value_of(f.speed) > 0.01) f.beta = asin(clamp_s(T(-v / f.speed), -1.0, 1.0));
  return f;
}

template <typename T>
double Dynamics<T>::beta_abs(const std::array<T, 6>& nu) const {
  return std::abs(value_of(flow_angles(nu).beta));
}

template <typename T>
void Dynamics<T>::diagnostics_common(const std::array<T, 6>& nu, Diagnostics<T>& d) const {
  const FlowAngles<T> f = flow_angles(nu);
  d.speed = f.speed, d.alpha = f.alpha, d.beta = f.beta;
}

template <typename T>
void Dynamics<T>::derivative(const T& t, const State<T>& x, const ControlInputs<T>& c, const BuoyancyState& b,
                             State<T>& dx, Diagnostics<T>* diag, const VortexHistory<T>* vortex) const {
  (void)t;
  const std::array<T, 6> nu = {x[kU], x[kV], x[kW], x[kP], x[kQ], x[kR]};
  Eigen::Matrix<T, 3, 3> R;
  rotation_from_quaternion(x[kQ0], x[kQ1], x[kQ2], x[kQ3], R);
  const std::array<T, 3> gb = {R(2, 0), R(2, 1), R(2, 2)};  // R^T e_z
  const PropulsionOut<T> prop = propulsion(nu, x[kRps], c.command);
  const Aero<T> ae = aero(nu, prop, diag != nullptr);
  std::array<T, 6> rhs;
  VortexOut<T> vort;
  const bool use_vortex = vortex_on_ && vortex != nullptr;
  if (use_vortex) vort = vortex_consistent(veh_->sail, opt_.vortex_mode, nu, value_of(x[kDist]), beta_abs(nu), *vortex);
  EffectiveAngles<T> eff;
  body_rhs(nu, gb, c, b, prop, ae, rhs, use_vortex ? &vort : nullptr, diag ? &eff : nullptr);
  std::array<T, 6> acc;
  accelerations(rhs, acc);
  for (int i = 0; i < 6; ++i) dx[i] = acc[i];
  // Kinematics: earth velocity R·(u, v, w); q̇ = ½ q ⊗ (0, p, q, r).
  for (int i = 0; i < 3; ++i) dx[kXe + i] = R(i, 0) * nu[0] + R(i, 1) * nu[1] + R(i, 2) * nu[2];
  const T &q0 = x[kQ0], &q1 = x[kQ1], &q2 = x[kQ2], &q3 = x[kQ3];
  const T &p = nu[3], &q = nu[4], &r = nu[5];
  dx[kQ0] = 0.5 * (-q1 * p - q2 * q - q3 * r);
  dx[kQ1] = 0.5 * (q0 * p + q2 * r - q3 * q);
  dx[kQ2] = 0.5 * (q0 * q - q1 * r + q3 * p);
  dx[kQ3] = 0.5 * (q0 * r + q1 * q - q2 * p);
  dx[kRps] = prop.rps_dot;
  dx[kDist] = nu[0];
  if (diag) {
    diag->vort = vort.force;
    diagnostics_common(nu, *diag);
    diag->thrust = prop.thrust;
    diag->drag = prop.drag;
    diag->fxp = prop.fxp;
    diag->qprop = prop.qprop;
    diag->eta = prop.eta;
    diag->eta_factor = prop.eta_factor;
    diag->rpm = 60.0 * prop.rps;
    diag->cross = ae.cross;
    diag->lofrac = ae.lofrac;
    diag->upfrac = ae.upfrac;
    diag->race = ae.race;
    diag->eff = eff;
    std::tie(diag->gv, diag->gh) = race_indices(nu, ae.race);
    diag->rhs = rhs;
    diag->w_minus_b = veh_->weight - b.b;
  }
}

}  // namespace subsim
