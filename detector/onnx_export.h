// FFD as ONNX (opset 11, IR 7), batch norm folded into the convolutions, written with our own
// protobuf encoder (onnx_proto.h) because LibTorch C++ has no ONNX exporter. The graph uses only
// ops OpenCV 4.6's dnn importer runs (Conv, Relu, MaxPool, GlobalAveragePool, Sigmoid, Softmax,
// Mul, Add, Exp, Transpose, Reshape) and needs no post-processing beyond a score threshold:
//
//   input  "images" float [1, 3, H, W]: RGB, 0..255 (normalised inside the graph)
//   output "scores" float [1, N_q]:     fruit probability (softmax over background/fruit)
//   output "boxes"  float [1, N_q, 4]:  x0 y0 x1 y1 in input pixels
//
// queries in QueryLayout order (query_layout.h). Layout details: docs/detector.md, "ONNX export".
// This header is free of LibTorch.
#ifndef FFD_DETECTOR_ONNX_EXPORT_H_
#define FFD_DETECTOR_ONNX_EXPORT_H_

#include <string>

namespace ffd::detector {

// The serialised ONNX model of the FFD weights file `weights_path` (safetensors.h). Throws
// std::invalid_argument naming the path when it does not exist, std::runtime_error when it is
// not valid FFD weights.
std::string ExportFfdOnnx(const std::string& weights_path);

// ExportFfdOnnx written to `out_path` atomically (common/file_io.h), so a reader never sees half a
// model. Throws std::runtime_error on I/O failure.
void WriteFfdOnnx(const std::string& weights_path, const std::string& out_path);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_ONNX_EXPORT_H_
