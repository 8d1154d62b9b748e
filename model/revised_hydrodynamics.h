// Revised hydrodynamics (spec §3.3, §3.4): the Revised Standard / 2510 polynomial DRHS and the
// zero-speed fin terms ZRHS, from one table of active terms and the monomials they need.
//
// Part of the force model: definitions of Dynamics<T> members, included by model/dynamics_impl.h
// (which assembles the parts in Dynamics<T>::body_rhs). Templated on the scalar, so that double,
// ceres::Jet and the CVODES right-hand side run the same code.
#pragma once

#include <string_view>

namespace subsim {

// The active terms of the polynomial and the monomials they need (spec §3.3, §3.5).
template <typename T>
void Dynamics<T>::init_polynomial() {
  const auto& tab = term_table();
  // Terms whose coefficient is constant for this run (no derivative) are summed with a double
  // coefficient (a scalar-times-Jet product); only the free coefficients multiply as Jets.
  // With the race model on (spec §3.5), the race EOM replaces the η terms, the linear control
  // terms and the control-surface drag of the Revised EOM.
  auto replaced_by_race = [](std::string_view n) {
    for (const char* r : {"YDR", "ZDSS", "ZDSP", "KDR", "KDSS", "KDSP", "MDSS", "MDSP", "NDR",
                          "XDRDR", "XDSSDSS", "XDSPDSP"})
      if (n == r) return true;
    return false;
  };
  for (int i = 0; i < term_count(); ++i) {
    const auto& t = tab[i];
    const bool var = detail::has_derivative(coef_[i]);
    cval_.push_back(value_of(coef_[i]));
    if (t.mono == Mono::special || (!var && cval_.back() == 0.0)) continue;
    if (opt_.race_model && (t.group == Group::Eta || replaced_by_race(t.name))) continue;
    const Active a{static_cast<int>(t.eq), static_cast<int>(t.mono), i};
    if (t.group == Group::Hull) (var ? hull_var_ : hull_const_).push_back(a);
    if (t.group == Group::Eta) (var ? eta_var_ : eta_const_).push_back(a);
    if (t.group == Group::HighAngle) (var ? high_var_ : high_const_).push_back(a);
    if (t.group == Group::Hull || t.group == Group::Eta || t.group == Group::HighAngle)
      need_[static_cast<int>(t.mono)] = true;
  }
  need_[static_cast<int>(Mono::p_absp)] = true;  // KPABP also enters ZRHS4
}

template <typename T>
void Dynamics<T>::monomials(const std::array<T, 6>& nu, const Products<T>& P,
                            const ControlInputs<T>& c, std::array<T, kMonoCount>& mo) const {
  const T &u = nu[0], &v = nu[1], &w = nu[2], &p = nu[3], &q = nu[4], &r = nu[5];
  // Only the monomials that some active term uses are formed (the others stay unset).
  auto M = [&](Mono k) -> T& { return mo[static_cast<int>(k)]; };
  const T &uu = P.uu, &uw = P.uw, &uq = P.uq;
  const T ds = 0.5 * (c.dss + c.dsp);  // mean stern-plane angle
  const bool need_r = need_[static_cast<int>(Mono::v_R)] || need_[static_cast<int>(Mono::w_R)] ||
                      need_[static_cast<int>(Mono::absw_R)];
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
  const double xs = veh_->x_stern;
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

// §3.3: DRHS, the Revised Standard / 2510 polynomial (η terms carry eta_factor), weighted by
// LOFRAC; §3.4: ZRHS, the zero-speed fin crossflow drag and K_p|p| p|p|, weighted by UPFRAC.
template <typename T>
void Dynamics<T>::polynomial(const std::array<T, 6>& nu, const Products<T>& P,
                             const ControlInputs<T>& c, const T& eta_factor, const T& lofrac,
                             const T& upfrac, std::array<T, 6>& f) const {
  std::array<T, kMonoCount> mo;
  monomials(nu, P, c, mo);
  std::array<T, 6> d;
  for (auto& x : d) x = T(0.0);
  for (const auto& a : hull_const_) d[a.eq] += cval_[a.id] * mo[a.mono];
  for (const auto& a : hull_var_) d[a.eq] += coef_[a.id] * mo[a.mono];
  if (!eta_const_.empty() || !eta_var_.empty()) {
    std::array<T, 6> e;
    for (auto& x : e) x = T(0.0);
    for (const auto& a : eta_const_) e[a.eq] += cval_[a.id] * mo[a.mono];
    for (const auto& a : eta_var_) e[a.eq] += coef_[a.id] * mo[a.mono];
    for (int i = 0; i < 6; ++i) d[i] += e[i] * eta_factor;
  }
  if (opt_.arap_roll_term) {  // AMBIG-28: the listing's duplicate K4S·(v_s²+w_s²) sin 4φ_s
    const double xs = veh_->x_stern;
    const T vs = nu[1] + xs * nu[5], ws = nu[2] - xs * nu[4];
    const T r2 = vs * vs + ws * ws;
    if (value_of(r2) > 0.0) d[3] += coef_[k4s_id_] * 4.0 * vs * ws * (ws * ws - vs * vs) / r2;
  }
  const bool pure_revised = value_of(upfrac) == 0.0 && !detail::has_derivative(upfrac);
  if (pure_revised) {
    for (int i = 0; i < 6; ++i) f[i] += d[i];  // LOFRAC = 1
    return;
  }
  std::array<T, 6> z;
  for (auto& x : z) x = T(0.0);
  for (const auto& a : high_const_) z[a.eq] += cval_[a.id] * mo[a.mono];
  for (const auto& a : high_var_) z[a.eq] += coef_[a.id] * mo[a.mono];
  // ZRHS4 = K_p|p| p|p|: roll damping is never blended away (the listing uses it in both).
  z[3] += coef_[kpabp_] * mo[static_cast<int>(Mono::p_absp)];
  for (int i = 0; i < 6; ++i) f[i] += lofrac * d[i] + upfrac * z[i];
}

}  // namespace subsim
