// SPDX-License-Identifier: BSD-3-Clause
// The simulator and the force model on ceres::Jet<double, 12>, compiled once (model/jets.h).
#include "model/jets.h"

namespace subsim {
SUBSIM_JET_INSTANCE(, Jet12)
}  // namespace subsim
