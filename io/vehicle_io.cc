// SPDX-License-Identifier: BSD-3-Clause
#include "io/vehicle_io.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <type_traits>

#include "io/provenance.h"
#include "model/race.h"

namespace subsim {

void read_pid_gains(MapReader& r, PidGains& g, double unit) {
  g.kp = r.number("kp", 0.0) * unit;
  g.ki = r.number("ki", 0.0) * unit;
  g.kd = r.number("kd", 0.0) * unit;
  if (g.kp < 0 || g.ki < 0 || g.kd < 0)
    r.error("kp", "gains must be >= 0 (the sign comes from the vehicle's control derivatives)");
}

namespace {

void read_constants(MapReader& top, Vehicle& v) {
  if (v.units == Units::SI) v.constants = Constants{1025.0, 9.81, 1.19e-6, 0.514444, 1.0};
  auto c = top.map("constants");
  if (!c) return;
  v.constants.rho = c->positive("rho", v.constants.rho);
  v.constants.g = c->positive("g", v.constants.g);
  v.constants.nu = c->positive("nu", v.constants.nu);
  c->finish();
}

void read_mass(MapReader& top, Vehicle& v) {
  auto m = top.map("mass", true);
  if (!m) return;
  v.weight = m->positive("weight");
  v.buoyancy = m->positive("buoyancy");
  auto cg = m->vector("cg", 3), cb = m->vector("cb", 3);
  std::copy(cg.begin(), cg.end(), v.cg.begin());
  std::copy(cb.begin(), cb.end(), v.cb.begin());
  if (auto in = m->map("inertia", true)) {
    v.ixx = in->positive("ixx");
    v.iyy = in->positive("iyy");
    v.izz = in->positive("izz");
    v.ixy = in->number("ixy", 0.0);
    v.iyz = in->number("iyz", 0.0);
    v.ixz = in->number("ixz", 0.0);
    // A body's inertia tensor (products I_xy = Σ m x y, docs/files.md) is positive definite and
    // its principal moments obey the triangle inequality: no mass distribution gives another.
    const double a = v.ixx, b = v.iyy, c = v.izz, d = v.ixy, e = v.iyz, f = v.ixz;
    const double m2 = a * b - d * d, m3 = a * (b * c - e * e) - d * (d * c - e * f) + f * (d * e - b * f);
    if (std::isfinite(m3) && !(m2 > 0 && m3 > 0))
      in->error("ixx", "the inertia tensor is not positive definite (with its products ixy, iyz, ixz): no body has it");
    else if (std::isfinite(m3) && d == 0 && e == 0 && f == 0 &&
             (a > (b + c) * (1 + 1e-9) || b > (a + c) * (1 + 1e-9) || c > (a + b) * (1 + 1e-9)))
      in->error("ixx", "each moment of inertia must be at most the sum of the other two (ixx " + std::to_string(a) +
                           ", iyy " + std::to_string(b) + ", izz " + std::to_string(c) + "): no body has these");
    in->finish();
  }
  m->finish();
}

void read_hull(MapReader& top, Vehicle& v) {
  auto g = top.map("geometry", true);
  if (g) {
    v.x_stern = g->number("x_stern");
    v.x_forward = g->number("x_forward");
    g->finish();
  }
  auto h = top.map("hull");
  if (!h) return;
  auto rows = h->rows("offsets", 3, 3);
  // XOFF_in: distance aft of the forward perpendicular, strictly increasing (spec §4.1).
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && !(rows[i][0] > rows[i - 1][0])) {
      h->error("offsets", "hull offsets out of order: row " + std::to_string(i) + " (distance aft of FP " +
                              std::to_string(rows[i][0]) + ") is not aft of row " + std::to_string(i - 1));
      rows.clear();
      break;
    }
    if (rows[i][1] < 0 || rows[i][2] < 0) {
      h->error("offsets", "row " + std::to_string(i) + ": half-breadth and half-height must be >= 0");
      rows.clear();
      break;
    }
  }
  v.hull.clear();
  for (auto it = rows.rbegin(); it != rows.rend(); ++it)  // reverse: ascending body x
    v.hull.push_back({v.x_forward - (*it)[0], 2.0 * (*it)[1], 2.0 * (*it)[2]});
  std::vector<double> xs;
  for (const auto& s : v.hull) xs.push_back(s.x);
  v.simpson_weights = simpson_weights(xs);
  if (h->has("cd_re_table")) {
    auto t = h->rows("cd_re_table", 2, 2);
    std::vector<double> re, cd;
    for (auto& r : t) re.push_back(r[0]), cd.push_back(r[1]);
    try {
      if (!t.empty()) v.cd_of_re = Table1D(re, cd);
    } catch (const std::exception& e) {
      h->error("cd_re_table", std::string("non-monotonic table: ") + e.what());
    }
  }
  h->finish();
}

Table1D make_table(MapReader& r, const std::string& key, std::vector<double> x, std::vector<double> y) {
  try {
    return Table1D(std::move(x), std::move(y));
  } catch (const std::exception& e) {
    r.error(key, std::string("non-monotonic table: ") + e.what());
    return {};
  }
}

void read_rihsim(MapReader& p, Vehicle& v) {
  auto& r = v.propulsion.rihsim;
  r.diameter = p.positive("diameter");
  r.wake = p.number("wake_fraction", 0.0);
  r.thrust_deduction = p.number("thrust_deduction", 0.0);
  r.wake_beta = p.number("wake_beta", 0.0);
  r.thrust_beta = p.number("thrust_beta", 0.0);
  r.shaft_efficiency = p.positive("shaft_efficiency", 1.0);
  r.shaft_inertia = p.positive("shaft_inertia");
  // Open water: rows [J, KT, 10·KQ] (AMBIG-21: KQ tabulated times ten). J = -0.0 means bollard
  // astern (JB = -1).
  auto ow = p.rows("open_water", 3, 2);
  struct Node {
    double jb, j, kt, kq;
  };
  std::vector<Node> nodes;
  for (auto& row : ow) {
    const double j = row[0];
    const double s = std::signbit(j) ? -1.0 : 1.0;
    nodes.push_back({s / std::sqrt(1.0 + j * j), j, row[1], 0.1 * row[2]});
  }
  std::sort(nodes.begin(), nodes.end(), [](auto& a, auto& b) { return a.jb < b.jb; });
  std::vector<double> jb, ktt, kqq, kt;
  for (auto& n : nodes) {
    jb.push_back(n.jb);
    ktt.push_back(n.kt * n.jb * n.jb);
    kqq.push_back(n.kq * n.jb * n.jb);
    kt.push_back(n.kt);
    r.table_j.push_back(n.j);
    r.table_kt.push_back(n.kt);
    r.table_kq.push_back(n.kq);
  }
  if (!nodes.empty()) {
    r.ktt = make_table(p, "open_water", jb, ktt);
    if (!r.ktt.empty()) {  // the same abscissae: one error message for a bad table, not three
      r.kqq = make_table(p, "open_water", jb, kqq);
      r.kt_raw = make_table(p, "open_water", jb, kt);
    }
    // (Only from tables that were read: a bad table leaves them empty and its error recorded.)
    if (!r.ktt.empty() && !r.kqq.empty() && jb.front() <= -1.0 + 1e-12 && jb.back() >= 1.0 - 1e-12) {
      const double t_ahead = r.ktt(1.0), q_ahead = r.kqq(1.0);
      const double rt = t_ahead > 0 ? -r.ktt(-1.0) / t_ahead : 0, rq = q_ahead > 0 ? -r.kqq(-1.0) / q_ahead : 0;
      if (rt > 0) r.astern_thrust_ratio = rt;
      if (rq > 0) r.astern_torque_ratio = rq;
    }
  }
  // Self propulsion: rows [speed (kt), rpm, EHP, SHP] (power in the file's power unit).
  auto sp = p.rows("self_propulsion", 4, 2);
  std::vector<double> spd, rpm, e_v2;
  for (auto& row : sp) {
    r.sp_speed_kt.push_back(row[0]);
    r.sp_rpm.push_back(row[1]);
    r.sp_ehp.push_back(row[2]);
    r.sp_shp.push_back(row[3]);
    spd.push_back(row[0]);
    rpm.push_back(row[1]);
  }
  if (!sp.empty()) {
    if (sp.front()[0] != 0.0 || sp.front()[1] != 0.0)
      p.error("self_propulsion", "the first row must be speed 0 kt at 0 rpm");
    for (size_t i = 0; i < sp.size(); ++i) {
      const double kt = sp[i][0];
      e_v2.push_back(kt > 0 ? sp[i][2] / (kt * kt) : 0.0);
    }
    if (e_v2.size() > 1) e_v2[0] = e_v2[1];  // EHP/V² at V = 0: continue the first segment
    r.ehp_over_v2 = make_table(p, "self_propulsion", spd, e_v2);
    r.rpm_of_speed = make_table(p, "self_propulsion", spd, rpm);
    r.speed_of_rpm = make_table(p, "self_propulsion", rpm, spd);
  }
  if (auto c = p.map("command_speed")) {  // PROPOPT 4 (spec §5.5)
    r.has_fxp = true;
    auto a = c->vector("a", 4), b = c->vector("b", 4), cc = c->vector("c", 4);
    auto div = c->vector("eta_divisions", 3), dx = c->vector("delta_x", 3);
    auto e = c->vector("eta_c", 4);
    std::copy(a.begin(), a.end(), r.fxp_a.begin());
    std::copy(b.begin(), b.end(), r.fxp_b.begin());
    std::copy(cc.begin(), cc.end(), r.fxp_c.begin());
    std::copy(div.begin(), div.end(), r.fxp_div.begin());
    std::copy(dx.begin(), dx.end(), r.delx.begin());
    std::copy(e.begin(), e.end(), r.etac.begin());
    c->finish();
  }
}

void read_propulsion(MapReader& top, Vehicle& v) {
  auto p = top.map("propulsion");
  if (!p) return;
  const std::string kind = p->choice("model", {"none", "rihsim", "eta", "quadratic"});
  v.propulsion.x_prop = p->number("x_prop", 0.0);
  if (kind == "none") {
    v.propulsion.kind = PropulsionKind::None;
  } else if (kind == "rihsim") {
    v.propulsion.kind = PropulsionKind::Rihsim;
    if (auto r = p->map("rihsim", true)) {
      read_rihsim(*r, v);
      r->finish();
    }
  } else if (kind == "eta") {
    v.propulsion.kind = PropulsionKind::EtaModel;
    if (auto e = p->map("eta", true)) {
      v.propulsion.eta.k_eta = e->positive("k_eta");
      v.propulsion.eta.cd0 = e->number("cd0");
      v.propulsion.eta.ct = e->positive("ct");
      e->finish();
    }
  } else if (kind == "quadratic") {
    v.propulsion.kind = PropulsionKind::Quadratic;
    if (auto q = p->map("quadratic", true)) {
      v.propulsion.quad.t_nn = q->number("t_nn");
      v.propulsion.quad.q_nn = q->number("q_nn", 0.0);
      q->finish();
    }
  }
  p->finish();
}

void read_race(MapReader& top, Vehicle& v) {
  auto r = top.map("race");
  if (!r) return;
  auto& g = v.race;
  g.present = true;
  g.rudder_area_top = r->positive("rudder_area_top");
  g.rudder_area_bottom = r->positive("rudder_area_bottom");
  g.rudder_in_race_top = r->number("rudder_in_race_top");
  g.rudder_in_race_bottom = r->number("rudder_in_race_bottom");
  g.stern_area = r->positive("stern_plane_area");
  g.stern_in_race = r->number("stern_plane_in_race");
  if (g.rudder_in_race_top < 0 || g.rudder_in_race_top > g.rudder_area_top)
    r->error("rudder_in_race_top", "must lie between 0 and rudder_area_top");
  if (g.rudder_in_race_bottom < 0 || g.rudder_in_race_bottom > g.rudder_area_bottom)
    r->error("rudder_in_race_bottom", "must lie between 0 and rudder_area_bottom");
  if (g.stern_in_race < 0 || g.stern_in_race > g.stern_area)
    r->error("stern_plane_in_race", "must lie between 0 and stern_plane_area");
  if (r->has("k_forward") || r->has("k_reversed")) {
    g.k_given = true;
    g.k_forward = r->number("k_forward");
    g.k_reversed = r->number("k_reversed");
  }
  r->finish();
}

}  // namespace

bool is_race_factor(const std::string& name) { return name == "KFWD" || name == "KREV"; }

std::string coefficient_key(const std::string& name) {
  if (is_race_factor(name)) return name == "KFWD" ? "race.k_forward" : "race.k_reversed";
  return "coefficients." + name;
}

// actuators: {rudder: {max: deg, rate: deg/s, lag: s}, stern_planes, bow_planes, shaft: {max: rpm,
// rate: rpm/s, lag: s}}; every key optional. The file's keys and units, for reading and writing.
namespace {
template <typename A>
auto actuator_keys(A& a) {
  using L = std::conditional_t<std::is_const_v<A>, const ActuatorLimits, ActuatorLimits>;
  struct Key {
    const char* name;
    L* limits;
    double unit;  // file unit -> internal
  };
  return std::array<Key, 4>{Key{"rudder", &a.rudder, kDegToRad}, Key{"stern_planes", &a.stern, kDegToRad},
                            Key{"bow_planes", &a.bow, kDegToRad}, Key{"shaft", &a.shaft, 1.0}};
}
}  // namespace

void read_actuators(MapReader& top, Actuators& act) {
  auto a = top.map("actuators");
  if (!a) return;
  for (const auto& k : actuator_keys(act)) {
    auto r = a->map(k.name);
    if (!r) continue;
    const bool surface = k.limits != &act.shaft;
    if (r->has("max")) {
      k.limits->max = r->positive("max") * k.unit;
      if (surface && k.limits->max > 90.0 * kDegToRad)
        r->error("max",
                 "a control surface turns at most 90 deg either way, got " + round_trip_text(k.limits->max / k.unit));
    }
    if (r->has("rate")) k.limits->rate = r->positive("rate") * k.unit;
    if (r->has("lag")) {
      k.limits->lag = r->positive("lag");
      if (k.limits->lag > 1e3) r->error("lag", "expected a time constant of at most 1000 s");
    }
    r->finish();
  }
  a->finish();
}

std::string round_trip_text(double x) {
  char b[64];
  for (int p = 15; p <= 17; ++p) {
    std::snprintf(b, sizeof b, "%.*g", p, x);
    if (std::strtod(b, nullptr) == x) break;
  }
  return b;
}

std::string actuators_yaml(const Actuators& act) {
  std::string out;
  for (const auto& k : actuator_keys(act)) {
    const ActuatorLimits& l = *k.limits;
    if (!l.limited()) continue;
    std::vector<std::string> items;
    if (std::isfinite(l.max)) items.push_back("max: " + round_trip_text(l.max / k.unit));
    if (std::isfinite(l.rate)) items.push_back("rate: " + round_trip_text(l.rate / k.unit));
    if (l.lag > 0) items.push_back("lag: " + round_trip_text(l.lag));
    out += std::string("  ") + k.name + ": {";
    for (size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
    out += "}\n";
  }
  return out.empty() ? out : "actuators:\n" + out;
}

namespace {

// autopilot_gains: {heading: {kp, ki, kd}, pitch: {...}, depth: {...}, speed: {...}}. Depth gains
// are in degrees of pitch per length unit in the file (radians here).
void read_autopilot_gains(MapReader& top, Vehicle& v) {
  auto a = top.map("autopilot_gains");
  if (!a) return;
  auto one = [&](const char* key, std::optional<PidGains>& g, double unit) {
    auto r = a->map(key);
    if (!r) return;
    g.emplace();
    read_pid_gains(*r, *g, unit);
    r->finish();
  };
  one("heading", v.autopilot_gains.heading, 1.0);
  one("pitch", v.autopilot_gains.pitch, 1.0);
  one("depth", v.autopilot_gains.depth, kDegToRad);
  one("speed", v.autopilot_gains.speed, 1.0);
  one("roll", v.autopilot_gains.roll, 1.0);
  a->finish();
}

void read_sail(MapReader& top, Vehicle& v) {
  auto r = top.map("sail_vortex");
  if (!r) return;
  auto& s = v.sail;
  s.present = true;
  s.x_fw = r->number("x_fw");
  s.z_fw = r->number("z_fw");
  s.x25 = r->number("x25");
  s.x_vend = r->number("x_vend");
  s.x_tail = r->number("x_tail");
  s.start1 = r->number("start1", 0.0);
  s.start2 = r->number("start2", 0.0);
  s.beta_st = r->number("beta_st_deg", 90.0) * 3.14159265358979323846 / 180.0;
  s.z_hcl = r->number("z_hcl", 0.0);
  s.cl_bar = r->number("cl_bar");
  s.umin = r->number("u_min", 5.0) * v.constants.knot;
  if (!(s.x_vend < s.x_fw)) r->error("x_vend", "must lie aft of x_fw");
  r->finish();
}

void read_coefficients(MapReader& top, Vehicle& v) {
  const int n = term_count();
  v.prime.assign(n, 0.0);
  v.given.assign(n, false);
  auto c = top.map("coefficients", true);
  if (!c) return;
  for (const std::string& key : c->keys_consuming_all()) {
    auto id = term_id(key);
    if (id && (key == "KFWD" || key == "KREV")) {
      c->error(key, "give the race factor as race.k_forward and race.k_reversed");
      continue;
    }
    if (!id) {
      const std::string near = nearest_coefficient(key);
      c->error(key, "unknown coefficient (see docs/model.md for the names)" +
                        (near.empty() ? std::string() : "; did you mean `" + near + "`?"));
      continue;
    }
    YAML::Node val = c->node(key);
    auto x = read_finite(val, c->where(key), c->errors());
    v.given[*id] = true;  // present, even if malformed (reported above, not again as missing)
    if (x) v.prime[*id] = *x;
  }
  for (int i = 0; i < n; ++i) {
    const auto& t = term_table()[i];
    if (t.required && !v.given[i])
      top.errors().add(c->where() + ": missing required coefficient `" + std::string(t.name) + "` (" +
                       std::string(t.doc) + ")");
  }
}

// `priors: {NAME: {sigma: S, source: TEXT}}` or `NAME: S`, σ on the prime.
void read_priors(MapReader& top, Vehicle& v) {
  auto pr = top.map("priors");
  if (!pr) return;
  for (const std::string& key : pr->keys_consuming_all()) {
    const auto id = term_id(key);
    if (!id) {
      const std::string near = nearest_coefficient(key);
      pr->error(key, "unknown coefficient (see docs/model.md for the names)" +
                         (near.empty() ? std::string() : "; did you mean `" + near + "`?"));
      continue;
    }
    Vehicle::Prior p;
    YAML::Node val = pr->node(key);
    if (val.IsMap()) {
      MapReader m(val, top.file(), key_path(pr->path(), key), pr->errors());
      p.sigma = m.positive("sigma");
      p.source = m.string("source", std::string());
      m.finish();
    } else {
      const auto x = read_finite(val, pr->where(key), pr->errors());
      if (x && !(*x > 0)) pr->error(key, "expected a positive σ (on the prime) or {sigma, source}");
      if (x) p.sigma = *x;
    }
    if (p.sigma > 0) v.priors[*id] = p;
  }
  pr->finish();
}

}  // namespace

void read_model_options(MapReader& r, ModelOptions& o) {
  if (r.has("crosopt")) {
    const int c = r.integer("crosopt");
    if (c < 1 || c > 3)
      r.error("crosopt", "expected 1 (no crossflow), 2 (Revised) or 3 (blended)");
    else
      o.crosopt = static_cast<CrossflowOption>(c), o.crosopt_set = true;
  }
  if (r.has("race_model")) {
    o.race_model = r.choice("race_model", {"on", "off"}) == "on";
    o.race_set = true;
  }
  if (r.has("blend_angle")) {
    o.blend_max = r.choice("blend_angle", {"listing", "max"}) == "max";
    o.blend_set = true;
  }
  if (r.has("alpha_fold_astern")) {
    o.alpha_fold_astern = r.boolean("alpha_fold_astern", o.alpha_fold_astern);
    o.alpha_fold_set = true;
  }
  o.power_limit = r.boolean("power_limit", o.power_limit);
  if (r.has("passive")) {
    o.passive = r.boolean("passive", o.passive);
    o.passive_set = true;
  }
  if (r.has("eff_angle")) o.eff_angle_principal = r.choice("eff_angle", {"atan2", "principal"}) == "principal";
  o.fin_sign_auto = r.boolean("fin_sign_auto", o.fin_sign_auto);
  o.reversed_cubic = r.boolean("reversed_cubic", o.reversed_cubic);
  if (r.has("c0_rps")) o.c0_steady_at_speed = r.choice("c0_rps", {"current", "steady_at_speed"}) == "steady_at_speed";
  o.listing_stage1_lag = r.boolean("listing_stage1_lag", o.listing_stage1_lag);
  if (r.has("alpha_rule"))
    o.alpha_rule = r.choice("alpha_rule", {"robust", "listing"}) == "listing" ? AlphaRule::Listing : AlphaRule::Robust;
  if (r.has("eta_rule"))
    o.eta_rule = r.choice("eta_rule", {"signed", "listing"}) == "listing" ? EtaRule::Listing : EtaRule::Signed;
  if (r.has("prop_torque_sign")) {
    const double s = r.number("prop_torque_sign");
    if (s != 1.0 && s != -1.0) r.error("prop_torque_sign", "expected +1 or -1");
    o.prop_torque_sign = s;
  }
  o.full_rigid_body = r.boolean("full_rigid_body", o.full_rigid_body);
  o.arap_roll_term = r.boolean("arap_roll_term", o.arap_roll_term);
  o.eta_c_factor = r.boolean("eta_c_factor", o.eta_c_factor);
  if (r.has("jb_rule")) {
    const std::string j = r.choice("jb_rule", {"blend", "slime", "signed"});
    o.jb_rule = j == "slime" ? JbRule::Slime : j == "signed" ? JbRule::Signed : JbRule::Blend;
  }
  if (r.has("vortex_mode")) {
    const std::string m = r.choice("vortex_mode", {"off", "fixed_end", "peel_off"});
    o.vortex_mode = m == "off" ? VortexMode::Off : m == "fixed_end" ? VortexMode::FixedEnd : VortexMode::PeelOff;
  }
  o.vortex_listing_quirks = r.boolean("vortex_listing_quirks", o.vortex_listing_quirks);
  o.ki_times_u = r.boolean("ki_times_u", o.ki_times_u);
}

Vehicle load_vehicle(const std::string& path, const std::vector<Override>& overrides) {
  YAML::Node root = load_yaml_file(path);
  provenance_note_role("vehicle", path);
  ErrorList errors;
  apply_overrides(root, overrides, "vehicle", errors);
  errors.throw_if_any();

  Vehicle v;
  v.file = path;
  MapReader top(root, path, "", errors);
  v.name = top.string("name");
  v.description = top.string("description", std::string());
  v.units = top.choice("units", {"fss", "si"}) == "si" ? Units::SI : Units::FootSlugSecond;
  read_constants(top, v);
  v.length = top.positive("length");
  if (v.length > 0 && !(v.length >= 1e-3 && v.length <= 1e4))
    top.error("length", "expected 0.001 to 10000 (the vehicle's length in m or ft), got " + round_trip_text(v.length));
  if (top.has("design_speed")) v.design_speed = top.positive("design_speed");
  read_mass(top, v);
  if (v.length >= 1e-3 && v.length <= 1e4)
    for (const auto& [key, r] : {std::pair<const char*, const std::array<double, 3>*>{"cg", &v.cg}, {"cb", &v.cb}})
      for (double x : *r)
        if (!(std::abs(x) <= v.length)) {
          top.error("mass",
                    std::string("mass.") + key + ": " + round_trip_text(x) +
                        " lies more than a vehicle length from the origin; expected a point inside the vehicle");
          break;
        }
  read_hull(top, v);
  read_propulsion(top, v);
  read_race(top, v);
  read_sail(top, v);
  read_actuators(top, v.actuators);
  read_autopilot_gains(top, v);
  if (auto o = top.map("options")) {
    read_model_options(*o, v.options);
    o->finish();
  }
  read_coefficients(top, v);
  read_priors(top, v);
  top.finish();
  errors.throw_if_any();

  // Race factor k into the coefficient slots (so that it can be fitted like a coefficient):
  // as given, or from the Savart table at x' = 2(x_s − x_p)/D propeller radii (spec §6.4).
  if (v.race.present && v.propulsion.kind == PropulsionKind::Rihsim) {
    double kf = v.race.k_forward, kr = v.race.k_reversed;
    if (!v.race.k_given) {
      kf = savart_k_table()(2.0 * (v.x_stern - v.propulsion.x_prop) / v.propulsion.rihsim.diameter);
      kr = 1.0 - kf;
    }
    v.prime[term_id_or_die("KFWD")] = kf;
    v.prime[term_id_or_die("KREV")] = kr;
  }
  // The effective-angle limits (spec §7.3), held as coefficients so that they can be ranked
  // and fitted: 0.70 rad with the race ahead, 0.43 rad reversed, unless the file gives them.
  for (const auto& [name, value] : {std::pair<const char*, double>{"DELIM", 0.70}, {"DELIMR", 0.43}}) {
    const int id = term_id_or_die(name);
    if (!v.given[id]) v.prime[id] = value;
  }
  convert_primes(v);
  if (v.cd_of_re.empty()) v.cd_of_re = default_cd_of_re();
  v.sail.cl = 0.5 * v.constants.rho * v.length * v.sail.cl_bar;
  if (v.options.vortex_mode != VortexMode::Off && !v.sail.present)
    throw InputError({path + ": options.vortex_mode: the vortex model needs a sail_vortex section"});
  return v;
}

}  // namespace subsim
