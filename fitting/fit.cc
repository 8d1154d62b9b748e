#include "fitting/fit.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <array>
#include <atomic>
#include <memory>
#include <sstream>

#include "model/input.h"

namespace subsim {

std::vector<Column> input_channels(const FitTrial& t, const FitSettings& s) {
  const std::vector<Column> all = s.inputs ? *s.inputs : std::vector<Column>{cDr, cDss, cDsp, cDb};
  std::vector<Column> out;
  for (Column c : all)
    if (std::find(t.data.channels.begin(), t.data.channels.end(), c) != t.data.channels.end()) out.push_back(c);
  return out;
}

Maneuver driven_maneuver(const FitTrial& t, const FitSettings& s) {
  Maneuver m = t.maneuver;
  const auto& d = t.data;
  for (Column c : input_channels(t, s)) {
    const size_t k = static_cast<size_t>(std::find(d.channels.begin(), d.channels.end(), c) - d.channels.begin());
    std::vector<double> ts, ys;
    const double unit = c == cRpm ? 1.0 : M_PI / 180;  // control angles are logged in degrees
    for (size_t i = 0; i < d.t.size(); ++i)
      if (!std::isnan(d.values[k][i])) ts.push_back(d.t[i]), ys.push_back(d.values[k][i] * unit);
    if (ts.empty())
      throw InputError({"fit: trial `" + t.name + "`: input column `" + column_names()[c] + "` has no samples"});
    Schedule sch(ts, ys);
    switch (c) {
      case cDr: m.rudder = sch, m.zigzag.reset(); break;  // the logged rudder replaces the automatic zig-zag
      case cDss: m.stern_starboard = sch; break;
      case cDsp: m.stern_port = sch; break;
      case cDb: m.bow = sch; break;
      case cRpm:
        m.motor = MotorCommand::Rpm;
        m.command = sch;
        m.rpm_ratio = false;
        m.initial.rpm = ys.front();
        break;
      default:
        throw InputError({std::string("fit: `") + column_names()[c] + "` cannot drive a simulation (inputs: dr dss dsp db rpm)"});
    }
  }
  return m;
}

namespace {

constexpr int kChunk = 4;  // Jet width: the Jacobian is formed 4 coefficients per simulation
using J4 = ceres::Jet<double, kChunk>;

struct Sample {
  size_t row;       // output row of the simulation
  Column channel;
  double measured;
  double sigma;
};

// Simulation settings, the maneuver (driven by the measured inputs) and the samples of one trial.
struct TrialSetup {
  SimSettings sim;
  Maneuver maneuver;
  std::vector<Sample> samples;
  size_t skipped = 0;
};

TrialSetup setup_trial(const FitTrial& t, const FitSettings& s) {
  TrialSetup ts;
  ts.maneuver = driven_maneuver(t, s);
  const auto inputs = input_channels(t, s);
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
    if (std::find(inputs.begin(), inputs.end(), c) != inputs.end()) continue;  // drives, not fitted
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

// A coefficient set from a free one: dimensional value = x_j · ratio.
struct Follower {
  int id;
  size_t leader;
  double ratio;
};

// What a trial's cost needs to know of the free set: the ids, the x → dimensional scales, the
// tied coefficients; and the trial's own parameters (biases, initial-state offsets).
struct FreeSet {
  std::vector<int> ids;
  std::vector<double> scale;
  std::vector<Follower> followers;

  // The vehicle's dimensional coefficients with the free (and tied) ones set from x.
  std::vector<double> dimensional(const Vehicle& v, const double* x) const {
    std::vector<double> c = v.dimensional;
    for (size_t j = 0; j < ids.size(); ++j) c[ids[j]] = x[j] * scale[j];
    for (const auto& f : followers) c[f.id] = x[f.leader] * f.ratio;
    return c;
  }
  // The same as Jets carrying d c / d x_j for j in [j0, j0 + kChunk).
  std::vector<J4> jets(const Vehicle& v, const double* x, size_t j0) const {
    std::vector<J4> c = coefficients_as<J4>(v);
    for (size_t j = 0; j < ids.size(); ++j) {
      c[ids[j]] = J4(x[j] * scale[j]);
      if (j >= j0 && j < j0 + kChunk) c[ids[j]].v[j - j0] = scale[j];
    }
    for (const auto& f : followers) {
      c[f.id] = J4(x[f.leader] * f.ratio);
      if (f.leader >= j0 && f.leader < j0 + kChunk) c[f.id].v[f.leader - j0] = f.ratio;
    }
    return c;
  }
};

double offset_unit(StateOffset s) {  // output unit → the maneuver's internal unit
  switch (s) {
    case StateOffset::P: case StateOffset::Q: case StateOffset::R:
    case StateOffset::Phi: case StateOffset::Theta: case StateOffset::Psi: return M_PI / 180;
    default: return 1.0;
  }
}

double& state_of(InitialState& st, StateOffset s) {
  switch (s) {
    case StateOffset::U: return st.u;
    case StateOffset::V: return st.v;
    case StateOffset::W: return st.w;
    case StateOffset::P: return st.p;
    case StateOffset::Q: return st.q;
    case StateOffset::R: return st.r;
    case StateOffset::Phi: return st.phi;
    case StateOffset::Theta: return st.theta;
    case StateOffset::Psi: return st.psi;
    case StateOffset::Z: return st.z;
  }
  return st.u;
}

class TrialCost : public ceres::CostFunction {
 public:
  // extras: the trial's parameter block (biases first, then initial offsets); bias_of[r] is the
  // index in it of sample r's bias, or -1.
  TrialCost(const Vehicle& v, const FitTrial& t, TrialSetup ts, FreeSet fs, std::vector<int> bias_of,
            std::vector<StateOffset> offsets, size_t n_bias)
      : v_(v), t_(t), ts_(std::move(ts)), fs_(std::move(fs)), bias_of_(std::move(bias_of)),
        offsets_(std::move(offsets)), n_bias_(n_bias) {
    set_num_residuals(static_cast<int>(ts_.samples.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(fs_.ids.size()));
    if (extras() > 0) mutable_parameter_block_sizes()->push_back(static_cast<int>(extras()));
  }
  size_t extras() const { return n_bias_ + offsets_.size(); }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const bool ok = evaluate(p, residuals, jacobians);
    if (!ok) ++*failures_;
    return ok;
  }
  // Evaluations at which the simulation diverged or gave a non-finite value.
  std::shared_ptr<std::atomic<int>> failures_ = std::make_shared<std::atomic<int>>(0);

  bool evaluate(double const* const* p, double* residuals, double** jacobians) const {
    const size_t n = fs_.ids.size();
    const double* e = extras() > 0 ? p[1] : nullptr;
    try {
      const Maneuver m = maneuver_at(e);
      if (!jacobians || !jacobians[0]) {
        if (!residuals_at(p[0], e, m, residuals)) return false;
      } else {
        for (size_t j0 = 0; j0 < n; j0 += kChunk) {
          const auto tr = simulate<J4>(v_, m, ts_.sim, fs_.jets(v_, p[0], j0));
          if (!fill(tr, e, j0 == 0 ? residuals : nullptr, jacobians[0], j0)) return false;
        }
      }
      if (jacobians && extras() > 0 && jacobians[1]) {
        double* J = jacobians[1];
        const size_t ne = extras(), nr = ts_.samples.size();
        for (size_t r = 0; r < nr; ++r)
          for (size_t k = 0; k < ne; ++k) J[r * ne + k] = 0.0;
        for (size_t r = 0; r < nr; ++r)
          if (bias_of_[r] >= 0) J[r * ne + bias_of_[r]] = 1.0 / ts_.samples[r].sigma;
        // Initial-state offsets: central differences (the state is not a Jet in the simulator).
        std::vector<double> ep(e, e + ne), rp(nr), rm(nr);
        for (size_t k = 0; k < offsets_.size(); ++k) {
          const size_t i = n_bias_ + k;
          const double h = offset_step(offsets_[k]);
          ep[i] = e[i] + h;
          if (!residuals_at(p[0], ep.data(), maneuver_at(ep.data()), rp.data())) return false;
          ep[i] = e[i] - h;
          if (!residuals_at(p[0], ep.data(), maneuver_at(ep.data()), rm.data())) return false;
          ep[i] = e[i];
          for (size_t r = 0; r < nr; ++r) J[r * ne + i] = (rp[r] - rm[r]) / (2 * h);
        }
      }
      return true;
    } catch (const DivergenceError&) {
      return false;  // this trial point leaves the model's range: Ceres rejects the step
    }
  }

  // The trial's maneuver with the initial-state offsets applied.
  Maneuver maneuver_at(const double* e) const {
    Maneuver m = ts_.maneuver;
    for (size_t k = 0; k < offsets_.size(); ++k) apply_state_offset(m.initial, offsets_[k], e[n_bias_ + k]);
    return m;
  }

  static double offset_step(StateOffset s) {  // in output units
    switch (s) {
      case StateOffset::U: case StateOffset::V: case StateOffset::W: return 1e-5;
      case StateOffset::Z: return 1e-4;
      default: return 1e-4;  // deg, deg/s
    }
  }

  bool residuals_at(const double* x, const double* e, const Maneuver& m, double* residuals) const {
    const auto tr = simulate<double>(v_, m, ts_.sim, fs_.dimensional(v_, x));
    return fill(tr, e, residuals, nullptr, 0);
  }

  // Residuals (sim + bias − meas)/σ at the samples, and the Jacobian columns j0 .. j0+3.
  template <typename T>
  bool fill(const Trajectory<T>& tr, const double* e, double* residuals, double* jac, size_t j0) const {
    const size_t n = fs_.ids.size();
    for (size_t r = 0; r < ts_.samples.size(); ++r) {
      const auto& s = ts_.samples[r];
      if (s.row >= tr.rows.size()) return false;
      const T& y = tr.rows[s.row][s.channel];
      const double val = value_of(y) + (bias_of_[r] >= 0 ? e[bias_of_[r]] : 0.0);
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
  FreeSet fs_;
  std::vector<int> bias_of_;
  std::vector<StateOffset> offsets_;
  size_t n_bias_;
};

// ---- Multiple shooting: a trial cut into segments, each simulated from its own start state.

constexpr int kSegState = 13;  // u v w p q r x y z phi theta psi rpm, in output units
const Column kSegColumns[kSegState] = {cU, cV, cW, cP, cQ, cR, cX, cY, cZ, cPhi, cTheta, cPsi, cRpm};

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

double wrapped(double d, int i) {  // φ and ψ differences to ±180°
  if (i == 9 || i == 11) d = std::remainder(d, 360.0);
  return d;
}

// The maneuver from t0 on: schedules and steps shifted, `len` seconds long.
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
  SegmentCost(const Vehicle& v, Maneuver m, SimSettings sim, std::vector<Sample> samples, FreeSet fs,
              bool has_start, bool has_next, std::array<double, kSegState> sigma_c)
      : v_(v), m_(std::move(m)), sim_(std::move(sim)), samples_(std::move(samples)), fs_(std::move(fs)),
        has_start_(has_start), has_next_(has_next), sigma_c_(sigma_c) {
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

  // Residuals of a double run (no Jacobian).
  bool values(const double* x, const double* start, const double* nxt, double* r) const {
    const auto tr = simulate<double>(v_, maneuver(start), sim_, fs_.dimensional(v_, x));
    return fill(tr, nxt, r, nullptr, 0);
  }

  template <typename T>
  bool fill(const Trajectory<T>& tr, const double* nxt, double* r, double* jac, size_t j0) const {
    const size_t n = fs_.ids.size();
    auto put = [&](size_t row, const T& y, double target, double sigma, int wrap) {
      const double val = value_of(y);
      if (!std::isfinite(val)) return false;
      if (r) r[row] = (wrap >= 0 ? wrapped(val - target, wrap) : val - target) / sigma;
      if constexpr (!std::is_same_v<T, double>) {
        for (size_t j = j0; j < n && j < j0 + kChunk; ++j) {
          const double d = y.v[j - j0] / sigma;
          if (!std::isfinite(d)) return false;
          jac[row * n + j] = d;
        }
      }
      return true;
    };
    for (size_t k = 0; k < samples_.size(); ++k) {
      const auto& smp = samples_[k];
      if (smp.row >= tr.rows.size() || !put(k, tr.rows[smp.row][smp.channel], smp.measured, smp.sigma, -1)) return false;
    }
    if (has_next_)
      for (int i = 0; i < kSegState; ++i)
        if (!put(samples_.size() + i, tr.rows.back()[kSegColumns[i]], nxt[i], sigma_c_[i], i)) return false;
    return true;
  }

  bool evaluate(double const* const* p, double* residuals, double** jacobians) const {
    const size_t n = fs_.ids.size(), nr = static_cast<size_t>(num_residuals());
    const double* start = has_start_ ? p[1] : nullptr;
    const double* nxt = next(p);
    if (!jacobians || !jacobians[0]) {
      if (!values(p[0], start, nxt, residuals)) return false;
    } else {
      for (size_t j0 = 0; j0 < n; j0 += kChunk) {
        const auto tr = simulate<J4>(v_, maneuver(start), sim_, fs_.jets(v_, p[0], j0));
        if (!fill(tr, nxt, j0 == 0 ? residuals : nullptr, jacobians[0], j0)) return false;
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

namespace {

// The free set: ids, x scales (x_j = c_j / scale_j, so ±1 at a nonzero start) and the ties.
FreeSet free_set(const Vehicle& v, const FitSettings& s, const std::vector<double>& start_primes) {
  FreeSet fs;
  ErrorList errs;
  for (size_t j = 0; j < s.free.size(); ++j) {
    const auto id = term_id(s.free[j].name);
    if (!id) {
      errs.add("fit: unknown coefficient `" + s.free[j].name + "`");
      continue;
    }
    for (int prev : fs.ids)
      if (prev == *id) errs.add("fit: coefficient `" + s.free[j].name + "` is free twice");
    fs.ids.push_back(*id);
    const double c0 = start_primes[j] * prime_scale(v, *id);
    // Scale by the initial magnitude (or, for a zero start, by 1e-3 of the prime unit).
    fs.scale.push_back(std::abs(c0) > 0 ? std::abs(c0) : 1e-3 * prime_scale(v, *id));
  }
  for (const auto& t : s.ties) {
    const auto id = term_id(t.coefficient), lid = term_id(t.leader);
    if (!id || !lid) {
      errs.add("fit: tie `" + t.coefficient + " = " + t.leader + "`: unknown coefficient");
      continue;
    }
    size_t leader = fs.ids.size();
    for (size_t j = 0; j < fs.ids.size(); ++j)
      if (fs.ids[j] == *lid) leader = j;
    if (leader == fs.ids.size()) errs.add("fit: tie `" + t.coefficient + "`: its leader `" + t.leader + "` is not free");
    for (int f : fs.ids)
      if (f == *id) errs.add("fit: tie `" + t.coefficient + "`: a tied coefficient cannot also be free");
    for (const auto& f : fs.followers)
      if (f.id == *id) errs.add("fit: `" + t.coefficient + "` is tied twice");
    if (!std::isfinite(t.factor)) errs.add("fit: tie `" + t.coefficient + "`: factor must be finite");
    if (leader == fs.ids.size()) continue;
    // follower dim = factor · leader prime · ps(F) = x_L · scale_L · factor · ps(F) / ps(L)
    fs.followers.push_back({*id, leader, fs.scale[leader] * t.factor * prime_scale(v, *id) / prime_scale(v, *lid)});
  }
  errs.throw_if_any();
  return fs;
}

// The trial's own parameters: a bias per requested channel the trial has, then the offsets.
struct TrialExtras {
  std::vector<int> bias_of;  // per sample
  std::vector<std::string> names;
  size_t n_bias = 0;
};
TrialExtras trial_extras(const TrialSetup& ts, const FitSettings& s) {
  TrialExtras x;
  x.bias_of.assign(ts.samples.size(), -1);
  for (Column c : s.bias_channels) {
    bool has = false;
    for (size_t r = 0; r < ts.samples.size(); ++r)
      if (ts.samples[r].channel == c) x.bias_of[r] = static_cast<int>(x.n_bias), has = true;
    if (has) x.names.push_back(std::string("bias_") + column_names()[c]), ++x.n_bias;
  }
  for (StateOffset o : s.initial_offsets) x.names.push_back(std::string("initial_") + state_offset_name(o));
  return x;
}

}  // namespace

void apply_state_offset(InitialState& st, StateOffset s, double offset) {
  state_of(st, s) += offset * offset_unit(s);
}

std::optional<StateOffset> state_offset_of(const std::string& name) {
  for (StateOffset o : {StateOffset::U, StateOffset::V, StateOffset::W, StateOffset::P, StateOffset::Q, StateOffset::R,
                        StateOffset::Phi, StateOffset::Theta, StateOffset::Psi, StateOffset::Z})
    if (name == state_offset_name(o)) return o;
  return std::nullopt;
}

const char* state_offset_name(StateOffset s) {
  switch (s) {
    case StateOffset::U: return "u";
    case StateOffset::V: return "v";
    case StateOffset::W: return "w";
    case StateOffset::P: return "p";
    case StateOffset::Q: return "q";
    case StateOffset::R: return "r";
    case StateOffset::Phi: return "phi";
    case StateOffset::Theta: return "theta";
    case StateOffset::Psi: return "psi";
    case StateOffset::Z: return "z";
  }
  return "u";
}

ceres::CostFunction* trial_cost_function(const Vehicle& v, const FitTrial& t, const FitSettings& s,
                                         std::vector<double>* x0) {
  std::vector<double> start;
  for (const auto& f : s.free) start.push_back(v.prime[term_id_or_die(f.name)]);
  FreeSet fs = free_set(v, s, start);
  x0->clear();
  for (size_t j = 0; j < fs.ids.size(); ++j) x0->push_back(v.dimensional[fs.ids[j]] / fs.scale[j]);
  TrialSetup ts = setup_trial(t, s);
  TrialExtras ex = trial_extras(ts, s);
  return new TrialCost(v, t, std::move(ts), std::move(fs), ex.bias_of, s.initial_offsets, ex.n_bias);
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
  FitResult res;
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
  ceres::Problem problem;
  std::vector<TrialSetup> setups;
  std::vector<TrialExtras> extras;
  // One parameter block per trial with biases or offsets; deque-like storage (never moved).
  std::vector<std::unique_ptr<std::vector<double>>> eblocks;
  std::vector<TrialCost*> costs;
  const bool shooting = s.segment > 0;
  if (shooting && (!s.bias_channels.empty() || !s.initial_offsets.empty()))
    throw InputError({"fit: multiple shooting estimates every segment's start state; it does not combine with "
                      "--bias or --initial-state"});
  if (shooting && s.numeric_jacobian) throw InputError({"fit: multiple shooting needs the Jet Jacobians"});
  std::vector<std::unique_ptr<TrialCost>> unowned;            // with multiple shooting: for the RMS only
  std::vector<std::unique_ptr<std::vector<double>>> sblocks;  // segment start states
  std::vector<std::string> sblock_names;
  std::vector<SegmentCost*> segments;
  std::vector<std::pair<ceres::ResidualBlockId, size_t>> defect_blocks;  // (block, samples before the defects)
  for (const auto& t : trials) {
    setups.push_back(setup_trial(t, s));
    res.skipped_samples += setups.back().skipped;
    res.residuals += setups.back().samples.size();
    if (setups.back().samples.empty()) throw InputError({"fit: trial `" + t.name + "` has no samples"});
    extras.push_back(trial_extras(setups.back(), s));
    const auto& ex = extras.back();
    auto* tc = new TrialCost(v, t, setups.back(), fs, ex.bias_of, s.initial_offsets, ex.n_bias);
    costs.push_back(tc);
    eblocks.push_back(std::make_unique<std::vector<double>>(tc->extras(), 0.0));
    if (shooting) {
      unowned.emplace_back(tc);
      const TrialSetup& ts = setups.back();
      const Maneuver& man = ts.maneuver;
      if (man.zigzag)
        throw InputError({"fit: trial `" + t.name + "`: multiple shooting cannot restart an automatic zig-zag "
                          "mid-run; log the rudder (dr) so that it drives the trial"});
      const double T = s.sim.duration.value_or(man.duration);
      std::vector<double> bounds = {0.0};
      while (bounds.back() + 1.5 * s.segment < T) bounds.push_back(bounds.back() + s.segment);
      bounds.push_back(T);
      const size_t S = bounds.size() - 1;
      auto time_of = [&](const Sample& smp) { return smp.row == 0 ? 0.0 : ts.sim.output_times[smp.row - 1]; };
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
        for (const auto& smp : ts.samples) {
          const double tt = time_of(smp);
          if ((tt > a + 1e-9 && tt <= b + 1e-9) || (j == 0 && tt <= 1e-12)) mine.push_back(smp);
        }
        for (const auto& smp : mine)
          if (time_of(smp) > a + 1e-9) sim.output_times.push_back(time_of(smp) - a);
        sim.output_times.push_back(b - a);
        std::sort(sim.output_times.begin(), sim.output_times.end());
        sim.output_times.erase(std::unique(sim.output_times.begin(), sim.output_times.end(),
                                           [](double p, double q) { return std::abs(p - q) < 1e-9; }),
                               sim.output_times.end());
        for (auto& smp : mine) {
          const double tt = time_of(smp) - a;
          smp.row = tt <= 1e-9 ? 0
                               : 1 + static_cast<size_t>(std::lower_bound(sim.output_times.begin(), sim.output_times.end(),
                                                                          tt - 1e-9) - sim.output_times.begin());
        }
        auto* sc = new SegmentCost(v, shifted(man, a, b - a), sim, mine, fs, j > 0, j + 1 < S, sigma_c);
        segments.push_back(sc);
        ceres::LossFunction* loss = s.huber > 0 ? new ceres::HuberLoss(s.huber) : nullptr;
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
            ok = sc->end_state(x.data(), j > 0 ? sblocks[first_block + j - 1]->data() : nullptr, end);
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
              if (smp.channel == kSegColumns[i] && std::abs(time_of(smp) - b) < best)
                best = std::abs(time_of(smp) - b), nb[i] = smp.measured;
          }
        }
        const auto id = problem.AddResidualBlock(sc, loss, pb);
        if (j + 1 < S) defect_blocks.push_back({id, mine.size()});
      }
      res.shooting_segments += S;
      continue;
    }
    ceres::CostFunction* cf = tc;
    if (s.numeric_jacobian) {
      auto* nd = new ceres::DynamicNumericDiffCostFunction<TrialValues, ceres::CENTRAL>(
          new TrialValues{std::shared_ptr<TrialCost>(tc)});
      nd->AddParameterBlock(static_cast<int>(n));
      if (tc->extras() > 0) nd->AddParameterBlock(static_cast<int>(tc->extras()));
      nd->SetNumResiduals(static_cast<int>(setups.back().samples.size()));
      cf = nd;
    }
    ceres::LossFunction* loss = s.huber > 0 ? new ceres::HuberLoss(s.huber) : nullptr;
    if (tc->extras() > 0)
      problem.AddResidualBlock(cf, loss, x.data(), eblocks.back()->data());
    else
      problem.AddResidualBlock(cf, loss, x.data());
  }
  for (size_t j = 0; j < n; ++j) {
    const auto& f = s.free[j];
    const double a = scale[j] / pscale[j];  // prime = a·x
    if (f.prior_mean && f.prior_sigma)
      problem.AddResidualBlock(new PriorCost(n, j, a, *f.prior_mean, *f.prior_sigma), nullptr, x.data());
    if (f.lower) problem.SetParameterLowerBound(x.data(), static_cast<int>(j), *f.lower / a);
    if (f.upper) problem.SetParameterUpperBound(x.data(), static_cast<int>(j), *f.upper / a);
  }
  // RMS per trial and channel (biases included), before and after.
  // Before the fit, a trial that diverges at the start is bad input (Ceres could not take a
  // first step from it), unless multiple shooting starts each segment from its own state.
  auto rms_now = [&](bool after) {
    const bool refuse = !after && !shooting;
    for (size_t k = 0; k < trials.size(); ++k) {
      std::vector<double> r(setups[k].samples.size());
      try {
        const double* e = eblocks[k]->data();
        if (!costs[k]->residuals_at(x.data(), e, costs[k]->maneuver_at(e), r.data())) {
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
      for (size_t i = 0; i < r.size(); ++i) {
        const auto& smp = setups[k].samples[i];
        const double err = r[i] * smp.sigma;
        acc[smp.channel].first += err * err, acc[smp.channel].second++;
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
  for (const auto* c : costs) res.failed_evaluations += *c->failures_;
  for (const auto* c : segments) res.failed_evaluations += *c->failures_;
  for (const auto& [id, ns] : defect_blocks) {
    std::vector<double> r(ns + kSegState);
    double c = 0;
    if (problem.EvaluateResidualBlock(id, false, &c, r.data(), nullptr))
      for (int i = 0; i < kSegState; ++i) res.max_defect = std::max(res.max_defect, std::abs(r[ns + i]));
    else
      res.max_defect = INFINITY;
  }
  rms_now(true);
  for (size_t j = 0; j < n; ++j) {
    const double a = scale[j] / pscale[j];
    res.estimate.push_back(x[j] * a);
    const auto& f = s.free[j];
    const double tol = 1e-9 * std::max(1.0, std::abs(x[j]));
    res.at_bound.push_back((f.lower && std::abs(x[j] - *f.lower / a) < tol) ||
                           (f.upper && std::abs(x[j] - *f.upper / a) < tol));
  }
  for (size_t i = 0; i < s.ties.size(); ++i) {
    const auto& f = fs.followers[i];
    res.tied_names.push_back(s.ties[i].coefficient);
    res.tied_values.push_back(x[f.leader] * f.ratio / prime_scale(v, f.id));
  }
  // Every parameter in column order: the coefficients, then each trial's own.
  std::vector<double*> blocks = {x.data()};
  std::vector<std::string> all_names = res.names;
  std::vector<size_t> block_start = {0};
  size_t N = n;
  for (size_t k = 0; k < trials.size(); ++k) {
    if (eblocks[k]->empty()) continue;
    blocks.push_back(eblocks[k]->data());
    block_start.push_back(N);
    N += eblocks[k]->size();
    for (const auto& nm : extras[k].names) all_names.push_back(trials[k].name + ":" + nm);
  }
  for (const auto& b : sblocks) {  // segment start states (multiple shooting)
    blocks.push_back(b->data());
    N += b->size();
  }
  all_names.insert(all_names.end(), sblock_names.begin(), sblock_names.end());
  // Jacobian of the whitened residuals in the scaled parameters: singular values, condition,
  // collinearity of the free coefficients.
  Eigen::MatrixXd V;
  Eigen::VectorXd sv;
  ceres::CRSMatrix crs;
  double cost = 0;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  const bool jacobian_ok = problem.Evaluate(eo, &cost, nullptr, nullptr, &crs);
  if (jacobian_ok) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
    sv = svd.singularValues();
    V = svd.matrixV();
    for (int i = 0; i < sv.size(); ++i) res.singular_values.push_back(sv(i));
    res.condition = sv(sv.size() - 1) > 0 ? sv(0) / sv(sv.size() - 1) : INFINITY;
    Eigen::MatrixXd S = J.leftCols(static_cast<long>(n));
    for (long c = 0; c < S.cols(); ++c) {
      const double nc = S.col(c).norm();
      if (nc > 0) S.col(c) /= nc;
    }
    const Eigen::VectorXd ss = Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues();
    res.collinearity = ss(ss.size() - 1) > 0 ? 1.0 / ss(ss.size() - 1) : INFINITY;
  }
  // Covariance of the estimates (whitened residuals: unit variance): ceres::Covariance with
  // DENSE_SVD, which refuses a rank-deficient Jacobian (its return value is checked). Then the
  // directions the data cannot see (singular values below 1e-10 of the largest) give an
  // infinite σ to every parameter that has a share in them, rather than the pseudo-inverse's
  // confident 0.
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance cov(co);
  std::vector<const double*> cblocks(blocks.begin(), blocks.end());
  std::vector<double> C(N * N, NAN);
  // (ceres::Covariance must not be asked when the Jacobian cannot be evaluated: it crashes.)
  res.covariance_ok = jacobian_ok && cov.Compute(cblocks, &problem) && cov.GetCovarianceMatrix(cblocks, C.data());
  if (!res.covariance_ok && sv.size() == static_cast<long>(N)) {
    // Rank deficient: the well-determined part from the SVD, infinity along the null space.
    for (size_t i = 0; i < N; ++i)
      for (size_t j = 0; j < N; ++j) {
        double c = 0;
        for (long k = 0; k < sv.size(); ++k) {
          if (sv(k) <= 1e-10 * sv(0)) {
            if (std::abs(V(i, k)) > 1e-8 && std::abs(V(j, k)) > 1e-8) c = INFINITY;
            continue;
          }
          c += V(i, k) * V(j, k) / (sv(k) * sv(k));
        }
        C[i * N + j] = c;
      }
    for (long k = 0; k < sv.size(); ++k) {
      if (sv(k) > 1e-10 * sv(0)) continue;
      long worst = 0;  // the parameter with the largest share in this blind direction
      V.col(k).cwiseAbs().maxCoeff(&worst);
      res.suggested_drop.push_back(all_names[static_cast<size_t>(worst)]);
    }
  }
  res.std_error.assign(n, NAN);
  res.correlation.assign(n, std::vector<double>(n, NAN));
  for (size_t i = 0; i < n; ++i) {
    const double ai = scale[i] / pscale[i];
    res.std_error[i] = std::sqrt(std::max(C[i * N + i], 0.0)) * ai;
    for (size_t j = 0; j < n; ++j) {
      const double d = std::sqrt(C[i * N + i] * C[j * N + j]);
      res.correlation[i][j] = std::isfinite(d) && d > 0 ? C[i * N + j] / d : NAN;
    }
  }
  for (size_t k = 0, b = 1; k < trials.size(); ++k) {
    if (eblocks[k]->empty()) continue;
    for (size_t i = 0; i < eblocks[k]->size(); ++i) {
      const size_t col = block_start[b] + i;
      res.trial_parameters.push_back({trials[k].name, extras[k].names[i], (*eblocks[k])[i],
                                      std::sqrt(std::max(C[col * N + col], 0.0))});
    }
    ++b;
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
  j["failed_evaluations"] = r.failed_evaluations;
  j["covariance_ok"] = r.covariance_ok;
  auto num = [](double x) {
    return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json();
  };
  if (r.shooting_segments) j["shooting"] = {{"segments", r.shooting_segments}, {"max_defect_sigma", num(r.max_defect)}};
  nlohmann::ordered_json cs = nlohmann::ordered_json::array();
  for (size_t k = 0; k < r.names.size(); ++k)
    cs.push_back({{"name", r.names[k]}, {"initial", r.initial[k]}, {"estimate", r.estimate[k]},
                  {"std_error", num(r.std_error[k])},
                  {"ci95", {num(r.estimate[k] - 1.96 * r.std_error[k]), num(r.estimate[k] + 1.96 * r.std_error[k])}},
                  {"at_bound", static_cast<bool>(r.at_bound[k])},
                  {"unidentifiable", unidentifiable(r, k)}});
  j["coefficients"] = cs;
  nlohmann::ordered_json ties = nlohmann::ordered_json::array();
  for (size_t k = 0; k < r.tied_names.size(); ++k) ties.push_back({{"name", r.tied_names[k]}, {"value", r.tied_values[k]}});
  j["tied"] = ties;
  nlohmann::ordered_json tp = nlohmann::ordered_json::array();
  for (const auto& p : r.trial_parameters)
    tp.push_back({{"trial", p.trial}, {"name", p.name}, {"estimate", p.estimate}, {"std_error", num(p.std_error)}});
  j["trial_parameters"] = tp;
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
  j["collinearity_index"] = num(r.collinearity);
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
    << (r.shooting_segments ? "Multiple shooting: " + std::to_string(r.shooting_segments) +
                                  " segments; the largest continuity defect at the end is " + std::to_string(r.max_defect) +
                                  " of its σ (1/100 of the channel's σ). The RMS below are of one simulation of each whole trial.\n\n"
                            : std::string())
    << (r.failed_evaluations ? std::to_string(r.failed_evaluations) +
                                   " evaluations failed (the simulation diverged at those trial coefficients; "
                                   "Ceres was told so and shortened its step).\n\n"
                             : std::string())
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
  for (size_t k = 0; k < r.tied_names.size(); ++k) {
    std::snprintf(b, sizeof b, "%s%s = %.8g", k ? ", " : "\nTied (set from the free coefficients, not fitted themselves): ",
                  r.tied_names[k].c_str(), r.tied_values[k]);
    o << b << (k + 1 == r.tied_names.size() ? ".\n" : "");
  }
  if (!r.trial_parameters.empty()) {
    o << "\n## Per-trial parameters\n\nSensor biases (measured = true + bias) and initial-state offsets from the "
         "maneuver's, in output units.\n\n| trial | parameter | estimate | std error |\n|---|---|---|---|\n";
    for (const auto& p : r.trial_parameters) {
      std::snprintf(b, sizeof b, "| %s | %s | %.6g | %.3g |\n", p.trial.c_str(), p.name.c_str(), p.estimate, p.std_error);
      o << b;
    }
  }
  if (!r.covariance_ok) o << "\nThe covariance could not be computed (ceres::Covariance failed).\n";
  o << "\n## Identifiability\n\nSingular values of the scaled, whitened Jacobian:";
  for (double s : r.singular_values) o << " " << s;
  o << "; condition number " << r.condition << ". Collinearity index of the free coefficients "
    << r.collinearity << (r.collinearity > 15 ? " (above 15: poorly identifiable together)" : " (below 15: acceptable)")
    << ".\n\nPairs with |correlation| > 0.9:";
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
