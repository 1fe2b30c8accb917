#include "eval/runner/episode_judge.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace ffd::eval {
namespace {

constexpr double kPickedHold = 2.0;    // s, held between both pads: "picked"
constexpr double kTargetMatch = 0.10;  // m, tracked target to a fruit's true position
constexpr double kRestSpeed = 0.05;    // m/s, a fruit slower than this is at rest

}  // namespace

EpisodeJudge::EpisodeJudge(const sim::WorldModel& model, const scenes::SceneInfo& info)
    : info_(info) {
  const mjModel* m = model.mj();
  finger_left_ = model.GeomId("finger_left");
  finger_right_ = model.GeomId("finger_right");
  fruit_.resize(info.fruit.size());
  geom_to_fruit_.assign(m->ngeom, -1);
  std::map<std::string, int> weld_index;
  for (size_t w = 0; w < model.breakable_welds().size(); ++w) {
    weld_index[model.breakable_welds()[w].name] = static_cast<int>(w);
  }
  weld_fruit_.assign(model.breakable_welds().size(), -1);
  for (size_t f = 0; f < info.fruit.size(); ++f) {
    const scenes::FruitInfo& fi = info.fruit[f];
    FruitTruth& t = fruit_[f];
    t.geom = model.GeomId(fi.geom);
    geom_to_fruit_[t.geom] = static_cast<int>(f);
    if (fi.body.empty()) continue;
    t.body = model.BodyId(fi.body);
    t.qvel_adr = m->jnt_dofadr[m->body_jntadr[t.body]];
    const auto it = weld_index.find(fi.stem_weld);
    if (it != weld_index.end()) {
      t.weld = it->second;
      weld_fruit_[it->second] = static_cast<int>(f);
    }
  }
  touch_left_.assign(info.fruit.size(), 0);
  touch_right_.assign(info.fruit.size(), 0);
}

void EpisodeJudge::AfterStep(const sim::WorldState& state) {
  const mjData* d = state.mj_data();
  const double t = state.time();
  std::vector<int> touched;
  for (int k = 0; k < d->ncon; ++k) {
    const mjContact& c = d->contact[k];
    for (const auto& [finger, other] : {std::pair{c.geom1, c.geom2}, std::pair{c.geom2, c.geom1}}) {
      if (finger != finger_left_ && finger != finger_right_) continue;
      const int f = geom_to_fruit_[other];
      if (f < 0) continue;
      (finger == finger_left_ ? touch_left_ : touch_right_)[f] = 1;
      touched.push_back(f);
    }
  }
  // Only detached fruit can be held; the others' counters stay reset.
  for (size_t w = 0; w < state.welds().size(); ++w) {
    const int f = weld_fruit_[w];
    if (f < 0 || !state.welds()[w].released) continue;
    FruitTruth& ft = fruit_[f];
    const bool held = touch_left_[f] && touch_right_[f];
    if (held && ft.held_since < 0) {
      ft.held_since = t;
      ft.holds.push_back({t, t});
    }
    if (held && ft.first_held < 0) ft.first_held = t;
    if (held) ft.holds.back().second = t;
    if (!held) ft.held_since = -1;
  }
  for (const int f : touched) touch_left_[f] = touch_right_[f] = 0;
  // Where the fruit that were ever held are, in case a later step faults (a few fruit at most).
  for (size_t f = 0; f < fruit_.size(); ++f) {
    FruitTruth& ft = fruit_[f];
    if (ft.holds.empty() || ft.body < 0) continue;
    ft.in_bin = InBin(state, static_cast<int>(f));
    ft.position = Eigen::Vector3d(d->xpos + 3 * ft.body);
  }
}

const AttemptRecord& EpisodeJudge::AddAttempt(const controller::Attempt& a) {
  AttemptRecord r;
  r.index = num_attempts();
  r.outcome = a.outcome;
  r.track_id = a.track_id;
  r.target = a.target;
  r.start_time = a.start_time;
  r.end_time = a.end_time;
  for (size_t f = 0; f < fruit_.size() && a.track_id >= 0; ++f) {
    const double first = fruit_[f].first_held;
    if (first >= a.start_time && first <= a.end_time) r.fruit = static_cast<int>(f);
  }
  if (r.fruit < 0 && a.track_id >= 0) r.fruit = FruitAt(a.target);
  if (r.fruit >= 0) {
    r.target_error = (info_.fruit[r.fruit].position - a.target).norm();
    r.fruit_pickable = Pickable(r.fruit);
  }
  records_.push_back(r);
  return records_.back();
}

int EpisodeJudge::FruitAt(const Eigen::Vector3d& target) const {
  int fruit = -1;
  double best = kTargetMatch;
  for (size_t f = 0; f < info_.fruit.size(); ++f) {
    const double e = (info_.fruit[f].position - target).norm();
    if (e < best) {
      best = e;
      fruit = static_cast<int>(f);
    }
  }
  return fruit;
}

bool EpisodeJudge::InBin(const sim::WorldState& state, int f) const {
  const FruitTruth& ft = fruit_[f];
  if (ft.body < 0) return false;
  const mjData* d = state.mj_data();
  const Eigen::Vector3d p(d->xpos + 3 * ft.body);
  const Eigen::Vector3d v(d->qvel + ft.qvel_adr);
  if (v.norm() > kRestSpeed) return false;
  for (const scenes::BinInfo& bin : info_.bins) {
    const Eigen::Vector3d q = p - bin.center;  // centre of the opening at the rim
    if (std::abs(q.x()) <= bin.half_extents.x() && std::abs(q.y()) <= bin.half_extents.y() &&
        q.z() <= 0 && q.z() >= -2 * bin.half_extents.z()) {
      return true;
    }
  }
  return false;
}

std::vector<AttemptRecord> EpisodeJudge::Judge(const sim::WorldState& state, bool healthy) const {
  std::vector<AttemptRecord> out = records_;
  std::map<int, int> last_on_fruit;
  for (const AttemptRecord& r : out) {
    if (r.fruit >= 0) last_on_fruit[r.fruit] = r.index;
  }
  for (AttemptRecord& r : out) {
    if (r.fruit < 0) continue;
    const FruitTruth& ft = fruit_[r.fruit];
    r.stem_released = ft.weld >= 0 && state.welds()[ft.weld].released;
    double first_hold = -1;  // the first hold that began during this attempt
    for (const auto& [from, to] : ft.holds) {
      if (from < r.start_time || from > r.end_time) continue;
      if (first_hold < 0) first_hold = from;
      if (to - from >= kPickedHold) r.picked = true;
    }
    r.held = first_hold >= 0;
    const double released_at = ft.weld >= 0 ? state.welds()[ft.weld].release_time : -1;
    r.knocked_off = r.stem_released && released_at >= r.start_time && released_at <= r.end_time &&
                    (!r.held || released_at < first_hold);
    const mjData* d = state.mj_data();
    const bool in_bin = healthy ? InBin(state, r.fruit) : ft.in_bin;
    r.fruit_end = ft.body < 0 ? info_.fruit[r.fruit].position
                  : healthy   ? Eigen::Vector3d(d->xpos + 3 * ft.body)
                              : ft.position;
    r.in_bin = last_on_fruit[r.fruit] == r.index && in_bin;
    r.success = r.held && r.stem_released && r.in_bin;
    // A fruit off its stem before the hold that still ends in the bin (the closing fingers broke
    // the stem a moment before both pads held: seen twice in 16 farm attempts) is a success.
    if (r.knocked_off && !r.success) r.outcome = controller::Outcome::kKnockedOff;
  }
  return out;
}

}  // namespace ffd::eval
