// The fit itself: the Ceres problem of every trial (or segment), priors and bounds, the solve,
// then covariance, identifiability and goodness of fit at the estimate.
#include "fitting/fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "fitting/fit_internal.h"
#include "model/input.h"

namespace subsim {

using namespace fit_detail;

ceres::CostFunction* trial_cost_function(const Vehicle& v, const FitTrial& t, const FitSettings& s,
                                         std::vector<double>* x0) {
  std::vector<double> start;
  for (const auto& f : s.free) start.push_back(v.prime[term_id_or_die(f.name)]);
  FreeSet fs = free_set(v, s, start);
  x0->clear();
  for (size_t j = 0; j < fs.ids.size(); ++j) x0->push_back(v.dimensional[fs.ids[j]] / fs.scale[j]);
  const TrialSetup ts = setup_trial(t, s);
  return as_cost_function(make_trial_cost(v, t, ts, fs, trial_extras(ts, s), s));
}

Vehicle with_primes(const Vehicle& v, const std::vector<int>& ids, const std::vector<double>& primes) {
  Vehicle out = v;
  for (size_t j = 0; j < ids.size(); ++j) out.prime[ids[j]] = primes[j];
  convert_primes(out);
  return out;
}

namespace {

std::string describe_loss(const RobustLoss& l) {
  if (l.kind == LossKind::None) return "least squares";
  char b[64];
  std::snprintf(b, sizeof b, "%s loss at %g σ", loss_name(l.kind), l.scale);
  return b;
}

void check_settings(const FitSettings& s) {
  ErrorList e;
  if (s.loss.kind != LossKind::None && !(s.loss.scale > 0 && std::isfinite(s.loss.scale)))
    e.add("fit: the robust loss threshold must be a positive number of σ (got " + std::to_string(s.loss.scale) + ")");
  if (s.max_iterations < 0) e.add("fit: max_iterations must be >= 0 (got " + std::to_string(s.max_iterations) + ")");
  if (s.segment < 0 || !std::isfinite(s.segment)) e.add("fit: the segment length must be a positive number of seconds");
  for (const auto& [c, v] : s.sigma)
    if (!(v > 0) || !std::isfinite(v)) e.add(std::string("fit: σ of `") + column_names()[c] + "` must be positive");
  e.throw_if_any();
}

}  // namespace

FitResult fit_coefficients(const Vehicle& v, const std::vector<FitTrial>& trials, const FitSettings& s) {
  if (s.free.empty()) throw InputError({"fit: no free coefficients"});
  if (trials.empty()) throw InputError({"fit: no trials"});
  check_settings(s);
  const size_t n = s.free.size();
  FitResult res;
  res.loss = describe_loss(s.loss);
  std::vector<double> start(n), pscale(n), x(n);
  for (size_t j = 0; j < n; ++j) {
    const auto id = term_id(s.free[j].name);
    if (!id) throw InputError({"fit: unknown coefficient `" + s.free[j].name + "`"});
    start[j] = s.free[j].initial.value_or(v.prime[*id]);
    pscale[j] = prime_scale(v, *id);
    res.names.push_back(s.free[j].name);
    res.initial.push_back(start[j]);
  }
  const FreeSet fs = free_set(v, s, start);
  const auto& scale = fs.scale;
  for (size_t j = 0; j < n; ++j) x[j] = start[j] * pscale[j] / scale[j];
  const bool shooting = s.segment > 0;
  if (shooting && (!s.bias_channels.empty() || !s.initial_offsets.empty() || !s.current.empty()))
    throw InputError({"fit: multiple shooting estimates every segment's start state; it does not combine with "
                      "--bias, --initial-state or --current"});
  if (shooting && s.numeric_jacobian) throw InputError({"fit: multiple shooting needs the Jet Jacobians"});
  ceres::Problem problem;
  std::vector<TrialSetup> setups;
  std::vector<TrialExtras> extras;
  std::vector<std::unique_ptr<std::vector<double>>> eblocks;  // one per trial (possibly empty); never moved
  std::vector<TrialCost*> costs;
  std::vector<std::unique_ptr<ceres::CostFunction>> unowned;  // with multiple shooting: for the RMS only
  std::vector<std::unique_ptr<std::vector<double>>> sblocks;  // segment start states
  std::vector<std::string> sblock_names;
  std::vector<SegmentCost*> segments;
  std::vector<std::pair<ceres::ResidualBlockId, size_t>> defect_blocks;  // (block, samples before the defects)
  for (const auto& t : trials) {
    setups.push_back(setup_trial(t, s));
    const TrialSetup& ts = setups.back();
    res.trials.push_back(ts.summary);
    res.skipped_samples += ts.summary.missing;
    res.clipped_samples += ts.summary.clipped;
    res.residuals += ts.samples.size();
    extras.push_back(trial_extras(ts, s));
    TrialCost* tc = make_trial_cost(v, t, ts, fs, extras.back(), s);
    costs.push_back(tc);
    eblocks.push_back(std::make_unique<std::vector<double>>(trial_extra_count(*tc), 0.0));
    if (shooting) {
      unowned.emplace_back(as_cost_function(tc));
      const Maneuver& man = ts.maneuver;
      if (man.zigzag)
        throw InputError({"fit: trial `" + t.name + "`: multiple shooting cannot restart an automatic zig-zag "
                          "mid-run; log the rudder (dr) so that it drives the trial"});
      const double T = *ts.sim.duration;
      std::vector<double> bounds = {0.0};
      while (bounds.back() + 1.5 * s.segment < T) bounds.push_back(bounds.back() + s.segment);
      bounds.push_back(T);
      const size_t S = bounds.size() - 1;
      std::array<double, kSegState> sigma_c;
      for (int i = 0; i < kSegState; ++i) {
        const auto it = s.sigma.find(kSegColumns[i]);
        sigma_c[i] = 0.01 * (it == s.sigma.end() ? 1.0 : it->second);
      }
      const size_t first_block = sblocks.size();
      for (size_t j = 1; j < S; ++j) {
        sblocks.push_back(std::make_unique<std::vector<double>>(kSegState, 0.0));
        for (int i = 0; i < kSegState; ++i)
          sblock_names.push_back(t.name + ":segment" + std::to_string(j) + "_" + column_names()[kSegColumns[i]]);
      }
      for (size_t j = 0; j < S; ++j) {
        const double a = bounds[j], b = bounds[j + 1];
        SimSettings sim = ts.sim;
        sim.duration.reset();
        sim.output_times.clear();
        std::vector<Sample> mine;
        for (const auto& smp : ts.samples)
          if ((smp.t > a + 1e-9 && smp.t <= b + 1e-9) || (j == 0 && smp.t <= 1e-9)) mine.push_back(smp);
        for (const auto& smp : mine)
          if (smp.t > a + 1e-9) sim.output_times.push_back(smp.t - a);
        sim.output_times.push_back(b - a);
        std::sort(sim.output_times.begin(), sim.output_times.end());
        sim.output_times.erase(std::unique(sim.output_times.begin(), sim.output_times.end(),
                                           [](double p, double q) { return std::abs(p - q) < 1e-9; }),
                               sim.output_times.end());
        for (auto& smp : mine) {
          const double tt = smp.t - a;
          smp.row = tt <= 1e-9 ? 0
                               : 1 + static_cast<size_t>(std::lower_bound(sim.output_times.begin(), sim.output_times.end(),
                                                                          tt - 1e-9) - sim.output_times.begin());
        }
        SegmentCost* sc = make_segment_cost(v, shifted(man, a, b - a), sim, mine, fs, j > 0, j + 1 < S, sigma_c, s.loss);
        segments.push_back(sc);
        std::vector<double*> pb = {x.data()};
        if (j > 0) pb.push_back(sblocks[first_block + j - 1]->data());
        if (j + 1 < S) pb.push_back(sblocks[first_block + j]->data());
        // The next segment's start: each measured state component from its sample nearest the
        // boundary; the others from where this segment ends with the starting coefficients
        // (or, if that diverges, from this segment's start).
        if (j + 1 < S) {
          std::array<double, kSegState> end{};
          bool ok = false;
          try {
            ok = segment_end_state(*sc, x.data(), j > 0 ? sblocks[first_block + j - 1]->data() : nullptr, end);
          } catch (const DivergenceError&) {
          }
          auto& nb = *sblocks[first_block + j];
          const InitialState& i0 = man.initial;
          const std::array<double, kSegState> at_start = {
              i0.u, i0.v, i0.w, i0.p * 180 / M_PI, i0.q * 180 / M_PI, i0.r * 180 / M_PI, i0.x, i0.y, i0.z,
              i0.phi * 180 / M_PI, i0.theta * 180 / M_PI, i0.psi * 180 / M_PI, i0.rpm.value_or(0.0)};
          for (int i = 0; i < kSegState; ++i) {
            nb[i] = ok ? end[i] : (j > 0 ? (*sblocks[first_block + j - 1])[i] : at_start[i]);
            double best = 0.5 * s.segment;
            for (const auto& smp : ts.samples)
              if (smp.channel == kSegColumns[i] && smp.position == nullptr && std::abs(smp.t - b) < best)
                best = std::abs(smp.t - b), nb[i] = smp.measured;
            // An angle measured in [0, 360) is moved to the branch of the simulated one.
            if (ok && (i == 9 || i == 11)) nb[i] = end[i] + wrap_difference(nb[i] - end[i], kSegColumns[i]);
          }
        }
        const auto id = problem.AddResidualBlock(as_cost_function(sc), nullptr, pb);
        if (j + 1 < S) defect_blocks.push_back({id, mine.size()});
      }
      res.shooting_segments += S;
      continue;
    }
    ceres::CostFunction* cf = s.numeric_jacobian ? numeric_trial_cost(tc, n, ts.samples.size()) : as_cost_function(tc);
    if (trial_extra_count(*tc) > 0)
      problem.AddResidualBlock(cf, nullptr, x.data(), eblocks.back()->data());
    else
      problem.AddResidualBlock(cf, nullptr, x.data());
  }
  for (size_t j = 0; j < n; ++j) {
    const auto& f = s.free[j];
    const double a = scale[j] / pscale[j];  // prime = a·x
    if (f.prior_mean && f.prior_sigma) problem.AddResidualBlock(prior_cost(n, j, a, *f.prior_mean, *f.prior_sigma), nullptr, x.data());
    if (f.lower) problem.SetParameterLowerBound(x.data(), static_cast<int>(j), *f.lower / a);
    if (f.upper) problem.SetParameterUpperBound(x.data(), static_cast<int>(j), *f.upper / a);
  }
  // RMS per trial and channel (biases included), before and after; after the fit also the
  // robust residual series for the goodness of fit. Before the fit, a trial that diverges at
  // the start is bad input (Ceres could not take a first step from it), unless multiple
  // shooting starts each segment from its own state.
  std::vector<ResidualSeries> series;
  auto rms_now = [&](bool after) {
    const bool refuse = !after && !shooting;
    for (size_t k = 0; k < trials.size(); ++k) {
      const auto& smp = setups[k].samples;
      std::vector<double> robust(smp.size()), plain(smp.size());
      try {
        if (!trial_residuals(*costs[k], x.data(), eblocks[k]->data(), robust.data(), plain.data())) {
          if (refuse)
            throw StartDivergesError({"fit: trial `" + trials[k].name + "` gives non-finite values at the starting coefficients"});
          continue;
        }
      } catch (const DivergenceError& d) {
        if (refuse)
          throw StartDivergesError({"fit: trial `" + trials[k].name + "` diverges at the starting coefficients (" +
                                    d.what() + "); start closer to a stable vehicle"});
        continue;
      }
      std::map<Column, std::pair<double, size_t>> acc;
      for (size_t i = 0; i < plain.size(); ++i) {
        const double err = plain[i] * smp[i].sigma;
        acc[smp[i].channel].first += err * err, acc[smp[i].channel].second++;
        if (after) {
          if (series.empty() || series.back().trial != trials[k].name || series.back().channel != smp[i].channel)
            series.push_back({trials[k].name, smp[i].channel, {}});
          series.back().r.push_back(robust[i]);
        }
      }
      for (const auto& [c, a] : acc) {
        const double rr = std::sqrt(a.first / a.second);
        bool found = false;
        for (auto& e : res.rms)
          if (e.trial == trials[k].name && e.channel == c) (after ? e.after : e.before) = rr, found = true;
        if (!found) res.rms.push_back({trials[k].name, c, a.second, after ? 0.0 : rr, after ? rr : 0.0});
      }
    }
  };
  rms_now(false);
  // One line per iteration on stderr: cost, step, trust region, time.
  struct Progress : ceres::IterationCallback {
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
      std::fprintf(stderr, "fit: iteration %3d  cost %-12.6g  Δcost %-11.3g  |step| %-10.3g  radius %-9.3g  %s  %.2f s\n",
                   it.iteration, it.cost, it.cost_change, it.step_norm, it.trust_region_radius,
                   it.step_is_successful ? "accepted" : "rejected", it.cumulative_time_in_seconds);
      return ceres::SOLVER_CONTINUE;
    }
  } progress;
  ceres::Solver::Options o;
  if (s.progress && !s.verbose) {
    o.callbacks.push_back(&progress);
    o.update_state_every_iteration = false;
  }
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = s.max_iterations;
  o.function_tolerance = 1e-14;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.minimizer_progress_to_stdout = s.verbose;
  o.logging_type = s.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  o.num_threads = 1;
  ceres::Solver::Summary sum;
  ceres::Solve(o, &problem, &sum);
  res.converged = sum.termination_type == ceres::CONVERGENCE;
  res.termination = sum.message;
  res.iterations = static_cast<int>(sum.iterations.size()) - 1;
  res.residual_evaluations = sum.num_residual_evaluations;
  res.jacobian_evaluations = sum.num_jacobian_evaluations;
  res.solve_seconds = sum.total_time_in_seconds;
  res.cost_initial = sum.initial_cost;
  res.cost_final = sum.final_cost;
  for (const auto* c : costs) res.failed_evaluations += trial_failures(*c);
  for (const auto* c : segments) res.failed_evaluations += segment_failures(*c);
  for (const auto& [id, ns] : defect_blocks) {
    std::vector<double> r(ns + kSegState);
    double c = 0;
    if (problem.EvaluateResidualBlock(id, false, &c, r.data(), nullptr))
      for (int i = 0; i < kSegState; ++i) res.max_defect = std::max(res.max_defect, std::abs(r[ns + i]));
    else
      res.max_defect = INFINITY;
  }
  rms_now(true);
  res.goodness = goodness_of_fit(series, s.loss);
  for (size_t j = 0; j < n; ++j) {
    const double a = scale[j] / pscale[j];
    res.estimate.push_back(x[j] * a);
    const auto& f = s.free[j];
    const double tol = 1e-9 * std::max(1.0, std::abs(x[j]));
    res.at_bound.push_back((f.lower && std::abs(x[j] - *f.lower / a) < tol) || (f.upper && std::abs(x[j] - *f.upper / a) < tol));
  }
  for (size_t i = 0; i < s.ties.size(); ++i) {
    const auto& f = fs.followers[i];
    res.tied_names.push_back(s.ties[i].coefficient);
    res.tied_values.push_back(x[f.leader] * f.ratio / prime_scale(v, f.id));
  }
  // Every parameter in column order: the coefficients, then each trial's own, then the
  // segment start states.
  std::vector<double*> blocks = {x.data()};
  std::vector<std::string> all_names = res.names;
  std::vector<double> per_x, values = res.estimate;  // prime (or output unit) per unit of x; values
  for (size_t j = 0; j < n; ++j) per_x.push_back(scale[j] / pscale[j]);
  std::vector<size_t> block_start = {0};
  size_t N = n;
  for (size_t k = 0; k < trials.size(); ++k) {
    if (eblocks[k]->empty()) continue;
    blocks.push_back(eblocks[k]->data());
    block_start.push_back(N);
    N += eblocks[k]->size();
    for (size_t i = 0; i < extras[k].names.size(); ++i) {
      all_names.push_back(trials[k].name + ":" + extras[k].names[i]);
      per_x.push_back(1.0), values.push_back((*eblocks[k])[i]);
    }
  }
  for (const auto& b : sblocks) {
    blocks.push_back(b->data());
    N += b->size();
    for (double val : *b) per_x.push_back(1.0), values.push_back(val);
  }
  all_names.insert(all_names.end(), sblock_names.begin(), sblock_names.end());
  // The whitened, scaled Jacobian at the estimate: covariance and identifiability by one rule.
  ceres::CRSMatrix crs;
  double cost = 0;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  std::vector<double> C(N * N, NAN);
  if (problem.Evaluate(eo, &cost, nullptr, nullptr, &crs)) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
    C = covariance_from_jacobian(J, n, all_names, per_x, res);
    for (auto& comb : res.combinations) {
      comb.value = 0;
      for (size_t m = 0; m < comb.names.size(); ++m) {
        const size_t i = static_cast<size_t>(std::find(all_names.begin(), all_names.end(), comb.names[m]) - all_names.begin());
        comb.value += comb.factors[m] * values[i];
      }
    }
  }
  res.std_error.assign(n, NAN);
  res.correlation.assign(n, std::vector<double>(n, NAN));
  for (size_t i = 0; i < n; ++i) {
    res.std_error[i] = std::sqrt(std::max(C[i * N + i], 0.0)) * per_x[i];
    if (std::isnan(C[i * N + i])) res.std_error[i] = NAN;
    for (size_t j = 0; j < n; ++j) {
      const double d = std::sqrt(C[i * N + i] * C[j * N + j]);
      res.correlation[i][j] = std::isfinite(d) && d > 0 ? C[i * N + j] / d : NAN;
    }
  }
  for (size_t k = 0, b = 1; k < trials.size(); ++k) {
    if (eblocks[k]->empty()) continue;
    for (size_t i = 0; i < eblocks[k]->size(); ++i) {
      const size_t col = block_start[b] + i;
      res.trial_parameters.push_back({trials[k].name, extras[k].names[i], (*eblocks[k])[i], std::sqrt(std::max(C[col * N + col], 0.0))});
    }
    ++b;
  }
  return res;
}

}  // namespace subsim
