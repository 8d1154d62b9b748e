// SPDX-License-Identifier: BSD-3-Clause
// Sail trailing-vortex model (spec §8), off by default.
//
// Vorticity proportional to the sail crossflow v_FW = v + x_FW r − z_FW p is shed at the sail
// and stays fixed in the fluid; the hull station at x sees what was shed when the sail was
// there, i.e. a distance x_FW − x of travel ago. Feldman's integrals (spec §3.2) then read
//   Y = −CL ∫ w(x) v̄_FW dx,  Z = +CL ∫ v(x) v̄_FW dx,  K = −Y z_HCL,
//   M = −CL ∫ x v(x) v̄_FW dx,  N = −CL ∫ x w(x) v̄_FW dx,   from x_stop to x_FW,
// with CL = (ρ/2) l C̄_L, and the roll term K_i u v_25(delayed to the tail) (AMBIG-27).
//
// Two implementations of the delay, one per mode (spec §13):
// - VortexHistory (consistent mode): the shed velocity is a function of the distance travelled
//   s(t) = ∫u dt (a state); samples are stored at every accepted step and the delayed value is
//   interpolated in s, the newest point being the stage state itself. Before t = 0 the motion is
//   taken as steady (the initial v_FW). The x integral uses Simpson's rule on a fixed grid.
// - VortexDelayLine (listing mode): the program's per-step circular buffers of ISIZE = 500,
//   rectangular summation aft from the sail, the end correction and peel-off as printed, with
//   the recommended fixes of AMBIG-31 unless `vortex_listing_quirks` is set.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "model/math.h"
#include "model/vehicle.h"

namespace subsim {

template <typename T>
struct VortexOut {
  std::array<T, 6> force{};  // VORT(1..6)
  T vattail{0.0};            // delayed sail-quarter-chord velocity at the tail (for K_i)
  VortexOut() {
    for (auto& f : force) f = T(0.0);
  }
};

namespace detail {
// Distance at which the integration ends (spec §8): x_vend, or the peel-off position when
// |β| exceeds β_st.
inline double vortex_xstop(const SailVortex& sv, VortexMode mode, double beta_abs) {
  if (mode == VortexMode::PeelOff && beta_abs > sv.beta_st) return (sv.start1 + sv.start2 * beta_abs) * sv.x_tail;
  return sv.x_vend;
}
}  // namespace detail

template <typename T>
class VortexHistory {
 public:
  void reset() { s_.clear(), vfw_.clear(), v25_.clear(); }
  // Appends the sample of an accepted step (distance travelled s must not decrease; samples at
  // a smaller s, from motion astern, are skipped: the wake then lies ahead of the sail).
  void push(double s, const T& vfw, const T& v25) {
    if (!s_.empty() && s <= s_.back()) return;
    s_.push_back(s), vfw_.push_back(vfw), v25_.push_back(v25);
  }
  bool empty() const { return s_.empty(); }

  // Shed value at distance s_query, given the current (newest) sample (s_now, now).
  T at(double s_query, double s_now, const T& now, bool use_v25, const T& now25) const {
    const std::vector<T>& ys = use_v25 ? v25_ : vfw_;
    const T& newest = use_v25 ? now25 : now;
    if (s_.empty() || s_query >= s_now) return newest;
    if (s_query >= s_.back()) {  // between the last sample and the stage state
      const double span = s_now - s_.back();
      if (span <= 0) return newest;
      const double f = (s_query - s_.back()) / span;
      return ys.back() + (newest - ys.back()) * f;
    }
    if (s_query <= s_.front()) return ys.front();  // steady motion before t = 0
    size_t hi = static_cast<size_t>(std::upper_bound(s_.begin(), s_.end(), s_query) - s_.begin());
    const size_t lo = hi - 1;
    const double f = (s_query - s_[lo]) / (s_[hi] - s_[lo]);
    return ys[lo] + (ys[hi] - ys[lo]) * f;
  }

 private:
  std::vector<double> s_;
  std::vector<T> vfw_, v25_;
};

// Consistent-mode forces from the history (body velocities nu, distance travelled s, |β|).
template <typename T>
VortexOut<T> vortex_consistent(const SailVortex& sv, VortexMode mode, const std::array<T, 6>& nu, double s,
                               double beta_abs, const VortexHistory<T>& h) {
  VortexOut<T> o;
  const T &u = nu[0], &v = nu[1], &w = nu[2], &p = nu[3], &q = nu[4], &r = nu[5];
  if (value_of(u) < sv.umin) return o;  // below UMIN the listing switches the vortex off
  const T vfw = v + sv.x_fw * r - sv.z_fw * p;
  const T v25 = v + sv.x25 * r - sv.z_fw * p;
  const double xstop = detail::vortex_xstop(sv, mode, beta_abs);
  const int n = 40;  // Simpson on 40 intervals from xstop to x_fw
  const double dx = (sv.x_fw - xstop) / n;
  T sy(0.0), sz(0.0), sm(0.0), sn(0.0);
  for (int i = 0; i <= n; ++i) {
    const double x = xstop + i * dx;
    const double wgt = dx / 3.0 * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
    const T shed = h.at(s - (sv.x_fw - x), s, vfw, false, v25);
    const T t1 = shed * (w - x * q), t2 = shed * (v + x * r);
    sy += wgt * t1;
    sn += (wgt * x) * t1;
    sz += wgt * t2;
    sm += (wgt * x) * t2;
  }
  o.force[1] = -sv.cl * sy;
  o.force[2] = sv.cl * sz;
  o.force[3] = -o.force[1] * sv.z_hcl;
  o.force[4] = -sv.cl * sm;
  o.force[5] = -sv.cl * sn;
  const double xefftail = sv.x_tail - (sv.x25 - sv.x_fw);
  o.vattail = h.at(s - (sv.x_fw - xefftail), s, vfw, true, v25);
  return o;
}

// Listing mode: the program's delay line, pushed once per step (spec §8 algorithm).
template <typename T>
class VortexDelayLine {
 public:
  static constexpr int kSize = 500;  // ISIZE
  void init(const SailVortex& sv, double u0, double dt) {
    sv_ = &sv;
    dt_ = dt;
    iv_ = 0;
    uflast_ = u0;
    dxsav_.assign(kSize, u0 * dt);
    avdxsav_.assign(kSize, T(0.0));
    v25_.assign(kSize, T(0.0));
    vfwo_ = T(0.0), v25o_ = T(0.0);
  }

  // One step: push the newest sample and sum (once per step, at stage 1).
  VortexOut<T> step(const std::array<T, 6>& nu, VortexMode mode, double beta_abs, bool quirks) {
    VortexOut<T> o;
    const SailVortex& sv = *sv_;
    const T &u = nu[0], &v = nu[1], &w = nu[2], &p = nu[3], &q = nu[4], &r = nu[5];
    const double uv = value_of(u);
    if (uv < sv.umin) return o;  // buffers not advanced (AMBIG-31, as printed)
    const double xstop = detail::vortex_xstop(sv, mode, beta_abs);
    iv_ = (iv_ + kSize - 1) % kSize;
    dxsav_[iv_] = 0.5 * (uv + uflast_) * dt_;
    uflast_ = uv;
    const T vfw = v + sv.x_fw * r - sv.z_fw * p;
    avdxsav_[iv_] = 0.5 * (vfw + vfwo_) * dxsav_[iv_];
    vfwo_ = vfw;
    const T v25 = v + sv.x25 * r - sv.z_fw * p;
    v25_[iv_] = 0.5 * (v25 + v25o_);
    v25o_ = v25;
    double x = sv.x_fw;
    T sy(0.0), sz(0.0), sm(0.0), sn(0.0);
    int j = iv_;
    bool ended = false;
    for (int k = 0; k < kSize; ++k) {
      const double arm = quirks ? x + 0.5 * dxsav_[j] : x - 0.5 * dxsav_[j];
      const T t1 = avdxsav_[j] * (w - x * q), t2 = avdxsav_[j] * (v + x * r);
      sy += t1, sn += t1 * arm, sz += t2, sm += t2 * arm;
      x -= dxsav_[j];
      if (x < xstop) {
        ended = true;
        break;
      }
      j = (j + 1) % kSize;
    }
    if (!ended) return o;                         // history shorter than the hull
    const double f = (xstop - x) / (-dxsav_[j]);  // overshoot fraction (negative)
    const T vh = v + xstop * r, wh = w - xstop * q;
    if (quirks) {
      sy += wh * avdxsav_[j], sz += vh * avdxsav_[j];
    } else {
      sy += f * wh * avdxsav_[j], sz += f * vh * avdxsav_[j];
    }
    sn += wh * avdxsav_[j] * f * xstop, sm += vh * avdxsav_[j] * f * xstop;
    const double xefftail = sv.x_tail - (sv.x25 - sv.x_fw);
    bool found = false;
    for (int k = 0; k < kSize; ++k) {
      j = (j + 1) % kSize;
      x -= dxsav_[j];
      if (x < xefftail) {
        o.vattail = v25_[j];
        found = true;
        break;
      }
    }
    if (!found) return VortexOut<T>();
    o.force[1] = -sv.cl * sy;
    o.force[2] = sv.cl * sz;
    o.force[3] = -o.force[1] * sv.z_hcl;
    o.force[4] = -sv.cl * sm;
    o.force[5] = -sv.cl * sn;
    return o;
  }

 private:
  const SailVortex* sv_ = nullptr;
  double dt_ = 0.05, uflast_ = 0;
  int iv_ = 0;
  std::vector<double> dxsav_;
  std::vector<T> avdxsav_, v25_;
  T vfwo_{0.0}, v25o_{0.0};
};

}  // namespace subsim
