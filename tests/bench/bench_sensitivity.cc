// SPDX-License-Identifier: BSD-3-Clause
// Benchmark of a Sobol study (not a timed test): 20 coefficients of uuv_representative on the
// ±15° turn (60 s, augmented model), N = 512 base samples: 512 (20 + 2) = 11,264 runs. Target
// ≤ 60 s wall on 2 cores and a 2-thread speed-up ≥ 1.8 over 1 thread. Run with
// `--benchmark_filter=Sobol/2` alone for the target figure; the ratio is the two Real_Times.
#include <benchmark/benchmark.h>

#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "sensitivity/sensitivity.h"

namespace {

using namespace subsim;

const char* const kParams[] = {"YDRE3", "NDRE3", "YDRE",  "NDRE",  "KFWD",  "XVR", "XDRE2", "YVU",    "YRU",    "NVU",
                               "NRU",   "YRDOT", "NRDOT", "YVDOT", "NVDOT", "KPU", "KPDOT", "YHVABV", "NHVABV", "CDY"};

void Sobol(benchmark::State& st) {
  const std::string d = SUBSIM_DATASETS;
  const Vehicle v = load_vehicle(d + "/vehicles/uuv_representative.yaml");
  const Maneuver m = load_maneuver(d + "/maneuvers/turn15.yaml", v);
  SensSettings s;
  s.method = SensMethod::Sobol;
  s.sim.model = ModelKind::Augmented;
  for (const char* p : kParams) s.params.emplace_back(p);
  s.samples = 512;
  s.threads = static_cast<int>(st.range(0));
  SensResult r;
  for (auto _ : st) r = run_sensitivity(v, m, s);
  st.counters["runs"] = static_cast<double>(r.runs);
  st.counters["failed"] = static_cast<double>(r.failures.size());
  st.counters["converged_metrics"] = 0;
  for (const auto& x : r.sobol) st.counters["converged_metrics"] += x.converged ? 1 : 0;
}
BENCHMARK(Sobol)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
