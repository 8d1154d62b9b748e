// SPDX-License-Identifier: BSD-3-Clause
// Actuators: a control surface or the shaft between its command and the water (docs/files.md,
// "actuators"). Each has an optional maximum (the command is clamped to ±max), a rate limit and
// a first-order lag:
//
//   δ̇ = sat_R((c(t) − δ)/τ)       (τ > 0: a lag whose speed is capped at R)
//   δ̇ = R·sign(c − δ) until δ = c, then δ follows c where |ċ| ≤ R      (τ = 0: a pure rate limit)
//
// Between two of its updates the command is a straight line c(t) = c0 + s·(t − t0) (a piece of a
// control table, or an autopilot's output held to its next sample, s = 0), so δ(t) is known in
// closed form: at most three phases, each a ramp at ±R, the command itself, or the lag's
// exponential approach, with the switching times solved exactly. The phases join with a
// continuous δ (and, into and out of the lag, a continuous δ̇); the integrators stop at every
// switching time, so no step straddles a kink. Templated: with ceres::Jet the start time, the
// starting deflection and the command carry their derivatives through every phase.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "model/math.h"

namespace subsim {

struct ActuatorLimits {
  double max = std::numeric_limits<double>::infinity();   // rad (surfaces) or rpm (shaft)
  double rate = std::numeric_limits<double>::infinity();  // rad/s or rpm/s
  double lag = 0;                                         // s
  bool limited() const { return std::isfinite(max) || std::isfinite(rate) || lag > 0; }
  bool dynamic() const { return std::isfinite(rate) || lag > 0; }  // δ differs from the clamped command
};

template <typename T>
class ActuatorSegment {
 public:
  ActuatorSegment() = default;

  // The response from deflection d0 at time t0 to the command c0 + s·(t − t0).
  ActuatorSegment(const ActuatorLimits& lim, const T& t0, const T& d0, const T& c0, double s)
      : t0_(t0), c0_(c0), s_(s), R_(lim.rate), tau_(lim.lag) {
    const bool rated = std::isfinite(R_);
    const T e0 = c0 - d0;
    const double e0v = value_of(e0);
    if (!rated) {
      push(tau_ > 0 ? kLag : kTrack, t0, d0, e0, 0);
      return;
    }
    const double tiny = 1e-14 * (1.0 + std::abs(value_of(c0)));
    if (tau_ > 0 ? std::abs(e0v) <= R_ * tau_ : (std::abs(e0v) <= tiny && std::abs(s) <= R_)) {
      push(tau_ > 0 ? kLag : kTrack, t0, d0, e0, 0);
    } else {
      const int sigma = std::abs(e0v) > tiny ? (e0v > 0 ? 1 : -1) : (s > 0 ? 1 : -1);
      push(kRamp, t0, d0, e0, sigma);
    }
    // Follow the phases to the end of the segment (at most two switches).
    for (int guard = 0; guard < 2; ++guard) {
      const Phase& p = ph_[n_ - 1];
      if (p.kind == kRamp) {
        if (!(p.sigma * s < R_)) break;  // the command runs away as fast as δ can follow
        // e(t') = e_s + (s − σR) t' reaches σRτ (lag) or 0 (rate limit alone).
        const T dt = (T(p.sigma * R_ * tau_) - p.e) / (s - p.sigma * R_);
        if (!(value_of(dt) > 0)) break;
        const T ts = p.start + dt;
        const T ds = p.d + T(p.sigma * R_) * dt;
        const T es = T(p.sigma * R_ * tau_);
        if (tau_ > 0) {
          push(kLag, ts, ds, es, 0);
        } else if (std::abs(s) <= R_) {
          push(kTrack, ts, ds, T(0.0), 0);
        } else {  // the command crosses δ and runs on: δ follows at its full rate
          push(kRamp, ts, ds, T(0.0), s > 0 ? 1 : -1);
          break;
        }
      } else if (p.kind == kLag) {
        if (std::abs(s) <= R_) break;  // e → sτ stays within Rτ
        // e(t') = sτ + (e_s − sτ) exp(−t'/τ) reaches sign(s)·Rτ.
        const int sg = s > 0 ? 1 : -1;
        const T x = (T(sg * R_ * tau_ - s * tau_)) / (p.e - T(s * tau_));
        if (!(value_of(x) > 0 && value_of(x) < 1)) break;
        using std::log;
        const T dt = -tau_ * log(x);
        const T ts = p.start + dt;
        const T es = T(sg * R_ * tau_);
        push(kRamp, ts, command(ts) - es, es, sg);
        break;
      } else {
        break;
      }
    }
  }

  T command(const T& t) const { return c0_ + (t - t0_) * s_; }

  // The phase in force at time t: from its start on (right-continuous), as a step that starts
  // at t picks it and keeps it for every stage (the integrators never step across a switch, and
  // a stage that lands on the switch must still see the phase of its step: δ is continuous
  // there, its derivative by the coefficients is not).
  int phase_at(double t) const {
    int k = 0;
    while (k + 1 < n_ && t >= value_of(ph_[k + 1].start)) ++k;
    return k;
  }
  // δ at time t in the phase in force at t (right-continuous), and in the phase in force just
  // before t (left-continuous: where a new command starts from).
  template <typename S>
  S operator()(const S& t) const {
    return at(phase_at(value_of(t)), t);
  }
  template <typename S>
  S left(const S& t) const {
    int k = 0;
    while (k + 1 < n_ && value_of(t) > value_of(ph_[k + 1].start)) ++k;
    return at(k, t);
  }

  // δ at time t by phase k's formula.
  template <typename S>
  S at(int k, const S& t) const {
    const Phase& p = ph_[std::min(std::max(k, 0), n_ - 1)];
    switch (p.kind) {
      case kRamp:
        return S(p.d) + (t - S(p.start)) * (p.sigma * R_);
      case kTrack:
        return S(c0_) + (t - S(t0_)) * s_;
      default: {
        using std::exp;
        const S e = S(s_ * tau_) + (S(p.e) - S(s_ * tau_)) * exp(-(t - S(p.start)) / tau_);
        return S(c0_) + (t - S(t0_)) * s_ - e;
      }
    }
  }

  // The switching times after the start (the integrators stop there).
  void switch_times(std::vector<double>& out) const {
    for (int k = 1; k < n_; ++k) out.push_back(value_of(ph_[k].start));
  }
  int phases() const { return n_; }

 private:
  enum Kind { kRamp, kTrack, kLag };
  struct Phase {
    Kind kind = kTrack;
    T start{0.0};   // time the phase starts
    T d{0.0};       // δ there
    T e{0.0};       // c − δ there
    int sigma = 0;  // ramp direction
  };
  // A phase that would start within the integrators' stop resolution (1e-9 s) of the previous
  // one replaces it (the integrators could not stop between them; δ moves by at most R·1e-9).
  void push(Kind k, const T& start, const T& d, const T& e, int sigma) {
    if (n_ > 0 && value_of(start) - value_of(ph_[n_ - 1].start) <= 1e-9 * std::max(1.0, std::abs(value_of(start))))
      --n_;
    ph_[n_++] = Phase{k, start, d, e, sigma};
  }

  T t0_{0.0}, c0_{0.0};
  double s_ = 0, R_ = 0, tau_ = 0;
  std::array<Phase, 3> ph_{};
  int n_ = 0;
};

}  // namespace subsim
