// SPDX-License-Identifier: BSD-3-Clause
// Template definitions of simulate<T>(); included by simulator.h. The consistent mode's runner:
// one ODE of 15 states (quaternion attitude), classical RK4 between stops, with the event parts
// (model/zigzag_event.h, power_event.h, control_channels.h: the zig-zag's flips, the power
// limit's switches, the actuators' phases and the autopilot's samples) located in time and the
// output rows (output_rows.h) written at the output times. The listing mode is its own runner
// (listing_runner.h). CVODES (verification/cvodes.cc) drives the same system: initial_state,
// inputs_at, rhs, begin and boundary.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "model/control_channels.h"
#include "model/listing_runner.h"
#include "model/output_rows.h"
#include "model/power_event.h"
#include "model/run_context.h"
#include "model/step_inputs.h"
#include "model/vortex.h"

namespace subsim {
namespace detail {

template <typename T>
class Runner {
 public:
  Runner(const Vehicle& v, const Maneuver& m, const SimSettings& s, const std::vector<T>& coef)
      : c_(v, m, s, coef), ch_(v, m, c_.rpm0, c_.clock.duration(), c_.zz), diagnostics_(s.diagnostics) {
    ch_.setup(c_.clock.breakpoints(), [this](double u) { return 60.0 * c_.dyn.steady_rps(u); });
  }
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  size_t expected_rows() const { return c_.clock.expected_rows(); }
  void run(Trajectory<T>& tr);

  // ---- the ODE, for other integrators (CVODES) ----
  State<T> initial_state() const {
    const auto& s0 = c_.m.initial;
    State<T> x;
    x[kU] = T(s0.u), x[kV] = T(s0.v), x[kW] = T(s0.w);
    x[kP] = T(s0.p), x[kQ] = T(s0.q), x[kR] = T(s0.r);
    x[kXe] = T(s0.x), x[kYe] = T(s0.y), x[kZe] = T(s0.z);
    const auto q = quaternion_from_euler(s0.phi, s0.theta, s0.psi);
    for (int i = 0; i < 4; ++i) x[kQ0 + i] = T(q[i]);
    x[kRps] = T(c_.rpm0 / 60.0);
    x[kDist] = T(0.0);
    return x;
  }
  // The pieces of the schedules and the phases of the actuators in force over a step from t.
  StepInputs inputs_at(double t) const {
    StepInputs s = step_inputs(c_.v, c_.m, t);
    ch_.phases_at(t, s);
    return s;
  }
  void rhs(double t, const State<T>& x, const StepInputs& in, State<T>& dx) const { f(t, x, in, dx); }
  ControlInputs<T> controls_at(const StepInputs& in, double t) const { return ch_.controls(in, T(t)); }
  void begin(const State<T>& x) { ch_.begin(x); }
  void boundary(double t, const State<T>& x) { ch_.boundary(t, x); }
  double next_dynamic_stop(double t) const { return ch_.next_stop(t); }
  // The controls depend on the state (an autopilot, or an actuator after a zig-zag flip): the
  // CVODES sensitivities do not carry that dependence.
  bool state_dependent_controls() const { return ch_.state_dependent(); }
  void record(double t, const State<T>& x, Trajectory<T>& tr) { record_row(t, x, inputs_at(t), tr); }
  const std::vector<double>& breakpoints() const { return c_.clock.breakpoints(); }
  double duration() const { return c_.clock.duration(); }
  double output_dt() const { return c_.clock.output_dt(); }
  const Dynamics<T>& dynamics() const { return c_.dyn; }
  const ModelOptions& options() const { return c_.opt; }
  // The zig-zag (ZigzagEvent): g rises through 0 at a flip.
  bool zigzag() const { return c_.zz.on(); }
  bool zigzag_active() const { return c_.zz.active(); }
  void set_zigzag_active(double t) { c_.zz.set_active(t); }
  double zigzag_g(const State<T>& x) const { return c_.zz.g_of(x); }
  double zigzag_direction() const { return c_.zz.direction(); }
  void zigzag_flip(double t) { flip(T(t)); }
  double zigzag_rate(const State<T>& x) const { return c_.zz.rate(x); }
  template <typename S>
  S zigzag_angle_t(const std::array<S, kStateSize>& x) const {
    return c_.zz.angle_t(x);
  }
  void check_state(double t, const State<T>& x) const { c_.guard.check_state(t, x); }

 private:
  // The right-hand side: the dynamics through the water, the current added over ground.
  void f(double t, const State<T>& x, const StepInputs& in, State<T>& dx, Diagnostics<T>* d = nullptr) const {
    ControlInputs<T> c = ch_.controls(in, T(t));
    c.power_branch = in.power_branch;
    c.hull_power = power_.sink();
    c_.dyn.derivative(T(t), x, c, in.buoyancy, dx, d, c_.dyn.vortex_on() ? &vortex_ : nullptr);
    for (int i = 0; i < 3; ++i) dx[kXe + i] += c_.m.current[i];  // over ground = through the water + current
  }

  // Classical RK4 (4 stages, weights 1/6 1/3 1/3 1/6) with the controls of the step's pieces
  // evaluated at each stage time.
  State<T> rk4(const State<T>& x, double t, double h, const StepInputs& in) const {
    State<T> k1, k2, k3, k4, y;
    f(t, x, in, k1);  // stage 1 at t
    power_.note_stage(0);
    for (int i = 0; i < kStateSize; ++i) y[i] = x[i] + (0.5 * h) * k1[i];
    f(t + 0.5 * h, y, in, k2);  // stage 2 at t + h/2
    power_.note_stage(1);
    for (int i = 0; i < kStateSize; ++i) y[i] = x[i] + (0.5 * h) * k2[i];
    f(t + 0.5 * h, y, in, k3);  // stage 3 at t + h/2
    power_.note_stage(2);
    for (int i = 0; i < kStateSize; ++i) y[i] = x[i] + h * k3[i];
    f(t + h, y, in, k4);  // stage 4 at t + h
    power_.note_stage(3);
    for (int i = 0; i < kStateSize; ++i) y[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    return y;
  }

  void push_vortex(const State<T>& x) {
    if (!c_.dyn.vortex_on()) return;
    const auto& sv = c_.v.sail;
    vortex_.push(value_of(x[kDist]), x[kV] + sv.x_fw * x[kR] - sv.z_fw * x[kP],
                 x[kV] + sv.x25 * x[kR] - sv.z_fw * x[kP]);
  }

  // The hull's power P (Dynamics::limit_power) at a state.
  double hull_power_at(double t, const State<T>& x, const StepInputs& in) const {
    State<T> dx;
    f(t, x, in, dx);
    return power_.last();
  }

  // A zig-zag flip at t: the command reverses; with an actuator the surface turns from where it
  // is, from `at` on.
  void flip(const T& at) {
    c_.zz.flip();
    if (ch_.zz_actuated()) ch_.zz_replan(at);
  }

  // At a located zig-zag flip, Jets carry the event time's dependence on the coefficients: the
  // flip time τ(p) (ZigzagEvent::flip_time) solves g(x(τ), p) = 0, and the state after the flip
  // jumps by (f⁻ − f⁺)·dτ/dp (the classical event sensitivity). f⁻, f⁺: before and after the
  // rudder flip. No effect with double.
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

  void record_row(double t, const State<T>& x, const StepInputs& in, Trajectory<T>& tr);
  void step(double& t, State<T>& x, Trajectory<T>& tr);

  RunContext<T> c_;
  ControlChannels<T> ch_;
  bool diagnostics_ = true;
  HeadingUnwrap heading_;
  VortexHistory<T> vortex_;
  // The power limit's branch over the next step, and the hull's power P written by each RHS.
  PowerLimitEvent power_;
};

template <typename T>
void Runner<T>::record_row(double t, const State<T>& x, const StepInputs& in, Trajectory<T>& tr) {
  State<T> dx;
  Diagnostics<T> d;
  const ControlInputs<T> c = ch_.controls(in, T(t));
  if (diagnostics_) {
    c_.dyn.derivative(T(t), x, c, in.buoyancy, dx, &d, c_.dyn.vortex_on() ? &vortex_ : nullptr);
  } else {  // states and controls only (fits): no right-hand side per output row
    const bool set_rpm = c_.m.motor == MotorCommand::Rpm || c_.v.propulsion.kind != PropulsionKind::Rihsim;
    d.rpm = set_rpm ? T(c.command) : T(60.0 * x[kRps]);
    d.w_minus_b = c_.v.weight - in.buoyancy.b;
  }
  Eigen::Matrix<T, 3, 3> R;
  rotation_from_quaternion(x[kQ0], x[kQ1], x[kQ2], x[kQ3], R);
  std::array<T, 3> e = euler_from_rotation(R);
  e[2] = e[2] + heading_.offset_for(value_of(e[2]));  // turns give a continuous ψ
  using std::sqrt;
  const T qn = sqrt(x[kQ0] * x[kQ0] + x[kQ1] * x[kQ1] + x[kQ2] * x[kQ2] + x[kQ3] * x[kQ3]);
  push_row(t, {x[kXe], x[kYe], x[kZe]}, e, x, c, d, qn, tr);
  if (diagnostics_) push_rates(x, dx, e, c_.m.current, tr);
}

// One step from t to the next stop, or to the first event inside it: a zig-zag flip (located to
// |g| < 1e-12 rad) or a switch of the power limit (located where P = 0).
template <typename T>
void Runner<T>::step(double& t, State<T>& x, Trajectory<T>& tr) {
  const double t1 = c_.clock.next_stop(t, ch_.next_stop(t));
  double h = t1 - t;
  StepInputs in = inputs_at(t);
  if (power_.on()) in.power_branch = power_.branch();
  State<T> y = rk4(x, t, h, in);
  bool flip_here = false;
  if (c_.zz.on() && c_.zz.active()) {
    const double g0 = c_.zz.g_of(x), g1 = c_.zz.g_of(y);
    if (g0 < 0.0 && g1 >= 0.0) {
      // Locate the flip in time, re-integrating from the step start each time: to
      // |g| < 1e-12 rad (the flip is taken there) or a bracket narrower than 1e-12 s.
      h = illinois_root([&](double c) { return c_.zz.g_of(rk4(x, t, c, in)); }, g0, h, g1, t, 60, 1e-12);
      y = rk4(x, t, h, in);
      flip_here = true;
    }
  }
  bool power_switch = false;
  if (power_.on()) {
    const auto pc = power_.crossing([&] { return hull_power_at(t + h, y, in); });
    if (pc == PowerLimitEvent::Crossing::Once) {
      // The power limit switches inside the step: stop where P = 0 (the limited force has a
      // kink there, and RK4 keeps its order only on a smooth right-hand side). Before any
      // zig-zag flip later in the step, which the next step then finds again.
      const double root = power_.locate(
          t, h, [&] { return hull_power_at(t, x, in); },
          [&](double c) { return hull_power_at(t + c, rk4(x, t, c, in), in); });
      if (root < h) flip_here = false;
      h = root;
      y = rk4(x, t, h, in);
      power_switch = true;
    } else if (pc == PowerLimitEvent::Crossing::Unresolved) {
      // P left its side and came back within the step (a fast oscillation, such as a fast
      // roll): the step again with the limit decided at every evaluation, which keeps the
      // hull from delivering power at the cost of the order over this step.
      StepInputs any = in;
      any.power_branch = -1;
      y = rk4(x, t, h, any);
      power_.set_branch(hull_power_at(t + h, y, any) > 0.0);
    }
  }
  t = t + h;
  if (std::abs(t - t1) < 1e-12 * std::max(1.0, t1)) t = t1;
  x = y;
  push_vortex(x);
  c_.guard.check_state(t, x);
  if (power_switch) power_.switch_branch();
  if (flip_here) {
    State<T> f_minus;  // the left limit: the step's own pieces and phases
    if constexpr (!std::is_same_v<T, double>) f(t, x, in, f_minus);
    const T tau = c_.zz.flip_time(t, x);  // of g before the flip: the function that vanished
    // With an actuator the surface turns from where it is, from the flip time on (its
    // dependence on the coefficients included): f⁺ = f⁻ there, and the jump below vanishes.
    flip(tau);
    event_sensitivity_jump(t, tau, x, inputs_at(t), f_minus);
    tr.event_times.push_back(t);
  }
  c_.zz.activate_after(t);
  ch_.boundary(t, x);
  if (c_.clock.is_output_time(t)) record_row(t, x, inputs_at(t), tr);
}

template <typename T>
void Runner<T>::run(Trajectory<T>& tr) {
  tr.mode = Mode::Consistent;
  State<T> x = initial_state();
  double t = 0.0;
  c_.zz.start_run();
  vortex_.reset();
  push_vortex(x);
  ch_.begin(x);
  record_row(t, x, inputs_at(t), tr);
  power_.start(c_.opt.passive && c_.opt.power_limit, [&] { return hull_power_at(t, x, inputs_at(t)); });
  while (c_.clock.before_end(t)) step(t, x, tr);
}

// A run into tr, whose rows' storage is kept (simulate_into); rows are reserved for the run (a
// row of Jets is ~5 kB: no regrowth of large buffers).
template <typename R, typename T>
void run_into(R&& r, Trajectory<T>& tr) {
  tr.rows.clear();
  tr.rates.clear();
  tr.event_times.clear();
  tr.rows.reserve(r.expected_rows());
  r.run(tr);
}

}  // namespace detail

template <typename T>
void simulate_into(Trajectory<T>& tr, const Vehicle& v, const Maneuver& m, const SimSettings& s,
                   const std::vector<T>& coefficients) {
  if (s.mode == Mode::Consistent)
    detail::run_into(detail::Runner<T>(v, m, s, coefficients), tr);
  else
    detail::run_into(detail::ListingRunner<T>(v, m, s, coefficients), tr);
  tr.model = s.model;
}

template <typename T>
Trajectory<T> simulate(const Vehicle& v, const Maneuver& m, const SimSettings& s, const std::vector<T>& coefficients) {
  Trajectory<T> tr;
  simulate_into(tr, v, m, s, coefficients);
  return tr;
}

}  // namespace subsim
