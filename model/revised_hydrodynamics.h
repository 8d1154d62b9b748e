// SPDX-License-Identifier: BSD-3-Clause
// Revised hydrodynamics (spec §3.3, §3.4), a part that owns its data: the Revised Standard / 2510
// polynomial DRHS and the zero-speed fin terms ZRHS, from one table of active terms (built once
// per run from the coefficient table, the options and which coefficients are free) and the
// monomials they need. Summed by Dynamics<T>::body_rhs; templated on the scalar, so that
// double, ceres::Jet and the CVODES right-hand side run the same code.
#pragma once

#include <array>
#include <cmath>
#include <string_view>
#include <utility>
#include <vector>

#include "model/control_inputs.h"
#include "model/math.h"
#include "model/products.h"
#include "model/rigid_body.h"
#include "model/terms.h"
#include "model/vehicle.h"

namespace subsim {

// Monomials that carry a control deflection, and the star terms' u²: forces that may do work on
// the vehicle (a deflected fin, a built-in asymmetry), unlike the hull's own.
inline bool is_control_or_star(Mono m) {
  const int k = static_cast<int>(m);
  return m == Mono::uu || (k >= static_cast<int>(Mono::uu_dr) && k <= static_cast<int>(Mono::ur_dr));
}

// The active terms of the polynomial (nonzero or free coefficients) by group, and the monomials
// they need.
template <typename T>
class PolynomialTerms {
 public:
  PolynomialTerms() = default;
  PolynomialTerms(const Vehicle& v, const ModelOptions& opt, const std::vector<T>& coef);

  // The value parts of the coefficients.
  const std::vector<double>& values() const { return cval_; }

  // §3.3: DRHS, the Revised Standard / 2510 polynomial (η terms carry eta_factor), weighted by
  // LOFRAC; §3.4: ZRHS, the zero-speed fin crossflow drag and K_p|p| p|p|, weighted by UPFRAC;
  // added to fd (the hull's own forces) and fc (the control and star terms, passive mode only).
  // Passive mode: the Kirchhoff part of DRHS (body.kirchhoff) is not blended away,
  // RHS = K + LOFRAC·(DRHS − K) + UPFRAC·ZRHS, and X_u|u| keeps its full weight.
  void forces(const std::array<T, 6>& nu, const Products<T>& P, const ControlInputs<T>& c, const std::vector<T>& coef,
              const T& eta_factor, const T& lofrac, const T& upfrac, const RigidBody<T>& body, std::array<T, 6>& fd,
              std::array<T, 6>& fc) const;

 private:
  void monomials(const std::array<T, 6>& nu, const Products<T>& P, const ControlInputs<T>& c,
                 std::array<T, kMonoCount>& m) const;

  // An active term: equation, monomial, coefficient id.
  struct Active {
    int eq, mono, id;
  };
  bool passive_ = false, arap_ = false;
  double x_stern_ = 0;
  std::array<bool, kMonoCount> need_{};  // monomials used by an active term
  std::vector<Active> hull_const_, hull_var_, eta_const_, eta_var_, high_const_, high_var_;
  // Passive mode: control and star terms (they may do work), kept apart from the hull's own.
  std::vector<Active> ctrl_const_, ctrl_var_, eta_ctrl_const_, eta_ctrl_var_;
  int xuabu_ = -1;  // passive mode: the axial drag X_u|u|, never blended away
  int kpabp_ = -1;  // K_p|p| (ZRHS4)
  int k4s_id_ = -1;
  std::vector<double> cval_;  // value parts of the coefficients
};

// The active terms of the polynomial and the monomials they need (spec §3.3, §3.5).
template <typename T>
PolynomialTerms<T>::PolynomialTerms(const Vehicle& v, const ModelOptions& opt, const std::vector<T>& coef)
    : passive_(opt.passive),
      arap_(opt.arap_roll_term),
      x_stern_(v.x_stern),
      kpabp_(term_id_or_die("KPABP")),
      k4s_id_(term_id_or_die("K4S")) {
  const auto& tab = term_table();
  // Terms whose coefficient is constant for this run (no derivative) are summed with a double
  // coefficient (a scalar-times-Jet product); only the free coefficients multiply as Jets.
  // With the race model on (spec §3.5), the race EOM replaces the η terms, the linear control
  // terms and the control-surface drag of the Revised EOM.
  auto replaced_by_race = [](std::string_view n) {
    for (const char* r :
         {"YDR", "ZDSS", "ZDSP", "KDR", "KDSS", "KDSP", "MDSS", "MDSP", "NDR", "XDRDR", "XDSSDSS", "XDSPDSP"})
      if (n == r) return true;
    return false;
  };
  for (int i = 0; i < term_count(); ++i) {
    const auto& t = tab[i];
    const bool var = detail::has_derivative(coef[i]);
    cval_.push_back(value_of(coef[i]));
    if (t.mono == Mono::special || (!var && cval_.back() == 0.0)) continue;
    if (opt.race_model && (t.group == Group::Eta || replaced_by_race(t.name))) continue;
    Active a{static_cast<int>(t.eq), static_cast<int>(t.mono), i};
    if (passive_) {
      // |u| in the diagonal damping (astern, −|u| keeps them damping); the axial drag at full
      // weight at every angle; control and star terms apart from the hull's own forces.
      if (t.name == "XUABU") {
        xuabu_ = i;
        need_[static_cast<int>(Mono::u_absu)] = true;
        continue;
      }
      for (auto [name, mono] : {std::pair{"YVU", Mono::absu_v},
                                {"ZWU", Mono::absu_w},
                                {"KPU", Mono::absu_p},
                                {"MQU", Mono::absu_q},
                                {"NRU", Mono::absu_r}})
        if (t.name == name) a.mono = static_cast<int>(mono);
      need_[a.mono] = true;
      const bool ctrl = is_control_or_star(t.mono);
      if (t.group == Group::Hull && ctrl) {
        (var ? ctrl_var_ : ctrl_const_).push_back(a);
        continue;
      }
      if (t.group == Group::Eta && ctrl) {
        (var ? eta_ctrl_var_ : eta_ctrl_const_).push_back(a);
        continue;
      }
    }
    if (t.group == Group::Hull) (var ? hull_var_ : hull_const_).push_back(a);
    if (t.group == Group::Eta) (var ? eta_var_ : eta_const_).push_back(a);
    if (t.group == Group::HighAngle) (var ? high_var_ : high_const_).push_back(a);
    if (t.group == Group::Hull || t.group == Group::Eta || t.group == Group::HighAngle) need_[a.mono] = true;
  }
  need_[static_cast<int>(Mono::p_absp)] = true;  // KPABP also enters ZRHS4
}

template <typename T>
void PolynomialTerms<T>::monomials(const std::array<T, 6>& nu, const Products<T>& P, const ControlInputs<T>& c,
                                   std::array<T, kMonoCount>& mo) const {
  const T &u = nu[0], &v = nu[1], &w = nu[2], &p = nu[3], &q = nu[4], &r = nu[5];
  // Only the monomials that some active term uses are formed (the others stay unset).
  auto M = [&](Mono k) -> T& { return mo[static_cast<int>(k)]; };
  const T &uu = P.uu, &uw = P.uw, &uq = P.uq;
  const T ds = 0.5 * (c.dss + c.dsp);  // mean stern-plane angle
  const bool need_r =
      need_[static_cast<int>(Mono::v_R)] || need_[static_cast<int>(Mono::w_R)] || need_[static_cast<int>(Mono::absw_R)];
  const T R = need_r ? hypot_s(v, w) : T(0.0);
  if (need_[static_cast<int>(Mono::qq)]) M(Mono::qq) = P.qq;
  if (need_[static_cast<int>(Mono::rr)]) M(Mono::rr) = P.rr;
  if (need_[static_cast<int>(Mono::rp)]) M(Mono::rp) = P.pr;
  if (need_[static_cast<int>(Mono::vr)]) M(Mono::vr) = P.vr;
  if (need_[static_cast<int>(Mono::wq)]) M(Mono::wq) = P.wq;
  if (need_[static_cast<int>(Mono::vv)]) M(Mono::vv) = P.vv;
  if (need_[static_cast<int>(Mono::ww)]) M(Mono::ww) = P.ww;
  if (need_[static_cast<int>(Mono::pp)]) M(Mono::pp) = P.pp;
  if (need_[static_cast<int>(Mono::vp)]) M(Mono::vp) = P.vp;
  if (need_[static_cast<int>(Mono::vq)]) M(Mono::vq) = P.vq;
  if (need_[static_cast<int>(Mono::wr)]) M(Mono::wr) = P.wr;
  if (need_[static_cast<int>(Mono::vw)]) M(Mono::vw) = P.vw;
  if (need_[static_cast<int>(Mono::qr)]) M(Mono::qr) = P.qr;
  if (need_[static_cast<int>(Mono::pq)]) M(Mono::pq) = P.pq;
  if (need_[static_cast<int>(Mono::uw)]) M(Mono::uw) = uw;
  if (need_[static_cast<int>(Mono::uq)]) M(Mono::uq) = uq;
  if (need_[static_cast<int>(Mono::uv)]) M(Mono::uv) = P.uv;
  if (need_[static_cast<int>(Mono::ur)]) M(Mono::ur) = P.ur;
  if (need_[static_cast<int>(Mono::up)]) M(Mono::up) = P.up;
  if (need_[static_cast<int>(Mono::wp)]) M(Mono::wp) = P.wp;
  if (need_[static_cast<int>(Mono::uu)]) M(Mono::uu) = uu;
  if (need_[static_cast<int>(Mono::u_absu)]) M(Mono::u_absu) = x_abs_x(u);
  if (passive_) {
    const T au = abs_s(u);
    if (need_[static_cast<int>(Mono::absu_v)]) M(Mono::absu_v) = au * v;
    if (need_[static_cast<int>(Mono::absu_w)]) M(Mono::absu_w) = au * w;
    if (need_[static_cast<int>(Mono::absu_p)]) M(Mono::absu_p) = au * p;
    if (need_[static_cast<int>(Mono::absu_q)]) M(Mono::absu_q) = au * q;
    if (need_[static_cast<int>(Mono::absu_r)]) M(Mono::absu_r) = au * r;
  }
  if (need_[static_cast<int>(Mono::u_absv)]) M(Mono::u_absv) = u * abs_s(v);
  if (need_[static_cast<int>(Mono::u_absw)]) M(Mono::u_absw) = u * abs_s(w);
  if (need_[static_cast<int>(Mono::v_absv)]) M(Mono::v_absv) = x_abs_x(v);
  if (need_[static_cast<int>(Mono::w_absw)]) M(Mono::w_absw) = x_abs_x(w);
  if (need_[static_cast<int>(Mono::p_absp)]) M(Mono::p_absp) = x_abs_x(p);
  if (need_[static_cast<int>(Mono::q_absq)]) M(Mono::q_absq) = x_abs_x(q);
  if (need_[static_cast<int>(Mono::r_absr)]) M(Mono::r_absr) = x_abs_x(r);
  if (need_[static_cast<int>(Mono::v_R)]) M(Mono::v_R) = v * R;
  if (need_[static_cast<int>(Mono::w_R)]) M(Mono::w_R) = w * R;
  if (need_[static_cast<int>(Mono::absw_R)]) M(Mono::absw_R) = abs_s(w) * R;
  if (need_[static_cast<int>(Mono::uu_dr)]) M(Mono::uu_dr) = uu * c.dr;
  if (need_[static_cast<int>(Mono::uu_dss)]) M(Mono::uu_dss) = uu * c.dss;
  if (need_[static_cast<int>(Mono::uu_dsp)]) M(Mono::uu_dsp) = uu * c.dsp;
  if (need_[static_cast<int>(Mono::uu_db)]) M(Mono::uu_db) = uu * c.db;
  if (need_[static_cast<int>(Mono::uu_dr2)]) M(Mono::uu_dr2) = uu * c.dr * c.dr;
  if (need_[static_cast<int>(Mono::uu_dss2)]) M(Mono::uu_dss2) = uu * c.dss * c.dss;
  if (need_[static_cast<int>(Mono::uu_dsp2)]) M(Mono::uu_dsp2) = uu * c.dsp * c.dsp;
  if (need_[static_cast<int>(Mono::uu_db2)]) M(Mono::uu_db2) = uu * c.db * c.db;
  if (need_[static_cast<int>(Mono::uu_ds2)]) M(Mono::uu_ds2) = uu * ds * ds;
  if (need_[static_cast<int>(Mono::uw_dss)]) M(Mono::uw_dss) = uw * c.dss;
  if (need_[static_cast<int>(Mono::uw_dsp)]) M(Mono::uw_dsp) = uw * c.dsp;
  if (need_[static_cast<int>(Mono::uw_db)]) M(Mono::uw_db) = uw * c.db;
  if (need_[static_cast<int>(Mono::uw_ds)]) M(Mono::uw_ds) = uw * ds;
  if (need_[static_cast<int>(Mono::uq_dss)]) M(Mono::uq_dss) = uq * c.dss;
  if (need_[static_cast<int>(Mono::uq_dsp)]) M(Mono::uq_dsp) = uq * c.dsp;
  if (need_[static_cast<int>(Mono::uq_db)]) M(Mono::uq_db) = uq * c.db;
  if (need_[static_cast<int>(Mono::uq_ds)]) M(Mono::uq_ds) = uq * ds;
  if (need_[static_cast<int>(Mono::uv_dr)]) M(Mono::uv_dr) = P.uv * c.dr;
  if (need_[static_cast<int>(Mono::ur_dr)]) M(Mono::ur_dr) = P.ur * c.dr;
  // Crossflow at the control surfaces (§3.1): v_s = v + x_s r, w_s = w − x_s q.
  const double xs = x_stern_;
  const T vs = v + xs * r, ws = w - xs * q;
  M(Mono::vs_absvs) = x_abs_x(vs);
  M(Mono::ws_absws) = x_abs_x(ws);
  if (!need_[static_cast<int>(Mono::k4s)] && !need_[static_cast<int>(Mono::k8s)]) return;
  // Stern-flow roll terms (§3.3 K): zero unless |v_s| or |w_s| > 0.001 (listing guard).
  M(Mono::k4s) = T(0.0);
  M(Mono::k8s) = T(0.0);
  if (std::abs(value_of(vs)) > 0.001 || std::abs(value_of(ws)) > 0.001) {
    using std::atan2;
    using std::sin;
    using std::sqrt;
    const T r2 = vs * vs + ws * ws;
    const T beta_s = atan2(sqrt(r2), u);
    const T phi_s = atan2(ws, -vs);
    const T kbeta = beta_s * beta_s * (uu + r2);
    M(Mono::k4s) = kbeta * sin(4.0 * phi_s);
    M(Mono::k8s) = kbeta * sin(8.0 * phi_s);
  }
}

template <typename T>
void PolynomialTerms<T>::forces(const std::array<T, 6>& nu, const Products<T>& P, const ControlInputs<T>& c,
                                const std::vector<T>& coef, const T& eta_factor, const T& lofrac, const T& upfrac,
                                const RigidBody<T>& body, std::array<T, 6>& fd, std::array<T, 6>& fc) const {
  std::array<T, kMonoCount> mo;
  monomials(nu, P, c, mo);
  auto sum = [&](const std::vector<Active>& cst, const std::vector<Active>& var, std::array<T, 6>& out) {
    for (auto& x : out) x = T(0.0);
    for (const auto& a : cst) out[a.eq] += cval_[a.id] * mo[a.mono];
    for (const auto& a : var) out[a.eq] += coef[a.id] * mo[a.mono];
  };
  std::array<T, 6> d, e;
  sum(hull_const_, hull_var_, d);
  if (!eta_const_.empty() || !eta_var_.empty()) {
    sum(eta_const_, eta_var_, e);
    for (int i = 0; i < 6; ++i) d[i] += e[i] * eta_factor;
  }
  if (arap_) {  // AMBIG-28: the listing's duplicate K4S·(v_s²+w_s²) sin 4φ_s
    const double xs = x_stern_;
    const T vs = nu[1] + xs * nu[5], ws = nu[2] - xs * nu[4];
    const T r2 = vs * vs + ws * ws;
    if (value_of(r2) > 0.0) d[3] += coef[k4s_id_] * 4.0 * vs * ws * (ws * ws - vs * vs) / r2;
  }
  std::array<T, 6> dc;  // control and star terms (passive mode only; empty otherwise)
  const bool has_ctrl =
      !ctrl_const_.empty() || !ctrl_var_.empty() || !eta_ctrl_const_.empty() || !eta_ctrl_var_.empty();
  if (has_ctrl) {
    sum(ctrl_const_, ctrl_var_, dc);
    if (!eta_ctrl_const_.empty() || !eta_ctrl_var_.empty()) {
      sum(eta_ctrl_const_, eta_ctrl_var_, e);
      for (int i = 0; i < 6; ++i) dc[i] += e[i] * eta_factor;
    }
  }
  if (xuabu_ >= 0) fd[0] += coef[xuabu_] * mo[static_cast<int>(Mono::u_absu)];
  const bool pure_revised = value_of(upfrac) == 0.0 && !detail::has_derivative(upfrac);
  if (pure_revised) {  // LOFRAC = 1
    for (int i = 0; i < 6; ++i) fd[i] += d[i];
    if (has_ctrl)
      for (int i = 0; i < 6; ++i) fc[i] += dc[i];
    return;
  }
  std::array<T, 6> z;
  sum(high_const_, high_var_, z);
  // ZRHS4 = K_p|p| p|p|: roll damping is never blended away (the listing uses it in both).
  z[3] += coef[kpabp_] * mo[static_cast<int>(Mono::p_absp)];
  if (passive_) {
    const std::array<T, 6> k = body.kirchhoff(nu);
    for (int i = 0; i < 6; ++i) fd[i] += k[i] + lofrac * (d[i] - k[i]) + upfrac * z[i];
  } else {
    for (int i = 0; i < 6; ++i) fd[i] += lofrac * d[i] + upfrac * z[i];
  }
  if (has_ctrl)
    for (int i = 0; i < 6; ++i) fc[i] += lofrac * dc[i];
}

}  // namespace subsim
