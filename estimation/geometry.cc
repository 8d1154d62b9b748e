// SPDX-License-Identifier: BSD-3-Clause
#include "estimation/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/input.h"
#include "io/vehicle_io.h"
#include "model/math.h"

namespace subsim {

double MyringHull::radius(double s) const {
  // Myring (1976), as written out for REMUS by Prestero (2001) eq. (2.1)-(2.2); the tail term
  // in (s − l_f), not Prestero's misprinted (s − l).
  const double lf = a - a_offset + b;
  if (s < a - a_offset) return 0.5 * d * std::pow(std::max(0.0, 1.0 - std::pow((s + a_offset - a) / a, 2)), 1.0 / n);
  if (s < lf) return 0.5 * d;
  const double x = s - lf, t = std::tan(theta);
  return std::max(0.0, 0.5 * d - (3 * d / (2 * c * c) - t / c) * x * x + (d / (c * c * c) - t / (c * c)) * x * x * x);
}

double Geometry::radius_at(double x) const {
  const double s = origin_from_nose - x;
  if (offsets.empty() || s < offsets.front()[0] || s > offsets.back()[0]) return 0.0;
  const auto it = std::lower_bound(offsets.begin(), offsets.end(), s,
                                   [](const std::array<double, 2>& o, double v) { return o[0] < v; });
  if (it == offsets.begin()) return it->at(1);
  const auto& hi = *it;
  const auto& lo = *(it - 1);
  const double f = hi[0] > lo[0] ? (s - lo[0]) / (hi[0] - lo[0]) : 0.0;
  return lo[1] + f * (hi[1] - lo[1]);
}

void resolve_mass(Geometry& g) {
  // The hull's displaced volume and its centroid (x from the origin), for the buoyancy and the
  // CB when the file leaves them out.
  if ((g.buoyancy_from_hull || g.cb_from_hull) && g.offsets.size() >= 2) {
    const double xt = g.origin_from_nose - g.offsets.back()[0], xn = g.origin_from_nose - g.offsets.front()[0];
    const int n = 4000;
    double vol = 0, mom = 0;
    for (int i = 0; i < n; ++i) {  // midpoint rule on a fine grid of the piecewise-linear profile
      const double x = xt + (xn - xt) * (i + 0.5) / n, a = kPi * std::pow(g.radius_at(x), 2) * (xn - xt) / n;
      vol += a, mom += a * x;
    }
    if (g.buoyancy_from_hull) g.buoyancy = g.rho * g.g * vol;
    if (g.cb_from_hull && vol > 0) g.cb = {mom / vol, 0.0, 0.0};
  }
  if (g.parts.empty()) return;
  // The breakdown: mass, first moments and the inertia tensor about the origin (each part's own
  // inertia about its centre, moved by the parallel-axis theorem).
  double m = 0, sx = 0, sy = 0, sz = 0, ixx = 0, iyy = 0, izz = 0, ixy = 0, iyz = 0, ixz = 0;
  for (const auto& p : g.parts) {
    double cx = p.at[0], jxx = 0, jyy = 0;
    const double cy = p.at[1], cz = p.at[2];
    if (p.kind != MassPart::Kind::Point) {
      const double len = p.x_fore - p.x_aft, r2 = p.radius * p.radius;
      cx = 0.5 * (p.x_fore + p.x_aft);
      if (p.kind == MassPart::Kind::Cylinder) {  // solid: m r²/2 about the axis, m(3r² + L²)/12 across
        jxx = p.mass * r2 / 2, jyy = p.mass * (3 * r2 + len * len) / 12;
      } else {  // thin-walled tube: m r², m(6r² + L²)/12
        jxx = p.mass * r2, jyy = p.mass * (6 * r2 + len * len) / 12;
      }
    }
    m += p.mass, sx += p.mass * cx, sy += p.mass * cy, sz += p.mass * cz;
    ixx += jxx + p.mass * (cy * cy + cz * cz);
    iyy += jyy + p.mass * (cx * cx + cz * cz);
    izz += jyy + p.mass * (cx * cx + cy * cy);
    // products in the vehicle file's convention, I_xy = Σ m x y (docs/files.md)
    ixy += p.mass * cx * cy, iyz += p.mass * cy * cz, ixz += p.mass * cx * cz;
  }
  g.weight = m * g.g;
  g.cg = {sx / m, sy / m, sz / m};
  g.ixx = ixx, g.iyy = iyy, g.izz = izz, g.ixy = ixy, g.iyz = iyz, g.ixz = ixz;
}

namespace {

void read_fin_set(MapReader& f, FinSet& s, const char* centre) {
  s.span = f.positive("span");
  s.area = f.positive("area");
  s.x_post = f.number(centre);
  s.x_fore = f.number("x_fore");
  s.x_aft = f.number("x_aft");
  if (!(s.x_fore > s.x_aft)) f.error("x_fore", "the section's fore end must be ahead of its aft end");
  s.lift_slope = f.number("lift_slope", 0.0);
  s.aspect_ratio = f.number("aspect_ratio", 0.0);
  if (f.has("lift_slope") && f.has("aspect_ratio"))
    f.error("lift_slope", "give lift_slope or aspect_ratio, not both (the lift slope follows from the aspect ratio)");
  else if (!(s.lift_slope > 0) && !(s.aspect_ratio > 0))
    f.error("lift_slope", "give lift_slope or aspect_ratio (> 0)");
  s.crossflow_cd = f.positive("crossflow_cd", 0.56);
  s.effectiveness = f.positive("effectiveness", 1.0);
}

// `hull:`: a Myring profile or offsets, and the hull's drag.
void read_hull(MapReader& h, Geometry& g) {
  const bool myring = h.has("myring"), offsets = h.has("offsets");
  if (myring == offsets) h.error("myring", "give the hull as `myring:` or as `offsets:` (one of them)");
  if (myring) {
    if (auto m = h.map("myring", true)) {
      MyringHull p;
      p.a = m->positive("a");
      p.a_offset = m->number("a_offset", 0.0);
      p.b = m->number("b");
      p.c = m->positive("c");
      p.c_offset = m->number("c_offset", 0.0);
      p.n = m->positive("n", 2.0);
      p.theta = m->number("theta");
      if (!(p.theta >= 0 && p.theta < 1.5707963267948966))
        m->error("theta", "the tail cone's half-angle must lie in [0, pi/2) rad, got " + std::to_string(p.theta));
      p.d = m->positive("d");
      m->finish();
      const int n = 41;
      for (int i = 0; i < n; ++i) {
        const double s = p.length() * i / (n - 1);
        g.offsets.push_back({s, p.radius(s)});
      }
      g.diameter = p.d;
    }
  } else if (offsets) {
    for (const auto& row : h.rows("offsets", 2, 3)) g.offsets.push_back({row[0], row[1]});
    for (size_t i = 1; i < g.offsets.size(); ++i)
      if (!(g.offsets[i][0] > g.offsets[i - 1][0])) {
        h.error("offsets", "the stations must be in increasing distance from the nose");
        break;
      }
    for (const auto& o : g.offsets) g.diameter = std::max(g.diameter, 2 * o[1]);
  }
  g.hull_crossflow_cd = h.positive("crossflow_cd", 1.1);
  g.axial_cd = h.number("axial_cd", 0.0);
  if (h.has("friction"))
    g.friction = h.choice("friction", {"ittc1957", "prestero"}) == "prestero" ? Geometry::Friction::Prestero
                                                                              : Geometry::Friction::Ittc1957;
  h.finish();
}

// Where the body axes' x lies on the hull: from the tail (x_tail) to the nose (x_nose).
struct HullSpan {
  double hl, x_nose, x_tail;
  // x on the hull, or at most `behind` hull lengths behind its tail.
  void check(MapReader& r, const char* key, double x, double behind) const {
    if (hl > 0 && std::isfinite(x) && !(x <= x_nose + 1e-9 && x >= x_tail - behind * hl))
      r.error(key, std::to_string(x) + " lies off the hull (x from " + std::to_string(x_tail) + " at the tail to " +
                       std::to_string(x_nose) + " at the nose, body axes)");
  }
  void check_surface(MapReader& r, const FinSet& fs, const char* centre) const {
    check(r, centre, fs.x_post, 0.1);
    check(r, "x_fore", fs.x_fore, 0.1);
    check(r, "x_aft", fs.x_aft, 0.1);
  }
};

// One of `mass: parts:`: a point, a solid cylinder or a tube.
MassPart read_mass_part(const YAML::Node& node, const std::string& where, const std::string& path, ErrorList& errors,
                        double weight_bound, double gravity) {
  MapReader pr(node, path, where, errors);
  MassPart p;
  p.name = pr.string("name", std::string());
  p.mass = pr.positive("mass");
  if (weight_bound > 0 && p.mass * gravity > weight_bound)
    pr.error("mass", "more than 5 times the mass of the water the hull's bounding cylinder displaces");
  const bool point = pr.has("at"), cyl = pr.has("cylinder"), tube = pr.has("tube");
  if (int(point) + int(cyl) + int(tube) != 1) {
    pr.error("mass", "give one of `at: [x, y, z]` (a point), `cylinder:` or `tube:` ({x_fore, x_aft, radius, y, z})");
  } else if (point) {
    const auto at = pr.vector("at", 3);
    if (at.size() == 3) p.at = {at[0], at[1], at[2]};
  } else if (auto c = pr.map(cyl ? "cylinder" : "tube", true)) {
    p.kind = cyl ? MassPart::Kind::Cylinder : MassPart::Kind::Tube;
    p.x_fore = c->number("x_fore");
    p.x_aft = c->number("x_aft");
    p.radius = c->positive("radius");
    p.at[1] = c->number("y", 0.0);
    p.at[2] = c->number("z", 0.0);
    if (!(p.x_fore > p.x_aft)) c->error("x_fore", "must lie ahead of x_aft");
    c->finish();
  }
  pr.finish();
  return p;
}

// `mass:`: parts, or the weight, cg and inertia; buoyancy and cb when they are not the hull's.
// weight_bound: 5 times the weight of the water the hull's bounding cylinder displaces.
void read_mass(MapReader& m, const std::string& path, ErrorList& errors, double weight_bound, Geometry& g) {
  if (m.has("parts")) {
    for (const char* k : {"weight", "cg", "inertia"})
      if (m.has(k)) m.error(k, "give the mass as `parts:` or as weight, cg and inertia, not both");
    YAML::Node parts = m.node("parts");
    if (!parts.IsSequence() || parts.size() == 0)
      m.error("parts", "expected a non-empty list of point, cylinder or tube masses");
    for (size_t i = 0; parts.IsSequence() && i < parts.size(); ++i) {
      g.parts.push_back(read_mass_part(parts[i], key_path(m.path(), "parts") + "[" + std::to_string(i) + "]", path,
                                       errors, weight_bound, g.g));
    }
  } else {
    g.weight = m.positive("weight");
    if (weight_bound > 0 && g.weight > weight_bound)
      m.error("weight", std::to_string(g.weight) +
                            " is more than 5 times the weight of the water the hull's bounding "
                            "cylinder displaces (" +
                            std::to_string(weight_bound / 5) + "); expected a vehicle's weight");
    const auto cg = m.vector("cg", 3);
    if (cg.size() == 3) g.cg = {cg[0], cg[1], cg[2]};
    if (auto in = m.map("inertia", true)) {
      g.ixx = in->positive("ixx");
      g.iyy = in->positive("iyy");
      g.izz = in->positive("izz");
      g.ixy = in->number("ixy", 0.0);
      g.iyz = in->number("iyz", 0.0);
      g.ixz = in->number("ixz", 0.0);
      in->finish();
    }
  }
  g.buoyancy_from_hull = !m.has("buoyancy");
  if (!g.buoyancy_from_hull) g.buoyancy = m.positive("buoyancy");
  g.cb_from_hull = !m.has("cb");
  if (!g.cb_from_hull) {
    const auto cb = m.vector("cb", 3);
    if (cb.size() == 3) g.cb = {cb[0], cb[1], cb[2]};
  }
  m.finish();
}

// `propeller:`: a B-series propeller on the hull, its wake, thrust deduction and shaft.
void read_propeller(MapReader& top, MapReader& p, const HullSpan& span, Geometry& g) {
  auto& pr = g.propeller;
  pr.present = true;
  pr.x = p.number("x");
  span.check(p, "x", pr.x, 0.25);
  pr.diameter = p.positive("diameter");
  pr.series.blades = p.integer("blades");
  pr.series.area_ratio = p.positive("area_ratio");
  pr.series.pitch_ratio = p.positive("pitch_ratio");
  const std::string out = bseries_out_of_range(pr.series);
  if (!out.empty()) p.error("blades", "outside the B-series regression (Bernitsas et al. 1981): " + out);
  pr.wake_fraction = p.number("wake_fraction");
  pr.thrust_deduction = p.number("thrust_deduction");
  if (!(pr.wake_fraction >= 0 && pr.wake_fraction < 1)) p.error("wake_fraction", "expected 0 <= w < 1");
  if (!(pr.thrust_deduction >= 0 && pr.thrust_deduction < 1)) p.error("thrust_deduction", "expected 0 <= t < 1");
  pr.shaft_efficiency = p.positive("shaft_efficiency", 1.0);
  if (pr.shaft_efficiency > 1) p.error("shaft_efficiency", "expected 0 < η_s <= 1");
  pr.shaft_inertia = p.positive("shaft_inertia");
  p.finish();
  if (top.has("propulsion"))
    top.error("propeller", "give `propeller:` (a B-series propeller) or `propulsion:` (copied), not both");
  if (!(g.design_speed > 0))
    top.error("design_speed", "a `propeller:` needs the design speed (its self-propulsion table spans 0 to twice it)");
}

}  // namespace

Geometry load_geometry(const std::string& path) {
  YAML::Node root = load_yaml_file(path);
  ErrorList errors;
  Geometry g;
  g.file = path;
  MapReader top(root, path, "", errors);
  g.name = top.string("name");
  g.description = top.string("description", std::string());
  const std::string units = top.choice("units", {"si", "fss"});
  g.units = units == "fss" ? Units::FootSlugSecond : Units::SI;
  const bool si = g.units == Units::SI;
  g.rho = top.positive("rho", si ? 1025.0 : 1.9905);
  g.g = top.positive("g", si ? 9.81 : 32.174);
  g.nu = top.positive("nu", si ? 1.19e-6 : 1.28e-5);
  g.origin_from_nose = top.number("origin_from_nose");
  g.design_speed = top.has("design_speed") ? top.positive("design_speed") : 0.0;
  if (auto h = top.map("hull", true)) read_hull(*h, g);
  if (!g.offsets.empty()) g.hull_length = g.offsets.back()[0] - g.offsets.front()[0];
  g.length = top.positive("length", g.hull_length > 0 ? g.hull_length : 1.0);
  // The body axes' origin lies on the hull, and every surface and the propeller on or just
  // behind it: x runs from the nose (x = origin_from_nose) to the tail (x = origin - hull length).
  const double hl = g.hull_length > 0 ? g.hull_length : g.length;
  if (hl > 0 && !(g.origin_from_nose >= 0 && g.origin_from_nose <= hl))
    top.error("origin_from_nose", "expected 0 to the hull's length (" + std::to_string(hl) + "), got " +
                                      std::to_string(g.origin_from_nose));
  const HullSpan span{hl, g.origin_from_nose, g.origin_from_nose - hl};
  if (auto f = top.map("fins", true)) {
    read_fin_set(*f, g.fins, "x_post");
    span.check_surface(*f, g.fins, "x_post");
    if (f->has("layout"))
      g.fins.layout = f->choice("layout", {"cross", "x"}) == "x" ? FinSet::Layout::X : FinSet::Layout::Cross;
    f->finish();
  }
  if (auto s = top.map("sail")) {
    g.sail_present = true;
    read_fin_set(*s, g.sail, "x_lift");
    span.check_surface(*s, g.sail, "x_lift");
    // the lift's height: given, or halfway between the hull's top and the tip
    g.sail_z = s->has("z_lift") ? s->number("z_lift") : std::numeric_limits<double>::quiet_NaN();
    s->finish();
  }
  if (auto b = top.map("bow_planes")) {
    g.bow_planes_present = true;
    read_fin_set(*b, g.bow_planes, "x_post");
    span.check_surface(*b, g.bow_planes, "x_post");
    b->finish();
  }
  // A vehicle weighs at most a few times the water its hull's bounding cylinder displaces.
  const double weight_bound = 5 * g.rho * g.g * 3.141592653589793 / 4 * g.diameter * g.diameter * hl;
  if (auto m = top.map("mass", true)) read_mass(*m, path, errors, weight_bound, g);
  if (auto p = top.map("propeller")) read_propeller(top, *p, span, g);
  read_actuators(top, g.actuators);  // the vehicle file's own rules (units, positive values, keys)
  if (!g.propeller.present) {
    g.propulsion = top.node("propulsion");
    if (!g.propulsion.IsDefined() || !g.propulsion.IsMap())
      top.error("propulsion",
                "expected the vehicle file's propulsion block (docs/files.md), copied as it is, or a `propeller:`");
  }
  top.finish();
  errors.throw_if_any();
  if (g.sail_present && std::isnan(g.sail_z)) g.sail_z = -0.5 * (g.radius_at(g.sail.x_post) + g.sail.span);
  resolve_mass(g);
  return g;
}

}  // namespace subsim
