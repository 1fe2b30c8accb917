#include "scenes/mjcf_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "scenes/seeds.h"

namespace ffd::scenes {

std::string Num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.5f", x);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0" || s.empty()) s = "0";
  return s;
}

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}
std::string Rgb(const std::array<double, 3>& c) {
  return Num(c[0]) + " " + Num(c[1]) + " " + Num(c[2]);
}

namespace {
std::string Quat(const Eigen::Quaterniond& q) {
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}
}  // namespace

SceneWriter::SceneWriter(const SceneSpec& spec, std::uint64_t seed, SceneInfo* info)
    : spec_(spec), info_(info) {
  info_->type = spec.type;
  info_->seed = seed;
  // Apples: two procedural skins per variant (scenes/textures.h), waxy. Each fruit geom tints
  // its skin and turns it (EmitFruit), so no two fruit look alike.
  struct Variant {
    const char* name;
    AppleSkin skin;
  };
  const Variant variants[] = {
      {"red", {{0.95, 0.86, 0.45}, {0.86, 0.16, 0.22}, 0.8, 0.55}},
      {"yellow", {{0.97, 0.88, 0.42}, {0.9, 0.4, 0.26}, 0.25, 0.4}},
      {"green", {{0.7, 0.86, 0.36}, {0.82, 0.45, 0.26}, 0.12, 0.3}},
  };
  for (const Variant& v : variants) {
    for (int k = 0; k < 2; ++k) {
      Rng rng(DeriveSeed(seed, std::string("apple_") + v.name, k));
      AppleSkin skin = v.skin;
      skin.blush_cover = std::clamp(skin.blush_cover + rng.Uniform(-0.15, 0.15), 0.0, 1.0);
      skin.streaks = rng.Uniform(0.2, 1.0) * skin.streaks * 1.5;
      for (double& c : skin.blush) c *= rng.Uniform(0.85, 1.1);
      const std::string name = std::string("apple_") + v.name + std::to_string(k);
      AddCubeTexture(name, "cube", AppleSkinTexture(32, skin, rng.Bits()));
      assets_ << "    <material name=\"" << name << "\" texture=\"" << name
              << "\" rgba=\"1 1 1 1\" specular=\"0.5\" shininess=\"0.3\"/>\n";
    }
  }
  assets_ << "    <material name=\"stem\" rgba=\"0.3 0.22 0.1 1\"/>\n";
}

void SceneWriter::AddCubeTexture(const std::string& name, const std::string& type,
                                 const CubeFaces& faces) {
  static const char* const kAttr[6] = {"fileright", "fileleft",  "fileup",
                                       "filedown",  "filefront", "fileback"};
  assets_ << "    <texture name=\"" << name << "\" type=\"" << type << "\"";
  for (int f = 0; f < 6; ++f) {
    const std::string file = name + "_" + std::to_string(f) + ".tex";
    AddTextureFile(file, EncodeCustomTexture(faces[f]));
    assets_ << " " << kAttr[f] << "=\"" << file << "\"";
  }
  assets_ << "/>\n";
}

void SceneWriter::AddTextureFile(const std::string& file_name, std::string bytes) {
  textures_[file_name] = std::move(bytes);
}

std::string SceneWriter::NextName(const std::string& role) {
  const int n = counters_[role]++;
  char buf[16];
  std::snprintf(buf, sizeof(buf), "_%03d", n);
  return role + buf;
}

void SceneWriter::AddStatic(const std::string& role, StaticShape::Kind kind,
                            const Eigen::Vector3d& pos, const Eigen::Quaterniond& quat,
                            const Eigen::Vector3d& size, const std::string& material,
                            const std::string& geom_class) {
  StaticShape shape;
  shape.geom = NextName(role);
  shape.role = role;
  shape.kind = kind;
  shape.position = pos;
  shape.orientation = quat.normalized();
  shape.size = size;
  const char* type = "box";
  std::string size_text = Vec(size);
  switch (kind) {
    case StaticShape::Kind::kBox:
      type = "box";
      break;
    case StaticShape::Kind::kCapsule:
      type = "capsule";
      size_text = Num(size.x()) + " " + Num(size.y());
      break;
    case StaticShape::Kind::kCylinder:
      type = "cylinder";
      size_text = Num(size.x()) + " " + Num(size.y());
      break;
    case StaticShape::Kind::kSphere:
      type = "sphere";
      size_text = Num(size.x());
      break;
    case StaticShape::Kind::kEllipsoid:
      type = "ellipsoid";
      break;
    case StaticShape::Kind::kPlane:
      type = "plane";
      size_text = Num(size.x()) + " " + Num(size.y()) + " 0.1";
      break;
  }
  // Each colliding static shape is its own jointless body, so MuJoCo's body-level broadphase culls
  // the ones far from the vehicle (one world body with hundreds of geoms made collision detection
  // the most expensive part of a step). Planes stay in the world body.
  const bool own_body = kind != StaticShape::Kind::kPlane;
  if (own_body) world_ << "    <body name=\"" << shape.geom << "\">\n  ";
  world_ << "    <geom name=\"" << shape.geom << "\" class=\"" << geom_class << "\" type=\"" << type
         << "\" pos=\"" << Vec(pos) << "\"";
  if (!quat.isApprox(Eigen::Quaterniond::Identity()))
    world_ << " quat=\"" << Quat(shape.orientation) << "\"";
  world_ << " size=\"" << size_text << "\" material=\"" << material << "\"/>\n";
  if (own_body) world_ << "    </body>\n";
  info_->structure.push_back(shape);
}

void SceneWriter::AddCollectionBin(double x, double y, double half_width, double height,
                                   const std::string& material) {
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  const double half = half_width;
  AddStatic("bin", StaticShape::Kind::kBox, Eigen::Vector3d(x, y, 0.01), id,
            Eigen::Vector3d(half, half, 0.01), material, "catcher");
  for (int s = 0; s < 4; ++s) {
    const double sx = s == 0 ? 1 : s == 1 ? -1 : 0, sy = s == 2 ? 1 : s == 3 ? -1 : 0;
    const Eigen::Vector3d pos(x + sx * half, y + sy * half, 0.5 * height);
    const Eigen::Vector3d size = sx != 0 ? Eigen::Vector3d(0.01, half, 0.5 * height)
                                         : Eigen::Vector3d(half, 0.01, 0.5 * height);
    AddStatic("bin", StaticShape::Kind::kBox, pos, id, size, material, "catcher");
  }
  info_->bins.push_back({"bin", Eigen::Vector3d(x, y, height),
                         Eigen::Vector3d(half - 0.01, half - 0.01, 0.5 * height)});
}

void SceneWriter::AddStaticSegment(const std::string& role, StaticShape::Kind kind,
                                   const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                   double radius, const std::string& material) {
  const Eigen::Vector3d d = b - a;
  const Eigen::Quaterniond q =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d.normalized());
  AddStatic(role, kind, 0.5 * (a + b), q, Eigen::Vector3d(radius, 0.5 * d.norm(), 0), material);
}

void SceneWriter::AddDecorMesh(const std::string& name, const MeshBuilder& mesh,
                               const std::string& material) {
  if (mesh.empty()) return;
  assets_ << "    <mesh name=\"" << name << "\" vertex=\"" << mesh.VertexText() << "\"";
  const std::string normals = mesh.NormalText(), uv = mesh.TexcoordText();
  if (!normals.empty()) assets_ << " normal=\"" << normals << "\"";
  if (!uv.empty()) assets_ << " texcoord=\"" << uv << "\"";
  assets_ << " face=\"" << mesh.FaceText() << "\"/>\n";
  world_ << "    <geom name=\"" << name << "\" class=\"decor\" type=\"mesh\" mesh=\"" << name
         << "\" material=\"" << material << "\"/>\n";
}

double SceneWriter::SampleRadius(Rng& rng) const {
  const FruitSpec& f = spec_.fruit;
  return rng.TruncatedNormal(f.radius_mean, f.radius_std, f.radius_min, f.radius_max);
}

std::string SceneWriter::SampleVariant(Rng& rng) const {
  const FruitSpec& f = spec_.fruit;
  const double x = rng.Uniform(0, f.red_weight + f.yellow_weight + f.green_weight);
  if (x < f.red_weight) return "red";
  if (x < f.red_weight + f.yellow_weight) return "yellow";
  return "green";
}

int SceneWriter::AddFruit(const Eigen::Vector3d& pos, double radius, const std::string& variant,
                          bool hanging, int plant) {
  FruitInfo fruit;
  const int index = static_cast<int>(info_->fruit.size());
  char name[32];
  std::snprintf(name, sizeof(name), "fruit_%03d", index);
  fruit.body = name;
  fruit.geom = name;
  fruit.variant = variant;
  fruit.radius = radius;
  fruit.mass = spec_.fruit.density * 4.0 / 3.0 * M_PI * radius * radius * radius;
  fruit.position = pos;
  fruit.on_ground = !hanging;
  fruit.plant = plant;
  info_->fruit.push_back(fruit);
  return index;
}

void SceneWriter::AddCamera(const std::string& name, const Eigen::Vector3d& pos,
                            const Eigen::Vector3d& target, double fovy) {
  const Eigen::Vector3d forward = (target - pos).normalized();
  const Eigen::Vector3d x = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = x.cross(forward);
  world_ << "    <camera name=\"" << name << "\" pos=\"" << Vec(pos) << "\" xyaxes=\"" << Vec(x)
         << " " << Vec(y) << "\" fovy=\"" << Num(fovy) << "\"/>\n";
}

void SceneWriter::EmitFruit(const Eigen::Vector3d& reference) {
  // Hanging fruit ranked by distance to the reference; ties keep generation order.
  std::vector<int> hanging;
  for (size_t i = 0; i < info_->fruit.size(); ++i) {
    if (!info_->fruit[i].on_ground) hanging.push_back(static_cast<int>(i));
  }
  std::stable_sort(hanging.begin(), hanging.end(), [&](int a, int b) {
    return (info_->fruit[a].position - reference).squaredNorm() <
           (info_->fruit[b].position - reference).squaredNorm();
  });
  const int max_pickable = spec_.fruit.max_pickable;
  std::vector<bool> pickable(info_->fruit.size(), false);
  for (size_t k = 0; k < hanging.size(); ++k) {
    if (max_pickable < 0 || static_cast<int>(k) < max_pickable) pickable[hanging[k]] = true;
  }
  for (size_t i = 0; i < info_->fruit.size(); ++i) {
    FruitInfo& fruit = info_->fruit[i];
    const std::string material = "apple_" + fruit.variant + std::to_string(i % 2);
    // Its own look: the skin turned (stem up within 25 degrees, any yaw) and tinted.
    Rng look(DeriveSeed(info_->seed, "fruit_look", i));
    const double axis_angle = look.Uniform(0, 2 * M_PI);
    const Eigen::Vector3d tilt_axis(std::cos(axis_angle), std::sin(axis_angle), 0);
    const Eigen::Quaterniond turn =
        Eigen::Quaterniond(Eigen::AngleAxisd(look.Uniform(0, 0.44), tilt_axis.normalized())) *
        Eigen::Quaterniond(Eigen::AngleAxisd(look.Uniform(0, 2 * M_PI), Eigen::Vector3d::UnitZ()));
    const double bright = look.Uniform(0.82, 1.0);
    const std::array<double, 3> tint = {bright, bright * look.Uniform(0.9, 1.0),
                                        bright * look.Uniform(0.88, 1.0)};
    const std::string geom = "<geom name=\"" + fruit.geom + "\" class=\"fruit\" size=\"" +
                             Num(fruit.radius) + "\" mass=\"" + Num(fruit.mass) + "\" material=\"" +
                             material + "\" quat=\"" + Quat(turn) + "\" rgba=\"" + Rgb(tint) +
                             " 1\"";
    fruit.pickable = fruit.on_ground || pickable[i];
    if (!fruit.pickable) {
      fruit.body.clear();
      world_ << "    <body name=\"" << fruit.geom << "_static\">" << geom << " pos=\""
             << Vec(fruit.position) << "\"/></body>\n";
      continue;
    }
    world_ << "    <body name=\"" << fruit.body << "\" pos=\"" << Vec(fruit.position) << "\">\n"
           << "      <freejoint name=\"" << fruit.body << "_root\"/>\n"
           << "      " << geom << "/>\n"
           << "    </body>\n";
    if (fruit.on_ground) continue;
    char name[32];
    std::snprintf(name, sizeof(name), "stem_%03zu", i);
    fruit.stem_weld = name;
    // A stiff stem (time constant 5 ms, the stiffest stable at 500 Hz): sags well under 1 mm.
    equality_ << "    <weld name=\"" << name << "\" body1=\"" << fruit.body
              << "\" solref=\"0.005 1\"/>\n";
    custom_ << "    <numeric name=\"breakable:" << name << "\" data=\""
            << Num(spec_.fruit.stem_break_force);
    if (spec_.fruit.stem_break_torque > 0) custom_ << " " << Num(spec_.fruit.stem_break_torque);
    custom_ << "\"/>\n";
  }
}

std::string SceneWriter::Finish(const std::string& model_name, const Eigen::Vector3d& reference) {
  EmitFruit(reference);
  int n_bodies = 0;
  for (const auto& f : info_->fruit) n_bodies += f.pickable;
  const LightingSpec& l = spec_.lighting;
  std::ostringstream out;
  out << "<!-- Generated by ffd::scenes::Generate (type " << spec_.type << ", seed " << info_->seed
      << "). Do not edit: regenerate from the spec. -->\n"
      << "<mujoco model=\"" << model_name << "\">\n"
      << "  <include file=\"aerial_manipulator.xml\"/>\n"
      << "  <size njmax=\"" << 6 * n_bodies + 800 << "\" nconmax=\"" << n_bodies + 200
      << "\"/>\n"
      // A fruit is held by finger friction alone: MuJoCo's default pyramidal cones with impratio 1
      // let it creep out of the grip (every grasp slipped in episodes); the vehicle's grasp tests
      // use these settings.
      << "  <option cone=\"elliptic\" impratio=\"10\"/>\n"
      << "  <statistic extent=\"2\" center=\"0 0 1\"/>\n"
      << "  <visual>\n"
      << "    <global offwidth=\"1280\" offheight=\"1024\"/>\n"
      << "    <quality offsamples=\"0\" numslices=\"12\" numstacks=\"6\" shadowsize=\"2048\"/>\n"
      << "    <headlight ambient=\"" << Num(l.ambient) << " " << Num(l.ambient) << " "
      << Num(l.ambient)
      << "\" diffuse=\"0.2 0.2 0.2\" specular=\"0 0 0\"/>\n"
      // znear / zfar are relative to the model extent: fixing the extent at 2 m gives 2 cm / 100 m
      // (MuJoCo's own extent, from the ground plane, put the near plane 0.6 m out).
      << "    <map znear=\"0.01\" zfar=\"50\"/>\n"
      << "  </visual>\n"
      << "  <default>\n"
      << "    <default class=\"static\"><geom contype=\"4\" conaffinity=\"1\" "
         "group=\"0\"/></default>\n"
      << "    <default class=\"catcher\"><geom contype=\"1\" conaffinity=\"1\" "
         "group=\"0\"/></default>\n"
      << "    <default class=\"decor\"><geom contype=\"0\" conaffinity=\"0\" "
         "group=\"0\"/></default>\n"
      << "    <default class=\"fruit\"><geom type=\"sphere\" contype=\"2\" conaffinity=\"1\" "
         "condim=\"3\" group=\""
      << info_->fruit_geom_group << "\" friction=\"0.9 0.01 0.001\"/></default>\n"
      << "  </default>\n"
      << "  <asset>\n"
      << assets_.str() << "  </asset>\n"
      << "  <worldbody>\n"
      << world_.str() << "  </worldbody>\n";
  if (!equality_.str().empty()) out << "  <equality>\n" << equality_.str() << "  </equality>\n";
  if (!custom_.str().empty()) out << "  <custom>\n" << custom_.str() << "  </custom>\n";
  out << "</mujoco>\n";
  return out.str();
}

}  // namespace ffd::scenes
