// SPDX-License-Identifier: BSD-3-Clause
// Crossflow and zero speed (spec §4): the constant-C_D strip integral of the Revised model and the
// local-C_D(Re) zero-speed integral, over the hull's stations.
//
// A part of the force model that owns its data: Crossflow is built once per run from the
// constant Vehicle (the stations, their Simpson weights, the zero-speed integral's limits and
// end slivers, each station's Reynolds factor D/ν) and gives the forces of one state,
// templated on the scalar so that double, ceres::Jet and the CVODES right-hand side run the
// same code. Dynamics<T> holds one and blends its two integrals by LOFRAC/UPFRAC (§4.6,
// model/blending.h). tests/model/crossflow_test.cc runs it alone against closed forms.
#pragma once

#include <algorithm>
#include <array>
#include <type_traits>
#include <vector>

#include "model/math.h"
#include "model/table.h"
#include "model/vector_math.h"
#include "model/vehicle.h"

namespace subsim {

class Crossflow {
 public:
  Crossflow() = default;
  explicit Crossflow(const Vehicle& v);  // the vehicle outlives the part (its C_D(Re) table)

  size_t stations() const { return x_.size(); }
  // The zero-speed integral's weight of each station (0 outside [x_t, x_b], spec §4.1).
  const std::vector<double>& zero_speed_weights() const { return zw_; }

  // Forces and moments (X, Y, Z, K, M, N) of the constant-C_D integral at the state's
  // velocities nu = (u, v, w, p, q, r), with the coefficients CDY, CDZ, CDM, CDN of `coef`
  // (0 with CrossflowOption::None, or when `revised` is false: its weight LOFRAC is 0); when
  // `zero` is given, the zero-speed integral's into it, from the same station loop.
  template <typename T>
  std::array<T, 6> forces(const std::array<T, 6>& nu, const std::vector<T>& coef, CrossflowOption option,
                          std::array<T, 6>* zero = nullptr, bool revised = true) const;

 private:
  // The eight station sums (the constant-C_D integral's Y, Z, M, N, then the zero-speed one's)
  // in double, and with Jets.
  std::array<double, 8> sums(double v, double w, double q, double r, bool zero, bool revised) const;
  template <typename T>
  std::array<T, 8> jet_sums(const std::array<T, 6>& nu, bool zero) const;

  const Table1D* cd_of_re_ = nullptr;
  double nu_ = 0, rho_ = 0;
  int cdy_ = -1, cdz_ = -1, cdm_ = -1, cdn_ = -1;
  // Station x, and the constant-C_D integral's weights w·h, w·b, w·x·b, w·x·h, w·x²·b, w·x²·h;
  // the full height and breadth.
  std::vector<double> x_, wh_, wb_, wxb_, wxh_, wxxb_, wxxh_, h_, b_;
  // Zero-speed integral weights over the stations (Simpson inside [x_t, x_b], trapezoid end
  // slivers folded in), each station's mean diameter (b + h)/2, its Reynolds factor D/ν and the
  // weights times h, b, x·b, x·h.
  std::vector<double> zw_, zd_, zre_, zwh_, zwb_, zwxb_, zwxh_;
};

template <typename T>
std::array<T, 6> Crossflow::forces(const std::array<T, 6>& nu, const std::vector<T>& coef, CrossflowOption option,
                                   std::array<T, 6>* zero, bool revised) const {
  std::array<T, 6> out;
  for (auto& x : out) x = T(0.0);
  if (zero)
    for (auto& x : *zero) x = T(0.0);
  if (x_.empty()) return out;
  // Sums: [0..3] the revised integrals (Y, Z, M, N); [4..7] the zero-speed ones.
  std::array<T, 8> S;
  if constexpr (std::is_same_v<T, double>) {
    S = sums(nu[1], nu[2], nu[4], nu[5], zero != nullptr, revised);
  } else {
    S = jet_sums(nu, zero != nullptr);
  }
  const double half_rho = 0.5 * rho_;
  if (option != CrossflowOption::None && revised) {
    out[1] = -half_rho * coef[cdy_] * S[0];
    out[2] = -half_rho * coef[cdz_] * S[1];
    out[4] = half_rho * coef[cdm_] * S[2];
    out[5] = -half_rho * coef[cdn_] * S[3];
  }
  if (zero) {
    (*zero)[1] = -half_rho * S[4];
    (*zero)[2] = -half_rho * S[5];
    (*zero)[4] = half_rho * S[6];
    (*zero)[5] = -half_rho * S[7];
  }
  return out;
}

template <typename T>
std::array<T, 8> Crossflow::jet_sums(const std::array<T, 6>& nu, bool zero) const {
  const T &v = nu[1], &w = nu[2], &q = nu[4], &r = nu[5];
  const Table1D& cdt = *cd_of_re_;
  const double nu_k = nu_;
  std::array<T, 8> S;
  size_t seg = 0;  // C_D(Re) segment, hunted from station to station (Re varies smoothly)
  // The same sums as sums() in double, with their partial derivatives with respect to (v, w, q, r)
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
  for (size_t i0 = 0; i0 < x_.size(); i0 += kBlock) {
    const size_t i1 = std::min(x_.size(), i0 + kBlock);
    for (size_t i = i0; i < i1; ++i) {
      const double vx = v0 + x_[i] * r0, wx = w0 - x_[i] * q0;
      ucb[i - i0] = vx * vx + wx * wx;
    }
    vecmath::sqrt_all(ucb, ucb, i1 - i0);
    vecmath::reciprocal_or_zero(ucb, invb, i1 - i0);
    for (size_t i = i0; i < i1; ++i) {
      const double x = x_[i];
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
      const double h = wh_[i], xh = wxh_[i], xxh = wxxh_[i];
      const double b = wb_[i], xb = wxb_[i], xxb = wxxb_[i];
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
        acc(4, z * h_[i], x, cd * vu, zfv, zfw);
        acc(5, z * b_[i], x, cd * wu, zgv, zgw);
        acc(6, z * x * b_[i], x, cd * wu, zgv, zgw);
        acc(7, z * x * h_[i], x, cd * vu, zfv, zfw);
      }
    }
  }
  for (int k = 0; k < 8; ++k) {
    S[k].a = s[k];
    S[k].v = d[k][0] * v.v + d[k][1] * w.v + d[k][2] * q.v + d[k][3] * r.v;
  }
  return S;
}

}  // namespace subsim
