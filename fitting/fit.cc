#include "fitting/fit.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <cmath>
#include <memory>
#include <sstream>

#include "model/input.h"

namespace subsim {
namespace {

constexpr int kChunk = 4;  // Jet width: the Jacobian is formed 4 coefficients per simulation
using J4 = ceres::Jet<double, kChunk>;

struct Sample {
  size_t row;       // output row of the simulation
  Column channel;
  double measured;
  double sigma;
};

// Simulation settings and the samples of one trial.
struct TrialSetup {
  SimSettings sim;
  std::vector<Sample> samples;
  size_t skipped = 0;
};

TrialSetup setup_trial(const FitTrial& t, const FitSettings& s) {
  TrialSetup ts;
  ts.sim = s.sim;
  ts.sim.mode = Mode::Consistent;
  ts.sim.diagnostics = false;  // the fitted channels are states and controls
  const auto& d = t.data;
  const double T = s.sim.duration.value_or(t.maneuver.duration);
  std::vector<size_t> row_of(d.t.size(), 0);
  for (size_t i = 0; i < d.t.size(); ++i) {
    if (d.t[i] < -1e-12 || d.t[i] > T + 1e-9) continue;
    if (d.t[i] > 1e-12) {
      ts.sim.output_times.push_back(d.t[i]);
      row_of[i] = ts.sim.output_times.size();
    }
  }
  for (size_t k = 0; k < d.channels.size(); ++k) {
    const Column c = d.channels[k];
    const auto it = s.sigma.find(c);
    const double sig = it == s.sigma.end() ? 1.0 : it->second;
    for (size_t i = 0; i < d.t.size(); ++i) {
      if (d.t[i] < -1e-12 || d.t[i] > T + 1e-9) continue;
      if (std::isnan(d.values[k][i])) {
        ++ts.skipped;
        continue;
      }
      ts.samples.push_back({row_of[i], c, d.values[k][i], sig});
    }
  }
  return ts;
}

class TrialCost : public ceres::CostFunction {
 public:
  TrialCost(const Vehicle& v, const FitTrial& t, TrialSetup ts, std::vector<int> ids,
            std::vector<double> scale)
      : v_(v), t_(t), ts_(std::move(ts)), ids_(std::move(ids)), scale_(std::move(scale)) {
    set_num_residuals(static_cast<int>(ts_.samples.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(ids_.size()));
  }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const size_t n = ids_.size();
    try {
      if (!jacobians || !jacobians[0]) {
        std::vector<double> c = v_.dimensional;
        for (size_t j = 0; j < n; ++j) c[ids_[j]] = p[0][j] * scale_[j];
        const auto tr = simulate<double>(v_, t_.maneuver, ts_.sim, c);
        return fill(tr, residuals, nullptr, 0);
      }
      for (size_t j0 = 0; j0 < n; j0 += kChunk) {
        std::vector<J4> c = coefficients_as<J4>(v_);
        for (size_t j = 0; j < n; ++j) {
          c[ids_[j]] = J4(p[0][j] * scale_[j]);
          if (j >= j0 && j < j0 + kChunk) c[ids_[j]].v[j - j0] = scale_[j];  // d c / d x_j
        }
        const auto tr = simulate<J4>(v_, t_.maneuver, ts_.sim, c);
        if (!fill(tr, j0 == 0 ? residuals : nullptr, jacobians[0], j0)) return false;
      }
      return true;
    } catch (const DivergenceError&) {
      return false;  // this trial point leaves the model's range: Ceres rejects the step
    }
  }

  // Residuals (sim − meas)/σ at the samples, and the Jacobian columns j0 .. j0+3.
  template <typename T>
  bool fill(const Trajectory<T>& tr, double* residuals, double* jac, size_t j0) const {
    const size_t n = ids_.size();
    for (size_t r = 0; r < ts_.samples.size(); ++r) {
      const auto& s = ts_.samples[r];
      if (s.row >= tr.rows.size()) return false;
      const T& y = tr.rows[s.row][s.channel];
      const double val = value_of(y);
      if (!std::isfinite(val)) return false;
      if (residuals) residuals[r] = (val - s.measured) / s.sigma;
      if constexpr (!std::is_same_v<T, double>) {
        for (size_t j = j0; j < n && j < j0 + kChunk; ++j) {
          const double d = y.v[j - j0] / s.sigma;
          if (!std::isfinite(d)) return false;
          jac[r * n + j] = d;
        }
      }
    }
    return true;
  }

 private:
  const Vehicle& v_;
  const FitTrial& t_;
  TrialSetup ts_;
  std::vector<int> ids_;
  std::vector<double> scale_;
};

// The trial's residuals as a plain function, for Ceres's numeric differentiation.
struct TrialValues {
  std::shared_ptr<TrialCost> cost;
  bool operator()(double const* const* p, double* r) const { return cost->Evaluate(p, r, nullptr); }
};

// A Gaussian prior on one prime: (x_j·a − mean)/σ with prime = a·x_j.
class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(size_t n, size_t j, double a, double mean, double sigma)
      : n_(n), j_(j), a_(a), mean_(mean), sigma_(sigma) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(n));
  }
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    r[0] = (p[0][j_] * a_ - mean_) / sigma_;
    if (jac && jac[0]) {
      for (size_t k = 0; k < n_; ++k) jac[0][k] = 0.0;
      jac[0][j_] = a_ / sigma_;
    }
    return true;
  }

 private:
  size_t n_, j_;
  double a_, mean_, sigma_;
};

}  // namespace

ceres::CostFunction* trial_cost_function(const Vehicle& v, const FitTrial& t, const FitSettings& s,
                                         std::vector<double>* x0) {
  std::vector<int> ids;
  std::vector<double> scale;
  x0->clear();
  for (const auto& f : s.free) {
    ids.push_back(term_id_or_die(f.name));
    const double c0 = v.dimensional[ids.back()];
    scale.push_back(std::abs(c0) > 0 ? std::abs(c0) : 1e-3 * prime_scale(v, ids.back()));
    x0->push_back(c0 / scale.back());
  }
  return new TrialCost(v, t, setup_trial(t, s), ids, scale);
}

Vehicle with_primes(const Vehicle& v, const std::vector<int>& ids, const std::vector<double>& primes) {
  Vehicle out = v;
  for (size_t j = 0; j < ids.size(); ++j) out.prime[ids[j]] = primes[j];
  convert_primes(out);
  return out;
}

FitResult fit_coefficients(const Vehicle& v, const std::vector<FitTrial>& trials,
                           const FitSettings& s) {
  if (s.free.empty()) throw InputError({"fit: no free coefficients"});
  if (trials.empty()) throw InputError({"fit: no trials"});
  const size_t n = s.free.size();
  std::vector<int> ids;
  std::vector<double> scale(n), x(n), pscale(n);
  FitResult res;
  for (size_t j = 0; j < n; ++j) {
    const auto& f = s.free[j];
    const auto id = term_id(f.name);
    if (!id) throw InputError({"fit: unknown coefficient `" + f.name + "`"});
    ids.push_back(*id);
    pscale[j] = prime_scale(v, *id);
    const double p0 = f.initial.value_or(v.prime[*id]);
    const double c0 = p0 * pscale[j];
    // Scale by the initial magnitude (or, for a zero start, by 1e-3 of the prime unit).
    scale[j] = std::abs(c0) > 0 ? std::abs(c0) : 1e-3 * pscale[j];
    x[j] = c0 / scale[j];
    res.names.push_back(f.name);
    res.initial.push_back(p0);
  }
  ceres::Problem problem;
  std::vector<TrialSetup> setups;
  for (const auto& t : trials) {
    setups.push_back(setup_trial(t, s));
    res.skipped_samples += setups.back().skipped;
    res.residuals += setups.back().samples.size();
    if (setups.back().samples.empty()) throw InputError({"fit: trial `" + t.name + "` has no samples"});
    ceres::CostFunction* cf = new TrialCost(v, t, setups.back(), ids, scale);
    if (s.numeric_jacobian) {
      auto* nd = new ceres::DynamicNumericDiffCostFunction<TrialValues, ceres::CENTRAL>(
          new TrialValues{std::shared_ptr<TrialCost>(static_cast<TrialCost*>(cf))});
      nd->AddParameterBlock(static_cast<int>(n));
      nd->SetNumResiduals(static_cast<int>(setups.back().samples.size()));
      cf = nd;
    }
    problem.AddResidualBlock(cf, s.huber > 0 ? new ceres::HuberLoss(s.huber) : nullptr, x.data());
  }
  for (size_t j = 0; j < n; ++j) {
    const auto& f = s.free[j];
    const double a = scale[j] / pscale[j];  // prime = a·x
    if (f.prior_mean && f.prior_sigma)
      problem.AddResidualBlock(new PriorCost(n, j, a, *f.prior_mean, *f.prior_sigma), nullptr, x.data());
    if (f.lower) problem.SetParameterLowerBound(x.data(), static_cast<int>(j), *f.lower / a);
    if (f.upper) problem.SetParameterUpperBound(x.data(), static_cast<int>(j), *f.upper / a);
  }
  // RMS before.
  auto rms_now = [&](bool after) {
    const std::vector<double> primes = [&] {
      std::vector<double> p(n);
      for (size_t j = 0; j < n; ++j) p[j] = x[j] * scale[j] / pscale[j];
      return p;
    }();
    const Vehicle fv = with_primes(v, ids, primes);
    for (size_t k = 0; k < trials.size(); ++k) {
      Trajectory<double> tr;
      try {
        tr = simulate(fv, trials[k].maneuver, setups[k].sim);
      } catch (const DivergenceError&) {
        continue;
      }
      std::map<Column, std::pair<double, size_t>> acc;
      for (const auto& smp : setups[k].samples) {
        const double e = tr.rows[smp.row][smp.channel] - smp.measured;
        acc[smp.channel].first += e * e, acc[smp.channel].second++;
      }
      for (const auto& [c, a] : acc) {
        const double r = std::sqrt(a.first / a.second);
        bool found = false;
        for (auto& e : res.rms)
          if (e.trial == trials[k].name && e.channel == c) (after ? e.after : e.before) = r, found = true;
        if (!found) res.rms.push_back({trials[k].name, c, a.second, after ? 0.0 : r, after ? r : 0.0});
      }
    }
  };
  rms_now(false);
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = s.max_iterations;
  o.function_tolerance = 1e-14;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.minimizer_progress_to_stdout = s.verbose;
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
  rms_now(true);
  for (size_t j = 0; j < n; ++j) {
    const double a = scale[j] / pscale[j];
    res.estimate.push_back(x[j] * a);
    const auto& f = s.free[j];
    const double tol = 1e-9 * std::max(1.0, std::abs(x[j]));
    res.at_bound.push_back((f.lower && std::abs(x[j] - *f.lower / a) < tol) ||
                           (f.upper && std::abs(x[j] - *f.upper / a) < tol));
  }
  // Jacobian of the whitened residuals in the scaled parameters: singular values, condition.
  Eigen::MatrixXd V;
  Eigen::VectorXd sv;
  ceres::CRSMatrix crs;
  double cost = 0;
  if (problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &crs)) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
    sv = svd.singularValues();
    V = svd.matrixV();
    for (int i = 0; i < sv.size(); ++i) res.singular_values.push_back(sv(i));
    res.condition = sv(sv.size() - 1) > 0 ? sv(0) / sv(sv.size() - 1) : INFINITY;
  }
  // Covariance of the estimates (whitened residuals: unit variance): ceres::Covariance with
  // DENSE_SVD, which refuses a rank-deficient Jacobian (its return value is checked). Then the
  // directions the data cannot see (singular values below 1e-10 of the largest) give an
  // infinite σ to every coefficient that has a share in them, rather than the pseudo-inverse's
  // confident 0.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
  res.std_error.assign(n, NAN);
  res.correlation.assign(n, std::vector<double>(n, NAN));
  std::vector<double> C(n * n, NAN);
  res.covariance_ok = cov.Compute(blocks, &problem) && cov.GetCovarianceBlock(x.data(), x.data(), C.data());
  if (!res.covariance_ok && sv.size() == static_cast<long>(n)) {
    // Rank deficient: the well-determined part from the SVD, infinity along the null space.
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) {
        double c = 0;
        for (long k = 0; k < sv.size(); ++k) {
          if (sv(k) <= 1e-10 * sv(0)) {
            if (std::abs(V(i, k)) > 1e-8 && std::abs(V(j, k)) > 1e-8) c = INFINITY;
            continue;
          }
          c += V(i, k) * V(j, k) / (sv(k) * sv(k));
        }
        C[i * n + j] = c;
      }
    for (long k = 0; k < sv.size(); ++k) {
      if (sv(k) > 1e-10 * sv(0)) continue;
      long worst = 0;  // the coefficient with the largest share in this blind direction
      V.col(k).cwiseAbs().maxCoeff(&worst);
      res.suggested_drop.push_back(res.names[static_cast<size_t>(worst)]);
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const double ai = scale[i] / pscale[i];
    res.std_error[i] = std::sqrt(std::max(C[i * n + i], 0.0)) * ai;
    for (size_t j = 0; j < n; ++j) {
      const double d = std::sqrt(C[i * n + i] * C[j * n + j]);
      res.correlation[i][j] = std::isfinite(d) && d > 0 ? C[i * n + j] / d : NAN;
    }
  }
  return res;
}

std::string fitted_vehicle_yaml(const std::string& text, const std::vector<std::string>& names,
                                const std::vector<double>& primes) {
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    std::string l;
    while (std::getline(in, l)) lines.push_back(l);
  }
  std::vector<bool> done(names.size(), false);
  bool in_coef = false, has_coef = false;
  size_t coef_end = lines.size();
  char buf[64];
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string& l = lines[i];
    if (!l.empty() && l[0] != ' ' && l[0] != '#') {
      if (in_coef) coef_end = i;
      in_coef = l.rfind("coefficients:", 0) == 0;
      has_coef |= in_coef;
      continue;
    }
    if (!in_coef) continue;
    const size_t a = l.find_first_not_of(' ');
    if (a == std::string::npos || l[a] == '#') continue;
    const size_t colon = l.find(':', a);
    if (colon == std::string::npos) continue;
    const std::string key = l.substr(a, colon - a);
    for (size_t k = 0; k < names.size(); ++k) {
      if (key != names[k]) continue;
      const size_t vstart = l.find_first_not_of(' ', colon + 1);
      size_t vend = l.find('#', colon);
      std::string comment = vend == std::string::npos ? "" : "   " + l.substr(vend);
      std::snprintf(buf, sizeof buf, "%.10g", primes[k]);
      l = l.substr(0, colon + 1) + " " + buf + comment + (comment.empty() ? "   # fitted" : "  [fitted]");
      (void)vstart;
      done[k] = true;
    }
  }
  if (in_coef) coef_end = lines.size();
  std::vector<std::string> add;
  for (size_t k = 0; k < names.size(); ++k)
    if (!done[k]) {
      std::snprintf(buf, sizeof buf, "%.10g", primes[k]);
      add.push_back("  " + names[k] + ": " + buf + "   # fitted");
    }
  if (!has_coef && !add.empty()) add.insert(add.begin(), "coefficients:");
  lines.insert(lines.begin() + static_cast<long>(coef_end), add.begin(), add.end());
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

}  // namespace subsim

namespace subsim {

bool unidentifiable(const FitResult& r, size_t j) {
  return !std::isfinite(r.std_error[j]) || r.std_error[j] > std::abs(r.estimate[j]);
}

nlohmann::ordered_json fit_report_json(const FitResult& r, const Vehicle& v) {
  nlohmann::ordered_json j;
  j["vehicle"] = v.name;
  j["converged"] = r.converged;
  j["termination"] = r.termination;
  j["iterations"] = r.iterations;
  j["residual_evaluations"] = r.residual_evaluations;
  j["jacobian_evaluations"] = r.jacobian_evaluations;
  j["cost_initial"] = r.cost_initial;
  j["cost_final"] = r.cost_final;
  j["residuals"] = r.residuals;
  j["skipped_samples"] = r.skipped_samples;
  j["covariance_ok"] = r.covariance_ok;
  auto num = [](double x) {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json();
  };
  nlohmann::ordered_json cs = nlohmann::ordered_json::array();
  for (size_t k = 0; k < r.names.size(); ++k)
    cs.push_back({{"name", r.names[k]}, {"initial", r.initial[k]}, {"estimate", r.estimate[k]},
                  {"std_error", num(r.std_error[k])},
                  {"ci95", {num(r.estimate[k] - 1.96 * r.std_error[k]), num(r.estimate[k] + 1.96 * r.std_error[k])}},
                  {"at_bound", static_cast<bool>(r.at_bound[k])},
                  {"unidentifiable", unidentifiable(r, k)}});
  j["coefficients"] = cs;
  nlohmann::ordered_json corr = nlohmann::ordered_json::array(), high = nlohmann::ordered_json::array();
  for (size_t a = 0; a < r.names.size(); ++a) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (size_t b = 0; b < r.names.size(); ++b) {
      row.push_back(num(r.correlation[a][b]));
      if (b > a && std::isfinite(r.correlation[a][b]) && std::abs(r.correlation[a][b]) > 0.9)
        high.push_back({{"a", r.names[a]}, {"b", r.names[b]}, {"correlation", r.correlation[a][b]}});
    }
    corr.push_back(row);
  }
  j["correlation"] = corr;
  j["correlated_pairs"] = high;
  j["singular_values"] = r.singular_values;
  j["suggested_drop"] = r.suggested_drop;
  j["condition_number"] = num(r.condition);
  nlohmann::ordered_json rms = nlohmann::ordered_json::array();
  for (const auto& e : r.rms)
    rms.push_back({{"trial", e.trial}, {"channel", column_names()[e.channel]}, {"samples", e.samples},
                   {"rms_before", e.before}, {"rms_after", e.after}});
  j["rms"] = rms;
  return j;
}

std::string fit_report_markdown(const FitResult& r, const Vehicle& v) {
  std::ostringstream o;
  char b[256];
  o << "# Fit of " << v.name << "\n\n"
    << (r.converged ? "Converged" : "**Did not converge**") << " after " << r.iterations
    << " iterations (" << r.termination << "). Cost " << r.cost_initial << " → " << r.cost_final
    << " over " << r.residuals << " residuals (" << r.skipped_samples << " missing samples skipped).\n\n"
    << "## Coefficients (primes)\n\n| name | initial | estimate | std error | 95 % interval | note |\n|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < r.names.size(); ++k) {
    std::string note;
    if (r.at_bound[k]) note += "at a bound; ";
    if (unidentifiable(r, k)) note += "**unidentifiable** (σ > |estimate|)";
    std::snprintf(b, sizeof b, "| %s | %.6g | %.8g | %.3g | [%.6g, %.6g] | %s |\n", r.names[k].c_str(),
                  r.initial[k], r.estimate[k], r.std_error[k], r.estimate[k] - 1.96 * r.std_error[k],
                  r.estimate[k] + 1.96 * r.std_error[k], note.c_str());
    o << b;
  }
  if (!r.covariance_ok) o << "\nThe covariance could not be computed (ceres::Covariance failed).\n";
  o << "\n## Identifiability\n\nSingular values of the scaled, whitened Jacobian:";
  for (double s : r.singular_values) o << " " << s;
  o << "; condition number " << r.condition << ".\n\nPairs with |correlation| > 0.9:";
  bool any = false;
  for (size_t a = 0; a < r.names.size(); ++a)
    for (size_t c = a + 1; c < r.names.size(); ++c)
      if (std::isfinite(r.correlation[a][c]) && std::abs(r.correlation[a][c]) > 0.9) {
        std::snprintf(b, sizeof b, " %s–%s (%.3f)", r.names[a].c_str(), r.names[c].c_str(), r.correlation[a][c]);
        o << b, any = true;
      }
  o << (any ? "" : " none") << ".\n";
  if (!r.suggested_drop.empty()) {
    o << "\nThe free set is not identifiable from these trials (rank-deficient Jacobian). Drop, or "
         "fix at a prior value, one coefficient per blind direction:";
    for (const auto& d : r.suggested_drop) o << " " << d;
    o << ".\n";
  }
  o << "\n## Residuals\n\n| trial | channel | samples | RMS before | RMS after |\n|---|---|---|---|---|\n";
  for (const auto& e : r.rms) {
    std::snprintf(b, sizeof b, "| %s | %s | %zu | %.4g | %.4g |\n", e.trial.c_str(),
                  column_names()[e.channel], e.samples, e.before, e.after);
    o << b;
  }
  return o.str();
}

}  // namespace subsim
