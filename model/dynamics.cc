#include "model/dynamics.h"

namespace subsim {
template class Dynamics<double>;
}  // namespace subsim
