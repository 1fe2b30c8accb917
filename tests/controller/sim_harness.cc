#include "tests/controller/sim_harness.h"

#include <fstream>
#include <sstream>

#include "eval/runner/vehicle_io.h"
#include "ffdtb/source_dir.h"

namespace ffd::controller::testing {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

sim::WorldModel Load(const std::string& scene_xml) {
  if (scene_xml.empty()) return sim::WorldModel::FromFile(VehicleMjcfPath());
  return sim::WorldModel::FromXmlString(scene_xml, "controller_test_scene",
                                        {{"aerial_manipulator.xml", ReadFile(VehicleMjcfPath())}});
}

}  // namespace

std::string VehicleMjcfPath() { return FFDTB_SOURCE_DIR "/assets/vehicle/aerial_manipulator.xml"; }

std::string VehicleScene(const std::string& body_xml, const std::string& extra_xml) {
  return R"(<mujoco><include file="aerial_manipulator.xml"/>
    <option cone="elliptic" impratio="10"/><worldbody>)" +
         body_xml + "</worldbody>" + extra_xml + "</mujoco>";
}

SimHarness::SimHarness(const std::string& scene_xml)
    : model_(Load(scene_xml)),
      vehicle_(sim::Vehicle::Find(model_)),
      state_(model_),
      params_(eval::VehicleParamsFromSim(model_, vehicle_)) {
  ResetToHover();
}

void SimHarness::ResetToHover() {
  state_.Reset();
  eval::SetHoverStart(vehicle_, params_, &state_);
}

RigidState SimHarness::Truth() const { return eval::ReadTruth(vehicle_, state_); }
ImuSample SimHarness::Imu() const { return eval::ReadImu(vehicle_, state_); }
ArmAngles SimHarness::Arm() const { return eval::ReadArm(vehicle_, state_); }
GripperSensors SimHarness::Gripper() const { return eval::ReadGripper(vehicle_, state_); }
void SimHarness::Apply(const Command& command) { eval::ApplyCommand(vehicle_, command, &state_); }

}  // namespace ffd::controller::testing
