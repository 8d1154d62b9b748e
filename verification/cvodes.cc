// SPDX-License-Identifier: BSD-3-Clause
#include "verification/cvodes.h"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "model/jets.h"

namespace subsim {
namespace {

using J1 = ceres::Jet<double, 1>;

struct Context {
  detail::Runner<double>* run = nullptr;
  detail::StepInputs in;
  std::vector<std::unique_ptr<Dynamics<J1>>> sens;  // one per sensitivity parameter
};

State<double> to_state(N_Vector y) {
  State<double> x;
  const sunrealtype* d = N_VGetArrayPointer(y);
  for (int i = 0; i < kStateSize; ++i) x[i] = d[i];
  return x;
}

void from_state(const State<double>& x, N_Vector y) {
  sunrealtype* d = N_VGetArrayPointer(y);
  for (int i = 0; i < kStateSize; ++i) d[i] = x[i];
}

int rhs_cb(sunrealtype t, N_Vector y, N_Vector ydot, void* ud) {
  auto& c = *static_cast<Context*>(ud);
  State<double> dx;
  c.run->rhs(t, to_state(y), c.in, dx);
  for (double v : dx)
    if (!std::isfinite(v)) return 1;  // recoverable: CVODES retries with a smaller step
  from_state(dx, ydot);
  return 0;
}

int root_cb(sunrealtype, N_Vector y, sunrealtype* g, void* ud) {
  auto& c = *static_cast<Context*>(ud);
  g[0] = c.run->zigzag_active() ? c.run->zigzag_g(to_state(y)) : -1.0;
  return 0;
}

ControlInputs<J1> lift(const ControlInputs<double>& c) {
  ControlInputs<J1> o;
  o.dr = J1(c.dr), o.dss = J1(c.dss), o.dsp = J1(c.dsp), o.db = J1(c.db), o.command = J1(c.command);
  return o;
}

// ṡ_i = (∂f/∂x)·s_i + ∂f/∂p_i, exactly, as the dual part of f evaluated on x + ε s_i with the
// coefficient p_i seeded.
int sens_cb(int ns, sunrealtype t, N_Vector y, N_Vector, N_Vector* ys, N_Vector* ysdot, void* ud, N_Vector, N_Vector) {
  auto& c = *static_cast<Context*>(ud);
  const State<double> x = to_state(y);
  const ControlInputs<J1> cj = lift(c.run->controls_at(c.in, t));
  for (int i = 0; i < ns; ++i) {
    const sunrealtype* s = N_VGetArrayPointer(ys[i]);
    State<J1> xj, dxj;
    for (int k = 0; k < kStateSize; ++k) xj[k] = J1(x[k]), xj[k].v[0] = s[k];
    c.sens[i]->derivative(J1(t), xj, cj, c.in.buoyancy, dxj, nullptr);
    sunrealtype* o = N_VGetArrayPointer(ysdot[i]);
    for (int k = 0; k < kStateSize; ++k) {
      o[k] = dxj[k].v[0];
      if (!std::isfinite(o[k])) return 1;
    }
  }
  return 0;
}

struct Handles {  // owns every SUNDIALS object of one solve
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector* ys = nullptr;
  int ns = 0;
  void* mem = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  ~Handles() {
    if (mem) CVodeFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (ys) N_VDestroyVectorArray(ys, ns);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// CVODES's own messages go here instead of its default "[CVODE ERROR]" lines on stderr; the
// last one is part of the error a failed call throws.
thread_local std::string g_cvodes_message;
void on_cvodes_error(int, const char* module, const char* function, char* msg, void*) {
  g_cvodes_message =
      std::string(module ? module : "CVODES") + " " + (function ? function : "") + ": " + (msg ? msg : "");
}

void ok(int flag, const char* what) {
  if (flag < 0) {
    std::string m = std::string("CVODES: ") + what + " failed: " + CVodeGetReturnFlagName(flag);
    if (!g_cvodes_message.empty()) m += " (" + g_cvodes_message + ")";
    g_cvodes_message.clear();
    throw std::runtime_error(m);
  }
}

// One CVODES solve of a run: the solver set up on the runner's ODE (with the zig-zag's root
// and the forward sensitivities when asked), then integrated from stop to stop, restarted at
// every known discontinuity and at every flip.
class CvodesSolve {
 public:
  CvodesSolve(detail::Runner<double>& run, Context& c, const SimSettings& s, CvodesStats* stats,
              StateSensitivities* sens, int ns)
      : run_(run), c_(c), s_(s), stats_(stats), sens_(sens), ns_(ns) {}

  void setup(const CvodesSettings& cs, const std::vector<int>* sens_params) {
    ok(SUNContext_Create(nullptr, &h_.ctx), "SUNContext_Create");
    h_.y = N_VNew_Serial(kStateSize, h_.ctx);
    x_ = run_.initial_state();
    from_state(x_, h_.y);
    run_.set_zigzag_active(t_);
    run_.begin(x_);
    c_.in = run_.inputs_at(t_);
    if (ns_ > 0 && run_.state_dependent_controls())
      throw std::invalid_argument(
          "--integrator cvodes: the forward sensitivities do not yet run through an autopilot "
          "or a rate-limited zig-zag surface (the controls depend on the state); the RK4 Jets do");
    h_.mem = CVodeCreate(cs.bdf ? CV_BDF : CV_ADAMS, h_.ctx);
    ok(CVodeSetErrHandlerFn(h_.mem, on_cvodes_error, nullptr), "CVodeSetErrHandlerFn");
    ok(CVodeInit(h_.mem, rhs_cb, t_, h_.y), "CVodeInit");
    ok(CVodeSStolerances(h_.mem, cs.rtol, cs.atol), "CVodeSStolerances");
    ok(CVodeSetUserData(h_.mem, &c_), "CVodeSetUserData");
    ok(CVodeSetMaxNumSteps(h_.mem, cs.max_steps), "CVodeSetMaxNumSteps");
    h_.A = SUNDenseMatrix(kStateSize, kStateSize, h_.ctx);
    h_.LS = SUNLinSol_Dense(h_.y, h_.A, h_.ctx);
    ok(CVodeSetLinearSolver(h_.mem, h_.LS, h_.A), "CVodeSetLinearSolver");
    if (run_.zigzag()) {
      ok(CVodeRootInit(h_.mem, 1, root_cb), "CVodeRootInit");
      int dir = 1;  // g rises through 0 at a flip
      ok(CVodeSetRootDirection(h_.mem, &dir), "CVodeSetRootDirection");
      CVodeSetNoInactiveRootWarn(h_.mem);
    }
    if (ns_ > 0) {
      h_.ns = ns_;
      h_.ys = N_VCloneVectorArray(ns_, h_.y);
      for (int i = 0; i < ns_; ++i) N_VConst(0.0, h_.ys[i]);
      ok(CVodeSensInit(h_.mem, ns_, CV_STAGGERED, sens_cb, h_.ys), "CVodeSensInit");
      ok(CVodeSensEEtolerances(h_.mem), "CVodeSensEEtolerances");
      ok(CVodeSetSensErrCon(h_.mem, SUNTRUE), "CVodeSetSensErrCon");
      sens_->params = *sens_params;
      sens_->ds.clear();
    }
  }

  Trajectory<double> run() {
    Trajectory<double> tr;
    tr.mode = Mode::Consistent;
    tr.model = s_.model;
    record(t_, tr);
    const double T = run_.duration();
    const auto& breaks = run_.breakpoints();
    size_t next_break = 0;
    while (t_ < T - 1e-9) {
      while (next_break < breaks.size() && breaks[next_break] <= t_ + 1e-12) ++next_break;
      // The segment may end early, at the kink of a rate-limited surface after a flip.
      const double seg_end = segment(
          std::min(next_break < breaks.size() ? std::min(breaks[next_break], T) : T, run_.next_dynamic_stop(t_)), tr);
      // A known discontinuity: new inputs from here, restart the solver.
      t_ = seg_end;
      if (t_ < T - 1e-9) {
        run_.set_zigzag_active(t_);
        run_.boundary(t_, x_);
        c_.in = run_.inputs_at(t_);
        restart();
      }
    }
    collect();
    return tr;
  }

 private:
  // From t_ to seg_end (or the kink of a rate-limited surface after a flip), rows at the output
  // times on the way; returns where the segment ended.
  double segment(double seg_end, Trajectory<double>& tr) {
    const double T = run_.duration(), dto = run_.output_dt();
    ok(CVodeSetStopTime(h_.mem, seg_end), "CVodeSetStopTime");
    while (t_ < seg_end - 1e-12) {
      const double tout = std::min(k_out_ * dto, seg_end);
      sunrealtype tret = t_;
      if (s_.interrupted && s_.interrupted()) throw Interrupted();
      const int flag = CVode(h_.mem, tout, h_.y, &tret, CV_NORMAL);
      if (flag < 0)
        throw DivergenceError(t_,
                              "CVODES failed at t = " + std::to_string(tret) + " s: " + CVodeGetReturnFlagName(flag));
      t_ = tret;
      x_ = to_state(h_.y);
      run_.check_state(t_, x_);
      if (ns_ > 0) ok(CVodeGetSens(h_.mem, &tret, h_.ys), "CVodeGetSens");
      if (flag == CV_ROOT_RETURN) {
        flip(tr);
        // A rate-limited rudder turns from here: stop where its motion has a kink.
        const double kink = run_.next_dynamic_stop(t_);
        if (kink < seg_end) {
          seg_end = kink;
          ok(CVodeSetStopTime(h_.mem, seg_end), "CVodeSetStopTime");
        }
      }
      if (std::abs(t_ - k_out_ * dto) <= 1e-9 * std::max(1.0, t_)) {
        record(k_out_ * dto, tr);
        ++k_out_;
      } else if (std::abs(t_ - T) < 1e-9 && std::abs(T - k_out_ * dto) > 1e-9) {
        record(T, tr);  // a last partial interval
      }
    }
    return seg_end;
  }

  // Zig-zag flip: the sensitivities jump by (f⁻ − f⁺)·dτ/dp, dτ/dp = −(∂g/∂x·s)/ġ.
  void flip(Trajectory<double>& tr) {
    State<double> fm, fp;
    run_.rhs(t_, x_, c_.in, fm);
    const double d = run_.zigzag_direction();
    const double gdot = d * run_.zigzag_rate(x_);
    run_.zigzag_flip(t_);
    c_.in = run_.inputs_at(t_);  // the rudder's new segment (with an actuator)
    run_.rhs(t_, x_, c_.in, fp);
    for (int i = 0; i < ns_ && std::abs(gdot) > 1e-12; ++i) {
      sunrealtype* si = N_VGetArrayPointer(h_.ys[i]);
      State<J1> xj;
      for (int k = 0; k < kStateSize; ++k) xj[k] = J1(x_[k]), xj[k].v[0] = si[k];
      const double dg = d * run_.zigzag_angle_t(xj).v[0];
      const double dtau = -dg / gdot;
      for (int k = 0; k < kStateSize; ++k) si[k] += (fm[k] - fp[k]) * dtau;
    }
    tr.event_times.push_back(t_);
    if (stats_) ++stats_->roots;
    restart();
  }

  // A row at time `at` of the current state, and the sensitivities there.
  void record(double at, Trajectory<double>& tr) {
    run_.record(at, x_, tr);
    if (ns_ == 0) return;
    std::vector<std::array<double, kStateSize>> row(ns_);
    for (int i = 0; i < ns_; ++i) {
      const sunrealtype* d = N_VGetArrayPointer(h_.ys[i]);
      for (int k = 0; k < kStateSize; ++k) row[i][k] = d[k];
    }
    sens_->ds.push_back(row);
  }

  void collect() {  // the counters restart with the solver: add them up first
    if (!stats_) return;
    long n = 0;
    CVodeGetNumSteps(h_.mem, &n);
    stats_->steps += n;
    CVodeGetNumRhsEvals(h_.mem, &n);
    stats_->rhs_evals += n;
    CVodeGetNumJacEvals(h_.mem, &n);
    stats_->jac_evals += n;
    CVodeGetNumErrTestFails(h_.mem, &n);
    stats_->error_test_fails += n;
  }

  void restart() {
    collect();
    ok(CVodeReInit(h_.mem, t_, h_.y), "CVodeReInit");
    if (ns_ > 0) ok(CVodeSensReInit(h_.mem, CV_STAGGERED, h_.ys), "CVodeSensReInit");
    if (stats_) ++stats_->restarts;
  }

  detail::Runner<double>& run_;
  Context& c_;
  const SimSettings& s_;
  CvodesStats* stats_;
  StateSensitivities* sens_;
  int ns_;
  Handles h_;
  double t_ = 0.0;
  State<double> x_{};
  long k_out_ = 1;
};

}  // namespace

Trajectory<double> simulate_cvodes(const Vehicle& v, const Maneuver& m, const SimSettings& s, const CvodesSettings& cs,
                                   CvodesStats* stats, const std::vector<int>* sens_params, StateSensitivities* sens) {
  if (s.mode != Mode::Consistent)
    throw std::invalid_argument(
        "--integrator cvodes integrates the consistent-mode ODE; the "
        "listing mode is a fixed-step program (use --integrator rk4)");
  detail::Runner<double> run(v, m, s, v.dimensional);
  if (run.dynamics().vortex_on())
    throw std::invalid_argument(
        "--integrator cvodes: the sail vortex's delay history is kept by "
        "the RK4 integrator only; use --integrator rk4");
  Context c;
  c.run = &run;
  const int ns = sens_params ? static_cast<int>(sens_params->size()) : 0;
  for (int i = 0; i < ns; ++i) {
    std::vector<J1> coef = coefficients_as<J1>(v);
    coef[(*sens_params)[i]].v[0] = 1.0;
    c.sens.push_back(std::make_unique<Dynamics<J1>>(v, run.options(), coef, m.motor));
  }
  CvodesSolve solve(run, c, s, stats, sens, ns);
  solve.setup(cs, sens_params);
  return solve.run();
}

}  // namespace subsim
