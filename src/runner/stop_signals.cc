#include "runner/stop_signals.h"

#include <unistd.h>

#include <cstdlib>
#include <stdexcept>

namespace phrisim {
namespace {

// A signal handler can only reach process-wide state: this flag is the one exception to the
// no-globals rule, owned by the single live StopSignals.
std::atomic<int> g_stop_signal{0};
std::atomic<bool> g_installed{false};
static_assert(std::atomic<int>::is_always_lock_free, "the handler needs a lock-free flag");

void say(const char* text, size_t n) {
  [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, text, n);
}

extern "C" void on_stop_signal(int sig) {
  int expected = 0;
  if (!g_stop_signal.compare_exchange_strong(expected, sig)) {
    static const char msg[] = "\nphrisim: second signal: exiting now\n";
    say(msg, sizeof msg - 1);
    ::_exit(128 + sig);
  }
  static const char msg[] =
      "\nphrisim: stopping the running point (send the signal again to exit at once)\n";
  say(msg, sizeof msg - 1);
}

}  // namespace

StopSignals::StopSignals() {
  if (g_installed.exchange(true)) throw std::logic_error("StopSignals: already installed");
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  g_installed = false;
}

const std::atomic<int>& StopSignals::flag() const { return g_stop_signal; }

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

}  // namespace phrisim
