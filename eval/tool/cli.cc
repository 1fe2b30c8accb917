#include "eval/tool/cli.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "eval/tool/interrupt.h"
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
    {"why", AddWhyCommand},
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

void AddPipelineOptions(CLI::App* cmd, PipelineChoice* choice) {
  CLI::Option* on =
      cmd->add_flag("--pipelined", choice->on,
                    "Detect on a thread of its own beside the loop (the same results; "
                    "the default when one episode runs at a time)");
  cmd->add_flag("--serial", choice->off,
                "Detect inside the loop (the default with more than one job)")
      ->excludes(on);
}

MachineInfo ToolMachine() { return CurrentMachine({{"MuJoCo", sim::MujocoVersion()}}); }

namespace {

// Every number option of every subcommand refuses NaN and infinity (CLI11 parses "nan", "inf"
// into a double, and range checks let NaN through).
void RefuseNonFiniteNumbers(CLI::App* app) {
  const CLI::Validator finite(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (end != text.c_str() && !std::isfinite(x))
          return "expected a finite number, got " + text;
        return "";
      },
      "", "finite");
  for (CLI::Option* option : app->get_options())
    if (option->get_type_name().find("FLOAT") != std::string::npos) option->check(finite);
  for (CLI::App* sub : app->get_subcommands([](CLI::App*) { return true; }))
    RefuseNonFiniteNumbers(sub);
}

}  // namespace

int RunCli(int argc, char** argv) {
  CLI::App app{
      "ffdtb: the FFD aerial fruit-harvesting testbed (MuJoCo scenes, FFD detector, grasp "
      "controller)"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print help for every subcommand");
  for (const auto& command : Commands()) command.add(app);
  RefuseNonFiniteNumbers(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;  // --help is a success
  } catch (const Interrupted& e) {
    std::cerr << "ffdtb: " << e.what() << "\n";
    return kExitInterrupted;
  } catch (const RunFailed& e) {
    std::cerr << "ffdtb: failed: " << e.what() << "\n";
    return kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "ffdtb: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace ffd::eval
