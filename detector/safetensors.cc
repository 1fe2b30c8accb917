#include "detector/safetensors.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

#include "common/file_io.h"
#include "detector/json_lite.h"

namespace ffd::detector {
namespace {

constexpr const char* kFormatKey = "format";
constexpr const char* kWeightsFormat = "ffd-weights";
constexpr uint64_t kMaxHeader = 100u << 20;  // 100 MB, as the reference implementation

struct DtypeName {
  torch::ScalarType type;
  const char* name;
};
constexpr DtypeName kDtypes[] = {
    {torch::kFloat64, "F64"},   {torch::kFloat32, "F32"}, {torch::kFloat16, "F16"},
    {torch::kBFloat16, "BF16"}, {torch::kInt64, "I64"},   {torch::kInt32, "I32"},
    {torch::kInt16, "I16"},     {torch::kInt8, "I8"},     {torch::kUInt8, "U8"},
    {torch::kBool, "BOOL"},
};

const char* DtypeToName(torch::ScalarType t) {
  for (const auto& d : kDtypes) {
    if (d.type == t) return d.name;
  }
  throw std::runtime_error(std::string("safetensors: unsupported dtype ") + c10::toString(t));
}

torch::ScalarType NameToDtype(const std::string& name, const std::string& where) {
  for (const auto& d : kDtypes) {
    if (name == d.name) return d.type;
  }
  throw std::runtime_error(where + ": unsupported dtype '" + name + "'");
}

bool LittleEndianHost() {
  const uint16_t x = 1;
  unsigned char c = 0;
  std::memcpy(&c, &x, 1);
  return c == 1;
}

std::string ShapeText(torch::IntArrayRef s) {
  std::string out = "[";
  for (size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

// Parameters and buffers in registration order, by their dotted names.
std::vector<std::pair<std::string, torch::Tensor>> NamedState(FfdModel& model) {
  std::vector<std::pair<std::string, torch::Tensor>> state;
  for (const auto& p : model->named_parameters()) state.emplace_back(p.key(), p.value());
  for (const auto& b : model->named_buffers()) state.emplace_back(b.key(), b.value());
  return state;
}

}  // namespace

const torch::Tensor* TensorFile::Find(const std::string& name) const {
  for (const auto& [n, t] : tensors) {
    if (n == name) return &t;
  }
  return nullptr;
}

const std::string* TensorFile::FindMetadata(const std::string& key) const {
  for (const auto& [k, v] : metadata) {
    if (k == key) return &v;
  }
  return nullptr;
}

void WriteSafetensors(const std::string& path, const TensorFile& file) {
  if (!LittleEndianHost()) throw std::runtime_error("safetensors: big-endian hosts unsupported");
  Json header = Json::Object();
  if (!file.metadata.empty()) {
    Json meta = Json::Object();
    for (const auto& [k, v] : file.metadata) meta.Set(k, Json::String(v));
    header.Set("__metadata__", meta);
  }
  std::vector<torch::Tensor> data;
  int64_t offset = 0;
  for (const auto& [name, tensor] : file.tensors) {
    if (name == "__metadata__" || header.Find(name) != nullptr) {
      throw std::runtime_error("safetensors: duplicate or reserved tensor name '" + name + "'");
    }
    torch::Tensor t = tensor.detach().to(torch::kCPU).contiguous();
    const int64_t bytes = t.numel() * static_cast<int64_t>(t.element_size());
    Json entry = Json::Object();
    entry.Set("dtype", Json::String(DtypeToName(t.scalar_type())));
    Json shape = Json::Array();
    for (int64_t s : t.sizes()) shape.Push(Json::Integer(s));
    entry.Set("shape", shape);
    Json offsets = Json::Array();
    offsets.Push(Json::Integer(offset));
    offsets.Push(Json::Integer(offset + bytes));
    entry.Set("data_offsets", offsets);
    header.Set(name, entry);
    offset += bytes;
    data.push_back(t);
  }
  std::string text = header.Dump();
  while ((text.size() + 8) % 8 != 0) text.push_back(' ');  // align the data to 8 bytes
  const uint64_t n = text.size();
  AtomicFile out_file(path);
  {
    std::ostream& out = out_file.stream();
    unsigned char len[8];
    for (int i = 0; i < 8; ++i) len[i] = static_cast<unsigned char>((n >> (8 * i)) & 0xFF);
    out.write(reinterpret_cast<const char*>(len), 8);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    for (const torch::Tensor& t : data) {
      out.write(static_cast<const char*>(t.data_ptr()),
                static_cast<std::streamsize>(t.numel() * t.element_size()));
    }
  }
  out_file.Commit();
}

TensorFile ReadSafetensors(const std::string& path) {
  if (!LittleEndianHost()) throw std::runtime_error("safetensors: big-endian hosts unsupported");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error("safetensors: cannot open '" + path + "'");
  const uint64_t file_size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  if (file_size < 8) {
    throw std::runtime_error("safetensors: '" + path + "' has " + std::to_string(file_size) +
                             " bytes, fewer than the 8-byte header length (truncated?)");
  }
  unsigned char len[8];
  in.read(reinterpret_cast<char*>(len), 8);
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<uint64_t>(len[i]) << (8 * i);
  if (n > kMaxHeader || n > file_size - 8) {
    throw std::runtime_error("safetensors: '" + path + "' header length " + std::to_string(n) +
                             " exceeds the file's remaining " + std::to_string(file_size - 8) +
                             " bytes (truncated or not a safetensors file)");
  }
  std::string text(n, '\0');
  in.read(text.data(), static_cast<std::streamsize>(n));
  Json header;
  try {
    header = Json::Parse(text);
  } catch (const std::exception& e) {
    throw std::runtime_error("safetensors: '" + path + "' header: " + e.what());
  }
  if (!header.IsObject())
    throw std::runtime_error("safetensors: '" + path + "' header not an object");
  const uint64_t data_size = file_size - 8 - n;
  TensorFile file;
  struct Entry {
    std::string name;
    torch::ScalarType type;
    std::vector<int64_t> shape;
    uint64_t begin, end;
  };
  std::vector<Entry> entries;
  uint64_t max_end = 0;
  for (const auto& [name, value] : header.Members()) {
    const std::string where = "safetensors: '" + path + "' tensor '" + name + "'";
    if (name == "__metadata__") {
      for (const auto& [k, v] : value.Members()) file.metadata.emplace_back(k, v.AsString());
      continue;
    }
    try {
      Entry e{name,
              NameToDtype(value.Find("dtype") ? value.Find("dtype")->AsString() : "", where),
              {},
              0,
              0};
      const Json* shape = value.Find("shape");
      const Json* offsets = value.Find("data_offsets");
      if (shape == nullptr || offsets == nullptr || offsets->Items().size() != 2) {
        throw std::runtime_error("needs shape and data_offsets [begin, end]");
      }
      int64_t numel = 1;
      for (const Json& s : shape->Items()) {
        if (s.AsInt() < 0) throw std::runtime_error("negative dimension");
        e.shape.push_back(s.AsInt());
        numel *= s.AsInt();
      }
      e.begin = static_cast<uint64_t>(offsets->Items()[0].AsInt());
      e.end = static_cast<uint64_t>(offsets->Items()[1].AsInt());
      const uint64_t expected = static_cast<uint64_t>(numel) * c10::elementSize(e.type);
      if (e.end < e.begin || e.end - e.begin != expected) {
        throw std::runtime_error(
            "data_offsets [" + std::to_string(e.begin) + ", " + std::to_string(e.end) + "] hold " +
            std::to_string(e.end - e.begin) + " bytes, shape needs " + std::to_string(expected));
      }
      if (e.end > data_size) {
        throw std::runtime_error("ends at byte " + std::to_string(e.end) + " of the data but the " +
                                 "file holds only " + std::to_string(data_size) +
                                 " data bytes (truncated)");
      }
      max_end = std::max(max_end, e.end);
      entries.push_back(e);
    } catch (const std::runtime_error& err) {
      const std::string msg = err.what();
      throw std::runtime_error(msg.rfind("safetensors:", 0) == 0 ? msg : where + ": " + msg);
    }
  }
  if (max_end != data_size) {
    throw std::runtime_error("safetensors: '" + path + "' has " + std::to_string(data_size) +
                             " data bytes, tensors cover " + std::to_string(max_end));
  }
  std::vector<char> buffer(data_size);
  in.read(buffer.data(), static_cast<std::streamsize>(data_size));
  if (!in) throw std::runtime_error("safetensors: read failed for '" + path + "'");
  for (const Entry& e : entries) {
    torch::Tensor t = torch::empty(e.shape, torch::TensorOptions().dtype(e.type));
    if (e.end > e.begin) std::memcpy(t.data_ptr(), buffer.data() + e.begin, e.end - e.begin);
    file.tensors.emplace_back(e.name, t);
  }
  return file;
}

void SaveModel(const std::string& path, FfdModel& model, const KeyValues& extra) {
  TensorFile file;
  file.metadata.emplace_back(kFormatKey, kWeightsFormat);
  file.metadata.emplace_back("format_version", "1");
  for (const auto& kv : ToKeyValues(model->config())) file.metadata.push_back(kv);
  for (const auto& kv : extra) file.metadata.push_back(kv);
  file.tensors = NamedState(model);
  WriteSafetensors(path, file);
}

namespace {

void CheckFormat(const TensorFile& file, const std::string& path) {
  const std::string* format = file.FindMetadata(kFormatKey);
  if (format == nullptr || *format != kWeightsFormat) {
    throw std::runtime_error("weights: '" + path + "' is not an FFD weights file (metadata " +
                             kFormatKey + " = '" + (format ? *format : std::string("<missing>")) +
                             "', expected '" + kWeightsFormat + "')");
  }
}

// Every tensor the model has must be in the file with the same shape and dtype, and nothing else.
std::vector<std::string> CheckWeights(const TensorFile& file, FfdModel& model) {
  std::vector<std::string> problems;
  std::map<std::string, const torch::Tensor*> stored;
  for (const auto& [name, t] : file.tensors) stored[name] = &t;
  for (const auto& [name, target] : NamedState(model)) {
    auto it = stored.find(name);
    if (it == stored.end()) {
      problems.push_back("missing tensor '" + name + "' " + ShapeText(target.sizes()));
      continue;
    }
    const torch::Tensor& src = *it->second;
    if (src.sizes() != target.sizes() || src.scalar_type() != target.scalar_type()) {
      problems.push_back("tensor '" + name + "': file has " + ShapeText(src.sizes()) + " " +
                         DtypeToName(src.scalar_type()) + ", model expects " +
                         ShapeText(target.sizes()) + " " + DtypeToName(target.scalar_type()));
    }
    stored.erase(it);
  }
  for (const auto& [name, t] : stored) {
    problems.push_back("unexpected tensor '" + name + "' " + ShapeText(t->sizes()));
  }
  return problems;
}

void ThrowIfProblems(const std::vector<std::string>& problems, const std::string& path) {
  if (problems.empty()) return;
  std::string msg = "weights: '" + path + "' does not match the model:";
  for (const std::string& p : problems) msg += "\n  " + p;
  throw std::runtime_error(msg);
}

void CopyWeights(const TensorFile& file, FfdModel& model) {
  torch::NoGradGuard no_grad;
  for (auto& [name, target] : NamedState(model)) target.copy_(*file.Find(name));
}

}  // namespace

FfdModel LoadModel(const std::string& path) {
  const TensorFile file = ReadSafetensors(path);
  CheckFormat(file, path);
  FfdModel model(ModelConfigFromKeyValues(file.metadata, path));
  ThrowIfProblems(CheckWeights(file, model), path);
  CopyWeights(file, model);
  return model;
}

void LoadWeights(const std::string& path, FfdModel& model) {
  const TensorFile file = ReadSafetensors(path);
  CheckFormat(file, path);
  std::vector<std::string> problems;
  try {
    const ModelConfig stored = ModelConfigFromKeyValues(file.metadata, path);
    for (const std::string& d : DiffConfigs(stored, model->config())) {
      problems.push_back("config " + d + " (file vs model)");
    }
  } catch (const std::invalid_argument& e) {
    problems.push_back(std::string("config: ") + e.what());
  }
  for (const std::string& p : CheckWeights(file, model)) problems.push_back(p);
  ThrowIfProblems(problems, path);
  CopyWeights(file, model);
}

}  // namespace ffd::detector
