#include "sim/world_model.h"

#include "sim/mujoco_errors.h"

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace ffd::sim {
namespace {

constexpr const char* kBreakablePrefix = "breakable:";

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

void AddToVfs(mjVFS* vfs, const std::string& file_name, const std::string& bytes) {
  if (mj_makeEmptyFileVFS(vfs, file_name.c_str(), static_cast<int>(bytes.size())) != 0) {
    throw ModelError("cannot add '" + file_name +
                     "' to MuJoCo's virtual file system (full or duplicate)");
  }
  int index = mj_findFileVFS(vfs, file_name.c_str());
  std::memcpy(vfs->filedata[index], bytes.data(), bytes.size());
}

std::shared_ptr<const mjModel> Compile(const char* file_name, const mjVFS* vfs,
                                       const std::string& source, const LoadOptions& options) {
  InstallMujocoHandlers();
  char error[1024] = "";
  mjModel* raw = mj_loadXML(file_name, vfs, error, sizeof(error));
  if (!raw) {
    throw ModelError(source + ": " + (error[0] ? error : "MuJoCo could not load the model"));
  }
  if (!(options.physics_hz > 0)) {
    mj_deleteModel(raw);
    throw ModelError(source + ": physics_hz must be > 0, got " +
                     std::to_string(options.physics_hz));
  }
  raw->opt.timestep = 1.0 / options.physics_hz;
  return std::shared_ptr<const mjModel>(
      raw, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
}

}  // namespace

WorldModel WorldModel::FromFile(const std::string& path, const LoadOptions& options) {
  std::ifstream probe(path);
  if (!probe) throw ModelError(path + ": cannot open MJCF file");
  return WorldModel(Compile(path.c_str(), nullptr, path, options), path);
}

WorldModel WorldModel::FromXmlString(const std::string& xml, const std::string& name,
                                     const std::map<std::string, std::string>& assets,
                                     const LoadOptions& options) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string main_file = "__ffdtb_main__.xml";
  AddToVfs(vfs.get(), main_file, xml);
  for (const auto& [file_name, bytes] : assets) AddToVfs(vfs.get(), file_name, bytes);
  return WorldModel(Compile(main_file.c_str(), vfs.get(), name, options), name);
}

WorldModel::WorldModel(std::shared_ptr<const mjModel> model, std::string source)
    : model_(std::move(model)), source_(std::move(source)) {
  const mjModel* m = model_.get();
  const size_t prefix_len = std::strlen(kBreakablePrefix);
  for (int i = 0; i < m->nnumeric; ++i) {
    const char* numeric_name = m->names + m->name_numericadr[i];
    if (std::strncmp(numeric_name, kBreakablePrefix, prefix_len) != 0) continue;
    BreakableWeld weld;
    weld.name = numeric_name + prefix_len;
    weld.equality_id = mj_name2id(m, mjOBJ_EQUALITY, weld.name.c_str());
    if (weld.equality_id < 0) {
      throw ModelError(source_ + ": custom numeric '" + numeric_name +
                       "' names no equality constraint '" + weld.name + "'");
    }
    if (m->eq_type[weld.equality_id] != mjEQ_WELD) {
      throw ModelError(source_ + ": breakable constraint '" + weld.name + "' must be a weld");
    }
    const int size = m->numeric_size[i];
    const mjtNum* data = m->numeric_data + m->numeric_adr[i];
    if (size < 1 || !(data[0] > 0)) {
      throw ModelError(source_ + ": '" + numeric_name +
                       "' needs data=\"MAX_FORCE [MAX_TORQUE]\" with MAX_FORCE > 0");
    }
    weld.max_force = data[0];
    weld.max_torque = size >= 2 ? data[1] : 0.0;
    breakable_welds_.push_back(weld);
  }
}

int WorldModel::IdOrThrow(int type, const std::string& name, const char* what) const {
  int id = mj_name2id(model_.get(), type, name.c_str());
  if (id < 0) throw ModelError(source_ + ": no " + std::string(what) + " named '" + name + "'");
  return id;
}

int WorldModel::BodyId(const std::string& name) const {
  return IdOrThrow(mjOBJ_BODY, name, "body");
}
bool WorldModel::HasBody(const std::string& name) const {
  return mj_name2id(mj(), mjOBJ_BODY, name.c_str()) >= 0;
}
int WorldModel::GeomId(const std::string& name) const {
  return IdOrThrow(mjOBJ_GEOM, name, "geom");
}
int WorldModel::CameraId(const std::string& name) const {
  return IdOrThrow(mjOBJ_CAMERA, name, "camera");
}
int WorldModel::ActuatorId(const std::string& name) const {
  return IdOrThrow(mjOBJ_ACTUATOR, name, "actuator");
}
int WorldModel::SensorId(const std::string& name) const {
  return IdOrThrow(mjOBJ_SENSOR, name, "sensor");
}
int WorldModel::SiteId(const std::string& name) const {
  return IdOrThrow(mjOBJ_SITE, name, "site");
}
int WorldModel::JointId(const std::string& name) const {
  return IdOrThrow(mjOBJ_JOINT, name, "joint");
}

double WorldModel::SubtreeMass(int body_id) const {
  if (body_id < 0 || body_id >= model_->nbody) throw ModelError(source_ + ": body id out of range");
  return model_->body_subtreemass[body_id];
}

std::vector<std::string> FindAttachments(const WorldModel& model,
                                         const std::vector<ContactOnlyBody>& bodies,
                                         const std::string& what) {
  const mjModel* m = model.mj();
  std::vector<std::string> out;
  auto name = [&](int type, int id) {
    const char* n = mj_id2name(m, type, id);
    return std::string(n ? n : "#" + std::to_string(id));
  };
  if (m->nmocap > 0) out.push_back("model has " + std::to_string(m->nmocap) + " mocap bodies");
  std::map<int, const ContactOnlyBody*> of_body;
  for (const ContactOnlyBody& c : bodies) {
    const int b = mj_name2id(m, mjOBJ_BODY, c.body.c_str());
    if (b < 0) continue;
    of_body[b] = &c;
    if (m->body_parentid[b] != 0) {
      out.push_back(what + " body '" + c.body + "' is a child of '" +
                    name(mjOBJ_BODY, m->body_parentid[b]) + "', not of the world");
    }
    if (m->body_mocapid[b] >= 0) out.push_back(what + " body '" + c.body + "' is a mocap body");
  }
  for (int e = 0; e < m->neq; ++e) {
    const bool binds_bodies = m->eq_type[e] == mjEQ_WELD || m->eq_type[e] == mjEQ_CONNECT;
    if (!binds_bodies) continue;
    for (const int obj : {m->eq_obj1id[e], m->eq_obj2id[e]}) {
      const auto it = of_body.find(obj);
      if (it == of_body.end()) continue;
      const ContactOnlyBody& c = *it->second;
      const int other = obj == m->eq_obj1id[e] ? m->eq_obj2id[e] : m->eq_obj1id[e];
      const std::string eq = name(mjOBJ_EQUALITY, e);
      if (eq != c.allowed_weld || other != 0 || m->eq_type[e] != mjEQ_WELD) {
        out.push_back("equality '" + eq + "' binds " + what + " '" + c.body + "' to '" +
                      name(mjOBJ_BODY, other) + "' (only its " + what +
                      "'s own weld to the world may)");
      }
    }
  }
  return out;
}

}  // namespace ffd::sim
