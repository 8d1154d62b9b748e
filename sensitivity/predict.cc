// SPDX-License-Identifier: BSD-3-Clause
#include "sensitivity/predict.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "distributed/distributed.h"
#include "io/input.h"
#include "io/provenance.h"
#include "sensitivity/sweep_internal.h"

namespace subsim {
namespace {

// The state, the controls (a zig-zag's rudder flips when the heading says) and the flow angles.
const Column kBandChannels[] = {cX, cY, cZ,   cPhi, cTheta, cPsi, cU,  cV,     cW,    cP,
                                cQ, cR, cRpm, cDr,  cDss,   cDsp, cDb, cAlpha, cBeta, cSpeed};
constexpr size_t kC = std::size(kBandChannels);

using Json = nlohmann::json;

// A key of report.json, or an InputError that names the file and the key path.
struct ReportReader {
  std::string file;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(
        {file + ": key `" + key + "`: " + what +
         " (expected the report.json that `subsim fit` writes; rerun the fit if it is from an older version)"});
  }
  const Json& at(const Json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) fail(path, "missing");
    return j.at(key);
  }
  double number(const Json& j, const std::string& path, bool allow_null = false) const {
    if (j.is_null() && allow_null) return NAN;
    if (!j.is_number()) fail(path, allow_null ? "expected a number or null" : "expected a number");
    return j.get<double>();
  }
  std::string text(const Json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string");
    return j.get<std::string>();
  }
};

// Type-7 quantile (linear between order statistics) of sorted values.
double quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return NAN;
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

struct Moments {
  double mean = NAN, sd = NAN, p025 = NAN, p05 = NAN, p50 = NAN, p95 = NAN, p975 = NAN;
};
Moments moments(std::vector<double> x) {
  Moments m;
  x.erase(std::remove_if(x.begin(), x.end(), [](double a) { return !std::isfinite(a); }), x.end());
  if (x.empty()) return m;
  double s = 0;
  for (double a : x) s += a;
  m.mean = s / static_cast<double>(x.size());
  double ss = 0;
  for (double a : x) ss += (a - m.mean) * (a - m.mean);
  m.sd = x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : 0.0;
  std::sort(x.begin(), x.end());
  m.p025 = quantile(x, 0.025), m.p05 = quantile(x, 0.05), m.p50 = quantile(x, 0.5);
  m.p95 = quantile(x, 0.95), m.p975 = quantile(x, 0.975);
  return m;
}

// Roll, heading and the flow angles unwrapped across ±180° along the run (output rows hold them
// wrapped).
template <typename Row>
void unwrap_angles(std::vector<Row>& rows) {
  for (Column c : {cPhi, cPsi, cAlpha, cBeta}) {
    double offset = 0;
    for (size_t i = 1; i < rows.size(); ++i) {
      const double prev = value_of(rows[i - 1][c]);  // already unwrapped
      double cur = value_of(rows[i][c]) + offset;
      while (cur - prev > 180.0) cur -= 360.0, offset -= 360.0;
      while (cur - prev < -180.0) cur += 360.0, offset += 360.0;
      rows[i][c] += offset;
    }
  }
}

// Linear in the drawn coefficients: the lower-triangular factor L with L Lᵀ = Σ (Cholesky, or
// from the eigen-decomposition with negative eigenvalues clipped when Σ is only semi-definite).
Eigen::MatrixXd covariance_factor(const std::vector<std::vector<double>>& cov) {
  const Eigen::Index n = static_cast<Eigen::Index>(cov.size());
  Eigen::MatrixXd S(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b) S(a, b) = 0.5 * (cov[a][b] + cov[b][a]);
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
  const Eigen::VectorXd lam = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * lam.asDiagonal();
}

}  // namespace

FitPosterior load_fit_posterior(const std::string& where) {
  namespace fs = std::filesystem;
  FitPosterior post;
  std::error_code ec;
  const bool is_dir = fs::is_directory(where, ec);
  post.report_path = is_dir ? (fs::path(where) / "report.json").string() : where;
  std::string text;
  try {
    text = read_input_file(post.report_path);
  } catch (const InputError& e) {
    throw InputError({e.messages().front() +
                      " (--fit expects the output folder of `subsim fit`, with its report.json and "
                      "fitted_vehicle.yaml)"});
  }
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError({post.report_path + ": not valid JSON: " + e.what()});
  }
  const ReportReader rr{post.report_path};
  if (!j.is_object() || !j.contains("schema") || !j["schema"].is_string() ||
      j["schema"].get<std::string>() != "subsim-fit/1")
    rr.fail("schema", "expected \"subsim-fit/1\", got " +
                          (j.is_object() && j.contains("schema") ? j["schema"].dump() : std::string("none")));
  if (j.is_object() && j.contains("model")) {
    const std::string m = rr.text(j["model"], "model");
    if (m != "revised" && m != "augmented") rr.fail("model", "expected revised or augmented, got `" + m + "`");
    post.model = m == "augmented" ? ModelKind::Augmented : ModelKind::Revised;
  }
  const Json& gf = rr.at(j, "goodness_of_fit", "goodness_of_fit");
  post.misfit = rr.text(rr.at(gf, "verdict", "goodness_of_fit.verdict"), "goodness_of_fit.verdict") == "misfit";
  post.inflation =
      rr.number(rr.at(gf, "sigma_inflation", "goodness_of_fit.sigma_inflation"), "goodness_of_fit.sigma_inflation");
  // sqrt of the cost per residual: 1e3 already says the model explains almost nothing, and
  // beyond 1e6 its square (it multiplies the covariance) leaves the range of the bands.
  if (!(post.inflation >= 1) || !(post.inflation <= 1e6))
    rr.fail("goodness_of_fit.sigma_inflation", "expected a number from 1 to 1e6, got " + gf["sigma_inflation"].dump());
  if (!post.misfit) post.inflation = 1;
  const Json& cs = rr.at(j, "coefficients", "coefficients");
  if (!cs.is_array() || cs.empty()) rr.fail("coefficients", "expected a non-empty list");
  const Json& cov = rr.at(j, "covariance", "covariance");
  if (!cov.is_array() || cov.size() != cs.size())
    rr.fail("covariance", "expected a square matrix, one row per coefficient");
  std::vector<size_t> drawn;
  for (size_t k = 0; k < cs.size(); ++k) {
    const std::string p = "coefficients[" + std::to_string(k) + "]";
    const std::string name = rr.text(rr.at(cs[k], "name", p + ".name"), p + ".name");
    const double est = rr.number(rr.at(cs[k], "estimate", p + ".estimate"), p + ".estimate");
    const Json& det = rr.at(cs[k], "determined", p + ".determined");
    if (!det.is_boolean()) rr.fail(p + ".determined", "expected true or false");
    if (!cov[k].is_array() || cov[k].size() != cs.size())
      rr.fail("covariance[" + std::to_string(k) + "]", "expected a row of " + std::to_string(cs.size()));
    if (!det.get<bool>()) {
      post.held.push_back(name);
      continue;
    }
    if (!std::isfinite(est)) rr.fail(p + ".estimate", "expected a finite number");
    post.names.push_back(name);
    post.estimate.push_back(est);
    drawn.push_back(k);
  }
  const double f2 = post.inflation * post.inflation;
  for (size_t a : drawn) {
    std::vector<double> row;
    for (size_t b : drawn) {
      const std::string p = "covariance[" + std::to_string(a) + "][" + std::to_string(b) + "]";
      const double x = rr.number(cov[a][b], p, true);
      if (!std::isfinite(x)) rr.fail(p, "not finite between two determined coefficients");
      row.push_back(x * f2);
    }
    post.covariance.push_back(row);
  }
  for (size_t a = 0; a < drawn.size(); ++a)
    if (!(post.covariance[a][a] >= 0)) rr.fail("covariance[" + std::to_string(drawn[a]) + "]", "negative variance");
  if (j.is_object() && j.contains("tied")) {
    const Json& ties = j["tied"];
    if (!ties.is_array()) rr.fail("tied", "expected a list");
    for (size_t k = 0; k < ties.size(); ++k) {
      const std::string p = "tied[" + std::to_string(k) + "]";
      FitPosterior::Tie t;
      t.coefficient = rr.text(rr.at(ties[k], "name", p + ".name"), p + ".name");
      t.leader = rr.text(rr.at(ties[k], "leader", p + ".leader"), p + ".leader");
      t.factor = rr.number(rr.at(ties[k], "factor", p + ".factor"), p + ".factor");
      if (!std::isfinite(t.factor)) rr.fail(p + ".factor", "expected a finite number");
      if (t.coefficient == t.leader) rr.fail(p, "`" + t.coefficient + "` is tied to itself");
      post.ties.push_back(t);
    }
    // A leader is free: no tie may lead to another tied coefficient (a chain or a cycle).
    for (const auto& a : post.ties)
      for (const auto& b : post.ties)
        if (a.leader == b.coefficient)
          rr.fail("tied", "`" + a.coefficient + "` is tied to `" + a.leader + "`, which is itself tied to `" +
                              b.leader + "`; a tie's leader must be a free coefficient");
  }
  post.vehicle_path = (fs::path(post.report_path).parent_path() / "fitted_vehicle.yaml").string();
  if (!fs::is_regular_file(post.vehicle_path, ec))
    throw InputError(
        {post.vehicle_path + ": missing (the fitted vehicle that `subsim fit` writes beside report.json)"});
  // The fitted vehicle must be the fit's, whole: its canonical form against the report's record.
  const Json& fv = rr.at(j, "fitted_vehicle", "fitted_vehicle");
  const std::string want =
      rr.text(rr.at(fv, "canonical_sha1", "fitted_vehicle.canonical_sha1"), "fitted_vehicle.canonical_sha1");
  const std::string have = sha1_hex(canonical_yaml(load_yaml_file(post.vehicle_path)));
  if (have != want)
    throw InputError({post.vehicle_path + ": is not the vehicle this fit wrote (its content differs from the one " +
                      post.report_path + " records: canonical SHA-1 " + have + " against " + want +
                      "); predict carries a fit's uncertainty only with the fitted vehicle as the fit left it: "
                      "rerun the fit, or change the vehicle with --set (not of a fitted coefficient)"});
  note_input(fs::path(post.report_path).parent_path().string());
  return post;
}

void check_posterior(const FitPosterior& post, const Vehicle& v) {
  ErrorList errs;
  for (size_t j = 0; j < post.names.size(); ++j) {
    const auto id = term_id(post.names[j]);
    if (!id) {
      errs.add(post.report_path + ": `" + post.names[j] + "` is not a coefficient");
      continue;
    }
    const double held = v.prime[*id], est = post.estimate[j];
    if (std::abs(held - est) > 1e-9 * std::max(std::abs(est), 1e-300)) {
      char b[160];
      std::snprintf(b, sizeof b, "%.10g, the report's estimate %.10g", held, est);
      errs.add(post.vehicle_path + ": " + post.names[j] + " is " + b +
               ": the vehicle is not the fitted vehicle of this report");
    }
  }
  for (const auto& t : post.ties)
    if (!term_id(t.coefficient) || !term_id(t.leader))
      errs.add(post.report_path + ": tie `" + t.coefficient + " = " + std::to_string(t.factor) + "·" + t.leader +
               "` names an unknown coefficient");
  for (const auto& h : post.held)
    if (!term_id(h)) errs.add(post.report_path + ": `" + h + "` is not a coefficient");
  errs.throw_if_any();
}

namespace {

// What the stages of a prediction share: the inputs, the run's settings, the coefficients that
// move with each drawn one (itself and whatever is tied to it), the metrics and the sizes.
struct PredictWork {
  const Vehicle& v;
  const Maneuver& m;
  const FitPosterior& post;
  const PredictSettings& s;
  SimSettings sim;
  std::vector<std::vector<std::pair<int, double>>> moves;  // (id, prime per prime of the leader)
  MetricContext ctx;
  std::vector<Metric> metrics;
  size_t P = 0, R = 0, K = 0;
  // The vehicle's coefficients with the drawn primes (and their ties) in place.
  std::vector<double> coefficients_of(const std::vector<double>& primes) const {
    std::vector<double> c = coefficients_as<double>(v);
    for (size_t j = 0; j < P; ++j)
      for (const auto& [id, f] : moves[j]) c[id] = f * primes[j] * v.scale[id];
    return c;
  }
};

// The draws, in order, before any run: estimate + L·z, L the covariance's factor, z standard
// normal from the seed.
void draw_samples(const PredictWork& w, PredictResult& r) {
  const FitPosterior& post = w.post;
  const size_t P = w.P;
  const PredictSettings& s = w.s;
  const Eigen::MatrixXd L = covariance_factor(post.covariance);
  boost::random::mt19937_64 rng(s.seed);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd z(static_cast<Eigen::Index>(P));
  for (size_t i = 0; i < s.samples; ++i) {
    for (size_t j = 0; j < P; ++j) z(static_cast<Eigen::Index>(j)) = normal(rng);
    const Eigen::VectorXd d = L * z;
    std::vector<double> p(P);
    for (size_t j = 0; j < P; ++j) p[j] = post.estimate[j] + d(static_cast<Eigen::Index>(j));
    r.draws.push_back(std::move(p));
  }
}

// Each draw's run: its band channels per row, its metrics, or why it failed.
struct SampleRuns {
  std::vector<std::vector<double>> values;  // [sample][row · kC + channel]
  std::vector<std::vector<double>> mvals;   // [sample][metric]
  std::vector<std::string> failure;         // [sample], empty when the run went through
};

SampleRuns run_samples(const PredictWork& w, const PredictResult& r, sweep::Progress& progress, size_t total) {
  const Vehicle& v = w.v;
  const Maneuver& m = w.m;
  const PredictSettings& s = w.s;
  const size_t R = w.R, K = w.K;
  const MetricContext& ctx = w.ctx;
  const std::vector<Metric>& metrics = w.metrics;
  SampleRuns out;
  std::vector<std::vector<double>>& values = out.values;
  std::vector<std::vector<double>>& mvals = out.mvals;
  std::vector<std::string>& failure = out.failure;
  values.resize(s.samples);
  mvals.assign(s.samples, std::vector<double>(K, NAN));
  failure.resize(s.samples);
  // Under MPI each rank simulates its own draws (i mod size); the runs are gathered in index
  // order (docs/scaling.md).
  const bool ranks = distributed::size() > 1;
  std::string error;
  try {
    parallel_for(
        s.samples, s.threads,
        [&](size_t i) {
          if (ranks && !distributed::mine(i)) return;
          try {
            Trajectory<double> tr = simulate<double>(v, m, w.sim, w.coefficients_of(r.draws[i]));
            if (tr.rows.size() != R) {
              failure[i] = "the run has " + std::to_string(tr.rows.size()) + " rows, the nominal " + std::to_string(R);
              return;
            }
            for (size_t k = 0; k < K; ++k) mvals[i][k] = compute_metric(tr, metrics[k], ctx);
            unwrap_angles(tr.rows);
            values[i].resize(R * kC);
            for (size_t row = 0; row < R; ++row)
              for (size_t q = 0; q < kC; ++q) values[i][row * kC + q] = tr.rows[row][kBandChannels[q]];
          } catch (const DivergenceError& e) {
            failure[i] = e.what();
          }
        },
        [&](size_t d) { progress(d, total); });
  } catch (const std::exception& e) {
    if (!ranks) throw;
    error = e.what();
  }
  if (ranks) {
    const std::string any = distributed::agree(error);
    if (!any.empty()) throw std::runtime_error("a run failed on " + any);
    distributed::gather_rows(mvals, K);
    distributed::gather_rows(values, R * kC);
    distributed::gather_strings(failure);
    distributed::report_share("predict", s.samples);
    for (size_t i = 0; i < s.samples; ++i)
      if (!failure[i].empty()) values[i].clear();  // as a one-process run leaves a failed run's
  }
  return out;
}

// The linearisation: d y / d prime of every band channel (jac[row][channel]) and metric (grad)
// by Jets through the nominal run.
struct Linearisation {
  std::vector<std::vector<std::vector<double>>> jac;
  std::vector<std::vector<double>> grad;
};

Linearisation linearise(const PredictWork& w, sweep::Progress& progress, size_t total) {
  const Vehicle& v = w.v;
  const Maneuver& m = w.m;
  const PredictSettings& s = w.s;
  const size_t P = w.P, R = w.R, K = w.K;
  const MetricContext& ctx = w.ctx;
  const std::vector<Metric>& metrics = w.metrics;
  const auto& moves = w.moves;
  Linearisation out;
  auto& jac = out.jac;
  auto& grad = out.grad;
  sweep::JetSeeds seeds(P);
  for (size_t j = 0; j < P; ++j)
    for (const auto& [id, f] : moves[j]) seeds[j].push_back({id, f * v.scale[id]});
  jac.assign(R, std::vector<std::vector<double>>(kC, std::vector<double>(P, 0.0)));
  grad.assign(K, std::vector<double>(P, NAN));
  sweep::jet_sweep(
      v, m, w.sim, seeds, R, s.threads,
      [&](size_t j, const Trajectory<sweep::JetChunk>& tr, int d) {
        for (size_t row = 0; row < R; ++row)
          for (size_t q = 0; q < kC; ++q) jac[row][q][j] = tr.rows[row][kBandChannels[q]].v[d];
        for (size_t k = 0; k < K; ++k)
          if (!is_error_norm(metrics[k])) grad[k][j] = compute_metric(tr, metrics[k], ctx).v[d];
      },
      [&](size_t d) { progress(s.samples + d, total); });
  return out;
}

// The failed draws and those whose metrics are not defined, each with its reason.
void tally_failures(const PredictWork& w, const SampleRuns& runs, PredictResult& r) {
  const PredictSettings& s = w.s;
  const size_t K = w.K;
  const std::vector<Metric>& metrics = w.metrics;
  const auto& failure = runs.failure;
  const auto& mvals = runs.mvals;
  for (size_t i = 0; i < s.samples; ++i) {
    if (!failure[i].empty()) {
      r.failures.push_back({i, r.draws[i], failure[i]});
      continue;
    }
    ++r.runs_ok;
    std::string undefined;
    for (size_t k = 0; k < K; ++k)
      if (!std::isfinite(mvals[i][k]))
        undefined += std::string(undefined.empty() ? "" : ", ") + metric_table()[static_cast<int>(metrics[k])].name;
    if (!undefined.empty()) r.failures.push_back({i, r.draws[i], "metric not defined on this run: " + undefined});
  }
  if (r.runs_ok < 2)
    throw DivergenceError(0.0, "predict: " + std::to_string(s.samples - r.runs_ok) + " of " +
                                   std::to_string(s.samples) + " runs diverged, too few left for a band; the first: " +
                                   (r.failures.empty() ? std::string("-") : r.failures.front().message));
}

// The bands per channel and row and the metrics' distributions, beside the linearised σ.
void summarise(const PredictWork& w, const SampleRuns& runs, const Linearisation& lin,
               const std::vector<std::array<double, kColumnCount>>& unwrapped_nominal,
               const std::vector<double>& nominal_metrics, PredictResult& r) {
  const PredictSettings& s = w.s;
  const size_t P = w.P, R = w.R, K = w.K;
  const std::vector<Metric>& metrics = w.metrics;
  const auto& failure = runs.failure;
  const auto& values = runs.values;
  const auto& mvals = runs.mvals;
  const auto& jac = lin.jac;
  const auto& grad = lin.grad;
  auto linear_sd = [&](const std::vector<double>& g) {
    double acc = 0;
    for (size_t a = 0; a < P; ++a)
      for (size_t b = 0; b < P; ++b) acc += g[a] * w.post.covariance[a][b] * g[b];
    return std::sqrt(std::max(acc, 0.0));
  };
  for (size_t q = 0; q < kC; ++q) {
    ChannelBand b;
    b.channel = kBandChannels[q];
    std::vector<double> x;
    for (size_t row = 0; row < R; ++row) {
      x.clear();
      for (size_t i = 0; i < s.samples; ++i)
        if (failure[i].empty()) x.push_back(values[i][row * kC + q]);
      const Moments mo = moments(x);
      b.nominal.push_back(unwrapped_nominal[row][kBandChannels[q]]);
      b.p05.push_back(mo.p05), b.p50.push_back(mo.p50), b.p95.push_back(mo.p95);
      b.mean.push_back(mo.mean), b.sd.push_back(mo.sd);
      b.sd_linear.push_back(linear_sd(jac[row][q]));
    }
    r.bands.push_back(std::move(b));
  }
  for (size_t k = 0; k < K; ++k) {
    MetricDistribution d;
    d.metric = metrics[k];
    d.nominal = nominal_metrics[k];
    for (size_t i = 0; i < s.samples; ++i) d.values.push_back(failure[i].empty() ? mvals[i][k] : NAN);
    const Moments mo = moments(d.values);
    d.mean = mo.mean, d.sd = mo.sd, d.p025 = mo.p025, d.p05 = mo.p05, d.p50 = mo.p50, d.p95 = mo.p95, d.p975 = mo.p975;
    for (double y : d.values) d.samples_used += std::isfinite(y);
    d.gradient = grad[k];
    d.sd_linear = is_error_norm(metrics[k]) ? NAN : linear_sd(grad[k]);
    r.metrics.push_back(std::move(d));
  }
}

}  // namespace

PredictResult run_prediction(const Vehicle& v, const Maneuver& m, const FitPosterior& post, const PredictSettings& s) {
  check_posterior(post, v);
  if (s.samples < 2) throw InputError({"predict: samples must be at least 2"});
  SimSettings sim = s.sim;
  sim.mode = Mode::Consistent;
  sim.diagnostics = true;  // the rates, for the Hermite-interpolated metrics
  PredictResult r;
  r.vehicle = v.name, r.maneuver = m.name, r.model = sim.model, r.samples = s.samples, r.seed = s.seed;
  r.units = v.units;
  r.names = post.names, r.estimate = post.estimate;
  const size_t P = post.names.size();
  for (size_t j = 0; j < P; ++j) r.sigma.push_back(std::sqrt(post.covariance[j][j]));
  PredictWork w{v, m, post, s, sim, {}, {}, {}};
  w.P = P;
  std::vector<int> ids;
  for (const auto& n : post.names) ids.push_back(*term_id(n));
  // Per drawn coefficient, the coefficients that move with it: itself, and whatever is tied to it.
  auto& moves = w.moves;
  moves.resize(P);
  for (size_t j = 0; j < P; ++j) moves[j].push_back({ids[j], 1.0});
  for (const auto& t : post.ties) {
    const auto it = std::find(post.names.begin(), post.names.end(), t.leader);
    if (it != post.names.end())
      moves[static_cast<size_t>(it - post.names.begin())].push_back({*term_id(t.coefficient), t.factor});
  }

  MetricContext ctx = metric_context(v, m);
  if (s.kind) ctx.kind = *s.kind;
  r.kind = ctx.kind;
  std::vector<Metric> metrics = study_metrics(s.metrics, ctx.kind, m, "predict");
  if (s.metrics.empty()) metrics.erase(std::remove_if(metrics.begin(), metrics.end(), is_error_norm), metrics.end());

  Trajectory<double> nominal = simulate<double>(v, m, sim, coefficients_as<double>(v));
  const size_t R = nominal.rows.size(), K = metrics.size();
  ctx.nominal = &nominal;
  {
    const double bytes = static_cast<double>(s.samples) * static_cast<double>(R) * kC * sizeof(double);
    if (bytes > s.max_bytes)
      throw InputError({"predict: " + std::to_string(s.samples) + " runs of " + std::to_string(R) + " rows need " +
                        std::to_string(static_cast<long long>(bytes / 1e6)) + " MB for the bands, above the limit of " +
                        std::to_string(static_cast<long long>(s.max_bytes / 1e6)) +
                        " MB; use fewer --samples or a coarser output_dt"});
  }
  std::vector<double> nominal_metrics;
  for (Metric k : metrics) {
    const double y = compute_metric(nominal, k, ctx);
    if (!std::isfinite(y))
      throw InputError({std::string("predict: metric `") + metric_table()[static_cast<int>(k)].name +
                        "` is not defined on the nominal run of " + m.name + " (" +
                        metric_table()[static_cast<int>(k)].doc + "); choose --metrics"});
    nominal_metrics.push_back(y);
  }
  for (const auto& row : nominal.rows) r.times.push_back(row[cT]);
  auto unwrapped_nominal = nominal.rows;
  unwrap_angles(unwrapped_nominal);

  w.ctx = ctx;
  w.metrics = metrics;
  w.R = R, w.K = K;
  draw_samples(w, r);
  sweep::Progress progress(s.progress, "predict");
  const size_t chunks = sweep::jet_chunks(P), total = s.samples + chunks;
  const SampleRuns runs = run_samples(w, r, progress, total);
  const Linearisation lin = linearise(w, progress, total);
  tally_failures(w, runs, r);
  summarise(w, runs, lin, unwrapped_nominal, nominal_metrics, r);
  return r;
}

}  // namespace subsim
