// The safetensors reader of weights files (and packed datasets for training).
#include <stdexcept>

#include "detector/safetensors.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    ffd::detector::ReadSafetensors(ffd::fuzz::ScratchFile("st", ffd::fuzz::Text(data, size)));
  } catch (const std::exception&) {
  }
  return 0;
}
