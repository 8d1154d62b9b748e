// SPDX-License-Identifier: BSD-3-Clause
#include "model/maneuver.h"

#include <algorithm>

namespace subsim {

std::vector<double> Maneuver::breakpoints() const {
  std::vector<double> b;
  for (const Schedule* s : {&rudder, &stern_starboard, &stern_port, &bow, &command})
    b.insert(b.end(), s->times().begin(), s->times().end());
  for (const auto& s : buoyancy_steps) b.push_back(s.t);
  if (zigzag) b.push_back(zigzag->start);
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  b.erase(std::remove_if(b.begin(), b.end(), [&](double t) { return t <= 0 || t >= duration; }), b.end());
  return b;
}

ModelOptions effective_options(const Vehicle& v, const Maneuver& m) {
  ModelOptions o = v.options;
  m.options.apply_to(o);
  return o;
}

}  // namespace subsim
