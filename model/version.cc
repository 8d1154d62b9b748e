#include "model/version.h"

namespace subsim {

const char* subsim_version() { return SUBSIM_VERSION; }

}  // namespace subsim
