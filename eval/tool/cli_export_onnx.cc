// ffdtb export-onnx WEIGHTS OUT.onnx: FFD weights as ONNX with batch norm folded (opset 11), for
// OpenCV dnn, onnxruntime or TensorRT; layout in docs/detector.md, "ONNX export".
#include <cstdio>
#include <memory>
#include <string>

#include "common/file_io.h"
#include "detector/onnx_export.h"
#include "detector/onnx_proto.h"
#include "eval/tool/cli.h"

namespace ffd::eval {
namespace {

std::string Dims(const std::vector<int64_t>& dims) {
  std::string s = "[";
  for (size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + "]";
}

struct ExportOnnxArgs {
  std::string weights;
  std::string out;
};

void RunExportOnnx(const ExportOnnxArgs& args) {
  const std::string bytes = detector::ExportFfdOnnx(args.weights);
  WriteFileAtomic(args.out, bytes);
  const detector::onnx::GraphInterface io = detector::onnx::ReadGraphInterface(bytes, args.out);
  std::printf("wrote %s (%zu bytes, opset 11, batch norm folded)\n", args.out.c_str(),
              bytes.size());
  for (const auto& v : io.inputs) {
    std::printf("  input  %-7s %s float, RGB 0..255\n", v.name.c_str(), Dims(v.dims).c_str());
  }
  for (const auto& v : io.outputs) {
    std::printf("  output %-7s %s float%s\n", v.name.c_str(), Dims(v.dims).c_str(),
                v.name == "boxes" ? ", x0 y0 x1 y1 px" : ", fruit probability");
  }
}

}  // namespace

void AddExportOnnxCommand(CLI::App& app) {
  auto args = std::make_shared<ExportOnnxArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export-onnx",
      "Write FFD weights as ONNX (batch norm folded, boxes decoded to pixels, no NMS)");
  cmd->add_option("weights", args->weights, "FFD weights (*.safetensors)")->required();
  cmd->add_option("out", args->out, "ONNX file to write (atomically)")->required();
  cmd->callback([args] { RunExportOnnx(*args); });
}

}  // namespace ffd::eval
