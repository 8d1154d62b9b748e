// SPDX-License-Identifier: BSD-3-Clause
// The options of `subsim fit` and the FitConfig they make: a fit file (--config) with the command
// line's options over it, checked by the fit's one set of rules (subsim::validate).
#pragma once

#include "apps/cli.h"
#include "fitting/fit_config.h"

namespace subsim::cli {

// The options of `subsim fit`: every key of a fit file, and what only the command line has.
void add_fit_options(po::options_description& d);

// A fit file (--config) with the command line's options over it. Throws Usage or InputError.
FitConfig fit_config_of(const po::variables_map& vm);

}  // namespace subsim::cli
