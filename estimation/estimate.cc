// SPDX-License-Identifier: BSD-3-Clause
#include "estimation/estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <tuple>

#include "io/input.h"
#include "io/vehicle_io.h"
#include "model/math.h"
#include "model/terms.h"

namespace subsim {
namespace {

// ∫ f(x) dx over [a, b] by Simpson's rule on n (even) intervals.
double integrate(const std::function<double(double)>& f, double a, double b, int n = 400) {
  if (!(b > a)) return 0.0;
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += f(a + i * h) * (i % 2 ? 4.0 : 2.0);
  return s * h / 3.0;
}

// The hull's ends, from the origin (positive forward).
double x_tail(const Geometry& g) { return g.origin_from_nose - g.offsets.back()[0]; }
double x_nose(const Geometry& g) { return g.origin_from_nose - g.offsets.front()[0]; }

// Sectional added mass of the hull, and of the hull with the fins where they are: Blevins (1979)
// Table 14-1, a circle with two fins of tip radius a, as Prestero (2001) eq. (3.26)-(3.28). The
// stern fins (cruciform or X: a four-fold symmetric section's added mass is the same in every
// direction) count in sway and heave; the bow planes in heave only; the sail, a single fin, in
// sway only, with half the two-fin section's excess over the circle, ½πρ(a − r²/a)².
enum class Motion { Sway, Heave };
double two_fin_section(double rho, double r, double a) {
  return kPi * rho * (a * a - r * r + std::pow(r, 4) / (a * a));
}
bool in_section(const FinSet& f, double x) { return x >= f.x_aft && x <= f.x_fore; }

double section_added_mass(const Geometry& g, double x, Motion m) {
  const double r = g.radius_at(x);
  if (in_section(g.fins, x)) return two_fin_section(g.rho, r, g.fins.span);
  if (m == Motion::Heave && g.bow_planes_present && in_section(g.bow_planes, x))
    return two_fin_section(g.rho, r, std::max(r, g.bow_planes.span));
  double s = kPi * g.rho * r * r;
  if (m == Motion::Sway && g.sail_present && in_section(g.sail, x)) {
    const double a = std::max(r, g.sail.span);
    s += 0.5 * kPi * g.rho * std::pow(a - r * r / a, 2);
  }
  return s;
}

// Integral over the hull of x^k times the sectional added mass, split at every station of the
// (piecewise-linear) offsets and at every appendage's ends, so that Simpson's rule is exact on
// each piece of the bare hull (a polynomial of degree 4 at most) and the pieces do not depend on
// which appendages there are.
double added_mass_moment(const Geometry& g, int k, Motion m) {
  auto f = [&](double x) { return std::pow(x, k) * section_added_mass(g, x, m); };
  const double xt = x_tail(g), xb = x_nose(g);
  std::vector<double> cuts = {xt, g.fins.x_aft, g.fins.x_fore, xb};
  for (const auto& o : g.offsets) cuts.push_back(g.origin_from_nose - o[0]);
  for (const auto* s : {g.sail_present ? &g.sail : nullptr, g.bow_planes_present ? &g.bow_planes : nullptr})
    if (s) cuts.push_back(s->x_aft), cuts.push_back(s->x_fore);
  for (auto& c : cuts) c = std::clamp(c, xt, xb);
  std::sort(cuts.begin(), cuts.end());
  double sum = 0;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) sum += integrate(f, cuts[i], cuts[i + 1], 40);
  return sum;
}

}  // namespace

// Lamb's axial added-mass coefficient k1 of a prolate spheroid of length l and diameter d
// (Lamb 1932 §373; Newman 1977 Table 4.4), which Prestero takes from Blevins for the equivalent
// ellipsoid: m_a = k1 ρ (4/3) π (l/2) (d/2)².
const std::vector<PriorRule>& prior_rules() {
  static const std::vector<PriorRule> rules = {
      {"hull added mass (strip theory, zeroth moment)",
       {"YVDOT", "ZWDOT", "XWQ", "XVR", "YWP", "ZVP"},
       0.30,
       "SUBOFF Zẇ' estimated 29 % above Roddy's (Config 1)"},
      {"added mass, first moment (strip theory)",
       {"MWDOT", "ZQDOT", "NVDOT", "YRDOT", "XQQ", "XRR", "YPQ", "ZPR", "MVP", "NWP"},
       1.35,
       "SUBOFF Mẇ' and Zq̇' are 2.0 and 2.3 times the estimates (Roddy Config 1): a difference of large fore and aft "
       "parts"},
      {"added mass, second moment (strip theory)",
       {"MQDOT", "NRDOT", "MRP", "NPQ"},
       0.30,
       "SUBOFF Mq̇' estimated 36 % above Roddy's (26 % of the estimate)"},
      {"axial added mass (Lamb's k1)",
       {"XUDOT"},
       0.30,
       "not measured on SUBOFF; ASSUMED as the hull's transverse added mass (30 %)"},
      {"roll added mass (fins as a plate)", {"KPDOT"}, 1.0, "not measured; ASSUMED 100 %"},
      {"body and fin lift (Hoerner, Whicker & Fehlner)",
       {"YVU", "ZWU"},
       0.50,
       "SUBOFF Zw' estimated 82 % above Roddy's (45 % of the estimate), ring wing 1 in Roddy's and not in the "
       "estimate"},
      {"lift moment with the Munk moment",
       {"MWU", "NVU"},
       0.55,
       "SUBOFF Mw' estimated 98 % above Roddy's (49 % of the estimate), ring wing in Roddy's only"},
      {"rotary damping (added mass and fin lift)",
       {"YRU", "ZQU", "MQU", "NRU"},
       5.5,
       "SUBOFF Zq' and Mq' are 4.9 and 6.4 times the estimates (Roddy Config 1, with the ring wing: the hull's own "
       "rotary lift is not in these methods)"},
      {"fin lift per deflection",
       {"YDR", "ZDSS", "ZDSP", "MDSS", "MDSP", "NDR", "ZDB", "MDB"},
       0.30,
       "SUBOFF: Roddy's Zδs' and Mδs' are 27 % and 25 % (of the estimates) above them (Config 1)"},
      {"crossflow drag (quadratic)",
       {"YVABV", "ZWABW", "MWABW", "NVABV", "YRABR", "ZQABQ", "MQABQ", "NRABR"},
       1.0,
       "not measured on SUBOFF; ASSUMED 100 % (the published REMUS sets differ from these by factors to 5)"},
      {"the sail's roll couplings (its lift at its height)",
       {"YPU", "NPU", "KVU", "KRU", "KPU"},
       1.0,
       "not measured (SUBOFF's sail height is not among the public data here); ASSUMED 100 %"},
      {"roll damping from the fins",
       {"KPABP"},
       1.0,
       "not measured; ASSUMED 100 % (Prestero's REMUS value is 1/6.6 of it)"},
      {"axial drag (friction line and form factor)",
       {"XUABU"},
       0.20,
       "SUBOFF at 5.93 kn: the ITTC 1957 line with the form factor within 0.4 % of Liu & Huang's towed bare hull, "
       "and 17 % below the fully appended model (sail and appendages are not in it)"},
  };
  return rules;
}

double ittc1957_cf(double re) { return 0.075 / std::pow(std::log10(re) - 2.0, 2); }

double prolate_spheroid_k1(double l, double d) {
  const double e = std::sqrt(1.0 - (d * d) / (l * l));
  const double a0 = 2.0 * (1.0 - e * e) / (e * e * e) * (0.5 * std::log((1.0 + e) / (1.0 - e)) - e);
  return a0 / (2.0 - a0);
}

namespace {

// Hull-fin lift slope of a fin of effective aspect ratio AR: Whicker & Fehlner (1958), as
// Prestero (2001) eq. (3.61): c_Lα = [1/(2π a0) + 1/(π AR)]⁻¹ with a0 = 0.9.
double fin_lift_slope(const FinSet& f) {
  if (f.lift_slope > 0) return f.lift_slope;
  return 1.0 / (1.0 / (2.0 * kPi * 0.9) + 1.0 / (kPi * f.aspect_ratio));
}

}  // namespace

YAML::Node bseries_propulsion(const Geometry& g, double xuu, std::vector<std::string>* notes) {
  const auto& p = g.propeller;
  const double D = p.diameter, w = p.wake_fraction, t = p.thrust_deduction;
  const bool si = g.units == Units::SI;
  const double knot = si ? 0.514444 : 1.6878, power_unit = si ? 1.0 : 550.0;
  // Self propulsion: T (1 − t) = −Xuu V² with T = ρ n² D⁴ K_T(J), J = V(1 − w)/(nD), so that
  // K_T(J)/J² = −Xuu / ((1 − t) ρ D² (1 − w)²) at every speed: one advance ratio J*.
  const double c = -xuu / ((1 - t) * g.rho * D * D * (1 - w) * (1 - w));
  const double j0 = bseries_zero_thrust_j(p.series);
  double lo = 0, hi = j0;
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (lo + hi);
    (bseries_kt(p.series, m) - c * m * m > 0 ? lo : hi) = m;
  }
  const double js = 0.5 * (lo + hi), kt = bseries_kt(p.series, js), kq = bseries_kq(p.series, js);
  YAML::Node r;
  r["diameter"] = D;
  r["wake_fraction"] = w;
  r["thrust_deduction"] = t;
  r["shaft_efficiency"] = p.shaft_efficiency;
  r["shaft_inertia"] = p.shaft_inertia;
  YAML::Node ow;
  const int n_ow = 12;
  for (int i = 0; i <= n_ow; ++i) {
    const double j = j0 * i / n_ow;
    YAML::Node row;
    row.push_back(j);
    row.push_back(std::max(0.0, bseries_kt(p.series, j)));
    row.push_back(10 * bseries_kq(p.series, j));
    row.SetStyle(YAML::EmitterStyle::Flow);
    ow.push_back(row);
  }
  r["open_water"] = ow;
  YAML::Node sp;
  const int n_sp = 8;
  for (int i = 0; i <= n_sp; ++i) {
    const double v = 2.0 * g.design_speed * i / n_sp, n = v * (1 - w) / (js * D);  // rps
    const double q = kq * g.rho * n * n * std::pow(D, 5);
    YAML::Node row;
    row.push_back(v / knot);
    row.push_back(60 * n);
    row.push_back(0.0);  // the resistance is in Xuu (fittable), not in the EHP column
    row.push_back(2 * kPi * n * q / p.shaft_efficiency / power_unit);
    row.SetStyle(YAML::EmitterStyle::Flow);
    sp.push_back(row);
  }
  r["self_propulsion"] = sp;
  YAML::Node out;
  out["model"] = "rihsim";
  out["x_prop"] = p.x;
  out["rihsim"] = r;
  if (notes) {
    const double n_d = g.design_speed * (1 - w) / (js * D), eta0 = js * kt / (2 * kPi * kq);
    char b[240];
    std::snprintf(
        b, sizeof b,
        "B%d-%.0f, P/D %.3g, D %.4g: self-propelled at J = %.4f (K_T %.4f, 10 K_Q %.4f, open-water efficiency "
        "%.3f), %.1f rpm at the design speed %.4g",
        p.series.blades, 100 * p.series.area_ratio, p.series.pitch_ratio, D, js, kt, 10 * kq, eta0, 60 * n_d,
        g.design_speed);
    notes->push_back(b);
    notes->push_back(
        "open water: Wageningen B-series polynomials (Bernitsas et al. 1981, Re 2e6), first quadrant only "
        "(J from 0 to zero thrust); astern and crashback need the propeller's four-quadrant data");
  }
  return out;
}

namespace {

// The geometry's checks before any estimate: a hull of 3 stations or more, longer than its
// diameter, surfaces whose tips clear the hull.
void check_estimable(const Geometry& g) {
  if (g.offsets.size() < 3) throw InputError({g.file + ": hull: fewer than 3 stations"});
  for (const auto& o : g.offsets)
    if (!(o[1] >= 0)) throw InputError({g.file + ": hull: a negative radius at " + std::to_string(o[0])});
  if (!(g.diameter > 0) || !(g.hull_length > g.diameter))
    throw InputError({g.file + ": hull: expected a hull longer than its diameter (length " +
                      std::to_string(g.hull_length) + ", diameter " + std::to_string(g.diameter) + ")"});
  const double r_fin = std::max(g.radius_at(g.fins.x_fore), g.radius_at(g.fins.x_aft));
  if (!(g.fins.span >= r_fin))
    throw InputError({g.file + ": fins.span: the fin tip (" + std::to_string(g.fins.span) +
                      ") must be outside the hull's radius at the fins (" + std::to_string(r_fin) + ")"});
  for (const auto& [name, s, present] : {std::tuple<const char*, const FinSet*, bool>{"sail", &g.sail, g.sail_present},
                                         {"bow_planes", &g.bow_planes, g.bow_planes_present}})
    if (present && !(s->span > g.radius_at(s->x_post)))
      throw InputError({g.file + ": " + name + ".span: the tip (" + std::to_string(s->span) +
                        ") must be outside the hull's radius there (" + std::to_string(g.radius_at(s->x_post)) + ")"});
}

// What every term group adds to: the estimates, and add(name, symbol, value, method) with the
// prime from the coefficient's length exponent.
struct TermSink {
  const Geometry& g;
  Estimates& e;
  // What every term group reads: the geometry and the estimates, ρ, ½ρ, the hull's length and
  // diameter, the fins and their post.
  struct View {
    const Geometry& g;
    Estimates& e;
    double rho, q, l, d;
    const FinSet& fin;
    double xf;
  };
  View view() const { return {g, e, g.rho, 0.5 * g.rho, g.hull_length, g.diameter, g.fins, g.fins.x_post}; }
  void operator()(const char* name, const char* symbol, double value, const std::string& method) const {
    const auto id = term_id(name);
    if (!id) throw std::logic_error(std::string("estimate: unknown coefficient ") + name);
    const double q = 0.5 * g.rho;
    const double scale = term_table()[*id].k == 0 ? 1.0 : q * std::pow(g.length, term_table()[*id].k);
    e.coefficients.push_back({name, symbol, value, value / scale, method, 0.0, 0.0, std::string()});
  }
};

// The added masses the other groups use.
struct AddedMass {
  double Xud, Yvd, Zwd, Zqd, Yrd;
};

// The added masses (strip theory, the equivalent spheroid, the fins in roll) and their Kirchhoff
// cross terms.
AddedMass added_mass_terms(TermSink& b) {
  [[maybe_unused]] auto [g, e, rho, q, l, d, fin, xf] = b.view();
  auto& add = b;
  // ---- added mass
  const std::string strip = "strip theory, Blevins (1979) sections with the fin-body section (Prestero 2001 §3.4)";
  const double Xud = -prolate_spheroid_k1(l, d) * rho * 4.0 / 3.0 * kPi * (l / 2) * (d / 2) * (d / 2);
  const double y0 = added_mass_moment(g, 0, Motion::Sway), y1 = added_mass_moment(g, 1, Motion::Sway),
               y2 = added_mass_moment(g, 2, Motion::Sway);
  const double z0 = added_mass_moment(g, 0, Motion::Heave), z1 = added_mass_moment(g, 1, Motion::Heave),
               z2 = added_mass_moment(g, 2, Motion::Heave);
  const double Yvd = -y0, Zwd = -z0, Mwd = z1, Zqd = z1, Nvd = -y1, Yrd = -y1, Mqd = -z2, Nrd = -y2;
  const double Kpd = -2.0 / kPi * rho * std::pow(fin.span, 4) * (fin.x_fore - fin.x_aft);
  add("XUDOT", "Xu̇", Xud, "equivalent prolate spheroid, Lamb's k1 (Newman 1977 Table 4.4; Prestero 2001 eq. 3.22)");
  add("YVDOT", "Yv̇", Yvd, strip);
  add("ZWDOT", "Zẇ", Zwd, strip);
  add("MWDOT", "Mẇ", Mwd, strip + ", first moment");
  add("ZQDOT", "Zq̇", Zqd, strip + ", first moment");
  add("NVDOT", "Nv̇", Nvd, strip + ", first moment");
  add("YRDOT", "Yṙ", Yrd, strip + ", first moment");
  add("MQDOT", "Mq̇", Mqd, strip + ", second moment");
  add("NRDOT", "Nṙ", Nrd, strip + ", second moment");
  add("KPDOT", "Kṗ", Kpd,
      "fins as a flat plate in roll, -(2/π) ρ a⁴ (x_fore − x_aft) (Blevins 1979; Prestero 2001 eq. 3.30)");
  // ---- the Kirchhoff cross terms of those added masses (Prestero 2001 eq. 3.33-3.35)
  const std::string kirch = "added-mass cross term (Kirchhoff; Prestero 2001 eq. 3.34)";
  add("XWQ", "Xwq", Zwd, kirch);
  add("XQQ", "Xqq", Zqd, kirch);
  add("XVR", "Xvr", -Yvd, kirch);
  add("XRR", "Xrr", -Yrd, kirch);
  add("YWP", "Ywp", -Zwd, kirch);
  add("YPQ", "Ypq", -Zqd, kirch);
  add("ZVP", "Zvp", Yvd, kirch);
  add("ZPR", "Zrp", Yrd, kirch);
  add("MVP", "Mvp", -Yrd, kirch);
  add("MRP", "Mrp", Kpd - Nrd, kirch);
  add("NWP", "Nwp", Zqd, kirch);
  add("NPQ", "Npq", -(Kpd - Mqd), kirch);
  return {Xud, Yvd, Zwd, Zqd, Yrd};
}

// Body lift, fin, sail and bow-plane lift, and the Munk moment: the linear damping and control
// terms.
void lift_terms(TermSink& b, const AddedMass& am) {
  [[maybe_unused]] auto [g, e, rho, q, l, d, fin, xf] = b.view();
  auto& add = b;
  const double Xud = am.Xud, Yvd = am.Yvd, Zwd = am.Zwd, Zqd = am.Zqd, Yrd = am.Yrd;
  // ---- body lift (Hoerner 1965, as Prestero 2001 eq. 3.40-3.44) and the Munk moment
  const double cydb = 0.003 * (l / d) * 180.0 / kPi;  // per rad
  const double x_cp = g.origin_from_nose - 0.65 * l;  // centre of pressure 0.65 l aft of the nose
  const double Yuvl = -q * d * d * cydb, Muwl = -q * d * d * cydb * x_cp;
  // ---- fin lift (lifting line with the hull-fin slope; Prestero 2001 eq. 3.58-3.65)
  const double cla = fin_lift_slope(fin);
  e.lift_slope = cla;
  const double F = fin.effectiveness * q * cla * fin.area;  // the pair's lift per u²·α
  // An X tail: every fin deflects by δr for the rudder and by δs for the planes (summed), so the
  // four fins' lift normal to their planes, at 45°, gives √2 times the cruciform pair's control
  // force; their sway or heave damping is the cruciform's (4 · ½ · cos²45° = 1).
  const bool x_tail = fin.layout == FinSet::Layout::X;
  const double Fc = x_tail ? std::sqrt(2.0) * F : F;
  const std::string lift = "fin lift: ½ρ c_Lα S_fin" + std::string(fin.effectiveness != 1.0 ? " × effectiveness" : "") +
                           ", c_Lα " +
                           (fin.lift_slope > 0 ? "given" : "from the aspect ratio (Whicker & Fehlner 1958)") +
                           (x_tail ? "; X tail: √2 × the pair's (each fin deflects δr + δs)" : "");
  add("YDR", "Yuuδr", Fc, lift);
  add("ZDSS", "Zuuδs/2", -Fc / 2, lift + "; half per plane");
  add("ZDSP", "Zuuδs/2", -Fc / 2, lift + "; half per plane");
  add("MDSS", "Muuδs/2", Fc * xf / 2, lift + " at the fin post; half per plane");
  add("MDSP", "Muuδs/2", Fc * xf / 2, lift + " at the fin post; half per plane");
  add("NDR", "Nuuδr", Fc * xf, lift + " at the fin post");
  // ---- the sail: one vertical surface above the hull, lift Fs at (x_s, z_s) against the local
  // side velocity v + x_s r − z_s p (z_s negative above the axis); the same lift slope method.
  double Fs = 0, xs = 0, zs = 0;
  if (g.sail_present) {
    Fs = g.sail.effectiveness * q * fin_lift_slope(g.sail) * g.sail.area;
    xs = g.sail.x_post, zs = g.sail_z;
  }
  // ---- the bow planes: a horizontal pair at x_b, lift Fb against w − x_b q.
  double Fb = 0, xbp = 0;
  if (g.bow_planes_present) {
    Fb = g.bow_planes.effectiveness * q * fin_lift_slope(g.bow_planes) * g.bow_planes.area;
    xbp = g.bow_planes.x_post;
    const std::string bl = "bow-plane lift: ½ρ c_Lα S at the planes' post";
    add("ZDB", "Zuuδb", -Fb, bl);
    add("MDB", "Muuδb", Fb * xbp, bl);
  }
  const std::string sail_txt = g.sail_present ? " + sail lift" : "",
                    bow_txt = g.bow_planes_present ? " + bow-plane lift" : "";
  const std::string munk = "added mass (Munk) + body lift (Hoerner) + fin lift";
  add("YVU", "Yuv", Yuvl - F - Fs, "body lift (Hoerner c_ydβ = 0.003 l/d per deg) + fin lift" + sail_txt);
  add("ZWU", "Zuw", Yuvl - F - Fb, "body lift (Hoerner c_ydβ = 0.003 l/d per deg) + fin lift" + bow_txt);
  add("MWU", "Muw", -(Zwd - Xud) + Muwl + F * xf + Fb * xbp, munk + bow_txt);
  add("NVU", "Nuv", -(Xud - Yvd) - Muwl - F * xf - Fs * xs, munk + sail_txt);
  add("YRU", "Yur", Xud - F * xf - Fs * xs, "added mass (Xu̇) + fin lift at the fin post" + sail_txt);
  add("ZQU", "Zuq", -Xud + F * xf + Fb * xbp, "added mass (−Xu̇) + fin lift at the fin post" + bow_txt);
  add("MQU", "Muq", -Zqd - F * xf * xf - Fb * xbp * xbp, "added mass (−Zq̇) + fin lift at the fin post" + bow_txt);
  add("NRU", "Nur", Yrd - F * xf * xf - Fs * xs * xs, "added mass (Yṙ) + fin lift at the fin post" + sail_txt);
  if (g.sail_present) {  // the sail's roll couplings: Y = −Fs u (v + x_s r − z_s p), N = x_s Y, K = −z_s Y
    const std::string sl = "sail lift at its centre (x_s, z_s)";
    add("YPU", "Yup", Fs * zs, sl);
    add("NPU", "Nup", Fs * xs * zs, sl);
    add("KVU", "Kuv", Fs * zs, sl);
    add("KRU", "Kur", Fs * zs * xs, sl);
    add("KPU", "Kup", -Fs * zs * zs, sl);
  }
}

// Crossflow drag of the hull, fins, sail and bow planes.
void crossflow_terms(TermSink& b) {
  [[maybe_unused]] auto [g, e, rho, q, l, d, fin, xf] = b.view();
  auto& add = b;
  const double xt = x_tail(g), xb = x_nose(g);
  const bool x_tail = fin.layout == FinSet::Layout::X;
  const double xs = g.sail_present ? g.sail.x_post : 0.0, xbp = g.bow_planes_present ? g.bow_planes.x_post : 0.0;
  const std::string sail_txt = g.sail_present ? " + sail lift" : "",
                    bow_txt = g.bow_planes_present ? " + bow-plane lift" : "";
  // ---- crossflow drag (Hoerner 1965: C_dc of a cylinder, C_df of the fins; Prestero eq. 3.10-3.16)
  // An X tail's four fins meet a sway or heave velocity at 45°: 4 · cos³45° = √2/2 of the pair's.
  const double cdc = g.hull_crossflow_cd,
               fd = 2 * q * fin.area * fin.crossflow_cd * (x_tail ? std::sqrt(0.5) : 1.0);  // the fin pair
  const double fds = g.sail_present ? q * g.sail.area * g.sail.crossflow_cd : 0.0;          // the sail, in sway
  const double fdb = g.bow_planes_present ? 2 * q * g.bow_planes.area * g.bow_planes.crossflow_cd : 0.0;  // in heave
  auto hull = [&](const std::function<double(double)>& w) {
    return integrate([&](double x) { return 2 * b.g.radius_at(x) * w(x); }, xt, xb,
                     2000);  // b.g: a lambda may not capture a binding (C++17)
  };
  const std::string cf = "crossflow drag, Hoerner C_dc " + std::to_string(cdc).substr(0, 4) + " and fin C_df";
  auto x_ax = [](double x) { return x * std::abs(x); };
  auto x2_ax = [](double x) { return x * x * std::abs(x); };
  add("YVABV", "Yvv", -q * cdc * hull([](double) { return 1.0; }) - fd - fds, cf + sail_txt);
  add("ZWABW", "Zww", -q * cdc * hull([](double) { return 1.0; }) - fd - fdb, cf + bow_txt);
  add("MWABW", "Mww", q * cdc * hull([](double x) { return x; }) + fd * xf + fdb * xbp, cf + ", first moment");
  add("NVABV", "Nvv", -q * cdc * hull([](double x) { return x; }) - fd * xf - fds * xs, cf + ", first moment");
  add("YRABR", "Yrr", -q * cdc * hull(x_ax) - fd * x_ax(xf) - fds * x_ax(xs), cf + ", x|x| moment");
  add("ZQABQ", "Zqq", q * cdc * hull(x_ax) + fd * x_ax(xf) + fdb * x_ax(xbp), cf + ", x|x| moment");
  add("MQABQ", "Mqq", -q * cdc * hull(x2_ax) - fd * std::pow(std::abs(xf), 3) - fdb * std::pow(std::abs(xbp), 3),
      cf + ", x²|x| moment");
  add("NRABR", "Nrr", -q * cdc * hull(x2_ax) - fd * std::pow(std::abs(xf), 3) - fds * std::pow(std::abs(xs), 3),
      cf + ", x²|x| moment");
  add("KPABP", "Kpp", -fd * std::pow(fin.span, 3) - fdb * std::pow(g.bow_planes_present ? g.bow_planes.span : 0.0, 3),
      "fin crossflow drag at the tip radius (Prestero 2001 eq. 3.19)" + bow_txt);
}

// The axial drag, the propeller (B-series) and the fins' areas in its race.
void axial_and_propulsion_terms(TermSink& b) {
  [[maybe_unused]] auto [g, e, rho, q, l, d, fin, xf] = b.view();
  auto& add = b;
  // ---- axial drag: a friction line with Hoerner's form factor 1 + 60 (d/l)³ + 0.0025 l/d
  // (Hoerner 1965; Prestero 2001 eq. 3.6-3.8), on the frontal area's coefficient.
  double cd = g.axial_cd;
  std::string axial = "axial drag coefficient given";
  const double form = 1 + 60 * std::pow(d / l, 3) + 0.0025 * (l / d);
  if (!(cd > 0) && g.friction == Geometry::Friction::Prestero) {
    const double csf = 3.397e-3;  // Prestero's C_sf (Principles of Naval Architecture)
    cd = csf * kPi * (l * d) / e.frontal_area * form;
    axial = "friction C_sf 3.397e-3 on π l d with Hoerner's form factor 1 + 60 (d/l)³ + 0.0025 l/d (Prestero 2001)";
  } else if (!(cd > 0)) {
    const double re = g.design_speed * l / g.nu;
    const double cf = ittc1957_cf(re);
    cd = cf * e.wetted_area / e.frontal_area * form;
    char b[160];
    std::snprintf(b, sizeof b,
                  "ITTC 1957 friction line C_F %.4g at Re %.3g on the wetted area, with Hoerner's form factor %.4f", cf,
                  re, form);
    axial = b;
  }
  add("XUABU", "Xuu", -q * cd * e.frontal_area, axial);
  // ---- the propeller (B-series) and the fins' areas in its race (the augmented model)
  if (g.propeller.present) {
    e.propulsion = bseries_propulsion(g, -q * cd * e.frontal_area, &e.propeller_notes);
    // One rudder above and one below, two stern planes; the part of each fin inside the
    // propeller's radius (the race not contracted), taking the fin as a rectangle from the hull
    // at the fin post to its tip.
    const double r_root = g.radius_at(fin.x_post), r_prop = 0.5 * g.propeller.diameter;
    const double in = std::clamp((r_prop - r_root) / (fin.span - r_root), 0.0, 1.0) * fin.area;
    YAML::Node r;
    r["rudder_area_top"] = fin.area;
    r["rudder_area_bottom"] = fin.area;
    r["rudder_in_race_top"] = in;
    r["rudder_in_race_bottom"] = in;
    r["stern_plane_area"] = 2 * fin.area;
    r["stern_plane_in_race"] = 2 * in;
    e.race = r;
  } else {
    e.propulsion = g.propulsion;
  }
}

// Each estimate's prior σ from its method's rule, the checks that every number is finite, and
// what the methods leave out.
void finish_estimates(const Geometry& g, Estimates& e) {
  for (auto& c : e.coefficients) {
    for (const auto& rule : prior_rules())
      for (const auto& n : rule.names)
        if (n == c.name) c.sigma_fraction = rule.fraction, c.sigma_source = rule.what + std::string(": ") + rule.source;
    if (!(c.sigma_fraction > 0)) throw std::logic_error("estimate: no prior rule for " + c.name);
    c.sigma = c.sigma_fraction * std::abs(c.prime);
  }
  for (const auto& c : e.coefficients)
    if (!std::isfinite(c.prime) || !std::isfinite(c.dimensional))
      throw InputError({g.file + ": the geometry's numbers are out of range: the estimate of " + c.name + " (" +
                        c.symbol + ") is not a finite number"});
  // Required terms (docs/files.md) these methods do not give: 0, named.
  std::string zero;
  for (const auto& t : term_table()) {
    if (!t.required) continue;
    bool have = false;
    for (const auto& c : e.coefficients) have |= c.name == t.name;
    if (!have) zero += (zero.empty() ? "" : ", ") + std::string(t.name);
  }
  e.zero_required = zero;
  e.not_estimated = {"the heave and sway forces and moments of fin stall and of high angles (the zero-speed terms)",
                     "NSRDC 2510 cross terms beyond the Kirchhoff ones (YVQ, NPQ's hull part, ...)",
                     g.propeller.present ? "the propeller's astern quadrants (B-series: J >= 0 only)"
                                         : "the propeller: copied from the geometry file's propulsion block"};
  if (!zero.empty()) e.not_estimated.push_back("required terms written as 0: " + zero);
}

}  // namespace

Estimates estimate_coefficients(const Geometry& g) {
  check_estimable(g);
  Estimates e;
  // Hull areas and volume.
  const double xt = x_tail(g), xb = x_nose(g);
  e.volume = integrate([&](double x) { return kPi * std::pow(g.radius_at(x), 2); }, xt, xb, 2000);
  e.planform_area = integrate([&](double x) { return 2 * g.radius_at(x); }, xt, xb, 2000);
  e.wetted_area = integrate([&](double x) { return 2 * kPi * g.radius_at(x); }, xt, xb, 2000);
  e.frontal_area = kPi * g.diameter * g.diameter / 4;
  TermSink b{g, e};
  const AddedMass am = added_mass_terms(b);
  lift_terms(b, am);
  crossflow_terms(b);
  axial_and_propulsion_terms(b);
  finish_estimates(g, e);
  return e;
}

std::string estimated_vehicle_yaml(const Geometry& g, const Estimates& e) {
  auto num = [](double x) {
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", x);
    return std::string(b);
  };
  const bool si = g.units == Units::SI;
  std::ostringstream o;
  o << "# GENERATED by `subsim estimate` from " << g.file << " (docs/estimation.md).\n"
    << "# Every coefficient below is an estimate from the geometry, with its method; the terms the\n"
    << "# methods cannot give are 0 and listed here, for a fit or a captive test to supply:\n";
  for (const auto& n : e.not_estimated) o << "#   - " << n << "\n";
  o << "# The hull crossflow is held in the quadratic drag terms (Yvv, Zww, ...), so the crossflow\n"
    << "# integral is off (CDY = 0), as in Prestero's model.\n"
    << "name: " << g.name << "\n"
    << "description: " << (g.description.empty() ? g.name + " estimated from its geometry" : g.description) << "\n"
    << "units: " << (si ? "si" : "fss") << "\n"
    << "constants:\n  rho: " << num(g.rho) << "\n  g: " << num(g.g) << "\n  nu: " << num(g.nu) << "\n"
    << "length: " << num(g.length) << "\n";
  if (g.design_speed > 0) o << "design_speed: " << num(g.design_speed) << "\n";
  if (!g.parts.empty()) {
    o << "# mass: the sum of " << g.parts.size() << " parts (weight, CG and inertias about the origin):";
    for (const auto& p : g.parts) o << " " << (p.name.empty() ? std::string("?") : p.name) << " " << num(p.mass) << ";";
    o << "\n";
  }
  if (g.buoyancy_from_hull) o << "# buoyancy: ρ g × the hull's volume " << num(e.volume) << " (fins not counted)\n";
  if (g.cb_from_hull) o << "# cb: the hull's volume centroid\n";
  o << "mass:\n  weight: " << num(g.weight) << "\n  buoyancy: " << num(g.buoyancy) << "\n"
    << "  cg: [" << num(g.cg[0]) << ", " << num(g.cg[1]) << ", " << num(g.cg[2]) << "]\n"
    << "  cb: [" << num(g.cb[0]) << ", " << num(g.cb[1]) << ", " << num(g.cb[2]) << "]\n"
    << "  inertia:\n    ixx: " << num(g.ixx) << "\n    iyy: " << num(g.iyy) << "\n    izz: " << num(g.izz) << "\n"
    << (g.ixy != 0 || g.iyz != 0 || g.ixz != 0
            ? "    ixy: " + num(g.ixy) + "\n    iyz: " + num(g.iyz) + "\n    ixz: " + num(g.ixz) + "\n"
            : std::string())
    << "geometry:\n  x_stern: " << num(g.fins.x_post) << "   # the fin post\n  x_forward: " << num(g.origin_from_nose)
    << "   # the nose\n"
    << "hull:\n  # " << g.offsets.size() << " stations: [distance aft of the nose, r, r]; volume " << num(e.volume)
    << ", planform area " << num(e.planform_area) << ", wetted area " << num(e.wetted_area) << "\n  offsets:\n";
  for (const auto& s : g.offsets) o << "    - [" << num(s[0]) << ", " << num(s[1]) << ", " << num(s[1]) << "]\n";
  for (const auto& n : e.propeller_notes) o << "# propeller: " << n << "\n";
  YAML::Emitter em;
  em << YAML::BeginMap << YAML::Key << "propulsion" << YAML::Value << e.propulsion;
  if (e.race.IsDefined() && e.race.IsMap())
    em << YAML::Key << "race" << YAML::Value << e.race;  // fin areas in the propeller disc (k from the Savart table)
  em << YAML::EndMap;
  o << em.c_str() << "\n";
  o << actuators_yaml(g.actuators);  // as the geometry file gives them
  o << "coefficients:\n  CDY: 0.0   # crossflow held in Yvv, Zww\n";
  for (const auto& t : term_table()) {
    if (!t.required) continue;
    bool have = false;
    for (const auto& c : e.coefficients) have |= c.name == t.name;
    if (!have) o << "  " << t.name << ": 0.0   # not estimated: " << t.doc << "\n";
  }
  for (const auto& c : e.coefficients)
    o << "  " << c.name << ": " << num(c.prime) << "   # " << c.symbol << " = " << num(c.dimensional) << ": "
      << c.method << "\n";
  // The priors: σ on each estimate's prime, the method's error (`subsim fit --priors-from`).
  auto quoted = [](const std::string& t) {
    std::string q = "\"";
    for (char ch : t) q += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
    return q + "\"";
  };
  o << "priors:   # σ of each estimate (on the prime): its method's error (docs/estimation.md)\n";
  for (const auto& c : e.coefficients)
    if (c.sigma > 0)
      o << "  " << c.name << ": {sigma: " << num(c.sigma) << ", source: " << quoted(c.sigma_source) << "}\n";
  return o.str();
}

}  // namespace subsim
