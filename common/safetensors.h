// safetensors files (https://github.com/huggingface/safetensors), read and written here without
// LibTorch: the one implementation behind FFD's weights (detector/safetensors.h turns its tensors
// into torch::Tensor) and the packed datasets (eval/tool/packed_dataset.h). The layout: an 8-byte
// little-endian header length N, N bytes of JSON
//   {"name": {"dtype": "F32", "shape": [..], "data_offsets": [begin, end]}, ...,
//    "__metadata__": {"key": "value", ...}}
// then the raw little-endian tensor bytes, offsets relative to the end of the header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ffd {

using SafetensorsMetadata = std::vector<std::pair<std::string, std::string>>;

// Bytes per element of a safetensors dtype name (F64 F32 F16 BF16 I64 I32 I16 I8 U8 BOOL); 0 for
// any other name.
std::size_t SafetensorsDtypeSize(const std::string& dtype);

// One tensor to write: its bytes stay the caller's until WriteSafetensorsFile returns.
struct TensorBytes {
  std::string name;
  std::string dtype;
  std::vector<std::int64_t> shape;
  const void* data = nullptr;
  std::size_t bytes = 0;  // must be the shape's element count times the dtype's size
};

// Writes `path` atomically (a temporary file, then a rename), tensors in the order given, the
// header padded so the data starts 8-byte aligned. Throws std::runtime_error naming the path, a
// duplicate or reserved name, an unknown dtype or a byte count that does not fit the shape.
void WriteSafetensorsFile(const std::string& path, const std::vector<TensorBytes>& tensors,
                          const SafetensorsMetadata& metadata);

// A tensor as the header describes it; its bytes are [begin, end) of the data section.
struct SafetensorsEntry {
  std::string name;
  std::string dtype;
  std::vector<std::int64_t> shape;
  std::uint64_t begin = 0, end = 0;
};

// A file: the header's tensors in file order, the metadata and (ReadSafetensorsFile) the data
// section.
struct SafetensorsFile {
  std::vector<SafetensorsEntry> tensors;
  SafetensorsMetadata metadata;
  std::uint64_t data_offset = 0;  // bytes from the file's start to its data section
  std::vector<char> data;         // empty from ReadSafetensorsHeader

  const SafetensorsEntry* Find(const std::string& name) const;
  const std::string* FindMetadata(const std::string& key) const;
  const char* Bytes(const SafetensorsEntry& entry) const { return data.data() + entry.begin; }
};

// Reads and validates the whole file: a header of at most 100 MB, known dtypes, shapes whose
// bytes match their offsets, offsets inside the file, and tensors that cover the data section.
// A truncated or malformed file throws std::runtime_error saying what was expected and found.
SafetensorsFile ReadSafetensorsFile(const std::string& path);
// The same checks with the header alone (no data read), for readers that want one tensor of a
// large file: then ReadSafetensorsTensor reads that tensor's end - begin bytes into `out`.
SafetensorsFile ReadSafetensorsHeader(const std::string& path);
void ReadSafetensorsTensor(const std::string& path, const SafetensorsFile& header,
                           const SafetensorsEntry& entry, void* out);

}  // namespace ffd
