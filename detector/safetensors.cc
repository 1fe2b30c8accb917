#include "detector/safetensors.h"

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>

#include "common/safetensors.h"

namespace ffd::detector {
namespace {

constexpr const char* kFormatKey = "format";
constexpr const char* kWeightsFormat = "ffd-weights";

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

// Every dtype name the common reader accepts is one of these.
torch::ScalarType NameToDtype(const std::string& name) {
  for (const auto& d : kDtypes) {
    if (name == d.name) return d.type;
  }
  throw std::runtime_error("safetensors: unsupported dtype '" + name + "'");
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
  std::vector<torch::Tensor> data;  // CPU and contiguous, alive until the file is written
  std::vector<TensorBytes> tensors;
  for (const auto& [name, tensor] : file.tensors) {
    data.push_back(tensor.detach().to(torch::kCPU).contiguous());
    const torch::Tensor& t = data.back();
    tensors.push_back({name, DtypeToName(t.scalar_type()),
                       std::vector<int64_t>(t.sizes().begin(), t.sizes().end()), t.data_ptr(),
                       static_cast<size_t>(t.numel()) * t.element_size()});
  }
  WriteSafetensorsFile(path, tensors, file.metadata);
}

TensorFile ReadSafetensors(const std::string& path) {
  const SafetensorsFile raw = ReadSafetensorsFile(path);
  TensorFile file;
  file.metadata = raw.metadata;
  for (const SafetensorsEntry& e : raw.tensors) {
    torch::Tensor t = torch::empty(e.shape, torch::TensorOptions().dtype(NameToDtype(e.dtype)));
    if (e.end > e.begin) std::memcpy(t.data_ptr(), raw.Bytes(e), e.end - e.begin);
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
