// SPDX-License-Identifier: BSD-3-Clause
// Prints where the installed library finds its datasets, and where a shipped name resolves:
// an installed subsim needs no build tree (tests/install/install_test.sh).
#include <subsim/datasets/catalog.h>

#include <cstdio>

int main() {
  std::printf("%s\n%s\n", subsim::datasets_dir().c_str(), subsim::resolve_vehicle("nps_auv2").c_str());
  return 0;
}
