// SPDX-License-Identifier: BSD-3-Clause
// Race and effective angles (spec §6, §7): the effective angles of attack at the control
// surfaces with stall, and the race EOM that replaces the Revised EOM's control terms in the
// augmented model; the race-corrected stability indices (§12). The race velocities themselves
// are model/race.h's.
//
// A part of the force model that owns its data: RaceEom is built once per run from the
// constant Vehicle, the options and the coefficients' values (the race coefficients' ids, the
// fin signs σ of AMBIG-17, the race constants of §5.3 and §6.2), and gives the forces of one
// state for any scalar. Dynamics<T> holds one (model/dynamics_impl.h sums it in body_rhs);
// tests/model/race_eom_test.cc runs it alone.
#pragma once

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "model/maneuver.h"
#include "model/math.h"
#include "model/race.h"
#include "model/vehicle.h"

namespace subsim {

// Effective angles of attack (spec §7.1).
template <typename T>
struct EffectiveAngles {
  T dre{0.0}, dsse{0.0}, dspe{0.0};
};

class RaceEom {
 public:
  RaceEom() = default;
  // `coefficient_values`: the dimensional coefficients' values (the fin signs follow their
  // signs). Throws std::invalid_argument when the options ask for the race model and the vehicle
  // or the motor command cannot give a race.
  RaceEom(const Vehicle& v, const ModelOptions& opt, const std::vector<double>& coefficient_values, MotorCommand motor);

  bool present() const { return has_race_; }  // rihsim propulsion and a race: section
  const RaceConstants& constants() const { return race_c_; }
  int kfwd() const { return kfwd_; }  // the race factor k's coefficient ids
  int krev() const { return krev_; }

  // The effective angles at the fins for deflections (dr, dss, dsp) in the race rc, into
  // *eff_out; with the race model on, the race EOM's forces added to f (and, when f0 is given,
  // the fins' response to the flow alone, at zero deflection, added to *f0).
  template <typename T>
  void forces(const std::array<T, 6>& nu, const T& dr, const T& dss, const T& dsp, const RaceOut<T>& rc,
              const std::vector<T>& coef, std::array<T, 6>& f, EffectiveAngles<T>* eff_out,
              std::array<T, 6>* f0 = nullptr) const;
  // Race-corrected stability indices G_v, G_h at the given race (spec §12).
  template <typename T>
  std::pair<T, T> indices(const Vehicle& v, const std::array<T, 6>& nu, const RaceOut<T>& rc) const;

 private:
  int xdre2_ = -1, xdsse2_ = -1, xdspe2_ = -1, ydre_ = -1, ydre3_ = -1, ydre3r_ = -1, ndre_ = -1, ndre3_ = -1,
      ndre3r_ = -1, kdre_ = -1, kdre3_ = -1;
  int zdsse_ = -1, zdspe_ = -1, zdsse3_ = -1, zdspe3_ = -1, zdsse3r_ = -1, zdspe3r_ = -1, mdsse_ = -1, mdspe_ = -1,
      mdsse3_ = -1, mdspe3_ = -1;
  int mdsse3r_ = -1, mdspe3r_ = -1, kdsse_ = -1, kdspe_ = -1, kdsse3_ = -1, kdspe3_ = -1, kdsse3r_ = -1, kdspe3r_ = -1;
  int kfwd_ = -1, krev_ = -1, delim_ = -1, delimr_ = -1;
  double sigma_r_ = 1, sigma_s_ = 1;  // fin signs σ (AMBIG-17)
  double xs_ = 0;                     // control-surface x (XSTERN)
  bool principal_ = false, race_model_ = false, reversed_cubic_ = true;
  RaceConstants race_c_;
  bool has_race_ = false;
};

// §7: effective angles and the race EOM (listing form, with the AMBIG-03/04 fixes and the σ
// signs of AMBIG-17).
template <typename T>
void RaceEom::forces(const std::array<T, 6>& nu, const T& dr, const T& dss, const T& dsp, const RaceOut<T>& rc,
                     const std::vector<T>& coef, std::array<T, 6>& f, EffectiveAngles<T>* eff_out,
                     std::array<T, 6>* f0) const {
  const T &v = nu[1], &w = nu[2], &q = nu[4], &r = nu[5];
  const double xs = xs_;
  const T vs = v + xs * r, ws = w - xs * q;
  const bool pr = principal_;
  const T &la = coef[delim_], &lr = coef[delimr_];
  // The flow angles at the fins, shared by the deflected and the zero-deflection forces.
  const T ar = race_flow_angle(vs, rc.cr, sigma_r_, pr), as = race_flow_angle(ws, rc.cs, sigma_s_, pr);
  EffectiveAngles<T> e;
  e.dre = limit_effective_angle(T(dr - ar), rc.cr, la, lr);
  e.dsse = limit_effective_angle(T(dss - as), rc.cs, la, lr);
  e.dspe = limit_effective_angle(T(dsp - as), rc.cs, la, lr);
  if (eff_out) *eff_out = e;
  if (!race_model_) return;  // REVISED: logged, not applied (§3.5)
  const T cr2 = rc.cr * rc.cr, cs2 = rc.cs * rc.cs;
  const bool rev_r = reversed_cubic_ && value_of(rc.cr) <= 0.0;
  const bool rev_s = reversed_cubic_ && value_of(rc.cs) <= 0.0;
  const auto& C = coef;
  // Rudders: (c_r − c_r0)(−v − x_s r) + δr c_r², the cubic on δ_re.
  const T rud = sigma_r_ * (rc.cr - rc.cr0) * (-v - xs * r);
  // Stern planes: (c_s − c_s0)(x_s q − w) + δ c_s², the cubic on δ_se.
  const T pl = sigma_s_ * (rc.cs - rc.cs0) * (xs * q - w);
  auto add = [&](const T& d_r, const T& d_ss, const T& d_sp, const EffectiveAngles<T>& ea, std::array<T, 6>& out) {
    const T dre3 = ea.dre * ea.dre * ea.dre * cr2;
    out[1] += C[ydre_] * (rud + d_r * cr2) + C[rev_r ? ydre3r_ : ydre3_] * dre3;
    out[5] += C[ndre_] * (rud + d_r * cr2) + C[rev_r ? ndre3r_ : ndre3_] * dre3;
    out[3] += C[kdre_] * (rud + d_r * cr2) + C[kdre3_] * dre3;
    const T ss3 = ea.dsse * ea.dsse * ea.dsse * cs2, sp3 = ea.dspe * ea.dspe * ea.dspe * cs2;
    const T ss = pl + d_ss * cs2, sp = pl + d_sp * cs2;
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
  add(dr, dss, dsp, e, f);
  if (!f0) return;
  // The fins' response to the flow alone (zero deflection).
  EffectiveAngles<T> e0;
  e0.dre = limit_effective_angle(T(-ar), rc.cr, la, lr);
  e0.dsse = e0.dspe = limit_effective_angle(T(-as), rc.cs, la, lr);
  const T zero(0.0);
  add(zero, zero, zero, e0, *f0);
}

template <typename T>
std::pair<T, T> RaceEom::indices(const Vehicle& v, const std::array<T, 6>& nu, const RaceOut<T>& rc) const {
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
