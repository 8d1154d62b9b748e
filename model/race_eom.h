// SPDX-License-Identifier: BSD-3-Clause
// Race and effective angles (spec §6, §7): the propeller race at the control surfaces, the
// effective angles of attack with stall, and the race EOM that replaces the Revised EOM's
// control terms in the augmented model; the race-corrected stability indices (§12).
//
// Part of the force model: definitions of Dynamics<T> members, included by model/dynamics_impl.h
// (which assembles the parts in Dynamics<T>::body_rhs). Templated on the scalar, so that double,
// ceres::Jet and the CVODES right-hand side run the same code.
#pragma once

#include <stdexcept>

namespace subsim {

// Race coefficient ids, fin signs σ and race constants (spec §5.3, §6.2, §7.4).
template <typename T>
void Dynamics<T>::init_race() {
  const Vehicle& v = *veh_;
  auto id = [](const char* n) { return term_id_or_die(n); };
  xdre2_ = id("XDRE2"), xdsse2_ = id("XDSSE2"), xdspe2_ = id("XDSPE2");
  ydre_ = id("YDRE"), ydre3_ = id("YDRE3"), ydre3r_ = id("YDRE3R");
  ndre_ = id("NDRE"), ndre3_ = id("NDRE3"), ndre3r_ = id("NDRE3R");
  kdre_ = id("KDRE"), kdre3_ = id("KDRE3");
  zdsse_ = id("ZDSSE"), zdspe_ = id("ZDSPE"), zdsse3_ = id("ZDSSE3"), zdspe3_ = id("ZDSPE3");
  zdsse3r_ = id("ZDSSE3R"), zdspe3r_ = id("ZDSPE3R");
  mdsse_ = id("MDSSE"), mdspe_ = id("MDSPE"), mdsse3_ = id("MDSSE3"), mdspe3_ = id("MDSPE3");
  mdsse3r_ = id("MDSSE3R"), mdspe3r_ = id("MDSPE3R");
  kdsse_ = id("KDSSE"), kdspe_ = id("KDSPE"), kdsse3_ = id("KDSSE3"), kdspe3_ = id("KDSPE3");
  kdsse3r_ = id("KDSSE3R"), kdspe3r_ = id("KDSPE3R"), kpabp_ = id("KPABP");
  kfwd_ = id("KFWD"), krev_ = id("KREV"), delim_ = id("DELIM"), delimr_ = id("DELIMR");
  // σ = sign of the linear race coefficient (AMBIG-17): +1 for thesis-convention data.
  sigma_r_ = opt_.fin_sign_auto && cval_[ydre_] < 0 ? -1.0 : 1.0;
  sigma_s_ = opt_.fin_sign_auto && cval_[zdsse_] < 0 ? -1.0 : 1.0;
  // Race constants (spec §5.3, §6.2).
  const auto& pr = v.propulsion.rihsim;
  has_race_ = v.propulsion.kind == PropulsionKind::Rihsim && v.race.present;
  if (has_race_) {
    const auto& g = v.race;
    race_c_.racet3 = (g.rudder_in_race_top + g.rudder_in_race_bottom) / (g.rudder_area_top + g.rudder_area_bottom);
    race_c_.racet4 = 0.5 * ((g.rudder_area_top - g.rudder_in_race_top) / g.rudder_area_top +
                            (g.rudder_area_bottom - g.rudder_in_race_bottom) / g.rudder_area_bottom);
    race_c_.racet5 = g.stern_in_race / g.stern_area;
    race_c_.racet6 = (g.stern_area - g.stern_in_race) / g.stern_area;
    if (!pr.sp_shp.empty() && pr.sp_speed_kt.back() > 0 && pr.sp_rpm.back() > 0) {
      const double vmax = pr.sp_speed_kt.back() * v.constants.knot, rpm = pr.sp_rpm.back();
      race_c_.ktss = v.constants.power_unit * pr.sp_shp.back() * pr.shaft_efficiency * 3600.0 /
                     (vmax * v.constants.rho * rpm * rpm * std::pow(pr.diameter, 4));
    }
  }
  if (opt_.race_model && !has_race_)
    throw std::invalid_argument(v.file +
                                ": the propeller-race model needs rihsim propulsion (K_T curves) and a race: "
                                "section; for the zero-speed crossflow alone set options.race_model: off");
  if (opt_.race_model && motor_ == MotorCommand::Speed)
    throw std::invalid_argument(
        "the propeller-race model cannot run with the command-speed propulsion (PROPOPT 4 "
        "computes no rpm and no race; spec AMBIG-26)");
}

// §7: effective angles and the race EOM (listing form, with the AMBIG-03/04 fixes and the σ
// signs of AMBIG-17).
template <typename T>
void Dynamics<T>::race_forces(const std::array<T, 6>& nu, const ControlInputs<T>& c, const RaceOut<T>& rc,
                              std::array<T, 6>& f, EffectiveAngles<T>* eff_out, std::array<T, 6>* f0) const {
  const T &v = nu[1], &w = nu[2], &q = nu[4], &r = nu[5];
  const double xs = veh_->x_stern;
  const T vs = v + xs * r, ws = w - xs * q;
  const bool pr = opt_.eff_angle_principal;
  const T &la = coef_[delim_], &lr = coef_[delimr_];
  // The flow angles at the fins, shared by the deflected and the zero-deflection forces.
  const T ar = race_flow_angle(vs, rc.cr, sigma_r_, pr), as = race_flow_angle(ws, rc.cs, sigma_s_, pr);
  EffectiveAngles<T> e;
  e.dre = limit_effective_angle(T(c.dr - ar), rc.cr, la, lr);
  e.dsse = limit_effective_angle(T(c.dss - as), rc.cs, la, lr);
  e.dspe = limit_effective_angle(T(c.dsp - as), rc.cs, la, lr);
  if (eff_out) *eff_out = e;
  if (!opt_.race_model) return;  // REVISED: logged, not applied (§3.5)
  const T cr2 = rc.cr * rc.cr, cs2 = rc.cs * rc.cs;
  const bool rev_r = opt_.reversed_cubic && value_of(rc.cr) <= 0.0;
  const bool rev_s = opt_.reversed_cubic && value_of(rc.cs) <= 0.0;
  const auto& C = coef_;
  // Rudders: (c_r − c_r0)(−v − x_s r) + δr c_r², the cubic on δ_re.
  const T rud = sigma_r_ * (rc.cr - rc.cr0) * (-v - xs * r);
  // Stern planes: (c_s − c_s0)(x_s q − w) + δ c_s², the cubic on δ_se.
  const T pl = sigma_s_ * (rc.cs - rc.cs0) * (xs * q - w);
  auto add = [&](const T& dr, const T& dss, const T& dsp, const EffectiveAngles<T>& ea, std::array<T, 6>& out) {
    const T dre3 = ea.dre * ea.dre * ea.dre * cr2;
    out[1] += C[ydre_] * (rud + dr * cr2) + C[rev_r ? ydre3r_ : ydre3_] * dre3;
    out[5] += C[ndre_] * (rud + dr * cr2) + C[rev_r ? ndre3r_ : ndre3_] * dre3;
    out[3] += C[kdre_] * (rud + dr * cr2) + C[kdre3_] * dre3;
    const T ss3 = ea.dsse * ea.dsse * ea.dsse * cs2, sp3 = ea.dspe * ea.dspe * ea.dspe * cs2;
    const T ss = pl + dss * cs2, sp = pl + dsp * cs2;
    out[2] +=
        C[zdsse_] * ss + C[zdspe_] * sp + C[rev_s ? zdsse3r_ : zdsse3_] * ss3 + C[rev_s ? zdspe3r_ : zdspe3_] * sp3;
    out[4] +=
        C[mdsse_] * ss + C[mdspe_] * sp + C[rev_s ? mdsse3r_ : mdsse3_] * ss3 + C[rev_s ? mdspe3r_ : mdspe3_] * sp3;
    out[3] +=
        C[kdsse_] * ss + C[kdspe_] * sp + C[rev_s ? kdsse3r_ : kdsse3_] * ss3 + C[rev_s ? kdspe3r_ : kdspe3_] * sp3;
    // Control-surface drag.
    out[0] +=
        C[xdre2_] * ea.dre * ea.dre * cr2 + (C[xdsse2_] * ea.dsse * ea.dsse + C[xdspe2_] * ea.dspe * ea.dspe) * cs2;
  };
  add(c.dr, c.dss, c.dsp, e, f);
  if (!f0) return;
  // The fins' response to the flow alone (zero deflection).
  EffectiveAngles<T> e0;
  e0.dre = limit_effective_angle(T(-ar), rc.cr, la, lr);
  e0.dsse = e0.dspe = limit_effective_angle(T(-as), rc.cs, la, lr);
  const T zero(0.0);
  add(zero, zero, zero, e0, *f0);
}

template <typename T>
std::pair<T, T> Dynamics<T>::race_indices(const std::array<T, 6>& nu, const RaceOut<T>& rc) const {
  const Vehicle& v = *veh_;
  const auto si = stability_indices(v);
  const double u = value_of(nu[0]);
  if (std::abs(u) <= 0.01 || !has_race_) return {T(si.gv), T(si.gh)};
  const double xs = v.x_stern / v.length;
  const double dcr = value_of(rc.cr) - value_of(rc.cr0), dcs = value_of(rc.cs) - value_of(rc.cs0);
  auto pr = [&](int id) { return v.prime[id]; };
  const double ydre = sigma_r_ * pr(ydre_), ndre = sigma_r_ * pr(ndre_);
  const double zdse = sigma_s_ * (pr(zdsse_) + pr(zdspe_)), mdse = sigma_s_ * (pr(mdsse_) + pr(mdspe_));
  const double yv = v.prime_of("YVU") - ydre * dcr / u, yr = v.prime_of("YRU") - ydre * dcr * xs / u;
  const double nv = v.prime_of("NVU") - ndre * dcr / u, nr = v.prime_of("NRU") - ndre * dcr * xs / u;
  const double zw = v.prime_of("ZWU") - zdse * dcs / u, zq = v.prime_of("ZQU") + zdse * dcs * xs / u;
  const double mw = v.prime_of("MWU") - mdse * dcs / u, mq = v.prime_of("MQU") + mdse * dcs * xs / u;
  return {T(1.0 - mw * (zq + si.m_prime) / (zw * mq)), T(1.0 - nv * (yr - si.m_prime) / (yv * nr))};
}

}  // namespace subsim
