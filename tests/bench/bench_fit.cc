// Benchmark of the fit (not a timed test): 12 coefficients of NPS AUV II on 3 synthetic trials of
// 60 s (the shipped sensor suite, seed 11), from starts up to ±30 % off; target ≤ 10 s wall.
// The same fit with Ceres's central-difference Jacobian instead of Jets, for the ratio of time
// and accuracy. Counters: the largest |estimate − truth| in reported σ, and iterations.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "fitting/fit.h"
#include "fitting/sensors.h"
#include "model/vehicle_io.h"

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

void run(benchmark::State& st, bool numeric) {
  const auto& S = setup();
  FitSettings s = S.s;
  s.numeric_jacobian = numeric;
  FitResult r;
  for (auto _ : st) r = fit_coefficients(S.truth, S.trials, s);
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
}

void BM_Fit12Coefficients3TrialsJets(benchmark::State& st) { run(st, false); }
void BM_Fit12Coefficients3TrialsNumeric(benchmark::State& st) { run(st, true); }

BENCHMARK(BM_Fit12Coefficients3TrialsJets)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Fit12Coefficients3TrialsNumeric)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
