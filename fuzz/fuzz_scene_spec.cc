// The scene-spec YAML loader and its key.sub=value overrides (the input's last line).
#include <stdexcept>

#include "fuzz/fuzz_input.h"
#include "scenes/scene_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = ffd::fuzz::Text(data, size);
  try {
    ffd::scenes::SceneSpec spec = ffd::scenes::SceneSpecFromYaml(text, "fuzz.yaml");
    const size_t last = text.rfind('\n');
    ffd::scenes::ApplyOverride(&spec, last == std::string::npos ? text : text.substr(last + 1));
  } catch (const std::exception&) {
  }
  return 0;
}
