// SPDX-License-Identifier: BSD-3-Clause
// Propulsion (spec §5), a part: RIHSIM open-water tables, shaft dynamics and EHP drag; the
// command-speed F_xp model; Healey's η model; constant-coefficient thrusters. Built once per run
// from the vehicle, the options and the motor command; forces<T>() gives the propulsion of one
// state for any scalar (double, ceres::Jet, the CVODES right-hand side). Summed by
// Dynamics<T>::body_rhs.
#pragma once

#include <array>
#include <cmath>

#include "model/maneuver.h"
#include "model/math.h"
#include "model/terms.h"
#include "model/vehicle.h"

namespace subsim {

template <typename T>
struct PropulsionOut {
  T thrust{0.0}, drag{0.0}, fxp{0.0};
  T qprop{0.0};       // torque entering K (before prop_torque_sign)
  T eta{0.0};         // η
  T eta_factor{0.0};  // multiplier of the η terms: (η − 1), (Cη − 1) or Healey's ε
  T rps_dot{0.0};     // shaft acceleration (torque and power motors)
  T rps{0.0};         // the shaft speed used
  T va{0.0};          // advance speed V_a (rihsim)
  T s_adv{0.0};       // V_a² + (nD)² (rihsim)
  T ktt{0.0};         // β-form thrust coefficient KTT(JB) (rihsim)
};

class PropulsionForces {
 public:
  PropulsionForces() = default;
  PropulsionForces(const Vehicle& v, const ModelOptions& opt, MotorCommand motor)
      : veh_(&v), jb_rule_(opt.jb_rule), eta_rule_(opt.eta_rule), eta_c_factor_(opt.eta_c_factor), motor_(motor) {}

  // The propulsion at body velocities nu, shaft speed rps_state (rev/s; the state's, for the
  // torque and power motors) and the motor command.
  template <typename T>
  PropulsionOut<T> forces(const std::array<T, 6>& nu, const T& rps_state, const T& command) const;
  // Motor torque Q_m for the torque and power commands at shaft speed n (rev/s).
  template <typename T>
  T motor_torque(const T& command, const T& n) const;
  // Shaft speed (rev/s) in steady self-propulsion at forward speed u; NaN-free for any u.
  double steady_rps(double u) const;

 private:
  template <typename T>
  PropulsionOut<T> rihsim(const std::array<T, 6>& nu, const T& rps_state, const T& command) const;

  const Vehicle* veh_ = nullptr;
  JbRule jb_rule_{};
  EtaRule eta_rule_{};
  bool eta_c_factor_ = false;
  MotorCommand motor_ = MotorCommand::Rpm;
};

// §5.4: RIHSIM propulsion, evaluated from the given state (consistent mode: every stage).
template <typename T>
PropulsionOut<T> PropulsionForces::rihsim(const std::array<T, 6>& nu, const T& rps_state, const T& command) const {
  using std::sin;
  using std::sqrt;
  const Vehicle& veh = *veh_;
  const auto& pr = veh.propulsion.rihsim;
  const double rho = veh.constants.rho, D = pr.diameter, knot = veh.constants.knot;
  const double xp = veh.propulsion.x_prop;
  const T &u = nu[0], &v = nu[1], &w = nu[2], &q = nu[4], &r = nu[5];
  PropulsionOut<T> o;
  o.rps = motor_ == MotorCommand::Rpm ? T(command / 60.0) : rps_state;
  const T& n = o.rps;
  // Inflow at the propeller (β_p, wake and thrust deduction with their β dependence).
  const T vp = v + xp * r, wp = w - xp * q;
  // sin β_p with β_p = atan2(√(v_p²+w_p²), u), 0 unless u > 0.01; only needed when the wake or
  // the thrust deduction depend on it.
  T sin_bp(0.0);
  if (value_of(u) > 0.01 && (pr.wake_beta != 0.0 || pr.thrust_beta != 0.0)) sin_bp = sin(atan2_s(hypot_s(vp, wp), u));
  const T wake = (1.0 - pr.wake) + pr.wake_beta * sin_bp;
  const T thst = (1.0 - pr.thrust_deduction) + pr.thrust_beta * sin_bp;
  const T va = wake * u;
  const T nd = n * D;
  const T s = va * va + nd * nd;
  // β-form advance coordinate, robust at n = 0 and V_a = 0 (AMBIG-22): JB = nD/√(V_a² + (nD)²),
  // 0 at rest (the listing's commented "SLIME" form). Moving astern (V_a < 0) the table, which
  // covers V_a >= 0, is read for the mirrored flow (−V_a, −n) with the signs of thrust and torque
  // flipped, T(V_a, n) = −T(−V_a, −n); the two readings are blended linearly over astern advance
  // ratios |J| < 0.3 so that thrust and torque stay continuous through V_a = 0 (jb_rule: blend,
  // the default). jb_rule: slime uses nD/√(..) for all V_a; jb_rule: signed the spec's
  // recommended sign(V_a)·nD/√(..). See docs/model.md.
  T ct(0.0), cq(0.0);
  if (value_of(s) > 0.0) {
    const T jb = nd / sqrt(s);
    if (jb_rule_ == JbRule::Signed) {
      const T jbs = sign_of(va) * jb;
      ct = pr.ktt(jbs), cq = pr.kqq(jbs);
    } else if (jb_rule_ == JbRule::Slime || value_of(va) >= 0.0) {
      ct = pr.ktt(jb), cq = pr.kqq(jb);
    } else {
      // The mirrored flow; backing astern (n < 0) at the table's own astern efficiency, so that
      // the reading meets the table's bollard-astern row at V_a = 0.
      const bool backing = value_of(jb) < 0.0;
      const double st = backing ? pr.astern_thrust_ratio : 1.0, sq = backing ? pr.astern_torque_ratio : 1.0;
      const T ct_m = -st * pr.ktt(T(-jb)), cq_m = -sq * pr.kqq(T(-jb));
      const double jabs = std::abs(value_of(nd)) > 0.0 ? std::abs(value_of(va) / value_of(nd)) : 1e9;
      if (jabs >= 0.3) {
        ct = ct_m, cq = cq_m;
      } else {
        const T wgt = abs_s(va) / (0.3 * abs_s(nd));
        ct = (1.0 - wgt) * pr.ktt(jb) + wgt * ct_m;
        cq = (1.0 - wgt) * pr.kqq(jb) + wgt * cq_m;
      }
    }
  }
  o.va = va, o.s_adv = s, o.ktt = ct;
  o.thrust = rho * D * D * s * ct * thst;
  o.qprop = rho * D * D * D * s * cq;
  // Drag from the EHP table: DRAG = P·EHP(V)/u with EHP/V² interpolated in knots. Written as
  // P·(EHP/V²)·u/knot², which equals the listing for |u| > 0.01 and is smooth through u = 0.
  const T uk = abs_s(u) / knot;
  o.drag = veh.constants.power_unit * pr.ehp_over_v2(uk) * u / (knot * knot);
  o.fxp = o.thrust - o.drag;
  // Shaft dynamics (torque and power motors): d(rps)/dt = (η_s Q_m − Q_p)/(2π I_DT).
  if (motor_ == MotorCommand::Torque || motor_ == MotorCommand::Power)
    o.rps_dot = (pr.shaft_efficiency * motor_torque(command, n) - o.qprop) / (2.0 * kPi * pr.shaft_inertia);
  // η = ±u_c/u with u_c the steady speed at |rpm| (AMBIG-18); 0 for |u| <= 0.01.
  const T rpm = 60.0 * n;
  if (std::abs(value_of(u)) > 0.01 && !pr.speed_of_rpm.empty()) {
    const T uc = pr.speed_of_rpm(abs_s(rpm)) * knot;
    const double sgn = eta_rule_ == EtaRule::Signed ? sign_of(rpm) : 1.0;
    o.eta = sgn * uc / u;
  }
  o.eta_factor = o.eta - 1.0;
  return o;
}

template <typename T>
T PropulsionForces::motor_torque(const T& command, const T& n) const {
  if (motor_ != MotorCommand::Power) return command;
  // Q = P/(2π n); guard n = 0 (AMBIG-41) with a floor of 1 rpm.
  const double nmin = 1.0 / 60.0;
  const T nn = std::abs(value_of(n)) < nmin ? T(sign_of(n) * nmin) : n;
  return command * veh_->constants.power_unit / (2.0 * kPi * nn);
}

template <typename T>
PropulsionOut<T> PropulsionForces::forces(const std::array<T, 6>& nu, const T& rps_state, const T& command) const {
  using std::log10;
  using std::sqrt;
  const Vehicle& veh = *veh_;
  const T& u = nu[0];
  PropulsionOut<T> o;
  switch (veh.propulsion.kind) {
    case PropulsionKind::None:
      return o;
    case PropulsionKind::Rihsim: {
      if (motor_ != MotorCommand::Speed) return rihsim(nu, rps_state, command);
      // §5.5, PROPOPT 4: Feldman/2510 F_xp from the command speed u_c = command.
      const auto& pr = veh.propulsion.rihsim;
      const T& uc = command;
      if (std::abs(value_of(u)) > 0.01) {
        o.eta = uc / u;
        if (value_of(o.eta) > 5.0) o.eta = T(5.0);  // listing cap
      }
      const T ul = value_of(u) > 0.01 ? u : T(0.01);  // log10 guard (AMBIG-39)
      const T lg = pr.delx[2] + log10(ul);
      const T dx = pr.delx[0] + pr.delx[1] / (lg * lg);
      const T cf = pr.etac[0] + pr.etac[3] * sqrt(abs_s(T(pr.etac[1] + pr.etac[2] * dx)) + 1e-300);
      const double e = value_of(o.eta);
      const int i = e >= pr.fxp_div[0] ? 0 : e >= pr.fxp_div[1] ? 1 : e >= pr.fxp_div[2] ? 2 : 3;
      const double r2 = 0.5 * veh.constants.rho * veh.length * veh.length;
      o.fxp = r2 * ((pr.fxp_a[i] + dx) * u * u + pr.fxp_b[i] * cf * u * uc + pr.fxp_c[i] * cf * cf * uc * uc);
      o.thrust = o.fxp;
      o.eta_factor = eta_c_factor_ ? T(cf * o.eta - 1.0) : T(o.eta - 1.0);  // AMBIG-19
      return o;
    }
    case PropulsionKind::EtaModel: {
      // Healey & Lienard 1993: η = k n/u (n in rad/s), X_prop = r2 Cd0 (|η|η − 1) u², written
      // as r2 Cd0 (k² n|n| − u|u|), equal for u > 0 and smooth through u = 0.
      const auto& em = veh.propulsion.eta;
      const T n = command * (2.0 * kPi / 60.0);
      o.rps = command / 60.0;
      const double r2 = 0.5 * veh.constants.rho * veh.length * veh.length;
      o.thrust = r2 * em.cd0 * em.k_eta * em.k_eta * x_abs_x(n);
      o.drag = r2 * em.cd0 * x_abs_x(u);
      o.fxp = o.thrust - o.drag;
      if (std::abs(value_of(u)) > 0.01) o.eta = em.k_eta * n / u;  // η = 0 at rest (§9.6)
      // ε = −1 + sign(n)/sign(u)·(√(Ct+1) − 1)/(√(Ct1+1) − 1), Ct = ct|η|η, Ct1 = ct.
      T ct1 = em.ct * x_abs_x(o.eta) + 1.0;
      if (value_of(ct1) < 0.0) ct1 = T(0.0);  // √ of a negative loading: clamp
      const double s = sign_of(n) * sign_of(u);
      const T root = value_of(ct1) > 0.0 ? T(sqrt(ct1)) : T(0.0);
      o.eta_factor = -1.0 + s * (root - 1.0) / (std::sqrt(em.ct + 1.0) - 1.0);
      return o;
    }
    case PropulsionKind::Quadratic: {
      const auto& qm = veh.propulsion.quad;
      const T n = command * (2.0 * kPi / 60.0);
      o.rps = command / 60.0;
      o.thrust = qm.t_nn * x_abs_x(n);
      o.qprop = qm.q_nn * x_abs_x(n);
      o.fxp = o.thrust;
      return o;
    }
  }
  return o;
}

inline double PropulsionForces::steady_rps(double u) const {
  const Vehicle& v = *veh_;
  switch (v.propulsion.kind) {
    case PropulsionKind::Rihsim: {
      const auto& pr = v.propulsion.rihsim;
      if (pr.rpm_of_speed.empty()) return 0.0;
      return sign_of(u) * pr.rpm_of_speed(std::abs(u) / v.constants.knot) / 60.0;
    }
    case PropulsionKind::EtaModel:  // η = 1: n = u/k (rad/s)
      return u / v.propulsion.eta.k_eta / (2.0 * kPi);
    case PropulsionKind::Quadratic: {
      // Thrust balances the axial drag X_u|u| u|u| when that term is given.
      const double xuu = v.coefficient("XUABU");
      const double tnn = v.propulsion.quad.t_nn;
      if (tnn <= 0 || xuu >= 0) return 0.0;
      return sign_of(u) * std::abs(u) * std::sqrt(-xuu / tnn) / (2.0 * kPi);
    }
    case PropulsionKind::None:
      return 0.0;
  }
  return 0.0;
}

}  // namespace subsim
