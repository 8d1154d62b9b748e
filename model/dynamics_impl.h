// Template definitions of Dynamics<T>; included by dynamics.h. Dynamics<double> is
// instantiated once in dynamics.cc.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace subsim {

namespace detail {
// True if a coefficient carries a derivative (a Jet with a nonzero dual part).
template <typename T>
bool has_derivative(const T& x) {
  if constexpr (std::is_same_v<T, double>) {
    return false;
  } else {
    return !x.v.isZero();
  }
}
}  // namespace detail

template <typename T>
Dynamics<T>::Dynamics(const Vehicle& v, const ModelOptions& opt, std::vector<T> coef,
                      MotorCommand motor)
    : veh_(&v), opt_(opt), coef_(std::move(coef)), motor_(motor), mass_(v.mass()) {
  if (static_cast<int>(coef_.size()) != term_count())
    throw std::logic_error("Dynamics: coefficient vector has the wrong size");
  const auto& tab = term_table();
  auto C = [&](const char* n) { return coef_[term_id_or_die(n)]; };
  const double m = mass_, xg = v.cg[0], yg = v.cg[1], zg = v.cg[2];
  // Mass matrix A of spec §2.2 (rigid body plus added mass; not symmetric in general).
  a_.setZero();
  a_(0, 0) = T(m) - C("XUDOT");
  a_(0, 4) = T(m * zg);
  a_(0, 5) = T(-m * yg);
  a_(1, 1) = T(m) - C("YVDOT");
  a_(1, 3) = T(-m * zg) - C("YPDOT");
  a_(1, 5) = T(m * xg) - C("YRDOT");
  a_(2, 2) = T(m) - C("ZWDOT");
  a_(2, 3) = T(m * yg);
  a_(2, 4) = T(-m * xg) - C("ZQDOT");
  a_(3, 1) = T(-m * zg) - C("KVDOT");
  a_(3, 2) = T(m * yg);
  a_(3, 3) = T(v.ixx) - C("KPDOT");
  a_(3, 4) = T(-v.ixy);
  a_(3, 5) = T(-v.ixz) - C("KRDOT");
  a_(4, 0) = T(m * zg);
  a_(4, 2) = T(-m * xg) - C("MWDOT");
  a_(4, 3) = T(-v.ixy);
  a_(4, 4) = T(v.iyy) - C("MQDOT");
  a_(4, 5) = T(-v.iyz);
  a_(5, 0) = T(-m * yg);
  a_(5, 1) = T(m * xg) - C("NVDOT");
  a_(5, 3) = T(-v.ixz) - C("NPDOT");
  a_(5, 4) = T(-v.iyz);
  a_(5, 5) = T(v.izz) - C("NRDOT");
  ainv_ = a_.inverse();  // once per run (AINV)
  ainv_const_ = true;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      ainvd_(i, j) = value_of(ainv_(i, j));
      ainv_const_ = ainv_const_ && !detail::has_derivative(ainv_(i, j));
    }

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
    race_c_.racet3 = (g.rudder_in_race_top + g.rudder_in_race_bottom) /
                     (g.rudder_area_top + g.rudder_area_bottom);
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
    throw std::invalid_argument(
        v.file + ": the propeller-race model needs rihsim propulsion (K_T curves) and a race: "
                 "section; for the zero-speed crossflow alone set options.race_model: off");
  if (opt_.race_model && motor == MotorCommand::Speed)
    throw std::invalid_argument(
        "the propeller-race model cannot run with the command-speed propulsion (PROPOPT 4 "
        "computes no rpm and no race; spec AMBIG-26)");
  k4s_id_ = term_id_or_die("K4S");
  ki_id_ = term_id_or_die("KI");
  vortex_on_ = opt_.vortex_mode != VortexMode::Off && v.sail.present;
  cdy_ = term_id_or_die("CDY");
  cdz_ = term_id_or_die("CDZ");
  cdm_ = term_id_or_die("CDM");
  cdn_ = term_id_or_die("CDN");
  for (size_t i = 0; i < v.hull.size(); ++i) {
    const auto& s = v.hull[i];
    const double w = v.simpson_weights[i];
    cx_.push_back(s.x);
    cwh_.push_back(w * s.h);
    cwb_.push_back(w * s.b);
    cwxb_.push_back(w * s.x * s.b);
    cwxh_.push_back(w * s.x * s.h);
    cwxxb_.push_back(w * s.x * s.x * s.b);
    cwxxh_.push_back(w * s.x * s.x * s.h);
    ch_.push_back(s.h);
    cb_.push_back(s.b);
    zd_.push_back(0.5 * (s.b + s.h));
  }
  // Zero-speed integral limits (spec §4.1): aft at the propeller, forward one hull radius aft of
  // the bow (half the full breadth at station NXOFF/2, AMBIG-05).
  zw_.assign(cx_.size(), 0.0);
  if (cx_.size() >= 2) {
    const size_t n = cx_.size();
    const double xa = std::max(v.propulsion.kind == PropulsionKind::None ? cx_.front()
                                                                         : v.propulsion.x_prop,
                               cx_.front());
    const double xb = std::max(std::min(cx_.back() - 0.5 * v.hull[n / 2 - (n >= 2 ? 1 : 0)].b,
                                        cx_.back()),
                               xa);
    size_t ia = 0, ib = n - 1;
    while (ia < n && cx_[ia] < xa) ++ia;
    while (ib > 0 && cx_[ib] > xb) --ib;
    if (ia <= ib && ia < n) {
      std::vector<double> sub(cx_.begin() + ia, cx_.begin() + ib + 1);
      const auto w = simpson_weights(sub);
      for (size_t k = 0; k < sub.size(); ++k) zw_[ia + k] += w[k];
      // End slivers by the trapezoid, the integrand interpolated linearly at the limits.
      auto sliver = [&](double xl, size_t inner, size_t outer) {
        const double len = std::abs(cx_[inner] - xl);
        if (len <= 0 || inner == outer) return;
        const double f = (xl - cx_[outer]) / (cx_[inner] - cx_[outer]);  // weight of `inner`
        zw_[inner] += 0.5 * len * (1.0 + f);
        zw_[outer] += 0.5 * len * (1.0 - f);
      };
      if (ia > 0) sliver(xa, ia, ia - 1);
      if (ib + 1 < n) sliver(xb, ib, ib + 1);
    }
  }
  for (size_t i = 0; i < cx_.size(); ++i) {
    zre_.push_back(zd_[i] / v.constants.nu);  // Re = U_c · D / ν
    zwh_.push_back(zw_[i] * ch_[i]);
    zwb_.push_back(zw_[i] * cb_[i]);
    zwxb_.push_back(zw_[i] * cx_[i] * cb_[i]);
    zwxh_.push_back(zw_[i] * cx_[i] * ch_[i]);
  }
}

// §2.3: rigid-body terms moved to the right-hand side. The full set keeps y_G and the products
// of inertia; the listing subset (full_rigid_body = false) drops them and −(I_z−I_y)qr in K.
template <typename T>
void Dynamics<T>::rigid_body(const Products<T>& P, std::array<T, 6>& f) const {
  const Vehicle& vh = *veh_;
  const double m = mass_, xg = vh.cg[0], zg = vh.cg[2];
  const double ix = vh.ixx, iy = vh.iyy, iz = vh.izz;
  const T ur_wp = P.ur - P.wp, wq_vr = P.wq - P.vr, vp_uq = P.vp - P.uq;
  f[0] = -m * (wq_vr - xg * (P.qq + P.rr) + zg * P.pr);
  f[1] = -m * (ur_wp + xg * P.pq + zg * P.qr);
  f[2] = -m * (vp_uq + xg * P.pr - zg * (P.pp + P.qq));
  f[3] = (m * zg) * ur_wp;
  f[4] = (iz - ix) * P.pr + m * (-zg * wq_vr + xg * vp_uq);
  f[5] = (ix - iy) * P.pq - (m * xg) * ur_wp;
  if (!opt_.full_rigid_body) return;
  const double yg = vh.cg[1], ixy = vh.ixy, iyz = vh.iyz, izx = vh.ixz;
  f[0] += (-m * yg) * P.pq;
  f[1] += (m * yg) * (P.rr + P.pp);
  f[2] += (-m * yg) * P.qr;
  f[3] += -(iz - iy) * P.qr - ((P.rr - P.qq) * iyz - P.pq * izx + P.pr * ixy) -
          (m * yg) * vp_uq;
  f[4] += -((P.pp - P.rr) * izx - P.qr * ixy + P.pq * iyz);
  f[5] += -((P.qq - P.pp) * ixy - P.pr * iyz + P.qr * izx) + (m * yg) * wq_vr;
}

// §2.4: hydrostatics, with the gravity direction gb = (−sθ, cθ sφ, cθ cφ) in body axes.
template <typename T>
void Dynamics<T>::hydrostatics(const std::array<T, 3>& gb, const BuoyancyState& b,
                               std::array<T, 6>& f) const {
  const Vehicle& v = *veh_;
  const double wmb = v.weight - b.b;
  const double ax = v.cg[0] * v.weight - b.moment[0];
  const double ay = v.cg[1] * v.weight - b.moment[1];
  const double az = v.cg[2] * v.weight - b.moment[2];
  f[0] += wmb * gb[0];
  f[1] += wmb * gb[1];
  f[2] += wmb * gb[2];
  f[3] += ay * gb[2] - az * gb[1];  // (r_G W − Σ r_B B) × gb
  f[4] += az * gb[0] - ax * gb[2];
  f[5] += ax * gb[1] - ay * gb[0];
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

// §7: effective angles and the race EOM (listing form, with the AMBIG-03/04 fixes and the σ
// signs of AMBIG-17).
template <typename T>
void Dynamics<T>::race_forces(const std::array<T, 6>& nu, const ControlInputs<T>& c,
                              const RaceOut<T>& rc, std::array<T, 6>& f,
                              EffectiveAngles<T>* eff_out) const {
  const T &v = nu[1], &w = nu[2], &q = nu[4], &r = nu[5];
  const double xs = veh_->x_stern;
  const T vs = v + xs * r, ws = w - xs * q;
  const bool pr = opt_.eff_angle_principal;
  EffectiveAngles<T> e;
  const T &la = coef_[delim_], &lr = coef_[delimr_];
  e.dre = effective_angle(c.dr, vs, rc.cr, sigma_r_, pr, la, lr);
  e.dsse = effective_angle(c.dss, ws, rc.cs, sigma_s_, pr, la, lr);
  e.dspe = effective_angle(c.dsp, ws, rc.cs, sigma_s_, pr, la, lr);
  if (eff_out) *eff_out = e;
  if (!opt_.race_model) return;  // REVISED: logged, not applied (§3.5)
  const T cr2 = rc.cr * rc.cr, cs2 = rc.cs * rc.cs;
  const bool rev_r = opt_.reversed_cubic && value_of(rc.cr) <= 0.0;
  const bool rev_s = opt_.reversed_cubic && value_of(rc.cs) <= 0.0;
  const auto& C = coef_;
  // Rudders: (c_r − c_r0)(−v − x_s r) + δr c_r², the cubic on δ_re.
  const T rud = sigma_r_ * (rc.cr - rc.cr0) * (-v - xs * r);
  const T dre3 = e.dre * e.dre * e.dre * cr2;
  f[1] += C[ydre_] * (rud + c.dr * cr2) + C[rev_r ? ydre3r_ : ydre3_] * dre3;
  f[5] += C[ndre_] * (rud + c.dr * cr2) + C[rev_r ? ndre3r_ : ndre3_] * dre3;
  f[3] += C[kdre_] * (rud + c.dr * cr2) + C[kdre3_] * dre3;
  // Stern planes: (c_s − c_s0)(x_s q − w) + δ c_s², the cubic on δ_se.
  const T pl = sigma_s_ * (rc.cs - rc.cs0) * (xs * q - w);
  const T ss3 = e.dsse * e.dsse * e.dsse * cs2, sp3 = e.dspe * e.dspe * e.dspe * cs2;
  const T ss = pl + c.dss * cs2, sp = pl + c.dsp * cs2;
  f[2] += C[zdsse_] * ss + C[zdspe_] * sp + C[rev_s ? zdsse3r_ : zdsse3_] * ss3 +
          C[rev_s ? zdspe3r_ : zdspe3_] * sp3;
  f[4] += C[mdsse_] * ss + C[mdspe_] * sp + C[rev_s ? mdsse3r_ : mdsse3_] * ss3 +
          C[rev_s ? mdspe3r_ : mdspe3_] * sp3;
  f[3] += C[kdsse_] * ss + C[kdspe_] * sp + C[rev_s ? kdsse3r_ : kdsse3_] * ss3 +
          C[rev_s ? kdspe3r_ : kdspe3_] * sp3;
  // Control-surface drag.
  f[0] += C[xdre2_] * e.dre * e.dre * cr2 +
          (C[xdsse2_] * e.dsse * e.dsse + C[xdspe2_] * e.dspe * e.dspe) * cs2;
}

// §4.6 blending, §4.3/§4.4 crossflow, §6 race: the hydrodynamic state of one evaluation.
template <typename T>
Aero<T> Dynamics<T>::aero(const std::array<T, 6>& nu, const PropulsionOut<T>& prop,
                          bool with_race_log) const {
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
  if (has_race_ && motor_ != MotorCommand::Speed && (opt_.race_model || with_race_log)) {
    const auto& pr = veh_->propulsion.rihsim;
    T n_c0 = prop.rps;
    if (opt_.c0_steady_at_speed) n_c0 = T(steady_rps(value_of(nu[0])));
    a.race = race_velocities(race_c_, coef_[kfwd_], coef_[krev_], prop.va, pr.diameter, prop.ktt,
                             prop.s_adv, n_c0);
    a.has_race = true;
  }
  return a;
}

template <typename T>
std::pair<T, T> Dynamics<T>::race_indices(const std::array<T, 6>& nu,
                                          const RaceOut<T>& rc) const {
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

template <typename T>
std::array<T, 6> Dynamics<T>::crossflow(const std::array<T, 6>& nu, std::array<T, 6>* zero,
                                        bool revised) const {
  std::array<T, 6> out;
  for (auto& x : out) x = T(0.0);
  if (zero)
    for (auto& x : *zero) x = T(0.0);
  if (cx_.empty()) return out;
  const T &v = nu[1], &w = nu[2], &q = nu[4], &r = nu[5];
  const Table1D& cdt = veh_->cd_of_re;
  const double nu_k = veh_->constants.nu;
  // Sums: [0..3] the revised integrals (Y, Z, M, N); [4..7] the zero-speed ones.
  std::array<T, 8> S;
  for (auto& x : S) x = T(0.0);
  size_t seg = 0;  // C_D(Re) segment, hunted from station to station (Re varies smoothly)
  if constexpr (std::is_same_v<T, double>) {
    for (size_t i = 0; i < cx_.size(); ++i) {
      const double vx = v + cx_[i] * r;  // v(x) = v + x r   (AMBIG-36)
      const double wx = w - cx_[i] * q;  // w(x) = w − x q
      const double uc = std::sqrt(vx * vx + wx * wx);
      const double vu = vx * uc, wu = wx * uc;
      if (revised) {
        S[0] += cwh_[i] * vu;
        S[1] += cwb_[i] * wu;
        S[2] += cwxb_[i] * wu;
        S[3] += cwxh_[i] * vu;
      }
      if (zero && zw_[i] != 0.0) {  // local C_D at the local crossflow Reynolds number (§4.4)
        const double re = uc * zre_[i];
        double unused;
        seg = cdt.segment_from(re, seg);
        const double cd = cdt.value_in(re, seg, &unused);
        const double cvu = cd * vu, cwu = cd * wu;
        S[4] += zwh_[i] * cvu;
        S[5] += zwb_[i] * cwu;
        S[6] += zwxb_[i] * cwu;
        S[7] += zwxh_[i] * cvu;
      }
    }
  } else {
    // The same sums in double, with their partial derivatives with respect to (v, w, q, r)
    // accumulated alongside (forward mode by hand): the station loop then costs no Jet
    // arithmetic. With F = vx·Uc, G = wx·Uc: dF/dvx = Uc + vx²/Uc, dF/dwx = dG/dvx = vx·wx/Uc,
    // dG/dwx = Uc + wx²/Uc, all 0 at Uc = 0 (the limits of these C1 functions). The zero-speed
    // sums add C_D(Re)'s slope: d(C_D F)/dvx = C_D dF/dvx + C_D'·(D/ν)·vx², and so on.
    const double v0 = v.a, w0 = w.a, q0 = q.a, r0 = r.a;
    double s[8] = {};
    double d[8][4] = {};  // partials in the order (v, w, q, r)
    auto acc = [&](int k, double c, double x, double val, double pv, double pw) {
      s[k] += c * val;
      d[k][0] += c * pv;
      d[k][1] += c * pw;
      d[k][2] -= c * x * pw;  // dwx/dq = −x
      d[k][3] += c * x * pv;  // dvx/dr = x
    };
    for (size_t i = 0; i < cx_.size(); ++i) {
      const double x = cx_[i];
      const double vx = v0 + x * r0, wx = w0 - x * q0;
      const double uc = std::sqrt(vx * vx + wx * wx);
      double fv = 0, fw = 0, gw = 0;
      if (uc > 0.0) {
        const double inv = 1.0 / uc;
        fv = uc + vx * vx * inv;
        fw = vx * wx * inv;
        gw = uc + wx * wx * inv;
      }
      const double vu = vx * uc, wu = wx * uc;
      // The revised sums, unrolled (c·x·x weights precomputed): sy, sz, sm, sn.
      const double h = cwh_[i], xh = cwxh_[i], xxh = cwxxh_[i];
      const double b = cwb_[i], xb = cwxb_[i], xxb = cwxxb_[i];
      s[0] += h * vu, d[0][0] += h * fv, d[0][1] += h * fw, d[0][2] -= xh * fw, d[0][3] += xh * fv;
      s[1] += b * wu, d[1][0] += b * fw, d[1][1] += b * gw, d[1][2] -= xb * gw, d[1][3] += xb * fw;
      s[2] += xb * wu, d[2][0] += xb * fw, d[2][1] += xb * gw, d[2][2] -= xxb * gw, d[2][3] += xxb * fw;
      s[3] += xh * vu, d[3][0] += xh * fv, d[3][1] += xh * fw, d[3][2] -= xxh * fw, d[3][3] += xxh * fv;
      if (zero && zw_[i] != 0.0) {
        const double re = uc * zd_[i] / nu_k;
        double slope;
        seg = cdt.segment_from(re, seg);
        const double cd = cdt.value_in(re, seg, &slope), dcd = slope * zd_[i] / nu_k;  // dC_D/dUc
        // d(C_D F)/dvx = C_D fv + F dC_D/dUc · vx/Uc = C_D fv + dcd·vx², etc.
        const double zfv = cd * fv + dcd * vx * vx, zfw = cd * fw + dcd * vx * wx;
        const double zgv = cd * fw + dcd * wx * vx, zgw = cd * gw + dcd * wx * wx;
        const double z = zw_[i];
        acc(4, z * ch_[i], x, cd * vu, zfv, zfw);
        acc(5, z * cb_[i], x, cd * wu, zgv, zgw);
        acc(6, z * x * cb_[i], x, cd * wu, zgv, zgw);
        acc(7, z * x * ch_[i], x, cd * vu, zfv, zfw);
      }
    }
    for (int k = 0; k < 8; ++k) {
      S[k].a = s[k];
      S[k].v = d[k][0] * v.v + d[k][1] * w.v + d[k][2] * q.v + d[k][3] * r.v;
    }
  }
  const double half_rho = 0.5 * veh_->constants.rho;
  if (opt_.crosopt != CrossflowOption::None && revised) {
    out[1] = -half_rho * coef_[cdy_] * S[0];
    out[2] = -half_rho * coef_[cdz_] * S[1];
    out[4] = half_rho * coef_[cdm_] * S[2];
    out[5] = -half_rho * coef_[cdn_] * S[3];
  }
  if (zero) {
    (*zero)[1] = -half_rho * S[4];
    (*zero)[2] = -half_rho * S[5];
    (*zero)[4] = half_rho * S[6];
    (*zero)[5] = -half_rho * S[7];
  }
  return out;
}

// §5.4: RIHSIM propulsion, evaluated from the given state (consistent mode: every stage).
template <typename T>
PropulsionOut<T> Dynamics<T>::prop_rihsim(const std::array<T, 6>& nu, const T& rps_state,
                                          const T& command) const {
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
  if (value_of(u) > 0.01 && (pr.wake_beta != 0.0 || pr.thrust_beta != 0.0))
    sin_bp = sin(atan2_s(hypot_s(vp, wp), u));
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
    if (opt_.jb_rule == JbRule::Signed) {
      const T jbs = sign_of(va) * jb;
      ct = pr.ktt(jbs), cq = pr.kqq(jbs);
    } else if (opt_.jb_rule == JbRule::Slime || value_of(va) >= 0.0) {
      ct = pr.ktt(jb), cq = pr.kqq(jb);
    } else {
      const T ct_m = -pr.ktt(T(-jb)), cq_m = -pr.kqq(T(-jb));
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
    o.rps_dot = (pr.shaft_efficiency * motor_torque(command, n) - o.qprop) /
                (2.0 * kPi * pr.shaft_inertia);
  // η = ±u_c/u with u_c the steady speed at |rpm| (AMBIG-18); 0 for |u| <= 0.01.
  const T rpm = 60.0 * n;
  if (std::abs(value_of(u)) > 0.01 && !pr.speed_of_rpm.empty()) {
    const T uc = pr.speed_of_rpm(abs_s(rpm)) * knot;
    const double sgn = opt_.eta_rule == EtaRule::Signed ? sign_of(rpm) : 1.0;
    o.eta = sgn * uc / u;
  }
  o.eta_factor = o.eta - 1.0;
  return o;
}

template <typename T>
T Dynamics<T>::motor_torque(const T& command, const T& n) const {
  if (motor_ != MotorCommand::Power) return command;
  // Q = P/(2π n); guard n = 0 (AMBIG-41) with a floor of 1 rpm.
  const double nmin = 1.0 / 60.0;
  const T nn = std::abs(value_of(n)) < nmin ? T(sign_of(n) * nmin) : n;
  return command * veh_->constants.power_unit / (2.0 * kPi * nn);
}

template <typename T>
PropulsionOut<T> Dynamics<T>::propulsion(const std::array<T, 6>& nu, const T& rps_state,
                                         const T& command) const {
  using std::log10;
  using std::sqrt;
  const Vehicle& veh = *veh_;
  const T& u = nu[0];
  PropulsionOut<T> o;
  switch (veh.propulsion.kind) {
    case PropulsionKind::None:
      return o;
    case PropulsionKind::Rihsim: {
      if (motor_ != MotorCommand::Speed) return prop_rihsim(nu, rps_state, command);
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
      o.fxp = r2 * ((pr.fxp_a[i] + dx) * u * u + pr.fxp_b[i] * cf * u * uc +
                    pr.fxp_c[i] * cf * cf * uc * uc);
      o.thrust = o.fxp;
      o.eta_factor = opt_.eta_c_factor ? T(cf * o.eta - 1.0) : T(o.eta - 1.0);  // AMBIG-19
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

template <typename T>
void Dynamics<T>::body_rhs(const std::array<T, 6>& nu, const std::array<T, 3>& gb,
                           const ControlInputs<T>& c, const BuoyancyState& b,
                           const PropulsionOut<T>& prop, const Aero<T>& aero,
                           std::array<T, 6>& rhs, const VortexOut<T>* vort,
                           EffectiveAngles<T>* eff_out) const {
  const Products<T> P(nu);
  rigid_body(P, rhs);
  hydrostatics(gb, b, rhs);
  rhs[0] += prop.fxp;
  rhs[3] += opt_.prop_torque_sign * prop.qprop;  // AMBIG-29
  for (int i = 0; i < 6; ++i) rhs[i] += aero.cross[i];
  polynomial(nu, P, c, prop.eta_factor, aero.lofrac, aero.upfrac, rhs);
  if (aero.has_race && (opt_.race_model || eff_out)) race_forces(nu, c, aero.race, rhs, eff_out);
  if (vort) {  // VORT in BRHS, K_i (u) v_FW(t − τ_T) in DRHS4 (AMBIG-27)
    for (int i = 0; i < 6; ++i) rhs[i] += vort->force[i];
    rhs[3] += coef_[ki_id_] * (opt_.ki_times_u ? T(nu[0] * vort->vattail) : vort->vattail);
  }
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
  if (std::abs(value_of(v)) > 1e-21 && value_of(f.speed) > 0.01)
    f.beta = asin(clamp_s(T(-v / f.speed), -1.0, 1.0));
  return f;
}

template <typename T>
double Dynamics<T>::beta_abs(const std::array<T, 6>& nu) const {
  return std::abs(value_of(flow_angles(nu).beta));
}

template <typename T>
void Dynamics<T>::accelerations(const std::array<T, 6>& rhs, std::array<T, 6>& acc) const {
  if (ainv_const_) {  // no added mass is free: a double inverse (scalar-times-Jet products)
    for (int i = 0; i < 6; ++i) {
      T s = ainvd_(i, 0) * rhs[0];
      for (int j = 1; j < 6; ++j) s += ainvd_(i, j) * rhs[j];
      acc[i] = s;
    }
    return;
  }
  for (int i = 0; i < 6; ++i) {
    T s = ainv_(i, 0) * rhs[0];
    for (int j = 1; j < 6; ++j) s += ainv_(i, j) * rhs[j];
    acc[i] = s;
  }
}

template <typename T>
void Dynamics<T>::diagnostics_common(const std::array<T, 6>& nu, Diagnostics<T>& d) const {
  const FlowAngles<T> f = flow_angles(nu);
  d.speed = f.speed, d.alpha = f.alpha, d.beta = f.beta;
}

template <typename T>
void Dynamics<T>::derivative(const T& t, const State<T>& x, const ControlInputs<T>& c,
                             const BuoyancyState& b, State<T>& dx, Diagnostics<T>* diag,
                             const VortexHistory<T>* vortex) const {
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
  if (use_vortex)
    vort = vortex_consistent(veh_->sail, opt_.vortex_mode, nu, value_of(x[kDist]), beta_abs(nu), *vortex);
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

template <typename T>
double Dynamics<T>::steady_rps(double u) const {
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
