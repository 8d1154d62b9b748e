// SPDX-License-Identifier: BSD-3-Clause
// Benchmark of the fit (not a timed test): 12 coefficients of NPS AUV II on 3 synthetic trials of
// 60 s (the shipped sensor suite, seed 11), from starts up to ±30 % off; target ≤ 10 s wall.
// The same fit with Ceres's central-difference Jacobian instead of Jets, for the ratio of time
// and accuracy. Counters: the largest |estimate − truth| in reported σ, and iterations. After the
// table: the medians of the whole fit and of its Jacobian evaluations, Jets against central
// differences (the fit also spends time both share: the trial steps' residuals, the linear
// solves, the covariance and the report).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "fitting/fit.h"
#include "fitting/sensors.h"
#include "io/maneuver_io.h"
#include "io/vehicle_io.h"

namespace {

using namespace subsim;

struct Setup {
  Vehicle truth;
  std::vector<FitTrial> trials;
  FitSettings s;
  Setup() {
    const std::string d = SUBSIM_DATASETS;
    truth = load_vehicle(d + "/vehicles/nps_auv2.yaml");
    const SensorModel sm = load_sensors(d + "/sensors/ins_dvl_depth.yaml", truth);
    for (const char* name : {"turning_circle", "zigzag20", "depth_change"}) {
      FitTrial t;
      t.name = name;
      t.maneuver = load_maneuver(d + "/maneuvers/" + name + ".yaml", truth);
      t.maneuver.duration = 60.0;
      t.data = synthesize(truth, t.maneuver, SimSettings{}, sm, 11);
      trials.push_back(std::move(t));
    }
    for (const auto& c : sm.channels) s.sigma[c.channel] = c.sigma;
    const std::map<std::string, double> start = {{"YVU", 1.3}, {"NRU", 0.7}, {"MQU", 1.3},
                                                 {"ZWU", 0.7}, {"NDR", 1.3}, {"MWU", 0.7}};
    for (const char* n : {"YVU", "YRU", "NVU", "NRU", "ZWU", "ZQU", "MWU", "MQU", "YDR", "NDR", "ZDSS", "MDSS"}) {
      FreeCoefficient c;
      c.name = n;
      const auto it = start.find(n);
      c.initial = truth.prime_of(n) * (it == start.end() ? 1.0 : it->second);
      s.free.push_back(c);
    }
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

// Per method (0 Jets, 1 central differences): each repetition's wall time and Jacobian time.
std::vector<double> g_total[2], g_jacobian[2];

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

void run(benchmark::State& st, bool numeric) {
  const auto& S = setup();
  FitSettings s = S.s;
  s.numeric_jacobian = numeric;
  FitResult r;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    r = fit_coefficients(S.truth, S.trials, s);
    g_total[numeric].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    g_jacobian[numeric].push_back(r.jacobian_seconds);
  }
  double worst = 0;
  for (size_t j = 0; j < r.names.size(); ++j)
    worst = std::max(worst, std::abs(r.estimate[j] - S.truth.prime_of(r.names[j])) / r.std_error[j]);
  st.counters["worst_miss_sigma"] = worst;
  st.counters["iterations"] = r.iterations;
  st.counters["converged"] = r.converged;
  st.counters["cost"] = r.cost_final;
  st.counters["jacobians"] = r.jacobian_evaluations;
  st.counters["residual_evals"] = r.residual_evaluations;
  st.counters["solve_s"] = r.solve_seconds;
  st.counters["jacobian_s"] = r.jacobian_seconds;  // with their residuals
  st.counters["residual_s"] = r.residual_seconds;  // trial steps' residuals only
}

void BM_Fit12Coefficients3TrialsJets(benchmark::State& st) { run(st, false); }
void BM_Fit12Coefficients3TrialsNumeric(benchmark::State& st) { run(st, true); }

BENCHMARK(BM_Fit12Coefficients3TrialsJets)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Fit12Coefficients3TrialsNumeric)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!g_total[0].empty() && !g_total[1].empty()) {
    const double t0 = median(g_total[0]), t1 = median(g_total[1]);
    const double j0 = median(g_jacobian[0]), j1 = median(g_jacobian[1]);
    std::printf(
        "Jets against central differences: whole fit %.3f s against %.3f s (%.2f x), "
        "Jacobian evaluations %.3f s against %.3f s (%.2f x), the rest %.3f s against %.3f s\n",
        t0, t1, t1 / t0, j0, j1, j1 / j0, t0 - j0, t1 - j1);
  }
  return 0;
}
