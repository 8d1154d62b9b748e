// SPDX-License-Identifier: BSD-3-Clause
// Simulates a vehicle through a maneuver (files given on the command line) with the installed
// library and prints the last row's t, x, y, z, psi as the CLI's CSV holds them.
#include <subsim/io/maneuver_io.h>
#include <subsim/io/vehicle_io.h>
#include <subsim/model/simulator.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const subsim::Vehicle v = subsim::load_vehicle(argv[1]);
  const subsim::Maneuver m = subsim::load_maneuver(argv[2], v);
  const auto tr = subsim::simulate(v, m, subsim::SimSettings{});
  const auto& r = tr.rows.back();
  std::printf("%.6f,%.9g,%.9g,%.9g,%.9g\n", r[subsim::cT], r[subsim::cX], r[subsim::cY], r[subsim::cZ],
              r[subsim::cPsi]);
  return 0;
}
