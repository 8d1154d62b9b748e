// SPDX-License-Identifier: BSD-3-Clause
#include "model/crossflow.h"

#include <algorithm>
#include <cmath>

#include "model/vector_math.h"

namespace subsim {

Crossflow::Crossflow(const Vehicle& v) : cd_of_re_(&v.cd_of_re), nu_(v.constants.nu), rho_(v.constants.rho) {
  cdy_ = term_id_or_die("CDY");
  cdz_ = term_id_or_die("CDZ");
  cdm_ = term_id_or_die("CDM");
  cdn_ = term_id_or_die("CDN");
  for (size_t i = 0; i < v.hull.size(); ++i) {
    const auto& s = v.hull[i];
    const double w = v.simpson_weights[i];
    x_.push_back(s.x);
    wh_.push_back(w * s.h);
    wb_.push_back(w * s.b);
    wxb_.push_back(w * s.x * s.b);
    wxh_.push_back(w * s.x * s.h);
    wxxb_.push_back(w * s.x * s.x * s.b);
    wxxh_.push_back(w * s.x * s.x * s.h);
    h_.push_back(s.h);
    b_.push_back(s.b);
    zd_.push_back(0.5 * (s.b + s.h));
  }
  // Zero-speed integral limits (spec §4.1): aft at the propeller, forward one hull radius aft of
  // the bow (half the full breadth at station NXOFF/2, AMBIG-05).
  zw_.assign(x_.size(), 0.0);
  if (x_.size() >= 2) {
    const size_t n = x_.size();
    const double xa =
        std::max(v.propulsion.kind == PropulsionKind::None ? x_.front() : v.propulsion.x_prop, x_.front());
    const double xb = std::max(std::min(x_.back() - 0.5 * v.hull[n / 2 - (n >= 2 ? 1 : 0)].b, x_.back()), xa);
    size_t ia = 0, ib = n - 1;
    while (ia < n && x_[ia] < xa) ++ia;
    while (ib > 0 && x_[ib] > xb) --ib;
    if (ia <= ib && ia < n) {
      std::vector<double> sub(x_.begin() + ia, x_.begin() + ib + 1);
      const auto w = simpson_weights(sub);
      for (size_t k = 0; k < sub.size(); ++k) zw_[ia + k] += w[k];
      // End slivers by the trapezoid, the integrand interpolated linearly at the limits.
      auto sliver = [&](double xl, size_t inner, size_t outer) {
        const double len = std::abs(x_[inner] - xl);
        if (len <= 0 || inner == outer) return;
        const double f = (xl - x_[outer]) / (x_[inner] - x_[outer]);  // weight of `inner`
        zw_[inner] += 0.5 * len * (1.0 + f);
        zw_[outer] += 0.5 * len * (1.0 - f);
      };
      if (ia > 0) sliver(xa, ia, ia - 1);
      if (ib + 1 < n) sliver(xb, ib, ib + 1);
    }
  }
  for (size_t i = 0; i < x_.size(); ++i) {
    zre_.push_back(zd_[i] / v.constants.nu);  // Re = U_c · D / ν
    zwh_.push_back(zw_[i] * h_[i]);
    zwb_.push_back(zw_[i] * b_[i]);
    zwxb_.push_back(zw_[i] * x_[i] * b_[i]);
    zwxh_.push_back(zw_[i] * x_[i] * h_[i]);
  }
}

// In blocks of stations: first the crossflow speeds, independent square roots in the machine's
// widest vectors (model/vector_math.h: the same correctly rounded values), then each sum in
// station order in a register of its own, so that every sum is formed exactly as a single loop
// over the stations would form it.
std::array<double, 8> Crossflow::sums(double v, double w, double q, double r, bool zero, bool revised) const {
  const Table1D& cdt = *cd_of_re_;
  size_t seg = 0;  // C_D(Re) segment, hunted from station to station (Re varies smoothly)
  constexpr size_t kBlock = 64;
  double ucb[kBlock];
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
  const double *X = x_.data(), *WH = wh_.data(), *WB = wb_.data(), *WXB = wxb_.data(), *WXH = wxh_.data(),
               *ZW = zw_.data(), *ZRE = zre_.data(), *ZWH = zwh_.data(), *ZWB = zwb_.data(), *ZWXB = zwxb_.data(),
               *ZWXH = zwxh_.data();
  for (size_t i0 = 0; i0 < x_.size(); i0 += kBlock) {
    const size_t i1 = std::min(x_.size(), i0 + kBlock);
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
  return {s0, s1, s2, s3, s4, s5, s6, s7};
}

}  // namespace subsim
