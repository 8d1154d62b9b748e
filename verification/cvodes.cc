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

  Handles h;
  ok(SUNContext_Create(nullptr, &h.ctx), "SUNContext_Create");
  h.y = N_VNew_Serial(kStateSize, h.ctx);
  State<double> x = run.initial_state();
  from_state(x, h.y);
  double t = 0.0;
  run.set_zigzag_active(t);
  run.begin(x);
  c.in = run.inputs_at(t);
  if (ns > 0 && run.state_dependent_controls())
    throw std::invalid_argument(
        "--integrator cvodes: the forward sensitivities do not yet run through an autopilot "
        "or a rate-limited zig-zag surface (the controls depend on the state); the RK4 Jets do");
  h.mem = CVodeCreate(cs.bdf ? CV_BDF : CV_ADAMS, h.ctx);
  ok(CVodeSetErrHandlerFn(h.mem, on_cvodes_error, nullptr), "CVodeSetErrHandlerFn");
  ok(CVodeInit(h.mem, rhs_cb, t, h.y), "CVodeInit");
  ok(CVodeSStolerances(h.mem, cs.rtol, cs.atol), "CVodeSStolerances");
  ok(CVodeSetUserData(h.mem, &c), "CVodeSetUserData");
  ok(CVodeSetMaxNumSteps(h.mem, cs.max_steps), "CVodeSetMaxNumSteps");
  h.A = SUNDenseMatrix(kStateSize, kStateSize, h.ctx);
  h.LS = SUNLinSol_Dense(h.y, h.A, h.ctx);
  ok(CVodeSetLinearSolver(h.mem, h.LS, h.A), "CVodeSetLinearSolver");
  if (run.zigzag()) {
    ok(CVodeRootInit(h.mem, 1, root_cb), "CVodeRootInit");
    int dir = 1;  // g rises through 0 at a flip
    ok(CVodeSetRootDirection(h.mem, &dir), "CVodeSetRootDirection");
    CVodeSetNoInactiveRootWarn(h.mem);
  }
  if (ns > 0) {
    h.ns = ns;
    h.ys = N_VCloneVectorArray(ns, h.y);
    for (int i = 0; i < ns; ++i) N_VConst(0.0, h.ys[i]);
    ok(CVodeSensInit(h.mem, ns, CV_STAGGERED, sens_cb, h.ys), "CVodeSensInit");
    ok(CVodeSensEEtolerances(h.mem), "CVodeSensEEtolerances");
    ok(CVodeSetSensErrCon(h.mem, SUNTRUE), "CVodeSetSensErrCon");
    sens->params = *sens_params;
    sens->ds.clear();
  }
  auto record_sens = [&]() {
    if (ns == 0) return;
    std::vector<std::array<double, kStateSize>> row(ns);
    for (int i = 0; i < ns; ++i) {
      const sunrealtype* d = N_VGetArrayPointer(h.ys[i]);
      for (int k = 0; k < kStateSize; ++k) row[i][k] = d[k];
    }
    sens->ds.push_back(row);
  };
  auto collect = [&]() {  // the counters restart with the solver: add them up first
    if (!stats) return;
    long n = 0;
    CVodeGetNumSteps(h.mem, &n);
    stats->steps += n;
    CVodeGetNumRhsEvals(h.mem, &n);
    stats->rhs_evals += n;
    CVodeGetNumJacEvals(h.mem, &n);
    stats->jac_evals += n;
    CVodeGetNumErrTestFails(h.mem, &n);
    stats->error_test_fails += n;
  };
  auto restart = [&]() {
    collect();
    ok(CVodeReInit(h.mem, t, h.y), "CVodeReInit");
    if (ns > 0) ok(CVodeSensReInit(h.mem, CV_STAGGERED, h.ys), "CVodeSensReInit");
    if (stats) ++stats->restarts;
  };

  Trajectory<double> tr;
  tr.mode = Mode::Consistent;
  tr.model = s.model;
  run.record(t, x, tr);
  record_sens();
  const double T = run.duration(), dto = run.output_dt();
  const auto& breaks = run.breakpoints();
  size_t next_break = 0;
  long k_out = 1;
  while (t < T - 1e-9) {
    while (next_break < breaks.size() && breaks[next_break] <= t + 1e-12) ++next_break;
    double seg_end =
        std::min(next_break < breaks.size() ? std::min(breaks[next_break], T) : T, run.next_dynamic_stop(t));
    ok(CVodeSetStopTime(h.mem, seg_end), "CVodeSetStopTime");
    while (t < seg_end - 1e-12) {
      const double tout = std::min(k_out * dto, seg_end);
      sunrealtype tret = t;
      if (s.interrupted && s.interrupted()) throw Interrupted();
      const int flag = CVode(h.mem, tout, h.y, &tret, CV_NORMAL);
      if (flag < 0)
        throw DivergenceError(t,
                              "CVODES failed at t = " + std::to_string(tret) + " s: " + CVodeGetReturnFlagName(flag));
      t = tret;
      x = to_state(h.y);
      run.check_state(t, x);
      if (ns > 0) ok(CVodeGetSens(h.mem, &tret, h.ys), "CVodeGetSens");
      if (flag == CV_ROOT_RETURN) {
        // Zig-zag flip: the sensitivities jump by (f⁻ − f⁺)·dτ/dp, dτ/dp = −(∂g/∂x·s)/ġ.
        State<double> fm, fp;
        run.rhs(t, x, c.in, fm);
        const double d = run.zigzag_direction();
        const double gdot = d * run.zigzag_rate(x);
        run.zigzag_flip(t);
        c.in = run.inputs_at(t);  // the rudder's new segment (with an actuator)
        run.rhs(t, x, c.in, fp);
        for (int i = 0; i < ns && std::abs(gdot) > 1e-12; ++i) {
          sunrealtype* si = N_VGetArrayPointer(h.ys[i]);
          State<J1> xj;
          for (int k = 0; k < kStateSize; ++k) xj[k] = J1(x[k]), xj[k].v[0] = si[k];
          const double dg = d * run.zigzag_angle_t(xj).v[0];
          const double dtau = -dg / gdot;
          for (int k = 0; k < kStateSize; ++k) si[k] += (fm[k] - fp[k]) * dtau;
        }
        tr.event_times.push_back(t);
        if (stats) ++stats->roots;
        restart();
        // A rate-limited rudder turns from here: stop where its motion has a kink.
        const double kink = run.next_dynamic_stop(t);
        if (kink < seg_end) {
          seg_end = kink;
          ok(CVodeSetStopTime(h.mem, seg_end), "CVodeSetStopTime");
        }
      }
      if (std::abs(t - k_out * dto) <= 1e-9 * std::max(1.0, t)) {
        run.record(k_out * dto, x, tr);
        record_sens();
        ++k_out;
      } else if (std::abs(t - T) < 1e-9 && std::abs(T - k_out * dto) > 1e-9) {
        run.record(T, x, tr);  // a last partial interval
        record_sens();
      }
    }
    // A known discontinuity: new inputs from here, restart the solver.
    t = seg_end;
    if (t < T - 1e-9) {
      run.set_zigzag_active(t);
      run.boundary(t, x);
      c.in = run.inputs_at(t);
      restart();
    }
  }
  collect();
  return tr;
}

}  // namespace subsim
