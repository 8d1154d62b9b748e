// SPDX-License-Identifier: BSD-3-Clause
// Template definitions of simulate<T>(); included by simulator.h.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "model/actuator.h"
#include "model/autopilot.h"

namespace subsim {
namespace detail {

// The pieces of every schedule in force over one step, and the buoyancy then.
struct StepInputs {
  int dr = -1, dss = -1, dsp = -1, db = -1, cmd = -1;
  int power_branch = -1;  // the power limit held off (0) or on (1) over the step; −1 by P's sign
  BuoyancyState buoyancy;
  std::array<int, 5> actuator_phase{};  // per actuated channel, the phase of its segment
};

inline StepInputs step_inputs(const Vehicle& v, const Maneuver& m, double t) {
  StepInputs s;
  s.dr = m.rudder.piece(t);
  s.dss = m.stern_starboard.piece(t);
  s.dsp = m.stern_port.piece(t);
  s.db = m.bow.piece(t);
  s.cmd = m.command.piece(t);
  s.buoyancy.b = v.buoyancy;
  for (int i = 0; i < 3; ++i) s.buoyancy.moment[i] = v.cb[i] * v.buoyancy;
  for (const auto& b : m.buoyancy_steps) {
    if (b.t <= t) {
      s.buoyancy.b += b.delta;
      for (int i = 0; i < 3; ++i) s.buoyancy.moment[i] += b.at[i] * b.delta;
    }
  }
  return s;
}

// Where g rises through 0 in (0, h], g(0) = fa < 0 ≤ g(h) = fb: Illinois-modified regula falsi on
// the step length. Stops at |g| < tol_g (the point found) or on a bracket narrower than
// 1e-12·max(1, t) s (its right end, where g ≥ 0), or after max_it iterations.
template <typename G>
double illinois_root(const G& g, double fa, double h, double fb, double t, int max_it, double tol_g) {
  double a = 0.0, b = h, root = h;
  int side = 0;
  for (int it = 0; it < max_it && b - a > 1e-12 * std::max(1.0, t); ++it) {
    const double c = b - fb * (b - a) / (fb - fa);
    const double fc = g(c);
    root = b;
    if (std::abs(fc) < tol_g) {
      root = c;
      break;
    }
    if (fc >= 0.0) {
      b = c, fb = fc, root = b;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c, fa = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  return root;
}

inline std::string format_state(const std::vector<std::pair<const char*, double>>& kv) {
  std::ostringstream o;
  o.precision(6);
  for (size_t i = 0; i < kv.size(); ++i) o << (i ? ", " : "") << kv[i].first << "=" << kv[i].second;
  return o.str();
}

template <typename T>
class Runner {
 public:
  Runner(const Vehicle& v, const Maneuver& m, const SimSettings& s, const std::vector<T>& coef)
      : v_(v),
        m_(m),
        opt_(options_for(v, m, s.mode, s.model)),
        dyn_(v, opt_, coef, m.motor),
        mode_(s.mode),
        dt_(s.dt.value_or(m.dt)),
        out_dt_(s.output_dt.value_or(m.output_dt)),
        duration_(s.duration.value_or(m.duration)),
        out_times_(s.output_times),
        diagnostics_(s.diagnostics),
        interrupted_(s.interrupted) {
    check_run(m, s);
    breaks_ = m.breakpoints();
    const double u0 = m.initial.u;
    rpm0_ = m.initial.rpm ? *m.initial.rpm : 60.0 * dyn_.steady_rps(u0);
    if (m.zigzag) {
      zz_angle_ = m.zigzag->angle;
      // Target direction d = sign(N_δr δr) (§9.4): a positive N gives ψ̇ > 0; in the vertical
      // plane d = sign(M_δs δs), a positive M giving θ̇ > 0.
      const double gain = m.zigzag->vertical() ? v.coefficient("MDSS") + v.coefficient("MDSP") +
                                                     v.coefficient("MDSSE") + v.coefficient("MDSPE")
                                               : v.coefficient("NDR") + v.coefficient("NDRE");
      zz_dir_ = (gain * zz_angle_ >= 0) ? 1.0 : -1.0;
      if (gain == 0) zz_dir_ = zz_angle_ > 0 ? 1.0 : -1.0;
    }
    speed_limit_ = 100.0 * std::max(1.0, v.length);
    if (mode_ == Mode::Consistent) {
      setup_channels();
    } else if (m.autopilot) {
      throw InputError({m.file + ": an autopilot runs in the consistent mode only (the listing mode is the "
                                 "thesis program as printed, which has none)"});
    }
  }

  size_t expected_rows() const {
    if (!out_times_.empty()) return out_times_.size() + 1;
    return static_cast<size_t>(std::ceil(duration_ / out_dt_ - 1e-9)) + 2;
  }

  // Into tr, whose rows' storage is kept (simulate_into).
  void run(Trajectory<T>& tr) {
    tr.rows.clear();
    tr.rates.clear();
    tr.event_times.clear();
    tr.rows.reserve(expected_rows());  // a row of Jets is ~5 kB: no regrowth of large buffers
    if (mode_ == Mode::Consistent)
      run_consistent(tr);
    else
      run_listing(tr);
  }

  // ---- the consistent-mode ODE, for other integrators (CVODES) ----
  State<T> initial_state() const {
    const auto& s0 = m_.initial;
    State<T> x;
    x[kU] = T(s0.u), x[kV] = T(s0.v), x[kW] = T(s0.w);
    x[kP] = T(s0.p), x[kQ] = T(s0.q), x[kR] = T(s0.r);
    x[kXe] = T(s0.x), x[kYe] = T(s0.y), x[kZe] = T(s0.z);
    const auto q = quaternion_from_euler(s0.phi, s0.theta, s0.psi);
    for (int i = 0; i < 4; ++i) x[kQ0 + i] = T(q[i]);
    x[kRps] = T(rpm0_ / 60.0);
    x[kDist] = T(0.0);
    return x;
  }
  // The pieces of the schedules and the phases of the actuators in force over a step from t.
  StepInputs inputs_at(double t) const {
    StepInputs s = step_inputs(v_, m_, t);
    for (size_t k = 0; k < ch_.size(); ++k)
      if (ch_[k].on) s.actuator_phase[k] = ch_[k].seg.phase_at(t);
    return s;
  }
  void rhs(double t, const State<T>& x, const StepInputs& in, State<T>& dx) const { f(t, x, in, dx); }
  ControlInputs<T> controls_at(const StepInputs& in, double t) const { return controls(in, T(t)); }
  // ---- actuators and the autopilot (consistent mode) ----
  // At the start: every actuated channel at rest at its initial deflection, then the first
  // boundary (the autopilot's first sample, the tables' first pieces).
  void begin(const State<T>& x) {
    for (size_t k = 0; k < ch_.size(); ++k) {
      Channel& c = ch_[k];
      if (!c.on) continue;
      const double d = c.from_table ? c.table(0.0) : (k == 4 ? rpm0_ : 0.0);
      c.seg = ActuatorSegment<T>(c.lim, T(0.0), T(d), T(d), 0.0);
      c.switches.clear();
      c.piece = -2;
    }
    next_sample_ = 0;
    zz_planned_ = false;
    if (ap_) ap_->reset();
    boundary(0.0, x);
  }
  // At a stop: a sample of the autopilot, a new piece of a table, the zig-zag's start.
  void boundary(double t, const State<T>& x) {
    if (ap_ && t < duration_ && std::abs(t - next_sample_ * ap_->sample_dt()) <= 1e-9 * std::max(1.0, t)) {
      const auto o = ap_->sample(t, x);
      ++next_sample_;
      if (o.rudder) replan(0, T(t), *o.rudder, 0.0);
      if (o.stern || o.differential) {  // both planes: the mean from the pitch loop, ± the roll loop's
        const T s = o.stern.value_or(T(0.0)), d = o.differential.value_or(T(0.0));
        replan(1, T(t), T(s + d), 0.0), replan(2, T(t), T(s - d), 0.0);
      }
      if (o.rpm) replan(4, T(t), *o.rpm, 0.0);
    }
    for (size_t k = 0; k < ch_.size(); ++k) {
      Channel& c = ch_[k];
      if (!c.on || !c.from_table) continue;
      const int p = c.table.piece(t);
      if (p != c.piece) {
        replan(k, T(t), c.table.eval(p, T(t)), c.table.slope(p));
        c.piece = p;
      }
    }
    if (zz_actuated() && zz_active_ && !zz_planned_) {
      zz_replan(T(t));
      zz_planned_ = true;
    }
  }
  // The next stop after t that the actuators and the autopilot need (∞ if none).
  double next_dynamic_stop(double t) const {
    const double eps = 1e-9 * std::max(1.0, t);
    double nxt = std::numeric_limits<double>::infinity();
    if (ap_) nxt = std::min(nxt, next_sample_ * ap_->sample_dt());
    for (const auto& c : ch_)
      for (double s : c.switches)
        if (s > t + eps) nxt = std::min(nxt, s);
    return nxt > t + eps ? nxt : std::numeric_limits<double>::infinity();
  }
  // The controls depend on the state (an autopilot, or an actuator after a zig-zag flip): the
  // CVODES sensitivities do not carry that dependence.
  bool state_dependent_controls() const { return ap_.has_value() || zz_actuated(); }
  void record(double t, const State<T>& x, Trajectory<T>& tr) { record_consistent(t, x, inputs_at(t), tr); }
  const std::vector<double>& breakpoints() const { return breaks_; }
  double duration() const { return duration_; }
  double output_dt() const { return out_dt_; }
  const Dynamics<T>& dynamics() const { return dyn_; }
  const ModelOptions& options() const { return opt_; }
  // Zig-zag: active from its start; g = d·(ψ − ψ0) − check (θ for the vertical zig-zag), rising
  // through 0 at a flip.
  bool zigzag() const { return m_.zigzag.has_value(); }
  bool zigzag_active() const { return zz_active_; }
  void set_zigzag_active(double t) { zz_active_ = m_.zigzag && t >= m_.zigzag->start - 1e-12; }
  double zigzag_g(const State<T>& x) const { return zz_g(zz_angle_of(x)); }
  double zigzag_direction() const { return zz_dir_; }
  void zigzag_flip(double t) {
    zz_angle_ = -zz_angle_, zz_dir_ = -zz_dir_;
    if (zz_actuated()) zz_replan(T(t));
  }
  // The zig-zag's trigger angle (heading, or pitch in the vertical plane), its rate, and the
  // angle as a scalar of any type (for the event-time derivative).
  double zigzag_rate(const State<T>& x) const {
    return m_.zigzag && m_.zigzag->vertical() ? pitch_rate(x) : heading_rate(x);
  }
  template <typename S>
  S zigzag_angle_t(const std::array<S, kStateSize>& x) const {
    return m_.zigzag && m_.zigzag->vertical() ? pitch_t(x) : heading_t(x);
  }
  void check_state(double t, const State<T>& x) const {
    Eigen::Matrix<double, 3, 3> R;
    rotation_from_quaternion(value_of(x[kQ0]), value_of(x[kQ1]), value_of(x[kQ2]), value_of(x[kQ3]), R);
    const auto e = euler_from_rotation(R);
    check(t, {value_of(x[kU]), value_of(x[kV]), value_of(x[kW]), value_of(x[kP]), value_of(x[kQ]), value_of(x[kR]),
              value_of(x[kXe]), value_of(x[kYe]), value_of(x[kZe]), e[0], e[1], e[2]});
  }

 private:
  static ModelOptions options_for(const Vehicle& v, const Maneuver& m, Mode mode, ModelKind kind) {
    ModelOptions o = effective_options(v, m);
    // Model configurations of spec §3.5 unless a file set the flag.
    const bool aug = kind == ModelKind::Augmented;
    if (!o.crosopt_set) o.crosopt = aug ? CrossflowOption::Blended : CrossflowOption::Revised;
    if (!o.race_set) o.race_model = aug;
    if (!o.blend_set) o.blend_max = mode == Mode::Consistent;  // AMBIG-10: continuous unless the listing
    if (!o.passive_set) o.passive = mode == Mode::Consistent;
    if (!o.alpha_fold_set && o.passive) o.alpha_fold_astern = true;  // astern is not high angle
    if (mode == Mode::Listing) {                                     // the program as printed (§13)
      o.alpha_rule = AlphaRule::Listing;
      o.eta_rule = EtaRule::Listing;
      o.full_rigid_body = false;
      o.arap_roll_term = true;
      o.passive = false;
    }
    return o;
  }

  ControlInputs<T> controls(const StepInputs& in, const T& t) const {
    ControlInputs<T> c;
    const auto& ph = in.actuator_phase;
    const T zz(zz_active_ ? zz_angle_ : 0.0);
    c.dr = ch_[0].on ? ch_[0].seg.at(ph[0], t) : zz_drives(0) ? zz : m_.rudder.eval(in.dr, t);
    c.dss = ch_[1].on ? ch_[1].seg.at(ph[1], t) : zz_drives(1) ? zz : m_.stern_starboard.eval(in.dss, t);
    c.dsp = ch_[2].on ? ch_[2].seg.at(ph[2], t) : zz_drives(2) ? zz : m_.stern_port.eval(in.dsp, t);
    c.db = ch_[3].on ? ch_[3].seg.at(ph[3], t) : m_.bow.eval(in.db, t);
    if (ch_[4].on) {
      c.command = ch_[4].seg.at(ph[4], t);
    } else {
      c.command = m_.command.empty() ? T(rpm0_) : m_.command.eval(in.cmd, t);
      if (m_.rpm_ratio) c.command = c.command * rpm0_;
    }
    return c;
  }

  // Next stop after t: the next grid point n·dt, breakpoint, output time or the end.
  double next_stop(double t) const {
    const double eps = 1e-9 * dt_;
    double nxt = (std::floor(t / dt_ + 1e-9) + 1.0) * dt_;
    double nout = (std::floor(t / out_dt_ + 1e-9) + 1.0) * out_dt_;
    if (!out_times_.empty()) {
      auto o = std::upper_bound(out_times_.begin(), out_times_.end(), t + eps);
      nout = o == out_times_.end() ? duration_ : *o;
    }
    nxt = std::min(nxt, nout);
    auto it = std::upper_bound(breaks_.begin(), breaks_.end(), t + eps);
    if (it != breaks_.end()) nxt = std::min(nxt, *it);
    nxt = std::min(nxt, next_dynamic_stop(t));
    return std::min(nxt, duration_);
  }

  // The channels that an actuator or the autopilot drives (consistent mode): 0 rudder, 1 and 2
  // the starboard and port stern planes, 3 the bow planes, 4 the rpm command.
  void setup_channels() {
    const Actuators& a = v_.actuators;
    if (m_.autopilot) ap_.emplace(v_, m_, [this](double u) { return 60.0 * dyn_.steady_rps(u); });
    const bool rpm = m_.motor == MotorCommand::Rpm;
    const ActuatorLimits* lim[5] = {&a.rudder, &a.stern, &a.stern, &a.bow, &a.shaft};
    const bool by_ap[5] = {ap_ && ap_->drives_rudder(), ap_ && ap_->drives_stern(), ap_ && ap_->drives_stern(), false,
                           ap_ && ap_->drives_rpm()};
    const Schedule* tables[5] = {&m_.rudder, &m_.stern_starboard, &m_.stern_port, &m_.bow, &m_.command};
    for (size_t k = 0; k < 5; ++k) {
      Channel& c = ch_[k];
      c.lim = *lim[k];
      c.on = (k < 4 || rpm) && ((c.lim.limited() && !m_.logged[k]) || by_ap[k]);
      if (!c.on || by_ap[k] || zz_drives(k)) continue;
      c.from_table = true;
      if (k == 4) {
        c.table = m_.command.empty() ? Schedule(rpm0_) : m_.command;
        if (m_.rpm_ratio) c.table.scale(rpm0_);
      } else {
        c.table = tables[k]->empty() ? Schedule(0.0) : *tables[k];
      }
      if (std::isfinite(c.lim.max)) c.table = c.table.clamped(c.lim.max);
      for (double t : c.table.times())
        if (t > 0 && t < duration_) breaks_.push_back(t);
    }
    std::sort(breaks_.begin(), breaks_.end());
    breaks_.erase(std::unique(breaks_.begin(), breaks_.end()), breaks_.end());
  }

  // A new command for channel k from time t0 (its deflection there is where it starts).
  void replan(size_t k, const T& t0, const T& c0, double slope) {
    Channel& c = ch_[k];
    T cmd = c0;
    if (std::isfinite(c.lim.max)) {
      const double v = value_of(cmd);
      if (v > c.lim.max) cmd = T(c.lim.max);
      if (v < -c.lim.max) cmd = T(-c.lim.max);
    }
    const T d0 = c.seg.left(t0);
    c.seg = ActuatorSegment<T>(c.lim, t0, d0, cmd, slope);
    c.switches.clear();
    c.seg.switch_times(c.switches);
  }

  // The zig-zag flip time as a Jet: τ(p) solves g(x(τ), p) = 0, dτ/dp = −(∂g/∂p)/ġ (x the state
  // at the flip, g the event function before it; with double, just t). A flip with ġ ≈ 0 gets
  // no sensitivity (dτ/dp = 0).
  T flip_time(double t, const State<T>& x) const {
    if constexpr (std::is_same_v<T, double>) {
      (void)x;
      return t;
    } else {
      T tau(t);
      const double gdot = zz_dir_ * zigzag_rate(x);
      if (std::abs(gdot) >= 1e-12) tau.v = -(zz_dir_ * zigzag_angle_t(x)).v / gdot;
      return tau;
    }
  }

  bool is_output_time(double t) const {
    if (!out_times_.empty()) {
      auto o = std::lower_bound(out_times_.begin(), out_times_.end(), t - 1e-9 * std::max(1.0, t));
      return o != out_times_.end() && std::abs(*o - t) <= 1e-9 * std::max(1.0, t);
    }
    const double k = std::round(t / out_dt_);
    return std::abs(t - k * out_dt_) <= 1e-9 * std::max(1.0, t) || std::abs(t - duration_) < 1e-12;
  }

  // ---------------- consistent mode: one ODE, RK4 over it ----------------
  void f(double t, const State<T>& x, const StepInputs& in, State<T>& dx, Diagnostics<T>* d = nullptr) const {
    ControlInputs<T> c = controls(in, T(t));
    c.power_branch = in.power_branch;
    c.hull_power = &hull_power_;
    dyn_.derivative(T(t), x, c, in.buoyancy, dx, d, dyn_.vortex_on() ? &vortex_ : nullptr);
    for (int i = 0; i < 3; ++i) dx[kXe + i] += m_.current[i];  // over ground = through the water + current
  }

  void push_vortex(const State<T>& x) {
    if (!dyn_.vortex_on()) return;
    const auto& sv = v_.sail;
    vortex_.push(value_of(x[kDist]), x[kV] + sv.x_fw * x[kR] - sv.z_fw * x[kP],
                 x[kV] + sv.x25 * x[kR] - sv.z_fw * x[kP]);
  }

  // Classical RK4 (4 stages, weights 1/6 1/3 1/3 1/6) with the controls of the step's pieces
  // evaluated at each stage time.
  State<T> rk4(const State<T>& x, double t, double h, const StepInputs& in) const {
    State<T> k1, k2, k3, k4, y;
    f(t, x, in, k1);  // stage 1 at t
    stage_power_[0] = hull_power_;
    for (int i = 0; i < kStateSize; ++i) y[i] = x[i] + (0.5 * h) * k1[i];
    f(t + 0.5 * h, y, in, k2);  // stage 2 at t + h/2
    stage_power_[1] = hull_power_;
    for (int i = 0; i < kStateSize; ++i) y[i] = x[i] + (0.5 * h) * k2[i];
    f(t + 0.5 * h, y, in, k3);  // stage 3 at t + h/2
    stage_power_[2] = hull_power_;
    for (int i = 0; i < kStateSize; ++i) y[i] = x[i] + h * k3[i];
    f(t + h, y, in, k4);  // stage 4 at t + h
    stage_power_[3] = hull_power_;
    for (int i = 0; i < kStateSize; ++i) y[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    return y;
  }

  double heading_of(const State<T>& x) const {
    Eigen::Matrix<double, 3, 3> R;
    rotation_from_quaternion(value_of(x[kQ0]), value_of(x[kQ1]), value_of(x[kQ2]), value_of(x[kQ3]), R);
    return std::atan2(R(1, 0), R(0, 0));
  }
  double zz_angle_of(const State<T>& x) const {
    return m_.zigzag && m_.zigzag->vertical() ? value_of(pitch_t(x)) : heading_of(x);
  }
  // Pitch as a scalar of any type: θ = atan2(−R₃₁, √(R₁₁² + R₂₁²)).
  template <typename S>
  static S pitch_t(const std::array<S, kStateSize>& x) {
    Eigen::Matrix<S, 3, 3> R;
    rotation_from_quaternion(x[kQ0], x[kQ1], x[kQ2], x[kQ3], R);
    using std::atan2;
    using std::sqrt;
    return atan2(-R(2, 0), sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0)));
  }
  // θ̇ = q cos φ − r sin φ.
  static double pitch_rate(const State<T>& x) {
    Eigen::Matrix<double, 3, 3> R;
    rotation_from_quaternion(value_of(x[kQ0]), value_of(x[kQ1]), value_of(x[kQ2]), value_of(x[kQ3]), R);
    const auto e = euler_from_rotation(R);
    return value_of(x[kQ]) * std::cos(e[0]) - value_of(x[kR]) * std::sin(e[0]);
  }
  // The channels a zig-zag drives: the rudder, or both stern planes.
  bool zz_drives(size_t k) const {
    if (!m_.zigzag) return false;
    return m_.zigzag->vertical() ? (k == 1 || k == 2) : k == 0;
  }
  bool zz_actuated() const { return m_.zigzag && (m_.zigzag->vertical() ? ch_[1].on : ch_[0].on); }
  void zz_replan(const T& t) {
    for (size_t k = 0; k < 3; ++k)
      if (zz_drives(k) && ch_[k].on) replan(k, t, T(zz_angle_), 0.0);
  }
  // Heading as a scalar of any type (for the event-time derivative).
  template <typename S>
  static S heading_t(const std::array<S, kStateSize>& x) {
    Eigen::Matrix<S, 3, 3> R;
    rotation_from_quaternion(x[kQ0], x[kQ1], x[kQ2], x[kQ3], R);
    using std::atan2;
    return atan2(R(1, 0), R(0, 0));
  }
  // ψ̇ from the body rates and the attitude (for ġ at an event).
  static double heading_rate(const State<T>& x) {
    Eigen::Matrix<double, 3, 3> R;
    rotation_from_quaternion(value_of(x[kQ0]), value_of(x[kQ1]), value_of(x[kQ2]), value_of(x[kQ3]), R);
    const auto e = euler_from_rotation(R);
    return (value_of(x[kQ]) * std::sin(e[0]) + value_of(x[kR]) * std::cos(e[0])) / std::cos(e[1]);
  }

  // At a located zig-zag flip, Jets carry the event time's dependence on the coefficients: the
  // flip time τ(p) (flip_time) solves g(x(τ), p) = 0, and the state after the flip jumps by
  // (f⁻ − f⁺)·dτ/dp (the classical event sensitivity). f⁻, f⁺: before and after the rudder flip.
  // No effect with double.
  void event_sensitivity_jump(double t, const T& tau, State<T>& y, const StepInputs& in, const State<T>& f_minus) {
    if constexpr (std::is_same_v<T, double>) {
      (void)t, (void)tau, (void)y, (void)in, (void)f_minus;
    } else {
      const T dtau = tau - T(t);  // dτ/dp in the dual part
      State<T> f_plus;
      f(t, y, in, f_plus);  // after the flip (the caller has flipped the rudder)
      for (int i = 0; i < kStateSize; ++i) y[i] = y[i] + (f_minus[i] - f_plus[i]) * dtau;
    }
  }

  // The hull's power P (Dynamics::limit_power) at a state.
  double hull_power_at(double t, const State<T>& x, const StepInputs& in) const {
    State<T> dx;
    f(t, x, in, dx);
    return hull_power_;
  }
  // Whether P has left the side of 0 that the step's branch assumed: by the step's end y
  // (Once), or only in between (Unresolved: a stage on the wrong side, y back on the right one).
  // The stages' P (free with the step) rule most steps out; P(y) itself is evaluated only when a
  // stage is on the wrong side or P ends within one step's change of 0.
  enum class PowerCrossing { None, Once, Unresolved };
  PowerCrossing power_crossing(double t, double h, const State<T>& y, const StepInputs& in) const {
    const double s = power_on_ ? 1.0 : -1.0;
    const auto& p = stage_power_;
    bool wrong = false;
    for (double v : p) wrong |= s * v < 0.0;
    if (!wrong && !(s * p[3] < std::abs(p[3] - p[0]))) return PowerCrossing::None;
    if (s * hull_power_at(t + h, y, in) < 0.0) return PowerCrossing::Once;
    return wrong ? PowerCrossing::Unresolved : PowerCrossing::None;
  }
  // Where in (0, h] P crosses 0 against the branch: Illinois regula falsi on the step length
  // (as for the zig-zag), to a bracket of 1e-12 s; the right end, where the new branch holds.
  double locate_power_switch(const State<T>& x, double t, double h, const StepInputs& in) const {
    const double s = power_on_ ? -1.0 : 1.0;  // g = s·P rises through 0
    const double fa = s * hull_power_at(t, x, in), fb = s * hull_power_at(t + h, rk4(x, t, h, in), in);
    if (!(fa < 0.0)) return std::min(h, 1e-12 * std::max(1.0, t));  // already across at the start
    return illinois_root([&](double c) { return s * hull_power_at(t + c, rk4(x, t, c, in), in); }, fa, h, fb, t, 80,
                         0.0);
  }

  // Zig-zag event function: d·(ψ − ψ0) − check, ψ − ψ0 wrapped to (−π, π] (θ − θ0 in the
  // vertical plane).
  double zz_g(double angle) const {
    double d = angle - (m_.zigzag->vertical() ? m_.initial.theta : m_.initial.psi);
    d = std::remainder(d, 2.0 * kPi);
    return zz_dir_ * d - m_.zigzag->check;
  }

  void check(double t, const std::array<double, 12>& s) const {
    if (interrupted_ && (++polls_ & 255u) == 0 && interrupted_()) throw Interrupted();
    bool bad = false;
    for (double x : s) bad |= !std::isfinite(x);
    const double speed = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    const double rate = std::max({std::abs(s[3]), std::abs(s[4]), std::abs(s[5])});
    std::string why;
    if (bad)
      why = "a state became non-finite";
    else if (speed > speed_limit_)
      why = "speed exceeds 100 vehicle lengths per second";
    else if (rate > 100.0)
      why = "an angular rate exceeds 100 rad/s";
    if (why.empty()) return;
    throw DivergenceError(t, "the run diverged at t = " + std::to_string(t) + " s: " + why + " (" +
                                 format_state({{"u", s[0]},
                                               {"v", s[1]},
                                               {"w", s[2]},
                                               {"p", s[3]},
                                               {"q", s[4]},
                                               {"r", s[5]},
                                               {"x", s[6]},
                                               {"y", s[7]},
                                               {"z", s[8]},
                                               {"phi_deg", s[9] * kRadToDeg},
                                               {"theta_deg", s[10] * kRadToDeg},
                                               {"psi_deg", s[11] * kRadToDeg}}) +
                                 ")");
  }

  void record_consistent(double t, const State<T>& x, const StepInputs& in, Trajectory<T>& tr) {
    State<T> dx;
    Diagnostics<T> d;
    const ControlInputs<T> c = controls(in, T(t));
    if (diagnostics_) {
      dyn_.derivative(T(t), x, c, in.buoyancy, dx, &d, dyn_.vortex_on() ? &vortex_ : nullptr);
    } else {  // states and controls only (fits): no right-hand side per output row
      const bool set_rpm = m_.motor == MotorCommand::Rpm || v_.propulsion.kind != PropulsionKind::Rihsim;
      d.rpm = set_rpm ? T(c.command) : T(60.0 * x[kRps]);
      d.w_minus_b = v_.weight - in.buoyancy.b;
    }
    Eigen::Matrix<T, 3, 3> R;
    rotation_from_quaternion(x[kQ0], x[kQ1], x[kQ2], x[kQ3], R);
    std::array<T, 3> e = euler_from_rotation(R);
    // Unwrap the heading so that turns give a continuous ψ.
    if (have_psi_) {
      const double jump = value_of(e[2]) + psi_offset_ - last_psi_;
      psi_offset_ -= 2.0 * kPi * std::round(jump / (2.0 * kPi));
    }
    e[2] = e[2] + psi_offset_;
    last_psi_ = value_of(e[2]);
    have_psi_ = true;
    using std::sqrt;
    const T qn = sqrt(x[kQ0] * x[kQ0] + x[kQ1] * x[kQ1] + x[kQ2] * x[kQ2] + x[kQ3] * x[kQ3]);
    push_row(t, {x[kXe], x[kYe], x[kZe]}, e, x, c, d, qn, tr);
    if (diagnostics_) push_rates(x, dx, e, tr);
  }

  // The rows' time derivatives (Trajectory::rates): earth velocity, Euler rates, accelerations.
  void push_rates(const State<T>& x, const State<T>& dx, const std::array<T, 3>& e, Trajectory<T>& tr) const {
    using std::cos;
    using std::sin;
    using std::sqrt;
    std::array<T, kRateCount> r;
    for (int i = 0; i < 3; ++i) r[cX - cX + i] = dx[kXe + i] + m_.current[i];
    const T sp = sin(e[0]), cp = cos(e[0]), ct = cos(e[1]);
    const T qs = x[kQ] * sp + x[kR] * cp;
    r[cPhi - cX] = (x[kP] + qs * sin(e[1]) / ct) * kRadToDeg;
    r[cTheta - cX] = (x[kQ] * cp - x[kR] * sp) * kRadToDeg;
    r[cPsi - cX] = qs / ct * kRadToDeg;
    for (int i = 0; i < 3; ++i) r[cU - cX + i] = dx[kU + i];
    for (int i = 0; i < 3; ++i) r[cP - cX + i] = dx[kP + i] * kRadToDeg;
    const T U = sqrt(x[kU] * x[kU] + x[kV] * x[kV] + x[kW] * x[kW]);
    r[kRateSpeed] = value_of(U) > 0 ? T((x[kU] * dx[kU] + x[kV] * dx[kV] + x[kW] * dx[kW]) / U) : T(0.0);
    tr.rates.push_back(r);
  }

  void push_row(double t, const std::array<T, 3>& pos, const std::array<T, 3>& e, const State<T>& x,
                const ControlInputs<T>& c, const Diagnostics<T>& d, const T& qn, Trajectory<T>& tr) const {
    std::array<T, kColumnCount> row;
    row[cT] = T(t);
    row[cX] = pos[0];
    row[cY] = pos[1];
    row[cZ] = pos[2];
    row[cPhi] = e[0] * kRadToDeg;
    row[cTheta] = e[1] * kRadToDeg;
    row[cPsi] = e[2] * kRadToDeg;
    row[cU] = x[kU];
    row[cV] = x[kV];
    row[cW] = x[kW];
    row[cP] = x[kP] * kRadToDeg;
    row[cQ] = x[kQ] * kRadToDeg;
    row[cR] = x[kR] * kRadToDeg;
    row[cRpm] = d.rpm;
    row[cDr] = c.dr * kRadToDeg;
    row[cDss] = c.dss * kRadToDeg;
    row[cDsp] = c.dsp * kRadToDeg;
    row[cDb] = c.db * kRadToDeg;
    row[cAlpha] = d.alpha * kRadToDeg;
    row[cBeta] = d.beta * kRadToDeg;
    row[cSpeed] = d.speed;
    row[cThrust] = d.thrust;
    row[cDrag] = d.drag;
    row[cFxp] = d.fxp;
    row[cQprop] = d.qprop;
    row[cEta] = d.eta;
    row[cEtaFactor] = d.eta_factor;
    row[cLofrac] = d.lofrac;
    row[cUpfrac] = d.upfrac;
    row[cWminusB] = T(d.w_minus_b);
    row[cCrossY] = d.cross[1];
    row[cCrossZ] = d.cross[2];
    row[cCrossM] = d.cross[4];
    row[cCrossN] = d.cross[5];
    row[cRhsZ] = d.rhs[2];
    row[cRhsM] = d.rhs[4];
    row[cCr] = d.race.cr;
    row[cCs] = d.race.cs;
    row[cCr0] = d.race.cr0;
    row[cCs0] = d.race.cs0;
    row[cUainf] = d.race.uainf;
    row[cDre] = d.eff.dre * kRadToDeg;
    row[cDsse] = d.eff.dsse * kRadToDeg;
    row[cDspe] = d.eff.dspe * kRadToDeg;
    row[cGv] = d.gv;
    row[cGh] = d.gh;
    row[cQuatNorm] = qn;
    tr.rows.push_back(row);
  }

  void run_consistent(Trajectory<T>& tr) {
    tr.mode = Mode::Consistent;
    State<T> x = initial_state();
    double t = 0.0;
    zz_active_ = m_.zigzag && m_.zigzag->start <= 0.0;
    vortex_.reset();
    push_vortex(x);
    begin(x);
    record_consistent(t, x, inputs_at(t), tr);
    power_events_ = opt_.passive && opt_.power_limit;
    if (power_events_) power_on_ = hull_power_at(t, x, inputs_at(t)) > 0.0;
    while (t < duration_ - 1e-9 * dt_) {
      const double t1 = next_stop(t);
      double h = t1 - t;
      StepInputs in = inputs_at(t);
      if (power_events_) in.power_branch = power_on_ ? 1 : 0;
      State<T> y = rk4(x, t, h, in);
      bool flip = false;
      if (m_.zigzag && zz_active_) {
        const double g0 = zz_g(zz_angle_of(x)), g1 = zz_g(zz_angle_of(y));
        if (g0 < 0.0 && g1 >= 0.0) {
          // Locate the flip in time, re-integrating from the step start each time: to
          // |g| < 1e-12 rad (the flip is taken there) or a bracket narrower than 1e-12 s.
          h = illinois_root([&](double c) { return zz_g(zz_angle_of(rk4(x, t, c, in))); }, g0, h, g1, t, 60, 1e-12);
          y = rk4(x, t, h, in);
          flip = true;
        }
      }
      bool power_switch = false;
      if (power_events_) {
        const PowerCrossing pc = power_crossing(t, h, y, in);
        if (pc == PowerCrossing::Once) {
          // The power limit switches inside the step: stop where P = 0 (the limited force has a
          // kink there, and RK4 keeps its order only on a smooth right-hand side). Before any
          // zig-zag flip later in the step, which the next step then finds again.
          const double root = locate_power_switch(x, t, h, in);
          if (root < h) flip = false;
          h = root;
          y = rk4(x, t, h, in);
          power_switch = true;
        } else if (pc == PowerCrossing::Unresolved) {
          // P left its side and came back within the step (a fast oscillation, such as a fast
          // roll): the step again with the limit decided at every evaluation, which keeps the
          // hull from delivering power at the cost of the order over this step.
          StepInputs any = in;
          any.power_branch = -1;
          y = rk4(x, t, h, any);
          power_on_ = hull_power_at(t + h, y, any) > 0.0;
        }
      }
      t = t + h;
      if (std::abs(t - t1) < 1e-12 * std::max(1.0, t1)) t = t1;
      x = y;
      push_vortex(x);
      check_state(t, x);
      if (power_switch) power_on_ = !power_on_;
      if (flip) {
        State<T> f_minus;  // the left limit: the step's own pieces and phases
        if constexpr (!std::is_same_v<T, double>) f(t, x, in, f_minus);
        const T tau = flip_time(t, x);  // of g before the flip: the function that vanished
        zz_angle_ = -zz_angle_;
        zz_dir_ = -zz_dir_;
        // With an actuator the surface turns from where it is, from the flip time on (its
        // dependence on the coefficients included): f⁺ = f⁻ there, and the jump below vanishes.
        if (zz_actuated()) zz_replan(tau);
        event_sensitivity_jump(t, tau, x, inputs_at(t), f_minus);
        tr.event_times.push_back(t);
      }
      if (m_.zigzag && !zz_active_ && t >= m_.zigzag->start - 1e-12) zz_active_ = true;
      boundary(t, x);
      if (is_output_time(t)) record_consistent(t, x, inputs_at(t), tr);
    }
  }

  // ---------------- listing mode: the program as printed (§9.1, §9.2) ----------------
  void run_listing(Trajectory<T>& tr) {
    tr.mode = Mode::Listing;
    const auto& s0 = m_.initial;
    // E = (u, v, w, p, q, r), P = (x, y, z, φ, θ, ψ).
    std::array<T, 12> s;
    const double init[12] = {s0.u, s0.v, s0.w, s0.p, s0.q, s0.r, s0.x, s0.y, s0.z, s0.phi, s0.theta, s0.psi};
    for (int i = 0; i < 12; ++i) s[i] = T(init[i]);
    T rps = T(rpm0_ / 60.0), rpsdot_old(0.0), qprop_old(0.0);
    const bool shaft = v_.propulsion.kind == PropulsionKind::Rihsim &&
                       (m_.motor == MotorCommand::Torque || m_.motor == MotorCommand::Power);
    double t = 0.0;
    zz_active_ = m_.zigzag && m_.zigzag->start <= 0.0;
    // PROP initialisation before the first RHS (AMBIG-25): the held values at t = 0.
    auto nu_of = [](const std::array<T, 12>& st) { return std::array<T, 6>{st[0], st[1], st[2], st[3], st[4], st[5]}; };
    {
      const StepInputs in = step_inputs(v_, m_, t);
      const ControlInputs<T> c = controls(in, T(t));
      qprop_old = dyn_.propulsion(nu_of(s), rps, c.command).qprop;
    }
    PropulsionOut<T> held_prop;
    Aero<T> held_aero, prev_aero;
    VortexOut<T> held_vort;
    const bool vortex = dyn_.vortex_on();
    if (vortex) line_.init(v_.sail, s0.u, dt_);
    auto stage = [&](const std::array<T, 12>& st, const ControlInputs<T>& c, const BuoyancyState& b,
                     std::array<T, 12>& ds, std::array<T, 6>* rhs_out, const Aero<T>& ae,
                     EffectiveAngles<T>* eff = nullptr) {
      using std::cos;
      using std::sin;
      using std::tan;
      const auto nu = nu_of(st);
      const T &phi = st[9], &th = st[10];
      if (std::abs(std::cos(value_of(th))) < 1e-6)
        throw DivergenceError(t, "listing mode: pitch reached ±90° at t = " + std::to_string(t) +
                                     " s, where the Euler-angle kinematics are singular; use "
                                     "--mode consistent (quaternions)");
      const std::array<T, 3> gb = {-sin(th), cos(th) * sin(phi), cos(th) * cos(phi)};
      std::array<T, 6> rhs, acc;
      dyn_.body_rhs(nu, gb, c, b, held_prop, ae, rhs, vortex ? &held_vort : nullptr, eff);
      dyn_.accelerations(rhs, acc);
      Eigen::Matrix<T, 3, 3> R;
      rotation_from_euler(st[9], st[10], st[11], R);
      for (int i = 0; i < 6; ++i) ds[i] = acc[i];
      for (int i = 0; i < 3; ++i) ds[6 + i] = R(i, 0) * nu[0] + R(i, 1) * nu[1] + R(i, 2) * nu[2] + m_.current[i];
      const T &p = nu[3], &q = nu[4], &r = nu[5];
      const T tt = tan(th), ct = cos(th), sp = sin(phi), cp = cos(phi);
      ds[9] = p + sp * tt * q + cp * tt * r;
      ds[10] = cp * q - sp * r;
      ds[11] = sp / ct * q + cp / ct * r;
      if (rhs_out) *rhs_out = rhs;
    };
    auto record = [&](double tr_t, const std::array<T, 12>& st, const StepInputs& in) {
      const ControlInputs<T> c = controls(in, T(tr_t));
      Diagnostics<T> d;
      dyn_.diagnostics_common(nu_of(st), d);
      const PropulsionOut<T> pr = dyn_.propulsion(nu_of(st), rps, c.command);
      d.thrust = pr.thrust, d.drag = pr.drag, d.fxp = pr.fxp, d.qprop = pr.qprop;
      d.eta = pr.eta, d.eta_factor = pr.eta_factor, d.rpm = 60.0 * pr.rps;
      const Aero<T> ae = dyn_.aero(nu_of(st), pr, true);
      d.cross = ae.cross, d.lofrac = ae.lofrac, d.upfrac = ae.upfrac, d.race = ae.race;
      std::tie(d.gv, d.gh) = dyn_.race_indices(nu_of(st), ae.race);
      const PropulsionOut<T> keep = held_prop;
      held_prop = pr;
      std::array<T, 12> ds;
      stage(st, c, in.buoyancy, ds, &d.rhs, ae, &d.eff);
      held_prop = keep;
      d.w_minus_b = v_.weight - in.buoyancy.b;
      State<T> x{};
      for (int i = 0; i < 6; ++i) x[i] = st[i];
      push_row(tr_t, {st[6], st[7], st[8]}, {st[9], st[10], st[11]}, x, c, d, T(1.0), tr);
    };
    // PROP and CROSFLOW before the first RHS (AMBIG-25): the race of t = 0 is steady.
    {
      const StepInputs in = step_inputs(v_, m_, t);
      held_prop = dyn_.propulsion(nu_of(s), rps, controls(in, T(t)).command);
      held_aero = dyn_.aero(nu_of(s), held_prop);
    }
    record(t, s, step_inputs(v_, m_, t));
    while (t < duration_ - 1e-9 * dt_) {
      const double t1 = next_stop(t);
      const double h = t1 - t;
      const StepInputs in = step_inputs(v_, m_, t);
      const ControlInputs<T> c = controls(in, T(t));  // held over the step (AMBIG-42)
      // Once per step, with the start-of-step state (§9.2): PROP (shaft by the two-point rule
      // with the previous step's torque), CROSFLOW.
      if (shaft) {
        const auto& pr = v_.propulsion.rihsim;
        const T rpsdot =
            (pr.shaft_efficiency * dyn_.motor_torque(c.command, rps) - qprop_old) / (2.0 * kPi * pr.shaft_inertia);
        rps = rps + (rpsdot + rpsdot_old) * (0.5 * h);
        rpsdot_old = rpsdot;
      }
      held_prop = dyn_.propulsion(nu_of(s), rps, c.command);
      if (!shaft) rps = held_prop.rps;
      qprop_old = held_prop.qprop;
      prev_aero = held_aero;
      held_aero = dyn_.aero(nu_of(s), held_prop);
      // Stage 1 sees the previous step's race (the listing's ordering, AMBIG-53).
      Aero<T> stage1 = held_aero;
      if (opt_.listing_stage1_lag) stage1.race = prev_aero.race;
      if (vortex)
        held_vort = line_.step(nu_of(s), opt_.vortex_mode, dyn_.beta_abs(nu_of(s)), opt_.vortex_listing_quirks);
      // RK4 as in MOTION.
      std::array<T, 12> k1, k2, k3, k4, y;
      stage(s, c, in.buoyancy, k1, nullptr, stage1);
      for (int i = 0; i < 12; ++i) y[i] = s[i] + (0.5 * h) * k1[i];
      stage(y, c, in.buoyancy, k2, nullptr, held_aero);
      for (int i = 0; i < 12; ++i) y[i] = s[i] + (0.5 * h) * k2[i];
      stage(y, c, in.buoyancy, k3, nullptr, held_aero);
      for (int i = 0; i < 12; ++i) y[i] = s[i] + h * k3[i];
      stage(y, c, in.buoyancy, k4, nullptr, held_aero);
      for (int i = 0; i < 12; ++i) s[i] = s[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      t = t1;
      std::array<double, 12> sv;
      for (int i = 0; i < 12; ++i) sv[i] = value_of(s[i]);
      check(t, sv);
      // Zig-zag logic after the step (§9.4), unlocated as in the listing.
      if (m_.zigzag && zz_active_ && zz_g(sv[m_.zigzag->vertical() ? 10 : 11]) >= 0.0) {
        zz_angle_ = -zz_angle_;
        zz_dir_ = -zz_dir_;
        tr.event_times.push_back(t);
      }
      if (m_.zigzag && !zz_active_ && t >= m_.zigzag->start - 1e-12) zz_active_ = true;
      if (is_output_time(t)) record(t, s, step_inputs(v_, m_, t));
    }
  }

  const Vehicle& v_;
  const Maneuver& m_;
  ModelOptions opt_;
  Dynamics<T> dyn_;
  Mode mode_;
  double dt_, out_dt_, duration_;
  std::vector<double> out_times_;
  bool diagnostics_ = true;
  std::function<bool()> interrupted_;
  mutable unsigned polls_ = 0;
  std::vector<double> breaks_;
  double rpm0_ = 0;
  double zz_angle_ = 0, zz_dir_ = 1;
  bool zz_active_ = false;
  double speed_limit_ = 0;
  bool have_psi_ = false;
  double last_psi_ = 0, psi_offset_ = 0;
  VortexHistory<T> vortex_;
  VortexDelayLine<T> line_;
  struct Channel {
    bool on = false, from_table = false;
    ActuatorLimits lim;
    Schedule table;  // the command, clamped at the maximum, when a table drives the channel
    int piece = -2;
    ActuatorSegment<T> seg;
    std::vector<double> switches;
  };
  std::array<Channel, 5> ch_;
  std::optional<AutopilotController<T>> ap_;
  long next_sample_ = 0;
  bool zz_planned_ = false;
  // The power limit's branch over the next step, and the hull's power P written by each RHS
  // evaluation (value part; stage_power_: the four stages of the last RK4 step).
  bool power_events_ = false, power_on_ = false;
  mutable double hull_power_ = 0;
  mutable std::array<double, 4> stage_power_{};
};

}  // namespace detail

template <typename T>
void simulate_into(Trajectory<T>& tr, const Vehicle& v, const Maneuver& m, const SimSettings& s,
                   const std::vector<T>& coefficients) {
  detail::Runner<T> r(v, m, s, coefficients);
  r.run(tr);
  tr.model = s.model;
}

template <typename T>
Trajectory<T> simulate(const Vehicle& v, const Maneuver& m, const SimSettings& s, const std::vector<T>& coefficients) {
  Trajectory<T> tr;
  simulate_into(tr, v, m, s, coefficients);
  return tr;
}

}  // namespace subsim
