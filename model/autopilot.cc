// SPDX-License-Identifier: BSD-3-Clause
// The autopilot tuning rule (docs/maneuvers.md, "Tuning rule").
#include "model/autopilot.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace subsim {

namespace {

// The PID that gives the axis I ẍ + D ẋ + K x = B δ a natural frequency w and damping ζ:
// kp = (I w² − K)/B, kd = (2ζwI − D)/B (neither below 0), ki = kp w/10. None without control
// authority (B = 0).
std::optional<PidGains> second_order_gains(double I, double D, double K, double B, double w, double zeta) {
  if (!(B > 0)) return std::nullopt;
  PidGains p;
  p.kp = std::max(0.0, (I * w * w - K) / B);
  p.kd = std::max(0.0, (2 * zeta * w * I - D) / B);
  p.ki = p.kp * w / 10;
  return p;
}

}  // namespace

AutopilotGains tuned_autopilot_gains(const Vehicle& v, double U) {
  AutopilotGains g;
  if (!(U > 0)) return g;
  const double wb = U / v.length;  // the vehicle's own rate: one length per second of travel
  const double zeta = 0.8;
  // Heading: (I_z − N_ṙ) ψ̈ − N_r U ψ̇ = N_δr U² δr, the yaw equation without sway; PD for a
  // natural frequency of 0.5 U/L and damping 0.8, the integral a tenth of that frequency.
  {
    const double I = v.izz - v.coefficient("NRDOT"), D = -v.coefficient("NRU") * U;
    const double B = std::abs((v.coefficient("NDR") + v.coefficient("NDRE")) * U * U);
    // Faster than the hull's own yaw damping rate D/I, or than half a length per second.
    g.heading = second_order_gains(I, D, 0.0, B, std::max(0.5 * wb, D / I), zeta);
  }
  // Pitch: (I_y − M_q̇) θ̈ − M_q U θ̇ + (z_G W − z_B B) θ = M_δs U² δs; natural frequency U/L.
  double wp = 0;
  {
    const double I = v.iyy - v.coefficient("MQDOT"), D = -v.coefficient("MQU") * U;
    const double K = v.cg[2] * v.weight - v.cb[2] * v.buoyancy;
    const double B = std::abs((v.coefficient("MDSS") + v.coefficient("MDSP")) * U * U);
    // Faster than the hydrostatic pitch frequency √(K/I), the damping rate and a length per second.
    wp = std::max({wb, 1.2 * std::sqrt(std::max(K, 0.0) / I), D / I});
    g.pitch = second_order_gains(I, D, K, B, wp, zeta);
  }
  // Roll by differential stern planes: (I_x − K_ṗ) φ̈ − K_p U φ̇ + (z_G W − z_B B) φ =
  // (K_δss − K_δsp) U² δd, the pitch rule's form.
  {
    const double I = v.ixx - v.coefficient("KPDOT"), D = -v.coefficient("KPU") * U;
    const double K = v.cg[2] * v.weight - v.cb[2] * v.buoyancy;
    const double B = std::abs((v.coefficient("KDSS") - v.coefficient("KDSP")) * U * U);
    g.roll = second_order_gains(I, D, K, B, std::max({wb, 1.2 * std::sqrt(std::max(K, 0.0) / I), D / I}), zeta);
  }
  // Depth: with the pitch loop fast, ż ≈ −U θ_ref, a first-order loop of bandwidth U/(5L):
  // kp = ω/U (rad of pitch per length unit); the integral at a fifth of that bandwidth.
  if (g.pitch) {
    const double wz = wp / 4;
    PidGains p;
    p.kp = wz / U;
    p.ki = p.kp * wz / 5;
    p.kd = 0;
    g.depth = p;
  }
  return g;
}

}  // namespace subsim
