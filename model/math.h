// SPDX-License-Identifier: BSD-3-Clause
// Singular points of the model (spec §9.6), collected in one place.
//
// Every function here is templated on the scalar so that `double` and `ceres::Jet` run the same
// code. Each branch says why it exists. The rule: a branch is taken on the *value* of its argument,
// and on the taken side the expression has a finite derivative, so Jets get finite derivatives at
// zero speed (where sqrt and atan2 have none).
#pragma once

#include <cmath>
#include <type_traits>

namespace subsim {

// Value part of a scalar: the double itself, or the `a` member of a Jet.
inline double value_of(double x) { return x; }
template <typename J>
inline auto value_of(const J& x) -> decltype(x.a) {
  return x.a;
}

// sign(x) with sign(0) := +1 (spec AMBIG-22: "sign(0) := +1"); returns a plain double.
template <typename T>
inline double sign_of(const T& x) {
  return value_of(x) < 0.0 ? -1.0 : 1.0;
}

// |x| with a defined derivative at 0 (the Jet abs picks the +1 branch there as well).
template <typename T>
inline T abs_s(const T& x) {
  using std::abs;
  return value_of(x) < 0.0 ? T(-x) : x;
}

// x|x|: C1 everywhere, derivative 2|x|; no special case needed.
template <typename T>
inline T x_abs_x(const T& x) {
  return x * abs_s(x);
}

// sqrt(a^2 + b^2). At the origin the function has a cone, not a derivative; return the exact 0 with
// the derivative of the 1-norm's subgradient 0 so that Jets stay finite. Every use multiplies it
// by a velocity component that also vanishes there (crossflow v*U_c), so the product is C1.
template <typename T>
inline T hypot_s(const T& a, const T& b) {
  using std::sqrt;
  const double va = value_of(a), vb = value_of(b);
  if (va * va + vb * vb == 0.0) return T(0.0);  // derivative of the cone at its apex: take 0
  return sqrt(a * a + b * b);
}

template <typename T>
inline T hypot_s(const T& a, const T& b, const T& c) {
  using std::sqrt;
  const double va = value_of(a), vb = value_of(b), vc = value_of(c);
  if (va * va + vb * vb + vc * vc == 0.0) return T(0.0);  // as above, apex of the cone
  return sqrt(a * a + b * b + c * c);
}

// atan2(y, x) returning 0 when both vanish (the angle is undefined there; every use is of an
// angle of attack or sideslip, which the spec sets to 0 at rest).
template <typename T>
inline T atan2_s(const T& y, const T& x) {
  using std::atan2;
  if (value_of(y) == 0.0 && value_of(x) == 0.0) return T(0.0);  // undefined angle: 0 at rest
  return atan2(y, x);
}

// sign(s) * sqrt(|s|): the listing's signed square root (spec §6.3). Its derivative is infinite
// at s = 0; there the value 0 is returned with a zero derivative (the race velocity passes
// through 0 only transiently).
template <typename T>
inline T signed_sqrt(const T& s) {
  using std::sqrt;
  const double v = value_of(s);
  if (v == 0.0) return T(0.0);  // infinite slope at 0: take 0
  return v > 0.0 ? T(sqrt(s)) : T(-sqrt(-s));
}

template <typename T>
inline T clamp_s(const T& x, double lo, double hi) {
  if (value_of(x) < lo) return T(lo);
  if (value_of(x) > hi) return T(hi);
  return x;
}

template <typename T>
inline T square(const T& x) {
  return x * x;
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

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

}  // namespace subsim
