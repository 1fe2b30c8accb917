// grasp.jsonl: a physics-rate record of every grasp, to find out why a fruit slipped, was knocked
// off or was missed. The camera-rate frames.jsonl cannot show it: a slip at the stem break takes
// 0.1 s, and a hand that sinks while the fingers close moves 5 cm in 0.2 s. From the reach to the
// drop, every 10 ms, a line says where the fruit nearest the grasp centre sits in the hand's
// frame, how hard each pad presses on it and at what height, and how the vehicle moves.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "controller/mission.h"
#include "scenes/scene_info.h"
#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::eval {

class GraspTrace {
 public:
  // Truncates `path`. `root_body`: the vehicle's free body.
  GraspTrace(const sim::WorldModel& model, const scenes::SceneInfo& info, int root_body,
             const std::string& path);

  // After every physics step: a line every `every` steps while `phase` is reach to drop.
  void AfterStep(const sim::WorldState& state, controller::MissionPhase phase);

 private:
  int root_body_ = -1, root_dof_ = -1;
  int grasp_site_ = -1, finger_left_ = -1, finger_right_ = -1;
  std::vector<int> fruit_bodies_;  // per SceneInfo::fruit, -1 for a static fruit
  int every_ = 5, step_ = 0;
  std::ofstream out_;
};

}  // namespace ffd::eval
