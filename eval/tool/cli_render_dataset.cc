// ffdtb render-dataset: renders a COCO detection dataset from generated scenes (presets like the
// paper's D_t and D_h), with fruit-free base images and instance masks for scene synthesis.
// Layout of DIR: annotations.json (COCO) and spec.yaml, then by --format
//   coco:   images/NNNNNN.png, base/NNNNNN.png (the same view with the fruit hidden),
//           masks/NNNNNN.png (16-bit: value k = the image's k-th annotation), previews/ (boxes
//           drawn) with --previews;
//   packed: data.safetensors (FFD's packed training format: images, non-ignored boxes, instance
//           maps) and base.safetensors (the fruit-free views), which ffdtb train reads directly.
// Written under DIR.partial and renamed when complete. Without OpenCV only packed is built.
#ifdef FFDTB_HAVE_OPENCV
#include <opencv2/imgproc.hpp>
#endif

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "eval/tool/cli.h"
#ifdef FFDTB_HAVE_OPENCV
#include "eval/effects/image_io.h"
#include "eval/effects/sensor_effects.h"
#endif
#include "common/file_io.h"
#include "common/machine_info.h"
#include "eval/tool/packed_dataset.h"
#include "scenes/coco.h"
#include "scenes/dataset.h"
#include "scenes/label.h"
#include "scenes/registry.h"
#include "sim/renderer.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct RenderDatasetArgs {
  std::string preset = "tree";
  std::string split = "train";
  int images = 100;
  int views_per_scene = 0;  // 0: the preset's
  std::uint64_t first_scene = 0;
  std::vector<std::string> overrides;
  std::string backend = "osmesa";
  std::string out;
  std::string format = "coco";
  bool overwrite = false;
  int previews = 0;
  bool ideal = false;      // frames as rendered, without the camera look
  bool randomize = false;  // domain randomisation: scene specs per scene, camera looks per image
  bool zoom = false;       // half the views zoomed (scenes::DatasetZoom)
};

// One line on stderr, redrawn: images done, rate, time left.
void Progress(int done, int total, double seconds) {
  const int width = 30, filled = total > 0 ? width * done / total : width;
  const double rate = seconds > 0 ? done / seconds : 0;
  const double eta = rate > 0 ? (total - done) / rate : 0;
  std::fprintf(stderr, "\r[%s%s] %d/%d images, %.1f img/s, ETA %.0f s ",
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
               total, rate, eta);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

nlohmann::json CameraJson(const sim::Frame& frame, const scenes::Viewpoint& v) {
  const Eigen::Matrix4d T = frame.T_world_camera.matrix();
  std::vector<double> t(T.data(), T.data() + 16);
  Eigen::Matrix4d Tr = T.transpose();  // row-major listing
  std::vector<double> rows(Tr.data(), Tr.data() + 16);
  const sim::Intrinsics& in = frame.intrinsics;
  return {{"fx", in.fx},
          {"fy", in.fy},
          {"cx", in.cx},
          {"cy", in.cy},
          {"T_world_camera", rows},
          {"vehicle_position", {v.position.x(), v.position.y(), v.position.z()}},
          {"vehicle_yaw", v.yaw},
          {"vehicle_pitch", v.pitch},
          {"face", v.face}};
}

// The packed format's instance map (value k = the image's k-th annotation, as masks/ PNGs) and its
// non-ignored boxes: ignored slivers stay in the map (synthesis may not paste over them) but are
// not training targets.
void AddPacked(const sim::Frame& frame, const sim::Frame& base, const scenes::GroundTruth& gt,
               PackedDatasetWriter* data, PackedDatasetWriter* bases) {
  std::vector<std::int16_t> map(static_cast<std::size_t>(gt.width) * gt.height, 0);
  std::vector<BoxF> boxes;
  std::vector<int> ids;
  int k = 0;
  for (const auto& l : gt.fruit) {
    if (l.visible_pixels == 0) continue;
    ++k;
    for (const int i : l.pixels) map[i] = static_cast<std::int16_t>(k);
    if (l.ignore) continue;
    boxes.push_back(l.box.Cast<float>());  // the packed format's float boxes
    ids.push_back(k);
  }
  data->AddImage(frame.rgb.data(), boxes, ids, map.data());
  bases->AddImage(base.rgb.data(), {}, {}, nullptr);
}

#ifdef FFDTB_HAVE_OPENCV
// The camera look on a frame's RGB, in place.
void ApplyLook(const CameraLook& look, const CameraMotion& motion, std::uint64_t seed,
               sim::Frame* frame) {
  const cv::Mat rgb(frame->height(), frame->width(), CV_8UC3, frame->rgb.data());
  ApplyCameraLook(rgb, look, motion, {frame->intrinsics.fx, frame->intrinsics.fy}, seed)
      .copyTo(rgb);
}

cv::Mat InstanceMask(const scenes::GroundTruth& gt) {
  cv::Mat mask(gt.height, gt.width, CV_16UC1, cv::Scalar(0));
  int k = 0;
  for (const auto& l : gt.fruit) {
    if (l.visible_pixels == 0) continue;
    ++k;
    for (const int i : l.pixels)
      mask.at<std::uint16_t>(i / gt.width, i % gt.width) = static_cast<std::uint16_t>(k);
  }
  return mask;
}

cv::Mat Preview(const cv::Mat& bgr, const scenes::GroundTruth& gt) {
  cv::Mat big;
  cv::resize(bgr, big, cv::Size(), 2, 2, cv::INTER_NEAREST);
  for (const auto& l : gt.fruit) {
    if (l.visible_pixels == 0) continue;
    const cv::Scalar colour = l.ignore      ? cv::Scalar(0, 200, 255)
                              : l.on_ground ? cv::Scalar(255, 160, 0)
                                            : cv::Scalar(0, 255, 0);
    cv::rectangle(big, cv::Point(static_cast<int>(2 * l.box.x0), static_cast<int>(2 * l.box.y0)),
                  cv::Point(static_cast<int>(2 * l.box.x1) - 1, static_cast<int>(2 * l.box.y1) - 1),
                  colour, 1);
  }
  return big;
}
#endif

void RunRenderDataset(const RenderDatasetArgs& args) {
  const scenes::DatasetPreset& preset = scenes::FindDatasetPreset(args.preset);
  scenes::DatasetSeeds(args.split);  // fail early on a bad split
  const scenes::SceneSpec spec = scenes::PresetSpec(preset, args.overrides);
  const int views = args.views_per_scene > 0 ? args.views_per_scene : preset.views_per_scene;
  const fs::path out = ReplaceableFolder(args.out, "render-dataset");
  const fs::path partial = out.parent_path() / (out.filename().string() + ".partial");
  for (const fs::path& p : {out, partial})
    if (fs::exists(p) && !args.overwrite)
      throw std::invalid_argument("render-dataset: " + p.string() +
                                  " exists (pass --overwrite to replace it)");
  const bool packed = args.format == "packed";
#ifndef FFDTB_HAVE_OPENCV
  if (!packed)
    throw std::invalid_argument("render-dataset: --format " + args.format +
                                " needs OpenCV, which this build lacks; use --format packed");
#endif
  if (packed && args.previews > 0)
    throw std::invalid_argument("render-dataset: --previews needs --format coco");
#ifndef FFDTB_HAVE_OPENCV
  if (!args.ideal)
    throw std::invalid_argument(
        "render-dataset: the camera look needs OpenCV, which this build lacks; pass --ideal");
#endif
  fs::remove_all(partial);
  fs::create_directories(partial);
  if (!packed)
    for (const char* sub : {"images", "base", "masks"}) fs::create_directories(partial / sub);
  if (args.previews > 0) fs::create_directories(partial / "previews");
  std::ofstream(partial / "spec.yaml") << scenes::SceneSpecToYaml(spec);

  scenes::CocoBuilder coco;
  coco.SetInfo({{"description",
                 "ffdtb render-dataset, preset " + preset.name + " (" + preset.description + ")"},
                {"preset", preset.name},
                {"split", args.split},
                {"first_scene", args.first_scene},
                {"views_per_scene", views},
                {"camera_look", args.ideal       ? "ideal (as rendered)"
                                : args.randomize ? "randomized per image"
                                                 : "default (eval/sensor_effects.h)"},
                {"domain_randomization", args.randomize},
                {"zoom", args.zoom},
                {"spec", nlohmann::json::parse(scenes::SceneSpecToJson(spec))},
                {"machine", Describe(ToolMachine())},
                {"segmentation", "uncompressed RLE, column-major (COCO)"},
                {"bbox", "x y w h in pixel edges: the extent of the visible pixels"}});
  sim::RendererOptions options;
  options.backend = args.backend;
  options.width = preset.width;
  options.height = preset.height;
  PackedDatasetWriter packed_data(preset.width, preset.height, true),
      packed_bases(preset.width, preset.height, false);

  const auto t0 = Clock::now();
  int done = 0;
  Progress(0, args.images, 0);
  for (std::uint64_t scene = args.first_scene; done < args.images; ++scene) {
    const std::uint64_t seed = scenes::DatasetSceneSeed(args.split, scene);
    const scenes::SceneBundle bundle =
        scenes::Generate(args.randomize ? scenes::RandomizeSpec(spec, seed) : spec, seed);
    const sim::WorldModel model = scenes::Compile(bundle);
    const int onboard = model.CameraId("onboard");
    const double fovy = model.mj()->cam_fovy[onboard];
    sim::WorldState state(model);
    sim::Renderer renderer(model, options);
    const scenes::Labeler labeler(model, bundle.info);
    sim::Frame frame, base;
    for (int view = 0; view < views && done < args.images; ++view) {
      const scenes::Viewpoint v = scenes::DatasetViewpoint(bundle.info, preset, seed, view);
      scenes::SetVehiclePose(model, &state, v.position, v.yaw, v.pitch);
      if (args.zoom)
        sim::SetCameraFovy(&state, onboard,
                           scenes::ZoomedFovy(fovy, scenes::DatasetZoom(seed, view)));
      renderer.Render(state, sim::CameraSpec::Named("onboard"), sim::kRgb | sim::kSegmentation,
                      &frame);
      const scenes::GroundTruth gt = labeler.Label(frame, state);
      renderer.SetGeomGroupVisible(bundle.info.fruit_geom_group, false);
      renderer.Render(state, sim::CameraSpec::Named("onboard"), sim::kRgb, &base);
      renderer.SetGeomGroupVisible(bundle.info.fruit_geom_group, true);
#ifdef FFDTB_HAVE_OPENCV
      if (!args.ideal) {
        // The same look and noise on the image and its base, so synthesis pastes consistently.
        const std::uint64_t look_seed =
            scenes::DeriveSeed(seed, "camera_look", static_cast<std::uint64_t>(view));
        CameraMotion motion;
        const CameraLook look =
            args.randomize ? RandomCameraLook(CameraLook{}, look_seed, &motion) : CameraLook{};
        ApplyLook(look, motion, look_seed, &frame);
        ApplyLook(look, motion, look_seed, &base);
      }
#endif

      char name[32];
      std::snprintf(name, sizeof(name), "%06d.png", done + 1);
      scenes::CocoImageInfo image;
      image.file_name = std::string("images/") + name;
      image.base_file_name = std::string("base/") + name;
      image.mask_file_name = std::string("masks/") + name;
      image.scene_type = spec.type;
      image.scene_seed = seed;
      image.view = view;
      image.camera = CameraJson(frame, v);
      if (packed) {
        // The COCO file names say where each image lives: index k of the packed tensors.
        image.file_name = "data.safetensors#" + std::to_string(done);
        image.base_file_name = "base.safetensors#" + std::to_string(done);
        image.mask_file_name = image.file_name;
        AddPacked(frame, base, gt, &packed_data, &packed_bases);
      } else {
#ifdef FFDTB_HAVE_OPENCV
        const cv::Mat bgr = RgbToBgrMat(frame);
        WriteImageAtomic((partial / image.file_name).string(), bgr);
        WriteImageAtomic((partial / image.base_file_name).string(), RgbToBgrMat(base));
        WriteImageAtomic((partial / image.mask_file_name).string(), InstanceMask(gt));
        if (done < args.previews)
          WriteImageAtomic((partial / "previews" / name).string(), Preview(bgr, gt));
#endif
      }
      coco.AddImage(image, gt);
      ++done;
      Progress(done, args.images, std::chrono::duration<double>(Clock::now() - t0).count());
    }
  }
  if (packed) {
    packed_data.Write((partial / "data.safetensors").string());
    packed_bases.Write((partial / "base.safetensors").string());
  }
  coco.Write((partial / "annotations.json").string());
  // The old folder moves aside before the new one takes its name, and goes only after that.
  const fs::path old = partial.string() + ".replaced";  // scratch, like the .partial folder
  fs::remove_all(old);
  if (fs::exists(out)) fs::rename(out, old);
  fs::rename(partial, out);
  fs::remove_all(old);
  std::printf("wrote    %s: %d images, %d annotations (preset %s, split %s, scenes from #%llu)\n",
              out.c_str(), coco.num_images(), coco.num_annotations(), preset.name.c_str(),
              args.split.c_str(), static_cast<unsigned long long>(args.first_scene));
  std::printf("%s", scenes::ComputeStats(coco.json()).ToText().c_str());
}

}  // namespace

void AddRenderDatasetCommand(CLI::App& app) {
  auto args = std::make_shared<RenderDatasetArgs>();
  std::string presets;
  for (const auto& p : scenes::DatasetPresets()) presets += (presets.empty() ? "" : ", ") + p.name;
  CLI::App* cmd = app.add_subcommand("render-dataset",
                                     "Render a COCO dataset (images, fruit-free base images, "
                                     "instance masks) from generated scenes");
  cmd->add_option("--preset", args->preset, "Dataset preset: " + presets)->capture_default_str();
  cmd->add_option("--split", args->split, "train, val or test (disjoint scene seed ranges)")
      ->capture_default_str();
  cmd->add_option("--images", args->images, "Number of images")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--views-per-scene", args->views_per_scene,
                  "Views per generated scene (0: the preset's)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--first-scene", args->first_scene,
                  "Index of the first scene within the split's seed range")
      ->capture_default_str();
  cmd->add_option("--set", args->overrides, "Scene spec override key.sub=value (repeatable)");
  cmd->add_option("--backend", args->backend, "Renderer backend: osmesa or egl")
      ->capture_default_str();
  cmd->add_option("--out", args->out,
                  "Output folder (written as OUT.partial, renamed when complete)")
      ->required();
  cmd->add_option("--format", args->format,
                  "coco (PNG images, base images and masks) or packed (FFD training files)")
      ->capture_default_str()
      ->check(CLI::IsMember({"coco", "packed"}));
  cmd->add_flag("--overwrite", args->overwrite, "Replace an existing output folder");
  cmd->add_option("--previews", args->previews,
                  "Also write this many previews with boxes drawn (2x size)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_flag("--ideal", args->ideal,
                "Frames exactly as rendered, without the camera look (eval/sensor_effects.h)");
  cmd->add_flag("--randomize", args->randomize,
                "Domain randomisation: a random scene spec per scene (lighting, sky, fruit, "
                "foliage, distractors) and a random camera look per image, seeded");
  cmd->add_flag("--zoom", args->zoom,
                "Zoom half the views 1x to 2.2x (seeded): fruit at the size of real close-ups; "
                "it cost in-sim AP (docs/results.md)");
  cmd->callback([args] { RunRenderDataset(*args); });
}

}  // namespace ffd::eval
