#include "eval/experiment/regress.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/file_io.h"
#include "ffdtb/source_dir.h"
#include "tests/eval/experiment/fake_episode.h"

namespace ffd::eval {
namespace {

namespace fs = std::filesystem;

class RegressTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ffdtb_regress_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scenarios");
    // 20 episodes x 5 target fruit per scenario: enough attempts for the test to see a halving.
    WriteFileAtomic((dir_ / "scenarios/a.yaml").string(),
                    "version: 1\nname: a\ntask: {target_fruit: 5}\nepisodes: {count: 20}\n");
    WriteFileAtomic((dir_ / "scenarios/b.yaml").string(),
                    "version: 1\nname: b\nscene: {type: farm}\ntask: {target_fruit: 5}\n"
                    "episodes: {first: 100, count: 20}\n");
    WriteFileAtomic((dir_ / "suite.yaml").string(),
                    "version: 1\nname: unit\nscenarios: [scenarios/a.yaml, scenarios/b.yaml]\n");
    suite_ = LoadSuite((dir_ / "suite.yaml").string());
    baseline_ = BaselineJson(suite_, RunSuite(suite_, testing::MakeFakeEpisodeFn(), 2));
  }
  void TearDown() override { fs::remove_all(dir_); }

  GateReport Gate(const testing::FakeEpisodeParams& params) {
    return CompareToBaseline(suite_, RunSuite(suite_, testing::MakeFakeEpisodeFn(params), 3),
                             baseline_);
  }

  fs::path dir_;
  Suite suite_;
  nlohmann::json baseline_;
};

TEST_F(RegressTest, SuiteLoadsWithDefaults) {
  EXPECT_EQ(suite_.name, "unit");
  EXPECT_EQ(suite_.alpha, 0.05);
  EXPECT_EQ(suite_.ap_margin, 0.05);
  ASSERT_EQ(suite_.scenarios.size(), 2u);
  EXPECT_EQ(baseline_["scenarios"]["a"]["attempts"], 100);
}

TEST_F(RegressTest, UnchangedBuildPasses) {
  const GateReport report = Gate({});
  EXPECT_FALSE(report.failed) << FormatGateReport(report);
  EXPECT_EQ(report.rows.size(), 10u);  // 2 scenarios x (success, picked, AP, AP_S) + 2 pooled
}

TEST_F(RegressTest, HalvedGraspSuccessFailsTheGate) {
  testing::FakeEpisodeParams halved;
  halved.success_probability = 0.35;  // a controller gain made badly wrong
  const GateReport report = Gate(halved);
  EXPECT_TRUE(report.failed);
  const std::string table = FormatGateReport(report);
  EXPECT_NE(table.find("FAIL  a"), std::string::npos) << table;
  EXPECT_NE(table.find("success"), std::string::npos);
  EXPECT_NE(table.find("regression gate: FAILED"), std::string::npos);
  for (const GateRow& row : report.rows) {
    if (row.metric == "AP") {
      EXPECT_FALSE(row.failed) << "detection did not change";
    }
  }
}

TEST_F(RegressTest, DetectorDroppingHalfItsBoxesFailsOnAp) {
  testing::FakeEpisodeParams dropped;
  dropped.box_keep = 0.45;
  const GateReport report = Gate(dropped);
  EXPECT_TRUE(report.failed);
  bool ap_failed = false;
  for (const GateRow& row : report.rows) {
    if (row.metric == "AP" && row.failed) ap_failed = true;
    if (row.metric == "success") {
      EXPECT_FALSE(row.failed) << "grasping did not change";
    }
  }
  EXPECT_TRUE(ap_failed) << FormatGateReport(report);
}

TEST_F(RegressTest, SmallDropWithinChancePasses) {
  testing::FakeEpisodeParams slightly;
  slightly.success_probability = 0.66;  // 4 points lower: well within chance at 100 attempts
  EXPECT_FALSE(Gate(slightly).failed);
}

TEST_F(RegressTest, UpdateWritesABaselineThatReadsBack) {
  const std::string path = (dir_ / "baseline.json").string();
  WriteFileAtomic(path, baseline_.dump(2));
  EXPECT_EQ(ReadBaseline(path), baseline_);
  EXPECT_THROW(ReadBaseline((dir_ / "missing.json").string()), std::runtime_error);
}

TEST_F(RegressTest, NewAndMissingScenariosAreReportedNotFailed) {
  nlohmann::json baseline = baseline_;
  baseline["scenarios"]["gone"] = baseline["scenarios"]["b"];
  baseline["scenarios"].erase("b");
  const GateReport report =
      CompareToBaseline(suite_, RunSuite(suite_, testing::MakeFakeEpisodeFn(), 1), baseline);
  EXPECT_FALSE(report.failed);
  const std::string table = FormatGateReport(report);
  EXPECT_NE(table.find("new scenario"), std::string::npos) << table;
  EXPECT_NE(table.find("in the baseline but not in the suite"), std::string::npos) << table;
}

TEST_F(RegressTest, DatasetApDropsBeyondTheMarginFailAndMissingDatasetsFail) {
  WriteFileAtomic((dir_ / "suite_ds.yaml").string(),
                  "version: 1\nname: unit\nscenarios: [scenarios/a.yaml]\ndatasets:\n"
                  "  - {name: photos, folder: data/photos, detector: color}\n");
  const Suite suite = LoadSuite((dir_ / "suite_ds.yaml").string());
  ASSERT_EQ(suite.datasets.size(), 1u);
  EXPECT_EQ(suite.datasets[0].folder, (dir_ / "data/photos").string());  // relative to the suite
  DatasetScore base;
  base.ap = 0.40, base.ap50 = 0.70, base.ap_s = 0.20;
  nlohmann::json baseline = {{"datasets", DatasetScoresJson({{"photos", base}})}};
  auto gate = [&](DatasetScore cand, const std::string& name = "photos") {
    GateReport report;
    CompareDatasets({{name, cand}}, baseline, 0.05, &report);
    return report;
  };
  DatasetScore same = base;
  same.ap = 0.36;  // within the 0.05 margin
  EXPECT_FALSE(gate(same).failed) << FormatGateReport(gate(same));
  DatasetScore worse = base;
  worse.ap50 = 0.60;
  const GateReport dropped = gate(worse);
  EXPECT_TRUE(dropped.failed);
  EXPECT_NE(FormatGateReport(dropped).find("AP50"), std::string::npos);
  const GateReport renamed = gate(base, "other");  // new in the suite and gone from the baseline
  EXPECT_TRUE(renamed.failed);
  EXPECT_NE(FormatGateReport(renamed).find("not in the baseline"), std::string::npos);
  EXPECT_NE(FormatGateReport(renamed).find("not in the suite"), std::string::npos);
}

TEST(ShippedSuiteTest, CiSuiteLoads) {
  const Suite suite = LoadSuite(FFDTB_SOURCE_DIR "/assets/scenarios/suites/ci.yaml");
  EXPECT_EQ(suite.name, "ci");
  EXPECT_GE(suite.scenarios.size(), 2u);
  for (const auto& s : suite.scenarios) EXPECT_LE(s.seeds.size(), 4u) << s.name << " is not short";
  ASSERT_EQ(suite.datasets.size(), 1u);  // the shipped FFD on real photos
  EXPECT_TRUE(fs::is_regular_file(suite.datasets[0].folder + "/annotations.json"));
  EXPECT_TRUE(fs::is_regular_file(suite.datasets[0].weights));
}

}  // namespace
}  // namespace ffd::eval
