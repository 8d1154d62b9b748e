// SPDX-License-Identifier: BSD-3-Clause
// RK4 in the consistent mode converges at fourth order on a smooth maneuver (spec §13): the
// observed order from successive halvings of Δt, against a fine-step reference.
#include <gtest/gtest.h>

#include <cmath>

#include "io/maneuver_io.h"
#include "model/simulator.h"
#include "test_util.h"

namespace subsim {
namespace {

double end_error(const Trajectory<double>& a, const Trajectory<double>& ref) {
  const auto& x = a.rows.back();
  const auto& y = ref.rows.back();
  double e = 0;
  for (int c : {cX, cY, cZ, cU, cV, cW, cPhi, cTheta, cPsi}) e = std::max(e, std::abs(x[c] - y[c]));
  return e;
}

void expect_fourth_order(const std::string& vehicle, const std::string& maneuver, double duration) {
  const Vehicle v = load_vehicle(test::vehicle_path(vehicle));
  const Maneuver m = load_maneuver(test::maneuver_path(maneuver), v);
  SimSettings s;
  s.duration = duration;
  s.output_dt = duration;
  s.dt = 0.003125;
  const auto ref = simulate(v, m, s);
  std::vector<double> err;
  for (double dt : {0.2, 0.1, 0.05, 0.025}) {
    s.dt = dt;
    err.push_back(end_error(simulate(v, m, s), ref));
  }
  for (size_t i = 1; i < err.size(); ++i) {
    const double p = std::log2(err[i - 1] / err[i]);
    std::printf("  %s/%s: dt %.4g -> %.4g: error %.3e -> %.3e, order %.3f\n", vehicle.c_str(), maneuver.c_str(),
                0.4 / (1 << i), 0.2 / (1 << i), err[i - 1], err[i], p);
    // The coarsest pair is outside the asymptotic range on stiff roll modes; judge the others.
    if (i >= 2) {
      EXPECT_NEAR(p, 4.0, 0.2) << "dt pair " << i;
    }
  }
}

TEST(Rk4Convergence, FourthOrderOnTheNpsTurningCircle) { expect_fourth_order("nps_auv2", "turning_circle", 30.0); }

TEST(Rk4Convergence, FourthOrderThroughLocatedZigzagFlips) {
  // Two rudder flips in 40 s: the order holds only if the flips are located in time.
  expect_fourth_order("nps_auv2", "zigzag20", 40.0);
}

TEST(Rk4Convergence, FourthOrderThroughThePowerLimitsSwitches) {
  // NPS AUV II's hull makes a little power in the depth change: the passive mode's power limit
  // switches on and off, where its force has a kink. The order holds only if the integrator stops
  // at those switches (docs/model.md, Passivity).
  expect_fourth_order("nps_auv2", "depth_change", 40.0);
}

TEST(Rk4Convergence, FourthOrderThroughLocatedVerticalZigzagFlips) {
  expect_fourth_order("nps_auv2", "vertical_zigzag10", 40.0);
}

}  // namespace
}  // namespace subsim
