// SPDX-License-Identifier: BSD-3-Clause
// Shared by the libFuzzer targets: each loader reads a path, so the input is written to a file
// first; an InputError is the clear error the loader owes bad input, anything else is a bug
// (the target aborts, and libFuzzer keeps the input).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "io/input.h"

namespace subsim::fuzz {

// A per-process scratch file (in /dev/shm when there is one: no disk traffic).
inline const std::string& scratch(const char* ext) {
  static const std::string p = [&] {
    const char* base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    return std::string(base) + "/subsim_fuzz_" + std::to_string(getpid()) + ext;
  }();
  return p;
}

inline const std::string& write_input(const uint8_t* data, size_t size, const char* ext) {
  const std::string& p = scratch(ext);
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

// Runs the loader; returns normally for success or an InputError, aborts on anything else.
template <typename F>
void expect_clean(F&& load) {
  try {
    load();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: not an InputError: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: a non-standard exception\n");
    std::abort();
  }
}

// An object that loaded must be usable: abort when an invariant does not hold.
inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: loaded object breaks an invariant: %s\n", what);
    std::abort();
  }
}

}  // namespace subsim::fuzz
