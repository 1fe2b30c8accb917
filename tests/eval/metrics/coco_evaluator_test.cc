// COCO-style AP on cases small enough to work out by hand. Notation used in the comments:
//  - detections in score order, each TP (matched to counted ground truth), FP, or ig (ignored);
//  - rc/pr: cumulative recall and precision, pr = tp / (tp + fp + eps) with eps = 2^-52, so a
//    lone leading TP has precision 1/(1+eps) = 1 - 2.2e-16 (pycocotools' np.spacing(1));
//  - precision is made monotone from the right, then read at the 101 recall thresholds
//    r = 0, 0.01, ..., 1 at the first index with rc >= r; past the last rc it is 0;
//  - AP at one IoU threshold = mean over the 101 samples; AP = mean over the 10 thresholds.
// Tolerance 1e-12: the only inexact terms are the eps above and summation rounding (~1e-16).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "eval/metrics/coco_evaluator.h"
#include "eval/metrics/coco_summary.h"

namespace ffd::eval {
namespace {

constexpr double kTol = 1e-12;

GroundTruthBox Gt(int64_t image_id, Box box, int64_t category_id = 1) {
  GroundTruthBox g;
  g.id = 0;
  g.image_id = image_id;
  g.category_id = category_id;
  g.bbox = box;
  return g;
}

Detection Dt(int64_t image_id, Box box, double score, int64_t category_id = 1) {
  return {image_id, category_id, box, score};
}

// A w x h box with its top-left corner at (x, y).
Box At(double x, double y, double w = 20, double h = 20) { return {x, y, x + w, y + h}; }

EvalParams NoBreakdowns() {
  EvalParams params;
  params.visible_fraction_edges.clear();
  params.distance_edges_m.clear();
  return params;
}

double Stat(const EvalResult& result, const std::string& key) {
  for (const auto& line : Summarize(result)) {
    if (line.key == key) return line.value;
  }
  ADD_FAILURE() << "no summary line " << key;
  return -2;
}

TEST(CocoThresholds, MatchNumpyLinspaceBitForBit) {
  const auto iou = CocoIouThresholds();
  ASSERT_EQ(iou.size(), 10u);
  EXPECT_EQ(iou[0], 0.5);                 // COCOeval finds AP50 by iouThr == .5 ...
  EXPECT_EQ(iou[5], 0.75);                // ... and AP75 by == .75
  EXPECT_EQ(iou[8], 0.8999999999999999);  // numpy's 8 * (0.45 / 9) + 0.5, not 0.9
  const auto rec = CocoRecallThresholds();
  ASSERT_EQ(rec.size(), 101u);
  EXPECT_EQ(rec[50], 0.5);
  EXPECT_EQ(rec[70], 0.7000000000000001);  // 70 * 0.01
  EXPECT_EQ(rec[100], 1.0);
}

TEST(CocoEvaluator, PerfectDetectionsScoreOne) {
  // Three sizes (paper preset: 8x8 small, 20x20 medium, 40x40 large) on two images.
  Evaluator evaluator(NoBreakdowns());
  for (int64_t image = 1; image <= 2; ++image) {
    const std::vector<GroundTruthBox> gt = {Gt(image, At(0, 0, 8, 8)), Gt(image, At(50, 0, 20, 20)),
                                            Gt(image, At(100, 0, 40, 40))};
    std::vector<Detection> dt;
    for (size_t i = 0; i < gt.size(); ++i)
      dt.push_back(Dt(image, gt[i].bbox, 0.9 - 0.1 * i - 0.01 * image));
    evaluator.AddFrame(image, gt, dt);
  }
  const EvalResult result = evaluator.Evaluate();
  for (const char* key : {"AP", "AP50", "AP75", "AR10", "AR100"})
    EXPECT_NEAR(Stat(result, key), 1.0, kTol) << key;
  // Small/medium/large: one object per image each, both found: TP, TP -> pr (1 - eps, 1) -> 1.
  for (const char* key : {"AP_S", "AP_M", "AP_L", "AR_S", "AR_M", "AR_L"}) {
    EXPECT_NEAR(Stat(result, key), 1.0, kTol) << key;
  }
  EXPECT_NEAR(Stat(result, "AR1"), 1.0 / 3.0, kTol);  // one detection per image finds 1 of 3
}

TEST(CocoEvaluator, FalsePositiveBetweenTwoTruePositives) {
  // Two 20x20 objects; detections 0.9 exact on g1 (TP), 0.8 nowhere (FP), 0.7 exact on g2 (TP).
  //   rc = (0.5, 0.5, 1), pr = (1-eps, 0.5, 2/3) -> monotone (1-eps, 2/3, 2/3).
  //   r = 0.00..0.50 (51 samples) read index 0: 1; r = 0.51..1.00 (50 samples) read index 2: 2/3.
  //   AP_t = (51 + 50 * 2/3) / 101 = 84.333.../101 = 0.83498..., the same at every threshold.
  Evaluator evaluator(NoBreakdowns());
  evaluator.AddFrame(7, {Gt(7, At(0, 0)), Gt(7, At(100, 0))},
                     {Dt(7, At(0, 0), 0.9), Dt(7, At(300, 300), 0.8), Dt(7, At(100, 0), 0.7)});
  const EvalResult result = evaluator.Evaluate();
  const double expected = (51.0 + 50.0 * 2.0 / 3.0) / 101.0;
  EXPECT_NEAR(Stat(result, "AP"), expected, kTol);
  EXPECT_NEAR(Stat(result, "AP50"), expected, kTol);
  EXPECT_NEAR(Stat(result, "AR100"), 1.0, kTol);
  EXPECT_NEAR(Stat(result, "AR1"), 0.5, kTol);  // the 0.9 detection alone finds one of two
  const std::string line = FormatSummaryLine(result, Summarize(result)[0]);
  EXPECT_EQ(line,
            " Average Precision  (AP) @[ IoU=0.50:0.95 | area=   all | maxDets=100 ] = 0.835");
  EXPECT_EQ(FormatSummaryLine(result, Summarize(result)[9]),
            " Average Recall     (AR) @[ IoU=0.50:0.95 | area= small | maxDets=100 ] = -1.000");
}

TEST(CocoEvaluator, RemovingOneTruePositiveLowersApByTheMissingRecall) {
  // Four objects, four exact detections: AP 1. Without the lowest-scored one, rc = (.25,.5,.75),
  // precision 1 up to recall 0.75: samples r = 0.00..0.75 (76 of 101; 75 * 0.01 == 0.75) read 1,
  // the 25 above read 0, so AP = 76/101 and the drop is 25/101 = 0.2475...
  std::vector<GroundTruthBox> gt;
  std::vector<Detection> dt;
  for (int i = 0; i < 4; ++i) {
    gt.push_back(Gt(1, At(50.0 * i, 0)));
    dt.push_back(Dt(1, At(50.0 * i, 0), 0.9 - 0.1 * i));
  }
  Evaluator all(NoBreakdowns());
  all.AddFrame(1, gt, dt);
  dt.pop_back();
  Evaluator missing_one(NoBreakdowns());
  missing_one.AddFrame(1, gt, dt);
  const double full = Stat(all.Evaluate(), "AP"), reduced = Stat(missing_one.Evaluate(), "AP");
  EXPECT_NEAR(full, 1.0, kTol);
  EXPECT_NEAR(reduced, 76.0 / 101.0, kTol);
  EXPECT_NEAR(full - reduced, 25.0 / 101.0, kTol);
}

TEST(CocoEvaluator, RecallSevenTenthsMissesTheSampleAtPointSeven) {
  // Ten objects, the seven best-scored found exactly: rc ends at 7/10 = 0.69999999999999996, but
  // the 71st recall threshold is 70 * 0.01 = 0.70000000000000007 (numpy's linspace), so only the
  // samples r = 0.00..0.69 (70) read 1: AP = 70/101 = 0.693..., not 71/101 = 0.703.
  std::vector<GroundTruthBox> gt;
  std::vector<Detection> dt;
  for (int i = 0; i < 10; ++i) {
    gt.push_back(Gt(1, At(30.0 * i, 0)));
    if (i < 7) dt.push_back(Dt(1, At(30.0 * i, 0), 1.0 - 0.05 * i));
  }
  Evaluator evaluator(NoBreakdowns());
  evaluator.AddFrame(1, gt, dt);
  EXPECT_NEAR(Stat(evaluator.Evaluate(), "AP"), 70.0 / 101.0, kTol);
}

TEST(CocoEvaluator, GreedyMatchingTakesHighestIouInScoreOrder) {
  // Height 10 boxes, x intervals: g1 [0,10], g2 [6,16]; d1 [5,15] score 0.9, d2 [6,16] score 0.8.
  //   IoU(d1,g1) = 5/15 = 1/3, IoU(d1,g2) = 9/11 = 0.818, IoU(d2,g2) = 1, IoU(d2,g1) = 4/16.
  //   t <= 0.80 (7 thresholds): d1 takes g2 (TP), d2 finds g2 taken and g1 below t (FP):
  //     rc (.5,.5), pr (1-eps,.5) -> 51 samples of 1: AP_t = 51/101.
  //   t >= 0.85 (3 thresholds): d1 FP, d2 takes g2 (TP): rc (0,.5), pr (0,.5) -> monotone
  //     (.5,.5): 51 samples of 0.5: AP_t = 25.5/101.
  //   AP = (7 * 51 + 3 * 25.5) / 1010 = 433.5/1010 = 0.42920...; AP50 = AP75 = 51/101.
  Evaluator evaluator(NoBreakdowns());
  evaluator.AddFrame(1, {Gt(1, {0, 0, 10, 10}), Gt(1, {6, 0, 16, 10})},
                     {Dt(1, {5, 0, 15, 10}, 0.9), Dt(1, {6, 0, 16, 10}, 0.8)});
  const EvalResult result = evaluator.Evaluate();
  EXPECT_NEAR(Stat(result, "AP"), 433.5 / 1010.0, kTol);
  EXPECT_NEAR(Stat(result, "AP50"), 51.0 / 101.0, kTol);
  EXPECT_NEAR(Stat(result, "AP75"), 51.0 / 101.0, kTol);
}

TEST(CocoEvaluator, ShufflingInputWithDistinctScoresChangesNothing) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  struct Image {
    std::vector<GroundTruthBox> gt;
    std::vector<Detection> dt;
  };
  std::vector<Image> images(30);
  int serial = 0;
  for (int64_t i = 0; i < 30; ++i) {
    for (int g = 0; g < 12; ++g) {
      GroundTruthBox box =
          Gt(i, At(400 * u(rng), 300 * u(rng), 5 + 60 * u(rng), 5 + 60 * u(rng)), 1 + g % 2);
      box.iscrowd = g == 11;
      images[i].gt.push_back(box);
    }
    for (const auto& g : images[i].gt) {
      const double w = g.bbox.Width();
      images[i].dt.push_back(
          Dt(i, {g.bbox.x0 + 0.2 * w * u(rng), g.bbox.y0, g.bbox.x1 + 0.1 * w * u(rng), g.bbox.y1},
             0.001 * ++serial, g.category_id));
    }
    for (int d = 0; d < 8; ++d) {
      images[i].dt.push_back(
          Dt(i, At(400 * u(rng), 300 * u(rng), 30, 30), 0.001 * ++serial, 1 + d % 2));
    }
  }
  EvalParams params;
  params.max_dets = {1, 5, 15};  // cuts some images
  Evaluator ordered(params);
  for (int64_t i = 0; i < 30; ++i) ordered.AddFrame(i, images[i].gt, images[i].dt);
  std::vector<int64_t> frame_order(30);
  for (int64_t i = 0; i < 30; ++i) frame_order[i] = i;
  std::shuffle(frame_order.begin(), frame_order.end(), rng);
  Evaluator shuffled(params);
  for (int64_t i : frame_order) {
    std::shuffle(images[i].gt.begin(), images[i].gt.end(), rng);
    std::shuffle(images[i].dt.begin(), images[i].dt.end(), rng);
    shuffled.AddFrame(i, images[i].gt, images[i].dt);
  }
  const EvalResult a = ordered.Evaluate(), b = shuffled.Evaluate();
  EXPECT_EQ(a.precision, b.precision);  // bit for bit
  EXPECT_EQ(a.recall, b.recall);
  EXPECT_GT(Stat(a, "AP"), 0.05);  // the case is not trivially empty
}

TEST(CocoEvaluator, TiedScoresKeepInputOrder) {
  // One 20x20 object; two detections with score 0.5: dA exact (IoU 1), dB shifted 5 px
  // (IoU 300/500 = 0.6). In order (dA, dB): dA takes it at every threshold, dB is FP:
  //   rc (1,1), pr (1-eps, .5): AP = 1 - eps.
  // In order (dB, dA): t <= 0.6 (3 thresholds) the same, AP_t = 1; t >= 0.65 (7): dB FP, dA TP:
  //   rc (0,1), pr (0,.5) -> monotone (.5,.5): AP_t = 0.5.  AP = (3 + 7 * 0.5)/10 = 0.65.
  const std::vector<GroundTruthBox> gt = {Gt(1, At(0, 0))};
  const Detection da = Dt(1, At(0, 0), 0.5), db = Dt(1, At(5, 0), 0.5);
  Evaluator a_first(NoBreakdowns()), b_first(NoBreakdowns());
  a_first.AddFrame(1, gt, {da, db});
  b_first.AddFrame(1, gt, {db, da});
  EXPECT_NEAR(Stat(a_first.Evaluate(), "AP"), 1.0, kTol);
  EXPECT_NEAR(Stat(b_first.Evaluate(), "AP"), 0.65, kTol);
}

TEST(CocoEvaluator, TiedScoresAcrossImagesFollowImageIdOrder) {
  // Image 1: an FP at 0.5; image 2: a TP at 0.5; one object in each image. COCOeval concatenates
  // images by ascending id, so the tie sorts FP, TP: rc (0,.5), pr (0,.5) -> monotone (.5,.5):
  // 51 samples of 0.5: AP = 25.5/101. Adding frames in the other order changes nothing.
  Evaluator forward(NoBreakdowns()), backward(NoBreakdowns());
  const std::vector<GroundTruthBox> gt1 = {Gt(1, At(0, 0))}, gt2 = {Gt(2, At(0, 0))};
  const std::vector<Detection> dt1 = {Dt(1, At(200, 0), 0.5)}, dt2 = {Dt(2, At(0, 0), 0.5)};
  forward.AddFrame(1, gt1, dt1);
  forward.AddFrame(2, gt2, dt2);
  backward.AddFrame(2, gt2, dt2);
  backward.AddFrame(1, gt1, dt1);
  EXPECT_NEAR(Stat(forward.Evaluate(), "AP"), 25.5 / 101.0, kTol);
  EXPECT_EQ(forward.Evaluate().precision, backward.Evaluate().precision);
}

TEST(CocoEvaluator, CrowdRegionAbsorbsAnyNumberOfDetectionsByDetectionArea) {
  // A counted object g1 and a 100x100 crowd region. d2 (0.9) and d3 (0.8) are 20x20 inside the
  // crowd: crowd IoU = intersection / detection area = 1 (plain IoU would be 400/10000 = 0.04),
  // and a crowd can be matched again, so both are ignored; d1 (0.7) is exact on g1:
  //   ig, ig, TP: rc (0,0,1), pr (0,0,1-eps) -> monotone 1-eps everywhere: AP = 1.
  // Had the crowd been matched once: ig, FP, TP -> 0.5; had it been an object: FP, FP, TP -> 1/3.
  GroundTruthBox crowd = Gt(1, At(100, 100, 100, 100));
  crowd.iscrowd = true;
  Evaluator evaluator(NoBreakdowns());
  evaluator.AddFrame(1, {Gt(1, At(0, 0)), crowd},
                     {Dt(1, At(110, 110), 0.9), Dt(1, At(150, 150), 0.8), Dt(1, At(0, 0), 0.7)});
  const EvalResult result = evaluator.Evaluate();
  EXPECT_NEAR(Stat(result, "AP"), 1.0, kTol);
  EXPECT_EQ(result.NumGt(0, result.BucketIndex("all")), 1);  // the crowd is not counted
}

TEST(CocoEvaluator, IgnoredGroundTruthNeitherRewardsNorPenalises) {
  // g1 counted, g2 flagged ignore. d2 (0.95) exact on g2, d1 (0.9) exact on g1.
  //   Honouring the flag: ig, TP -> AP = 1 - eps.
  //   As pycocotools (flag dropped, g2 counted): TP, TP -> AP = 1 as well; but without d2 the
  //   object g2 is missed: recall 0.5 -> 51/101, while honouring the flag still gives 1.
  GroundTruthBox ignored = Gt(1, At(100, 0));
  ignored.ignore = true;
  const std::vector<GroundTruthBox> gt = {Gt(1, At(0, 0)), ignored};
  EvalParams honour = NoBreakdowns(), pycocotools = NoBreakdowns();
  pycocotools.honour_ignore_flag = false;
  Evaluator with_flag(honour), without_flag(pycocotools), with_flag_d1_only(honour);
  with_flag.AddFrame(1, gt, {Dt(1, At(100, 0), 0.95), Dt(1, At(0, 0), 0.9)});
  without_flag.AddFrame(1, gt, {Dt(1, At(0, 0), 0.9)});
  with_flag_d1_only.AddFrame(1, gt, {Dt(1, At(0, 0), 0.9)});
  EXPECT_NEAR(Stat(with_flag.Evaluate(), "AP"), 1.0, kTol);
  EXPECT_NEAR(Stat(with_flag_d1_only.Evaluate(), "AP"), 1.0, kTol);
  EXPECT_NEAR(Stat(without_flag.Evaluate(), "AP"), 51.0 / 101.0, kTol);
}

TEST(CocoEvaluator, ImageWithoutGroundTruthContributesFalsePositives) {
  // Image 1: one object found at 0.8; image 2: no objects, one detection at 0.9.
  //   FP (0.9), TP (0.8): rc (0,1), pr (0,.5) -> monotone (.5,.5): AP = 0.5 at every threshold.
  Evaluator evaluator(NoBreakdowns());
  evaluator.AddFrame(1, {Gt(1, At(0, 0))}, {Dt(1, At(0, 0), 0.8)});
  evaluator.AddFrame(2, {}, {Dt(2, At(0, 0), 0.9)});
  EXPECT_NEAR(Stat(evaluator.Evaluate(), "AP"), 0.5, kTol);
}

TEST(CocoEvaluator, ImageWithoutDetectionsLowersRecall) {
  // Two images with one object each, only the first detected: rc (0.5), pr (1-eps): samples
  // r = 0..0.5 (51) read 1-eps: AP = 51/101; AR = 0.5. An empty image changes nothing.
  Evaluator evaluator(NoBreakdowns());
  evaluator.AddFrame(1, {Gt(1, At(0, 0))}, {Dt(1, At(0, 0), 0.8)});
  evaluator.AddFrame(2, {Gt(2, At(0, 0))}, {});
  evaluator.AddFrame(3, {}, {});
  const EvalResult result = evaluator.Evaluate();
  EXPECT_NEAR(Stat(result, "AP"), 51.0 / 101.0, kTol);
  EXPECT_NEAR(Stat(result, "AR100"), 0.5, kTol);
  EXPECT_EQ(result.num_images, 3);
}

TEST(CocoEvaluator, MaxDetsCutsADenseImage) {
  // 20 objects, 20 exact detections with distinct scores, max_dets {1, 5, 10}:
  //   AR@1 = 1/20, AR@5 = 5/20, AR@10 = 10/20; AP (at max_dets[2] = 10): precision 1 up to recall
  //   0.5: 51/101. With the pycocotools headline (maxDets=100, not in the list) AP is -1.
  std::vector<GroundTruthBox> gt;
  std::vector<Detection> dt;
  for (int i = 0; i < 20; ++i) {
    gt.push_back(Gt(1, At(30.0 * i, 0)));
    dt.push_back(Dt(1, At(30.0 * i, 0), 1.0 - 0.01 * i));
  }
  EvalParams params = NoBreakdowns();
  params.max_dets = {1, 5, 10};
  Evaluator evaluator(params);
  evaluator.AddFrame(1, gt, dt);
  EvalResult result = evaluator.Evaluate();
  EXPECT_NEAR(Stat(result, "AR1"), 0.05, kTol);
  EXPECT_NEAR(Stat(result, "AR5"), 0.25, kTol);
  EXPECT_NEAR(Stat(result, "AR10"), 0.5, kTol);
  EXPECT_NEAR(Stat(result, "AP"), 51.0 / 101.0, kTol);
  EXPECT_EQ(result.num_dt[0], 10);
  result.params.headline_max_dets_100 = true;
  EXPECT_EQ(Summarize(result)[0].max_dets, 100);
  EXPECT_EQ(Stat(result, "AP"), -1.0);
  EXPECT_NEAR(Stat(result, "AP50"), 51.0 / 101.0, kTol);  // the other lines keep max_dets[2]
}

TEST(CocoEvaluator, EmptySizeBucketsAndCategoriesAreMinusOne) {
  // Only medium (20x20) objects: small and large have no counted ground truth -> -1, even with
  // a small false positive; category 2 has no ground truth -> -1 and left out of the mean.
  EvalParams params = NoBreakdowns();
  params.category_ids = {1, 2};
  Evaluator evaluator(params);
  evaluator.AddFrame(1, {Gt(1, At(0, 0))},
                     {Dt(1, At(0, 0), 0.9), Dt(1, At(100, 0, 5, 5), 0.8), Dt(1, At(0, 0), 0.7, 2)});
  const EvalResult result = evaluator.Evaluate();
  for (const char* key : {"AP_S", "AP_L", "AR_S", "AR_L"})
    EXPECT_EQ(Stat(result, key), -1.0) << key;
  EXPECT_NEAR(Stat(result, "AP_M"), 1.0, kTol);
  EXPECT_EQ(CategoryAp(result, 1, result.BucketIndex("all"), 2), -1.0);
  // "all": TP, FP(small) -> rc (1,1), pr (1-eps,.5) -> AP = 1 - eps, category 2 not averaged in.
  EXPECT_NEAR(Stat(result, "AP"), 1.0, kTol);
}

TEST(CocoEvaluator, UnmatchedDetectionOutsideAreaBucketIsIgnored) {
  // A large (40x40) object found at 0.8 and a small 5x5 FP at 0.9.
  //   all: FP, TP -> rc (0,1), pr (0,.5) -> AP 0.5.  large: the small FP is outside -> ig, TP -> 1.
  Evaluator evaluator(NoBreakdowns());
  evaluator.AddFrame(1, {Gt(1, At(0, 0, 40, 40))},
                     {Dt(1, At(200, 0, 5, 5), 0.9), Dt(1, At(0, 0, 40, 40), 0.8)});
  const EvalResult result = evaluator.Evaluate();
  EXPECT_NEAR(Stat(result, "AP"), 0.5, kTol);
  EXPECT_NEAR(Stat(result, "AP_L"), 1.0, kTol);
}

TEST(CocoEvaluator, NothingEvaluatedGivesMinusOneEverywhere) {
  Evaluator evaluator;
  evaluator.AddFrame(1, {}, {});
  const EvalResult result = evaluator.Evaluate();
  EXPECT_EQ(result.K(), 0);
  for (const auto& line : Summarize(result)) EXPECT_EQ(line.value, -1.0) << line.key;
}

TEST(AreaBuckets, BoundariesFollowEachPreset) {
  // coco: COCOeval's closed intervals, so 32^2 is small and medium; paper: (10^2, 30^2] half-open.
  const auto coco = AreaBuckets(SizePreset::kCoco), paper = AreaBuckets(SizePreset::kPaper);
  EXPECT_TRUE(coco[1].Contains(1024) && coco[2].Contains(1024));
  EXPECT_TRUE(coco[2].Contains(9216) && coco[3].Contains(9216));
  EXPECT_TRUE(paper[1].Contains(100) && !paper[2].Contains(100));
  EXPECT_TRUE(paper[2].Contains(900) && !paper[3].Contains(900));
  EXPECT_TRUE(paper[3].Contains(900.5));
  EXPECT_FALSE(coco[0].Contains(1e10 + 1e-3 * 1e10));  // "all" ends at 1e5^2, as in COCOeval
  // An object of area exactly 1024 is counted in both coco buckets.
  EvalParams params = NoBreakdowns();
  params.area_buckets = coco;
  Evaluator evaluator(params);
  evaluator.AddFrame(1, {Gt(1, At(0, 0, 32, 32))}, {});
  const EvalResult result = evaluator.Evaluate();
  EXPECT_EQ(result.NumGt(0, result.BucketIndex("small")), 1);
  EXPECT_EQ(result.NumGt(0, result.BucketIndex("medium")), 1);
  EXPECT_EQ(result.NumGt(0, result.BucketIndex("large")), 0);
}

TEST(CocoEvaluator, VisibleFractionBinsIgnoreOtherGroundTruthButCountEveryFalsePositive) {
  // g1 visible 0.9, g2 visible 0.1; detections 0.9 exact g1, 0.8 nowhere, 0.7 exact g2.
  //   bin [0.75, 1]: g2 ignored -> TP, FP, ig -> rc (1,1,1): AP = 1 - eps.
  //   bin [0, 0.25): g1 ignored -> ig, FP, TP -> rc (0,0,1), pr (0,0,.5): AP = 0.5.
  //   bins [0.25, 0.5) and [0.5, 0.75): no ground truth -> -1. Distance: none given -> -1.
  GroundTruthBox g1 = Gt(1, At(0, 0)), g2 = Gt(1, At(100, 0));
  g1.visible_fraction = 0.9;
  g2.visible_fraction = 0.1;
  Evaluator evaluator;  // default bins
  evaluator.AddFrame(1, {g1, g2},
                     {Dt(1, At(0, 0), 0.9), Dt(1, At(300, 300), 0.8), Dt(1, At(100, 0), 0.7)});
  const auto bins = Breakdown(evaluator.Evaluate(), BucketAttribute::kVisibleFraction);
  ASSERT_EQ(bins.size(), 4u);
  EXPECT_EQ(bins[0].interval, "[0, 0.25)");
  EXPECT_NEAR(bins[0].ap, 0.5, kTol);
  EXPECT_EQ(bins[1].ap, -1.0);
  EXPECT_EQ(bins[2].ap, -1.0);
  EXPECT_EQ(bins[3].interval, "[0.75, 1]");
  EXPECT_NEAR(bins[3].ap, 1.0, kTol);
  EXPECT_EQ(bins[3].num_gt, 1);
  for (const auto& bin : Breakdown(evaluator.Evaluate(), BucketAttribute::kDistance))
    EXPECT_EQ(bin.ap, -1.0);
}

TEST(CocoEvaluator, RejectsBadBoxesAndScoresWithoutChangingState) {
  Evaluator evaluator(NoBreakdowns());
  evaluator.AddFrame(1, {Gt(1, At(0, 0))}, {Dt(1, At(0, 0), 0.9)});
  const double nan = std::nan("");
  auto expect_error = [&](const std::vector<GroundTruthBox>& gt, const std::vector<Detection>& dt,
                          const std::string& needle) {
    try {
      evaluator.AddFrame(2, gt, dt);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error({}, {Dt(2, {nan, 0, 10, 10}, 0.5)}, "image 2, detection 0: bbox must be finite");
  expect_error({}, {Dt(2, {10, 0, 5, 10}, 0.5)}, "width -5");
  expect_error({}, {Dt(2, At(0, 0), nan)}, "score must be finite and >= 0, got nan");
  expect_error({}, {Dt(2, At(0, 0), -0.5)}, "got -0.5");
  expect_error({Gt(2, {0, 0, 10, -1})}, {}, "ground truth 0: bbox");
  expect_error({Gt(3, At(0, 0))}, {}, "image_id is 3, expected 2");
  expect_error({Gt(1, At(0, 0))}, {}, "image_id is 1, expected 2");
  try {
    evaluator.AddFrame(1, {}, {});
    ADD_FAILURE() << "a repeated image was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "image 1 was already added");
  }
  EXPECT_EQ(evaluator.num_images(), 1);  // nothing of the failed frames was kept
  EXPECT_NEAR(Stat(evaluator.Evaluate(), "AP"), 1.0, kTol);
}

TEST(EvalParams, RejectsBadMaxDetsWithTheValues) {
  EvalParams params;
  params.max_dets = {1, 100, 10};
  try {
    Evaluator evaluator(params);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("got {1, 100, 10}"), std::string::npos) << e.what();
  }
}

TEST(NumpyPairwiseSum, MatchesNumpyBlockOrder) {
  // Below 8 values numpy adds left to right; from 8 to 128 it keeps 8 partial sums. With values
  // 1e16 and 1 the order is visible: left to right 1e16 + 1 + ... loses each 1.
  std::vector<double> v = {1e16, 1, 1, 1, 1, 1, 1, 1};
  // 8 accumulators: r0 = 1e16, r1..r7 = 1; ((r0+r1)+(r2+r3)) + ((r4+r5)+(r6+r7)) = 1e16 + 2 + 4.
  EXPECT_EQ(NumpyPairwiseSum(v.data(), v.size()), 1e16 + 6);
  EXPECT_EQ(NumpyPairwiseSum(v.data(), 7), 1e16);  // left to right: every +1 rounds away
}

}  // namespace
}  // namespace ffd::eval
