// SPDX-License-Identifier: BSD-3-Clause
// The Jet widths the toolkit runs, instantiated once each in model/jets_N.cc: width 1 (verify's
// and CVODES's one-parameter derivatives), 4 (the sensitivity sweeps and predict, and the fit's
// last chunk), 8 and 12 (the fit's Jacobian chunks). A file that simulates with one of them
// includes this header, so that it links the instance instead of compiling its own (each is a
// whole simulator and force model on Jets: several seconds of compile time per file). A width
// not listed still works where its templates are visible; it is compiled where it is used.
#pragma once

#include <ceres/jet.h>

#include <vector>

#include "model/dynamics.h"
#include "model/simulator.h"

namespace subsim {

using Jet1 = ceres::Jet<double, 1>;
using Jet4 = ceres::Jet<double, 4>;
using Jet8 = ceres::Jet<double, 8>;
using Jet12 = ceres::Jet<double, 12>;

#define SUBSIM_JET_INSTANCE(EXTERN, J)                                                                       \
  EXTERN template class Dynamics<J>;                                                                         \
  EXTERN template Trajectory<J> simulate<J>(const Vehicle&, const Maneuver&, const SimSettings&,             \
                                            const std::vector<J>&);                                          \
  EXTERN template void simulate_into<J>(Trajectory<J>&, const Vehicle&, const Maneuver&, const SimSettings&, \
                                        const std::vector<J>&);

SUBSIM_JET_INSTANCE(extern, Jet1)
SUBSIM_JET_INSTANCE(extern, Jet4)
SUBSIM_JET_INSTANCE(extern, Jet8)
SUBSIM_JET_INSTANCE(extern, Jet12)

}  // namespace subsim
