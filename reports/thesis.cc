// SPDX-License-Identifier: BSD-3-Clause
#include "reports/thesis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/maneuver_io.h"
#include "model/maneuver.h"
#include "reports/plot.h"

namespace subsim {
namespace {

std::string fmt(const char* f, double a) {
  char b[128];
  std::snprintf(b, sizeof b, f, a);
  return b;
}
std::string fmt(const char* f, double a, double b2) {
  char b[160];
  std::snprintf(b, sizeof b, f, a, b2);
  return b;
}
std::string fmt(const char* f, double a, double b2, double c) {
  char b[200];
  std::snprintf(b, sizeof b, f, a, b2, c);
  return b;
}

const ThesisCase* find(const std::vector<ThesisCase>& cs, const std::string& m) {
  for (const auto& c : cs)
    if (c.maneuver == m) return &c;
  return nullptr;
}

double at(const Trajectory<double>& tr, Column c, double t) {  // value at the output time nearest t
  const auto* best = &tr.rows.front();
  for (const auto& r : tr.rows)
    if (std::abs(r[cT] - t) < std::abs((*best)[cT] - t)) best = &r;
  return (*best)[c];
}

double max_of(const Trajectory<double>& tr, Column c, double t0 = -1e300, double t1 = 1e300, bool absolute = false) {
  double m = -1e300;
  for (const auto& r : tr.rows)
    if (r[cT] >= t0 && r[cT] <= t1) m = std::max(m, absolute ? std::abs(r[c]) : r[c]);
  return m;
}

double min_of(const Trajectory<double>& tr, Column c, double t0 = -1e300, double t1 = 1e300) {
  double m = 1e300;
  for (const auto& r : tr.rows)
    if (r[cT] >= t0 && r[cT] <= t1) m = std::min(m, r[c]);
  return m;
}

double mean_of(const Trajectory<double>& tr, Column c, double t0, double t1, bool absolute) {
  double s = 0;
  int n = 0;
  for (const auto& r : tr.rows)
    if (r[cT] >= t0 && r[cT] <= t1) s += absolute ? std::abs(r[c]) : r[c], ++n;
  return n ? s / n : NAN;
}

double stddev_of(const Trajectory<double>& tr, Column c, double t0, double t1) {
  const double m = mean_of(tr, c, t0, t1, false);
  double s = 0;
  int n = 0;
  for (const auto& r : tr.rows)
    if (r[cT] >= t0 && r[cT] <= t1) s += (r[c] - m) * (r[c] - m), ++n;
  return n > 1 ? std::sqrt(s / (n - 1)) : NAN;
}

// First time after t0 at which column c changes sign (linear interpolation); NaN if never.
double first_sign_change(const Trajectory<double>& tr, Column c, double t0) {
  for (size_t i = 1; i < tr.rows.size(); ++i) {
    const auto &a = tr.rows[i - 1], &b = tr.rows[i];
    if (a[cT] < t0) continue;
    if ((a[c] < 0) != (b[c] < 0)) return a[cT] + (b[cT] - a[cT]) * a[c] / (a[c] - b[c]);
  }
  return NAN;
}

int sign_changes(const Trajectory<double>& tr, Column c, double t0, double t1) {
  int n = 0;
  for (size_t i = 1; i < tr.rows.size(); ++i) {
    const auto &a = tr.rows[i - 1], &b = tr.rows[i];
    if (a[cT] >= t0 && b[cT] <= t1 && (a[c] < 0) != (b[c] < 0)) ++n;
  }
  return n;
}

// Zig-zag: the first overshoot (heading beyond ±10° after the first flip) and the mean period
// between successive rudder flips of the same sign.
struct ZigZagMetrics {
  double overshoot1 = NAN, period = NAN;
};
ZigZagMetrics zigzag_metrics(const Trajectory<double>& tr) {
  ZigZagMetrics z;
  const auto& f = tr.event_times;
  if (f.size() >= 2) {
    const double psi0 = tr.rows.front()[cPsi];
    z.overshoot1 =
        std::max(std::abs(max_of(tr, cPsi, f[0], f[1]) - psi0), std::abs(min_of(tr, cPsi, f[0], f[1]) - psi0)) - 10.0;
  }
  if (f.size() >= 3) z.period = (f.back() - f.front()) / ((f.size() - 1) / 2.0);
  return z;
}

}  // namespace

std::vector<double> column(const Trajectory<double>& tr, Column c) {
  std::vector<double> v;
  for (const auto& r : tr.rows) v.push_back(r[c]);
  return v;
}

std::vector<ThesisCase> run_thesis_cases(const Vehicle& v, const std::string& dir) {
  std::vector<ThesisCase> out;
  for (const char* name : {"buoyant_rise", "heavy_sink", "turn15", "zigzag10", "crashback"}) {
    const Maneuver m = load_maneuver(dir + "/" + name + ".yaml", v);
    ThesisCase c;
    c.maneuver = name;
    SimSettings s;
    s.model = ModelKind::Revised;
    c.revised = simulate(v, m, s);
    s.mode = Mode::Listing;
    c.revised_listing = simulate(v, m, s);
    s.model = ModelKind::Augmented;
    c.augmented_listing = simulate(v, m, s);
    s.mode = Mode::Consistent;
    c.augmented = simulate(v, m, s);
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

// A claims list and how a claim is added to it.
struct ClaimList {
  std::vector<Claim>& out;
  void operator()(std::string id, std::string man, std::string st, std::string crit, std::string meas,
                  bool holds) const {
    out.push_back({std::move(id), std::move(man), std::move(st), std::move(crit), std::move(meas), holds});
  }
};

// thesis §10.1: the buoyant rise at zero speed.
void buoyant_rise_claims(const ThesisCase* c, const ClaimList& add) {
  const auto &A = c->augmented, &R = c->revised;
  // End of the initial UPFRAC = 1 interval.
  double t_up = 0;
  bool started = false;
  for (const auto& r : A.rows) {
    if (r[cUpfrac] >= 1.0 - 1e-12)
      started = true, t_up = r[cT];
    else if (started)
      break;
  }
  add("10.1a", "buoyant_rise", "AUGMENTED: for the first ≈25 s the flow angle is high and UPFRAC = 1",
      "UPFRAC = 1 from the start until at least t = 20 s", fmt("UPFRAC = 1 until t = %.1f s", t_up), t_up >= 20.0);
  const double th_max = max_of(A, cTheta);
  add("10.1b", "buoyant_rise", "AUGMENTED: the fin crossflow drag pitches the boat bow up", "max θ > 5°",
      fmt("max θ = %.2f°", th_max), th_max > 5.0);
  const double u_max = max_of(A, cU), w_max = max_of(A, cW, -1e300, 1e300, true);
  add("10.1c", "buoyant_rise", "AUGMENTED: the net buoyancy along the tilted axis builds forward speed",
      "max u > 0.25 max |w|", fmt("max u = %.2f, max |w| = %.2f (ratio %.2f)", u_max, w_max, u_max / w_max),
      u_max > 0.25 * w_max);
  const double T = A.rows.back()[cT];
  const double a_mean = mean_of(A, cAlpha, T - 25.0, T, true);
  const double up_mean = mean_of(A, cUpfrac, T - 25.0, T, false);
  add("10.1d", "buoyant_rise", "AUGMENTED: equilibrium at an angle of attack of about 50°, in the blending band",
      "mean |α| over the last 25 s in 30–60° and 0 < mean UPFRAC < 1",
      fmt("mean |α| = %.1f°, mean UPFRAC = %.2f", a_mean, up_mean),
      a_mean > 30 && a_mean < 60 && up_mean > 0 && up_mean < 1);
  const double rth = max_of(R, cTheta, -1e300, 1e300, true);
  add("10.1e", "buoyant_rise", "REVISED: no up-pitch; the boat rises with θ ≈ 0", "max |θ| ≤ 2°",
      fmt("max |θ| = %.2f°", rth), rth <= 2.0);
  const double ru = max_of(R, cU, -1e300, 1e300, true), rw = max_of(R, cW, -1e300, 1e300, true);
  add("10.1f", "buoyant_rise", "REVISED: no forward speed", "max |u| ≤ 0.1 max |w|",
      fmt("max |u| = %.2f, max |w| = %.2f (ratio %.2f)", ru, rw, ru / rw), ru <= 0.1 * rw);
}

// thesis §10.2: the heavy sink.
void heavy_sink_claims(const ThesisCase* c, const ClaimList& add) {
  const auto &A = c->augmented, &R = c->revised;
  const double T = A.rows.back()[cT];
  const double dth = std::abs(mean_of(A, cTheta, T - 10, T, false) - mean_of(R, cTheta, T - 10, T, false));
  const double du = std::abs(mean_of(A, cU, T - 10, T, false) - mean_of(R, cU, T - 10, T, false));
  const double uref = std::max(1e-9, mean_of(R, cSpeed, T - 10, T, false));
  add("10.2a", "heavy_sink", "both models converge to the same equilibrium",
      "over the last 10 s the mean θ agrees within 2° and the mean u within 10 % of the speed",
      fmt("|Δθ| = %.1f°, |Δu| = %.2f (speed %.2f)", dth, du, uref), dth < 2.0 && du < 0.1 * uref);
  const double aa = mean_of(A, cAlpha, T - 10, T, true), ar = mean_of(R, cAlpha, T - 10, T, true);
  add("10.2b", "heavy_sink", "the equilibrium is in the linear regime", "mean |α| over the last 10 s < 30° in both",
      fmt("mean |α| = %.1f° (augmented), %.1f° (revised)", aa, ar), aa < 30 && ar < 30);
  double last_up = 0;
  for (const auto& r : A.rows)
    if (r[cUpfrac] > 0.0) last_up = r[cT];
  add("10.2c", "heavy_sink", "the high-angle EOM act only in the first ≈5 s", "UPFRAC = 0 after t = 10 s",
      fmt("UPFRAC > 0 until t = %.1f s", last_up), last_up <= 10.0);
  auto roll_travel = [](const Trajectory<double>& tr) {
    double s = 0;
    for (size_t i = 1; i < tr.rows.size(); ++i) s += std::abs(tr.rows[i][cP]) * (tr.rows[i][cT] - tr.rows[i - 1][cT]);
    return s;  // ∫|p| dt, deg
  };
  const double ra = roll_travel(A), rr = roll_travel(R);
  add("10.2d", "heavy_sink", "with BG = 0 both models spin in roll (free-wheeling propeller torque)",
      "∫|p| dt > 360° in both", fmt("∫|p| dt = %.0f° (augmented), %.0f° (revised)", ra, rr), ra > 360 && rr > 360);
}

// thesis §10.3: the 15° turn and its rudder reversal.
void turn15_claims(const ThesisCase* c, const ClaimList& add) {
  const auto &A = c->augmented, &R = c->revised;
  const double t_flip = 30.0;
  const double ta = first_sign_change(A, cR, t_flip) - t_flip;
  const double tr = first_sign_change(R, cR, t_flip) - t_flip;
  add("10.3a", "turn15", "AUGMENTED takes longer to reverse heading",
      "time from the rudder reversal to the sign change of r: augmented > revised",
      fmt("%.1f s (augmented), %.1f s (revised)", ta, tr), ta > tr);
  add("10.3b", "turn15", "AUGMENTED: the boat hardly answers the helm and takes ≈20 s to change direction",
      "that time ≥ 15 s", fmt("%.1f s", ta), ta >= 15.0);
  const double u0 = A.rows.front()[cU];
  const double da = (u0 - min_of(A, cU)) / u0, dr = (u0 - min_of(R, cU)) / u0;
  add("10.3c", "turn15", "AUGMENTED: a larger speed drop than REVISED", "(u0 − min u)/u0: augmented > revised",
      fmt("%.1f %% (augmented), %.1f %% (revised)", 100 * da, 100 * dr), da > dr);
  const double sa = stddev_of(A, cPhi, 10.0, 30.0), sr = stddev_of(R, cPhi, 10.0, 30.0);
  add("10.3d", "turn15", "AUGMENTED: no roll oscillation in the steady turn; REVISED: roll oscillates",
      "std dev of φ over 10–30 s: augmented < half of revised", fmt("%.2f° (augmented), %.2f° (revised)", sa, sr),
      sa < 0.5 * sr);
  const int nv = sign_changes(R, cV, t_flip, R.rows.back()[cT]);
  const double u_hump = max_of(R, cU, t_flip, R.rows.back()[cT]);
  const bool hump = u_hump > at(R, cU, t_flip) && u_hump > R.rows.back()[cU];
  add("10.3e", "turn15", "REVISED: v crosses zero once after the reversal, which gives a hump in u",
      "one sign change of v after 30 s and a local maximum of u",
      std::to_string(nv) + " sign change(s) of v; u " +
          fmt("%.2f at 30 s, max %.2f, %.2f at the end", at(R, cU, t_flip), u_hump, R.rows.back()[cU]),
      nv == 1 && hump);
}

// thesis §10.4: the 10/10 zig-zag.
void zigzag10_claims(const ThesisCase* c, const ClaimList& add) {
  const auto za = zigzag_metrics(c->augmented), zr = zigzag_metrics(c->revised);
  const bool ok = std::abs(za.overshoot1 - zr.overshoot1) <= std::max(1.0, 0.2 * std::abs(zr.overshoot1)) &&
                  std::abs(za.period - zr.period) <= 0.1 * zr.period;
  add("10.4", "zigzag10", "the two models are qualitatively the same (linear regime)",
      "first overshoot within 20 % (or 1°) and period within 10 %",
      fmt("overshoot %.2f° / %.2f°, ", za.overshoot1, zr.overshoot1) +
          fmt("period %.1f s / %.1f s (augmented / revised)", za.period, zr.period),
      ok);
}

// thesis §10.5: the crashback.
void crashback_claims(const ThesisCase* c, const ClaimList& add) {
  const auto &A = c->augmented, &R = c->revised;
  const double t_rev = first_sign_change(A, cCr, 0.0);  // race at the rudder reverses
  double dpsi_before = 0, dpsi_after = 0, dr_after = 0;
  for (size_t i = 0; i < A.rows.size() && i < R.rows.size(); ++i) {
    const double t = A.rows[i][cT];
    const double dp = std::abs(A.rows[i][cPsi] - R.rows[i][cPsi]);
    if (t <= t_rev)
      dpsi_before = std::max(dpsi_before, dp);
    else
      dpsi_after = std::max(dpsi_after, dp), dr_after = std::max(dr_after, std::abs(A.rows[i][cR] - R.rows[i][cR]));
  }
  add("10.5a", "crashback", "the two runs agree closely until the race at the rudder reverses",
      "max |Δψ| ≤ 2° before c_r first turns negative",
      fmt("c_r < 0 from t = %.1f s; max |Δψ| before: %.2f°", t_rev, dpsi_before), dpsi_before <= 2.0);
  add("10.5b", "crashback", "then heading and yaw rate diverge", "after it, max |Δψ| > 20° or max |Δr| > 5°/s",
      fmt("max |Δψ| = %.1f°, max |Δr| = %.1f°/s", dpsi_after, dr_after), dpsi_after > 20 || dr_after > 5);
  const double dre_after = at(A, cDre, t_rev + 1.0), dr_cmd = at(A, cDr, t_rev + 1.0);
  add("10.5c", "crashback", "caused by the sign change of the effective rudder deflection",
      "1 s after c_r < 0, δ_re has the opposite sign of δr", fmt("δr = %.1f°, δ_re = %.1f°", dr_cmd, dre_after),
      dre_after * dr_cmd < 0);
}

}  // namespace

std::vector<Claim> evaluate_thesis_claims(const std::vector<ThesisCase>& cases) {
  std::vector<Claim> out;
  const ClaimList add{out};
  // The claims of each maneuver of the thesis's chapter 10, where the cases hold it.
  const std::pair<const char*, void (*)(const ThesisCase*, const ClaimList&)> table[] = {
      {"buoyant_rise", buoyant_rise_claims},
      {"heavy_sink", heavy_sink_claims},
      {"turn15", turn15_claims},
      {"zigzag10", zigzag10_claims},
      {"crashback", crashback_claims}};
  for (const auto& [maneuver, claims] : table)
    if (const auto* c = find(cases, maneuver)) claims(c, add);
  return out;
}

std::vector<ModeDifference> mode_differences(const std::vector<ThesisCase>& cases) {
  std::vector<ModeDifference> out;
  for (const auto& c : cases) {
    for (int k = 0; k < 2; ++k) {
      const auto& a = k ? c.augmented : c.revised;
      const auto& b = k ? c.augmented_listing : c.revised_listing;
      ModeDifference d;
      d.maneuver = c.maneuver;
      d.model = k ? "augmented" : "revised";
      for (size_t i = 0; i < a.rows.size() && i < b.rows.size(); ++i) {
        const auto &x = a.rows[i], &y = b.rows[i];
        d.position = std::max(d.position, std::sqrt(std::pow(x[cX] - y[cX], 2) + std::pow(x[cY] - y[cY], 2) +
                                                    std::pow(x[cZ] - y[cZ], 2)));
        // Attitude: the angle of the rotation between the two attitudes (Euler angles differ
        // in representation past the vertical, this does not).
        Eigen::Matrix3d Ra, Rb;
        rotation_from_euler(x[cPhi] * kDegToRad, x[cTheta] * kDegToRad, x[cPsi] * kDegToRad, Ra);
        rotation_from_euler(y[cPhi] * kDegToRad, y[cTheta] * kDegToRad, y[cPsi] * kDegToRad, Rb);
        const double tr = std::clamp(((Ra.transpose() * Rb).trace() - 1.0) / 2.0, -1.0, 1.0);
        d.attitude = std::max(d.attitude, std::acos(tr) * kRadToDeg);
        d.heading = std::max(d.heading, std::abs(std::remainder(x[cPsi] - y[cPsi], 360.0)));
        d.speed = std::max(d.speed, std::abs(x[cU] - y[cU]));
      }
      out.push_back(d);
    }
  }
  return out;
}

std::string thesis_summary_markdown(const Vehicle& v, const std::vector<Claim>& claims,
                                    const std::vector<ModeDifference>& diffs) {
  auto cell = [](const std::string& t) {  // a pipe inside a table cell must be escaped
    std::string r;
    for (char ch : t) r += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return r;
  };
  std::ostringstream o;
  int holds = 0;
  for (const auto& c : claims) holds += c.holds;
  o << "# The thesis maneuvers on " << v.name << "\n\n"
    << "Generated by `subsim thesis-report`. Each thesis maneuver (spec §10) was run with the "
       "REVISED model (Revised Standard EOM, constant-C_D crossflow) and the AUGMENTED model "
       "(zero-speed crossflow with C_D(Re), blending, propeller race, effective angles), in the "
       "consistent mode at Δt = 0.05 s. The vehicle is `"
    << v.file
    << "`; the thesis vehicle's "
       "data are not public, so agreement is judged on the qualitative claims (spec AMBIG-45). "
       "Plots: `<maneuver>.png`; trajectories: `<maneuver>_<model>.csv`.\n\n"
    << "## Claims of spec §10\n\n"
    << holds << " of " << claims.size() << " claims hold on this vehicle.\n\n"
    << "| id | maneuver | thesis claim | judged by | measured | holds |\n"
    << "|---|---|---|---|---|---|\n";
  for (const auto& c : claims)
    o << "| " << c.id << " | " << c.maneuver << " | " << cell(c.statement) << " | " << cell(c.criterion) << " | "
      << cell(c.measured) << " | " << (c.holds ? "yes" : "**no**") << " |\n";
  o << "\n## Listing mode against the consistent mode (Δt = 0.05 s)\n\n"
    << "Largest difference over each run between the program as printed (once-per-step "
       "propulsion, crossflow and race, held controls, two-point shaft rule, Euler angles) and "
       "the consistent ODE.\n\n"
    << "| maneuver | model | position | attitude (deg) | heading (deg) | u |\n|---|---|---|---|---|---|\n";
  for (const auto& d : diffs) {
    char b[256];
    std::snprintf(b, sizeof b, "| %s | %s | %.3g | %.3g | %.3g | %.3g |\n", d.maneuver.c_str(), d.model.c_str(),
                  d.position, d.attitude, d.heading, d.speed);
    o << b;
  }
  o << "\nLengths and speeds in the vehicle's units (" << (v.units == Units::SI ? "m, m/s" : "ft, ft/s") << ").\n";
  return o.str();
}

std::string thesis_gnuplot_script(const std::vector<ThesisCase>& cases, Units u) {
  std::ostringstream o;
  o << "# Draws <maneuver>.png from <maneuver>_revised.csv and <maneuver>_augmented.csv.\n"
       "set datafile separator ','\nset terminal pngcairo size 1800,1000 noenhanced\n"
       "set grid\nset key below\n";
  // Columns by position in the CSV (1-based).
  auto col = [](Column c) { return std::to_string(static_cast<int>(c) + 1); };
  const std::string speed = column_units(u)[cU];
  auto q = [](const std::string& text) { return gnuplot_quote(text); };
  for (const auto& c : cases) {
    const std::string r = gnuplot_path(c.maneuver + "_revised.csv"), a = gnuplot_path(c.maneuver + "_augmented.csv");
    const bool vertical = c.maneuver == "buoyant_rise" || c.maneuver == "heavy_sink";
    auto both = [&](Column k, const std::string& what) {
      return r + " every ::1 using 1:" + col(k) + " with lines lw 2 title " + q(what + " revised") + ", " + a +
             " every ::1 using 1:" + col(k) + " with linespoints pi 20 title " + q(what + " augmented");
    };
    auto xy = [&](Column x, Column y) {
      return r + " every ::1 using " + col(x) + ":" + col(y) + " with lines lw 2 title 'revised', " + a +
             " every ::1 using " + col(x) + ":" + col(y) + " with linespoints pi 20 title 'augmented'";
    };
    o << "set output " << gnuplot_path(c.maneuver + ".png") << "\n"
      << "set multiplot layout 2," << (vertical ? 3 : 4) << " title "
      << q(c.maneuver + ": revised (lines) and augmented (points)") << "\n";
    // The path at equal scale: depth against forward travel, or the track.
    if (vertical)
      o << "set title 'depth and forward travel (equal scale)'\nset size ratio -1\nset xlabel " << q(axis_label(cX, u))
        << "\nset ylabel " << q(axis_label(cZ, u)) << "\nset yrange [*:*] reverse\nplot " << xy(cX, cZ)
        << "\nset yrange [*:*] noreverse\n";
    else
      o << "set title 'track (equal scale)'\nset size ratio -1\nset xlabel " << q(axis_label(cY, u)) << "\nset ylabel "
        << q(axis_label(cX, u)) << "\nplot " << xy(cY, cX) << "\n";
    o << "set size noratio\nset xlabel " << q(axis_label(cT, u)) << "\n"
      << "set title 'angles'\nset ylabel 'angle (deg)'\nplot " << both(cTheta, "theta") << ", " << both(cPhi, "phi")
      << (vertical ? ", " + both(cAlpha, "alpha") : std::string()) << "\n";
    if (!vertical)  // on its own panel: a turn's heading runs to hundreds of degrees
      o << "set title 'heading (unwrapped)'\nset ylabel " << q(axis_label(cPsi, u)) << "\nplot " << both(cPsi, "psi")
        << "\n";
    o << "set title 'speeds'\nset ylabel " << q("velocity (" + speed + ")") << "\nplot " << both(cU, "u") << ", "
      << both(vertical ? cW : cV, vertical ? "w" : "v") << "\n"
      << "set title 'race velocity at the rudders'\nset ylabel " << q("race velocity (" + speed + ")") << "\nplot "
      << both(cCr, "c_r") << ", " << both(cCr0, "c_r0") << "\n"
      << "set title 'effective rudder angle'\nset ylabel 'angle (deg)'\nplot " << both(cDre, "dre") << ", "
      << both(cDr, "dr") << "\n"
      << "set title 'high-angle fraction'\nset ylabel 'UPFRAC (0 to 1)'\nset yrange [-0.05:1.05]\nplot "
      << both(cUpfrac, "upfrac") << "\nset yrange [*:*]\nunset multiplot\nset output\n";
  }
  return o.str();
}

}  // namespace subsim
