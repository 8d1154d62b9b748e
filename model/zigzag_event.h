// SPDX-License-Identifier: BSD-3-Clause
// The zig-zag as an event part: its command (±angle on the rudder, or on both stern planes in
// the vertical zig-zag), its crossing function g = d·(ψ − ψ0) − check (θ in the vertical plane),
// rising through 0 at a flip, and the flip itself. The runner locates the crossing; with Jets the
// flip time carries its dependence on the coefficients (flip_time).
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <type_traits>

#include "model/dynamics.h"
#include "model/maneuver.h"
#include "model/math.h"
#include "model/vehicle.h"

namespace subsim {
namespace detail {

class ZigzagEvent {
 public:
  ZigzagEvent(const Vehicle& v, const Maneuver& m) : zz_(m.zigzag), theta0_(m.initial.theta), psi0_(m.initial.psi) {
    if (!zz_) return;
    angle_ = zz_->angle;
    // Target direction d = sign(N_δr δr) (§9.4): a positive N gives ψ̇ > 0; in the vertical
    // plane d = sign(M_δs δs), a positive M giving θ̇ > 0.
    const double gain = zz_->vertical() ? v.coefficient("MDSS") + v.coefficient("MDSP") + v.coefficient("MDSSE") +
                                              v.coefficient("MDSPE")
                                        : v.coefficient("NDR") + v.coefficient("NDRE");
    dir_ = (gain * angle_ >= 0) ? 1.0 : -1.0;
    if (gain == 0) dir_ = angle_ > 0 ? 1.0 : -1.0;
  }

  bool on() const { return zz_.has_value(); }
  bool vertical() const { return zz_ && zz_->vertical(); }
  bool active() const { return active_; }
  double direction() const { return dir_; }
  // The deflection it commands now (0 before its start).
  double command() const { return active_ ? angle_ : 0.0; }
  double angle() const { return angle_; }
  // The channels it drives: the rudder (0), or both stern planes (1, 2).
  bool drives(size_t k) const {
    if (!zz_) return false;
    return zz_->vertical() ? (k == 1 || k == 2) : k == 0;
  }

  // Active from the start of a run when it starts at 0.
  void start_run() { active_ = zz_ && zz_->start <= 0.0; }
  // Active from t on when t is at or past its start.
  void set_active(double t) { active_ = zz_ && t >= zz_->start - 1e-12; }
  // After a step that ended at t.
  void activate_after(double t) {
    if (zz_ && !active_ && t >= zz_->start - 1e-12) active_ = true;
  }
  void flip() { angle_ = -angle_, dir_ = -dir_; }

  // The crossing function of a trigger angle (heading or pitch), the angle's change wrapped to
  // (−π, π].
  double g(double angle) const {
    double d = angle - (zz_->vertical() ? theta0_ : psi0_);
    d = std::remainder(d, 2.0 * kPi);
    return dir_ * d - zz_->check;
  }
  template <typename T>
  double g_of(const State<T>& x) const {
    return g(angle_of(x));
  }
  // The trigger angle of a state, its rate, and the angle as a scalar of any type (for the
  // event-time derivative).
  template <typename T>
  double angle_of(const State<T>& x) const {
    return vertical() ? value_of(pitch_t(x)) : heading_of(x);
  }
  template <typename T>
  double rate(const State<T>& x) const {
    return vertical() ? pitch_rate(x) : heading_rate(x);
  }
  template <typename S>
  S angle_t(const std::array<S, kStateSize>& x) const {
    return vertical() ? pitch_t(x) : heading_t(x);
  }

  // The flip time as a Jet: τ(p) solves g(x(τ), p) = 0, dτ/dp = −(∂g/∂p)/ġ (x the state at the
  // flip, g the event function before it; with double, just t). A flip with ġ ≈ 0 gets no
  // sensitivity (dτ/dp = 0).
  template <typename T>
  T flip_time(double t, const State<T>& x) const {
    if constexpr (std::is_same_v<T, double>) {
      (void)x;
      return t;
    } else {
      T tau(t);
      const double gdot = dir_ * rate(x);
      if (std::abs(gdot) >= 1e-12) tau.v = -(dir_ * angle_t(x)).v / gdot;
      return tau;
    }
  }

 private:
  template <typename T>
  static double heading_of(const State<T>& x) {
    Eigen::Matrix<double, 3, 3> R;
    rotation_from_quaternion(value_of(x[kQ0]), value_of(x[kQ1]), value_of(x[kQ2]), value_of(x[kQ3]), R);
    return std::atan2(R(1, 0), R(0, 0));
  }
  // Pitch as a scalar of any type: θ = atan2(−R₃₁, √(R₁₁² + R₂₁²)).
  template <typename S>
  static S pitch_t(const std::array<S, kStateSize>& x) {
    Eigen::Matrix<S, 3, 3> R;
    rotation_from_quaternion(x[kQ0], x[kQ1], x[kQ2], x[kQ3], R);
    using std::atan2;
    using std::sqrt;
    return atan2(-R(2, 0), sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0)));
  }
  // θ̇ = q cos φ − r sin φ.
  template <typename T>
  static double pitch_rate(const State<T>& x) {
    Eigen::Matrix<double, 3, 3> R;
    rotation_from_quaternion(value_of(x[kQ0]), value_of(x[kQ1]), value_of(x[kQ2]), value_of(x[kQ3]), R);
    const auto e = euler_from_rotation(R);
    return value_of(x[kQ]) * std::cos(e[0]) - value_of(x[kR]) * std::sin(e[0]);
  }
  // Heading as a scalar of any type.
  template <typename S>
  static S heading_t(const std::array<S, kStateSize>& x) {
    Eigen::Matrix<S, 3, 3> R;
    rotation_from_quaternion(x[kQ0], x[kQ1], x[kQ2], x[kQ3], R);
    using std::atan2;
    return atan2(R(1, 0), R(0, 0));
  }
  // ψ̇ from the body rates and the attitude (for ġ at an event).
  template <typename T>
  static double heading_rate(const State<T>& x) {
    Eigen::Matrix<double, 3, 3> R;
    rotation_from_quaternion(value_of(x[kQ0]), value_of(x[kQ1]), value_of(x[kQ2]), value_of(x[kQ3]), R);
    const auto e = euler_from_rotation(R);
    return (value_of(x[kQ]) * std::sin(e[0]) + value_of(x[kR]) * std::cos(e[0])) / std::cos(e[1]);
  }

  std::optional<ZigZag> zz_;
  double theta0_, psi0_;
  double angle_ = 0, dir_ = 1;
  bool active_ = false;
};

}  // namespace detail
}  // namespace subsim
