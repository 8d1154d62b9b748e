// SPDX-License-Identifier: BSD-3-Clause
// Ctrl-C in the Python module: while a long call runs (on the main thread or on any other),
// SIGINT goes to a handler that sets a flag the simulator polls, and then passes the signal on to
// the handler that was there before (Python's), so that the main thread also sees
// KeyboardInterrupt. The handler is installed by the first long call and put back by the last one
// to end. While a call on the main thread runs, that call raises KeyboardInterrupt itself and the
// signal is not passed on (it would be raised twice).
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <thread>

namespace subsim_py {

// The thread the module was imported on (set once, at import).
std::thread::id& main_thread_id();

// Watches SIGINT for its lifetime (see above).
class SigintGuard {
 public:
  SigintGuard();
  ~SigintGuard();
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;
  static bool tripped();

 private:
  bool main_;
};

// What the simulator polls (SimSettings::interrupted).
std::function<bool()> interrupt_poll();

// Runs fn with the GIL released and Ctrl-C watched.
template <typename F>
auto long_call(F&& fn) {
  SigintGuard guard;
  pybind11::gil_scoped_release release;
  return fn();
}

}  // namespace subsim_py
