// SPDX-License-Identifier: BSD-3-Clause
// The hydrodynamic state of one evaluation (spec §4.6, §6): the blending of the crossflow's two
// integrals by LOFRAC/UPFRAC at high angles of attack and sideslip, and the propeller race.
//
// Definitions of Dynamics<T> members, included by model/dynamics_impl.h.
#pragma once

namespace subsim {

// §4.6 blending, §4.3/§4.4 crossflow, §6 race: the hydrodynamic state of one evaluation.
template <typename T>
Aero<T> Dynamics<T>::aero(const std::array<T, 6>& nu, const PropulsionOut<T>& prop, bool with_race_log) const {
  Aero<T> a;
  if (opt_.crosopt == CrossflowOption::Blended) {
    // |α| and |β| (§1.1) as scalars, so that the fractions carry derivatives.
    const FlowAngles<T> fa = flow_angles(nu);
    const T &alpha = fa.alpha, &beta = fa.beta;
    const T aa = abs_s(alpha), bb = abs_s(beta);
    const double lim = 30.0 * kDegToRad, up = 60.0 * kDegToRad, frac = up - lim;
    const double av = value_of(aa), bv = value_of(bb);
    T lo(1.0);
    if (opt_.blend_max) {
      const T ang = av > bv ? aa : bb;
      lo = clamp_s(T(1.0 - (ang - lim) / frac), 0.0, 1.0);
    } else if (bv <= lim && av <= lim) {
      lo = T(1.0);
    } else if ((lim < bv && bv < up) || (lim < av && av < up)) {
      const T ang = bv > lim ? bb : aa;  // β takes precedence (AMBIG-10), fractions clamped
      lo = clamp_s(T(1.0 - (ang - lim) / frac), 0.0, 1.0);
    } else {
      lo = T(0.0);
    }
    a.lofrac = lo;
    a.upfrac = 1.0 - lo;
    if (value_of(lo) == 1.0 && !detail::has_derivative(lo)) {
      a.cross = crossflow(nu);  // both angles below 30°: the zero-speed integral has weight 0
    } else if (value_of(lo) == 0.0 && !detail::has_derivative(lo)) {
      crossflow(nu, &a.cross, false);  // at or above 60°: the revised integral has weight 0
    } else {
      std::array<T, 6> zero;
      const std::array<T, 6> rev = crossflow(nu, &zero);
      for (int i = 0; i < 6; ++i) a.cross[i] = lo * rev[i] + a.upfrac * zero[i];
    }
  } else {
    a.cross = crossflow(nu);
  }
  if (race_.present() && motor_ != MotorCommand::Speed && (opt_.race_model || with_race_log)) {
    const auto& pr = veh_->propulsion.rihsim;
    T n_c0 = prop.rps;
    if (opt_.c0_steady_at_speed) n_c0 = T(steady_rps(value_of(nu[0])));
    a.race = race_velocities(race_.constants(), coef_[race_.kfwd()], coef_[race_.krev()], prop.va, pr.diameter,
                             prop.ktt, prop.s_adv, n_c0);
    a.has_race = true;
  }
  return a;
}

}  // namespace subsim
