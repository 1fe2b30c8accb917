#include "tests/eval/report/report_fixture.h"

#include <filesystem>

#include "common/file_io.h"
#include "eval/experiment/gate_datasets.h"
#include "eval/experiment/output_paths.h"
#include "eval/experiment/regress.h"
#include "eval/experiment/run_outputs.h"
#include "eval/experiment/scenario.h"
#include "eval/experiment/sweep.h"
#include "eval/report/report.h"
#include "tests/eval/experiment/fake_episode.h"

namespace ffd::eval::testing {

namespace fs = std::filesystem;

std::string PlantedSweepYaml(int samples, int seeds) {
  return "version: 1\nname: planted\nbase: base.yaml\nmode: random\nsamples: " +
         std::to_string(samples) +
         "\nsample_seed: 3\naxes:\n"
         "  sensor.gaussian_noise: {uniform: [0, 30]}\n"
         "  world.light_scale: {uniform: [0.3, 1.6]}\n"
         "seeds: {first: 0, count: " +
         std::to_string(seeds) + "}\n";
}

void WriteFakeOutputs(const std::string& dir_text) {
  const fs::path dir(dir_text);
  fs::create_directories(dir);
  WriteFileAtomic((dir / "base.yaml").string(),
                  "version: 1\nname: base\ntask: {target_fruit: 4}\nepisodes: {count: 2}\n");
  const EpisodeFn fake = MakeFakeEpisodeFn();

  // A run of six episodes.
  const ResolvedScenario scenario = ScenarioFromYaml(
      "version: 1\nname: fake_run\ndetector: {name: color}\ntask: {target_fruit: 3}\n"
      "episodes: {first: 10, count: 6}\n",
      (dir / "fake_run.yaml").string());
  RunOptions run;
  run.out_dir = (dir / "run").string();
  WriteRunOutputs(run.out_dir, scenario, RunScenario(scenario, fake, run));
  report::WriteReport(run.out_dir);

  // The planted random sweep, merged with plots.
  const SweepPlan plan =
      SweepFromYaml(PlantedSweepYaml(40, 10), (dir / "planted.yaml").string(), dir.string());
  SweepRunOptions sweep;
  sweep.out_dir = (dir / "sweep").string();
  sweep.jobs = 2;
  RunSweep(plan, fake, sweep);
  MergeSweep(plan, sweep.out_dir, false, true);
  report::WriteReport(sweep.out_dir);

  // A gate whose candidate lost half its grasp success.
  fs::create_directories(dir / "scenarios");
  WriteFileAtomic((dir / "scenarios/a.yaml").string(),
                  "version: 1\nname: a\ntask: {target_fruit: 5}\nepisodes: {count: 20}\n");
  WriteFileAtomic((dir / "scenarios/b.yaml").string(),
                  "version: 1\nname: b\nscene: {type: farm}\ntask: {target_fruit: 5}\n"
                  "episodes: {first: 100, count: 20}\n");
  WriteFileAtomic((dir / "suite.yaml").string(),
                  "version: 1\nname: unit\nscenarios: [scenarios/a.yaml, scenarios/b.yaml]\n");
  const Suite suite = LoadSuite((dir / "suite.yaml").string());
  nlohmann::json baseline = BaselineJson(suite, RunSuite(suite, fake, 2));
  // A detector check on a fixed image set (the suite's datasets:), which also fell.
  baseline["datasets"] = DatasetScoresJson({{"real_val", {12, 40, 0.42, 0.81, 0.30}}});
  const DatasetScores datasets = {{"real_val", {12, 40, 0.31, 0.70, 0.22}}};
  FakeEpisodeParams worse;
  worse.success_probability = 0.35;
  const auto results = RunSuite(suite, MakeFakeEpisodeFn(worse), 2);
  GateReport gate = CompareToBaseline(suite, results, baseline);
  CompareDatasets(datasets, baseline, suite.ap_margin, &gate);
  const fs::path gate_dir = dir / "gate";
  fs::create_directories(gate_dir);
  WriteFileAtomic(
      (gate_dir / "gate.json").string(),
      report::GateJson(suite, "baseline.json", baseline, results, datasets, gate).dump(2));
  report::WriteReport(gate_dir.string());
}

}  // namespace ffd::eval::testing
