// SPDX-License-Identifier: BSD-3-Clause
// The coefficient table: names unique, every length exponent follows the rule of spec §1.4, and
// the prime conversion applies it.
#include "model/terms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "test_util.h"

namespace subsim {
namespace {

// Number of angular-rate factors (p, q, r) in each monomial, written out independently of the
// model code.
int rate_factors(Mono m) {
  static const std::map<Mono, int> n = {
      {Mono::qq, 2},     {Mono::rr, 2},       {Mono::rp, 2},       {Mono::vr, 1},      {Mono::wq, 1},
      {Mono::vv, 0},     {Mono::ww, 0},       {Mono::pp, 2},       {Mono::vp, 1},      {Mono::vq, 1},
      {Mono::wr, 1},     {Mono::vw, 0},       {Mono::qr, 2},       {Mono::pq, 2},      {Mono::uw, 0},
      {Mono::uq, 1},     {Mono::uv, 0},       {Mono::ur, 1},       {Mono::up, 1},      {Mono::wp, 1},
      {Mono::uu, 0},     {Mono::u_absu, 0},   {Mono::u_absv, 0},   {Mono::u_absw, 0},  {Mono::v_absv, 0},
      {Mono::w_absw, 0}, {Mono::p_absp, 2},   {Mono::q_absq, 2},   {Mono::r_absr, 2},  {Mono::v_R, 0},
      {Mono::w_R, 0},    {Mono::absw_R, 0},   {Mono::uu_dr, 0},    {Mono::uu_dss, 0},  {Mono::uu_dsp, 0},
      {Mono::uu_db, 0},  {Mono::uu_dr2, 0},   {Mono::uu_dss2, 0},  {Mono::uu_dsp2, 0}, {Mono::uu_db2, 0},
      {Mono::uu_ds2, 0}, {Mono::uw_dss, 0},   {Mono::uw_dsp, 0},   {Mono::uw_db, 0},   {Mono::uw_ds, 0},
      {Mono::uq_dss, 1}, {Mono::uq_dsp, 1},   {Mono::uq_db, 1},    {Mono::uq_ds, 1},   {Mono::uv_dr, 0},
      {Mono::ur_dr, 1},  {Mono::vs_absvs, 0}, {Mono::ws_absws, 0}, {Mono::k4s, 0},     {Mono::k8s, 0},
  };
  auto it = n.find(m);
  EXPECT_NE(it, n.end()) << "monomial without a rate count: " << static_cast<int>(m);
  return it == n.end() ? -99 : it->second;
}

int base_exponent(Eq e) { return e == Eq::X || e == Eq::Y || e == Eq::Z ? 2 : 3; }

TEST(TermTable, NamesAreUnique) {
  std::set<std::string_view> seen;
  for (const auto& t : term_table()) EXPECT_TRUE(seen.insert(t.name).second) << t.name;
}

TEST(TermTable, LengthExponentsFollowTheRuleOfSection1_4) {
  for (const auto& t : term_table()) {
    int expected = 0;
    switch (t.group) {
      case Group::Crossflow:
      case Group::RaceFactor:
        expected = 0;  // pure numbers, no l factor
        break;
      case Group::AddedMass: {
        const bool angular = t.accel == Accel::pdot || t.accel == Accel::qdot || t.accel == Accel::rdot;
        expected = base_exponent(t.eq) + (angular ? 2 : 1);
        break;
      }
      case Group::Race:
      case Group::Vortex:
        expected = base_exponent(t.eq);  // products of velocities and angles only
        break;
      default:
        expected = base_exponent(t.eq) + rate_factors(t.mono);
    }
    EXPECT_EQ(t.k, expected) << t.name;
  }
}

TEST(TermTable, SpecExamplesOfSection1_4) {
  // X_qq q² -> l⁴; Y_r u r -> l³; K_p|p| -> l⁵; N_v̇ -> l⁴; M_q̇ -> l⁵; Y_δr u²δr -> l²; K_4S -> l³.
  const std::map<std::string, int> ex = {{"XQQ", 4},   {"YRU", 3}, {"KPABP", 5}, {"NVDOT", 4},
                                         {"MQDOT", 5}, {"YDR", 2}, {"K4S", 3}};
  for (const auto& [n, k] : ex) EXPECT_EQ(term_table()[term_id_or_die(n)].k, k) << n;
}

TEST(TermTable, NpsAuv2ExtraTermsExist) {
  for (const char* n :
       {"XPP", "XRP", "XVP", "YVQ", "YWR", "YVW", "YQR", "ZVV", "ZVR", "ZPP", "ZRR",   "KVQ", "KWR", "KVW", "KPQ",
        "MVV", "MVR", "MPP", "MRR", "NVQ", "NWR", "NVW", "NQR", "ZDB", "MDB", "XQDSN", "ZQN", "MWN", "KPN"})
    EXPECT_TRUE(term_id(n).has_value()) << n;
}

// A misspelt coefficient gets the name it most likely means: another case, a letter dropped,
// doubled or swapped; a name far from every coefficient gets no suggestion.
TEST(TermTable, AMisspeltNameSuggestsTheNearest) {
  EXPECT_EQ(nearest_coefficient("ndr"), "NDR");
  EXPECT_EQ(nearest_coefficient("XUABUU"), "XUABU");  // a letter doubled
  EXPECT_EQ(nearest_coefficient("XUAUB"), "XUABU");   // two letters swapped: two edits
  EXPECT_EQ(nearest_coefficient("QQQQQQQQ"), "");
  EXPECT_EQ(nearest_coefficient("Q"), "");  // one letter: any one-edit match would be a guess
  EXPECT_EQ(unknown_coefficient_text("mqu"), "unknown coefficient `mqu`; did you mean `MQU`?");
  EXPECT_EQ(unknown_coefficient_text("QQQQQQQQ"), "unknown coefficient `QQQQQQQQ`");
  // Every name is its own nearest.
  for (const auto& t : term_table()) EXPECT_EQ(nearest_coefficient(t.name), std::string(t.name));
}

TEST(PrimeConversion, DimensionalIsHalfRhoLToTheK) {
  Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));
  const double q = 0.5 * v.constants.rho;
  const double l = v.length;
  EXPECT_NEAR(v.coefficient("XQQ"), q * std::pow(l, 4) * -1.5e-2, 1e-9);
  EXPECT_NEAR(v.coefficient("YVU"), q * l * l * -1.0e-1, 1e-9);
  EXPECT_NEAR(v.coefficient("MQDOT"), q * std::pow(l, 5) * -1.7e-2, 1e-6);
  EXPECT_DOUBLE_EQ(v.coefficient("CDY"), 0.5);  // pure number
}

}  // namespace
}  // namespace subsim
