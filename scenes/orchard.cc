// The orchard: rows of apple trees on grass under a sky, the vehicle starting in an aisle.
// Per tree: a trunk and main branches (capsules, static structure), a dark inner canopy volume
// (one ellipsoid per lobe, so the crown is opaque without tens of thousands of leaves), the
// leaves at real size in one merged mesh (colours from a leaf atlas texture), flowers and
// fruit-coloured spots in two more, stems and twigs in one, and one textured sphere geom per fruit.
#include <algorithm>
#include <cmath>

#include "scenes/generators.h"
#include "scenes/mjcf_writer.h"
#include "scenes/registry.h"
#include "scenes/seeds.h"
#include "scenes/textures.h"

namespace ffd::scenes {
namespace {

using Eigen::Vector3d;

constexpr int kLeafCells = 8;            // leaf atlas: 8 x 8 leaf colours
constexpr double kLeavesPerTree = 1500;  // at orchard.leaf_density 1
constexpr double kOuterLeaves = 1.1;     // x the crown's lobes: the outermost leaves

// Uniform direction on the unit sphere.
Vector3d RandomDirection(Rng& rng) {
  const double z = rng.Uniform(-1, 1), phi = rng.Uniform(0, 2 * M_PI);
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// One ellipsoid of a crown; a crown is a main lobe and smaller side lobes (irregular outline).
struct Lobe {
  Vector3d center;  // m
  Vector3d radii;   // m, semi-axes
  double Scaled(const Vector3d& p) const { return (p - center).cwiseQuotient(radii).norm(); }
};

struct Tree {
  Vector3d base;            // m, trunk foot
  Vector3d center;          // m, centre of the main lobe
  Vector3d radii;           // m, semi-axes of the main lobe
  std::vector<Lobe> lobes;  // main lobe first
};

// Point on (scale x) the canopy ellipsoid in direction d.
Vector3d OnCanopy(const Tree& t, const Vector3d& d, double scale) {
  return t.center + scale * t.radii.cwiseProduct(d);
}

// A point on the crown surface: a lobe picked by area, a direction on it, `scale` x its radii;
// rejected (returns false) if it lies deep inside another lobe.
bool OnCrown(const Tree& t, Rng& rng, double scale, Vector3d* p, Vector3d* d) {
  double total = 0;
  for (const Lobe& l : t.lobes) total += l.radii.x() * l.radii.y() + l.radii.y() * l.radii.z();
  double pick = rng.Uniform(0, total);
  size_t i = 0;
  for (; i + 1 < t.lobes.size(); ++i) {
    pick -=
        t.lobes[i].radii.x() * t.lobes[i].radii.y() + t.lobes[i].radii.y() * t.lobes[i].radii.z();
    if (pick < 0) break;
  }
  *d = RandomDirection(rng);
  *p = t.lobes[i].center + scale * t.lobes[i].radii.cwiseProduct(*d);
  for (size_t j = 0; j < t.lobes.size(); ++j) {
    if (j != i && t.lobes[j].Scaled(*p) < 0.92) return false;
  }
  return true;
}

}  // namespace

SceneSpec OrchardDefaultSpec() {
  SceneSpec spec;
  spec.type = "orchard";
  // Mostly red-blushed apples, as in the AppleBBCH81 orchard (BBCH 81-85: ripening red cultivars),
  // sunlit as its photos are, and few flowers (there are none at harvest; they stay as
  // distractors).
  spec.fruit.red_weight = 0.8;
  spec.fruit.yellow_weight = 0.12;
  spec.fruit.green_weight = 0.08;
  spec.lighting.sun_intensity = 0.9;
  // Sky ambient through the headlight's ambient; the zenith skylight is a third light, priced
  // against the render budget, so it is off here and drawn by domain randomisation.
  spec.lighting.ambient = 0.45;
  spec.lighting.sky_light = 0;
  spec.orchard.background_rows = 1;
  spec.distractors.flowers_per_plant = 2;
  return spec;
}

SceneBundle GenerateOrchard(const SceneSpec& spec, std::uint64_t seed) {
  SceneBundle bundle;
  SceneInfo& info = bundle.info;
  SceneWriter w(spec, seed, &info);
  const OrchardSpec& o = spec.orchard;
  const LightingSpec& l = spec.lighting;

  // Materials and textures.
  w.AddTextureFile("grass.tex", EncodeCustomTexture(GrassTexture(256, DeriveSeed(seed, "grass"))));
  w.AddTextureFile("bark.tex", EncodeCustomTexture(BarkTexture(128, DeriveSeed(seed, "bark"))));
  w.AddTextureFile("leaves.tex", EncodeCustomTexture(LeafAtlasTexture(
                                     128, kLeafCells, 1.45, DeriveSeed(seed, "leaf_atlas"))));
  w.AddCubeTexture(
      "sky", "skybox",
      SkyTexture(128, l.sky_color, {0.86, 0.9, 0.95}, l.cloud_cover, DeriveSeed(seed, "sky")));
  w.AddCubeTexture("foliage", "cube", CanopyTexture(128, DeriveSeed(seed, "canopy")));
  w.AddTextureFile("far_foliage.tex",
                   EncodeCustomTexture(FoliageTexture(128, DeriveSeed(seed, "far_foliage"))));
  w.assets()
      << "    <texture name=\"grass\" type=\"2d\" file=\"grass.tex\"/>\n"
      << "    <texture name=\"bark\" type=\"2d\" file=\"bark.tex\"/>\n"
      << "    <texture name=\"leaves\" type=\"2d\" file=\"leaves.tex\"/>\n"
      << "    <texture name=\"far_foliage\" type=\"2d\" file=\"far_foliage.tex\"/>\n"
      << "    <material name=\"grass\" texture=\"grass\" texrepeat=\"" << Num(o.ground_size / 2)
      << " " << Num(o.ground_size / 2) << "\"/>\n"
      << "    <material name=\"bark\" texture=\"bark\" texrepeat=\"2 2\" rgba=\"1 1 1 1\"/>\n"
      << "    <material name=\"canopy_core\" texture=\"foliage\" specular=\"0\"/>\n"
      << "    <material name=\"leaves\" texture=\"leaves\" specular=\"0.15\" "
         "shininess=\"0.2\"/>\n"
      << "    <material name=\"far_leaves\" texture=\"far_foliage\" rgba=\"0.9 0.95 0.95 1\" "
         "specular=\"0.05\"/>\n"
      << "    <material name=\"twig\" rgba=\"0.42 0.3 0.22 1\" specular=\"0.05\"/>\n"
      << "    <material name=\"flower\" rgba=\"0.92 0.32 0.45 1\"/>\n"
      << "    <material name=\"spot\" rgba=\"0.66 0.1 0.06 1\"/>\n"
      << "    <material name=\"far_tree\" texture=\"foliage\" rgba=\"0.75 0.85 0.8 1\" "
         "specular=\"0\"/>\n";

  // Sun: direction from the sun towards the scene; skylight from the zenith.
  const double el = l.sun_elevation_deg * M_PI / 180, az = l.sun_azimuth_deg * M_PI / 180;
  const Vector3d to_sun(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  std::array<double, 3> diffuse{}, sky{};
  for (int i = 0; i < 3; ++i) {
    diffuse[i] = l.sun_color[i] * l.sun_intensity;
    sky[i] = l.sky_light * (0.55 + 0.45 * l.sky_color[i] / std::max(0.05, l.sky_color[2]));
  }
  w.world() << "    <light name=\"sun\" directional=\"true\" pos=\"" << Vec(20 * to_sun)
            << "\" dir=\"" << Vec(-to_sun) << "\" diffuse=\"" << Rgb(diffuse)
            << "\" specular=\"0.5 0.5 0.5\" castshadow=\"" << (l.shadows ? "true" : "false")
            << "\"/>\n";
  if (l.sky_light > 0) {
    w.world() << "    <light name=\"sky\" directional=\"true\" pos=\"0 0 20\" dir=\"0 0 -1\" "
              << "diffuse=\"" << Rgb(sky) << "\" specular=\"0 0 0\" castshadow=\"false\"/>\n";
  }
  w.AddStatic("ground", StaticShape::Kind::kPlane, Vector3d::Zero(), Eigen::Quaterniond::Identity(),
              Vector3d(o.ground_size, o.ground_size, 0), "grass", "catcher");

  // Tree layout: rows along x; the origin lies in the aisle between the two middle rows.
  Rng layout(DeriveSeed(seed, "layout"));
  std::vector<Tree> trees;
  for (int r = 0; r < o.rows; ++r) {
    const double y = (r - o.rows / 2 + 0.5) * o.row_spacing;
    for (int t = 0; t < o.trees_per_row; ++t) {
      const double x = (t - 0.5 * (o.trees_per_row - 1)) * o.tree_spacing;
      Tree tree;
      tree.base = Vector3d(x + layout.Uniform(-1, 1) * o.position_jitter,
                           y + layout.Uniform(-1, 1) * o.position_jitter, 0);
      tree.radii = Vector3d(o.canopy_radius * layout.Uniform(0.88, 1.1),
                            o.canopy_radius * layout.Uniform(0.88, 1.1),
                            0.5 * o.canopy_height * layout.Uniform(0.9, 1.1));
      tree.center = tree.base + Vector3d(layout.Uniform(-0.05, 0.05), layout.Uniform(-0.05, 0.05),
                                         o.trunk_height + tree.radii.z());
      tree.lobes.push_back({tree.center, tree.radii});
      for (int k = 0; k < 3; ++k) {
        const double phi = layout.Uniform(0, 2 * M_PI);
        Lobe lobe;
        lobe.radii = tree.radii * layout.Uniform(0.5, 0.65);
        lobe.center = tree.center + Vector3d(0.5 * tree.radii.x() * std::cos(phi),
                                             0.5 * tree.radii.y() * std::sin(phi),
                                             tree.radii.z() * layout.Uniform(-0.35, 0.45));
        tree.lobes.push_back(lobe);
      }
      trees.push_back(tree);
    }
  }

  for (size_t ti = 0; ti < trees.size(); ++ti) {
    const Tree& tree = trees[ti];
    const int plant = static_cast<int>(ti);
    Rng rng(DeriveSeed(seed, "tree", ti));
    // Trunk up into the crown, and main branches (static, collide with the vehicle).
    const Vector3d trunk_top = tree.center + Vector3d(0, 0, -0.2 * tree.radii.z());
    w.AddStaticSegment("trunk", StaticShape::Kind::kCapsule, tree.base, trunk_top, o.trunk_radius,
                       "bark");
    MeshBuilder twigs, flowers, spots;
    for (int b = 0; b < o.branches; ++b) {
      const double phi = 2 * M_PI * (b + rng.Uniform(-0.3, 0.3)) / std::max(1, o.branches);
      const double rise = rng.Uniform(-0.15, 0.55);
      const Vector3d dir = Vector3d(std::cos(phi), std::sin(phi), rise).normalized();
      const Vector3d from = tree.base + Vector3d(0, 0,
                                                 o.trunk_height * rng.Uniform(0.75, 1.0) +
                                                     0.3 * tree.radii.z() * rng.Uniform(0, 1));
      const Vector3d to = OnCanopy(tree, dir, rng.Uniform(0.75, 0.9));
      w.AddStaticSegment("branch", StaticShape::Kind::kCapsule, from, to,
                         o.trunk_radius * rng.Uniform(0.35, 0.5), "bark");
      // Two twigs off each branch end (decor).
      for (int k = 0; k < 2; ++k) {
        const Vector3d tip =
            OnCanopy(tree, (dir + 0.5 * RandomDirection(rng)).normalized(), rng.Uniform(0.85, 1.0));
        twigs.AddRod(to, tip, 0.012);
      }
    }
    // Opaque inner crown; the crown out to its outer leaves (1.1 x the lobes) for the planner.
    for (size_t k = 0; k < tree.lobes.size(); ++k) {
      StaticShape crown;
      crown.role = "canopy";
      crown.kind = StaticShape::Kind::kEllipsoid;
      crown.position = tree.lobes[k].center;
      crown.size = kOuterLeaves * tree.lobes[k].radii;
      info.foliage.push_back(crown);
      w.world() << "    <geom name=\"canopy_core_" << ti << "_" << k
                << "\" class=\"decor\" type=\"ellipsoid\" pos=\"" << Vec(tree.lobes[k].center)
                << "\" size=\"" << Vec(0.84 * tree.lobes[k].radii)
                << "\" material=\"canopy_core\"/>\n";
    }

    // Fruit first (leaves avoid them), mostly in the outer shell of the lower two thirds.
    std::vector<std::pair<Vector3d, double>> placed;
    const int n_fruit =
        std::max(0, static_cast<int>(std::lround(o.fruit_per_tree * rng.Uniform(0.75, 1.25))));
    for (int f = 0, tries = 0; f < n_fruit && tries < 50 * n_fruit; ++tries) {
      Vector3d c, d;
      if (!OnCrown(tree, rng, rng.Uniform(0.9, 1.02), &c, &d)) continue;
      if (d.z() > 0.55) continue;  // few fruit on top of the crown
      const double radius = w.SampleRadius(rng);
      bool overlaps = false;
      for (const auto& [p, r] : placed) overlaps = overlaps || (p - c).norm() < r + radius + 0.01;
      if (overlaps) continue;
      placed.emplace_back(c, radius);
      w.AddFruit(c, radius, w.SampleVariant(rng), /*hanging=*/true, plant);
      // Stem: from the fruit top up to a twig end, then a twig back towards the crown.
      const Vector3d stem_top = c + Vector3d(0, 0, radius + spec.fruit.stem_length);
      twigs.AddRod(c + Vector3d(0, 0, 0.7 * radius), stem_top, 0.004);
      twigs.AddRod(stem_top, tree.center + 0.8 * (stem_top - tree.center), 0.008);
      ++f;
    }
    auto clear_of_fruit = [&](const Vector3d& p, double margin) {
      for (const auto& [c, r] : placed) {
        if ((p - c).norm() < r + margin) return false;
      }
      return true;
    };
    // Leaves at real size (apple: blade 5-10 cm x 3-5 cm) in the outer shell, denser outside;
    // oriented roughly outwards and up; colours from the leaf atlas. Their own stream, so the
    // fruit and distractors do not move when the foliage changes.
    Rng leaf_rng(DeriveSeed(seed, "leaves", ti));
    MeshBuilder blades;
    const int n_leaves = static_cast<int>(std::lround(kLeavesPerTree * o.leaf_density));
    for (int k = 0; k < n_leaves; ++k) {
      Vector3d p, d;
      if (!OnCrown(tree, leaf_rng, kOuterLeaves - 0.24 * std::pow(leaf_rng.Uniform01(), 2), &p, &d))
        continue;
      if (!clear_of_fruit(p, 0.03)) continue;
      const Vector3d normal =
          (d + 0.6 * Vector3d::UnitZ() + 0.7 * RandomDirection(leaf_rng)).normalized();
      const Vector3d axis =
          Perpendicular(normal) * std::cos(leaf_rng.Uniform(0, M_PI)) +
          normal.cross(Perpendicular(normal)) * std::sin(leaf_rng.Uniform(0, M_PI));
      const double length = leaf_rng.Uniform(0.065, 0.1);
      blades.AddLeafBlade(p, axis, normal, length, length * leaf_rng.Uniform(0.45, 0.58), 0.003,
                          static_cast<int>(leaf_rng.UniformInt(0, kLeafCells - 1)),
                          static_cast<int>(leaf_rng.UniformInt(0, kLeafCells - 1)), kLeafCells);
      // Now and then a twig carrying leaves, from inside the crown out to the leaf.
      if (k % 40 == 0) twigs.AddRod(tree.center + 0.75 * (p - tree.center), p, 0.006);
    }
    for (int k = 0; k < spec.distractors.flowers_per_plant; ++k) {
      Vector3d p, d;
      if (!OnCrown(tree, rng, rng.Uniform(1.02, 1.1), &p, &d) || !clear_of_fruit(p, 0.03)) continue;
      flowers.AddDisc(p, (d + 0.3 * RandomDirection(rng)).normalized(), rng.Uniform(0.018, 0.026),
                      0.01, 5);
    }
    for (int k = 0; k < spec.distractors.spots_per_plant; ++k) {
      Vector3d p, d;
      if (!OnCrown(tree, rng, rng.Uniform(1.02, 1.08), &p, &d) || !clear_of_fruit(p, 0.03))
        continue;
      spots.AddLeaf(p, Perpendicular(d), d, rng.Uniform(0.05, 0.08), rng.Uniform(0.03, 0.045),
                    0.004);
    }
    const std::string id = std::to_string(ti);
    w.AddDecorMesh("leaves_" + id, blades, "leaves");
    w.AddDecorMesh("twigs_" + id, twigs, "twig");
    w.AddDecorMesh("flowers_" + id, flowers, "flower");
    w.AddDecorMesh("spots_" + id, spots, "spot");

    // Fallen fruit on the grass under the crown (free bodies resting on the ground).
    for (int k = 0; k < spec.distractors.fallen_fruit_per_plant; ++k) {
      const double radius = w.SampleRadius(rng);
      const double phi = rng.Uniform(0, 2 * M_PI), rho = rng.Uniform(0.25, 1.2) * tree.radii.x();
      const Vector3d p = tree.base + Vector3d(rho * std::cos(phi), rho * std::sin(phi), radius);
      w.AddFruit(p, radius, w.SampleVariant(rng), /*hanging=*/false, plant);
    }

    // Work faces: the canopy seen from the aisles on both sides of the row.
    for (const double side : {-1.0, 1.0}) {
      WorkFace face;
      face.center = tree.center;
      face.normal = Vector3d(0, side, 0);
      face.half_width = tree.radii.x();
      face.half_height = tree.radii.z();
      double extent = 0;  // m, how far the crown reaches towards this aisle
      for (const Lobe& lobe : tree.lobes) {
        extent =
            std::max(extent, (lobe.center - tree.center).dot(face.normal) + lobe.radii.y() * 1.1);
      }
      face.min_standoff = extent + 0.45;
      info.faces.push_back(face);
    }
  }

  // Distant rows: fruitless crowns on trunks continuing the scene's rows past their ends and in
  // `background_rows` more rows on each side (decor, two merged meshes, about 110 triangles a
  // tree).
  Rng bg(DeriveSeed(seed, "background_rows"));
  MeshBuilder far_crowns, far_trunks;
  const double reach = std::min(0.8 * o.ground_size, 18.0);  // m along the rows
  const int half_count = static_cast<int>(reach / o.tree_spacing);
  for (int r = -o.background_rows; r < o.rows + o.background_rows; ++r) {
    const double y = (r - o.rows / 2 + 0.5) * o.row_spacing;
    const bool scene_row = r >= 0 && r < o.rows;
    for (int t = -half_count; t <= half_count + o.trees_per_row; ++t) {
      if (scene_row && t >= 0 && t < o.trees_per_row) continue;
      const double x = (t - 0.5 * (o.trees_per_row - 1)) * o.tree_spacing;
      if (std::abs(x) > reach) continue;
      const Vector3d base(x + bg.Uniform(-1, 1) * o.position_jitter,
                          y + bg.Uniform(-1, 1) * o.position_jitter, 0);
      const Vector3d radii(o.canopy_radius * bg.Uniform(0.8, 1.1),
                           o.canopy_radius * bg.Uniform(0.8, 1.1),
                           0.5 * o.canopy_height * bg.Uniform(0.85, 1.1));
      const Vector3d crown = base + Vector3d(0, 0, o.trunk_height + radii.z());
      far_crowns.AddEllipsoid(crown, radii, 8, 5, 3);
      far_trunks.AddRod(base, crown, 1.6 * o.trunk_radius);
    }
  }
  w.AddDecorMesh("far_rows_crowns", far_crowns, "far_leaves");
  w.AddDecorMesh("far_rows_trunks", far_trunks, "twig");

  // Far trees on the horizon (decor, cheap primitives).
  Rng far(DeriveSeed(seed, "far_trees"));
  for (int k = 0; k < o.background_trees; ++k) {
    const double phi = 2 * M_PI * (k + far.Uniform(0, 0.8)) / std::max(1, o.background_trees);
    const double dist = std::min(o.ground_size * 0.9, far.Uniform(16, 24));
    const double h = far.Uniform(1.2, 2.0), r = far.Uniform(1.2, 2.2);
    w.world() << "    <geom name=\"far_tree_" << k << "\" class=\"decor\" type=\"ellipsoid\" pos=\""
              << Vec(Vector3d(dist * std::cos(phi), dist * std::sin(phi), 0.8 * h + 0.4))
              << "\" size=\"" << Num(r) << " " << Num(r) << " " << Num(h)
              << "\" material=\"far_tree\"/>\n";
  }

  // Collection bin at the near end of the first aisle.
  w.AddCollectionBin(-0.5 * (o.trees_per_row - 1) * o.tree_spacing - 1.6, 0, 0.3, 0.4, "bark");

  // Spawn poses: in the aisle at the origin facing the nearest tree of each adjacent row, then
  // facing every face.
  for (const WorkFace& face : info.faces) {
    SpawnPose pose;
    const double standoff = face.min_standoff + 0.55;
    pose.position = face.center + standoff * face.normal + Vector3d(0, 0, 0.35);
    pose.yaw = std::atan2(-face.normal.y(), -face.normal.x());
    info.spawn.push_back(pose);
  }
  // Sort so the first spawn pose is the one nearest the origin (the aisle the vehicle starts in).
  std::stable_sort(info.spawn.begin(), info.spawn.end(),
                   [](const SpawnPose& a, const SpawnPose& b) {
                     return a.position.head<2>().norm() < b.position.head<2>().norm();
                   });

  const double row_end = 0.5 * (o.trees_per_row - 1) * o.tree_spacing + o.canopy_radius;
  w.AddCamera("overview", Vector3d(-row_end - 3.0, -2.2, 3.2), Vector3d(0, 0, o.trunk_height + 0.3),
              55);
  bundle.mjcf =
      w.Finish("orchard", info.spawn.empty() ? Vector3d::Zero() : info.spawn.front().position);
  bundle.assets = w.TakeTextures();
  return bundle;
}

}  // namespace ffd::scenes
