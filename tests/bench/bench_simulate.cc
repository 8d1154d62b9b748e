// Benchmarks of the forward model (not timed tests): a 100 s maneuver at Δt = 0.05 s (2000 RK4
// steps) on uuv_representative (51 hull stations), consistent mode, with double and with Jets
// of 10 coefficients. Targets (issue "The simulator"): double ≤ 3 ms median; Jet ≤ 15× double.
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include "model/simulator.h"
#include "model/vehicle_io.h"

namespace {

using namespace subsim;

struct Setup {
  Vehicle v;
  Maneuver m;
  SimSettings s;
  Setup() {
    const std::string d = SUBSIM_DATASETS;
    v = load_vehicle(d + "/vehicles/uuv_representative.yaml");
    m = load_maneuver(d + "/maneuvers/turn15.yaml", v);
    s.duration = 100.0;
    s.dt = 0.05;
    s.output_dt = 0.5;
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

void BM_Simulate100sDouble(benchmark::State& st) {
  const auto& S = setup();
  for (auto _ : st) {
    auto tr = simulate(S.v, S.m, S.s);
    benchmark::DoNotOptimize(tr.rows.back()[cX]);
  }
  st.counters["steps"] = 2000;
  st.counters["stations"] = static_cast<double>(S.v.hull.size());
}

template <int N>
void BM_Simulate100sJet(benchmark::State& st) {
  using J = ceres::Jet<double, N>;
  const auto& S = setup();
  std::vector<J> coef = coefficients_as<J>(S.v);
  const char* names[] = {"YVU", "YRU", "NVU", "NRU", "YDR", "NDR", "ZWU", "MQU", "XVR", "CDY"};
  for (int k = 0; k < N; ++k) coef[term_id_or_die(names[k])].v[k] = 1.0;
  for (auto _ : st) {
    auto tr = simulate<J>(S.v, S.m, S.s, coef);
    benchmark::DoNotOptimize(tr.rows.back()[cX].a);
  }
}

void BM_SimulateListing100s(benchmark::State& st) {
  const auto& S = setup();
  SimSettings s = S.s;
  s.mode = Mode::Listing;
  for (auto _ : st) {
    auto tr = simulate(S.v, S.m, s);
    benchmark::DoNotOptimize(tr.rows.back()[cX]);
  }
}

// The augmented model (blended zero-speed crossflow with C_D(Re), race, effective angles):
// target ≤ 2× the revised model per step.
void BM_SimulateAugmented100s(benchmark::State& st) {
  const auto& S = setup();
  SimSettings s = S.s;
  s.model = ModelKind::Augmented;
  for (auto _ : st) {
    auto tr = simulate(S.v, S.m, s);
    benchmark::DoNotOptimize(tr.rows.back()[cX]);
  }
}

// Worst case for the augmented model: the buoyant rise, at high angles throughout (the
// zero-speed integral with C_D(Re) at every stage), against the revised model on the same run.
template <bool Augmented>
void BM_BuoyantRise100s(benchmark::State& st) {
  const auto& S = setup();
  const Maneuver m = load_maneuver(std::string(SUBSIM_DATASETS) + "/maneuvers/buoyant_rise.yaml", S.v);
  SimSettings s = S.s;
  s.model = Augmented ? ModelKind::Augmented : ModelKind::Revised;
  for (auto _ : st) {
    auto tr = simulate(S.v, m, s);
    benchmark::DoNotOptimize(tr.rows.back()[cX]);
  }
}
BENCHMARK(BM_BuoyantRise100s<false>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_BuoyantRise100s<true>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK(BM_Simulate100sDouble)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_Simulate100sJet<10>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimulateAugmented100s)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimulateListing100s)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
