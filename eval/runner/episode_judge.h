// Eval's judgement of grasp attempts from sim truth (the controller's own verdict is kept beside
// it): which fruit an attempt went for, whether its stem broke, whether it was held between both
// finger pads for 2 s ("picked"), and whether it came to rest inside the bin ("success").
#pragma once

#include <utility>
#include <vector>

#include "controller/mission.h"
#include "eval/runner/episode.h"
#include "scenes/scene_info.h"
#include "sim/world_model.h"
#include "sim/world_state.h"

namespace ffd::eval {

class EpisodeJudge {
 public:
  EpisodeJudge(const sim::WorldModel& model, const scenes::SceneInfo& info);

  // Bookkeeping after every physics step: which detached fruit both pads touch, and for how long.
  void AfterStep(const sim::WorldState& state);

  // Records an attempt the mission ended and finds its fruit: the one first held during it, else
  // the fruit nearest the tracked target (within 10 cm).
  const AttemptRecord& AddAttempt(const controller::Attempt& attempt);
  int num_attempts() const { return static_cast<int>(records_.size()); }
  // The fruit nearest a tracked target, within 10 cm (SceneInfo::fruit index; -1: none), and
  // whether it can be picked (a free body on a stem; static fruit cannot).
  int FruitAt(const Eigen::Vector3d& target) const;
  bool Pickable(int fruit) const { return fruit >= 0 && fruit_[fruit].weld >= 0; }

  // The records judged on the final state: stem released, picked, at rest in a bin, success.
  // A fruit in the bin credits only the last attempt on it. After a simulation fault MuJoCo has
  // reset the state, so `healthy` false judges where each fruit was at the last healthy step.
  std::vector<AttemptRecord> Judge(const sim::WorldState& state, bool healthy = true) const;

 private:
  struct FruitTruth {
    int body = -1, geom = -1;
    int weld = -1;                            // index into the model's breakable welds; -1 none
    int qvel_adr = -1;                        // free joint velocity address
    double held_since = -1, first_held = -1;  // s
    std::vector<std::pair<double, double>> holds;  // s, [from, to] of each hold
    // At the last step judged: at rest in a bin, and where (kept for fruit ever held).
    bool in_bin = false;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
  };
  bool InBin(const sim::WorldState& state, int f) const;

  const scenes::SceneInfo& info_;
  int finger_left_ = -1, finger_right_ = -1;
  std::vector<FruitTruth> fruit_;              // parallel to info.fruit
  std::vector<int> geom_to_fruit_;             // per geom, -1 if not a fruit
  std::vector<int> weld_fruit_;                // per breakable weld, its fruit
  std::vector<int> touch_left_, touch_right_;  // per fruit, scratch (this step)
  std::vector<AttemptRecord> records_;
};

}  // namespace ffd::eval
