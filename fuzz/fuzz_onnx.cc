// The ONNX protobuf reader (graph inputs and outputs, before OpenCV sees the file).
#include <stdexcept>

#include "detector/onnx_proto.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    ffd::detector::onnx::ReadGraphInterface(ffd::fuzz::Text(data, size), "fuzz.onnx");
  } catch (const std::exception&) {
  }
  return 0;
}
