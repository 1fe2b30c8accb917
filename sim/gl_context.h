// An off-screen OpenGL context for MuJoCo's renderer. Backends are chosen at run time; a requested
// backend that cannot start is an error, never a silent fallback to another one.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffd::sim {

class RendererError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GlContext {
 public:
  virtual ~GlContext() = default;

  // Backends compiled into this build, in order of preference: "osmesa" (CPU), "egl" (GPU, or
  // Mesa's surfaceless platform where there is no GPU).
  static std::vector<std::string> CompiledBackends();
  // Creates a context and makes it current on the calling thread. Throws RendererError naming the
  // backend and why it failed; an unknown name lists the valid ones.
  static std::unique_ptr<GlContext> Create(const std::string& backend);

  virtual std::string backend() const = 0;   // "osmesa" or "egl"
  virtual std::string platform() const = 0;  // e.g. "surfaceless", "device 0"
  virtual void MakeCurrent() = 0;
  virtual void* GetProcAddress(const char* name) const = 0;

  // GL_RENDERER / GL_VERSION of the current context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string GlString(unsigned int name) const;
  std::string Renderer() const;
  std::string Version() const;
};

#ifdef FFDTB_HAVE_OSMESA
std::unique_ptr<GlContext> CreateOsmesaContext();
#endif
#ifdef FFDTB_HAVE_EGL
std::unique_ptr<GlContext> CreateEglContext();
#endif

}  // namespace ffd::sim
