// The autopilot tuning rule (docs/maneuvers.md, "Tuning rule").
#include "model/autopilot.h"

#include <algorithm>
#include <cmath>

namespace subsim {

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
    const double wn = std::max(0.5 * wb, D / I);
    if (B > 0) {
      PidGains p;
      p.kp = I * wn * wn / B;
      p.kd = std::max(0.0, (2 * zeta * wn * I - D) / B);
      p.ki = p.kp * wn / 10;
      g.heading = p;
    }
  }
  // Pitch: (I_y − M_q̇) θ̈ − M_q U θ̇ + (z_G W − z_B B) θ = M_δs U² δs; natural frequency U/L.
  double wp = 0;
  {
    const double I = v.iyy - v.coefficient("MQDOT"), D = -v.coefficient("MQU") * U;
    const double K = v.cg[2] * v.weight - v.cb[2] * v.buoyancy;
    const double B = std::abs((v.coefficient("MDSS") + v.coefficient("MDSP")) * U * U);
    // Faster than the hydrostatic pitch frequency √(K/I), the damping rate and a length per second.
    wp = std::max({wb, 1.2 * std::sqrt(std::max(K, 0.0) / I), D / I});
    if (B > 0) {
      PidGains p;
      p.kp = std::max(0.0, (I * wp * wp - K) / B);
      p.kd = std::max(0.0, (2 * zeta * wp * I - D) / B);
      p.ki = p.kp * wp / 10;
      g.pitch = p;
    }
  }
  // Roll by differential stern planes: (I_x − K_ṗ) φ̈ − K_p U φ̇ + (z_G W − z_B B) φ =
  // (K_δss − K_δsp) U² δd, the pitch rule's form.
  {
    const double I = v.ixx - v.coefficient("KPDOT"), D = -v.coefficient("KPU") * U;
    const double K = v.cg[2] * v.weight - v.cb[2] * v.buoyancy;
    const double B = std::abs((v.coefficient("KDSS") - v.coefficient("KDSP")) * U * U);
    const double wr = std::max({wb, 1.2 * std::sqrt(std::max(K, 0.0) / I), D / I});
    if (B > 0) {
      PidGains p;
      p.kp = std::max(0.0, (I * wr * wr - K) / B);
      p.kd = std::max(0.0, (2 * zeta * wr * I - D) / B);
      p.ki = p.kp * wr / 10;
      g.roll = p;
    }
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
