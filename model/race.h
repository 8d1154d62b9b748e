// SPDX-License-Identifier: BSD-3-Clause
// Propeller race at the control surfaces (spec §6) and the effective angles of attack (§7.1–7.2).
#pragma once

#include <algorithm>
#include <cmath>

#include "model/math.h"
#include "model/table.h"

namespace subsim {

// Savart k table (spec §6.4): mean axial induced velocity over the disk area of a semi-infinite
// tube of ring vortices, divided by u_a∞, against the axial distance x' in propeller radii
// (positive upstream of the disk). k(x') + k(−x') = 1 at every node.
inline const Table1D& savart_k_table() {
  static const Table1D t(
      {-4.0, -3.0, -2.5, -2.0, -1.5, -1.0, -0.9, -0.8, -0.7, -0.6, -0.5, -0.4, -0.3, -0.2, -0.1, 0.0,
       0.1,  0.2,  0.3,  0.4,  0.5,  0.6,  0.7,  0.8,  0.9,  1.0,  1.5,  2.0,  2.5,  3.0,  4.0},
      {1.000, 0.988, 0.973, 0.955, 0.926, 0.882, 0.875, 0.863, 0.847, 0.824, 0.804, 0.776, 0.733, 0.682, 0.604, 0.500,
       0.396, 0.318, 0.267, 0.224, 0.196, 0.176, 0.153, 0.137, 0.125, 0.118, 0.074, 0.045, 0.027, 0.012, 0.000});
  return t;
}

// Race velocities and the quantities the race EOM and the diagnostics need.
template <typename T>
struct RaceOut {
  T cr{0.0}, cs{0.0};    // race velocity at the rudders and at the stern planes (signed)
  T cr0{0.0}, cs0{0.0};  // steady-race reference (the Revised coefficients contain the fins at c0)
  T uainf{0.0};          // far-field induced velocity u_a∞
  T k{0.0};              // race factor used (forward or reversed)
  T va{0.0};             // advance speed
};

struct RaceConstants {
  double racet3 = 0, racet4 = 1, racet5 = 0, racet6 = 1;  // in-race and out-of-race fractions
  double ktss = 0;                                        // steady-state K_T (§5.3)
};

// §6.3: race at the surfaces from V_a, D, the β-form thrust coefficient KTT(JB) and
// S = V_a² + (nD)² (K_T·(nD)² = KTT·S, finite at n = 0); n_c0 is the shaft speed (rps) of c0.
template <typename T>
RaceOut<T> race_velocities(const RaceConstants& rc, const T& k_forward, const T& k_reversed, const T& va, double D,
                           const T& ktt, const T& s, const T& n_c0) {
  using std::sqrt;
  RaceOut<T> o;
  o.va = va;
  const double c8pi = 8.0 / kPi;
  const T s1 = va * va + c8pi * ktt * s;
  o.uainf = -va + signed_sqrt(s1);
  o.k = value_of(o.uainf) > 0.0 ? k_forward : k_reversed;  // flow reversal
  const T tt = va + o.k * o.uainf;
  const T tt2 = sign_of(tt) * tt * tt;
  o.cr = signed_sqrt(T(rc.racet3 * tt2 + rc.racet4 * va * va));
  o.cs = signed_sqrt(T(rc.racet5 * tt2 + rc.racet6 * va * va));
  // Steady race c0 with the steady-state K_T at the shaft speed n_c0 (the current rps, or the
  // steady rps at the current speed: option c0_rps, AMBIG-23).
  const T nd = n_c0 * D;
  const T uss = -va + hypot_s(va, T(std::sqrt(c8pi * std::max(rc.ktss, 0.0)) * nd));
  const T t0 = va + k_forward * uss;
  o.cr0 = hypot_s(T(sqrt(rc.racet3) * t0), T(sqrt(rc.racet4) * va));
  o.cs0 = hypot_s(T(sqrt(rc.racet5) * t0), T(sqrt(rc.racet6) * va));
  return o;
}

// The two halves of the effective angle: the flow angle σ·atan2(crossflow, c) (0 for |c| ≤ 0.1),
// which does not depend on the deflection, and the stall limit on δ − that angle.
template <typename T>
T race_flow_angle(const T& crossflow, const T& c, double sigma, bool principal) {
  using std::atan;
  using std::atan2;
  if (!(std::abs(value_of(c)) > 0.1)) return T(0.0);
  return sigma * (principal ? T(atan(crossflow / c)) : T(atan2(crossflow, c)));
}
template <typename T>
T limit_effective_angle(const T& e, const T& c, const T& lim_ahead, const T& lim_reversed) {
  const T& lim = value_of(c) > 0.0 ? lim_ahead : lim_reversed;
  if (value_of(e) > value_of(lim)) return lim;
  if (value_of(e) < -value_of(lim)) return T(-lim);
  return e;
}

// §7.1–7.2: effective angle δ_e = δ − σ·atan2(crossflow, c) (|c| > 0.1), limited to ±lim_ahead
// (0.70 rad, the coefficient DELIM) with the race ahead (c > 0) and ±lim_reversed (0.43 rad,
// DELIMR) reversed. `principal` uses atan(crossflow/c) (AMBIG-14).
template <typename T>
T effective_angle(const T& delta, const T& crossflow, const T& c, double sigma, bool principal, const T& lim_ahead,
                  const T& lim_reversed) {
  return limit_effective_angle(T(delta - race_flow_angle(crossflow, c, sigma, principal)), c, lim_ahead, lim_reversed);
}

}  // namespace subsim
