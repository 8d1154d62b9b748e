// SPDX-License-Identifier: BSD-3-Clause
// The forward model ẋ = f(t, x, p, controls): Revised Standard Submarine Equations of Motion
// (Feldman 1979; spec §2–5, §12), templated on the scalar so that double and ceres::Jet run
// the same code.
//
// Dynamics<T> is built once per run from the constant Vehicle and the T-valued dimensional
// coefficients (so that Jets can carry derivatives with respect to any coefficient, added masses
// included). It holds no per-run state: every method is const. It holds the force parts, each
// built once from the vehicle (and the options and coefficients it needs) and defined in its own
// file, and sums them in this order (spec §3.1, RHS = BRHS + LOFRAC·DRHS + UPFRAC·ZRHS):
//   RigidBody<T>        rigid-body velocity terms moved to the RHS   §2.3       rigid_body.h
//   Hydrostatics        weight and buoyancy                           §2.4       hydrostatics.h
//   PropulsionForces    F_xp = thrust − drag, and the shaft torque    §5         propulsion.h
//   Crossflow           strip integrals, blended (Dynamics::aero)     §4, §4.6   crossflow.h, blending.h
//   PolynomialTerms<T>  the Revised Standard / 2510 terms (DRHS, ZRHS) §3.3–3.4  revised_hydrodynamics.h
//   RaceEom             effective angles and the race EOM             §6, §7     race_eom.h
//   the sail vortex     its shed-vorticity history, given per call    §8         vortex.h
// then the passive mode's power limit (limit_power), and accelerations() solves A·ν̇ = RHS with
// the 6×6 mass matrix A of §2.2 (RigidBody).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <vector>

#include "model/control_inputs.h"
#include "model/crossflow.h"
#include "model/hydrostatics.h"
#include "model/maneuver.h"
#include "model/math.h"
#include "model/products.h"
#include "model/propulsion.h"
#include "model/race.h"
#include "model/race_eom.h"
#include "model/revised_hydrodynamics.h"
#include "model/rigid_body.h"
#include "model/terms.h"
#include "model/vehicle.h"
#include "model/vortex.h"

namespace subsim {

// Angle of attack, sideslip and speed of one state (spec §1.1).
template <typename T>
struct FlowAngles {
  T alpha{0.0}, beta{0.0}, speed{0.0};
};

// Everything a right-hand-side evaluation can report (the diagnostic output columns).
template <typename T>
struct Diagnostics {
  T alpha{0.0}, beta{0.0}, speed{0.0};
  T thrust{0.0}, drag{0.0}, fxp{0.0}, qprop{0.0}, eta{0.0}, eta_factor{0.0}, rpm{0.0};
  T lofrac{1.0}, upfrac{0.0};
  RaceOut<T> race;
  EffectiveAngles<T> eff;
  T gv{0.0}, gh{0.0};  // race-corrected stability indices (spec §12, derived)
  std::array<T, 6> cross{};
  std::array<T, 6> vort{};
  std::array<T, 6> rhs{};
  double w_minus_b = 0;
};

// The hydrodynamic state of one evaluation that the listing holds over a step: the blended
// crossflow CROSS, the blending fractions and the propeller race (spec §4.6, §6).
template <typename T>
struct Aero {
  std::array<T, 6> cross{};
  T lofrac{1.0}, upfrac{0.0};
  RaceOut<T> race;
  bool has_race = false;
  Aero() {
    for (auto& c : cross) c = T(0.0);
  }
};

// Consistent-mode state: body velocities, earth position, unit quaternion (scalar first), shaft.
// kDist is the distance travelled along body x, ∫u dt (the sail vortex's delay coordinate).
enum StateIndex : int { kU = 0, kV, kW, kP, kQ, kR, kXe, kYe, kZe, kQ0, kQ1, kQ2, kQ3, kRps, kDist, kStateSize };

template <typename T>
using State = std::array<T, kStateSize>;

template <typename T>
class Dynamics {
 public:
  Dynamics(const Vehicle& v, const ModelOptions& opt, std::vector<T> coef, MotorCommand motor);

  const Vehicle& vehicle() const { return *veh_; }
  const ModelOptions& options() const { return opt_; }
  MotorCommand motor() const { return motor_; }
  const std::vector<T>& coefficients() const { return coef_; }

  // Consistent mode: the whole ODE.
  // `vortex` is the shed-vorticity history (nullptr when the sail vortex is off).
  void derivative(const T& t, const State<T>& x, const ControlInputs<T>& c, const BuoyancyState& b, State<T>& dx,
                  Diagnostics<T>* diag, const VortexHistory<T>* vortex = nullptr) const;
  bool vortex_on() const { return vortex_on_; }
  // α, β and U by the rules of spec §1.1 and the options (blending, diagnostics, vortex).
  FlowAngles<T> flow_angles(const std::array<T, 6>& nu) const;
  // Sideslip |β| as a double (vortex peel-off).
  double beta_abs(const std::array<T, 6>& nu) const;

  // --- building blocks (shared by both modes) ---
  // Forces and moments on the body, given velocities nu = (u,v,w,p,q,r), the gravity direction in
  // body axes gb = R^T e_z, the controls and the propulsion and crossflow already evaluated.
  void body_rhs(const std::array<T, 6>& nu, const std::array<T, 3>& gb, const ControlInputs<T>& c,
                const BuoyancyState& b, const PropulsionOut<T>& prop, const Aero<T>& aero, std::array<T, 6>& rhs,
                const VortexOut<T>* vort = nullptr, EffectiveAngles<T>* eff_out = nullptr) const;
  // Crossflow (revised, zero-speed or blended), blending fractions and race for one state.
  // The race is computed when the race model is on, or for the log (`with_race_log`).
  Aero<T> aero(const std::array<T, 6>& nu, const PropulsionOut<T>& prop, bool with_race_log = false) const;
  // Race-corrected stability indices G_v, G_h at the given race (spec §12).
  std::pair<T, T> race_indices(const std::array<T, 6>& nu, const RaceOut<T>& race) const {
    return race_.indices(*veh_, nu, race);
  }
  bool race_on() const { return opt_.race_model; }
  PropulsionOut<T> propulsion(const std::array<T, 6>& nu, const T& rps_state, const T& command) const {
    return prop_.forces(nu, rps_state, command);
  }
  // Constant-C_D crossflow (§4.3) and, when `zero` is given, the zero-speed local-C_D(Re)
  // integral between x_t and x_b (§4.4) from the same station loop.
  // `revised = false` skips the constant-C_D sums (their weight LOFRAC is 0).
  std::array<T, 6> crossflow(const std::array<T, 6>& nu, std::array<T, 6>* zero = nullptr, bool revised = true) const {
    return crossflow_.forces(nu, coef_, opt_.crosopt, zero, revised);
  }
  void accelerations(const std::array<T, 6>& rhs, std::array<T, 6>& acc) const { body_.accelerations(rhs, acc); }
  void diagnostics_common(const std::array<T, 6>& nu, Diagnostics<T>& d) const;
  // Motor torque Q_m for the torque and power commands at shaft speed rps (rev/s).
  T motor_torque(const T& command, const T& rps) const { return prop_.motor_torque(command, rps); }

  // Mass matrix (for tests and reports).
  const Eigen::Matrix<T, 6, 6>& mass_matrix() const { return body_.mass_matrix(); }

  // Shaft speed (rev/s) in steady self-propulsion at forward speed u; NaN-free for any u.
  double steady_rps(double u) const { return prop_.steady_rps(u); }

 private:
  void limit_power(const std::array<T, 6>& nu, std::array<T, 6>& fd, int branch, double* power_out) const;
  void race_forces(const std::array<T, 6>& nu, const ControlInputs<T>& c, const RaceOut<T>& r, std::array<T, 6>& f,
                   EffectiveAngles<T>* eff_out, std::array<T, 6>* f0 = nullptr) const {
    race_.forces(nu, c.dr, c.dss, c.dsp, r, coef_, f, eff_out, f0);
  }

  const Vehicle* veh_;
  ModelOptions opt_;
  std::vector<T> coef_;
  MotorCommand motor_;
  PropulsionForces prop_;  // propeller, shaft and drag (model/propulsion.h)
  RigidBody<T> body_;
  Hydrostatics statics_;  // weight and buoyancy (model/hydrostatics.h)      // the mass matrix and the rigid-body terms
                          // (model/rigid_body.h)
  bool vortex_on_ = false;
  int ki_id_ = -1;
  PolynomialTerms<T> poly_;  // the Revised Standard / 2510 terms (model/revised_hydrodynamics.h)
  RaceEom race_;             // the race EOM and effective angles (model/race_eom.h)
  Crossflow crossflow_;      // the strip integrals' stations and weights (model/crossflow.h)
};

// Rotation body -> earth from a (not necessarily unit) quaternion, scalar first.
template <typename T>
void rotation_from_quaternion(const T& q0, const T& q1, const T& q2, const T& q3, Eigen::Matrix<T, 3, 3>& R) {
  using std::sqrt;
  const T inv = 1.0 / sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
  const T a = q0 * inv, b = q1 * inv, c = q2 * inv, d = q3 * inv;
  R(0, 0) = T(1.0) - T(2.0) * (c * c + d * d);
  R(0, 1) = T(2.0) * (b * c - a * d);
  R(0, 2) = T(2.0) * (b * d + a * c);
  R(1, 0) = T(2.0) * (b * c + a * d);
  R(1, 1) = T(1.0) - T(2.0) * (b * b + d * d);
  R(1, 2) = T(2.0) * (c * d - a * b);
  R(2, 0) = T(2.0) * (b * d - a * c);
  R(2, 1) = T(2.0) * (c * d + a * b);
  R(2, 2) = T(1.0) - T(2.0) * (b * b + c * c);
}

// CTRN of spec §2.5 with the AMBIG-01 fix: rotation R (body -> earth) from Euler angles.
template <typename T>
void rotation_from_euler(const T& phi, const T& theta, const T& psi, Eigen::Matrix<T, 3, 3>& R) {
  using std::cos;
  using std::sin;
  const T c4 = cos(phi), s4 = sin(phi), c5 = cos(theta), s5 = sin(theta), c6 = cos(psi), s6 = sin(psi);
  R(0, 0) = c5 * c6;
  R(0, 1) = -c4 * s6 + s4 * s5 * c6;
  R(0, 2) = s4 * s6 + c4 * s5 * c6;
  R(1, 0) = c5 * s6;
  R(1, 1) = c4 * c6 + s4 * s5 * s6;
  R(1, 2) = -s4 * c6 + c4 * s5 * s6;  // AMBIG-01: the listing has DC6 for DC4 here
  R(2, 0) = -s5;
  R(2, 1) = c5 * s4;
  R(2, 2) = c5 * c4;
}

template <typename T>
std::array<T, 4> quaternion_from_euler(const T& phi, const T& theta, const T& psi) {
  using std::cos;
  using std::sin;
  const T cr = cos(phi / 2.0), sr = sin(phi / 2.0), cp = cos(theta / 2.0), sp = sin(theta / 2.0), cy = cos(psi / 2.0),
          sy = sin(psi / 2.0);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

// Z-Y-X Euler angles (phi, theta, psi) of a rotation matrix; psi in (−π, π].
template <typename T>
std::array<T, 3> euler_from_rotation(const Eigen::Matrix<T, 3, 3>& R) {
  using std::asin;
  using std::atan2;
  const T s = clamp_s(T(-R(2, 0)), -1.0, 1.0);
  return {atan2(R(2, 1), R(2, 2)), asin(s), atan2(R(1, 0), R(0, 0))};
}

extern template class Dynamics<double>;

}  // namespace subsim

#include "model/dynamics_impl.h"
