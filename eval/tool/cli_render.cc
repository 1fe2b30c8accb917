// ffdtb render: one frame of a scene from each requested camera, as RGB, depth and segmentation
// PNGs.
#include <filesystem>
#include <iostream>

#include "eval/effects/image_io.h"
#include "eval/tool/cli.h"
#include "eval/tool/scene_arg.h"
#include "sim/renderer.h"
#include "sim/vehicle.h"

namespace ffd::eval {
namespace {

struct RenderArgs {
  std::string scene = "assets/scenes/demo.xml";
  std::uint64_t seed = 0;
  std::vector<std::string> cameras = {"overview", "onboard"};
  std::string backend = "osmesa";
  int width = 640, height = 512;
  std::string out = "out/render";
};

void RunRender(const RenderArgs& args) {
  const LoadedScene scene = LoadScene(args.scene, args.seed);
  const sim::WorldModel& model = scene.model;
  sim::WorldState state(model);
  if (model.HasBody("vehicle")) {
    sim::Vehicle::Find(model).SetHomePose(&state);
    PlaceAtFirstSpawn(scene, &state);
  }
  for (const auto& camera : args.cameras)
    model.CameraId(camera);  // fail before any file is written

  sim::RendererOptions options;
  options.backend = args.backend;
  options.width = args.width;
  options.height = args.height;
  sim::Renderer renderer(model, options);
  std::cout << "scene    " << model.source() << "\nbackend  " << renderer.backend() << " ("
            << renderer.platform() << "), GL_RENDERER " << renderer.gl_renderer() << "\n";
  for (const auto& camera : args.cameras) {
    const sim::Frame frame = renderer.Render(state, sim::CameraSpec::Named(camera),
                                             sim::kRgb | sim::kDepth | sim::kSegmentation);
    const std::string base = (std::filesystem::path(args.out) / camera).string();
    WriteImageAtomic(base + "_rgb.png", RgbToBgrMat(frame));
    WriteImageAtomic(base + "_depth.png", DepthToColorMat(frame));
    WriteImageAtomic(base + "_seg.png", SegmentationToColorMat(frame));
    std::cout << "wrote    " << base << "_{rgb,depth,seg}.png (" << frame.width() << "x"
              << frame.height() << ")\n";
  }
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render one frame of a scene (RGB, depth, segmentation) to PNG files");
  cmd->add_option("--scene", args->scene, SceneArgHelp())->capture_default_str();
  cmd->add_option("--seed", args->seed, "Scene seed when --scene names a scene type")
      ->capture_default_str();
  cmd->add_option("--camera", args->cameras, "Model camera(s) to render from")
      ->capture_default_str();
  cmd->add_option("--backend", args->backend,
                  "Renderer backend: osmesa (CPU) or egl (GPU or surfaceless)")
      ->capture_default_str();
  AddImageSizeOptions(cmd, &args->width, &args->height);
  cmd->add_option("--out", args->out,
                  "Output folder; writes CAMERA_rgb.png, CAMERA_depth.png, CAMERA_seg.png")
      ->capture_default_str();
  cmd->callback([args] { RunRender(*args); });
}

}  // namespace ffd::eval
