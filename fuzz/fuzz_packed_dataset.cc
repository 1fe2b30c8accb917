// The packed-dataset reader (a safetensors file of images) that render-dataset's users feed back.
#include <stdexcept>

#include "eval/tool/packed_dataset.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    ffd::eval::ReadPackedImages(ffd::fuzz::ScratchFile("packed", ffd::fuzz::Text(data, size)));
  } catch (const std::exception&) {
  }
  return 0;
}
