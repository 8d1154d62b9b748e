// SPDX-License-Identifier: BSD-3-Clause
#include "model/dynamics.h"

namespace subsim {
template class Dynamics<double>;
}  // namespace subsim
