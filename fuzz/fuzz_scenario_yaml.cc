// The scenario, sweep and suite YAML loaders. The first byte picks the loader; sweeps and suites
// resolve their base scenario (a fixed one-line file) from a scratch folder.
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "eval/experiment/regress.h"
#include "eval/experiment/scenario.h"
#include "eval/experiment/sweep.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  if (size == 0) return 0;
  static const std::string dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("ffdtb_fuzz_yaml_" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::ofstream(d / "base.yaml") << "version: 1\nname: base\nepisodes: {count: 2}\n";
    return d.string();
  }();
  const std::string text = ffd::fuzz::Text(data + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        ffd::eval::ScenarioFromYaml(text, "fuzz.yaml", dir);
        break;
      case 1:
        ffd::eval::SweepFromYaml(text, "fuzz_sweep.yaml", dir);
        break;
      default: {
        const std::string path = dir + "/suite.yaml";
        std::ofstream(path, std::ios::trunc) << text;
        ffd::eval::LoadSuite(path);
      }
    }
  } catch (const std::exception&) {  // bad input is an exception, never a crash
  }
  return 0;
}
