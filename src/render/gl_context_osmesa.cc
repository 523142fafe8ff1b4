// OSMesa backend: software rendering into a client buffer; MuJoCo then renders into its own
// offscreen framebuffer object, so the client buffer only has to exist.
// libOSMesa is loaded with dlopen on the first video, not linked: it pulls in libLLVM, whose
// loading alone costs ~50 MB of peak RSS in every phrisim process, video or not. RTLD_GLOBAL
// makes OSMesaGetProcAddress and the gl* entry points visible to MuJoCo's GL loader, as linking
// did.
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "render/gl_context.h"

namespace phrisim::detail {
namespace {

// The entry points used, resolved from the dlopen'ed library.
struct OsmesaApi {
  decltype(&OSMesaCreateContextExt) CreateContextExt = nullptr;
  decltype(&OSMesaMakeCurrent) MakeCurrent = nullptr;
  decltype(&OSMesaDestroyContext) DestroyContext = nullptr;
  decltype(&OSMesaGetCurrentContext) GetCurrentContext = nullptr;
};

template <class F>
void resolve(void* lib, F& f, const char* name) {
  f = reinterpret_cast<F>(dlsym(lib, name));
  if (!f) throw RunError(std::string("video.backend osmesa: libOSMesa has no ") + name);
}

OsmesaApi load_osmesa() {
  // Never unloaded: MuJoCo keeps the function pointers it resolved through it.
  void* lib = nullptr;
  std::string why;
  for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
    lib = dlopen(name, RTLD_NOW | RTLD_GLOBAL | RTLD_NODELETE);
    if (lib) break;
    const char* e = dlerror();
    why += std::string(why.empty() ? "" : "; ") + (e ? e : name);
  }
  if (!lib)
    throw RunError("video.backend osmesa: cannot load libOSMesa (Debian: libosmesa6): " + why);
  OsmesaApi api;
  resolve(lib, api.CreateContextExt, "OSMesaCreateContextExt");
  resolve(lib, api.MakeCurrent, "OSMesaMakeCurrent");
  resolve(lib, api.DestroyContext, "OSMesaDestroyContext");
  resolve(lib, api.GetCurrentContext, "OSMesaGetCurrentContext");
  return api;
}

const OsmesaApi& osmesa() {
  static const OsmesaApi api = load_osmesa();  // thread-safe, once (retried if it threw)
  return api;
}

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext(int width, int height) : api_(osmesa()) {
    ctx_ = api_.CreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!ctx_) throw RunError("video.backend osmesa: OSMesaCreateContextExt failed");
    buffer_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
    if (!api_.MakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      api_.DestroyContext(ctx_);
      throw RunError("video.backend osmesa: OSMesaMakeCurrent failed for " + std::to_string(width) +
                     "x" + std::to_string(height));
    }
  }
  ~OsmesaContext() override {
    if (api_.GetCurrentContext() == ctx_) {
      api_.MakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    }
    api_.DestroyContext(ctx_);
  }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;
  const char* backend() const override { return "osmesa"; }

 private:
  const OsmesaApi& api_;
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;  // RGBA, w x h: the context's default framebuffer
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

}  // namespace phrisim::detail
