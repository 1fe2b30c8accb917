// The detector-only sweep's run (eval/tool/detector_sweep.h): one seed's scene rendered from a
// render-dataset preset's viewpoints, labelled, perturbed by the sensor effects and shown to every
// listed detector.
#include "eval/tool/detector_sweep.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <memory>

#include "detector/oracle_detector.h"
#include "detector/registry.h"
#include "eval/experiment/run_identity.h"
#include "eval/runner/label_boxes.h"
#include "eval/tool/cli.h"
#include "scenes/dataset.h"
#include "scenes/label.h"
#include "scenes/registry.h"
#include "scenes/seeds.h"
#include "sim/renderer.h"

namespace ffd::eval {
namespace {

constexpr int kMaxDetections = 100;  // per image, as `ffdtb detect` keeps

struct View {
  cv::Mat rgb;  // after the sensor effects
  std::vector<GroundTruthBox> gt;
};

std::vector<View> RenderViews(const ResolvedScenario& scenario, uint64_t seed,
                              const EvalSetSpec& set) {
  const scenes::DatasetPreset& preset = scenes::FindDatasetPreset(set.preset);
  scenes::SceneSpec spec = scenario.scene_spec;
  spec.fruit.max_pickable = 0;  // no physics: every fruit static (as render-dataset's presets)
  const uint64_t scene_seed = scenario.SceneSeed(seed);
  const scenes::SceneBundle bundle = scenes::Generate(spec, scene_seed);
  const sim::WorldModel model = scenes::Compile(bundle);
  sim::WorldState state(model);
  sim::RendererOptions options;
  options.width = preset.width;
  options.height = preset.height;
  sim::Renderer renderer(model, options);
  scenes::LabelOptions label_options;
  label_options.keep_pixels = false;
  const scenes::Labeler labeler(model, bundle.info, label_options);
  std::vector<View> views;
  sim::Frame frame;
  for (int v = 0; v < static_cast<int>(set.views_per_scene); ++v) {
    const scenes::Viewpoint at = scenes::DatasetViewpoint(bundle.info, preset, scene_seed, v);
    scenes::SetVehiclePose(model, &state, at.position, at.yaw, at.pitch);
    renderer.Render(state, sim::CameraSpec::Named("onboard"), sim::kRgb | sim::kSegmentation,
                    &frame);
    View view;
    view.gt = LabelBoxes(labeler.Label(frame, state), /*fallen_as_ignore=*/false);
    const cv::Mat rgb(frame.height(), frame.width(), CV_8UC3, frame.rgb.data());
    // Static views: no motion, so no motion blur; the noise seed depends on scene and view only,
    // so every axis point perturbs the same images with the same noise draws.
    view.rgb = ApplyCamera(rgb, scenario.scenario.sensor, CameraMotion{},
                           {frame.intrinsics.fx, frame.intrinsics.fy},
                           scenes::DeriveSeed(scene_seed, "sensor", static_cast<uint64_t>(v)));
    views.push_back(std::move(view));
  }
  return views;
}

EpisodeRecord Evaluate(const SweepDetector& entry, const std::vector<View>& views, int width,
                       int height) {
  const detector::DetectorSpec spec{entry.detector.name, DetectorWeightsFile(entry.detector),
                                    static_cast<float>(entry.detector.score_threshold),
                                    entry.detector.config};
  const std::unique_ptr<detector::Detector> det = detector::MakeDetector(spec);
  auto* oracle = dynamic_cast<detector::OracleDetector*>(det.get());
  EpisodeRecord record;
  record.image_width = width;
  record.image_height = height;
  for (size_t i = 0; i < views.size(); ++i) {
    const View& view = views[i];
    if (oracle != nullptr) {
      std::vector<ffd::Detection> truth;
      for (const GroundTruthBox& g : view.gt)
        if (!g.ignore) truth.push_back({g.bbox, 1.0});
      oracle->SetGroundTruth(truth);
    }
    std::vector<ffd::Detection> found =
        det->Detect({view.rgb.data, view.rgb.cols, view.rgb.rows, static_cast<int>(view.rgb.step)});
    record.detector_latency_ms.push_back(det->last_latency_ms());
    std::stable_sort(found.begin(), found.end(),
                     [](const auto& a, const auto& b) { return a.score > b.score; });
    if (found.size() > static_cast<size_t>(kMaxDetections)) found.resize(kMaxDetections);
    FrameRecord frame;
    frame.frame = static_cast<int64_t>(i);
    frame.gt = view.gt;
    for (const ffd::Detection& d : found) {
      Detection out;
      out.bbox = d.box;
      out.score = d.score;
      frame.detections.push_back(out);
    }
    record.frames.push_back(std::move(frame));
  }
  return record;
}

}  // namespace

DetectorSetFn MakeDetectorSetFn() {
  return [](const ResolvedScenario& scenario, uint64_t seed, const SweepPlan& plan) {
    const std::vector<View> views = RenderViews(scenario, seed, plan.eval_set);
    const scenes::DatasetPreset& preset = scenes::FindDatasetPreset(plan.eval_set.preset);
    std::vector<EpisodeRecord> records;
    for (const SweepDetector& entry : plan.detectors) {
      // One detector failing (bad weights, an exception inside it) leaves the others' results.
      try {
        records.push_back(Evaluate(entry, views, preset.width, preset.height));
      } catch (const std::exception& e) {
        EpisodeRecord failed;
        failed.status = "exception";
        failed.message = entry.label + ": " + e.what();
        records.push_back(failed);
      }
    }
    return records;
  };
}

}  // namespace ffd::eval
