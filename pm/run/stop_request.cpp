#include "stop_request.hpp"

#include <atomic>
#include <csignal>
#include <string>

#include "pm/errors.hpp"

namespace pm {
namespace {

// Written by the signal handler: lock-free atomics are async-signal-safe.
std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  g_requested.store(true);
}

} // namespace

namespace {
void set_stop_mask(int how) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigprocmask(how, &set, nullptr);
}
} // namespace

void defer_stop_signals() {
  set_stop_mask(SIG_BLOCK);
}

void release_stop_signals() {
  set_stop_mask(SIG_UNBLOCK);
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND; // the second signal takes the default action: stop at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  release_stop_signals();
}

bool stop_requested() {
  return g_requested.load(std::memory_order_relaxed);
}

int stop_signal() {
  return g_signal.load();
}

void request_stop() {
  g_requested.store(true);
}

void throw_if_stopped_before_start() {
  if (stop_requested())
    throw StoppedError("stopped on request (signal " + std::to_string(stop_signal()) +
                       ") while the model was built, before the run began; nothing was written");
}

void clear_stop_request() {
  g_requested.store(false);
  g_signal.store(0);
}

} // namespace pm
