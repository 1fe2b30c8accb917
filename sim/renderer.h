// Off-screen rendering of a WorldState through MuJoCo's renderer: RGB, metric depth and per-pixel
// geom / body ids, from cameras defined in the model or free cameras (external views for videos).
// A Renderer owns a GL context that is current on the thread that created it: one per thread.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>

#include "sim/frame.h"
#include "sim/gl_context.h"
#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::sim {

struct RendererOptions {
  std::string backend = "osmesa";  // see GlContext::CompiledBackends()
  int width = 320;                 // px
  int height = 256;                // px
  int multisamples = 0;            // MSAA samples; 0 keeps segmentation ids exact and llvmpipe fast
  bool shadows = true;             // lights with castshadow cast them; a priced option on llvmpipe
  bool reflections = false;        // reflective materials
  int extra_geoms = 500;           // room in the visual scene beyond the model's geoms (decor)
  // Depth sensor range (m along the optical axis): farther pixels read 0, as a RealSense does.
  // It also keeps the skybox, which MuJoCo draws as a finite surface, out of the depth image.
  double max_depth = 20;
  // Read depth through mjr_readPixels' float conversion instead of the packed 24-bit buffer: the
  // same values, slower; kept to cross-check the fast path (ffdtb bench render does).
  bool float_depth_readback = false;
};

// Where to look from: a camera of the model, or a free camera orbiting a point.
struct CameraSpec {
  std::string name;                                  // model camera name; empty for a free camera
  Eigen::Vector3d lookat = Eigen::Vector3d::Zero();  // free camera: m
  double distance = 2;                               // free camera: m
  double azimuth_deg = 90;                           // free camera
  double elevation_deg = -20;                        // free camera
  static CameraSpec Named(const std::string& name);
  static CameraSpec Free(const Eigen::Vector3d& lookat, double distance, double azimuth_deg,
                         double elevation_deg);
};

class Renderer {
 public:
  Renderer(const WorldModel& model, const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders the requested channels (a mask of Channel values) of `state` as seen by `camera`.
  Frame Render(const WorldState& state, const CameraSpec& camera,
               unsigned channels = kRgb | kDepth);
  // Same, reusing `frame`'s buffers (no allocation per frame in the episode loop).
  void Render(const WorldState& state, const CameraSpec& camera, unsigned channels, Frame* frame);

  // Shows or hides MJCF geom group `group` (0..5) in later renders (MuJoCo's mjvOption.geomgroup;
  // groups 0-2 are visible by default). Throws RendererError for a group out of range.
  void SetGeomGroupVisible(int group, bool visible);

  const std::string& backend() const;
  std::string platform() const;
  const std::string& gl_renderer() const;  // GL_RENDERER of the context in use
  const std::string& gl_version() const;
  const RendererOptions& options() const { return options_; }

 private:
  struct Impl;
  RendererOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ffd::sim
