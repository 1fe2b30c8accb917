// The one safetensors reader and writer: round trips, and the malformed files it must refuse
// with a message that names the problem.
#include "common/safetensors.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffd {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ffd_safetensors_" + name)).string();
}

// A file of `header` (padded to 8 bytes) and `data` bytes, written by hand.
std::string WriteRaw(const std::string& name, std::string header, const std::string& data) {
  while ((header.size() + 8) % 8 != 0) header.push_back(' ');
  std::string length(8, '\0');
  for (int i = 0; i < 8; ++i) length[i] = static_cast<char>((header.size() >> (8 * i)) & 0xFF);
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << length << header << data;
  return path;
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadSafetensorsFile(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SafetensorsFileTest, RoundTripsTensorsInOrderAndMetadata) {
  const std::vector<float> w = {1, 2, 3, 4, 5, 6};
  const std::vector<std::uint8_t> u = {7, 8};
  const std::string path = TempPath("round_trip");
  WriteSafetensorsFile(path,
                       {{"w", "F32", {2, 3}, w.data(), w.size() * sizeof(float)},
                        {"a_second", "U8", {2}, u.data(), u.size()}},
                       {{"k", "a \"q\" \n"}, {"format", "test"}});
  const SafetensorsFile file = ReadSafetensorsFile(path);
  ASSERT_EQ(file.tensors.size(), 2u);
  EXPECT_EQ(file.tensors[0].name, "w") << "the writer's order, not sorted";
  EXPECT_EQ(file.tensors[0].shape, (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(reinterpret_cast<const float*>(file.Bytes(file.tensors[0]))[5], 6.f);
  ASSERT_NE(file.Find("a_second"), nullptr);
  EXPECT_EQ(file.Bytes(*file.Find("a_second"))[1], 8);
  ASSERT_NE(file.FindMetadata("k"), nullptr);
  EXPECT_EQ(*file.FindMetadata("k"), "a \"q\" \n");
  EXPECT_EQ(file.FindMetadata("missing"), nullptr);
  EXPECT_EQ((std::filesystem::file_size(path) - file.data.size()) % 8, 0u) << "8-byte aligned";
  // One tensor of the file without the rest: the header, then that tensor's bytes.
  const SafetensorsFile header = ReadSafetensorsHeader(path);
  EXPECT_TRUE(header.data.empty());
  EXPECT_EQ(header.data_offset, file.data_offset);
  std::vector<std::uint8_t> back(2);
  ReadSafetensorsTensor(path, header, *header.Find("a_second"), back.data());
  EXPECT_EQ(back, u);
}

TEST(SafetensorsFileTest, TheWriterRefusesWhatItCouldNotReadBack) {
  const std::vector<float> w = {1, 2};
  const std::string path = TempPath("refused");
  EXPECT_THROW(WriteSafetensorsFile(path, {{"w", "F32", {3}, w.data(), 8}}, {}),
               std::runtime_error);  // 3 floats need 12 bytes
  EXPECT_THROW(WriteSafetensorsFile(path, {{"w", "Q7", {2}, w.data(), 8}}, {}), std::runtime_error);
  EXPECT_THROW(WriteSafetensorsFile(
                   path, {{"w", "F32", {2}, w.data(), 8}, {"w", "F32", {2}, w.data(), 8}}, {}),
               std::runtime_error);
  EXPECT_THROW(WriteSafetensorsFile(path, {{"__metadata__", "F32", {2}, w.data(), 8}}, {}),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path)) << "nothing half written";
}

TEST(SafetensorsFileTest, MalformedHeadersAreRefusedByName) {
  const std::string ok = "{\"t\": {\"dtype\": \"F32\", \"shape\": [2], \"data_offsets\": [0, 8]}}";
  EXPECT_EQ(ErrorOf(WriteRaw("ok", ok, std::string(8, '\0'))), "");
  EXPECT_NE(ErrorOf(WriteRaw("dup", "{\"a\": 1, \"a\": 2}", "")).find("key 'a' given twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteRaw("bad_json", "{\"a\": [1, 2}", "")).find("header"), std::string::npos);
  EXPECT_NE(ErrorOf(WriteRaw("short", ok, std::string(4, '\0'))).find("tensor 't'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WriteRaw("extra", ok, std::string(12, '\0'))).find("tensors cover 8"),
            std::string::npos);
  const std::string dtype =
      "{\"t\": {\"dtype\": \"Q7\", \"shape\": [2], \"data_offsets\": [0, 8]}}";
  EXPECT_NE(ErrorOf(WriteRaw("dtype", dtype, std::string(8, '\0'))).find("unsupported dtype 'Q7'"),
            std::string::npos);
  const std::string overflow =
      "{\"t\": {\"dtype\": \"F32\", \"shape\": [4294967296, 4294967296, 2], "
      "\"data_offsets\": [0, 0]}}";
  EXPECT_NE(ErrorOf(WriteRaw("overflow", overflow, "")).find("tensor 't'"), std::string::npos);
  const std::string meta = "{\"__metadata__\": {\"k\": 3}}";
  EXPECT_NE(ErrorOf(WriteRaw("meta", meta, "")).find("metadata 'k'"), std::string::npos);
  std::ofstream(TempPath("tiny"), std::ios::binary) << "abc";
  EXPECT_NE(ErrorOf(TempPath("tiny")).find("truncated"), std::string::npos);
}

}  // namespace
}  // namespace ffd
