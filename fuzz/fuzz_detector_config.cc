// The detector-config reader: inline "k=v;k=v" text (with '=') or a file (without), then the
// typed value parsers on every entry.
#include <stdexcept>

#include "detector/detector_config.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace d = ffd::detector;
  const std::string text = ffd::fuzz::Text(data, size);
  try {
    const std::string config =
        d::IsInlineDetectorConfig(text) ? text : ffd::fuzz::ScratchFile("cfg", text);
    for (const d::ConfigEntry& e : d::ReadDetectorConfig(config)) {
      try {
        d::ConfigInt(e, -1000, 1000);
      } catch (const std::invalid_argument&) {
      }
      try {
        d::ConfigDouble(e, -1e9, 1e9);
      } catch (const std::invalid_argument&) {
      }
      try {
        d::ConfigDoubles(e, 3);
      } catch (const std::invalid_argument&) {
      }
      try {
        d::ConfigChoice(e, {"ffd", "yolov5", "yolov8"});
      } catch (const std::invalid_argument&) {
      }
    }
  } catch (const std::exception&) {
  }
  return 0;
}
