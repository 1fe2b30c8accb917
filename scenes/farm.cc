// The vertical farm: an indoor room with multi-tier racks along x, LED grow-light bars (white and
// pink/purple), a trellised canopy on each tier facing the aisle with fruit in that harvesting
// region, irrigation pipes, ceiling ducts, floor clutter and a collection bin. The vehicle starts
// in the aisle at the origin.
#include <algorithm>
#include <cmath>

#include "scenes/generators.h"
#include "scenes/mjcf_writer.h"
#include "scenes/registry.h"
#include "scenes/seeds.h"
#include "scenes/textures.h"

namespace ffd::scenes {
namespace {
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr int kLeafCells = 8;            // leaf atlas: 8 x 8 leaf colours
constexpr double kLeavesPerMetre = 330;  // of trellis section, at farm.leaf_density 1
}  // namespace

SceneSpec FarmDefaultSpec() {
  SceneSpec spec;
  spec.type = "farm";
  // Small fruit (the paper's harvesting region: about 13 x 13 px instances).
  spec.fruit.radius_mean = 0.028;
  spec.fruit.radius_std = 0.003;
  spec.fruit.radius_min = 0.02;
  spec.fruit.radius_max = 0.036;
  spec.fruit.stem_length = 0.025;
  spec.fruit.red_weight = 0.7;
  spec.fruit.yellow_weight = 0.15;
  spec.fruit.green_weight = 0.15;
  spec.lighting.sun_elevation_deg = 70;
  spec.lighting.sun_azimuth_deg = 60;
  spec.lighting.sun_color = {1.0, 1.0, 1.0};
  spec.lighting.sun_intensity = 0.35;
  spec.lighting.ambient = 0.32;
  spec.lighting.sky_light = 0.1;
  spec.distractors.fallen_fruit_per_plant = 0;
  spec.distractors.flowers_per_plant = 3;
  spec.distractors.spots_per_plant = 2;
  return spec;
}

SceneBundle GenerateFarm(const SceneSpec& spec, std::uint64_t seed) {
  SceneBundle bundle;
  SceneInfo& info = bundle.info;
  SceneWriter w(spec, seed, &info);
  const FarmSpec& f = spec.farm;
  const LightingSpec& l = spec.lighting;
  const Quaterniond id = Quaterniond::Identity();

  w.AddTextureFile("concrete.tex",
                   EncodeCustomTexture(ConcreteTexture(256, DeriveSeed(seed, "concrete"))));
  w.AddTextureFile("panel.tex", EncodeCustomTexture(PanelTexture(128, DeriveSeed(seed, "panel"))));
  w.AddTextureFile("soil.tex", EncodeCustomTexture(SoilTexture(64, DeriveSeed(seed, "soil"))));
  w.AddTextureFile("leaves.tex", EncodeCustomTexture(LeafAtlasTexture(
                                     128, kLeafCells, 1.05, DeriveSeed(seed, "leaf_atlas"))));
  w.assets()
      << "    <texture name=\"concrete\" type=\"2d\" file=\"concrete.tex\"/>\n"
      << "    <texture name=\"panel\" type=\"2d\" file=\"panel.tex\"/>\n"
      << "    <texture name=\"soil\" type=\"2d\" file=\"soil.tex\"/>\n"
      << "    <material name=\"floor\" texture=\"concrete\" texrepeat=\"" << Num(f.room_length / 3)
      << " " << Num(f.room_width / 3) << "\"/>\n"
      << "    <material name=\"wall\" texture=\"panel\" texrepeat=\"4 2\" texuniform=\"true\"/>\n"
      << "    <material name=\"ceiling\" rgba=\"0.8 0.8 0.82 1\"/>\n"
      << "    <material name=\"rack\" rgba=\"0.75 0.77 0.8 1\" specular=\"0.4\" "
         "shininess=\"0.6\"/>\n"
      << "    <material name=\"back_panel\" rgba=\"0.93 0.93 0.95 1\" specular=\"0.1\"/>\n"
      << "    <material name=\"gully\" rgba=\"0.95 0.95 0.95 1\" specular=\"0.2\"/>\n"
      << "    <material name=\"soil\" texture=\"soil\" texrepeat=\"8 1\"/>\n"
      << "    <material name=\"led_white\" rgba=\"1 1 0.96 1\" emission=\"1\"/>\n"
      << "    <material name=\"led_pink\" rgba=\"1 0.38 0.85 1\" emission=\"1\"/>\n"
      << "    <material name=\"pipe\" rgba=\"0.25 0.45 0.7 1\" specular=\"0.3\"/>\n"
      << "    <material name=\"duct\" rgba=\"0.7 0.7 0.72 1\" specular=\"0.3\"/>\n"
      << "    <material name=\"trellis\" rgba=\"0.85 0.85 0.8 1\"/>\n"
      << "    <texture name=\"leaves\" type=\"2d\" file=\"leaves.tex\"/>\n"
      << "    <material name=\"leaves\" texture=\"leaves\" specular=\"0.15\" shininess=\"0.2\"/>\n"
      << "    <material name=\"stemwood\" rgba=\"0.3 0.45 0.15 1\"/>\n"
      << "    <material name=\"flower\" rgba=\"0.95 0.3 0.5 1\"/>\n"
      << "    <material name=\"spot\" rgba=\"0.78 0.1 0.08 1\"/>\n"
      << "    <material name=\"crate\" rgba=\"0.2 0.35 0.6 1\"/>\n"
      << "    <material name=\"tray\" rgba=\"0.15 0.15 0.15 1\"/>\n"
      << "    <material name=\"bin\" rgba=\"0.1 0.5 0.3 1\"/>\n";

  // Lights: a main white light from above (the spec's sun fields), and one white and one pink fill
  // light along the racks standing in for the LED bars (emissive geoms show the bars themselves).
  const double el = l.sun_elevation_deg * M_PI / 180, az = l.sun_azimuth_deg * M_PI / 180;
  const Vector3d to_main(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  std::array<double, 3> main{};
  for (int i = 0; i < 3; ++i) main[i] = l.sun_color[i] * l.sun_intensity;
  const char* shadows = l.shadows ? "true" : "false";
  w.world() << "    <light name=\"main\" directional=\"true\" pos=\"" << Vec(5 * to_main)
            << "\" dir=\"" << Vec(-to_main) << "\" diffuse=\"" << Rgb(main)
            << "\" specular=\"0.4 0.4 0.4\" castshadow=\"" << shadows << "\"/>\n"
            << "    <light name=\"led_white\" directional=\"true\" pos=\"0 0 3\" dir=\"0.3 0.5 "
               "-0.8\" diffuse=\""
            << Rgb({0.95 * f.white_light, 0.95 * f.white_light, 0.9 * f.white_light})
            << "\" specular=\"0 0 0\" castshadow=\"false\"/>\n"
            << "    <light name=\"led_pink\" directional=\"true\" pos=\"0 0 3\" dir=\"-0.3 -0.5 "
               "-0.8\" diffuse=\""
            << Rgb({0.9 * f.pink_light, 0.3 * f.pink_light, 0.75 * f.pink_light})
            << "\" specular=\"0 0 0\" castshadow=\"false\"/>\n";

  if (l.sky_light > 0) {  // the ceiling's light from straight above
    w.world()
        << "    <light name=\"sky\" directional=\"true\" pos=\"0 0 3\" dir=\"0 0 -1\" diffuse=\""
        << Rgb({l.sky_light, l.sky_light, l.sky_light})
        << "\" specular=\"0 0 0\" castshadow=\"false\"/>\n";
  }

  // Room: floor, four walls, ceiling.
  const double hl = 0.5 * f.room_length, hw = 0.5 * f.room_width, h = f.room_height, t = 0.05;
  w.AddStatic("floor", StaticShape::Kind::kPlane, Vector3d::Zero(), id, Vector3d(hl, hw, 0),
              "floor", "catcher");
  // Walls and ceiling are planes facing into the room: plane contacts are analytic, while a
  // room-sized box has a bounding sphere that holds the vehicle everywhere, so every vehicle geom
  // went through the general convex collider against it every step.
  (void)t;
  auto facing = [](const Vector3d& normal) {
    return Quaterniond::FromTwoVectors(Vector3d::UnitZ(), normal);
  };
  w.AddStatic("wall", StaticShape::Kind::kPlane, Vector3d(hl, 0, 0.5 * h),
              facing(-Vector3d::UnitX()), Vector3d(0.5 * h, hw, 0), "wall");
  w.AddStatic("wall", StaticShape::Kind::kPlane, Vector3d(-hl, 0, 0.5 * h),
              facing(Vector3d::UnitX()), Vector3d(0.5 * h, hw, 0), "wall");
  w.AddStatic("wall", StaticShape::Kind::kPlane, Vector3d(0, hw, 0.5 * h),
              facing(-Vector3d::UnitY()), Vector3d(hl, 0.5 * h, 0), "wall");
  w.AddStatic("wall", StaticShape::Kind::kPlane, Vector3d(0, -hw, 0.5 * h),
              facing(Vector3d::UnitY()), Vector3d(hl, 0.5 * h, 0), "wall");
  w.AddStatic("ceiling", StaticShape::Kind::kPlane, Vector3d(0, 0, h), facing(-Vector3d::UnitZ()),
              Vector3d(hl, hw, 0), "ceiling");
  // Ceiling ducts along x (decor; the ceiling plane bounds the flight space).
  for (const double y : {-0.3 * hw, 0.45 * hw}) {
    w.world() << "    <geom name=\"duct_" << (y < 0 ? "a" : "b")
              << "\" class=\"decor\" type=\"cylinder\" fromto=\"" << Vec(Vector3d(-hl, y, h - 0.25))
              << " " << Vec(Vector3d(hl, y, h - 0.25)) << "\" size=\"0.15\" material=\"duct\"/>\n";
  }
  // Long static parts are split into pieces of at most one section along x, so the bounding-sphere
  // test keeps the convex collider to the pieces near the vehicle.
  const int pieces = std::max(1, static_cast<int>(std::ceil(f.rack_length / f.section_length)));
  auto box_run = [&](const std::string& role, const Vector3d& center, const Vector3d& half,
                     const std::string& material) {
    const double len = 2 * half.x() / pieces;
    for (int k = 0; k < pieces; ++k) {
      const Vector3d c(center.x() - half.x() + (k + 0.5) * len, center.y(), center.z());
      w.AddStatic(role, StaticShape::Kind::kBox, c, Quaterniond::Identity(),
                  Vector3d(0.5 * len, half.y(), half.z()), material);
    }
  };
  auto pipe_run = [&](const Vector3d& a, const Vector3d& b, double radius) {
    for (int k = 0; k < pieces; ++k) {
      w.AddStaticSegment("pipe", StaticShape::Kind::kCapsule, a + (b - a) * k / pieces,
                         a + (b - a) * (k + 1) / pieces, radius, "pipe");
    }
  };

  // Racks: row i centred at y_i; the origin lies in the aisle between the two middle racks.
  const double pitch = f.rack_depth + f.aisle_width;
  const double hd = 0.5 * f.rack_depth, rl = 0.5 * f.rack_length;
  const double top = f.first_tier_height + (f.tiers - 1) * f.tier_height + 0.55;
  const int sections = std::max(1, static_cast<int>(std::floor(f.rack_length / f.section_length)));
  const double section = f.rack_length / sections;
  int plant = 0;
  for (int r = 0; r < f.racks; ++r) {
    const double yc = (r - f.racks / 2 + 0.5) * pitch;
    Rng rng(DeriveSeed(seed, "rack", static_cast<std::uint64_t>(r)));
    // Which long sides face an aisle (both for inner racks; the origin aisle for a single rack).
    std::vector<double> sides;
    if (f.racks == 1) {
      sides.push_back(-1);
    } else {
      if (r > 0) sides.push_back(-1);
      if (r < f.racks - 1) sides.push_back(1);
    }
    // Posts every ~2 m, front and back; a back panel down the middle; shelves with gullies.
    const int posts = std::max(2, static_cast<int>(std::ceil(f.rack_length / 2.0)) + 1);
    for (int p = 0; p < posts; ++p) {
      const double x = -rl + f.rack_length * p / (posts - 1);
      for (const double s : {-1.0, 1.0}) {
        w.AddStatic("rack", StaticShape::Kind::kBox, Vector3d(x, yc + s * (hd - 0.02), 0.5 * top),
                    id, Vector3d(0.02, 0.02, 0.5 * top), "rack");
      }
    }
    box_run("rack", Vector3d(0, yc, 0.5 * top), Vector3d(rl, 0.01, 0.5 * top), "back_panel");
    MeshBuilder trellis, stems, leaves, flowers, spots;
    for (int tier = 0; tier < f.tiers; ++tier) {
      const double z = f.first_tier_height + tier * f.tier_height;
      box_run("shelf", Vector3d(0, yc, z - 0.02), Vector3d(rl, hd, 0.02), "rack");
      // LED bars under the shelf above (or the rack top), alternating white and pink per tier.
      const double z_led = (tier + 1 < f.tiers ? z + f.tier_height - 0.06 : top - 0.04);
      const char* led = ((tier + r) % 2 == 0) ? "led_pink" : "led_white";
      for (const double s : sides) {
        w.world() << "    <geom name=\"led_" << r << "_" << tier << "_" << (s > 0 ? "p" : "n")
                  << "\" class=\"decor\" type=\"box\" pos=\""
                  << Vec(Vector3d(0, yc + s * (hd - 0.12), z_led)) << "\" size=\"" << Num(rl - 0.05)
                  << " 0.03 0.012\" material=\"" << led << "\"/>\n";
      }
      // Gullies with substrate and an irrigation pipe along each face.
      for (const double s : sides) {
        const double yg = yc + s * (hd - 0.15);
        box_run("shelf", Vector3d(0, yg, z + 0.05), Vector3d(rl, 0.1, 0.05), "gully");
        w.world() << "    <geom name=\"soil_" << r << "_" << tier << "_" << (s > 0 ? "p" : "n")
                  << "\" class=\"decor\" type=\"box\" pos=\"" << Vec(Vector3d(0, yg, z + 0.1))
                  << "\" size=\"" << Num(rl - 0.02) << " 0.085 0.005\" material=\"soil\"/>\n";
        pipe_run(Vector3d(-rl, yc + s * (hd - 0.03), z + 0.13),
                 Vector3d(rl, yc + s * (hd - 0.03), z + 0.13), 0.012);
        // Trellised plants, one section at a time: strings from the gully to the shelf above, stems
        // along them, leaves around, fruit hanging in the front band (the harvesting region).
        const double z_top = z + f.tier_height - 0.12, z_bottom = z + 0.12;
        const double y_front = yc + s * (hd + 0.02);  // front face of the canopy, m
        for (int k = 0; k < sections; ++k, ++plant) {
          const double x0 = -rl + k * section;
          Rng prng(DeriveSeed(seed, "section", static_cast<std::uint64_t>(plant)));
          for (int st = 0; st < 3; ++st) {
            const double xs = x0 + section * (st + 0.5) / 3;
            trellis.AddRod(Vector3d(xs, yg, z + 0.1), Vector3d(xs, yg, z + f.tier_height - 0.05),
                           0.004);
            // Zig-zag stem climbing the string, leaning out towards the aisle.
            Vector3d prev(xs, yg, z + 0.1);
            for (int seg = 1; seg <= 5; ++seg) {
              const Vector3d next(xs + prng.Uniform(-0.06, 0.06), yg + s * prng.Uniform(0.02, 0.1),
                                  z + 0.1 + (z_top - z - 0.1) * seg / 5.0);
              stems.AddRod(prev, next, 0.01);
              prev = next;
            }
          }
          std::vector<std::pair<Vector3d, double>> placed;
          const int n_fruit = std::max(
              0, static_cast<int>(std::lround(f.fruit_per_section * prng.Uniform(0.7, 1.3))));
          for (int n = 0, tries = 0; n < n_fruit && tries < 50 * n_fruit; ++tries) {
            const double radius = w.SampleRadius(prng);
            const Vector3d c(prng.Uniform(x0 + 0.05, x0 + section - 0.05),
                             yc + s * (hd + prng.Uniform(-0.12, 0.02)),
                             prng.Uniform(z_bottom + 0.05, z_top - 0.12));
            bool overlaps = false;
            for (const auto& [p, rr] : placed)
              overlaps = overlaps || (p - c).norm() < rr + radius + 0.01;
            if (overlaps) continue;
            placed.emplace_back(c, radius);
            w.AddFruit(c, radius, w.SampleVariant(prng), /*hanging=*/true, plant);
            const Vector3d stem_top = c + Vector3d(0, 0, radius + spec.fruit.stem_length);
            stems.AddRod(c + Vector3d(0, 0, 0.7 * radius), stem_top, 0.004);
            stems.AddRod(stem_top, Vector3d(c.x(), yg + s * 0.05, stem_top.z() + 0.04), 0.006);
            ++n;
          }
          auto clear_of_fruit = [&](const Vector3d& p, double margin) {
            for (const auto& [c, rr] : placed) {
              if ((p - c).norm() < rr + margin) return false;
            }
            return true;
          };
          // Leaves at real size from their own stream (the fruit stay put when foliage changes).
          Rng lrng(DeriveSeed(seed, "leaves", static_cast<std::uint64_t>(plant)));
          const int n_leaves =
              static_cast<int>(std::lround(kLeavesPerMetre * f.leaf_density * section));
          for (int k2 = 0; k2 < n_leaves; ++k2) {
            const Vector3d p(lrng.Uniform(x0, x0 + section),
                             yc + s * (hd + lrng.Uniform(-0.3, 0.06)),
                             lrng.Uniform(z_bottom, z_top + 0.05));
            if (!clear_of_fruit(p, 0.025)) continue;
            const Vector3d normal =
                Vector3d(lrng.Uniform(-0.5, 0.5), s * lrng.Uniform(0.3, 1.0), lrng.Uniform(0.2, 1))
                    .normalized();
            const Vector3d axis =
                Vector3d(lrng.Uniform(-1, 1), 0, lrng.Uniform(-1, 0.2)).normalized();
            const double length = lrng.Uniform(0.055, 0.085);
            leaves.AddLeafBlade(p, axis, normal, length, length * lrng.Uniform(0.45, 0.58), 0.003,
                                static_cast<int>(lrng.UniformInt(0, kLeafCells - 1)),
                                static_cast<int>(lrng.UniformInt(0, kLeafCells - 1)), kLeafCells);
          }
          for (int k2 = 0; k2 < spec.distractors.flowers_per_plant; ++k2) {
            const Vector3d p(prng.Uniform(x0, x0 + section), y_front - s * prng.Uniform(0, 0.1),
                             prng.Uniform(z_bottom, z_top));
            if (!clear_of_fruit(p, 0.03)) continue;
            flowers.AddDisc(p, Vector3d(0, s, 0.3), prng.Uniform(0.014, 0.02), 0.008, 5);
          }
          for (int k2 = 0; k2 < spec.distractors.spots_per_plant; ++k2) {
            // Red plant labels on the gully front.
            const Vector3d p(prng.Uniform(x0 + 0.05, x0 + section - 0.05), yg + s * 0.102,
                             z + 0.05);
            Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
            spots.AddBox(p, axes, Vector3d(0.025, 0.003, 0.02));
          }
          for (int k2 = 0; k2 < spec.distractors.fallen_fruit_per_plant; ++k2) {
            const double radius = w.SampleRadius(prng);
            const Vector3d p(prng.Uniform(x0, x0 + section), yc + s * (hd + prng.Uniform(0.1, 0.5)),
                             radius);
            w.AddFruit(p, radius, w.SampleVariant(prng), /*hanging=*/false, plant);
          }
          WorkFace face;
          face.center = Vector3d(x0 + 0.5 * section, y_front, 0.5 * (z_bottom + z_top));
          face.normal = Vector3d(0, s, 0);
          face.half_width = 0.5 * section;
          face.half_height = 0.5 * (z_top - z_bottom);
          face.min_standoff = 0.45;
          info.faces.push_back(face);
        }
      }
    }
    const std::string rid = std::to_string(r);
    w.AddDecorMesh("trellis_" + rid, trellis, "trellis");
    w.AddDecorMesh("stems_" + rid, stems, "stemwood");
    w.AddDecorMesh("leaves_" + rid, leaves, "leaves");
    w.AddDecorMesh("flowers_" + rid, flowers, "flower");
    w.AddDecorMesh("spots_" + rid, spots, "spot");
    (void)rng;
  }

  // Floor clutter beyond the rack ends: crates and trays.
  Rng clutter(DeriveSeed(seed, "clutter"));
  for (int k = 0; k < f.clutter; ++k) {
    const double end = (k % 2 == 0) ? 1 : -1;
    const double x = end * clutter.Uniform(rl + 0.4, std::max(rl + 0.5, hl - 0.4));
    const double y = clutter.Uniform(-hw + 0.4, hw - 0.4);
    const bool crate = clutter.Bernoulli(0.6);
    const Vector3d half = crate ? Vector3d(0.2, 0.15, 0.12) : Vector3d(0.3, 0.2, 0.03);
    const Quaterniond q(Eigen::AngleAxisd(clutter.Uniform(-0.4, 0.4), Vector3d::UnitZ()));
    w.AddStatic("clutter", StaticShape::Kind::kBox, Vector3d(x, y, half.z()), q, half,
                crate ? "crate" : "tray");
  }
  // Collection bin in the origin aisle, beyond the rack end.
  w.AddCollectionBin(rl + 0.5, 0, 0.3, 0.45, "bin");

  // Spawn poses: in the aisle facing each work face at 1 m, nearest the origin first.
  for (const WorkFace& face : info.faces) {
    SpawnPose pose;
    pose.position = face.center + 1.0 * face.normal + Vector3d(0, 0, 0.35);
    pose.yaw = std::atan2(-face.normal.y(), -face.normal.x());
    info.spawn.push_back(pose);
  }
  std::stable_sort(
      info.spawn.begin(), info.spawn.end(),
      [](const SpawnPose& a, const SpawnPose& b) { return a.position.norm() < b.position.norm(); });

  w.AddCamera("overview", Vector3d(hl - 0.4, 0.4, h - 0.6), Vector3d(0, 0, 1.0), 70);
  bundle.mjcf = w.Finish("vertical_farm",
                         info.spawn.empty() ? Vector3d::Zero() : info.spawn.front().position);
  bundle.assets = w.TakeTextures();
  return bundle;
}

}  // namespace ffd::scenes
