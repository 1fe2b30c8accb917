// The torch-free packed-dataset writer against the detector core's reader, and
// `ffdtb render-dataset --format packed` end to end: boxes, instance maps and COCO agree.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "detector/dataset.h"
#include "eval/tool/packed_dataset.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ffdtb_packed_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(PackedDatasetWriter, DetectorCoreReadsBackEveryPixelBoxAndInstance) {
  const int w = 5, h = 4;
  PackedDatasetWriter writer(w, h, true);
  std::vector<unsigned char> rgb0(w * h * 3), rgb1(w * h * 3);
  for (size_t i = 0; i < rgb0.size(); ++i) {
    rgb0[i] = static_cast<unsigned char>(i);
    rgb1[i] = static_cast<unsigned char>(255 - i);
  }
  std::vector<std::int16_t> map0(w * h, 0), map1(w * h, 0);
  map0[6] = 1;
  map0[7] = 2;
  writer.AddImage(rgb0.data(), {{1, 1, 2, 2}, {2, 1, 3, 2}}, {1, 2}, map0.data());
  writer.AddImage(rgb1.data(), {}, {}, map1.data());
  const fs::path path = TempDir("roundtrip") / "data.safetensors";
  writer.Write(path.string());

  const detector::PackedDataset data = detector::LoadPackedDataset(path.string());
  ASSERT_EQ(data.size(), 2);
  EXPECT_EQ(data.Width(), w);
  EXPECT_EQ(data.Height(), h);
  EXPECT_EQ(0, std::memcmp(data.images[0].data_ptr<uint8_t>(), rgb0.data(), rgb0.size()));
  EXPECT_EQ(0, std::memcmp(data.images[1].data_ptr<uint8_t>(), rgb1.data(), rgb1.size()));
  ASSERT_EQ(data.boxes[0].size(), 2u);
  EXPECT_TRUE(data.boxes[1].empty());
  EXPECT_FLOAT_EQ(data.boxes[0][1].x0, 2);
  EXPECT_FLOAT_EQ(data.boxes[0][1].x1, 3);
  EXPECT_EQ(data.instance_ids[0], (std::vector<int>{1, 2}));
  EXPECT_EQ(data.instance_map[0][1][1].item<int16_t>(), 1);
  EXPECT_EQ(data.instance_map[0][1][2].item<int16_t>(), 2);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}

TEST(PackedDatasetWriter, RejectsInconsistentInput) {
  PackedDatasetWriter writer(2, 2, true);
  std::vector<unsigned char> rgb(12, 0);
  EXPECT_THROW(writer.AddImage(rgb.data(), {{0, 0, 1, 1}}, {}, nullptr), std::invalid_argument);
  EXPECT_THROW(writer.AddImage(rgb.data(), {}, {}, nullptr), std::invalid_argument);
  EXPECT_THROW(PackedDatasetWriter(0, 2, false), std::invalid_argument);
}

// Negative dimensions multiplied to a positive size that matched the offsets: each size is
// bounded before the product.
TEST(PackedImagesReader, RefusesNegativeAndHugeDimensions) {
  const fs::path dir = TempDir("dims");
  for (const std::string shape : {"[-1, -1, 2, 3]", "[1, -2, -2, 3]", "[1, 100000, 100000, 3]"}) {
    std::string header =
        "{\"__metadata__\": {\"format\": \"ffd-dataset\"}, \"images\": "
        "{\"dtype\": \"U8\", \"shape\": " +
        shape + ", \"data_offsets\": [0, 6]}}";
    std::string bytes(8, '\0');
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((header.size() >> (8 * i)) & 0xFF);
    const fs::path path = dir / "neg.safetensors";
    std::ofstream(path, std::ios::binary) << bytes << header << std::string(6, 'x');
    EXPECT_THROW(ReadPackedImages(path.string()), std::runtime_error) << shape;
  }
}

// Every non-ignored COCO annotation is a packed box, and each box is the extent of its instance.
TEST(RenderDatasetPacked, BoxesMatchInstanceMapsAndCoco) {
  const fs::path dir = TempDir("render");
  const std::string cmd = std::string(FFDTB_BIN) +
                          " render-dataset --preset harvest --split val --images 3 --format packed"
                          " --out " +
                          (dir / "d").string() + " > " + (dir / "log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(dir / "log").rdbuf();
  const detector::PackedDataset data =
      detector::LoadPackedDataset((dir / "d" / "data.safetensors").string());
  const detector::PackedDataset bases =
      detector::LoadPackedDataset((dir / "d" / "base.safetensors").string());
  nlohmann::json coco;
  std::ifstream(dir / "d" / "annotations.json") >> coco;
  ASSERT_EQ(data.size(), 3);
  ASSERT_EQ(bases.size(), 3);
  ASSERT_TRUE(data.instance_map.defined());
  size_t usable = 0, boxes = 0;
  for (const auto& a : coco["annotations"]) usable += a["ignore"].get<int>() == 0;
  for (int64_t i = 0; i < data.size(); ++i) {
    boxes += data.boxes[i].size();
    const torch::Tensor map_i = data.instance_map[i];
    auto map = map_i.accessor<int16_t, 2>();
    for (size_t k = 0; k < data.boxes[i].size(); ++k) {
      const int id = data.instance_ids[i][k];
      int x0 = 1 << 20, y0 = 1 << 20, x1 = -1, y1 = -1;
      for (int y = 0; y < data.Height(); ++y)
        for (int x = 0; x < data.Width(); ++x)
          if (map[y][x] == id) {
            x0 = std::min(x0, x), y0 = std::min(y0, y);
            x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
          }
      const ffd::BoxF& b = data.boxes[i][k];
      EXPECT_EQ(b.x0, x0);
      EXPECT_EQ(b.y0, y0);
      EXPECT_EQ(b.x1, x1);
      EXPECT_EQ(b.y1, y1);
    }
  }
  EXPECT_GT(boxes, 0u);
  EXPECT_EQ(boxes, usable);
  // The base views hide the fruit: they differ from the images where fruit are.
  EXPECT_FALSE(torch::equal(data.images, bases.images));
}

}  // namespace
}  // namespace ffd::eval
