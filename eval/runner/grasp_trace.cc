#include "eval/runner/grasp_trace.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "eval/runner/episode_log.h"

namespace ffd::eval {
namespace {

constexpr double kNearest = 0.2;  // m, farther than this from the grasp centre: no fruit

bool Traced(controller::MissionPhase p) {
  using controller::MissionPhase;
  return p == MissionPhase::kReach || p == MissionPhase::kGrasp || p == MissionPhase::kPull ||
         p == MissionPhase::kRetreat || p == MissionPhase::kDrop;
}

}  // namespace

GraspTrace::GraspTrace(const sim::WorldModel& model, const scenes::SceneInfo& info, int root_body,
                       const std::string& path)
    : root_body_(root_body), out_(path, std::ios::trunc) {
  if (!out_) throw std::runtime_error("cannot write " + path);
  const mjModel* m = model.mj();
  root_dof_ = m->jnt_dofadr[m->body_jntadr[root_body]];
  grasp_site_ = model.SiteId("grasp_center");
  finger_left_ = model.GeomId("finger_left");
  finger_right_ = model.GeomId("finger_right");
  every_ = std::max(1, static_cast<int>(std::lround(0.01 / model.timestep())));
  for (const scenes::FruitInfo& f : info.fruit) {
    fruit_bodies_.push_back(f.body.empty() ? -1 : model.BodyId(f.body));
  }
}

void GraspTrace::AfterStep(const sim::WorldState& state, controller::MissionPhase phase) {
  if (!Traced(phase)) {
    step_ = 0;
    return;
  }
  if (step_++ % every_ != 0) return;
  const mjData* d = state.mj_data();
  const Eigen::Map<const Eigen::Vector3d> grasp(d->site_xpos + 3 * grasp_site_);
  // The hand's rotation (row-major in MuJoCo): its columns are the hand's axes in the world.
  const Eigen::Matrix3d hand = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      d->site_xmat + 9 * grasp_site_);

  int fruit = -1;
  double nearest = kNearest;
  for (size_t i = 0; i < fruit_bodies_.size(); ++i) {
    if (fruit_bodies_[i] < 0) continue;
    const double dist =
        (Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * fruit_bodies_[i]) - grasp).norm();
    if (dist < nearest) nearest = dist, fruit = static_cast<int>(i);
  }
  nlohmann::json line = {{"t", Rounded(d->time, 1000)},
                         {"phase", controller::MissionPhaseName(phase)}};
  line["fruit"] = fruit;
  if (fruit >= 0) {
    const Eigen::Map<const Eigen::Vector3d> at(d->xpos + 3 * fruit_bodies_[fruit]);
    line["fruit_in_hand"] = Rounded(hand.transpose() * (at - grasp), 1e4);
  }
  // Normal force and height (hand z) of each pad's contacts with anything.
  double force[2] = {0, 0}, height[2] = {0, 0};
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const bool left = con.geom1 == finger_left_ || con.geom2 == finger_left_;
    const bool right = con.geom1 == finger_right_ || con.geom2 == finger_right_;
    if (!left && !right) continue;
    const int side = left ? 0 : 1;
    force[side] += sim::ContactNormalForce(state, c);
    height[side] = hand.col(2).dot(Eigen::Map<const Eigen::Vector3d>(con.pos) - grasp);
  }
  line["pad_force"] = {Rounded(force[0], 100), Rounded(force[1], 100)};
  line["pad_height"] = {Rounded(height[0], 1e4), Rounded(height[1], 1e4)};
  line["velocity"] = Rounded(Eigen::Map<const Eigen::Vector3d>(d->qvel + root_dof_), 1000);
  const Eigen::Quaterniond q(d->xquat[4 * root_body_], d->xquat[4 * root_body_ + 1],
                             d->xquat[4 * root_body_ + 2], d->xquat[4 * root_body_ + 3]);
  const Eigen::Vector3d body_z = q * Eigen::Vector3d::UnitZ();
  line["tilt"] = Rounded(std::acos(std::clamp(body_z.z(), -1.0, 1.0)), 1e4);
  out_ << line.dump() << '\n';
  out_.flush();
}

}  // namespace ffd::eval
