// OSMesa backend: software rendering into a client buffer; MuJoCo then renders into its own
// offscreen framebuffer object, so the client buffer only has to exist.
#include <GL/osmesa.h>

#include <vector>

#include "common/error.h"
#include "render/gl_context.h"

namespace phrisim::detail {
namespace {

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext(int width, int height) {
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!ctx_) throw RunError("video.backend osmesa: OSMesaCreateContextExt failed");
    buffer_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      OSMesaDestroyContext(ctx_);
      throw RunError("video.backend osmesa: OSMesaMakeCurrent failed for " + std::to_string(width) +
                     "x" + std::to_string(height));
    }
  }
  ~OsmesaContext() override {
    if (OSMesaGetCurrentContext() == ctx_) {
      OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    }
    OSMesaDestroyContext(ctx_);
  }
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;
  const char* backend() const override { return "osmesa"; }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;  // RGBA, w x h: the context's default framebuffer
};

}  // namespace

std::unique_ptr<GlContext> make_osmesa_context(int width, int height) {
  return std::make_unique<OsmesaContext>(width, height);
}

}  // namespace phrisim::detail
