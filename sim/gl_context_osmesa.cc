// OSMesa: Mesa's software rasteriser (llvmpipe) rendering into memory. Needs no display and no GPU.
//
// libOSMesa is loaded at run time (RTLD_GLOBAL), not linked: MuJoCo 2.2.2's GL loader takes the
// first of eglGetProcAddress, OSMesaGetProcAddress, glXGetProcAddressARB visible in the process,
// so a binary linked against libEGL could never render through OSMesa. Consequence: one backend per
// process, and a machine without libOSMesa still runs the EGL backend.
#include <dlfcn.h>

#include <vector>

#include "sim/gl_context.h"

namespace ffd::sim {
namespace {

// From GL/osmesa.h and GL/gl.h (values fixed by the OSMesa and OpenGL ABIs).
constexpr int kOsmesaFormat = 0x22, kOsmesaDepthBits = 0x30, kOsmesaStencilBits = 0x31;
constexpr int kOsmesaProfile = 0x33, kOsmesaCompatProfile = 0x35;
constexpr int kGlRgba = 0x1908, kGlUnsignedByte = 0x1401;
// MuJoCo renders into its own framebuffer object; this default buffer only has to exist.
constexpr int kDefaultBufferSize = 16;

using CreateContextAttribsFn = void* (*)(const int*, void*);
using DestroyContextFn = void (*)(void*);
using MakeCurrentFn = unsigned char (*)(void*, void*, unsigned int, int, int);
using GetProcAddressFn = void* (*)(const char*);

class OsmesaContext : public GlContext {
 public:
  OsmesaContext() : buffer_(kDefaultBufferSize * kDefaultBufferSize * 4) {
    library_ = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_GLOBAL);
    if (!library_) library_ = dlopen("libOSMesa.so", RTLD_NOW | RTLD_GLOBAL);
    if (!library_) {
      throw RendererError(
          "renderer backend 'osmesa' failed: cannot load libOSMesa.so.8 (Debian package "
          "libosmesa6)");
    }
    auto create =
        reinterpret_cast<CreateContextAttribsFn>(dlsym(library_, "OSMesaCreateContextAttribs"));
    destroy_ = reinterpret_cast<DestroyContextFn>(dlsym(library_, "OSMesaDestroyContext"));
    make_current_ = reinterpret_cast<MakeCurrentFn>(dlsym(library_, "OSMesaMakeCurrent"));
    get_proc_address_ = reinterpret_cast<GetProcAddressFn>(dlsym(library_, "OSMesaGetProcAddress"));
    if (!create || !destroy_ || !make_current_ || !get_proc_address_) {
      throw RendererError(
          "renderer backend 'osmesa' failed: libOSMesa lacks OSMesaCreateContextAttribs (Mesa >= "
          "12 needed)");
    }
    const int attribs[] = {
        kOsmesaFormat,        kGlRgba, kOsmesaDepthBits, 24, kOsmesaStencilBits, 8, kOsmesaProfile,
        kOsmesaCompatProfile, 0};
    context_ = create(attribs, nullptr);
    if (!context_)
      throw RendererError(
          "renderer backend 'osmesa' failed: OSMesaCreateContextAttribs returned null");
    MakeCurrent();
  }
  ~OsmesaContext() override {
    if (context_) destroy_(context_);
    // The library stays loaded: MuJoCo keeps the function pointers it resolved through it.
  }
  std::string backend() const override { return "osmesa"; }
  std::string platform() const override { return "offscreen"; }
  void MakeCurrent() override {
    if (!make_current_(context_, buffer_.data(), kGlUnsignedByte, kDefaultBufferSize,
                       kDefaultBufferSize)) {
      throw RendererError("renderer backend 'osmesa' failed: OSMesaMakeCurrent");
    }
  }
  void* GetProcAddress(const char* name) const override { return get_proc_address_(name); }

 private:
  void* library_ = nullptr;
  void* context_ = nullptr;
  DestroyContextFn destroy_ = nullptr;
  MakeCurrentFn make_current_ = nullptr;
  GetProcAddressFn get_proc_address_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> CreateOsmesaContext() { return std::make_unique<OsmesaContext>(); }

}  // namespace ffd::sim
