// SPDX-License-Identifier: BSD-3-Clause
// The output rows of a trajectory (the columns of simulator.h) from a state, its controls and
// diagnostics, and the rows' time derivatives (Trajectory::rates).
#pragma once

#include <array>
#include <cmath>

#include "model/dynamics.h"
#include "model/math.h"
#include "model/trajectory.h"

namespace subsim {
namespace detail {

// A continuous heading over a run: each row's ψ is moved by whole turns to the nearest of the
// previous row's.
class HeadingUnwrap {
 public:
  // The offset to add to the heading psi (rad) of the next row.
  double offset_for(double psi) {
    if (have_) {
      const double jump = psi + offset_ - last_;
      offset_ -= 2.0 * kPi * std::round(jump / (2.0 * kPi));
    }
    last_ = psi + offset_;
    have_ = true;
    return offset_;
  }

 private:
  bool have_ = false;
  double last_ = 0, offset_ = 0;
};

template <typename T>
void push_row(double t, const std::array<T, 3>& pos, const std::array<T, 3>& e, const State<T>& x,
              const ControlInputs<T>& c, const Diagnostics<T>& d, const T& qn, Trajectory<T>& tr) {
  std::array<T, kColumnCount> row;
  row[cT] = T(t);
  row[cX] = pos[0];
  row[cY] = pos[1];
  row[cZ] = pos[2];
  row[cPhi] = e[0] * kRadToDeg;
  row[cTheta] = e[1] * kRadToDeg;
  row[cPsi] = e[2] * kRadToDeg;
  row[cU] = x[kU];
  row[cV] = x[kV];
  row[cW] = x[kW];
  row[cP] = x[kP] * kRadToDeg;
  row[cQ] = x[kQ] * kRadToDeg;
  row[cR] = x[kR] * kRadToDeg;
  row[cRpm] = d.rpm;
  row[cDr] = c.dr * kRadToDeg;
  row[cDss] = c.dss * kRadToDeg;
  row[cDsp] = c.dsp * kRadToDeg;
  row[cDb] = c.db * kRadToDeg;
  row[cAlpha] = d.alpha * kRadToDeg;
  row[cBeta] = d.beta * kRadToDeg;
  row[cSpeed] = d.speed;
  row[cThrust] = d.thrust;
  row[cDrag] = d.drag;
  row[cFxp] = d.fxp;
  row[cQprop] = d.qprop;
  row[cEta] = d.eta;
  row[cEtaFactor] = d.eta_factor;
  row[cLofrac] = d.lofrac;
  row[cUpfrac] = d.upfrac;
  row[cWminusB] = T(d.w_minus_b);
  row[cCrossY] = d.cross[1];
  row[cCrossZ] = d.cross[2];
  row[cCrossM] = d.cross[4];
  row[cCrossN] = d.cross[5];
  row[cRhsZ] = d.rhs[2];
  row[cRhsM] = d.rhs[4];
  row[cCr] = d.race.cr;
  row[cCs] = d.race.cs;
  row[cCr0] = d.race.cr0;
  row[cCs0] = d.race.cs0;
  row[cUainf] = d.race.uainf;
  row[cDre] = d.eff.dre * kRadToDeg;
  row[cDsse] = d.eff.dsse * kRadToDeg;
  row[cDspe] = d.eff.dspe * kRadToDeg;
  row[cGv] = d.gv;
  row[cGh] = d.gh;
  row[cQuatNorm] = qn;
  tr.rows.push_back(row);
}

// The rows' time derivatives: earth velocity (with the current), Euler rates, accelerations.
template <typename T>
void push_rates(const State<T>& x, const State<T>& dx, const std::array<T, 3>& e, const std::array<double, 3>& current,
                Trajectory<T>& tr) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  std::array<T, kRateCount> r;
  for (int i = 0; i < 3; ++i) r[cX - cX + i] = dx[kXe + i] + current[i];
  const T sp = sin(e[0]), cp = cos(e[0]), ct = cos(e[1]);
  const T qs = x[kQ] * sp + x[kR] * cp;
  r[cPhi - cX] = (x[kP] + qs * sin(e[1]) / ct) * kRadToDeg;
  r[cTheta - cX] = (x[kQ] * cp - x[kR] * sp) * kRadToDeg;
  r[cPsi - cX] = qs / ct * kRadToDeg;
  for (int i = 0; i < 3; ++i) r[cU - cX + i] = dx[kU + i];
  for (int i = 0; i < 3; ++i) r[cP - cX + i] = dx[kP + i] * kRadToDeg;
  const T U = sqrt(x[kU] * x[kU] + x[kV] * x[kV] + x[kW] * x[kW]);
  r[kRateSpeed] = value_of(U) > 0 ? T((x[kU] * dx[kU] + x[kV] * dx[kV] + x[kW] * dx[kW]) / U) : T(0.0);
  tr.rates.push_back(r);
}

}  // namespace detail
}  // namespace subsim
