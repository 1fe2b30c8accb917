#include "sim/gl_context.h"

namespace ffd::sim {
namespace {
constexpr unsigned int kGlRenderer = 0x1F01;
constexpr unsigned int kGlVersion = 0x1F02;
}  // namespace

std::vector<std::string> GlContext::CompiledBackends() {
  std::vector<std::string> names;
#ifdef FFDTB_HAVE_OSMESA
  names.push_back("osmesa");
#endif
#ifdef FFDTB_HAVE_EGL
  names.push_back("egl");
#endif
  return names;
}

std::unique_ptr<GlContext> GlContext::Create(const std::string& backend) {
#ifdef FFDTB_HAVE_OSMESA
  if (backend == "osmesa") return CreateOsmesaContext();
#endif
#ifdef FFDTB_HAVE_EGL
  if (backend == "egl") return CreateEglContext();
#endif
  std::string valid;
  for (const auto& name : CompiledBackends()) valid += (valid.empty() ? "" : ", ") + name;
  if (backend == "osmesa" || backend == "egl") {
    throw RendererError("renderer backend '" + backend +
                        "' was not compiled into this build; available: " + valid);
  }
  throw RendererError("unknown renderer backend '" + backend + "'; valid backends: " + valid);
}

std::string GlContext::GlString(unsigned int name) const {
  using GetStringFn = const unsigned char* (*)(unsigned int);
  auto get_string = reinterpret_cast<GetStringFn>(GetProcAddress("glGetString"));
  if (!get_string) return "unknown";
  const unsigned char* value = get_string(name);
  return value ? reinterpret_cast<const char*>(value) : "unknown";
}

std::string GlContext::Renderer() const { return GlString(kGlRenderer); }
std::string GlContext::Version() const { return GlString(kGlVersion); }

}  // namespace ffd::sim
