// The pieces renders are made of: leaf blades, cube-map directions, apple skins, and the domain
// randomisation of scene specs.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "scenes/dataset.h"
#include "scenes/mesh_builder.h"
#include "scenes/registry.h"
#include "scenes/textures.h"

namespace ffd::scenes {
namespace {

TEST(MeshBuilderTest, LeafBladeHasNormalsAndTexcoordsPerVertex) {
  MeshBuilder m;
  m.AddLeafBlade({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 0.08, 0.04, 0.003, 2, 3, 8);
  EXPECT_EQ(m.vertices(), 5);
  EXPECT_EQ(m.triangles(), 6);
  // 3 numbers per vertex for normals, 2 for texcoords, all within cell (2, 3) of the 8x8 atlas.
  std::istringstream normals(m.NormalText()), uv(m.TexcoordText());
  double x;
  int n = 0;
  while (normals >> x) ++n;
  EXPECT_EQ(n, 15);
  for (int i = 0; i < 5; ++i) {
    double u, v;
    ASSERT_TRUE(uv >> u >> v);
    EXPECT_GT(u, 2.0 / 8);
    EXPECT_LT(u, 3.0 / 8);
    EXPECT_GT(v, 3.0 / 8);
    EXPECT_LT(v, 4.0 / 8);
  }
}

TEST(MeshBuilderTest, PiecesWithAndWithoutTexcoordsDoNotMix) {
  MeshBuilder m;
  m.AddLeafBlade({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 0.08, 0.04, 0.003, 0, 0, 8);
  EXPECT_THROW(m.AddRod({0, 0, 0}, {0, 0, 1}, 0.01), std::logic_error);
}

TEST(CubeDirectionTest, FaceCentresLookAlongTheAxes) {
  const double expected[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                 {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    // The centre of an even-sized face lies between texels: average the four around it.
    double d[3] = {0, 0, 0};
    for (const int c : {7, 8}) {
      for (const int r : {7, 8}) {
        const auto v = CubeDirection(f, c, r, 16);
        for (int i = 0; i < 3; ++i) d[i] += v[i] / 4;
      }
    }
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(d[i], expected[f][i], 0.01) << "face " << f;
  }
}

double Red(const TextureImage& t, int col, int row) { return t.rgb[3 * (row * t.width + col)]; }
double Luma(const TextureImage& t, int col, int row) {
  const std::uint8_t* p = &t.rgb[3 * (row * t.width + col)];
  return 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2];
}

TEST(AppleSkinTest, BlushFacesPlusXAndTheStemCavityIsDark) {
  AppleSkin skin;
  skin.blush_cover = 0.5;
  skin.streaks = 0;
  const CubeFaces faces = AppleSkinTexture(32, skin, 7);
  // Blush side (+x, face 0) against the far side (-x, face 1): green channel lower (redder).
  double green_px = 0, green_mx = 0, luma_side = 0, luma_stem = 0;
  for (int r = 12; r < 20; ++r) {
    for (int c = 12; c < 20; ++c) {
      green_px += faces[0].rgb[3 * (r * 32 + c) + 1];
      green_mx += faces[1].rgb[3 * (r * 32 + c) + 1];
      luma_side += Luma(faces[1], c, r);  // -x, the unblushed side
      luma_stem += Luma(faces[4], c, r);  // +z, the stem cavity
    }
  }
  EXPECT_LT(green_px, 0.6 * green_mx);
  EXPECT_LT(luma_stem, 0.8 * luma_side);
  EXPECT_GT(Red(faces[0], 16, 16), 100);
}

// Half the randomised views zoomed, log-uniformly up to kMaxDatasetZoom; seeded.
TEST(DatasetZoomTest, HalfTheViewsZoomedWithinRangeAndSeeded) {
  int zoomed = 0;
  double log_sum = 0;
  for (int view = 0; view < 2000; ++view) {
    const double z = DatasetZoom(99, view);
    EXPECT_EQ(z, DatasetZoom(99, view));
    ASSERT_GE(z, 1.0);
    ASSERT_LE(z, kMaxDatasetZoom);
    if (z > 1.0) {
      ++zoomed;
      log_sum += std::log(z);
    }
  }
  EXPECT_NEAR(zoomed / 2000.0, 0.5, 0.04);
  EXPECT_NEAR(log_sum / zoomed, 0.5 * std::log(kMaxDatasetZoom), 0.03);
  // A zoom of z shrinks tan(fovy / 2) by z: the focal length grows by z.
  EXPECT_NEAR(std::tan(0.5 * ZoomedFovy(57.6, 2) * M_PI / 180),
              0.5 * std::tan(0.5 * 57.6 * M_PI / 180), 1e-12);
  EXPECT_NEAR(ZoomedFovy(57.6, 1), 57.6, 1e-12);
}

TEST(RandomizeSpecTest, DeterministicValidAndVaried) {
  for (const char* type : {"orchard", "farm"}) {
    const SceneSpec base = DefaultSpec(type);
    const SceneSpec a = RandomizeSpec(base, 11), b = RandomizeSpec(base, 11);
    EXPECT_EQ(SceneSpecToYaml(a), SceneSpecToYaml(b));
    EXPECT_NE(SceneSpecToYaml(a), SceneSpecToYaml(RandomizeSpec(base, 12)));
    EXPECT_NO_THROW(ValidateSceneSpec(a));
  }
  // Over many scenes: some overcast (clouds over 0.85) and some backlit (sun behind +-45 deg).
  int overcast = 0;
  for (int s = 0; s < 200; ++s)
    overcast += RandomizeSpec(DefaultSpec("orchard"), s).lighting.cloud_cover > 0.85;
  EXPECT_GT(overcast, 20);
  EXPECT_LT(overcast, 90);
}

}  // namespace
}  // namespace ffd::scenes
