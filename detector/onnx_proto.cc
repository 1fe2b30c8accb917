#include "detector/onnx_proto.h"

#include <cstring>
#include <set>
#include <stdexcept>
#include <utility>

namespace ffd::detector::onnx {
namespace {

enum WireType : uint32_t { kVarint = 0, kFixed64 = 1, kBytes = 2, kFixed32 = 5 };

// Appends protobuf fields to a buffer; nested messages are written to their own Writer first
// (their length prefixes the bytes).
class Writer {
 public:
  void Varint(uint64_t v) {
    while (v >= 0x80) {
      out_.push_back(static_cast<char>((v & 0x7f) | 0x80));
      v >>= 7;
    }
    out_.push_back(static_cast<char>(v));
  }
  void Tag(uint32_t field, WireType type) { Varint((static_cast<uint64_t>(field) << 3) | type); }
  // int64 fields: negative values are 10-byte two's complement varints, as protobuf writes them.
  void Int(uint32_t field, int64_t v) {
    Tag(field, kVarint);
    Varint(static_cast<uint64_t>(v));
  }
  void Float(uint32_t field, float v) {
    Tag(field, kFixed32);
    char b[4];
    std::memcpy(b, &v, 4);  // little-endian hosts only (x86, ARM)
    out_.append(b, 4);
  }
  void Bytes(uint32_t field, const std::string& s) {
    Tag(field, kBytes);
    Varint(s.size());
    out_ += s;
  }
  void Message(uint32_t field, const Writer& m) { Bytes(field, m.out_); }
  const std::string& str() const { return out_; }

 private:
  std::string out_;
};

constexpr int32_t kFloatType = 1;  // TensorProto.DataType FLOAT
constexpr int32_t kInt64Type = 7;  // TensorProto.DataType INT64

Writer AttributeMessage(const Attribute& a) {
  Writer w;
  w.Bytes(1, a.name);
  switch (a.kind) {
    case Attribute::Kind::kFloat:
      w.Float(2, a.f);
      w.Int(20, 1);
      break;
    case Attribute::Kind::kInt:
      w.Int(3, a.i);
      w.Int(20, 2);
      break;
    case Attribute::Kind::kInts:
      for (int64_t v : a.ints) w.Int(8, v);
      w.Int(20, 7);
      break;
  }
  return w;
}

Writer NodeMessage(const Node& n) {
  Writer w;
  for (const std::string& s : n.inputs) w.Bytes(1, s);
  for (const std::string& s : n.outputs) w.Bytes(2, s);
  if (!n.name.empty()) w.Bytes(3, n.name);
  w.Bytes(4, n.op_type);
  for (const Attribute& a : n.attributes) w.Message(5, AttributeMessage(a));
  return w;
}

Writer TensorMessage(const Initializer& t) {
  Writer w;
  for (int64_t d : t.dims) w.Int(1, d);
  w.Int(2, t.is_int64 ? kInt64Type : kFloatType);
  w.Bytes(8, t.name);
  std::string raw;
  if (t.is_int64) {
    raw.resize(t.int64_data.size() * sizeof(int64_t));
    if (!raw.empty()) std::memcpy(&raw[0], t.int64_data.data(), raw.size());
  } else {
    raw.resize(t.data.size() * sizeof(float));
    if (!raw.empty()) std::memcpy(&raw[0], t.data.data(), raw.size());
  }
  w.Bytes(9, raw);
  return w;
}

Writer ValueInfoMessage(const ValueInfo& v) {
  Writer shape;
  for (int64_t d : v.dims) {
    Writer dim;
    dim.Int(1, d);
    shape.Message(1, dim);
  }
  Writer tensor;
  tensor.Int(1, kFloatType);
  tensor.Message(2, shape);
  Writer type;
  type.Message(1, tensor);
  Writer w;
  w.Bytes(1, v.name);
  w.Message(2, type);
  return w;
}

// One field of a message being read: its number, wire type and value (varint or byte range).
struct Field {
  uint32_t number = 0;
  uint32_t type = 0;
  uint64_t varint = 0;
  std::string bytes;
};

// Reads the fields of one message; throws naming `source` on malformed or truncated input.
class Reader {
 public:
  Reader(const std::string& data, std::string source) : data_(data), source_(std::move(source)) {}

  bool Next(Field* f) {
    if (pos_ >= data_.size()) return false;
    const uint64_t key = Varint();
    f->number = static_cast<uint32_t>(key >> 3);
    f->type = static_cast<uint32_t>(key & 7);
    if (f->number == 0) Fail("field number 0");
    switch (f->type) {
      case kVarint:
        f->varint = Varint();
        break;
      case kFixed64:
        Skip(8);
        break;
      case kFixed32:
        Skip(4);
        break;
      case kBytes: {
        const uint64_t n = Varint();
        if (n > data_.size() - pos_) {
          Fail("a field of " + std::to_string(n) + " bytes runs past the end (" +
               std::to_string(data_.size() - pos_) + " bytes left)");
        }
        f->bytes = data_.substr(pos_, n);
        pos_ += n;
        break;
      }
      default:
        Fail("unsupported wire type " + std::to_string(f->type));
    }
    return true;
  }

 private:
  uint64_t Varint() {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (pos_ >= data_.size()) Fail("a varint runs past the end");
      const auto b = static_cast<uint8_t>(data_[pos_++]);
      v |= static_cast<uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return v;
    }
    Fail("a varint longer than 10 bytes");
    return 0;
  }
  void Skip(size_t n) {
    if (n > data_.size() - pos_) Fail("a fixed-size field runs past the end");
    pos_ += n;
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error(source_ + ": not a valid ONNX file (truncated or corrupt: " + what +
                             " at byte " + std::to_string(pos_) + ")");
  }

  const std::string& data_;
  std::string source_;
  size_t pos_ = 0;
};

ValueInfo ParseValueInfo(const std::string& bytes, const std::string& source) {
  ValueInfo v;
  Field f;
  Reader r(bytes, source);
  std::string type_bytes;
  while (r.Next(&f)) {
    if (f.number == 1 && f.type == kBytes) v.name = f.bytes;
    if (f.number == 2 && f.type == kBytes) type_bytes = f.bytes;
  }
  // TypeProto.tensor_type (1) -> shape (2) -> dim (1) -> dim_value (1) | dim_param (2).
  std::string tensor_bytes, shape_bytes;
  Reader rt(type_bytes, source);
  while (rt.Next(&f)) {
    if (f.number == 1 && f.type == kBytes) tensor_bytes = f.bytes;
  }
  Reader rs(tensor_bytes, source);
  while (rs.Next(&f)) {
    if (f.number == 2 && f.type == kBytes) shape_bytes = f.bytes;
  }
  Reader rd(shape_bytes, source);
  while (rd.Next(&f)) {
    if (f.number != 1 || f.type != kBytes) continue;
    int64_t value = -1;
    Reader rv(f.bytes, source);
    Field g;
    while (rv.Next(&g)) {
      if (g.number == 1 && g.type == kVarint) value = static_cast<int64_t>(g.varint);
    }
    v.dims.push_back(value > 0 ? value : -1);
  }
  return v;
}

}  // namespace

Attribute Attribute::Int(std::string name, int64_t value) {
  Attribute a;
  a.name = std::move(name);
  a.kind = Kind::kInt;
  a.i = value;
  return a;
}

Attribute Attribute::Float(std::string name, float value) {
  Attribute a;
  a.name = std::move(name);
  a.kind = Kind::kFloat;
  a.f = value;
  return a;
}

Attribute Attribute::Ints(std::string name, std::vector<int64_t> values) {
  Attribute a;
  a.name = std::move(name);
  a.kind = Kind::kInts;
  a.ints = std::move(values);
  return a;
}

std::string Serialize(const Model& model) {
  Writer graph;
  for (const Node& n : model.nodes) graph.Message(1, NodeMessage(n));
  graph.Bytes(2, model.graph_name);
  for (const Initializer& t : model.initializers) graph.Message(5, TensorMessage(t));
  for (const ValueInfo& v : model.inputs) graph.Message(11, ValueInfoMessage(v));
  for (const ValueInfo& v : model.outputs) graph.Message(12, ValueInfoMessage(v));

  Writer opset;
  opset.Bytes(1, "");
  opset.Int(2, model.opset);

  Writer w;
  w.Int(1, model.ir_version);
  w.Bytes(2, model.producer_name);
  w.Bytes(3, model.producer_version);
  w.Message(7, graph);
  w.Message(8, opset);
  return w.str();
}

GraphInterface ReadGraphInterface(const std::string& bytes, const std::string& source) {
  Reader model(bytes, source);
  Field f;
  std::string graph_bytes;
  bool have_graph = false, have_opset = false;
  while (model.Next(&f)) {
    if (f.number == 7 && f.type == kBytes) {
      graph_bytes = f.bytes;
      have_graph = true;
    }
    if (f.number == 8 && f.type == kBytes) have_opset = true;
  }
  if (!have_graph || !have_opset) {
    throw std::runtime_error(source + ": not a valid ONNX file (no " +
                             (have_graph ? "opset_import" : "graph") + ")");
  }
  std::vector<ValueInfo> inputs;
  GraphInterface result;
  std::set<std::string> initializer_names;
  Reader graph(graph_bytes, source);
  while (graph.Next(&f)) {
    if (f.type != kBytes) continue;
    if (f.number == 11) inputs.push_back(ParseValueInfo(f.bytes, source));
    if (f.number == 12) result.outputs.push_back(ParseValueInfo(f.bytes, source));
    if (f.number == 5) {  // TensorProto.name (8)
      Reader t(f.bytes, source);
      Field g;
      while (t.Next(&g)) {
        if (g.number == 8 && g.type == kBytes) initializer_names.insert(g.bytes);
      }
    }
  }
  // Old exporters list initializers among the inputs too.
  for (ValueInfo& v : inputs) {
    if (!initializer_names.count(v.name)) result.inputs.push_back(std::move(v));
  }
  if (result.inputs.empty()) throw std::runtime_error(source + ": ONNX graph has no input");
  return result;
}

}  // namespace ffd::detector::onnx
