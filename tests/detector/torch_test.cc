// LibTorch parts of the FFD core: model, delineation, decode, matcher, loss, weights, dataset, AP.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <stdexcept>

#include "detector/augment.h"
#include "detector/dataset.h"
#include "detector/matcher.h"
#include "detector/model.h"
#include "detector/safetensors.h"
#include "detector/trainer.h"

namespace ffd::detector {
namespace {

// A small model for fast tests: 64x64 input, narrow backbone.
ModelConfig TinyConfig() {
  ModelConfig c;
  c.image_width = 64;
  c.image_height = 64;
  c.backbone_layers = {1, 1, 1, 1, 1};
  c.backbone_channels = {4, 4, 8, 8, 16};
  c.queries_per_tile = 3;
  c.query_dim = 8;
  c.lor_repeats = 1;
  return c;
}

std::string TempPath(const std::string& name) {
  const std::string dir = std::filesystem::temp_directory_path().string() + "/ffd_detector_test_" +
                          std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

TEST(ModelTest, OutputShapesFollowTheTileSize) {
  torch::manual_seed(0);
  for (const char* downsample : {"conv", "pool"}) {
    for (int tile : {16, 32, 64}) {
      ModelConfig c;
      c.tile_size = tile;
      c.downsample = downsample;
      for (size_t s = 0; s < c.backbone_layers.size(); ++s) {
        const ModelConfig::StageSampling sampling = c.Sampling(s);
        EXPECT_EQ(sampling.conv_stride * sampling.pool, c.StageStrides()[s]);
        EXPECT_EQ(sampling.conv_stride, c.downsample == "conv" && c.StageStrides()[s] > 1 ? 2 : 1);
      }
      FfdModel model(c);
      model->eval();
      torch::NoGradGuard no_grad;
      const ModelOutput out = model->forward(torch::zeros({1, 3, 256, 320}));
      const int64_t nq = c.Layout().NumQueries();
      EXPECT_EQ(nq, (320 / tile) * (256 / tile) * 10);
      EXPECT_EQ(out.logits.sizes(), (std::vector<int64_t>{1, nq, 2}));
      EXPECT_EQ(out.boxes.sizes(), (std::vector<int64_t>{1, nq, 4}));
    }
  }
}

TEST(ModelTest, DefaultModelHasAboutThePapersParameterCount) {
  FfdModel model{ModelConfig()};
  const int64_t n = CountParameters(*model);
  // Paper: about 3.4 M at 32 px tiles, N_q = 800 (docs/detector.md explains d, N_g, r).
  EXPECT_GT(n, 3'300'000);
  EXPECT_LT(n, 3'600'000);
  const std::string summary = ModelSummary(model);
  EXPECT_NE(summary.find("N_q = 800"), std::string::npos) << summary;
  EXPECT_NE(summary.find(std::to_string(n)), std::string::npos) << summary;
}

TEST(ModelTest, DelineationFollowsTheQueryLayout) {
  QueryLayout layout;
  layout.image_width = 96;
  layout.image_height = 64;
  layout.queries_per_tile = 3;
  const int64_t d = 2, h_o = 2, w_o = 3;
  // t[b, slot * d + j, y, x] = 1000 * (y * w_o + x) + 10 * slot + j
  torch::Tensor t = torch::empty({1, 3 * d, h_o, w_o});
  for (int64_t slot = 0; slot < 3; ++slot) {
    for (int64_t j = 0; j < d; ++j) {
      for (int64_t y = 0; y < h_o; ++y) {
        for (int64_t x = 0; x < w_o; ++x) {
          t[0][slot * d + j][y][x] = 1000.0 * (y * w_o + x) + 10.0 * slot + j;
        }
      }
    }
  }
  const torch::Tensor q = Delineate(t, 3, d);
  ASSERT_EQ(q.size(1), layout.NumQueries());
  for (int query = 0; query < layout.NumQueries(); ++query) {
    for (int64_t j = 0; j < d; ++j) {
      EXPECT_EQ(q[0][query][j].item<float>(),
                1000.0f * layout.TileOfQuery(query) + 10.0f * layout.SlotOfQuery(query) + j);
    }
  }
}

TEST(ModelTest, TensorDecodeAgreesWithTheScalarCodec) {
  const QueryLayout layout;
  torch::manual_seed(3);
  torch::Tensor enc = torch::rand({2, layout.NumQueries(), 4});
  enc.slice(2, 2, 4).mul_(-3.0);
  const torch::Tensor dec = DecodeBoxes(enc, layout);
  for (int b = 0; b < 2; ++b) {
    for (int q = 0; q < layout.NumQueries(); q += 37) {
      const EncodedBox e{enc[b][q][0].item<float>(), enc[b][q][1].item<float>(),
                         enc[b][q][2].item<float>(), enc[b][q][3].item<float>()};
      const BoxF box = DecodeBox(e, layout, layout.TileOfQuery(q));
      EXPECT_NEAR(dec[b][q][0].item<float>(), box.x0, 1e-3);
      EXPECT_NEAR(dec[b][q][3].item<float>(), box.y1, 1e-3);
    }
  }
}

// Random predictions and ground truth with crowded tiles (more boxes than queries).
struct MatchFixture {
  QueryLayout layout;
  ModelOutput out;
  std::vector<std::vector<BoxF>> gt;
};

MatchFixture MakeMatchFixture(int boxes_per_image, uint32_t seed) {
  MatchFixture f;
  f.layout.queries_per_tile = 3;
  torch::manual_seed(seed);
  f.out.logits = torch::randn({2, f.layout.NumQueries(), 2});
  f.out.boxes = torch::randn({2, f.layout.NumQueries(), 4}) * 0.5;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int b = 0; b < 2; ++b) {
    std::vector<BoxF> boxes;
    for (int k = 0; k < boxes_per_image; ++k) {
      // Half the boxes crowd into tile 0 to overflow it.
      const float cx = k % 2 ? 2.f + 28.f * u(rng) : 320.f * u(rng);
      const float cy = k % 2 ? 2.f + 28.f * u(rng) : 256.f * u(rng);
      const float w = 3.f + 30.f * u(rng), h = 3.f + 30.f * u(rng);
      boxes.push_back({cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2});
    }
    f.gt.push_back(boxes);
  }
  return f;
}

TEST(MatcherTest, EveryGroundTruthIsMatchedOnceWithinItsTile) {
  const MatchFixture f = MakeMatchFixture(20, 5);
  const std::vector<ImageMatch> m = MatchTiled(f.out, f.gt, f.layout, {});
  ASSERT_EQ(m.size(), 2u);
  for (size_t b = 0; b < 2; ++b) {
    std::set<int64_t> queries, gts;
    std::map<int, int> per_tile, gt_per_tile;
    for (const BoxF& box : f.gt[b]) ++gt_per_tile[f.layout.TileAt(box.CenterX(), box.CenterY())];
    for (size_t k = 0; k < m[b].query.size(); ++k) {
      EXPECT_TRUE(queries.insert(m[b].query[k]).second) << "query used twice";
      EXPECT_TRUE(gts.insert(m[b].gt[k]).second) << "ground truth matched twice";
      const BoxF& box = f.gt[b][m[b].gt[k]];
      const int tile = f.layout.TileAt(box.CenterX(), box.CenterY());
      EXPECT_EQ(f.layout.TileOfQuery(static_cast<int>(m[b].query[k])), tile);
      ++per_tile[tile];
    }
    // A tile matches min(its ground truth, N_g); the rest are counted as unmatched.
    int expected_unmatched = 0;
    for (const auto& [tile, count] : gt_per_tile) {
      EXPECT_EQ(per_tile[tile], std::min(count, f.layout.queries_per_tile)) << "tile " << tile;
      expected_unmatched += std::max(0, count - f.layout.queries_per_tile);
    }
    EXPECT_GT(expected_unmatched, 0) << "the fixture should overflow tile 0";
    EXPECT_EQ(m[b].unmatched_gt, expected_unmatched);
    EXPECT_EQ(static_cast<int>(m[b].query.size()) + m[b].unmatched_gt,
              static_cast<int>(f.gt[b].size()));
  }
}

TEST(MatcherTest, GlobalMatchingIsNeverWorseThanTiled) {
  const MatchFixture f = MakeMatchFixture(6, 9);  // no overflow: both match everything
  const MatchCostConfig cost;
  const auto tiled = MatchTiled(f.out, f.gt, f.layout, cost);
  const auto global = MatchGlobal(f.out, f.gt, f.layout, cost);
  const LossConfig lc{1.0, 1.0, 1.0};
  for (size_t b = 0; b < 2; ++b) {
    EXPECT_EQ(global[b].query.size(), f.gt[b].size());
    EXPECT_EQ(std::set<int64_t>(global[b].query.begin(), global[b].query.end()).size(),
              f.gt[b].size());
  }
  // The matching cost summed over pairs equals the loss's per-pair terms, so compare box losses
  // scaled by the matched count, plus the -log p_fruit of the matched queries.
  auto pair_cost = [&](const std::vector<ImageMatch>& m) {
    const LossTerms t = ComputeLoss(f.out, m, f.gt, f.layout, lc);
    double nlf = 0.0;
    const torch::Tensor lp = torch::log_softmax(f.out.logits, 2);
    for (size_t b = 0; b < m.size(); ++b) {
      for (int64_t q : m[b].query) nlf -= lp[b][q][kFruitClass].item<double>();
    }
    return t.box.item<double>() * static_cast<double>(t.matched) + nlf;
  };
  EXPECT_LE(pair_cost(global), pair_cost(tiled) + 1e-4);
}

TEST(LossTest, PerfectBoxesGiveZeroBoxLossAndUnmatchedLearnBackground) {
  MatchFixture f = MakeMatchFixture(4, 11);
  const auto m = MatchTiled(f.out, f.gt, f.layout, {});
  // Put each matched query's box exactly on its target.
  for (size_t b = 0; b < 2; ++b) {
    for (size_t k = 0; k < m[b].query.size(); ++k) {
      const int q = static_cast<int>(m[b].query[k]);
      const EncodedBox e = EncodeBox(f.gt[b][m[b].gt[k]], f.layout, f.layout.TileOfQuery(q));
      for (int c = 0; c < 4; ++c) f.out.boxes[b][q][c] = e[c];
    }
  }
  const LossTerms t = ComputeLoss(f.out, m, f.gt, f.layout, {});
  EXPECT_NEAR(t.box.item<float>(), 0.f, 1e-6);
  EXPECT_EQ(t.matched, 8);
  // Confident, correct classes give a small classification loss.
  torch::Tensor logits = torch::zeros_like(f.out.logits);
  logits.select(2, kBackgroundClass).fill_(10.f);
  for (size_t b = 0; b < 2; ++b) {
    for (int64_t q : m[b].query) {
      logits[b][q][kBackgroundClass] = 0.f;
      logits[b][q][kFruitClass] = 10.f;
    }
  }
  f.out.logits = logits;
  EXPECT_LT(ComputeLoss(f.out, m, f.gt, f.layout, {}).classification.item<float>(), 1e-3f);
}

TEST(SafetensorsTest, RoundTripsEveryDtypeAndMetadata) {
  TensorFile file;
  file.metadata = {{"a", "1"}, {"b", "with \"quotes\"\n"}};
  file.tensors = {{"f32", torch::randn({3, 5})},
                  {"f64", torch::randn({2}, torch::kFloat64)},
                  {"u8", torch::randint(0, 255, {4, 4, 3}, torch::kUInt8)},
                  {"i64", torch::arange(7)},
                  {"i16", torch::arange(5).to(torch::kInt16)},
                  {"empty", torch::zeros({0, 4})}};
  const std::string path = TempPath("dtypes.safetensors");
  WriteSafetensors(path, file);
  const TensorFile back = ReadSafetensors(path);
  EXPECT_EQ(back.metadata, file.metadata);
  ASSERT_EQ(back.tensors.size(), file.tensors.size());
  for (size_t i = 0; i < file.tensors.size(); ++i) {
    EXPECT_EQ(back.tensors[i].first, file.tensors[i].first);
    EXPECT_TRUE(torch::equal(back.tensors[i].second, file.tensors[i].second))
        << file.tensors[i].first;
  }
}

TEST(WeightsTest, SaveLoadIsBitExact) {
  torch::manual_seed(4);
  FfdModel model(TinyConfig());
  {
    // Non-trivial batch-norm statistics, so buffers are checked too.
    model->train();
    torch::NoGradGuard no_grad;
    model->forward(torch::randn({2, 3, 64, 64}) * 3 + 1);
  }
  const std::string path = TempPath("tiny.safetensors");
  SaveModel(path, model, {{"note", "test"}});
  FfdModel loaded = LoadModel(path);
  const auto a = model->named_parameters(), b = loaded->named_parameters();
  ASSERT_EQ(a.size(), b.size());
  for (const auto& p : a) EXPECT_TRUE(torch::equal(p.value(), b[p.key()])) << p.key();
  for (const auto& buf : model->named_buffers()) {
    EXPECT_TRUE(torch::equal(buf.value(), loaded->named_buffers()[buf.key()])) << buf.key();
  }
  model->eval();
  loaded->eval();
  const torch::Tensor x = torch::randn({1, 3, 64, 64});
  EXPECT_TRUE(torch::equal(model->forward(x).boxes, loaded->forward(x).boxes));
}

TEST(WeightsTest, FilesWithoutDownsampleKeyLoadAsPooled) {
  // Weights written before model.downsample existed (the first shipped model) pooled after each
  // stage; they must keep loading as that architecture.
  ModelConfig c = TinyConfig();
  c.downsample = "pool";
  FfdModel model(c);
  const std::string path = TempPath("old.safetensors");
  SaveModel(path, model);
  TensorFile file = ReadSafetensors(path);
  const auto before = file.metadata.size();
  file.metadata.erase(std::remove_if(file.metadata.begin(), file.metadata.end(),
                                     [](const auto& kv) { return kv.first == "model.downsample"; }),
                      file.metadata.end());
  ASSERT_EQ(file.metadata.size(), before - 1);
  WriteSafetensors(path, file);
  FfdModel loaded = LoadModel(path);
  EXPECT_EQ(loaded->config().downsample, "pool");
  model->eval();
  loaded->eval();
  const torch::Tensor x = torch::randn({1, 3, 64, 64});
  EXPECT_TRUE(torch::equal(model->forward(x).boxes, loaded->forward(x).boxes));
}

// A header whose shape multiplies past 64 bits (2^32 x 2^32 x 2 float32 elements) once wrapped to
// a small number that matched its data offsets.
TEST(WeightsTest, AShapeThatOverflowsIsRefused) {
  for (const std::string shape :
       {"[4294967296, 4294967296, 2]", "[4294967296, 4294967296]", "[1000000, 1000000]"}) {
    std::string header =
        "{\"t\": {\"dtype\": \"F32\", \"shape\": " + shape + ", \"data_offsets\": [0, 0]}}";
    while ((header.size() + 8) % 8 != 0) header.push_back(' ');
    std::string bytes(8, '\0');
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((header.size() >> (8 * i)) & 0xFF);
    const std::string path = TempPath("overflow.safetensors");
    std::ofstream(path, std::ios::binary) << bytes << header;
    try {
      ReadSafetensors(path);
      ADD_FAILURE() << shape << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("tensor 't'"), std::string::npos) << e.what();
    }
  }
}

// The checkpoint is a pair written in an order that a kill cannot split (the weights, renamed
// last, name their optimiser state), and it resumes only the training config that wrote it.
TEST(CheckpointTest, ResumesOnlyTheSameTrainingConfigFromAMatchingPair) {
  TrainConfig tc;
  tc.out_dir = TempPath("checkpoint");
  std::filesystem::remove_all(tc.out_dir);
  tc.progress = false;
  Trainer(TinyConfig(), tc).SaveCheckpoint();
  const TensorFile file = ReadSafetensors(tc.out_dir + "/checkpoint.safetensors");
  ASSERT_NE(file.FindMetadata("optimizer_state"), nullptr);
  EXPECT_TRUE(std::filesystem::exists(tc.out_dir + "/" + *file.FindMetadata("optimizer_state")));
  EXPECT_TRUE(Trainer(TinyConfig(), tc).TryResume());
  TrainConfig longer = tc;
  longer.max_iterations = 1000;  // extending the run is fine
  EXPECT_TRUE(Trainer(TinyConfig(), longer).TryResume());
  TrainConfig other = tc;
  other.lr = 0.5;
  try {
    Trainer(TinyConfig(), other).TryResume();
    ADD_FAILURE() << "resumed with another learning rate";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("was trained with lr = "), std::string::npos) << what;
    EXPECT_NE(what.find("(now 0.5"), std::string::npos) << what;
  }
  std::filesystem::remove(tc.out_dir + "/" + *file.FindMetadata("optimizer_state"));
  EXPECT_THROW(Trainer(TinyConfig(), tc).TryResume(), std::runtime_error);
}

TEST(WeightsTest, TruncatedFileGivesAClearError) {
  FfdModel model(TinyConfig());
  const std::string path = TempPath("truncated.safetensors");
  SaveModel(path, model);
  const auto size = std::filesystem::file_size(path);
  for (const auto keep : {size - 100, size / 2, decltype(size){5}}) {
    std::filesystem::copy_file(path, path + ".cut",
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::resize_file(path + ".cut", keep);
    try {
      LoadModel(path + ".cut");
      FAIL() << "truncated file loaded";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
  }
}

TEST(WeightsTest, MismatchedModelNamesConfigKeysAndTensors) {
  FfdModel model(TinyConfig());
  const std::string path = TempPath("mismatch.safetensors");
  SaveModel(path, model);
  ModelConfig other = TinyConfig();
  other.query_dim = 12;
  FfdModel target(other);
  try {
    LoadWeights(path, target);
    FAIL() << "mismatched weights loaded";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("model.query_dim: 8 vs 12"), std::string::npos) << msg;
    EXPECT_NE(msg.find("tensor 'to_queries.weight'"), std::string::npos) << msg;
  }
  // A file with a tensor removed names it.
  TensorFile file = ReadSafetensors(path);
  file.tensors.erase(file.tensors.begin());
  const std::string missing_name = ReadSafetensors(path).tensors.front().first;
  WriteSafetensors(path + ".missing", file);
  try {
    LoadModel(path + ".missing");
    FAIL() << "incomplete weights loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing tensor '" + missing_name + "'"),
              std::string::npos)
        << e.what();
  }
  // A dataset file is not a weights file.
  SavePackedDataset(path + ".data", MakeDiscDataset({}));
  EXPECT_THROW(LoadModel(path + ".data"), std::runtime_error);
}

TEST(DatasetTest, DiscMasksMatchBoxesAndPackingRoundTrips) {
  DiscDatasetOptions o;
  o.count = 4;
  o.max_discs = 8;
  const PackedDataset data = MakeDiscDataset(o);
  for (int64_t i = 0; i < data.size(); ++i) {
    for (size_t k = 0; k < data.boxes[i].size(); ++k) {
      const torch::Tensor mask = data.instance_map[i].eq(data.instance_ids[i][k]);
      const torch::Tensor ys = mask.any(1).nonzero(), xs = mask.any(0).nonzero();
      const BoxF& b = data.boxes[i][k];
      EXPECT_EQ(xs.min().item<int64_t>(), static_cast<int64_t>(b.x0));
      EXPECT_EQ(xs.max().item<int64_t>() + 1, static_cast<int64_t>(b.x1));
      EXPECT_EQ(ys.min().item<int64_t>(), static_cast<int64_t>(b.y0));
      EXPECT_EQ(ys.max().item<int64_t>() + 1, static_cast<int64_t>(b.y1));
      for (size_t l = 0; l < k; ++l) EXPECT_FALSE(Overlaps(b, data.boxes[i][l]));
    }
  }
  const std::string path = TempPath("discs.safetensors");
  SavePackedDataset(path, data);
  const PackedDataset back = LoadPackedDataset(path);
  EXPECT_TRUE(torch::equal(back.images, data.images));
  EXPECT_TRUE(torch::equal(back.instance_map, data.instance_map));
  ASSERT_EQ(back.boxes.size(), data.boxes.size());
  for (size_t i = 0; i < data.boxes.size(); ++i) {
    ASSERT_EQ(back.boxes[i].size(), data.boxes[i].size());
    for (size_t k = 0; k < data.boxes[i].size(); ++k) {
      EXPECT_EQ(back.boxes[i][k].x1, data.boxes[i][k].x1);
    }
  }
  // Mirroring flips the boxes with the image.
  const Batch flipped = MakeBatch(data, {0}, {true});
  EXPECT_FLOAT_EQ(flipped.boxes[0][0].x1, 128.f - data.boxes[0][0].x0);
  EXPECT_TRUE(torch::equal(flipped.images[0], data.images[0].flip({1})));
}

Sample FirstDiscSample(int max_discs) {
  DiscDatasetOptions o;
  o.count = 1;
  o.max_discs = max_discs;
  o.min_discs = max_discs;
  o.seed = 17;
  const PackedDataset d = MakeDiscDataset(o);
  return {d.images[0], d.instance_map[0], d.boxes[0], d.instance_ids[0]};
}

TEST(AugmentTest, WarpedMirrorAndIntegerShiftAreExact) {
  const Sample s = FirstDiscSample(4);
  const int w = 128, h = 96;
  const Sample m = WarpSample(s, MakeAffine(w, h, true, 0.0, 1.0, 0.0, 0.0));
  EXPECT_TRUE(torch::equal(m.image, s.image.flip({1})));
  EXPECT_TRUE(torch::equal(m.instance_map, s.instance_map.flip({1})));
  ASSERT_EQ(m.boxes.size(), s.boxes.size());
  EXPECT_FLOAT_EQ(m.boxes[0].x0, w - s.boxes[0].x1);
  const Sample t = WarpSample(s, MakeAffine(w, h, false, 0.0, 1.0, 5.0, -3.0));
  // Output pixel (x, y) comes from input (x - 5, y + 3).
  EXPECT_TRUE(torch::equal(t.image.slice(0, 0, h - 3).slice(1, 5, w),
                           s.image.slice(0, 3, h).slice(1, 0, w - 5)));
}

TEST(AugmentTest, RandomAugmentationKeepsBoxesOnTheirMasks) {
  const Sample s = FirstDiscSample(6);
  AugmentOptions o;
  o.colour_p = 1.0;
  std::mt19937_64 rng(3);
  size_t kept = 0;
  for (int k = 0; k < 10; ++k) {
    const Sample a = Augment(s, o, rng);
    ASSERT_EQ(a.image.sizes(), s.image.sizes());
    for (size_t i = 0; i < a.boxes.size(); ++i) {
      const torch::Tensor mask = a.instance_map.eq(a.instance_ids[i]);
      const torch::Tensor ys = mask.any(1).nonzero(), xs = mask.any(0).nonzero();
      EXPECT_EQ(xs.min().item<int64_t>(), static_cast<int64_t>(a.boxes[i].x0));
      EXPECT_EQ(ys.max().item<int64_t>() + 1, static_cast<int64_t>(a.boxes[i].y1));
      EXPECT_GE(a.boxes[i].x0, 0.f);
      EXPECT_LE(a.boxes[i].x1, 128.f);
    }
    kept += a.boxes.size();
  }
  EXPECT_GT(kept, 30u);  // most of the 60 discs stay in view after a <= 50 px shift
}

TEST(AugmentTest, JpegQuantisationIsLossyOnDetailAndKeepsFlatColour) {
  torch::manual_seed(3);
  const torch::Tensor flat = torch::full({3, 24, 40}, 0.5f);
  EXPECT_LT((JpegQuantise(flat, 20) - flat).abs().max().item<float>(), 2.5f / 255);
  const torch::Tensor detail = torch::rand({3, 32, 48});
  const float err_q95 = (JpegQuantise(detail, 95) - detail).abs().mean().item<float>();
  const float err_q20 = (JpegQuantise(detail, 20) - detail).abs().mean().item<float>();
  EXPECT_LT(err_q95, err_q20);  // lower quality, larger error
  EXPECT_GT(err_q20, 0.05f);    // white noise does not survive quality 20
  EXPECT_EQ(JpegQuantise(detail, 50).sizes(), detail.sizes());
}

TEST(AugmentTest, SensorAugmentationIsSeededAndKeepsTheMeanOfANoisyFlatImage) {
  AugmentOptions o;
  o.sensor_p = 1.0;
  o.jpeg_quality_min = 94;  // keep the statistics readable
  o.exposure_stops = 0;
  const torch::Tensor flat = torch::full({3, 64, 64}, 0.4f);
  std::mt19937_64 a(7), b(7);
  const torch::Tensor x = SensorAugment(flat, o, a), y = SensorAugment(flat, o, b);
  EXPECT_TRUE(torch::equal(x, y));                   // same seed, same draws
  EXPECT_NEAR(x.mean().item<float>(), 0.4f, 0.01f);  // blur and zero-mean noise keep the mean
  o.sensor_p = 0.0;
  std::mt19937_64 c(7);
  EXPECT_TRUE(torch::equal(SensorAugment(flat, o, c), flat));
}

// The trainer's validation AP is the COCO evaluator's AP50 (what the results tables print): -1
// where there is no ground truth to find, a value in [0, 1] that the same weights repeat.
TEST(ApTest, ValidationApIsTheCocoEvaluatorsAp50) {
  TrainConfig tc;
  tc.progress = false;
  tc.out_dir = TempPath("val_ap");
  Trainer trainer(TinyConfig(), tc);
  DiscDatasetOptions o;
  o.count = 3;
  o.width = 64;
  o.height = 64;
  const PackedDataset data = MakeDiscDataset(o);
  const double ap = trainer.EvaluateAp50(data);
  EXPECT_GE(ap, 0.0);
  EXPECT_LE(ap, 1.0);
  EXPECT_EQ(trainer.EvaluateAp50(data, 2), ap) << "batching does not change it";
  o.min_discs = o.max_discs = 0;
  EXPECT_EQ(trainer.EvaluateAp50(MakeDiscDataset(o)), -1.0);
}

TEST(TrainerTest, CosineScheduleAndResumeContinueTheRun) {
  ModelConfig mc = TinyConfig();
  TrainConfig tc;
  tc.batch_size = 2;
  tc.max_iterations = 3;
  tc.progress = false;
  tc.out_dir = TempPath("resume_run");
  std::filesystem::remove_all(tc.out_dir);
  DiscDatasetOptions o;
  o.count = 4;
  o.width = 64;
  o.height = 64;
  const PackedDataset data = MakeDiscDataset(o);
  {
    Trainer t(mc, tc);
    EXPECT_DOUBLE_EQ(t.LrAt(0, 100), 1e-3);
    EXPECT_NEAR(t.LrAt(50, 100), 0.5e-3, 1e-12);
    EXPECT_NEAR(t.LrAt(100, 100), 0.0, 1e-12);
    t.Fit(data, &data);
    EXPECT_EQ(t.iteration(), 3);
  }
  EXPECT_TRUE(std::filesystem::exists(tc.out_dir + "/ffd.safetensors"));
  tc.max_iterations = 5;
  Trainer resumed(mc, tc);
  EXPECT_TRUE(resumed.TryResume());
  EXPECT_EQ(resumed.iteration(), 3);
  resumed.Fit(data, nullptr);
  EXPECT_EQ(resumed.iteration(), 5);
  // On-the-fly synthesis from fruit-free bases runs inside the loop.
  DiscDatasetOptions empty = o;
  empty.min_discs = empty.max_discs = 0;
  const PackedDataset bases = MakeDiscDataset(empty);
  tc.max_iterations = 2;
  tc.synthesis_p = 1.0;
  tc.out_dir = TempPath("synthesis_run");
  std::filesystem::remove_all(tc.out_dir);
  Trainer synth(mc, tc);
  synth.Fit(data, nullptr, &bases);
  EXPECT_EQ(synth.iteration(), 2);
  // A checkpoint of another model config is refused with the key named.
  ModelConfig other = mc;
  other.queries_per_tile = 4;
  Trainer wrong(other, tc);
  EXPECT_THROW(wrong.TryResume(), std::runtime_error);
}

}  // namespace
}  // namespace ffd::detector
