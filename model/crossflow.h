// SPDX-License-Identifier: BSD-3-Clause
// Crossflow and zero speed (spec §4): the constant-C_D strip integral of the Revised model, the
// local-C_D(Re) zero-speed integral and the blending of the two by LOFRAC/UPFRAC (§4.6).
//
// Part of the force model: definitions of Dynamics<T> members, included by model/dynamics_impl.h
// (which assembles the parts in Dynamics<T>::body_rhs). Templated on the scalar, so that double,
// ceres::Jet and the CVODES right-hand side run the same code.
#pragma once

#include <algorithm>

#include "model/vector_math.h"

namespace subsim {

// Station weights of both strip integrals (spec §4.1, §4.5), once per run.
template <typename T>
void Dynamics<T>::init_crossflow() {
  const Vehicle& v = *veh_;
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
    const double xa =
        std::max(v.propulsion.kind == PropulsionKind::None ? cx_.front() : v.propulsion.x_prop, cx_.front());
    const double xb = std::max(std::min(cx_.back() - 0.5 * v.hull[n / 2 - (n >= 2 ? 1 : 0)].b, cx_.back()), xa);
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
  if (has_race_ && motor_ != MotorCommand::Speed && (opt_.race_model || with_race_log)) {
    const auto& pr = veh_->propulsion.rihsim;
    T n_c0 = prop.rps;
    if (opt_.c0_steady_at_speed) n_c0 = T(steady_rps(value_of(nu[0])));
    a.race = race_velocities(race_c_, coef_[kfwd_], coef_[krev_], prop.va, pr.diameter, prop.ktt, prop.s_adv, n_c0);
    a.has_race = true;
  }
  return a;
}

template <typename T>
std::array<T, 6> Dynamics<T>::crossflow(const std::array<T, 6>& nu, std::array<T, 6>* zero, bool revised) const {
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
    // In blocks of stations: first the crossflow speeds, independent square roots in the
    // machine's widest vectors (model/vector_math.h: the same correctly rounded values), then each
    // sum in station order in a register of its own, so that every sum is formed exactly as a
    // single loop over the stations would form it.
    constexpr size_t kBlock = 64;
    double ucb[kBlock];
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
    const double *X = cx_.data(), *WH = cwh_.data(), *WB = cwb_.data(), *WXB = cwxb_.data(), *WXH = cwxh_.data(),
                 *ZW = zw_.data(), *ZRE = zre_.data(), *ZWH = zwh_.data(), *ZWB = zwb_.data(), *ZWXB = zwxb_.data(),
                 *ZWXH = zwxh_.data();
    for (size_t i0 = 0; i0 < cx_.size(); i0 += kBlock) {
      const size_t i1 = std::min(cx_.size(), i0 + kBlock);
      for (size_t i = i0; i < i1; ++i) {
        const double vx = v + X[i] * r, wx = w - X[i] * q;
        ucb[i - i0] = vx * vx + wx * wx;
      }
      vecmath::sqrt_all(ucb, ucb, i1 - i0);
      if (revised) {
        for (size_t i = i0; i < i1; ++i) {
          const double vx = v + X[i] * r;  // v(x) = v + x r   (AMBIG-36)
          const double wx = w - X[i] * q;  // w(x) = w − x q
          const double uc = ucb[i - i0];
          const double vu = vx * uc, wu = wx * uc;
          s0 += WH[i] * vu;
          s1 += WB[i] * wu;
          s2 += WXB[i] * wu;
          s3 += WXH[i] * vu;
        }
      }
      if (zero) {  // local C_D at the local crossflow Reynolds number (§4.4)
        for (size_t i = i0; i < i1; ++i) {
          if (ZW[i] == 0.0) continue;
          const double vx = v + X[i] * r, wx = w - X[i] * q;
          const double uc = ucb[i - i0];
          const double vu = vx * uc, wu = wx * uc;
          const double re = uc * ZRE[i];
          double unused;
          seg = cdt.segment_from(re, seg);
          const double cd = cdt.value_in(re, seg, &unused);
          const double cvu = cd * vu, cwu = cd * wu;
          s4 += ZWH[i] * cvu;
          s5 += ZWB[i] * cwu;
          s6 += ZWXB[i] * cwu;
          s7 += ZWXH[i] * cvu;
        }
      }
    }
    S = {s0, s1, s2, s3, s4, s5, s6, s7};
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
    constexpr size_t kBlock = 64;  // speeds and their reciprocals in blocks, as in the double path
    double ucb[kBlock], invb[kBlock];
    for (size_t i0 = 0; i0 < cx_.size(); i0 += kBlock) {
      const size_t i1 = std::min(cx_.size(), i0 + kBlock);
      for (size_t i = i0; i < i1; ++i) {
        const double vx = v0 + cx_[i] * r0, wx = w0 - cx_[i] * q0;
        ucb[i - i0] = vx * vx + wx * wx;
      }
      vecmath::sqrt_all(ucb, ucb, i1 - i0);
      vecmath::reciprocal_or_zero(ucb, invb, i1 - i0);
      for (size_t i = i0; i < i1; ++i) {
        const double x = cx_[i];
        const double vx = v0 + x * r0, wx = w0 - x * q0;
        const double uc = ucb[i - i0];
        double fv = 0, fw = 0, gw = 0;
        if (uc > 0.0) {
          const double inv = invb[i - i0];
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

}  // namespace subsim
