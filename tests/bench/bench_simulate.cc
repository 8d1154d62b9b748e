// SPDX-License-Identifier: BSD-3-Clause
// Benchmarks of the forward model (not timed tests): a 100 s maneuver at Δt = 0.05 s (2000 RK4
// steps) on uuv_representative (51 hull stations), consistent mode, with double and with Jets
// of 4 to 16 coefficients (the widths a fit's Jacobian uses), and the scaling of the cost with
// the run's length and the number of hull stations. Targets (docs/testing.md): double ≤ 1.5 ms
// median; Jet<10> ≤ 7× double; augmented ≤ 2× revised.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "model/jets.h"
#include "model/simulator.h"
#include "model/table.h"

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
  const char* names[] = {"YVU", "YRU", "NVU", "NRU", "YDR", "NDR",  "ZWU",  "MQU",
                         "XVR", "CDY", "ZQU", "MWU", "KPU", "ZDSS", "MDSS", "YVABV"};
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
// Scaling: the cost of a run against its length (100, 1000 and 10 000 s of the turn at
// Δt = 0.05 s) and against the number of hull stations (the hull resampled to 26, 51, 101 and
// 201 stations, its offsets interpolated linearly). After the runs, main() prints the least-
// squares line cost = a + b·N of each family, its slope b and the largest relative residual
// (linear if that is a few per cent).
void BM_CostAgainstDuration(benchmark::State& st) {
  const auto& S = setup();
  SimSettings s = S.s;
  s.duration = static_cast<double>(st.range(0));
  s.max_rows = 1e7;
  for (auto _ : st) {
    auto tr = simulate(S.v, S.m, s);
    benchmark::DoNotOptimize(tr.rows.back()[cX]);
  }
  st.SetComplexityN(st.range(0));
}

Vehicle resampled(const Vehicle& v, int n) {
  std::vector<double> x, b, h;
  for (const auto& st : v.hull) x.push_back(st.x), b.push_back(st.b), h.push_back(st.h);
  const Table1D breadth(x, b), height(x, h);  // linear between the offsets
  Vehicle r = v;
  r.hull.clear();
  const double x0 = x.front(), x1 = x.back();
  for (int i = 0; i < n; ++i) {
    const double xi = i == n - 1 ? x1 : x0 + (x1 - x0) * i / (n - 1);
    r.hull.push_back({xi, breadth(xi), height(xi)});
  }
  std::vector<double> xs;
  for (const auto& h : r.hull) xs.push_back(h.x);
  r.simpson_weights = simpson_weights(xs);
  return r;
}

template <bool Augmented>
void BM_CostAgainstStations(benchmark::State& st) {
  const auto& S = setup();
  const Vehicle v = resampled(S.v, static_cast<int>(st.range(0)));
  SimSettings s = S.s;
  s.model = Augmented ? ModelKind::Augmented : ModelKind::Revised;
  const Maneuver m = Augmented ? load_maneuver(std::string(SUBSIM_DATASETS) + "/maneuvers/buoyant_rise.yaml", v) : S.m;
  for (auto _ : st) {
    auto tr = simulate(v, m, s);
    benchmark::DoNotOptimize(tr.rows.back()[cX]);
  }
  st.SetComplexityN(st.range(0));
}
BENCHMARK(BM_CostAgainstDuration)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CostAgainstStations<false>)->Arg(26)->Arg(51)->Arg(101)->Arg(201)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CostAgainstStations<true>)->Arg(26)->Arg(51)->Arg(101)->Arg(201)->Unit(benchmark::kMillisecond);

// The console report, and the scaling families' straight lines after it.
class ScalingReporter : public benchmark::ConsoleReporter {
 public:
  ScalingReporter() : ConsoleReporter(isatty(1) ? OO_ColorTabular : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs)
      if (r.run_type == Run::RT_Iteration && !r.error_occurred && r.complexity_n > 0)
        points_[r.run_name.function_name].push_back({static_cast<double>(r.complexity_n), r.GetAdjustedRealTime()});
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const auto& [name, p] : points_) {
      if (p.size() < 2) continue;
      // Weighted by 1/cost² (relative residuals), and the exponent of the log-log line.
      double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, lx = 0, ly = 0, lxx = 0, lxy = 0;
      for (auto [x, y] : p) {
        const double w = 1.0 / (y * y);
        sw += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y;
        lx += std::log(x), ly += std::log(y), lxx += std::log(x) * std::log(x), lxy += std::log(x) * std::log(y);
      }
      const double b = (sw * sxy - sx * sy) / (sw * sxx - sx * sx), a = (sy - b * sx) / sw;
      const double n = static_cast<double>(p.size());
      const double expo = (n * lxy - lx * ly) / (n * lxx - lx * lx);
      double worst = 0;
      for (auto [x, y] : p) worst = std::max(worst, std::abs(a + b * x - y) / y);
      const bool stations = name.find("Stations") != std::string::npos;
      std::printf(
          "%s: cost = %.4g ms + %.4g us per %s, largest residual %.1f %%, "
          "log-log exponent %.3f\n",
          name.c_str(), a, b * 1e3, stations ? "station" : "simulated second", 100 * worst, expo);
    }
  }

 private:
  std::map<std::string, std::vector<std::pair<double, double>>> points_;
};

BENCHMARK(BM_BuoyantRise100s<false>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_BuoyantRise100s<true>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK(BM_Simulate100sDouble)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_Simulate100sJet<4>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Simulate100sJet<8>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Simulate100sJet<12>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Simulate100sJet<16>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Simulate100sJet<10>)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimulateAugmented100s)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);
BENCHMARK(BM_SimulateListing100s)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  ScalingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
