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
    problem.AddResidualBlock(new TrialCost(v, t, setups.back(), ids, scale),
                             s.huber > 0 ? new ceres::HuberLoss(s.huber) : nullptr, x.data());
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
  ceres::CRSMatrix crs;
  double cost = 0;
  if (problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &crs)) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
    const auto sv = svd.singularValues();
    for (int i = 0; i < sv.size(); ++i) res.singular_values.push_back(sv(i));
    res.condition = sv(sv.size() - 1) > 0 ? sv(0) / sv(sv.size() - 1) : INFINITY;
  }
  // Covariance of the estimates (whitened residuals: unit variance), DENSE_SVD.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;  // pseudo-inverse: a direction the data cannot see gets a huge σ
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
  res.std_error.assign(n, NAN);
  res.correlation.assign(n, std::vector<double>(n, NAN));
  if (cov.Compute(blocks, &problem)) {
    std::vector<double> C(n * n);
    if (cov.GetCovarianceBlock(x.data(), x.data(), C.data())) {
      res.covariance_ok = true;
      for (size_t i = 0; i < n; ++i) {
        const double ai = scale[i] / pscale[i];
        res.std_error[i] = std::sqrt(std::max(C[i * n + i], 0.0)) * ai;
        for (size_t j = 0; j < n; ++j) {
          const double d = std::sqrt(C[i * n + i] * C[j * n + j]);
          res.correlation[i][j] = d > 0 ? C[i * n + j] / d : NAN;
        }
      }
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
