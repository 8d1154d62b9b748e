// SPDX-License-Identifier: BSD-3-Clause
// The residual blocks of a fit: one per trial (single shooting) or per segment (multiple
// shooting), and the priors. Each integrates once per evaluation (for the Jacobian, a Jet run per chunk of 12, 8 or 4
// coefficients, jet_plan in fit_internal.h) and applies the robust loss per sample.
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

#include "fitting/fit_internal.h"
#include "io/input.h"

namespace subsim {

const char* loss_name(LossKind k) {
  switch (k) {
    case LossKind::None:
      return "none";
    case LossKind::Huber:
      return "huber";
    case LossKind::Cauchy:
      return "cauchy";
    case LossKind::SoftL1:
      return "soft_l1";
  }
  return "none";
}

std::optional<LossKind> loss_of(const std::string& name) {
  for (LossKind k : {LossKind::None, LossKind::Huber, LossKind::Cauchy, LossKind::SoftL1})
    if (name == loss_name(k)) return k;
  return std::nullopt;
}

double RobustLoss::rho(double r) const {
  const double s = r * r, a = scale, a2 = a * a;
  switch (kind) {
    case LossKind::None:
      return s;
    case LossKind::Huber:
      return s <= a2 ? s : 2 * a * std::abs(r) - a2;
    case LossKind::Cauchy:
      return a2 * std::log1p(s / a2);
    case LossKind::SoftL1:
      return 2 * a2 * (std::sqrt(1 + s / a2) - 1);
  }
  return s;
}

double RobustLoss::expected_rho() const {
  if (kind == LossKind::None) return 1.0;
  // ∫ ρ(r²) φ(r) dr by Simpson's rule on [−12, 12] (the tails beyond add < 1e-30).
  const int n = 4000;
  const double a = -12, h = 24.0 / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = a + i * h, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += w * rho(r) * std::exp(-0.5 * r * r);
  }
  return sum * h / 3 / std::sqrt(2 * M_PI);
}

void RobustLoss::apply(double r, double& rt, double& drt) const {
  if (kind == LossKind::None) {
    rt = r, drt = 1;
    return;
  }
  const double s = r * r, a2 = scale * scale;
  const double rho_s = rho(r);
  if (!(rho_s > 0) || s < 1e-300) {  // at r = 0 every loss is the identity to first order
    rt = r, drt = 1;
    return;
  }
  double d1 = 1;  // ρ'(s)
  switch (kind) {
    case LossKind::Huber:
      d1 = s <= a2 ? 1.0 : scale / std::abs(r);
      break;
    case LossKind::Cauchy:
      d1 = 1.0 / (1 + s / a2);
      break;
    case LossKind::SoftL1:
      d1 = 1.0 / std::sqrt(1 + s / a2);
      break;
    case LossKind::None:
      break;
  }
  const double root = std::sqrt(rho_s);
  rt = std::copysign(root, r);
  drt = d1 * std::abs(r) / root;  // d/dr [sign(r)√ρ(r²)] = ρ'(r²)·|r|/√ρ
}

namespace fit_detail {
namespace {
double offset_unit(StateOffset s);
double& state_of(InitialState& st, StateOffset s);
}  // namespace
}  // namespace fit_detail

void apply_state_offset(InitialState& st, StateOffset s, double offset) {
  fit_detail::state_of(st, s) += offset * fit_detail::offset_unit(s);
}

std::optional<StateOffset> state_offset_of(const std::string& name) {
  for (StateOffset o : {StateOffset::U, StateOffset::V, StateOffset::W, StateOffset::P, StateOffset::Q, StateOffset::R,
                        StateOffset::Phi, StateOffset::Theta, StateOffset::Psi, StateOffset::Z})
    if (name == state_offset_name(o)) return o;
  return std::nullopt;
}

const char* state_offset_name(StateOffset s) {
  switch (s) {
    case StateOffset::U:
      return "u";
    case StateOffset::V:
      return "v";
    case StateOffset::W:
      return "w";
    case StateOffset::P:
      return "p";
    case StateOffset::Q:
      return "q";
    case StateOffset::R:
      return "r";
    case StateOffset::Phi:
      return "phi";
    case StateOffset::Theta:
      return "theta";
    case StateOffset::Psi:
      return "psi";
    case StateOffset::Z:
      return "z";
  }
  return "u";
}

namespace fit_detail {

const Column kSegColumns[kSegState] = {cU, cV, cW, cP, cQ, cR, cX, cY, cZ, cPhi, cTheta, cPsi, cRpm};

namespace {

double offset_unit(StateOffset s) {  // output unit → the maneuver's internal unit
  switch (s) {
    case StateOffset::P:
    case StateOffset::Q:
    case StateOffset::R:
    case StateOffset::Phi:
    case StateOffset::Theta:
    case StateOffset::Psi:
      return M_PI / 180;
    default:
      return 1.0;
  }
}

double& state_of(InitialState& st, StateOffset s) {
  switch (s) {
    case StateOffset::U:
      return st.u;
    case StateOffset::V:
      return st.v;
    case StateOffset::W:
      return st.w;
    case StateOffset::P:
      return st.p;
    case StateOffset::Q:
      return st.q;
    case StateOffset::R:
      return st.r;
    case StateOffset::Phi:
      return st.phi;
    case StateOffset::Theta:
      return st.theta;
    case StateOffset::Psi:
      return st.psi;
    case StateOffset::Z:
      return st.z;
  }
  return st.u;
}

// Residuals of samples from a trajectory: r̃ = robust((observed + linear − measured)/σ) and the
// Jacobian columns j0 .. j0+3 (scaled by dr̃/dr). `linear` gives the trial's bias and current
// term of sample k (0 without). Out-of-range rows or non-finite values: false.
template <typename T, typename Linear>
bool fill_samples(const Trajectory<T>& tr, const std::vector<Sample>& samples, const RobustLoss& loss, size_t n,
                  size_t j0, const Linear& linear, double* robust, double* plain, double* dscale, double* jac,
                  size_t jac_stride) {
  for (size_t k = 0; k < samples.size(); ++k) {
    const auto& smp = samples[k];
    if (smp.row >= tr.rows.size()) return false;
    const T y = observed_at_sensor(tr.rows[smp.row], smp.channel, smp.position);
    const double r = sample_residual(smp, value_of(y), linear(k));
    if (!std::isfinite(r)) return false;
    double rt = r, drt = 1;
    loss.apply(r, rt, drt);
    if (robust) robust[k] = rt;
    if (plain) plain[k] = r;
    if (dscale) dscale[k] = drt;
    if constexpr (!std::is_same_v<T, double>) {
      for (size_t j = j0; j < n && j < j0 + T::DIMENSION; ++j) {
        const double d = y.v[j - j0] / smp.sigma * drt;
        if (!std::isfinite(d)) return false;
        jac[k * jac_stride + j] = d;
      }
    }
  }
  return true;
}

}  // namespace

class TrialCost : public ceres::CostFunction {
 public:
  TrialCost(const Vehicle& v, TrialSetup ts, FreeSet fs, TrialExtras ex, std::vector<StateOffset> offsets,
            RobustLoss loss)
      : v_(v), ts_(std::move(ts)), fs_(std::move(fs)), ex_(std::move(ex)), offsets_(std::move(offsets)), loss_(loss) {
    set_num_residuals(static_cast<int>(ts_.samples.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(fs_.ids.size()));
    if (extras() > 0) mutable_parameter_block_sizes()->push_back(static_cast<int>(extras()));
  }
  size_t extras() const { return ex_.n_bias + ex_.n_current + offsets_.size(); }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const bool ok = evaluate(p, residuals, jacobians);
    if (!ok) ++*failures_;
    return ok;
  }
  std::shared_ptr<std::atomic<int>> failures_ = std::make_shared<std::atomic<int>>(0);

  bool residuals_at(const double* x, const double* e, double* robust, double* plain, double* dscale = nullptr) const {
    const auto tr = simulate<double>(v_, maneuver_at(e), ts_.sim, fs_.dimensional(v_, x));
    return fill_samples(tr, ts_.samples, loss_, 0, 0, linear(e), robust, plain, dscale, nullptr, 0);
  }

 private:
  // The bias and current terms of sample k for the trial parameters e.
  struct Linear {
    const TrialCost* c;
    const double* e;
    double operator()(size_t k) const {
      double l = 0;
      if (c->ex_.bias_of[k] >= 0) l += e[c->ex_.bias_of[k]];
      if (c->ex_.current_of[k] >= 0) l += e[c->ex_.current_of[k]] * c->ts_.samples[k].t;
      return l;
    }
  };
  Linear linear(const double* e) const { return {this, e}; }

  Maneuver maneuver_at(const double* e) const {
    Maneuver m = ts_.maneuver;
    const size_t first = ex_.n_bias + ex_.n_current;
    for (size_t k = 0; k < offsets_.size(); ++k) apply_state_offset(m.initial, offsets_[k], e[first + k]);
    return m;
  }

  static double offset_step(StateOffset s) {  // in output units
    switch (s) {
      case StateOffset::U:
      case StateOffset::V:
      case StateOffset::W:
        return 1e-5;
      default:
        return 1e-4;  // z, deg, deg/s
    }
  }

  bool evaluate(double const* const* p, double* residuals, double** jacobians) const {
    const size_t n = fs_.ids.size(), nr = ts_.samples.size();
    const double* e = extras() > 0 ? p[1] : nullptr;
    std::vector<double> dscale(nr, 1.0);
    try {
      if (!jacobians || !jacobians[0]) {
        if (!residuals_at(p[0], e, residuals, nullptr, dscale.data())) return false;
      } else {
        const Maneuver m = maneuver_at(e);
        for (const JetChunk& c : jet_plan(n)) {
          const size_t j0 = c.j0;
          const bool ok = with_jet_width(c.width, [&](auto width) {
            using J = ceres::Jet<double, decltype(width)::value>;
            const auto& tr = jet_run<J>(v_, m, ts_.sim, fs_.jets<J::DIMENSION>(v_, p[0], j0));
            return fill_samples(tr, ts_.samples, loss_, n, j0, linear(e), j0 == 0 ? residuals : nullptr, nullptr,
                                j0 == 0 ? dscale.data() : nullptr, jacobians[0], n);
          });
          if (!ok) return false;
        }
      }
      if (jacobians && extras() > 0 && jacobians[1]) {
        double* J = jacobians[1];
        const size_t ne = extras();
        std::fill(J, J + nr * ne, 0.0);
        for (size_t r = 0; r < nr; ++r) {
          const double g = dscale[r] / ts_.samples[r].sigma;
          if (ex_.bias_of[r] >= 0) J[r * ne + ex_.bias_of[r]] = g;
          if (ex_.current_of[r] >= 0) J[r * ne + ex_.current_of[r]] = g * ts_.samples[r].t;
        }
        // Initial-state offsets: central differences (the state is not a Jet in the simulator).
        std::vector<double> ep(e, e + ne), rp(nr), rm(nr);
        const size_t first = ex_.n_bias + ex_.n_current;
        for (size_t k = 0; k < offsets_.size(); ++k) {
          const size_t i = first + k;
          const double h = offset_step(offsets_[k]);
          ep[i] = e[i] + h;
          if (!residuals_at(p[0], ep.data(), rp.data(), nullptr)) return false;
          ep[i] = e[i] - h;
          if (!residuals_at(p[0], ep.data(), rm.data(), nullptr)) return false;
          ep[i] = e[i];
          for (size_t r = 0; r < nr; ++r) J[r * ne + i] = (rp[r] - rm[r]) / (2 * h);
        }
      }
      return true;
    } catch (const DivergenceError&) {
      return false;  // this trial point leaves the model's range: Ceres rejects the step
    }
  }

  const Vehicle& v_;
  TrialSetup ts_;
  FreeSet fs_;
  TrialExtras ex_;
  std::vector<StateOffset> offsets_;
  RobustLoss loss_;
};

TrialCost* make_trial_cost(const Vehicle& v, const FitTrial&, const TrialSetup& ts, const FreeSet& fs,
                           const TrialExtras& ex, const FitSettings& s) {
  return new TrialCost(v, ts, fs, ex, s.initial_offsets, s.loss);
}
bool trial_residuals(const TrialCost& c, const double* x, const double* e, double* robust, double* plain) {
  return c.residuals_at(x, e, robust, plain);
}
size_t trial_extra_count(const TrialCost& c) { return c.extras(); }
int trial_failures(const TrialCost& c) { return *c.failures_; }
ceres::CostFunction* as_cost_function(TrialCost* c) { return c; }

namespace {
// The trial's residuals as a plain function, for Ceres's numeric differentiation.
struct TrialValues {
  std::shared_ptr<TrialCost> cost;
  bool operator()(double const* const* p, double* r) const { return cost->Evaluate(p, r, nullptr); }
};
}  // namespace

ceres::CostFunction* numeric_trial_cost(TrialCost* c, size_t n, size_t residuals) {
  auto* nd = new ceres::DynamicNumericDiffCostFunction<TrialValues, ceres::CENTRAL>(
      new TrialValues{std::shared_ptr<TrialCost>(c)});
  nd->AddParameterBlock(static_cast<int>(n));
  if (c->extras() > 0) nd->AddParameterBlock(static_cast<int>(c->extras()));
  nd->SetNumResiduals(static_cast<int>(residuals));
  return nd;
}

// ---- Multiple shooting: a trial cut into segments, each simulated from its own start state.

namespace {

InitialState segment_state(const double* st) {
  const double d = M_PI / 180;
  InitialState s;
  s.u = st[0], s.v = st[1], s.w = st[2];
  s.p = st[3] * d, s.q = st[4] * d, s.r = st[5] * d;
  s.x = st[6], s.y = st[7], s.z = st[8];
  s.phi = st[9] * d, s.theta = st[10] * d, s.psi = st[11] * d;
  s.rpm = st[12];
  return s;
}

}  // namespace

Maneuver shifted(const Maneuver& m, double t0, double len) {
  Maneuver o = m;
  auto shift = [&](Schedule& sch) {
    if (sch.empty()) return;
    std::vector<double> t = sch.times();
    for (auto& x : t) x -= t0;
    sch = Schedule(t, sch.values());
  };
  for (Schedule* sch : {&o.rudder, &o.stern_starboard, &o.stern_port, &o.bow, &o.command}) shift(*sch);
  for (auto& b : o.buoyancy_steps) b.t = std::max(0.0, b.t - t0);
  o.duration = len;
  return o;
}

class SegmentCost : public ceres::CostFunction {
 public:
  // blocks: coefficients; the start state (unless the first segment); the next segment's start
  // (unless the last). Residuals: the samples, then kSegState continuity defects (not the last).
  SegmentCost(const Vehicle& v, Maneuver m, SimSettings sim, std::vector<Sample> samples, FreeSet fs, bool has_start,
              bool has_next, std::array<double, kSegState> sigma_c, RobustLoss loss)
      : v_(v),
        m_(std::move(m)),
        sim_(std::move(sim)),
        samples_(std::move(samples)),
        fs_(std::move(fs)),
        has_start_(has_start),
        has_next_(has_next),
        sigma_c_(sigma_c),
        loss_(loss) {
    set_num_residuals(static_cast<int>(samples_.size() + (has_next_ ? kSegState : 0)));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(fs_.ids.size()));
    if (has_start_) mutable_parameter_block_sizes()->push_back(kSegState);
    if (has_next_) mutable_parameter_block_sizes()->push_back(kSegState);
  }
  std::shared_ptr<std::atomic<int>> failures_ = std::make_shared<std::atomic<int>>(0);

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    try {
      const bool ok = evaluate(p, residuals, jacobians);
      if (!ok) ++*failures_;
      return ok;
    } catch (const DivergenceError&) {
      ++*failures_;
      return false;
    }
  }

  // The segment's end state (output units) for the given coefficients and start.
  bool end_state(const double* x, const double* start, std::array<double, kSegState>& out) const {
    const auto tr = simulate<double>(v_, maneuver(start), sim_, fs_.dimensional(v_, x));
    for (int i = 0; i < kSegState; ++i) out[i] = tr.rows.back()[kSegColumns[i]];
    return std::isfinite(out[0]);
  }

 private:
  Maneuver maneuver(const double* start) const {
    Maneuver m = m_;
    if (has_start_) m.initial = segment_state(start);
    return m;
  }
  const double* next(double const* const* p) const { return has_next_ ? p[has_start_ ? 2 : 1] : nullptr; }

  bool values(const double* x, const double* start, const double* nxt, double* r) const {
    const auto tr = simulate<double>(v_, maneuver(start), sim_, fs_.dimensional(v_, x));
    return fill(tr, nxt, r, nullptr, 0);
  }

  template <typename T>
  bool fill(const Trajectory<T>& tr, const double* nxt, double* r, double* jac, size_t j0) const {
    const size_t n = fs_.ids.size();
    const auto none = [](size_t) { return 0.0; };
    if (!fill_samples(tr, samples_, loss_, n, j0, none, r, nullptr, nullptr, jac, n)) return false;
    if (!has_next_) return true;
    for (int i = 0; i < kSegState; ++i) {  // continuity defects, plain least squares
      const size_t row = samples_.size() + i;
      const T& y = tr.rows.back()[kSegColumns[i]];
      const double val = value_of(y);
      if (!std::isfinite(val)) return false;
      if (r) r[row] = wrap_difference(val - nxt[i], kSegColumns[i]) / sigma_c_[i];
      if constexpr (!std::is_same_v<T, double>) {
        for (size_t j = j0; j < n && j < j0 + T::DIMENSION; ++j) {
          const double d = y.v[j - j0] / sigma_c_[i];
          if (!std::isfinite(d)) return false;
          jac[row * n + j] = d;
        }
      }
    }
    return true;
  }

  bool evaluate(double const* const* p, double* residuals, double** jacobians) const {
    const size_t n = fs_.ids.size(), nr = static_cast<size_t>(num_residuals());
    const double* start = has_start_ ? p[1] : nullptr;
    const double* nxt = next(p);
    if (!jacobians || !jacobians[0]) {
      if (!values(p[0], start, nxt, residuals)) return false;
    } else {
      for (const JetChunk& c : jet_plan(n)) {
        const bool ok = with_jet_width(c.width, [&](auto width) {
          using J = ceres::Jet<double, decltype(width)::value>;
          const auto& tr = jet_run<J>(v_, maneuver(start), sim_, fs_.jets<J::DIMENSION>(v_, p[0], c.j0));
          return fill(tr, nxt, c.j0 == 0 ? residuals : nullptr, jacobians[0], c.j0);
        });
        if (!ok) return false;
      }
    }
    if (!jacobians) return true;
    size_t b = 1;
    if (has_start_) {
      if (double* J = jacobians[b]) {  // d residuals / d start: central differences
        std::array<double, kSegState> st;
        std::copy(start, start + kSegState, st.begin());
        std::vector<double> rp(nr), rm(nr);
        for (int i = 0; i < kSegState; ++i) {
          const double h = i == 12 ? 1e-3 : (i >= 6 && i <= 8) ? 1e-4 : 1e-5;
          st[i] = start[i] + h;
          if (!values(p[0], st.data(), nxt, rp.data())) return false;
          st[i] = start[i] - h;
          if (!values(p[0], st.data(), nxt, rm.data())) return false;
          st[i] = start[i];
          for (size_t r = 0; r < nr; ++r) J[r * kSegState + i] = (rp[r] - rm[r]) / (2 * h);
        }
      }
      ++b;
    }
    if (has_next_ && jacobians[b]) {  // d defect / d next start = −1/σ
      double* J = jacobians[b];
      std::fill(J, J + nr * kSegState, 0.0);
      for (int i = 0; i < kSegState; ++i) J[(samples_.size() + i) * kSegState + i] = -1.0 / sigma_c_[i];
    }
    return true;
  }

  const Vehicle& v_;
  Maneuver m_;
  SimSettings sim_;
  std::vector<Sample> samples_;
  FreeSet fs_;
  bool has_start_, has_next_;
  std::array<double, kSegState> sigma_c_;
  RobustLoss loss_;
};

SegmentCost* make_segment_cost(const Vehicle& v, Maneuver m, SimSettings sim, std::vector<Sample> samples, FreeSet fs,
                               bool has_start, bool has_next, std::array<double, kSegState> sigma_c, RobustLoss loss) {
  return new SegmentCost(v, std::move(m), std::move(sim), std::move(samples), std::move(fs), has_start, has_next,
                         sigma_c, loss);
}
bool segment_end_state(const SegmentCost& c, const double* x, const double* start, std::array<double, kSegState>& out) {
  return c.end_state(x, start, out);
}
int segment_failures(const SegmentCost& c) { return *c.failures_; }
ceres::CostFunction* as_cost_function(SegmentCost* c) { return c; }

namespace {
class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(size_t n, size_t j, double a, double mean, double sigma) : n_(n), j_(j), a_(a), mean_(mean), sigma_(sigma) {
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

ceres::CostFunction* prior_cost(size_t n, size_t j, double a, double mean, double sigma) {
  return new PriorCost(n, j, a, mean, sigma);
}

}  // namespace fit_detail
}  // namespace subsim
