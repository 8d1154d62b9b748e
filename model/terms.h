// SPDX-License-Identifier: BSD-3-Clause
// The coefficient table: every hydrodynamic coefficient the model knows, with the equation it
// enters, its monomial, its length exponent for the prime conversion (spec §1.4) and its group.
//
// One table drives the vehicle loader (which names exist, which are required), the prime to
// dimensional conversion (C = (rho/2) l^k C'), the force assembly (one loop over the active
// terms) and, later, the fitter and the sensitivity code, which address coefficients by name.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace subsim {

enum class Eq { X = 0, Y = 1, Z = 2, K = 3, M = 4, N = 5 };

// Monomials of the polynomial terms. Names spell the product; `ds` is the mean stern-plane angle
// (δss + δsp)/2 used by published sets that have a single stern-plane angle (NPS AUV II).
// `vs`, `ws` are the crossflow velocities at the control surfaces (spec §3.1).
enum class Mono : int {
  qq,
  rr,
  rp,
  vr,
  wq,
  vv,
  ww,
  pp,
  vp,
  vq,
  wr,
  vw,
  qr,
  pq,  // rate and velocity products
  uw,
  uq,
  uv,
  ur,
  up,
  wp,
  uu,  // with u
  u_absu,
  u_absv,
  u_absw,
  v_absv,
  w_absw,
  p_absp,
  q_absq,
  r_absr,  // quadratic drag forms
  v_R,
  w_R,
  absw_R,  // v·√(v²+w²), w·√(v²+w²), |w|·√(v²+w²)
  uu_dr,
  uu_dss,
  uu_dsp,
  uu_db,  // u²δ
  uu_dr2,
  uu_dss2,
  uu_dsp2,
  uu_db2,  // u²δ²
  uu_ds2,  // u²·ds² (mean stern-plane angle)
  uw_dss,
  uw_dsp,
  uw_db,
  uw_ds,  // u w δ
  uq_dss,
  uq_dsp,
  uq_db,
  uq_ds,  // u q δ
  uv_dr,
  ur_dr,  // u v δr, u r δr
  vs_absvs,
  ws_absws,  // fin crossflow drag (zero-speed terms, §3.4)
  k4s,
  k8s,  // β_s²(u²+v_s²+w_s²)·sin(4φ_s), ·sin(8φ_s) (§3.3 K)
  absu_v,
  absu_w,
  absu_p,
  absu_q,
  absu_r,   // |u|·v etc.: the passive mode's diagonal damping
  special,  // not a plain monomial (race and vortex terms; own code)
  count
};
constexpr int kMonoCount = static_cast<int>(Mono::count);

enum class Group {
  AddedMass,   // mass matrix A (§2.2)
  Hull,        // Revised Standard polynomial DRHS (§3.3), weighted by LOFRAC
  Eta,         // propeller-race correction of the Revised EOM: multiplied by (η − 1) or ε (§3.3)
  HighAngle,   // zero-speed terms ZRHS (§3.4), weighted by UPFRAC (augmented model)
  Race,        // race EOM of §7.4 (augmented model)
  Vortex,      // sail vortex coefficient K_i (§8)
  Crossflow,   // pure drag coefficients C_D of the constant-C_D integral (§4.3); no l factor
  RaceFactor,  // race factor k, forward and reversed flow (§6.2, §6.4); pure numbers
};

// For added-mass entries: which acceleration the coefficient multiplies (column of A).
enum class Accel { none = -1, udot = 0, vdot = 1, wdot = 2, pdot = 3, qdot = 4, rdot = 5 };

struct TermInfo {
  std::string_view name;  // spec code name, e.g. "YRU"
  Eq eq;
  Mono mono;
  int k;  // length exponent: dimensional = (rho/2) l^k * prime (k = 0: pure number, no rho/2)
  Group group;
  bool required;
  Accel accel;
  std::string_view doc;  // monomial and published name
};

// The whole table, in a fixed order; a term's index in it is its id.
const std::vector<TermInfo>& term_table();
// Id of a term by name, or nullopt.
std::optional<int> term_id(std::string_view name);
// Levenshtein distance between two names (the nearest-name suggestions of coefficients and of
// shipped files).
size_t edit_distance(std::string_view a, std::string_view b);
// The coefficient a misspelt name most likely means: the same name in another case, else the
// nearest by edit distance (at most 2 edits, and fewer than half the name's letters); "" if none.
std::string nearest_coefficient(std::string_view name);
// "unknown coefficient `NAME`", with "; did you mean `X`?" when nearest_coefficient finds one.
std::string unknown_coefficient_text(std::string_view name);
// Id of a term that must exist (throws std::logic_error otherwise: a programming error).
int term_id_or_die(std::string_view name);
int term_count();

}  // namespace subsim
