// SPDX-License-Identifier: BSD-3-Clause
// The simulator and the force model on ceres::Jet<double, 4>, compiled once (model/jets.h).
#include "model/jets.h"

namespace subsim {
SUBSIM_JET_INSTANCE(, Jet4)
}  // namespace subsim
