#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "ffdtb/source_dir.h"
#include "scenes/registry.h"
#include "scenes/scene_spec.h"

namespace ffd::scenes {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    SceneSpecFromYaml(yaml, "test.yaml");
  } catch (const SpecError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneSpecTest, OutOfRangeValueNamesFileLineKeyAndRange) {
  const std::string error = ErrorOf("type: orchard\nfruit:\n  radius_mean: 0.5\n");
  EXPECT_NE(error.find("test.yaml:3"), std::string::npos) << error;
  EXPECT_NE(error.find("fruit.radius_mean"), std::string::npos) << error;
  EXPECT_NE(error.find("[0.005, 0.1] m"), std::string::npos) << error;
}

TEST(SceneSpecTest, ADuplicateKeyIsAnErrorWithItsLine) {
  EXPECT_EQ(ErrorOf("orchard:\n  rows: 2\n  rows: 30\n"), "test.yaml:3: key 'rows' given twice");
}

TEST(SceneSpecTest, NanAndInfinityAreOutOfRange) {
  for (const char* value : {".nan", ".inf", "-.inf"})
    EXPECT_NE(ErrorOf(std::string("fruit:\n  radius_mean: ") + value + "\n"), "") << value;
}

TEST(SceneSpecTest, UnknownKeyIsAnErrorListingValidKeys) {
  const std::string error = ErrorOf("orchard:\n  rows: 2\n  treez: 3\n");
  EXPECT_NE(error.find("test.yaml:3"), std::string::npos) << error;
  EXPECT_NE(error.find("orchard.treez"), std::string::npos) << error;
  EXPECT_NE(error.find("trees_per_row"), std::string::npos) << error;
}

TEST(SceneSpecTest, WrongTypeOfValueIsAnError) {
  const std::string error = ErrorOf("farm:\n  tiers: many\n");
  EXPECT_NE(error.find("farm.tiers"), std::string::npos) << error;
  EXPECT_NE(error.find("expected an integer"), std::string::npos) << error;
}

TEST(SceneSpecTest, CrossFieldConstraintIsChecked) {
  const std::string error =
      ErrorOf("fruit: {radius_min: 0.05, radius_max: 0.04, radius_mean: 0.045}\n");
  EXPECT_NE(error.find("radius_min <= radius_mean <= radius_max"), std::string::npos) << error;
}

TEST(SceneSpecTest, UnknownSceneTypeListsRegisteredOnes) {
  try {
    FindSceneType("greenhouse");
    FAIL() << "expected SpecError";
  } catch (const SpecError& e) {
    EXPECT_STREQ(e.what(), "Unknown scene type 'greenhouse'; registered: farm, orchard");
  }
  const std::string error = ErrorOf("type: greenhouse\n");
  EXPECT_NE(error.find("test.yaml:1"), std::string::npos) << error;
  EXPECT_NE(error.find("registered: farm, orchard"), std::string::npos) << error;
}

TEST(SceneSpecTest, RegistryIsSortedAndEveryTypeGeneratesItsDefault) {
  const auto& types = SceneTypes();
  ASSERT_GE(types.size(), 2u);
  for (size_t i = 1; i < types.size(); ++i) EXPECT_LT(types[i - 1].name, types[i].name);
  for (const auto& t : types) {
    const SceneSpec spec = DefaultSpec(t.name);
    EXPECT_EQ(spec.type, t.name);
    EXPECT_NO_THROW(ValidateSceneSpec(spec));
  }
}

TEST(SceneSpecTest, TypeSelectsDefaultsAndKeysOverrideThem) {
  const SceneSpec farm = SceneSpecFromYaml("type: farm\nfarm: {tiers: 2}\n");
  EXPECT_EQ(farm.type, "farm");
  EXPECT_EQ(farm.farm.tiers, 2);
  EXPECT_DOUBLE_EQ(farm.fruit.radius_mean, DefaultSpec("farm").fruit.radius_mean);
}

TEST(SceneSpecTest, YamlRoundTripAndOverrides) {
  SceneSpec spec = DefaultSpec("orchard");
  ApplyOverride(&spec, "orchard.rows=3");
  ApplyOverride(&spec, "lighting.sun_color=[0.9, 0.8, 0.7]");
  EXPECT_EQ(spec.orchard.rows, 3);
  EXPECT_DOUBLE_EQ(spec.lighting.sun_color[2], 0.7);
  const SceneSpec back = SceneSpecFromYaml(SceneSpecToYaml(spec));
  EXPECT_EQ(SceneSpecToYaml(back), SceneSpecToYaml(spec));
  EXPECT_THROW(ApplyOverride(&spec, "orchard.rows=0"), SpecError);
  EXPECT_THROW(ApplyOverride(&spec, "no_equals_sign"), SpecError);
}

TEST(SceneSpecTest, ValidateRejectsOutOfRangeSpecBuiltInCode) {
  SceneSpec spec = DefaultSpec("farm");
  spec.farm.tiers = 0;
  try {
    ValidateSceneSpec(spec, "code");
    FAIL() << "expected SpecError";
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("farm.tiers = 0 is not valid; valid: [1, 8]"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ffd::scenes

namespace ffd::scenes {
namespace {

// docs/scenes.md carries the key table generated from the code (`ffdtb scene keys`): one source.
TEST(SceneSpecTest, DocsTableMatchesTheCode) {
  std::ifstream in(FFDTB_SOURCE_DIR "/docs/scenes.md");
  ASSERT_TRUE(in) << "docs/scenes.md missing";
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(docs.find(SceneSpecMarkdownTable()), std::string::npos)
      << "regenerate the table in docs/scenes.md with `ffdtb scene keys`";
}

}  // namespace
}  // namespace ffd::scenes
