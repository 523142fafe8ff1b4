// render_cart_frame BACKEND T OUT.png: renders the render tests' cart recording (1 m of travel
// over 1 s, the beacon scene) with BACKEND ("osmesa" or "egl") and writes its frame at time T
// as a PNG. A separate process because MuJoCo binds its GL loader to one backend per process.
// Exit status: 0 written, 77 BACKEND cannot make a context on this machine, 1 any other error.
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "cart_recording.h"
#include "common/error.h"
#include "render/gl_context.h"

int main(int argc, char** argv) {
  using namespace phrisim;
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s osmesa|egl T OUT.png\n", argv[0]);
    return 1;
  }
  mju_user_error = [](const char* msg) {
    std::fprintf(stderr, "MuJoCo error: %s\n", msg);
    std::exit(1);
  };
  const std::string backend = argv[1];
  VideoSpec spec = test::small_spec();
  spec.backend = backend;
  try {
    make_gl_context(backend, spec.width, spec.height);  // only to tell "not here" apart
  } catch (const RunError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 77;
  }
  try {
    test::record_cart({}, 1.0, spec, argv[3], std::stod(argv[2]));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_cart_frame: %s\n", e.what());
    return 1;
  }
  return 0;
}
