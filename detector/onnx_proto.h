// A minimal ONNX writer and reader: the protobuf wire format (varints, length-delimited fields)
// for the few messages an inference graph needs, so the testbed exports ONNX without protobuf or
// the onnx package. Field numbers follow onnx/onnx.proto (proto2: repeated scalars unpacked):
//   ModelProto      ir_version 1, producer_name 2, producer_version 3, graph 7, opset_import 8
//   OperatorSetId   domain 1, version 2
//   GraphProto      node 1, name 2, initializer 5, input 11, output 12
//   NodeProto       input 1, output 2, name 3, op_type 4, attribute 5
//   AttributeProto  name 1, f 2, i 3, ints 8, type 20 (FLOAT 1, INT 2, INTS 7)
//   TensorProto     dims 1, data_type 2 (FLOAT 1, INT64 7), name 8, raw_data 9
//   ValueInfoProto  name 1, type 2; TypeProto tensor_type 1; Tensor elem_type 1, shape 2;
//   TensorShapeProto dim 1; Dimension dim_value 1, dim_param 2
// No LibTorch, no OpenCV.
#ifndef FFD_DETECTOR_ONNX_PROTO_H_
#define FFD_DETECTOR_ONNX_PROTO_H_

#include <cstdint>
#include <string>
#include <vector>

namespace ffd::detector::onnx {

// An attribute of a node: an int, a float or a list of ints.
struct Attribute {
  std::string name;
  enum class Kind { kInt, kFloat, kInts } kind = Kind::kInt;
  int64_t i = 0;
  float f = 0;
  std::vector<int64_t> ints;

  static Attribute Int(std::string name, int64_t value);
  static Attribute Float(std::string name, float value);
  static Attribute Ints(std::string name, std::vector<int64_t> values);
};

struct Node {
  std::string op_type;
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;
  std::vector<Attribute> attributes;
  std::string name;
};

// A constant: float32 (data) or int64 (int64_data) by `is_int64`.
struct Initializer {
  std::string name;
  std::vector<int64_t> dims;
  std::vector<float> data;
  std::vector<int64_t> int64_data;
  bool is_int64 = false;
};

// A float32 graph input or output with a fixed shape.
struct ValueInfo {
  std::string name;
  std::vector<int64_t> dims;
};

struct Model {
  int64_t ir_version = 7;
  int64_t opset = 11;
  std::string producer_name = "ffdtb";
  std::string producer_version;
  std::string graph_name;
  std::vector<Node> nodes;  // in topological order
  std::vector<Initializer> initializers;
  std::vector<ValueInfo> inputs;
  std::vector<ValueInfo> outputs;
};

// The serialised ModelProto.
std::string Serialize(const Model& model);

// What ReadGraphInterface finds: the graph's inputs (those that are not initializers) and outputs
// with their dims (-1 for a symbolic or missing dimension).
struct GraphInterface {
  std::vector<ValueInfo> inputs;
  std::vector<ValueInfo> outputs;
};

// Parses just enough of a ModelProto for the graph's inputs and outputs. Throws
// std::runtime_error naming `source` when the bytes are not a well-formed protobuf (a truncated
// file) or hold no graph.
GraphInterface ReadGraphInterface(const std::string& bytes, const std::string& source);

}  // namespace ffd::detector::onnx

#endif  // FFD_DETECTOR_ONNX_PROTO_H_
