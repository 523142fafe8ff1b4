// SIGINT/SIGTERM during `phrisim run`: the first signal asks the running point to stop (the
// step loop checks the flag each step, the point is written as "interrupted"), a second one
// exits at once with 128 + signal. Handlers (not a sigwait thread) so that the signal is caught
// whichever thread the kernel delivers it to (BLAS, OpenMP or writer threads included).
#pragma once
#include <atomic>
#include <csignal>

namespace phrisim {

class StopSignals {
 public:
  StopSignals();   // installs the handlers; at most one instance at a time
  ~StopSignals();  // restores the previous handlers
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // 0, or the signal (SIGINT/SIGTERM) that asked to stop. Pass it as RunOptions::stop.
  const std::atomic<int>& flag() const;
  int signal() const { return flag().load(); }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// "SIGINT", "SIGTERM" or "signal N".
const char* signal_name(int sig);

}  // namespace phrisim
