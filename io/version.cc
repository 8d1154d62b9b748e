// SPDX-License-Identifier: BSD-3-Clause
#include "io/version.h"

namespace subsim {

const char* subsim_version() { return SUBSIM_VERSION; }

}  // namespace subsim
