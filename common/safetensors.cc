#include "common/safetensors.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

#include "common/file_io.h"

namespace ffd {
namespace {

// Insertion order kept: a file written twice from the same tensors is the same bytes, in the
// order the writer gave.
using Json = nlohmann::ordered_json;

constexpr std::uint64_t kMaxHeader = 100u << 20;  // 100 MB, as the reference implementation

bool LittleEndianHost() {
  const std::uint16_t x = 1;
  unsigned char c = 0;
  std::memcpy(&c, &x, 1);
  return c == 1;
}

void RequireLittleEndian() {
  if (!LittleEndianHost()) throw std::runtime_error("safetensors: big-endian hosts unsupported");
}

// Parses the header, refusing a key given twice in one object (the format's readers disagree
// on which one wins).
Json ParseHeader(const std::string& text, const std::string& path) {
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const auto callback = [&](int /*depth*/, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) keys.emplace_back();
    if (event == Json::parse_event_t::object_end) keys.pop_back();
    if (event == Json::parse_event_t::key && !keys.empty() &&
        !keys.back().insert(parsed.get<std::string>()).second && duplicate.empty()) {
      duplicate = parsed.get<std::string>();
    }
    return true;
  };
  Json header;
  try {
    header = Json::parse(text, callback);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("safetensors: '" + path + "' header: " + e.what());
  }
  if (!duplicate.empty())
    throw std::runtime_error("safetensors: '" + path + "' header: key '" + duplicate +
                             "' given twice");
  if (!header.is_object())
    throw std::runtime_error("safetensors: '" + path + "' header is not a JSON object");
  return header;
}

// One header entry, checked against the data section's size.
SafetensorsEntry ParseEntry(const std::string& name, const Json& value, std::uint64_t data_size) {
  SafetensorsEntry e;
  e.name = name;
  if (!value.is_object() || !value.contains("dtype") || !value["dtype"].is_string())
    throw std::runtime_error("needs a dtype name");
  e.dtype = value["dtype"].get<std::string>();
  const std::size_t element = SafetensorsDtypeSize(e.dtype);
  if (element == 0) throw std::runtime_error("unsupported dtype '" + e.dtype + "'");
  const Json* shape = value.contains("shape") ? &value["shape"] : nullptr;
  const Json* offsets = value.contains("data_offsets") ? &value["data_offsets"] : nullptr;
  if (shape == nullptr || !shape->is_array() || offsets == nullptr || !offsets->is_array() ||
      offsets->size() != 2 || !(*offsets)[0].is_number_unsigned() ||
      !(*offsets)[1].is_number_unsigned()) {
    throw std::runtime_error("needs shape and data_offsets [begin, end]");
  }
  if (shape->size() > 16) throw std::runtime_error("more than 16 dimensions");
  // Elements and bytes in uint64 with overflow checks: a shape from the file may multiply past
  // 64 bits (and would then pass the offsets check).
  std::uint64_t numel = 1;
  for (const Json& s : *shape) {
    if (!s.is_number_integer() || s.get<std::int64_t>() < 0)
      throw std::runtime_error("dimensions must be integers >= 0");
    const auto d = s.get<std::int64_t>();
    e.shape.push_back(d);
    if (__builtin_mul_overflow(numel, static_cast<std::uint64_t>(d), &numel))
      throw std::runtime_error("shape overflows 64 bits");
  }
  e.begin = (*offsets)[0].get<std::uint64_t>();
  e.end = (*offsets)[1].get<std::uint64_t>();
  std::uint64_t expected = 0;
  if (__builtin_mul_overflow(numel, element, &expected) || expected > data_size) {
    throw std::runtime_error("shape of " + std::to_string(numel) + " elements needs more than " +
                             "the file's " + std::to_string(data_size) + " data bytes");
  }
  if (e.end < e.begin || e.end - e.begin != expected) {
    throw std::runtime_error("data_offsets [" + std::to_string(e.begin) + ", " +
                             std::to_string(e.end) + "] hold " + std::to_string(e.end - e.begin) +
                             " bytes, shape needs " + std::to_string(expected));
  }
  if (e.end > data_size) {
    throw std::runtime_error("ends at byte " + std::to_string(e.end) +
                             " of the data but the file holds only " + std::to_string(data_size) +
                             " data bytes (truncated)");
  }
  return e;
}

}  // namespace

std::size_t SafetensorsDtypeSize(const std::string& dtype) {
  static const std::pair<const char*, std::size_t> kSizes[] = {
      {"F64", 8}, {"F32", 4}, {"F16", 2}, {"BF16", 2}, {"I64", 8},
      {"I32", 4}, {"I16", 2}, {"I8", 1},  {"U8", 1},   {"BOOL", 1}};
  for (const auto& [name, size] : kSizes) {
    if (dtype == name) return size;
  }
  return 0;
}

const SafetensorsEntry* SafetensorsFile::Find(const std::string& name) const {
  for (const SafetensorsEntry& e : tensors) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

const std::string* SafetensorsFile::FindMetadata(const std::string& key) const {
  for (const auto& [k, v] : metadata) {
    if (k == key) return &v;
  }
  return nullptr;
}

void WriteSafetensorsFile(const std::string& path, const std::vector<TensorBytes>& tensors,
                          const SafetensorsMetadata& metadata) {
  RequireLittleEndian();
  Json header = Json::object();
  if (!metadata.empty()) {
    Json meta = Json::object();
    for (const auto& [k, v] : metadata) meta[k] = v;
    header["__metadata__"] = meta;
  }
  std::uint64_t offset = 0;
  for (const TensorBytes& t : tensors) {
    if (t.name == "__metadata__" || header.contains(t.name))
      throw std::runtime_error("safetensors: duplicate or reserved tensor name '" + t.name + "'");
    std::uint64_t numel = 1;
    for (const std::int64_t d : t.shape) numel *= static_cast<std::uint64_t>(d);
    const std::size_t element = SafetensorsDtypeSize(t.dtype);
    if (element == 0)
      throw std::runtime_error("safetensors: tensor '" + t.name + "' has unsupported dtype '" +
                               t.dtype + "'");
    if (numel * element != t.bytes)
      throw std::runtime_error("safetensors: tensor '" + t.name + "' has " +
                               std::to_string(t.bytes) + " bytes, its shape needs " +
                               std::to_string(numel * element));
    header[t.name] = {
        {"dtype", t.dtype}, {"shape", t.shape}, {"data_offsets", {offset, offset + t.bytes}}};
    offset += t.bytes;
  }
  std::string text = header.dump();
  while ((text.size() + 8) % 8 != 0) text.push_back(' ');  // align the data to 8 bytes
  const std::uint64_t n = text.size();
  AtomicFile file(path);
  {
    std::ostream& out = file.stream();
    unsigned char len[8];
    for (int i = 0; i < 8; ++i) len[i] = static_cast<unsigned char>((n >> (8 * i)) & 0xFF);
    out.write(reinterpret_cast<const char*>(len), 8);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    for (const TensorBytes& t : tensors)
      out.write(static_cast<const char*>(t.data), static_cast<std::streamsize>(t.bytes));
  }
  file.Commit();
}

SafetensorsFile ReadSafetensorsHeader(const std::string& path) {
  RequireLittleEndian();
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error("safetensors: cannot open '" + path + "'");
  const auto file_size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  if (file_size < 8) {
    throw std::runtime_error("safetensors: '" + path + "' has " + std::to_string(file_size) +
                             " bytes, fewer than the 8-byte header length (truncated?)");
  }
  unsigned char len[8];
  in.read(reinterpret_cast<char*>(len), 8);
  std::uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<std::uint64_t>(len[i]) << (8 * i);
  if (n > kMaxHeader || n > file_size - 8) {
    throw std::runtime_error("safetensors: '" + path + "' header length " + std::to_string(n) +
                             " exceeds the file's remaining " + std::to_string(file_size - 8) +
                             " bytes (truncated or not a safetensors file)");
  }
  std::string text(n, '\0');
  in.read(text.data(), static_cast<std::streamsize>(n));
  const Json header = ParseHeader(text, path);
  const std::uint64_t data_size = file_size - 8 - n;
  SafetensorsFile file;
  std::uint64_t max_end = 0;
  for (const auto& [name, value] : header.items()) {
    if (name == "__metadata__") {
      if (!value.is_object())
        throw std::runtime_error("safetensors: '" + path + "' __metadata__ is not an object");
      for (const auto& [k, v] : value.items()) {
        if (!v.is_string())
          throw std::runtime_error("safetensors: '" + path + "' metadata '" + k +
                                   "' is not a string");
        file.metadata.emplace_back(k, v.get<std::string>());
      }
      continue;
    }
    try {
      file.tensors.push_back(ParseEntry(name, value, data_size));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("safetensors: '" + path + "' tensor '" + name + "': " + e.what());
    }
    max_end = std::max(max_end, file.tensors.back().end);
  }
  if (max_end != data_size) {
    throw std::runtime_error("safetensors: '" + path + "' has " + std::to_string(data_size) +
                             " data bytes, tensors cover " + std::to_string(max_end));
  }
  file.data_offset = 8 + n;
  return file;
}

// The bytes [begin, end) of the data section of `path`, which starts at `offset`, into `out`.
void ReadDataRange(const std::string& path, std::uint64_t offset, std::uint64_t begin,
                   std::uint64_t end, void* out) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset + begin));
  in.read(static_cast<char*>(out), static_cast<std::streamsize>(end - begin));
  if (!in) throw std::runtime_error("safetensors: read failed for '" + path + "'");
}

SafetensorsFile ReadSafetensorsFile(const std::string& path) {
  SafetensorsFile file = ReadSafetensorsHeader(path);
  std::uint64_t size = 0;  // the header check made the tensors cover the data section
  for (const SafetensorsEntry& e : file.tensors) size = std::max(size, e.end);
  file.data.resize(size);
  ReadDataRange(path, file.data_offset, 0, size, file.data.data());
  return file;
}

void ReadSafetensorsTensor(const std::string& path, const SafetensorsFile& header,
                           const SafetensorsEntry& entry, void* out) {
  ReadDataRange(path, header.data_offset, entry.begin, entry.end, out);
}

}  // namespace ffd
