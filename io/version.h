// SPDX-License-Identifier: BSD-3-Clause
// subsim's version (the CMake project version), for `--version` and the reports.
#pragma once

namespace subsim {

const char* subsim_version();

}  // namespace subsim
