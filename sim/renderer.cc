#include "sim/renderer.h"

#include <cmath>
#include <cstring>
#include <mutex>

#include "sim/mujoco_errors.h"

namespace ffd::sim {
namespace {

// OpenGL enums for the packed depth readback (values fixed by the OpenGL ABI).
constexpr unsigned kGlReadFramebuffer = 0x8CA8, kGlDepthStencil = 0x84F9,
                   kGlUnsignedInt248 = 0x84FA;
using ReadPixelsFn = void (*)(int, int, int, int, unsigned, unsigned, void*);
using BindFramebufferFn = void (*)(unsigned, unsigned);

// Mesa 22.3's llvmpipe (Debian 12) walks the scenes of every context of the process when one
// context maps a resource (llvmpipe_flush_resource), without those scenes' locks (Mesa 25.0 takes
// them): two episode threads rendering at once segfaulted in lp_scene_is_resource_referenced, the
// gate's exit 139. So GL work on a software renderer takes turns across the process; a GPU
// driver's contexts do not need to.
std::unique_lock<std::mutex> GlTurn(bool software) {
  static std::mutex software_gl;
  return software ? std::unique_lock<std::mutex>(software_gl) : std::unique_lock<std::mutex>();
}

bool IsSoftwareRenderer(const std::string& gl_renderer) {
  return gl_renderer.find("llvmpipe") != std::string::npos ||
         gl_renderer.find("softpipe") != std::string::npos;
}

}  // namespace

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Eigen::Vector2d Intrinsics::Project(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Intrinsics Intrinsics::FromFovy(double fovy_deg, int width, int height) {
  Intrinsics in;
  in.width = width;
  in.height = height;
  in.fy = 0.5 * height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  in.fx = in.fy;
  in.cx = 0.5 * width;
  in.cy = 0.5 * height;
  return in;
}

CameraSpec CameraSpec::Named(const std::string& name) {
  CameraSpec spec;
  spec.name = name;
  return spec;
}

CameraSpec CameraSpec::Free(const Eigen::Vector3d& lookat, double distance, double azimuth_deg,
                            double elevation_deg) {
  CameraSpec spec;
  spec.lookat = lookat;
  spec.distance = distance;
  spec.azimuth_deg = azimuth_deg;
  spec.elevation_deg = elevation_deg;
  return spec;
}

struct Renderer::Impl {
  WorldModel model;
  std::unique_ptr<GlContext> gl;
  std::string backend, gl_renderer, gl_version;
  mjvScene scene;
  mjrContext context;
  mjvOption option;
  std::vector<std::uint8_t> rgb_raw, seg_raw;  // bottom-up, as GL reads them
  std::vector<float> depth_raw;
  std::vector<std::uint32_t> depth_packed;  // 24-bit depth << 8 | stencil, bottom-up
  std::vector<std::int32_t> segid_to_geom;
  // Depth is read as the buffer stores it (24-bit integers) rather than through mjr_readPixels'
  // float conversion, which on NVIDIA costs more than the render itself (docs/benchmarks.md).
  ReadPixelsFn read_pixels = nullptr;
  BindFramebufferFn bind_framebuffer = nullptr;
  bool software = true;  // GL work takes turns with the process's other contexts (GlTurn)

  explicit Impl(const WorldModel& m) : model(m) {}
  // The GL teardown takes its turn here, so a renderer whose constructor threw frees its context
  // in turn too; the context itself is destroyed inside the turn, not after with the members.
  ~Impl() {
    const std::unique_lock<std::mutex> turn = GlTurn(software);
    if (gl) {
      try {
        gl->MakeCurrent();
        mjr_freeContext(&context);
      } catch (const std::exception&) {
        // The context is already gone; its GL objects went with it.
      }
      gl.reset();
    }
    mjv_freeScene(&scene);
  }
};

Renderer::Renderer(const WorldModel& model, const RendererOptions& options)
    : options_(options), impl_(std::make_unique<Impl>(model)) {
  if (options.width <= 0 || options.height <= 0 || options.width > 8192 || options.height > 8192) {
    throw RendererError("renderer size must be within 1..8192 px, got " +
                        std::to_string(options.width) + "x" + std::to_string(options.height));
  }
  if (!(options.max_depth > 0)) {
    throw RendererError("renderer max_depth must be > 0 m, got " +
                        std::to_string(options.max_depth));
  }
  InstallMujocoHandlers();
  mjv_defaultScene(&impl_->scene);
  mjr_defaultContext(&impl_->context);
  mjv_defaultOption(&impl_->option);
  // Whether the renderer is software is known only once its context exists: creation takes a turn.
  const std::unique_lock<std::mutex> turn = GlTurn(true);
  impl_->gl = GlContext::Create(options.backend);
  impl_->backend = impl_->gl->backend();
  impl_->gl_renderer = impl_->gl->Renderer();
  impl_->gl_version = impl_->gl->Version();
  impl_->software = IsSoftwareRenderer(impl_->gl_renderer);

  // The off-screen buffer's size and multisampling are render settings, not part of the world:
  // a shallow copy of the model carries ours into mjr_makeContext.
  mjModel sized = *model.mj();
  sized.vis.global.offwidth = options.width;
  sized.vis.global.offheight = options.height;
  sized.vis.quality.offsamples = options.multisamples;
  mjv_makeScene(model.mj(), &impl_->scene, model.mj()->ngeom + options.extra_geoms);
  mjr_makeContext(&sized, &impl_->context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->context);
  if (impl_->context.currentBuffer != mjFB_OFFSCREEN) {
    throw RendererError("renderer backend '" + impl_->backend + "' (" + impl_->gl_renderer +
                        ") has no off-screen framebuffer");
  }
  impl_->scene.flags[mjRND_SHADOW] = options.shadows;
  impl_->scene.flags[mjRND_REFLECTION] = options.reflections;
  const size_t pixels = static_cast<size_t>(options.width) * options.height;
  impl_->rgb_raw.resize(3 * pixels);
  impl_->seg_raw.resize(3 * pixels);
  impl_->depth_raw.resize(pixels);
  impl_->depth_packed.resize(pixels);
  impl_->read_pixels = reinterpret_cast<ReadPixelsFn>(impl_->gl->GetProcAddress("glReadPixels"));
  impl_->bind_framebuffer =
      reinterpret_cast<BindFramebufferFn>(impl_->gl->GetProcAddress("glBindFramebuffer"));
}

Renderer::~Renderer() = default;

void Renderer::SetGeomGroupVisible(int group, bool visible) {
  if (group < 0 || group >= mjNGROUP) {
    throw RendererError("geom group must be within 0.." + std::to_string(mjNGROUP - 1) + ", got " +
                        std::to_string(group));
  }
  impl_->option.geomgroup[group] = visible ? 1 : 0;
}

const std::string& Renderer::backend() const { return impl_->backend; }
std::string Renderer::platform() const { return impl_->gl->platform(); }
const std::string& Renderer::gl_renderer() const { return impl_->gl_renderer; }
const std::string& Renderer::gl_version() const { return impl_->gl_version; }

Frame Renderer::Render(const WorldState& state, const CameraSpec& camera, unsigned channels) {
  Frame frame;
  Render(state, camera, channels, &frame);
  return frame;
}

void Renderer::Render(const WorldState& state, const CameraSpec& camera, unsigned channels,
                      Frame* frame) {
  Impl& im = *impl_;
  if (state.model().mj() != im.model.mj()) {
    throw RendererError("Renderer::Render: the state belongs to another model than " +
                        im.model.source());
  }
  const int w = options_.width, h = options_.height;
  const size_t pixels = static_cast<size_t>(w) * h;

  mjvCamera cam;
  mjv_defaultCamera(&cam);
  if (!camera.name.empty()) {
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = im.model.CameraId(camera.name);
  } else {
    cam.type = mjCAMERA_FREE;
    for (int i = 0; i < 3; ++i) cam.lookat[i] = camera.lookat[i];
    cam.distance = camera.distance;
    cam.azimuth = camera.azimuth_deg;
    cam.elevation = camera.elevation_deg;
  }
  // mjv_updateScene takes mjData* but only reads it here.
  mjv_updateScene(state.mj_model(), const_cast<mjData*>(state.mj_data()), &im.option, nullptr, &cam,
                  mjCAT_ALL, &im.scene);
  const mjrRect viewport = {0, 0, w, h};

  // Camera pose and intrinsics from the GL camera MuJoCo just set up, so model and free cameras
  // follow one path. MuJoCo keeps two stereo eyes ipd apart and renders mono from their average.
  // OpenCV axes: x = forward x up (right), y = -up (down), z = forward.
  const mjvGLCamera gl_cam = mjv_averageCamera(&im.scene.camera[0], &im.scene.camera[1]);
  const Eigen::Vector3d forward(gl_cam.forward[0], gl_cam.forward[1], gl_cam.forward[2]);
  const Eigen::Vector3d up(gl_cam.up[0], gl_cam.up[1], gl_cam.up[2]);
  Eigen::Matrix3d R;
  R.col(0) = forward.cross(up).normalized();
  R.col(1) = -up.normalized();
  R.col(2) = forward.normalized();
  frame->T_world_camera = Eigen::Isometry3d::Identity();
  frame->T_world_camera.linear() = R;
  frame->T_world_camera.translation() =
      Eigen::Vector3d(gl_cam.pos[0], gl_cam.pos[1], gl_cam.pos[2]);
  const double znear = gl_cam.frustum_near, zfar = gl_cam.frustum_far;
  const double half_height = 0.5 * (gl_cam.frustum_top - gl_cam.frustum_bottom);
  Intrinsics& in = frame->intrinsics;
  in.width = w;
  in.height = h;
  in.fy = 0.5 * h * znear / half_height;
  in.fx = in.fy;
  in.cx = 0.5 * w + gl_cam.frustum_center * in.fx / znear;
  in.cy = h * gl_cam.frustum_top / (gl_cam.frustum_top - gl_cam.frustum_bottom);
  frame->time = state.time();

  const bool want_rgb = channels & kRgb, want_depth = channels & kDepth,
             want_seg = channels & kSegmentation;
  frame->rgb.resize(want_rgb ? 3 * pixels : 0);
  frame->depth.resize(want_depth ? pixels : 0);
  frame->geom_id.resize(want_seg ? pixels : 0);
  frame->body_id.resize(want_seg ? pixels : 0);

  // Without multisampling the off-screen FBO holds the depth directly and can be read packed.
  const bool packed_depth = want_depth && options_.multisamples == 0 &&
                            !options_.float_depth_readback && im.read_pixels && im.bind_framebuffer;
  std::unique_lock<std::mutex> turn = GlTurn(im.software);
  im.gl->MakeCurrent();
  if (want_rgb || want_depth) {
    mjr_render(viewport, &im.scene, &im.context);
    mjr_readPixels(want_rgb ? im.rgb_raw.data() : nullptr,
                   want_depth && !packed_depth ? im.depth_raw.data() : nullptr, viewport,
                   &im.context);
    if (packed_depth) {
      im.bind_framebuffer(kGlReadFramebuffer, im.context.offFBO);
      im.read_pixels(0, 0, w, h, kGlDepthStencil, kGlUnsignedInt248, im.depth_packed.data());
    }
  }
  if (want_seg) {
    im.scene.flags[mjRND_SEGMENT] = 1;
    im.scene.flags[mjRND_IDCOLOR] = 1;
    mjr_render(viewport, &im.scene, &im.context);
    mjr_readPixels(im.seg_raw.data(), nullptr, viewport, &im.context);
    im.scene.flags[mjRND_SEGMENT] = 0;
    im.scene.flags[mjRND_IDCOLOR] = 0;
  }
  if (turn) turn.unlock();  // the rest works on the CPU copies
  if (want_seg) {
    // segid + 1 is packed in the colour; map it to the geom it came from.
    im.segid_to_geom.assign(im.scene.ngeom + 1, -1);
    for (int i = 0; i < im.scene.ngeom; ++i) {
      const mjvGeom& g = im.scene.geoms[i];
      if (g.objtype == mjOBJ_GEOM && g.segid >= 0 && g.segid < im.scene.ngeom)
        im.segid_to_geom[g.segid] = g.objid;
    }
  }

  // GL reads bottom-up: flip once, here (ARCHITECTURE.md).
  const mjModel* m = state.mj_model();
  for (int row = 0; row < h; ++row) {
    const size_t src = static_cast<size_t>(h - 1 - row) * w, dst = static_cast<size_t>(row) * w;
    if (want_rgb) {
      std::memcpy(&frame->rgb[3 * dst], &im.rgb_raw[3 * src], 3 * static_cast<size_t>(w));
    }
    if (want_depth) {
      for (int col = 0; col < w; ++col) {
        // Perspective depth buffer in [0, 1] to metres along the optical axis.
        const double d = packed_depth ? (im.depth_packed[src + col] >> 8) * (1.0 / 16777215.0)
                                      : im.depth_raw[src + col];
        const double z = znear * zfar / (zfar - d * (zfar - znear));
        frame->depth[dst + col] = z > options_.max_depth ? 0.0f : static_cast<float>(z);
      }
    }
    if (want_seg) {
      for (int col = 0; col < w; ++col) {
        const std::uint8_t* c = &im.seg_raw[3 * (src + col)];
        const int segid = (c[0] | (c[1] << 8) | (c[2] << 16)) - 1;
        const int geom = (segid >= 0 && segid < static_cast<int>(im.segid_to_geom.size()))
                             ? im.segid_to_geom[segid]
                             : -1;
        frame->geom_id[dst + col] = geom;
        frame->body_id[dst + col] = geom >= 0 ? m->geom_bodyid[geom] : -1;
      }
    }
  }
}

}  // namespace ffd::sim
