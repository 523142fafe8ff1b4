// Headless OpenGL contexts that MuJoCo's renderer (mjr_makeContext) accepts: OSMesa and EGL
// surfaceless/pbuffer, each library loaded with dlopen only when its backend is first used (so
// the OSMesa path never loads libEGL, and runs without a video load neither).
#pragma once
#include <memory>
#include <string>

namespace phrisim {

// A context current on the thread that made it; destroyed (and released) by the destructor.
class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual const char* backend() const = 0;  // "osmesa" | "egl"
};

// Makes a context for a `width` x `height` offscreen framebuffer and makes it current on the
// calling thread. `backend` is "osmesa" or "egl" (anything else: InputError). Throws RunError
// naming the backend when the library is missing or no context can be made, and when this
// process already rendered with the other backend (MuJoCo binds its GL function loader once per
// process, to whichever platform library it found first).
std::unique_ptr<GlContext> make_gl_context(const std::string& backend, int width, int height);

// The backend this process's MuJoCo GL loader is bound to: "" before the first context.
std::string gl_loader_backend();

namespace detail {
std::unique_ptr<GlContext> make_osmesa_context(int width, int height);
std::unique_ptr<GlContext> make_egl_context();
}  // namespace detail

}  // namespace phrisim
