#include "eval/tool/cli.h"

#include <algorithm>
#include <iostream>

#include "sim/mujoco_errors.h"

namespace ffd::eval {

std::vector<CommandEntry> Commands() {
  std::vector<CommandEntry> commands = {
    {"bench", AddBenchCommand},
    {"eval-detections", AddEvalDetectionsCommand},
#ifdef FFDTB_HAVE_OPENCV
    {"render", AddRenderCommand},
#endif
#ifdef FFDTB_HAVE_SCENES
    {"render-dataset", AddRenderDatasetCommand},
    {"scene", AddSceneCommand},
#endif
#if defined(FFDTB_HAVE_SCENES) && defined(FFDTB_HAVE_OPENCV)
    {"dataset-stats", AddDatasetStatsCommand},
#endif
#ifdef FFDTB_HAVE_DETECTORS
    {"coco-fit", AddCocoFitCommand},
    {"detect", AddDetectCommand},
#endif
#ifdef FFDTB_HAVE_DETECTOR
    {"train", AddTrainCommands},  // also synthesize and predict
#endif
#ifdef FFDTB_HAVE_DETECTORS
    {"export-onnx", AddExportOnnxCommand},
#endif
#ifdef FFDTB_HAVE_EPISODE
    {"episode", AddEpisodeCommand},
#endif
#ifdef FFDTB_HAVE_SCENARIOS
    {"check", AddCheckCommand},
    {"regress", AddRegressCommand},
    {"run", AddRunCommand},
    {"sweep", AddSweepCommand},
#endif
#ifdef FFDTB_HAVE_REPORT
    {"report", AddReportCommand},
    {"sensitivity", AddSensitivityCommand},
#endif
  };
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  return commands;
}

void AddImageSizeOptions(CLI::App* cmd, int* width, int* height) {
  cmd->add_option("--width", *width, "Image width in pixels")
      ->capture_default_str()
      ->check(CLI::Range(1, 8192));
  cmd->add_option("--height", *height, "Image height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(1, 8192));
}

MachineInfo ToolMachine() { return CurrentMachine({{"MuJoCo", sim::MujocoVersion()}}); }

int RunCli(int argc, char** argv) {
  CLI::App app{
      "ffdtb: the FFD aerial fruit-harvesting testbed (MuJoCo scenes, FFD detector, grasp "
      "controller)"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  for (const auto& command : Commands()) command.add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "ffdtb: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace ffd::eval
