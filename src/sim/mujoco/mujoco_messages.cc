#include "sim/mujoco/mujoco_messages.h"

#include <mujoco/mujoco.h>

#include <cstdio>
#include <mutex>

namespace phrisim {

namespace {
// The collector of the MuJoCo call running on this thread (see the header for why).
thread_local MujocoMessages* tls_collector = nullptr;

void on_mujoco_warning(const char* msg) {
  if (tls_collector != nullptr) {
    tls_collector->add_warning(msg);
  } else {
    std::fprintf(stderr, "phrisim: MuJoCo warning: %s\n", msg);
  }
}

void on_mujoco_error(const char* msg) {
  std::string text = "MuJoCo error: ";
  text.append(msg);
  if (tls_collector != nullptr) tls_collector->add_warning(text.c_str());
  throw MujocoError(text);
}
}  // namespace

void MujocoMessages::add_warning(const char* msg) {
  if (warnings.size() < kMaxKept) {
    warnings.emplace_back(msg);
  } else {
    ++dropped;
  }
}

std::vector<std::string> MujocoMessages::all() const {
  std::vector<std::string> out = warnings;
  if (dropped > 0) {
    std::string note = std::to_string(dropped);
    note.append(" more MuJoCo warnings dropped");
    out.push_back(std::move(note));
  }
  return out;
}

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}

ScopedMujocoMessages::ScopedMujocoMessages(MujocoMessages& sink) : previous_(tls_collector) {
  tls_collector = &sink;
}

ScopedMujocoMessages::~ScopedMujocoMessages() { tls_collector = previous_; }

}  // namespace phrisim
