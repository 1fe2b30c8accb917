// The ffdtb command-line tool: one list of subcommands (STYLE.md rule 4). Each subcommand adds
// itself to the CLI11 app and runs from its callback; errors are exceptions that main() turns into
// one line on stderr and a non-zero exit.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/assets.h"
#include "common/machine_info.h"

namespace ffd::eval {

struct CommandEntry {
  std::string name;
  std::function<void(CLI::App& parent)> add;  // adds the subcommand (with its callback) to `parent`
};

// Every subcommand of this build, sorted by name.
std::vector<CommandEntry> Commands();

// Exit codes of every subcommand (docs/reliability.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;         // it ran, but episodes failed or the gate failed
inline constexpr int kExitBadInput = 2;       // bad arguments or input files, or an I/O error
inline constexpr int kExitInterrupted = 130;  // stopped by SIGINT/SIGTERM; resumable

// Thrown by a subcommand that ran to the end but must not report success (episodes that failed,
// a regression): the one-line message, exit code kExitFailed.
class RunFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs the tool; returns the process exit code.
int RunCli(int argc, char** argv);

// Subcommands, one per file (cli_<name>.cc).
void AddRenderCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddEvalDetectionsCommand(CLI::App& app);
// Benchmarks under `ffdtb bench`, one per file (bench_<name>.cc).
void AddMetricsBench(CLI::App& bench);
void AddSceneCommand(CLI::App& app);          // with scenes/
void AddRenderDatasetCommand(CLI::App& app);  // with scenes/ (PNG output needs OpenCV)
void AddDatasetStatsCommand(CLI::App& app);   // with scenes/ and OpenCV
void AddTrainCommands(CLI::App& app);  // train, synthesize, predict: with detector/ (LibTorch)
// With the Detector registry (ffd_detector: LibTorch and OpenCV dnn).
void AddDetectCommand(CLI::App& app);
void AddCocoFitCommand(CLI::App& app);  // any COCO folder to the detector's input size
void AddExportOnnxCommand(CLI::App& app);
void AddDetectorBench(CLI::App& bench);

// Episode runner (issue 7): with scenes/, detector/, controller/ and OpenCV.
void AddEpisodeCommand(CLI::App& app);
void AddEpisodeBench(CLI::App& bench);

// Scenarios, sweeps and the regression gate (issue 8), with scenes/, controller/ and OpenCV.
void AddCheckCommand(CLI::App& app);
void AddRunCommand(CLI::App& app);
void AddSweepCommand(CLI::App& app);
void AddRegressCommand(CLI::App& app);
// Reports (eval/report/, issue 19): report.html of an output folder, a sweep's sensitivity, and
// the failure chains of a run (issue 17).
void AddReportCommand(CLI::App& app);
void AddSensitivityCommand(CLI::App& app);
void AddWhyCommand(CLI::App& app);

// --width and --height (pixels, 1 to 8192), shared by the rendering subcommands.
void AddImageSizeOptions(CLI::App* cmd, int* width, int* height);

// --pipelined / --serial: whether the detector runs on a thread of its own beside the episode's
// loop (the same results either way). Unset, it does when one episode runs at a time: then a core
// is free for it (docs/benchmarks.md, "Pipelined by default").
struct PipelineChoice {
  bool on = false, off = false;
  bool For(int jobs) const { return on || (!off && jobs == 1); }
};
void AddPipelineOptions(CLI::App* cmd, PipelineChoice* choice);

// The machine line every ffdtb benchmark prints: the base's CurrentMachine() with MuJoCo's version.
MachineInfo ToolMachine();

}  // namespace ffd::eval
