// EGL without a window: each GPU device (EGL_EXT_platform_device; Mesa's software device skipped)
// in turn, then Mesa's surfaceless platform (llvmpipe on machines without a GPU). Which one ran
// is reported in platform().
//
// libEGL is loaded at run time (RTLD_GLOBAL), not linked; see gl_context_osmesa.cc for why.
// No X11: this backend never opens a window, and the GPU box has no X headers.
#define EGL_NO_X11
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdio>
#include <string>

#include "sim/gl_context.h"

namespace ffd::sim {
namespace {

struct EglApi {
  decltype(&eglGetProcAddress) GetProcAddress = nullptr;
  decltype(&eglInitialize) Initialize = nullptr;
  decltype(&eglTerminate) Terminate = nullptr;
  decltype(&eglBindAPI) BindAPI = nullptr;
  decltype(&eglChooseConfig) ChooseConfig = nullptr;
  decltype(&eglCreateContext) CreateContext = nullptr;
  decltype(&eglDestroyContext) DestroyContext = nullptr;
  decltype(&eglMakeCurrent) MakeCurrent = nullptr;
  decltype(&eglGetError) GetError = nullptr;
  PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplay = nullptr;
  PFNEGLQUERYDEVICESEXTPROC QueryDevices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC QueryDeviceString = nullptr;
};

template <typename Fn>
void Load(void* library, const char* name, Fn* fn) {
  *fn = reinterpret_cast<Fn>(dlsym(library, name));
  if (!*fn) throw RendererError(std::string("renderer backend 'egl' failed: libEGL lacks ") + name);
}

class EglContext : public GlContext {
 public:
  EglContext() {
    void* library = dlopen("libEGL.so.1", RTLD_NOW | RTLD_GLOBAL);
    if (!library)
      throw RendererError(
          "renderer backend 'egl' failed: cannot load libEGL.so.1 (Debian package libegl1)");
    Load(library, "eglGetProcAddress", &api_.GetProcAddress);
    Load(library, "eglInitialize", &api_.Initialize);
    Load(library, "eglTerminate", &api_.Terminate);
    Load(library, "eglBindAPI", &api_.BindAPI);
    Load(library, "eglChooseConfig", &api_.ChooseConfig);
    Load(library, "eglCreateContext", &api_.CreateContext);
    Load(library, "eglDestroyContext", &api_.DestroyContext);
    Load(library, "eglMakeCurrent", &api_.MakeCurrent);
    Load(library, "eglGetError", &api_.GetError);
    api_.GetPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        api_.GetProcAddress("eglGetPlatformDisplayEXT"));
    api_.QueryDevices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(api_.GetProcAddress("eglQueryDevicesEXT"));
    api_.QueryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
        api_.GetProcAddress("eglQueryDeviceStringEXT"));
    if (!api_.GetPlatformDisplay) Fail("eglGetPlatformDisplayEXT is not available");

    std::string tried;
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (api_.QueryDevices && api_.QueryDevices(16, devices, &count)) {
      for (EGLint i = 0; i < count && context_ == EGL_NO_CONTEXT; ++i) {
        if (IsSoftwareDevice(devices[i])) continue;  // Mesa's llvmpipe: use surfaceless below
        TryDisplay(api_.GetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                   "device " + std::to_string(i), &tried);
      }
    }
    if (context_ == EGL_NO_CONTEXT) {
      TryDisplay(
          api_.GetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
          "surfaceless", &tried);
    }
    if (context_ == EGL_NO_CONTEXT) Fail("no EGL display gave an OpenGL context (" + tried + ")");
  }
  ~EglContext() override {
    // The display stays initialised: EGL hands every context on a platform the same display, and
    // terminating it would end the other renderers' contexts too.
    if (context_ != EGL_NO_CONTEXT) {
      api_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      api_.DestroyContext(display_, context_);
    }
  }
  std::string backend() const override { return "egl"; }
  std::string platform() const override { return platform_; }
  void MakeCurrent() override {
    if (!api_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      Fail("eglMakeCurrent without a surface: " + ErrorCode());
    }
  }
  void* GetProcAddress(const char* name) const override {
    return reinterpret_cast<void*>(api_.GetProcAddress(name));
  }

 private:
  [[noreturn]] void Fail(const std::string& why) const {
    throw RendererError("renderer backend 'egl' failed: " + why);
  }

  std::string ErrorCode() const {
    char code[16];
    std::snprintf(code, sizeof(code), "0x%04X", api_.GetError());
    return code;
  }

  bool IsSoftwareDevice(EGLDeviceEXT device) const {
    if (!api_.QueryDeviceString) return false;
    const char* extensions = api_.QueryDeviceString(device, EGL_EXTENSIONS);
    return extensions &&
           std::string(extensions).find("EGL_MESA_device_software") != std::string::npos;
  }

  // Initialises `display` and makes an OpenGL context current on it; on failure records why in
  // `tried`.
  void TryDisplay(EGLDisplay display, const std::string& name, std::string* tried) {
    auto fail = [&](const std::string& why) {
      *tried += (tried->empty() ? "" : "; ") + name + ": " + why;
    };
    if (display == EGL_NO_DISPLAY || !api_.Initialize(display, nullptr, nullptr))
      return fail("cannot initialise");
    if (!api_.BindAPI(EGL_OPENGL_API)) return fail("no desktop OpenGL");
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RED_SIZE,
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
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_NONE};
    EGLConfig config;
    EGLint num_configs = 0;
    if (!api_.ChooseConfig(display, config_attribs, &config, 1, &num_configs) || num_configs < 1) {
      return fail("no RGBA8/depth24/stencil8 config " + ErrorCode());
    }
    EGLContext context = api_.CreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) return fail("eglCreateContext " + ErrorCode());
    if (!api_.MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      api_.DestroyContext(display, context);
      return fail("no surfaceless contexts " + ErrorCode());
    }
    display_ = display;
    context_ = context;
    platform_ = name;
  }

  EglApi api_;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string platform_;
};

}  // namespace

std::unique_ptr<GlContext> CreateEglContext() { return std::make_unique<EglContext>(); }

}  // namespace ffd::sim
