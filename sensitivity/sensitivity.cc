// SPDX-License-Identifier: BSD-3-Clause
#include "sensitivity/sensitivity.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/input.h"
#include "sensitivity/sweep_internal.h"

namespace subsim {
namespace {

const Column kLocalChannels[] = {cX, cY, cZ, cPhi, cTheta, cPsi, cU, cV, cW, cP, cQ, cR};

bool group_used(Group g, ModelKind model, const Vehicle& v, const Maneuver& m) {
  const bool aug = model == ModelKind::Augmented;
  switch (g) {
    case Group::HighAngle:
    case Group::Race:
    case Group::RaceFactor:
      return aug;
    case Group::Eta:
      return !aug;
    case Group::Vortex:
      return effective_options(v, m).vortex_mode != VortexMode::Off;
    default:
      return true;
  }
}

std::string fmt_g(double x, int digits = 4) {
  if (std::isnan(x)) return "—";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

using sweep::Progress;

// Dimensional coefficients with the parameters set to the given primes.
template <typename T>
std::vector<T> coefficients_with(const Vehicle& v, const std::vector<SensParameter>& ps,
                                 const std::vector<double>& primes) {
  std::vector<T> c = coefficients_as<T>(v);
  for (size_t j = 0; j < ps.size(); ++j) c[ps[j].id] = T(primes[j] * v.scale[ps[j].id]);
  return c;
}

// Metrics of one run at the given primes; throws DivergenceError.
std::vector<double> metrics_at(const Vehicle& v, const Maneuver& m, const SimSettings& sim,
                               const std::vector<SensParameter>& ps, const std::vector<double>& primes,
                               const std::vector<Metric>& metrics, const MetricContext& ctx) {
  const auto tr = simulate<double>(v, m, sim, coefficients_with<double>(v, ps, primes));
  std::vector<double> y;
  for (Metric k : metrics) y.push_back(compute_metric(tr, k, ctx));
  return y;
}

std::vector<double> primes_of_unit(const std::vector<SensParameter>& ps, const std::vector<double>& x) {
  std::vector<double> p(ps.size());
  for (size_t j = 0; j < ps.size(); ++j) p[j] = ps[j].lower + x[j] * (ps[j].upper - ps[j].lower);
  return p;
}

// The failed runs with their parameter values (`primes_of(i)`: the primes of run i).
template <typename F>
void record_failures(SensResult& r, const Evaluations& ev, F&& primes_of) {
  for (size_t i = 0; i < ev.failure.size(); ++i) {
    bool nan_metric = false;
    for (double y : ev.y[i]) nan_metric = nan_metric || !std::isfinite(y);
    if (!ev.failure[i].empty())
      r.failures.push_back({i, primes_of(i), ev.failure[i]});
    else if (nan_metric) {
      std::string which;
      for (size_t k = 0; k < ev.y[i].size(); ++k)
        if (!std::isfinite(ev.y[i][k]))
          which += std::string(which.empty() ? "" : ", ") + metric_table()[static_cast<int>(r.metrics[k])].name;
      r.failures.push_back({i, primes_of(i), "metric not defined on this run: " + which});
    }
  }
}

}  // namespace

const char* method_name(SensMethod m) {
  switch (m) {
    case SensMethod::Oat:
      return "oat";
    case SensMethod::Local:
      return "local";
    case SensMethod::Morris:
      return "morris";
    case SensMethod::Sobol:
      return "sobol";
  }
  return "oat";
}

std::optional<SensMethod> method_of_name(const std::string& s) {
  for (SensMethod m : {SensMethod::Oat, SensMethod::Local, SensMethod::Morris, SensMethod::Sobol})
    if (s == method_name(m)) return m;
  return std::nullopt;
}

std::vector<Metric> study_metrics(const std::vector<std::string>& names, ManeuverKind kind, const Maneuver& m,
                                  const char* who) {
  if (names.empty()) return default_metrics(kind, m);
  std::vector<Metric> out;
  ErrorList errs;
  for (const auto& n : names) {
    const auto m = metric_of_name(n);
    if (!m) {
      std::string known;
      for (const auto& e : metric_table()) known += std::string(known.empty() ? "" : ", ") + e.name;
      errs.add(std::string(who) + ": unknown metric `" + n + "` (known: " + known + ")");
    } else {
      out.push_back(*m);
    }
  }
  errs.throw_if_any();
  return out;
}

std::vector<SensParameter> sensitivity_parameters(const Vehicle& v, const SensSettings& s) {
  ErrorList errs;
  std::vector<SensParameter> out;
  std::vector<std::string> names = s.params;
  if (!(s.percent > 0 && s.percent < 100))
    errs.add("sensitivity: percent must be in (0, 100), got " + fmt_g(s.percent));
  for (const auto& [n, b] : s.bounds)
    if (std::find(names.begin(), names.end(), n) == names.end() && !s.params.empty())
      errs.add("sensitivity: bounds given for `" + n + "`, which is not among the parameters");
  for (const auto& n : names) {
    const auto id = term_id(n);
    if (!id) {
      errs.add("sensitivity: " + unknown_coefficient_text(n) + " (subsim describe --vehicle V lists them)");
      continue;
    }
    if (std::any_of(out.begin(), out.end(), [&](const SensParameter& p) { return p.id == *id; })) {
      errs.add("sensitivity: coefficient `" + n + "` given twice");
      continue;
    }
    SensParameter p;
    p.name = n, p.id = *id, p.nominal = v.prime[*id];
    const auto b = s.bounds.find(n);
    if (b != s.bounds.end()) {
      p.lower = b->second.first, p.upper = b->second.second;
      p.bounded = true;
      if (!(p.lower < p.upper)) errs.add("sensitivity: `" + n + "`: lower bound must be below the upper");
    } else if (p.nominal == 0) {
      errs.add("sensitivity: `" + n + "` is 0 on this vehicle, so ±" + fmt_g(s.percent) +
               " % is no range; give it bounds (a `params:` entry with lower and upper)");
    } else {
      const double a = p.nominal * (1 - s.percent / 100), c = p.nominal * (1 + s.percent / 100);
      p.lower = std::min(a, c), p.upper = std::max(a, c);
    }
    out.push_back(p);
  }
  errs.throw_if_any();
  if (out.empty()) throw InputError({"sensitivity: no parameters"});
  return out;
}

namespace {

// The method's own limits and the study's size, before any run.
void check_study(const SensSettings& s, const SensResult& r) {
  if (s.method == SensMethod::Morris && (s.trajectories < 2 || s.levels < 2 || s.levels % 2))
    throw InputError({"sensitivity: morris needs at least 2 trajectories and an even number of levels >= 2"});
  if (s.method == SensMethod::Sobol && s.samples < 8)
    throw InputError({"sensitivity: sobol needs at least 8 base samples"});
  if (s.bootstrap < 0) throw InputError({"sensitivity: bootstrap must be >= 0"});
  if (s.method == SensMethod::Sobol &&
      (s.replicates < 1 || s.samples / static_cast<size_t>(std::max(s.replicates, 1)) < 4))
    throw InputError({"sensitivity: replicates must be >= 1 with at least 4 base samples each (samples " +
                      std::to_string(s.samples) + ", replicates " + std::to_string(s.replicates) + ")"});
  {  // the study's size, before any run
    const double k = static_cast<double>(r.params.size());
    const double runs = s.method == SensMethod::Sobol    ? static_cast<double>(s.samples) * (k + 2)
                        : s.method == SensMethod::Morris ? static_cast<double>(s.trajectories) * (k + 1)
                                                         : 2 * k + 1;
    if (runs > s.max_runs)
      throw InputError({"sensitivity: the study asks for " + std::to_string(static_cast<long long>(runs)) +
                        " runs, above the limit of " + std::to_string(static_cast<long long>(s.max_runs)) +
                        " (--max-runs raises it; each run keeps about 0.3 kB and takes a simulation)"});
  }
}

// What every method runs on: the inputs, the run's settings, the metrics' context (with the
// nominal run), the sizes, and the model from a point of the unit cube to the metrics.
struct Study {
  const Vehicle& v;
  const Maneuver& m;
  const SensSettings& s;
  const SimSettings& sim;
  const MetricContext& ctx;
  const Trajectory<double>& nominal;
  size_t P, K;
  UnitModel at_primes_unit;
  Progress& progress;
  // Runs a design (points in the unit cube), records its failures, and returns the outputs
  // metric by metric ([metric][point]).
  std::vector<std::vector<double>> run_design(const std::vector<std::vector<double>>& points, SensResult& r) const {
    const Evaluations ev =
        evaluate_all(at_primes_unit, points, K, s.threads, [&](size_t d, size_t n) { progress(d, n); });
    r.runs = points.size();
    record_failures(r, ev, [&](size_t i) { return primes_of_unit(r.params, points[i]); });
    std::vector<std::vector<double>> y(K, std::vector<double>(points.size()));
    for (size_t i = 0; i < points.size(); ++i)
      for (size_t k = 0; k < K; ++k) y[k][i] = ev.y[i][k];
    return y;
  }
};

// One at a time: two runs per parameter, at value·(1 ∓ percent/100) or at its bounds.
void run_oat(const Study& st, SensResult& r) {
  const size_t P = st.P, K = st.K;
  auto report = [&](size_t d, size_t n) { st.progress(d, n); };
  std::vector<std::vector<double>> pts, primes;
  for (size_t j = 0; j < P; ++j)
    for (int side = 0; side < 2; ++side) {
      std::vector<double> x(P);
      for (size_t i = 0; i < P; ++i)
        x[i] = (r.params[i].nominal - r.params[i].lower) / (r.params[i].upper - r.params[i].lower);
      const bool flip = !r.params[j].bounded && r.params[j].nominal < 0;  // −x % is the upper end
      x[j] = flip ? 1 - side : side;
      pts.push_back(x);
      primes.push_back(primes_of_unit(r.params, x));
    }
  const Evaluations ev = evaluate_all(st.at_primes_unit, pts, K, st.s.threads, report);
  r.runs = pts.size();
  record_failures(r, ev, [&](size_t i) { return primes[i]; });
  r.oat.assign(K, std::vector<OatEffect>(P));
  for (size_t k = 0; k < K; ++k)
    for (size_t j = 0; j < P; ++j) {
      const double base = is_error_norm(r.metrics[k]) ? 0.0 : r.nominal[k];
      r.oat[k][j] = {ev.y[2 * j][k] - base, ev.y[2 * j + 1][k] - base};
    }
}

// Local: the Jet derivatives d y / d ln c of every metric and channel through the nominal run.
void run_local(const Study& st, SensResult& r) {
  const Vehicle& v = st.v;
  const Maneuver& m = st.m;
  const MetricContext& ctx = st.ctx;
  const size_t P = st.P, K = st.K;
  Progress& progress = st.progress;
  const size_t chunks = sweep::jet_chunks(P);
  const size_t C = std::size(kLocalChannels);
  const size_t R = st.nominal.rows.size();
  r.local_channels.assign(std::begin(kLocalChannels), std::end(kLocalChannels));
  r.local.assign(K, std::vector<double>(P, NAN));
  r.local_series.assign(P, std::vector<std::vector<double>>(R, std::vector<double>(C, 0.0)));
  sweep::JetSeeds seeds;
  for (const auto& p : r.params) seeds.push_back({{p.id, v.dimensional[p.id]}});  // d c / d ln c
  sweep::jet_sweep(
      v, m, st.sim, seeds, R, st.s.threads,
      [&](size_t j, const Trajectory<sweep::JetChunk>& tr, int d) {
        for (size_t i = 0; i < R; ++i)
          for (size_t q = 0; q < C; ++q) r.local_series[j][i][q] = tr.rows[i][kLocalChannels[q]].v[d];
        for (size_t k = 0; k < K; ++k) {
          const Metric mk = r.metrics[k];
          if (is_error_norm(mk)) {  // the first-order error: RMS of the 3 channels' derivatives
            const size_t q0 = mk == Metric::PositionError ? 0 : mk == Metric::AttitudeError ? 3 : 6;
            double acc = 0;
            for (size_t i = 0; i < R; ++i)
              for (size_t q = q0; q < q0 + 3; ++q) acc += r.local_series[j][i][q] * r.local_series[j][i][q];
            r.local[k][j] = std::sqrt(acc / R) / (mk == Metric::AttitudeError ? 1.0 : ctx.length);
          } else {
            r.local[k][j] = compute_metric(tr, mk, ctx).v[d];
          }
        }
      },
      [&](size_t d) { progress(d, chunks); });
  r.runs = chunks;
  r.local_rms.assign(C, std::vector<double>(P, 0.0));
  for (size_t q = 0; q < C; ++q)
    for (size_t j = 0; j < P; ++j) {
      double acc = 0;
      for (size_t i = 0; i < R; ++i) acc += r.local_series[j][i][q] * r.local_series[j][i][q];
      r.local_rms[q][j] = std::sqrt(acc / R);
    }
}

// Morris's elementary effects on r-trajectory designs.
void run_morris(const Study& st, SensResult& r) {
  const SensSettings& s = st.s;
  const MorrisDesign d = morris_design(static_cast<int>(st.P), s.trajectories, s.levels, s.seed);
  const auto y = st.run_design(d.points, r);
  r.trajectories = s.trajectories, r.levels = s.levels;
  for (size_t k = 0; k < st.K; ++k) r.morris.push_back(morris_indices(d, y[k], s.bootstrap, s.seed + 1 + k));
}

// Sobol's indices on a Saltelli design.
void run_sobol(const Study& st, SensResult& r) {
  const SensSettings& s = st.s;
  const SaltelliDesign d = saltelli_design(static_cast<int>(st.P), s.samples, s.replicates, s.seed);
  const auto y = st.run_design(d.points, r);
  r.samples = d.n, r.replicates = d.replicates;
  for (size_t k = 0; k < st.K; ++k) r.sobol.push_back(sobol_indices(d, y[k], s.bootstrap, s.seed + 1 + k));
}

}  // namespace

SensResult run_sensitivity(const Vehicle& v, const Maneuver& m, const SensSettings& s0) {
  SensSettings s = s0;
  SimSettings sim = s.sim;
  sim.mode = Mode::Consistent;
  const ModelKind model = sim.model;
  if (s.params.empty()) {  // every nonzero coefficient of the groups the model uses
    for (int i = 0; i < term_count(); ++i)
      if (v.prime[i] != 0 && group_used(term_table()[i].group, model, v, m))
        s.params.emplace_back(term_table()[i].name);
    for (const auto& [n, b] : s.bounds)
      if (std::find(s.params.begin(), s.params.end(), n) == s.params.end()) s.params.push_back(n);
  }
  SensResult r;
  r.method = s.method;
  r.vehicle = v.name, r.maneuver = m.name, r.model = model, r.percent = s.percent;
  r.units = v.units;
  r.params = sensitivity_parameters(v, s);
  MetricContext ctx = metric_context(v, m);
  if (s.kind) ctx.kind = *s.kind;
  r.kind = ctx.kind;
  r.metrics = study_metrics(s.metrics, ctx.kind, m, "sensitivity");
  check_study(s, r);

  // The nominal run: the reference of the error norms, and the check that the metrics exist.
  std::vector<double> nominal_primes;
  for (const auto& p : r.params) nominal_primes.push_back(p.nominal);
  sim.diagnostics = true;
  const Trajectory<double> nominal =
      simulate<double>(v, m, sim, coefficients_with<double>(v, r.params, nominal_primes));
  ctx.nominal = &nominal;
  for (Metric k : r.metrics) {
    const double y = compute_metric(nominal, k, ctx);
    if (!std::isfinite(y))
      throw InputError({std::string("sensitivity: metric `") + metric_table()[static_cast<int>(k)].name +
                        "` is not defined on the nominal run of " + m.name + " (" +
                        metric_table()[static_cast<int>(k)].doc + "); choose --metrics"});
    r.nominal.push_back(y);
  }
  for (const auto& row : nominal.rows) r.times.push_back(row[cT]);
  const size_t P = r.params.size(), K = r.metrics.size();
  const UnitModel at_primes_unit = [&](const std::vector<double>& x) {
    return metrics_at(v, m, sim, r.params, primes_of_unit(r.params, x), r.metrics, ctx);
  };
  Progress progress(s.progress, method_name(s.method));
  const Study st{v, m, s, sim, ctx, nominal, P, K, at_primes_unit, progress};
  switch (s.method) {
    case SensMethod::Oat:
      run_oat(st, r);
      break;
    case SensMethod::Local:
      run_local(st, r);
      break;
    case SensMethod::Morris:
      run_morris(st, r);
      break;
    case SensMethod::Sobol:
      run_sobol(st, r);
      break;
  }
  return r;
}

double rank_value(const SensResult& r, size_t k, size_t p) {
  double v = NAN;
  switch (r.method) {
    case SensMethod::Oat:
      v = std::max(std::abs(r.oat[k][p].minus), std::abs(r.oat[k][p].plus));
      break;
    case SensMethod::Local:
      v = std::abs(r.local[k][p]);
      break;
    case SensMethod::Morris:
      v = r.morris[k].mu_star[p];
      break;
    case SensMethod::Sobol:
      v = r.sobol[k].st[p];
      break;
  }
  return v;
}

std::vector<size_t> ranking(const SensResult& r, size_t k) {
  std::vector<size_t> idx(r.params.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  auto key = [&](size_t p) {
    const double v = rank_value(r, k, p);
    return std::isnan(v) ? std::numeric_limits<double>::infinity() : v;  // a failed run ranks first
  };
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    const double ka = key(a), kb = key(b);
    if (ka != kb) return ka > kb;
    return r.params[a].name < r.params[b].name;
  });
  return idx;
}

TrajectoryDerivatives trajectory_derivatives(const Vehicle& v, const Maneuver& m, const SimSettings& s,
                                             const std::vector<std::string>& params, int threads) {
  TrajectoryDerivatives out;
  sweep::JetSeeds seeds;
  for (const auto& name : params) {
    const auto id = term_id(name);
    if (!id) throw InputError({"derivatives: " + unknown_coefficient_text(name)});
    seeds.push_back({{*id, v.scale[*id]}});  // d dimensional / d prime
  }
  out.params = params;
  out.nominal = simulate(v, m, s);
  const size_t R = out.nominal.rows.size();
  out.d.assign(params.size(), std::vector<std::array<double, kColumnCount>>(R));
  sweep::jet_sweep(v, m, s, seeds, R, threads, [&](size_t j, const Trajectory<sweep::JetChunk>& tr, int d) {
    for (size_t i = 0; i < R; ++i)
      for (int c = 0; c < kColumnCount; ++c) out.d[j][i][c] = tr.rows[i][c].v[d];
  });
  return out;
}

}  // namespace subsim
