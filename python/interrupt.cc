// SPDX-License-Identifier: BSD-3-Clause
// Ctrl-C in the Python module (python/interrupt.h).
#include "python/interrupt.h"

#include <atomic>
#include <csignal>
#include <mutex>

namespace subsim_py {
namespace {

std::atomic<bool> g_sigint{false};
std::atomic<int> g_main_calls{0};
struct sigaction g_previous {};
std::mutex g_guard_mu;
int g_guards = 0;

extern "C" void on_sigint(int sig) {
  g_sigint.store(true);
  const auto prev = g_previous.sa_handler;
  if (g_main_calls.load() == 0 && !(g_previous.sa_flags & SA_SIGINFO) && prev != SIG_DFL && prev != SIG_IGN &&
      prev != nullptr)
    prev(sig);
}

}  // namespace

std::thread::id& main_thread_id() {
  static std::thread::id id;
  return id;
}

SigintGuard::SigintGuard() : main_(std::this_thread::get_id() == main_thread_id()) {
  std::lock_guard<std::mutex> lk(g_guard_mu);
  if (main_) ++g_main_calls;
  if (g_guards++ == 0) {
    g_sigint.store(false);
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    if (sigaction(SIGINT, &sa, &g_previous) != 0) g_previous = {};
  }
}

SigintGuard::~SigintGuard() {
  std::lock_guard<std::mutex> lk(g_guard_mu);
  if (main_) --g_main_calls;
  if (--g_guards == 0) sigaction(SIGINT, &g_previous, nullptr);
}

bool SigintGuard::tripped() { return g_sigint.load(std::memory_order_relaxed); }

std::function<bool()> interrupt_poll() {
  return [] { return SigintGuard::tripped(); };
}

}  // namespace subsim_py
