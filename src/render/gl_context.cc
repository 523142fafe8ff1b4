#include "render/gl_context.h"

#include <mutex>

#include "common/error.h"
#include "render/video_spec.h"

namespace phrisim {
namespace {

// MuJoCo's GL loader (mjGladLoadGL) resolves its function pointers once per process, through
// the first platform library it finds; this mirrors that process-wide fact so a second backend
// is refused with a reason instead of rendering through the wrong dispatch table.
struct LoaderBinding {
  std::mutex mutex;
  std::string backend;
};
LoaderBinding& loader_binding() {
  static LoaderBinding binding;
  return binding;
}

}  // namespace

std::string gl_loader_backend() {
  LoaderBinding& b = loader_binding();
  std::lock_guard lock(b.mutex);
  return b.backend;
}

std::unique_ptr<GlContext> make_gl_context(const std::string& backend, int width, int height) {
  throw_problems("video", check_backend(backend));
  LoaderBinding& b = loader_binding();
  std::lock_guard lock(b.mutex);
  if (!b.backend.empty() && b.backend != backend) {
    throw RunError("video.backend " + backend + ": this process already rendered with " +
                   b.backend + " and MuJoCo binds its OpenGL loader once per process");
  }
  std::unique_ptr<GlContext> ctx =
      backend == "osmesa" ? detail::make_osmesa_context(width, height) : detail::make_egl_context();
  b.backend = backend;
  return ctx;
}

}  // namespace phrisim
