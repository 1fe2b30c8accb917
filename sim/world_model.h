// The immutable description of a simulated world, compiled once from MJCF and shared read-only by
// every episode and thread (MuJoCo's mjModel / mjData split; see ../shared/design/STYLE.md, rule
// 1).
#pragma once

#include <mujoco/mujoco.h>

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ffd::sim {

// Raised for bad user input: a missing file, MJCF that MuJoCo rejects, an unknown name.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A weld equality constraint that releases once the force through it exceeds a threshold.
// Declared in MJCF as <custom><numeric name="breakable:EQ_NAME" data="MAX_FORCE [MAX_TORQUE]"/>,
// so the file alone says which constraints can break and how hard.
struct BreakableWeld {
  int equality_id = -1;   // index into mjModel::eq_*
  std::string name;       // the equality constraint's name
  double max_force = 0;   // N, norm of the linear constraint force
  double max_torque = 0;  // N m, norm of the angular constraint force; 0 = not checked
};

struct LoadOptions {
  double physics_hz = 500;  // overrides <option timestep>: the fixed physics rate
};

class WorldModel {
 public:
  // Compiles an MJCF file; includes and assets resolve relative to its folder.
  static WorldModel FromFile(const std::string& path, const LoadOptions& options = {});
  // Compiles MJCF text. `assets` maps file names used inside the MJCF (textures, meshes, includes)
  // to their bytes; `name` appears in error messages.
  static WorldModel FromXmlString(const std::string& xml, const std::string& name = "<memory>",
                                  const std::map<std::string, std::string>& assets = {},
                                  const LoadOptions& options = {});

  const mjModel* mj() const { return model_.get(); }
  double timestep() const { return model_->opt.timestep; }  // s
  const std::vector<BreakableWeld>& breakable_welds() const { return breakable_welds_; }
  const std::string& source() const { return source_; }  // path or name it was loaded from

  // Id lookups that throw ModelError naming the missing object.
  int BodyId(const std::string& name) const;
  bool HasBody(const std::string& name) const;
  int GeomId(const std::string& name) const;
  int CameraId(const std::string& name) const;
  int ActuatorId(const std::string& name) const;
  int SensorId(const std::string& name) const;
  int SiteId(const std::string& name) const;
  int JointId(const std::string& name) const;

  // Total mass of the subtree rooted at `body_id` (kg).
  double SubtreeMass(int body_id) const;

 private:
  WorldModel(std::shared_ptr<const mjModel> model, std::string source);
  int IdOrThrow(int type, const std::string& name, const char* what) const;

  std::shared_ptr<const mjModel> model_;
  std::string source_;
  std::vector<BreakableWeld> breakable_welds_;
};

// A body that only contact may hold (a fruit): a free child of the world, bound by no equality
// constraint but its own weld to the world, if it has one.
struct ContactOnlyBody {
  std::string body;
  std::string allowed_weld;  // empty: none
};
// Ways the model could hold such bodies by anything but contact: other equality constraints on
// them, bodies that are not children of the world, mocap bodies. One line per violation, naming
// the objects (`what` names the kind of body, e.g. "fruit"); empty when the model is honest.
std::vector<std::string> FindAttachments(const WorldModel& model,
                                         const std::vector<ContactOnlyBody>& bodies,
                                         const std::string& what);

}  // namespace ffd::sim
