// EGL backend (surfaceless, or a pbuffer where surfaceless contexts are missing), for systems
// whose Mesa no longer ships OSMesa. libEGL is loaded here with dlopen and only when this
// backend is chosen; RTLD_GLOBAL makes eglGetProcAddress visible to MuJoCo's GL loader, which
// looks for it in the global symbol table before OSMesa's.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstring>
#include <sstream>

#include "common/error.h"
#include "render/gl_context.h"

namespace phrisim::detail {
namespace {

std::string hex(EGLint code) {
  std::ostringstream s;
  s << "0x" << std::hex << code;
  return s.str();
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + n, name)) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// The entry points used, resolved from the dlopen'ed library.
struct EglApi {
  void* lib = nullptr;
  PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
  PFNEGLGETERRORPROC GetError = nullptr;
  PFNEGLGETDISPLAYPROC GetDisplay = nullptr;
  PFNEGLINITIALIZEPROC Initialize = nullptr;
  PFNEGLQUERYSTRINGPROC QueryString = nullptr;
  PFNEGLBINDAPIPROC BindAPI = nullptr;
  PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
  PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
  PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
  PFNEGLCREATEPBUFFERSURFACEPROC CreatePbufferSurface = nullptr;
  PFNEGLDESTROYSURFACEPROC DestroySurface = nullptr;
  PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
  PFNEGLRELEASETHREADPROC ReleaseThread = nullptr;
};

template <class F>
void resolve_egl(void* lib, F& f, const char* name) {
  f = reinterpret_cast<F>(dlsym(lib, name));
  if (!f) throw RunError(std::string("video.backend egl: libEGL.so.1 has no ") + name);
}

EglApi load_egl() {
  EglApi api;
  // Never unloaded: MuJoCo keeps the function pointers it resolved through it.
  api.lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_GLOBAL | RTLD_NODELETE);
  if (!api.lib) {
    const char* why = dlerror();
    throw RunError(std::string("video.backend egl: cannot load libEGL.so.1: ") +
                   (why ? why : "unknown reason"));
  }
  resolve_egl(api.lib, api.GetProcAddress, "eglGetProcAddress");
  resolve_egl(api.lib, api.GetError, "eglGetError");
  resolve_egl(api.lib, api.GetDisplay, "eglGetDisplay");
  resolve_egl(api.lib, api.Initialize, "eglInitialize");
  resolve_egl(api.lib, api.QueryString, "eglQueryString");
  resolve_egl(api.lib, api.BindAPI, "eglBindAPI");
  resolve_egl(api.lib, api.ChooseConfig, "eglChooseConfig");
  resolve_egl(api.lib, api.CreateContext, "eglCreateContext");
  resolve_egl(api.lib, api.DestroyContext, "eglDestroyContext");
  resolve_egl(api.lib, api.CreatePbufferSurface, "eglCreatePbufferSurface");
  resolve_egl(api.lib, api.DestroySurface, "eglDestroySurface");
  resolve_egl(api.lib, api.MakeCurrent, "eglMakeCurrent");
  resolve_egl(api.lib, api.ReleaseThread, "eglReleaseThread");
  return api;
}

// A display that needs no window system: Mesa's surfaceless platform, else the first EGL
// device (headless GPU drivers), else the default display.
EGLDisplay open_display(const EglApi& api) {
  const char* client = api.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      api.GetProcAddress("eglGetPlatformDisplayEXT"));
  EGLint major = 0, minor = 0;
  if (get_platform_display && has_extension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY && api.Initialize(d, &major, &minor)) return d;
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(api.GetProcAddress("eglQueryDevicesEXT"));
  if (get_platform_display && query_devices && has_extension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[8];
    EGLint count = 0;
    if (query_devices(8, devices, &count) && count > 0) {
      EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
      if (d != EGL_NO_DISPLAY && api.Initialize(d, &major, &minor)) return d;
    }
  }
  EGLDisplay d = api.GetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY && api.Initialize(d, &major, &minor)) return d;
  throw RunError("video.backend egl: no EGL display could be initialised (error " +
                 hex(api.GetError()) + ")");
}

class EglContext final : public GlContext {
 public:
  EglContext() : api_(load_egl()) {
    display_ = open_display(api_);
    if (!api_.BindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API)");
    const char* ext = api_.QueryString(display_, EGL_EXTENSIONS);
    const bool surfaceless = has_extension(ext, "EGL_KHR_surfaceless_context");
    const EGLint attribs[] = {EGL_RED_SIZE,
                              8,
                              EGL_GREEN_SIZE,
                              8,
                              EGL_BLUE_SIZE,
                              8,
                              EGL_ALPHA_SIZE,
                              8,
                              EGL_DEPTH_SIZE,
                              24,
                              EGL_STENCIL_SIZE,
                              8,
                              EGL_SURFACE_TYPE,
                              EGL_PBUFFER_BIT,
                              EGL_RENDERABLE_TYPE,
                              EGL_OPENGL_BIT,
                              EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!api_.ChooseConfig(display_, attribs, &config, 1, &count) || count < 1) {
      // MuJoCo draws into its own framebuffer object, so a context without a config will do.
      if (!surfaceless || !has_extension(ext, "EGL_KHR_no_config_context")) {
        fail("eglChooseConfig (no pbuffer-capable OpenGL config)");
      }
      config = EGL_NO_CONFIG_KHR;
    }
    context_ = api_.CreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) fail("eglCreateContext");
    if (!surfaceless) {
      const EGLint pbuffer[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
      surface_ = api_.CreatePbufferSurface(display_, config, pbuffer);
      if (surface_ == EGL_NO_SURFACE) fail("eglCreatePbufferSurface");
    }
    if (!api_.MakeCurrent(display_, surface_, surface_, context_)) fail("eglMakeCurrent");
  }
  ~EglContext() override { release(); }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  const char* backend() const override { return "egl"; }

 private:
  [[noreturn]] void fail(const char* what) {
    const EGLint code = api_.GetError();
    release();
    throw RunError(std::string("video.backend egl: ") + what + " failed (error " + hex(code) + ")");
  }
  // The display is not terminated: it is shared by every context of the process.
  void release() {
    api_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != EGL_NO_SURFACE) api_.DestroySurface(display_, surface_);
    if (context_ != EGL_NO_CONTEXT) api_.DestroyContext(display_, context_);
    surface_ = EGL_NO_SURFACE;
    context_ = EGL_NO_CONTEXT;
    api_.ReleaseThread();
  }

  EglApi api_;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
};

}  // namespace

std::unique_ptr<GlContext> make_egl_context() { return std::make_unique<EglContext>(); }

}  // namespace phrisim::detail
