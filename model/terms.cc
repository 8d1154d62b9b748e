// SPDX-License-Identifier: BSD-3-Clause
#include "model/terms.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace subsim {
namespace {

using E = Eq;
using M = Mono;
using G = Group;
using A = Accel;

// clang-format off
// name, equation, monomial, k, group, required, acceleration, doc
const std::vector<TermInfo> kTable = {
  // ---- added mass (§2.2), A-matrix entries ----
  {"XUDOT", E::X, M::special, 3, G::AddedMass, true,  A::udot, "X'_u̇ u̇"},
  {"YVDOT", E::Y, M::special, 3, G::AddedMass, true,  A::vdot, "Y'_v̇ v̇"},
  {"YPDOT", E::Y, M::special, 4, G::AddedMass, false, A::pdot, "Y'_ṗ ṗ"},
  {"YRDOT", E::Y, M::special, 4, G::AddedMass, false, A::rdot, "Y'_ṙ ṙ"},
  {"ZWDOT", E::Z, M::special, 3, G::AddedMass, true,  A::wdot, "Z'_ẇ ẇ"},
  {"ZQDOT", E::Z, M::special, 4, G::AddedMass, false, A::qdot, "Z'_q̇ q̇"},
  {"KVDOT", E::K, M::special, 4, G::AddedMass, false, A::vdot, "K'_v̇ v̇"},
  {"KPDOT", E::K, M::special, 5, G::AddedMass, true,  A::pdot, "K'_ṗ ṗ"},
  {"KRDOT", E::K, M::special, 5, G::AddedMass, false, A::rdot, "K'_ṙ ṙ"},
  {"MWDOT", E::M, M::special, 4, G::AddedMass, false, A::wdot, "M'_ẇ ẇ"},
  {"MQDOT", E::M, M::special, 5, G::AddedMass, true,  A::qdot, "M'_q̇ q̇"},
  {"NVDOT", E::N, M::special, 4, G::AddedMass, false, A::vdot, "N'_v̇ v̇"},
  {"NPDOT", E::N, M::special, 5, G::AddedMass, false, A::pdot, "N'_ṗ ṗ"},
  {"NRDOT", E::N, M::special, 5, G::AddedMass, true,  A::rdot, "N'_ṙ ṙ"},

  // ---- X (DRHS1, §3.3) ----
  {"XQQ",     E::X, M::qq,      4, G::Hull, false, A::none, "X'_qq q²"},
  {"XRR",     E::X, M::rr,      4, G::Hull, false, A::none, "X'_rr r²"},
  {"XRP",     E::X, M::rp,      4, G::Hull, false, A::none, "X'_rp r p"},
  {"XVR",     E::X, M::vr,      3, G::Hull, false, A::none, "X'_vr v r"},
  {"XWQ",     E::X, M::wq,      3, G::Hull, false, A::none, "X'_wq w q"},
  {"XVV",     E::X, M::vv,      2, G::Hull, false, A::none, "X'_vv v²"},
  {"XWW",     E::X, M::ww,      2, G::Hull, false, A::none, "X'_ww w²"},
  {"XW",      E::X, M::uw,      2, G::Hull, false, A::none, "X'_w u w"},
  {"XQ",      E::X, M::uq,      3, G::Hull, false, A::none, "X'_q u q"},
  {"XDSSDSS", E::X, M::uu_dss2, 2, G::Hull, false, A::none, "X'_δsδs u²δss² (starboard plane)"},
  {"XDSPDSP", E::X, M::uu_dsp2, 2, G::Hull, false, A::none, "X'_δsδs u²δsp² (port plane)"},
  {"XDRDR",   E::X, M::uu_dr2,  2, G::Hull, false, A::none, "X'_δrδr u²δr²"},
  {"XDBDB",   E::X, M::uu_db2,  2, G::Hull, false, A::none, "X'_δbδb u²δb²"},
  {"XWDSS",   E::X, M::uw_dss,  2, G::Hull, false, A::none, "X'_wδs u w δss"},
  {"XWDSP",   E::X, M::uw_dsp,  2, G::Hull, false, A::none, "X'_wδs u w δsp"},
  {"XQDSS",   E::X, M::uq_dss,  3, G::Hull, false, A::none, "X'_qδs u q δss"},
  {"XQDSP",   E::X, M::uq_dsp,  3, G::Hull, false, A::none, "X'_qδs u q δsp"},
  {"XVDR",    E::X, M::uv_dr,   2, G::Hull, false, A::none, "X'_vδr u v δr"},
  {"XRDR",    E::X, M::ur_dr,   3, G::Hull, false, A::none, "X'_rδr u r δr"},
  {"XPP",     E::X, M::pp,      4, G::Hull, false, A::none, "X'_pp p² (2510)"},
  {"XVP",     E::X, M::vp,      3, G::Hull, false, A::none, "X'_vp v p (2510)"},
  {"XUABU",   E::X, M::u_absu,  2, G::Hull, false, A::none, "X'_u|u| u|u| (axial drag, Prestero)"},
  {"XWDB",    E::X, M::uw_db,   2, G::Hull, false, A::none, "X'_wδb u w δb (2510)"},
  {"XQDB",    E::X, M::uq_db,   3, G::Hull, false, A::none, "X'_qδb u q δb (2510)"},
  {"XQDSN",   E::X, M::uq_ds,   3, G::Eta,  false, A::none, "X'_qδsη u q δs·ε (2510, mean plane)"},
  {"XWDSN",   E::X, M::uw_ds,   2, G::Eta,  false, A::none, "X'_wδsη u w δs·ε (2510, mean plane)"},
  {"XDSDSN",  E::X, M::uu_ds2,  2, G::Eta,  false, A::none, "X'_δsδsη u²δs²·ε (2510, mean plane)"},

  // ---- Y (DRHS2) ----
  {"YPABP",  E::Y, M::p_absp, 4, G::Hull, false, A::none, "Y'_p|p| p|p|"},
  {"YPQ",    E::Y, M::pq,     4, G::Hull, false, A::none, "Y'_pq p q"},
  {"YRU",    E::Y, M::ur,     3, G::Hull, true,  A::none, "Y'_r u r"},
  {"YPU",    E::Y, M::up,     3, G::Hull, false, A::none, "Y'_p u p"},
  {"YWP",    E::Y, M::wp,     3, G::Hull, false, A::none, "Y'_wp w p"},
  {"YSTAR",  E::Y, M::uu,     2, G::Hull, false, A::none, "Y'_* u²"},
  {"YVU",    E::Y, M::uv,     2, G::Hull, true,  A::none, "Y'_v u v"},
  {"YVABVR", E::Y, M::v_R,    2, G::Hull, false, A::none, "Y'_v|v|R v√(v²+w²)"},
  {"YDR",    E::Y, M::uu_dr,  2, G::Hull, false, A::none, "Y'_δr u²δr"},
  {"YDRN",   E::Y, M::uu_dr,  2, G::Eta,  false, A::none, "Y'_δrη u²δr(η−1)"},
  {"YVABVU", E::Y, M::u_absv, 2, G::Hull, false, A::none, "u|v| (added)"},
  {"YVV",    E::Y, M::vv,     2, G::Hull, false, A::none, "Y'_vv v² (added)"},
  {"YVABV",  E::Y, M::v_absv, 2, G::Hull, false, A::none, "Y'_v|v| v|v| (2510)"},
  {"YRABR",  E::Y, M::r_absr, 4, G::Hull, false, A::none, "Y'_r|r| r|r| (2510)"},
  {"YVQ",    E::Y, M::vq,     3, G::Hull, false, A::none, "Y'_vq v q (2510)"},
  {"YWR",    E::Y, M::wr,     3, G::Hull, false, A::none, "Y'_wr w r (2510)"},
  {"YVW",    E::Y, M::vw,     2, G::Hull, false, A::none, "Y'_vw v w (2510)"},
  {"YQR",    E::Y, M::qr,     4, G::Hull, false, A::none, "Y'_qr q r (2510)"},

  // ---- Z (DRHS3) ----
  {"ZQU",    E::Z, M::uq,     3, G::Hull, true,  A::none, "Z'_q u q"},
  {"ZWU",    E::Z, M::uw,     2, G::Hull, true,  A::none, "Z'_w u w"},
  {"ZABWU",  E::Z, M::u_absw, 2, G::Hull, false, A::none, "Z'_|w| u|w|"},
  {"ZVP",    E::Z, M::vp,     3, G::Hull, false, A::none, "Z'_vp v p"},
  {"ZSTAR",  E::Z, M::uu,     2, G::Hull, false, A::none, "Z'_* u²"},
  {"ZDSS",   E::Z, M::uu_dss, 2, G::Hull, false, A::none, "Z'_δs u²δss (starboard plane)"},
  {"ZDSSN",  E::Z, M::uu_dss, 2, G::Eta,  false, A::none, "Z'_δsη u²δss(η−1)"},
  {"ZDSP",   E::Z, M::uu_dsp, 2, G::Hull, false, A::none, "Z'_δs u²δsp (port plane)"},
  {"ZDSPN",  E::Z, M::uu_dsp, 2, G::Eta,  false, A::none, "Z'_δsη u²δsp(η−1)"},
  {"ZDB",    E::Z, M::uu_db,  2, G::Hull, false, A::none, "Z'_δb u²δb"},
  {"ZWW",    E::Z, M::absw_R, 2, G::Hull, false, A::none, "Z'_ww |w|√(v²+w²)"},
  {"ZQABQ",  E::Z, M::q_absq, 4, G::Hull, false, A::none, "Z'_q|q| q|q| (2510)"},
  {"ZWABW",  E::Z, M::w_absw, 2, G::Hull, false, A::none, "Z'_w|w| w|w| (AMBIG-35)"},
  {"ZWABWR", E::Z, M::w_R,    2, G::Hull, false, A::none, "Z'_w|w|R w√(v²+w²) (optional, AMBIG-35)"},
  {"ZPR",    E::Z, M::rp,     4, G::Hull, false, A::none, "Z'_rp p r"},
  {"ZVV",    E::Z, M::vv,     2, G::Hull, false, A::none, "Z'_vv v² (2510)"},
  {"ZVR",    E::Z, M::vr,     3, G::Hull, false, A::none, "Z'_vr v r (2510)"},
  {"ZPP",    E::Z, M::pp,     4, G::Hull, false, A::none, "Z'_pp p² (2510)"},
  {"ZRR",    E::Z, M::rr,     4, G::Hull, false, A::none, "Z'_rr r² (2510)"},
  {"ZQN",    E::Z, M::uq,     3, G::Eta,  false, A::none, "Z'_qη u q·ε (2510)"},
  {"ZWN",    E::Z, M::uw,     2, G::Eta,  false, A::none, "Z'_wη u w·ε (2510)"},

  // ---- K (DRHS4) ----
  {"KPU",    E::K, M::up,     4, G::Hull, true,  A::none, "K'_p u p"},
  {"KRU",    E::K, M::ur,     4, G::Hull, false, A::none, "K'_r u r"},
  {"KQR",    E::K, M::qr,     5, G::Hull, false, A::none, "K'_qr q r"},
  {"KWP",    E::K, M::wp,     4, G::Hull, false, A::none, "K'_wp w p"},
  {"KSTAR",  E::K, M::uu,     3, G::Hull, false, A::none, "K'_* u²"},
  {"KVU",    E::K, M::uv,     3, G::Hull, false, A::none, "K'_v u v"},
  {"KPABP",  E::K, M::p_absp, 5, G::Hull, false, A::none, "K'_p|p| p|p| (also in ZRHS4)"},
  {"KDR",    E::K, M::uu_dr,  3, G::Hull, false, A::none, "K'_δr u²δr"},
  {"KDRN",   E::K, M::uu_dr,  3, G::Eta,  false, A::none, "K'_δrη u²δr(η−1)"},
  {"KDSS",   E::K, M::uu_dss, 3, G::Hull, false, A::none, "u²δss (differential planes)"},
  {"KDSP",   E::K, M::uu_dsp, 3, G::Hull, false, A::none, "u²δsp (differential planes)"},
  {"KWR",    E::K, M::wr,     4, G::Hull, false, A::none, "K'_wr w r"},
  {"K4S",    E::K, M::k4s,    3, G::Hull, false, A::none, "K'_4S β_s²(u²+v_s²+w_s²) sin 4φ_s"},
  {"K8S",    E::K, M::k8s,    3, G::Hull, false, A::none, "K'_8S β_s²(u²+v_s²+w_s²) sin 8φ_s"},
  {"KVQ",    E::K, M::vq,     4, G::Hull, false, A::none, "K'_vq v q (2510)"},
  {"KVW",    E::K, M::vw,     3, G::Hull, false, A::none, "K'_vw v w (2510)"},
  {"KPQ",    E::K, M::pq,     5, G::Hull, false, A::none, "K'_pq p q (2510)"},
  {"KDB",    E::K, M::uu_db,  3, G::Hull, false, A::none, "K'_δb u²δb (2510)"},
  {"KPN",    E::K, M::up,     4, G::Eta,  false, A::none, "K'_pη u p·ε (2510)"},
  {"KI",     E::K, M::special,3, G::Vortex, false, A::none, "K'_i u v_FW(t−τ_T) (sail vortex)"},

  // ---- M (DRHS5) ----
  {"MQU",    E::M, M::uq,     4, G::Hull, true,  A::none, "M'_q u q"},
  {"MWU",    E::M, M::uw,     3, G::Hull, true,  A::none, "M'_w u w"},
  {"MSTAR",  E::M, M::uu,     3, G::Hull, false, A::none, "M'_* u²"},
  {"MWABWR", E::M, M::w_R,    3, G::Hull, false, A::none, "M'_w|w|R w√(v²+w²)"},
  {"MABWU",  E::M, M::u_absw, 3, G::Hull, false, A::none, "M'_|w| u|w|"},
  {"MWW",    E::M, M::absw_R, 3, G::Hull, false, A::none, "M'_ww |w|√(v²+w²)"},
  {"MRP",    E::M, M::rp,     5, G::Hull, false, A::none, "M'_rp r p"},
  {"MDSS",   E::M, M::uu_dss, 3, G::Hull, false, A::none, "M'_δs u²δss"},
  {"MDSSN",  E::M, M::uu_dss, 3, G::Eta,  false, A::none, "M'_δsη u²δss(η−1)"},
  {"MDSP",   E::M, M::uu_dsp, 3, G::Hull, false, A::none, "M'_δs u²δsp"},
  {"MDSPN",  E::M, M::uu_dsp, 3, G::Eta,  false, A::none, "M'_δsη u²δsp(η−1)"},
  {"MDB",    E::M, M::uu_db,  3, G::Hull, false, A::none, "M'_δb u²δb"},
  {"MQABQ",  E::M, M::q_absq, 5, G::Hull, false, A::none, "M'_q|q| q|q| (2510)"},
  {"MWABW",  E::M, M::w_absw, 3, G::Hull, false, A::none, "M'_w|w| w|w| (2510)"},
  {"MVP",    E::M, M::vp,     4, G::Hull, false, A::none, "M'_vp v p"},
  {"MVV",    E::M, M::vv,     3, G::Hull, false, A::none, "M'_vv v² (2510)"},
  {"MVR",    E::M, M::vr,     4, G::Hull, false, A::none, "M'_vr v r (2510)"},
  {"MPP",    E::M, M::pp,     5, G::Hull, false, A::none, "M'_pp p² (2510)"},
  {"MRR",    E::M, M::rr,     5, G::Hull, false, A::none, "M'_rr r² (2510)"},
  {"MQN",    E::M, M::uq,     4, G::Eta,  false, A::none, "M'_qη u q·ε (2510)"},
  {"MWN",    E::M, M::uw,     3, G::Eta,  false, A::none, "M'_wη u w·ε (2510)"},

  // ---- N (DRHS6) ----
  {"NPQ",    E::N, M::pq,     5, G::Hull, false, A::none, "N'_pq p q"},
  {"NPU",    E::N, M::up,     4, G::Hull, false, A::none, "N'_p u p"},
  {"NRU",    E::N, M::ur,     4, G::Hull, true,  A::none, "N'_r u r"},
  {"NSTAR",  E::N, M::uu,     3, G::Hull, false, A::none, "N'_* u²"},
  {"NVU",    E::N, M::uv,     3, G::Hull, true,  A::none, "N'_v u v"},
  {"NVABVR", E::N, M::v_R,    3, G::Hull, false, A::none, "N'_v|v|R v√(v²+w²)"},
  {"NDR",    E::N, M::uu_dr,  3, G::Hull, false, A::none, "N'_δr u²δr"},
  {"NDRN",   E::N, M::uu_dr,  3, G::Eta,  false, A::none, "N'_δrη u²δr(η−1)"},
  {"NWP",    E::N, M::wp,     4, G::Hull, false, A::none, "N'_wp w p"},
  {"NABVU",  E::N, M::u_absv, 3, G::Hull, false, A::none, "u|v| (added)"},
  {"NVV",    E::N, M::vv,     3, G::Hull, false, A::none, "N'_vv v² (added)"},
  {"NVABV",  E::N, M::v_absv, 3, G::Hull, false, A::none, "N'_v|v| v|v| (2510)"},
  {"NRABR",  E::N, M::r_absr, 5, G::Hull, false, A::none, "N'_r|r| r|r| (2510)"},
  {"NVQ",    E::N, M::vq,     4, G::Hull, false, A::none, "N'_vq v q (2510)"},
  {"NWR",    E::N, M::wr,     4, G::Hull, false, A::none, "N'_wr w r (2510)"},
  {"NVW",    E::N, M::vw,     3, G::Hull, false, A::none, "N'_vw v w (2510)"},
  {"NQR",    E::N, M::qr,     5, G::Hull, false, A::none, "N'_qr q r (2510)"},

  // ---- zero-speed (high-angle) fin terms, ZRHS (§3.4) ----
  {"YHVABV", E::Y, M::vs_absvs, 2, G::HighAngle, false, A::none, "Y'_HV|V| v_s|v_s|"},
  {"ZHWABW", E::Z, M::ws_absws, 2, G::HighAngle, false, A::none, "Z'_HW|W| w_s|w_s|"},
  {"KHVABV", E::K, M::vs_absvs, 3, G::HighAngle, false, A::none, "K'_HV|V| v_s|v_s| (AMBIG-13)"},
  {"MHWABW", E::M, M::ws_absws, 3, G::HighAngle, false, A::none, "M'_HW|W| w_s|w_s|"},
  {"NHVABV", E::N, M::vs_absvs, 3, G::HighAngle, false, A::none, "N'_HV|V| v_s|v_s|"},

  // ---- propeller-race EOM (§7.4); evaluated by the augmented model ----
  {"XDRE2",   E::X, M::special, 2, G::Race, false, A::none, "X_dre2 δre² c_r²"},
  {"XDSSE2",  E::X, M::special, 2, G::Race, false, A::none, "X_dsse2 δsse² c_s²"},
  {"XDSPE2",  E::X, M::special, 2, G::Race, false, A::none, "X_dspe2 δspe² c_s²"},
  {"YDRE",    E::Y, M::special, 2, G::Race, false, A::none, "Y_dre [(c_r−c_r0)(−v−x_s r)+δr c_r²]"},
  {"YDRE3",   E::Y, M::special, 2, G::Race, false, A::none, "Y_dre3 δre³ c_r²"},
  {"YDRE3R",  E::Y, M::special, 2, G::Race, false, A::none, "Y_dre3 reversed flow"},
  {"ZDSSE",   E::Z, M::special, 2, G::Race, false, A::none, "Z_dsse [(c_s−c_s0)(x_s q−w)+δss c_s²]"},
  {"ZDSPE",   E::Z, M::special, 2, G::Race, false, A::none, "Z_dspe [(c_s−c_s0)(x_s q−w)+δsp c_s²]"},
  {"ZDSSE3",  E::Z, M::special, 2, G::Race, false, A::none, "Z_dsse3 δsse³ c_s²"},
  {"ZDSPE3",  E::Z, M::special, 2, G::Race, false, A::none, "Z_dspe3 δspe³ c_s²"},
  {"ZDSSE3R", E::Z, M::special, 2, G::Race, false, A::none, "Z_dsse3 reversed flow"},
  {"ZDSPE3R", E::Z, M::special, 2, G::Race, false, A::none, "Z_dspe3 reversed flow"},
  {"KDRE",    E::K, M::special, 3, G::Race, false, A::none, "K_dre (rudder)"},
  {"KDRE3",   E::K, M::special, 3, G::Race, false, A::none, "K_dre3 δre³ c_r²"},
  {"KDSSE",   E::K, M::special, 3, G::Race, false, A::none, "K_dsse (starboard plane)"},
  {"KDSPE",   E::K, M::special, 3, G::Race, false, A::none, "K_dspe (port plane)"},
  {"KDSSE3",  E::K, M::special, 3, G::Race, false, A::none, "K_dsse3 δsse³ c_s²"},
  {"KDSPE3",  E::K, M::special, 3, G::Race, false, A::none, "K_dspe3 δspe³ c_s²"},
  {"KDSSE3R", E::K, M::special, 3, G::Race, false, A::none, "K_dsse3 reversed flow"},
  {"KDSPE3R", E::K, M::special, 3, G::Race, false, A::none, "K_dspe3 reversed flow"},
  {"MDSSE",   E::M, M::special, 3, G::Race, false, A::none, "M_dsse [(c_s−c_s0)(x_s q−w)+δss c_s²]"},
  {"MDSPE",   E::M, M::special, 3, G::Race, false, A::none, "M_dspe [(c_s−c_s0)(x_s q−w)+δsp c_s²]"},
  {"MDSSE3",  E::M, M::special, 3, G::Race, false, A::none, "M_dsse3 δsse³ c_s²"},
  {"MDSPE3",  E::M, M::special, 3, G::Race, false, A::none, "M_dspe3 δspe³ c_s²"},
  {"MDSSE3R", E::M, M::special, 3, G::Race, false, A::none, "M_dsse3 reversed flow"},
  {"MDSPE3R", E::M, M::special, 3, G::Race, false, A::none, "M_dspe3 reversed flow"},
  {"NDRE",    E::N, M::special, 3, G::Race, false, A::none, "N_dre [(c_r−c_r0)(−v−x_s r)+δr c_r²]"},
  {"NDRE3",   E::N, M::special, 3, G::Race, false, A::none, "N_dre3 δre³ c_r²"},
  {"NDRE3R",  E::N, M::special, 3, G::Race, false, A::none, "N_dre3 reversed flow"},

  // ---- constant-C_D crossflow (§4.3): pure numbers, rho/2 applied in the integral ----
  {"CDY", E::Y, M::special, 0, G::Crossflow, false, A::none, "C_D for Y crossflow"},
  {"CDZ", E::Z, M::special, 0, G::Crossflow, false, A::none, "C_D for Z crossflow"},
  {"CDM", E::M, M::special, 0, G::Crossflow, false, A::none, "C_D for M crossflow"},
  {"CDN", E::N, M::special, 0, G::Crossflow, false, A::none, "C_D for N crossflow"},

  // ---- race factor k (§6.2): from race.k_forward/k_reversed or the Savart table ----
  {"KFWD", E::X, M::special, 0, G::RaceFactor, false, A::none, "race factor k, race ahead"},
  {"KREV", E::X, M::special, 0, G::RaceFactor, false, A::none, "race factor k, race reversed"},
  {"DELIM", E::X, M::special, 0, G::RaceFactor, false, A::none, "effective-angle limit with the race ahead, rad (0.70, spec §7.3)"},
  {"DELIMR", E::X, M::special, 0, G::RaceFactor, false, A::none, "effective-angle limit with the race reversed, rad (0.43, spec §7.3)"},
};
// clang-format on

const std::unordered_map<std::string_view, int>& index() {
  static const std::unordered_map<std::string_view, int> idx = [] {
    std::unordered_map<std::string_view, int> m;
    for (size_t i = 0; i < kTable.size(); ++i) m.emplace(kTable[i].name, static_cast<int>(i));
    return m;
  }();
  return idx;
}

}  // namespace

const std::vector<TermInfo>& term_table() { return kTable; }

int term_count() { return static_cast<int>(kTable.size()); }

std::optional<int> term_id(std::string_view name) {
  auto it = index().find(name);
  if (it == index().end()) return std::nullopt;
  return it->second;
}

int term_id_or_die(std::string_view name) {
  auto id = term_id(name);
  if (!id) throw std::logic_error("unknown coefficient name in code: " + std::string(name));
  return *id;
}

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);  // one row at a time
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string nearest_coefficient(std::string_view name) {
  auto upper = [](std::string_view s) {
    std::string u(s);
    for (auto& ch : u) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return u;
  };
  const std::string want = upper(name);
  std::string best;
  size_t best_d = std::numeric_limits<size_t>::max();
  for (const auto& t : term_table()) {
    const std::string n(t.name);
    const size_t d = n == want ? 0 : edit_distance(want, n);
    if (d < best_d) best_d = d, best = n;
  }
  if (best_d == 0 || (best_d <= 2 && 2 * best_d < want.size())) return best;
  return {};
}

std::string unknown_coefficient_text(std::string_view name) {
  const std::string near = nearest_coefficient(name);
  return "unknown coefficient `" + std::string(name) + "`" + (near.empty() ? "" : "; did you mean `" + near + "`?");
}

}  // namespace subsim
