// SPDX-License-Identifier: BSD-3-Clause
// The constant vehicle model: everything read from a vehicle file, converted once to the
// dimensional form the equations use (spec §1.4). Built by load_vehicle(); never changed by a
// run. Per-run data (state, held values, outputs) live in the simulator.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/actuator.h"
#include "model/table.h"
#include "model/terms.h"

namespace subsim {

enum class Units { FootSlugSecond, SI };

struct Constants {
  double rho = 1.9905;      // fluid density (AMBIG-49)
  double g = 32.2;          // gravity
  double nu = 1.2e-5;       // kinematic viscosity
  double knot = 1.6878;     // speed units per knot (KNTOF)
  double power_unit = 550;  // power-table unit in force·length/s (hp = 550 ft·lbf/s; W = 1)
};

// Model flags of spec §11.1 that the Revised model uses (the augmented model adds its own).
enum class AlphaRule { Listing, Robust };
enum class EtaRule { Listing, Signed };
enum class CrossflowOption { None = 1, Revised = 2, Blended = 3 };
enum class VortexMode { Off, FixedEnd, PeelOff };
enum class JbRule { Blend, Slime, Signed };

struct ModelOptions {
  // crosopt and race_model default per model (revised: 2 and off; augmented: 3 and on) unless
  // a file sets them (the *_set flags record that).
  CrossflowOption crosopt = CrossflowOption::Revised;
  bool crosopt_set = false;
  bool race_model = false;  // §3.5: race EOM on, η and linear δ terms off
  bool race_set = false;
  // AMBIG-10: blend on max(|α|, |β|) (continuous in the state and the coefficients) or with the
  // listing's β precedence; unless a file sets it, max in the consistent mode, the listing's rule
  // in the listing mode.
  bool blend_max = false;
  bool blend_set = false;
  bool alpha_fold_astern = false;  // AMBIG-11: α' = atan(w/|u|)
  bool alpha_fold_set = false;
  // The consistent mode's passive equations (docs/model.md, "Passivity"): symmetric added mass,
  // Kirchhoff terms at full weight, |u| in the diagonal damping, axial drag unblended, α folded
  // astern, and no power from the hull's own forces. On in the consistent mode unless a file
  // sets `passive: false`; never in the listing mode.
  bool passive = false;
  bool passive_set = false;
  bool power_limit = true;           // passive mode: take out the power the hull's own forces would deliver
  bool eff_angle_principal = false;  // AMBIG-14: principal arctan instead of atan2
  bool fin_sign_auto = true;         // AMBIG-17: σ from the coefficient signs
  bool reversed_cubic = true;        // AMBIG-16: the *3R cubic coefficients when c <= 0
  bool c0_steady_at_speed = false;   // AMBIG-23: c0 from the steady rps at the current speed
  bool listing_stage1_lag = true;    // AMBIG-53: listing mode's stage 1 uses the previous race
  AlphaRule alpha_rule = AlphaRule::Robust;
  EtaRule eta_rule = EtaRule::Signed;
  double prop_torque_sign = +1.0;            // AMBIG-29: +1 listing, -1 Feldman
  bool full_rigid_body = true;               // AMBIG-30
  bool arap_roll_term = false;               // AMBIG-28 (listing duplicate K4S)
  bool eta_c_factor = false;                 // AMBIG-19: use (Cη − 1) with the command-speed model
  JbRule jb_rule = JbRule::Blend;            // AMBIG-22: reading the open-water table moving astern
  VortexMode vortex_mode = VortexMode::Off;  // AMBIG-31 (needs sail_vortex in the vehicle)
  bool vortex_listing_quirks = false;        // AMBIG-31: the listing's arm and end correction
  bool ki_times_u = true;                    // AMBIG-27: K_i u v_FW (Feldman) or K_i v_FW
};

// Options a maneuver sets over its vehicle's (`options:` in a maneuver file): the values read,
// and the file keys given (model_option_keys() names them); apply_to copies the given ones.
struct ModelOptionsOverlay {
  ModelOptions values;
  std::vector<std::string> given;
  void apply_to(ModelOptions& o) const;
};
// Every key of an `options:` mapping, in the order the files document them.
const std::vector<std::string>& model_option_keys();

struct HullStation {
  double x;  // body x (positive forward), ascending
  double b;  // full breadth
  double h;  // full height
};

enum class PropulsionKind {
  None,       // no propulsor (gliders, towed bodies, tests)
  Rihsim,     // K_T/K_Q four-quadrant tables, shaft, wake, EHP drag (spec §5)
  EtaModel,   // Healey & Lienard's η-model (NPS AUV II)
  Quadratic,  // T = t_nn n|n|, Q = q_nn n|n| (constant-coefficient thrusters, Prestero/Allen)
};

// Spec §5: RIHSIM propulsion data, preprocessed (§5.2).
struct RihsimPropulsion {
  double diameter = 0, wake = 0, thrust_deduction = 0, wake_beta = 0, thrust_beta = 0;
  double shaft_efficiency = 1, shaft_inertia = 0;  // η_s, I_DT
  // Open-water curves on the β-form coordinate JB (ascending): KTT = KT·JB², KQQ = KQ·JB².
  Table1D ktt, kqq, kt_raw;
  // Backing astern (V_a < 0, n < 0) is read as the ahead curve for the mirrored flow times these:
  // the table's bollard-astern over bollard-ahead KTT and KQQ (JB = −1 over JB = +1), 1 when the
  // table does not reach JB = −1 (jb_rule: blend; docs/model.md).
  double astern_thrust_ratio = 1, astern_torque_ratio = 1;
  std::vector<double> table_j, table_kt, table_kq;  // as given (for reports and tests)
  // Self-propulsion table (speed in knots, ascending): rpm, EHP and SHP in power units.
  std::vector<double> sp_speed_kt, sp_rpm, sp_ehp, sp_shp;
  Table1D ehp_over_v2;   // EHP/V² against knots (EHP ∝ V³ makes this near linear)
  Table1D rpm_of_speed;  // knots -> rpm (steady self-propulsion)
  Table1D speed_of_rpm;  // rpm -> knots (its inverse; u_c for η)
  // Command-speed model (PROPOPT 4, §5.5): Feldman/2510 F_xp coefficients.
  bool has_fxp = false;
  std::array<double, 4> fxp_a{}, fxp_b{}, fxp_c{};
  std::array<double, 3> fxp_div{}, delx{};
  std::array<double, 4> etac{};  // ETAC6..ETAC9
};

struct EtaModelPropulsion {
  double k_eta = 0.012;  // η = k_eta·n/u, n in rad/s
  double cd0 = 0;        // X_prop' = Cd0 (|η|η − 1)
  double ct = 0;         // Ct = ct·|η|η  (Healey: 0.008 L²/2)
};

struct QuadraticPropulsion {
  double t_nn = 0;  // thrust per (rad/s)²
  double q_nn = 0;  // roll moment on the vehicle per (rad/s)² (enters K with prop_torque_sign)
};

struct Propulsion {
  PropulsionKind kind = PropulsionKind::None;
  double x_prop = 0;  // propeller x (body)
  RihsimPropulsion rihsim;
  EtaModelPropulsion eta;
  QuadraticPropulsion quad;
};

// Propeller-race geometry for the augmented model (spec §6.2); carried by vehicle files now.
struct RaceGeometry {
  bool present = false;
  double rudder_area_top = 0, rudder_area_bottom = 0;        // AREATR, AREABR
  double rudder_in_race_top = 0, rudder_in_race_bottom = 0;  // ARRCTR, ARRCBR
  double stern_area = 0, stern_in_race = 0;                  // AREAST, ARRCST
  bool k_given = false;
  double k_forward = 0, k_reversed = 0;  // race factor k, overriding the Savart table when given
};

// Sail vortex geometry and lift (spec §8). Positions are body x and z (z negative above).
// An autopilot loop's PID gains (docs/maneuvers.md): kp, ki (per second), kd (seconds), in the
// units of the loop (heading and pitch: rad of fin per rad of error; depth: rad of pitch per
// length unit; speed: rpm per speed unit).
struct PidGains {
  double kp = 0, ki = 0, kd = 0;
};
// Gains a vehicle carries for the autopilots of maneuvers that do not give their own.
struct AutopilotGains {
  std::optional<PidGains> heading, depth, pitch, speed, roll;
};
// The vehicle's actuators (docs/files.md): the rudder, the stern planes (both), the bow planes
// and the shaft (its rpm). Default: no limit.
struct Actuators {
  ActuatorLimits rudder, stern, bow, shaft;
};

struct SailVortex {
  bool present = false;
  double x_fw = 0, z_fw = 0;                   // sail reference point (quarter chord, 42 % span)
  double x25 = 0;                              // sail quarter-chord x (tail interaction)
  double x_vend = 0;                           // normal end of the vortex integration
  double x_tail = 0;                           // control-surface x
  double start1 = 0, start2 = 0, beta_st = 0;  // peel-off law (beta_st in rad)
  double z_hcl = 0;                            // z of the line of action of the side force (roll moment)
  double cl_bar = 0;                           // C̄_L (nondimensional); CL = (ρ/2) l C̄_L
  double cl = 0;                               // dimensional CL
  double umin = 8.44;                          // below this forward speed the vortex is off (listing UMIN, 5 kt)
};

struct Vehicle {
  std::string name;
  std::string file;
  std::string description;
  Units units = Units::FootSlugSecond;
  Constants constants;
  double length = 0;  // reference length l of the primes (SLEN)
  // The speed the vehicle is designed to run at (speed units; 0: not given). A maneuver's
  // `u_design_fraction` asks for a fraction of it.
  double design_speed = 0;

  double weight = 0, buoyancy = 0;  // W, B
  std::array<double, 3> cg{}, cb{};
  double ixx = 0, iyy = 0, izz = 0, ixy = 0, iyz = 0, ixz = 0;
  double mass() const { return weight / constants.g; }

  double x_stern = 0;    // control-surface quarter chord (XSTERN)
  double x_forward = 0;  // forward perpendicular x (XFORWARD)

  std::vector<HullStation> hull;        // ascending x
  std::vector<double> simpson_weights;  // composite (non-uniform) Simpson weights over `hull`

  // Coefficients, indexed by term id: primes as given, dimensional (C = (rho/2) l^k C'), scale.
  std::vector<double> prime;
  std::vector<double> dimensional;
  std::vector<double> scale;
  std::vector<bool> given;
  // Prior σ of coefficients (primes), from the file's `priors:` (written by `subsim estimate`
  // with each method's error; `subsim fit --priors-from` takes them with the file's values as
  // the means). Indexed by term id; the simulator does not use them.
  struct Prior {
    double sigma = 0;
    std::string source;
  };
  std::map<int, Prior> priors;

  Propulsion propulsion;
  RaceGeometry race;
  SailVortex sail;
  Actuators actuators;
  AutopilotGains autopilot_gains;
  Table1D cd_of_re;  // local C_D(Re) for the zero-speed crossflow (augmented model)
  ModelOptions options;

  double coefficient(std::string_view name) const { return dimensional[term_id_or_die(name)]; }
  double prime_of(std::string_view name) const { return prime[term_id_or_die(name)]; }
};

// The default local C_D(Re) of a circular section: DNV-RP-C205 smooth cylinder at the listing's
// RETAB points (spec §4.4, reference data §7).
const Table1D& default_cd_of_re();

// (rho/2) l^k, with k = 0 meaning a pure number (scale 1).
double prime_scale(const Vehicle& v, int term);

// Recomputes `dimensional` and `scale` from `prime`, rho and l.
void convert_primes(Vehicle& v);

// Composite Simpson weights for arbitrary (ascending) abscissae: Simpson's rule on each pair of
// intervals (exact for quadratics on a non-uniform grid), the trapezoid on a last odd interval.
std::vector<double> simpson_weights(const std::vector<double>& x);

// Straight-line stability indices of spec §12 from the primes.
struct StabilityIndices {
  double gv, gh;
  double m_prime;
};
StabilityIndices stability_indices(const Vehicle& v);

}  // namespace subsim
