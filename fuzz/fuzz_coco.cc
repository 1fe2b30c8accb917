// The COCO ground-truth and results readers: the input is ground truth, a NUL byte, results.
#include <stdexcept>

#include "eval/metrics/coco_io.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = ffd::fuzz::Text(data, size);
  const size_t split = text.find('\0');
  try {
    const ffd::eval::CocoGroundTruth gt =
        ffd::eval::ParseCocoGroundTruth(text.substr(0, split), "fuzz_gt.json");
    if (split != std::string::npos)
      ffd::eval::ParseCocoDetections(text.substr(split + 1), "fuzz_dt.json", gt);
  } catch (const std::exception&) {
  }
  return 0;
}
