// SPDX-License-Identifier: BSD-3-Clause
// The physics alone, from the installed headers and library: a vehicle and a maneuver built in
// code (no file, no yaml-cpp, no JSON), a coast-down on the surge drag X_u|u| and the surge added
// mass X_u̇ only, against its closed form u(t) = u0 / (1 + a u0 t), a = −X_u|u| / (m − X_u̇)
// (dimensional). Prints the largest relative error of u over the run and exits 1 above 1e-8.
#include <subsim/model/simulator.h>
#include <subsim/model/terms.h>
#include <subsim/model/vehicle.h>

#include <cmath>
#include <cstdio>

int main() {
  using namespace subsim;
  Vehicle v;
  v.name = "coast";
  v.length = 10;
  v.weight = v.buoyancy = 2000;
  v.ixx = 50, v.iyy = v.izz = 800;
  v.prime.assign(term_count(), 0.0);
  v.given.assign(term_count(), false);
  v.prime[term_id_or_die("XUABU")] = -0.002;
  v.prime[term_id_or_die("XUDOT")] = -0.0008;
  convert_primes(v);
  Maneuver m;
  m.name = "coast-down";
  m.duration = 60, m.dt = 0.05, m.output_dt = 1;
  m.initial.u = 8;
  m.initial.rpm = 0.0;
  const Trajectory<double> tr = simulate(v, m, SimSettings{});
  const double a = -v.coefficient("XUABU") / (v.mass() - v.coefficient("XUDOT"));
  double worst = 0;
  for (const auto& row : tr.rows) {
    const double exact = m.initial.u / (1 + a * m.initial.u * row[cT]);
    worst = std::fmax(worst, std::fabs(row[cU] - exact) / exact);
  }
  std::printf("coast-down over %.0f s, %zu rows: u %.6f -> %.6f, largest relative error %.2e\n", m.duration,
              tr.rows.size(), tr.rows.front()[cU], tr.rows.back()[cU], worst);
  return worst < 1e-8 ? 0 : 1;
}
