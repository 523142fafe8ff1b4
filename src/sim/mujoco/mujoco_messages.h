// MuJoCo's error and warning messages routed to the run that caused them.
//
// MuJoCo reports through two process-wide C function pointers (mju_user_error,
// mju_user_warning). Its defaults print, write MUJOCO_LOG.TXT into the working directory and,
// for errors, wait for Enter on stdin and exit: unusable in a batch. We install two stateless
// handlers once; each forwards to the collector of the calling thread, found through a
// thread_local pointer that a ScopedMujocoMessages sets for the duration of a MuJoCo call. A C
// function pointer cannot carry a context argument, so this thread_local is the only way to
// reach the right run without global state shared between runs (batches step one mjData per
// thread). Errors are turned into a MujocoError exception: MuJoCo expects an error handler not
// to return, and its C frames carry unwind tables (x86-64 ABI), so the exception reaches our
// caller, which discards the mjData it was using.
#pragma once
#include <string>
#include <vector>

#include "common/error.h"

namespace phrisim {

class MujocoError : public RunError {
 public:
  using RunError::RunError;
};

struct MujocoMessages {
  std::vector<std::string> warnings;  // at most kMaxKept, then a count
  long dropped = 0;                   // warnings beyond kMaxKept
  static constexpr size_t kMaxKept = 100;
  void add_warning(const char* msg);
  // Warnings and the count of dropped ones, for the log and the summary.
  std::vector<std::string> all() const;
};

// Installs phrisim's MuJoCo handlers (once per process; thread-safe). Every entry point of this
// library calls it before touching MuJoCo.
void install_mujoco_handlers();

// Routes this thread's MuJoCo messages to `sink` while alive; restores the previous collector.
class ScopedMujocoMessages {
 public:
  explicit ScopedMujocoMessages(MujocoMessages& sink);
  ~ScopedMujocoMessages();
  ScopedMujocoMessages(const ScopedMujocoMessages&) = delete;
  ScopedMujocoMessages& operator=(const ScopedMujocoMessages&) = delete;

 private:
  MujocoMessages* previous_;
};

}  // namespace phrisim
