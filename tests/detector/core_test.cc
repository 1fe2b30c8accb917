// Torch-free parts of the FFD core: query layout, box codec, assignment solver, config.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "detector/assignment.h"
#include "detector/box_codec.h"
#include "detector/config.h"
#include "detector/query_layout.h"
#include "ffdtb/source_dir.h"

namespace ffd::detector {
namespace {

TEST(QueryLayoutTest, IndicesRoundTrip) {
  const QueryLayout layout;  // 320x256, 32 px tiles, N_g = 10
  EXPECT_EQ(layout.NumTiles(), 80);
  EXPECT_EQ(layout.NumQueries(), 800);
  for (int q = 0; q < layout.NumQueries(); ++q) {
    EXPECT_EQ(layout.QueryIndex(layout.TileOfQuery(q), layout.SlotOfQuery(q)), q);
  }
  EXPECT_EQ(layout.TileAt(0.f, 0.f), 0);
  EXPECT_EQ(layout.TileAt(33.f, 1.f), 1);
  EXPECT_EQ(layout.TileAt(1.f, 33.f), layout.GridWidth());
  EXPECT_EQ(layout.TileAt(320.f, 256.f), layout.NumTiles() - 1);  // far border
  EXPECT_EQ(layout.TileAt(-1.f, 5.f), -1);
}

TEST(BoxCodecTest, RoundTripsRandomBoxesInEveryTileSize) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int tile_size : {16, 32, 64}) {
    QueryLayout layout;
    layout.tile_size = tile_size;
    for (int k = 0; k < 500; ++k) {
      const float w = 1.f + 100.f * u(rng), h = 1.f + 100.f * u(rng);
      const float cx = 320.f * u(rng), cy = 256.f * u(rng);
      const BoxF box{cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2};
      const int tile = layout.TileAt(cx, cy);
      const EncodedBox e = EncodeBox(box, layout, tile);
      // The centre lies in its own tile, so its offsets lie in [0, 1].
      EXPECT_GE(e[0], 0.f);
      EXPECT_LE(e[0], 1.f);
      EXPECT_GE(e[1], 0.f);
      EXPECT_LE(e[1], 1.f);
      EXPECT_NEAR(e[2], std::log(box.Width() / 320.f), 1e-5);  // box.Width() holds w rounded
      const BoxF back = DecodeBox(e, layout, tile);
      // float32 exp/log round trip: a few ulps of coordinates up to ~400 px.
      EXPECT_NEAR(back.x0, box.x0, 1e-3);
      EXPECT_NEAR(back.y0, box.y0, 1e-3);
      EXPECT_NEAR(back.x1, box.x1, 1e-3);
      EXPECT_NEAR(back.y1, box.y1, 1e-3);
    }
  }
}

TEST(BoxCodecTest, MatchesThePapersEquationOnAWorkedExample) {
  const QueryLayout layout;  // 320x256, tile 32
  // Tile (2, 1) = 12 has its corner at (64, 32). Box centre (80, 40), 32 x 16 px.
  const EncodedBox e = EncodeBox({64.f, 32.f, 96.f, 48.f}, layout, 12);
  EXPECT_FLOAT_EQ(e[0], 0.5f);   // (80 - 64) / 32
  EXPECT_FLOAT_EQ(e[1], 0.25f);  // (40 - 32) / 32
  EXPECT_FLOAT_EQ(e[2], std::log(32.f / 320.f));
  EXPECT_FLOAT_EQ(e[3], std::log(16.f / 256.f));
  EXPECT_THROW(EncodeBox({5.f, 5.f, 5.f, 9.f}, layout, 0), std::invalid_argument);
}

double BruteForce(const std::vector<double>& c, int rows, int cols) {
  // Enumerate injective maps from the smaller side into the larger.
  const bool tall = rows <= cols;
  const int n = tall ? rows : cols, m = tall ? cols : rows;
  std::vector<int> perm(m);
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double total = 0.0;
    for (int i = 0; i < n; ++i) total += tall ? c[i * cols + perm[i]] : c[perm[i] * cols + i];
    best = std::min(best, total);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(AssignmentTest, MatchesBruteForceOnRandomRectangularMatrices) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-5.0, 10.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 6), cols = 1 + static_cast<int>(rng() % 6);
    std::vector<double> c(static_cast<size_t>(rows) * cols);
    for (double& x : c) x = (trial % 3 == 0) ? std::round(u(rng)) : u(rng);  // ties every third
    const std::vector<int> a = SolveAssignment(c, rows, cols);
    ASSERT_EQ(static_cast<int>(a.size()), rows);
    std::vector<int> used(cols, 0);
    int assigned = 0;
    for (int r = 0; r < rows; ++r) {
      if (a[r] < 0) continue;
      ASSERT_LT(a[r], cols);
      EXPECT_EQ(used[a[r]]++, 0) << "column used twice";
      ++assigned;
    }
    EXPECT_EQ(assigned, std::min(rows, cols));
    EXPECT_NEAR(AssignmentCost(c, cols, a), BruteForce(c, rows, cols), 1e-9)
        << rows << "x" << cols << " trial " << trial;
  }
}

TEST(AssignmentTest, SolvesAHandWorkedThreeByFour) {
  // Row minima 1 (col 1), 2 (col 1), 3 (col 3): rows 0 and 1 compete for column 1; the optimum
  // gives it to row 1 (2) and row 0 takes column 0 (2): total 2 + 2 + 3 = 7.
  const std::vector<double> c = {2, 1, 9, 9,  //
                                 9, 2, 9, 9,  //
                                 9, 9, 9, 3};
  const std::vector<int> a = SolveAssignment(c, 3, 4);
  EXPECT_EQ(a, (std::vector<int>{0, 1, 3}));
  EXPECT_THROW(SolveAssignment({1.0, std::nan("")}, 1, 2), std::invalid_argument);
  EXPECT_THROW(SolveAssignment({1.0}, 1, 2), std::invalid_argument);
}

TEST(ConfigTest, ParsesKeyValuesAndRejectsUnknownKeysWithTheirLine) {
  ModelConfig model;
  TrainConfig train;
  ApplyConfigText("# c\nmodel:\n  tile_size: 64\nlr: 0.002  # inline\nmatcher: global\n", "t.yaml",
                  &model, &train);
  EXPECT_EQ(model.tile_size, 64);
  EXPECT_DOUBLE_EQ(train.lr, 0.002);
  EXPECT_EQ(train.matcher, "global");
  try {
    ApplyConfigText("lr: 1\nmodel:\n  tile_sise: 32\n", "t.yaml", &model, &train);
    FAIL() << "unknown key accepted";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("t.yaml:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("model.tile_sise"), std::string::npos) << msg;
    EXPECT_NE(msg.find("tile_size"), std::string::npos) << "lists valid keys: " << msg;
  }
  EXPECT_THROW(ApplyConfigText("model: {tile_size: 48}\n", "t.yaml", &model, &train),
               std::invalid_argument);
  EXPECT_THROW(ApplyConfigText("batch_size: eight\n", "t.yaml", &model, &train),
               std::invalid_argument);
  EXPECT_THROW(ApplyConfigText("lr: 0.1\nlr: 0.2\n", "t.yaml", &model, &train),
               std::invalid_argument)
      << "a key given twice";
}

TEST(ConfigTest, OverridesAreKeyValuesWithDottedModelKeysAndCommaLists) {
  ModelConfig model;
  TrainConfig train;
  ApplyOverride("model.backbone_channels=8,16,32,64,128", &model, &train);
  ApplyOverride("lr = 0.005", &model, &train);
  ApplyOverride("mirror=false", &model, &train);
  EXPECT_EQ(model.backbone_channels, (std::vector<int>{8, 16, 32, 64, 128}));
  EXPECT_DOUBLE_EQ(train.lr, 0.005);
  EXPECT_FALSE(train.mirror);
  try {
    ApplyOverride("model.query_dim=2", &model, &train);
    FAIL() << "out of range accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("model.query_dim: 2 is out of range; valid: [4, 4096]"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ApplyOverride("lr", &model, &train), std::invalid_argument);
  // The file written by FormatConfig loads back to the same keys.
  ModelConfig m2;
  TrainConfig t2;
  ApplyConfigText(FormatConfig(model, train), "printed", &m2, &t2);
  EXPECT_EQ(ToKeyValues(m2), ToKeyValues(model));
  EXPECT_EQ(ToKeyValues(t2), ToKeyValues(train));
}

// docs/detector.md carries the key table generated from the code (`ffdtb train --print-keys`).
TEST(ConfigTest, DocsTableMatchesTheCode) {
  std::ifstream in(FFDTB_SOURCE_DIR "/docs/detector.md");
  ASSERT_TRUE(in) << "docs/detector.md missing";
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(docs.find(ConfigMarkdownRows()), std::string::npos)
      << "regenerate the table in docs/detector.md with `ffdtb train --print-keys`";
}

TEST(ConfigTest, KeyValuesRoundTripAndDiffNamesKeys) {
  ModelConfig a;
  a.query_dim = 16;
  a.backbone_channels = {8, 16, 32, 64, 128};
  const ModelConfig b = ModelConfigFromKeyValues(ToKeyValues(a), "test");
  EXPECT_TRUE(DiffConfigs(a, b).empty());
  const std::vector<std::string> diff = DiffConfigs(a, ModelConfig());
  ASSERT_EQ(diff.size(), 2u);
  EXPECT_EQ(diff[0].rfind("model.backbone_channels", 0), 0u);
}

// A weights file's metadata sizes the model before any tensor is checked: absurd sizes are
// refused instead of allocating gigabytes, and numbers must be finite.
TEST(ConfigTest, ModelSizesFromAFileAreBounded) {
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"model.query_dim", "1000000"},
           {"model.lor_repeats", "100000"},
           {"model.ccgc_expansion", "4096"},
           {"model.box_ffn_layers", "1000"},
           {"model.backbone_channels", "8,16,32,64,1000000"},
           {"model.image_width", "1048576"}}) {
    KeyValues kv = ToKeyValues(ModelConfig());
    for (auto& [k, v] : kv)
      if (k == key) v = value;
    EXPECT_THROW(ModelConfigFromKeyValues(kv, "w.safetensors"), std::invalid_argument) << key;
  }
  ModelConfig model;
  TrainConfig train;
  for (const char* text : {"lr: .nan\n", "weight_decay: .inf\n", "box_weight: nan\n"})
    EXPECT_THROW(ApplyConfigText(text, "t.yaml", &model, &train), std::invalid_argument) << text;
}

TEST(ConfigTest, StageStridesGiveTheTileSize) {
  ModelConfig c;
  EXPECT_EQ(c.StageStrides(), (std::vector<int>{2, 2, 2, 2, 2}));
  c.tile_size = 16;
  EXPECT_EQ(c.StageStrides(), (std::vector<int>{2, 2, 2, 2, 1}));
  c.tile_size = 64;
  EXPECT_EQ(c.StageStrides(), (std::vector<int>{2, 2, 2, 2, 4}));
  c.tile_size = 8;
  EXPECT_EQ(c.StageStrides(), (std::vector<int>{2, 2, 2, 1, 1}));
}

}  // namespace
}  // namespace ffd::detector
