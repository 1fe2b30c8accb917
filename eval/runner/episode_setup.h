// What the episode runner derives from a generated scene for the controller and for judging:
// the static structure as planner obstacles, the scan pattern in front of the work faces, the bin,
// and the check that fruit can be held by contact alone.
#pragma once

#include <string>
#include <vector>

#include "controller/controller.h"
#include "controller/static_obstacle.h"
#include "eval/runner/episode.h"
#include "scenes/scene_info.h"
#include "scenes/scene_spec.h"
#include "sim/world_model.h"

namespace ffd::eval {

// SceneInfo's static structure (trunks, branches, racks, shelves, walls, ceiling, pipes, bins,
// clutter) as planner primitives; planes become thin boxes, the ground and floor are left out
// (the vehicle never flies at their height). Ids are indices into SceneInfo::structure; then
// SceneInfo::foliage, marked foliage, with ids structure.size() + its index.
std::vector<controller::StaticObstacle> StaticObstaclesFromScene(const scenes::SceneInfo& info);

// The scan: from the spawn pose `spawn` along its work face (centre, then either side), looking
// at the face. Only that face: scenes make the fruit nearest the first spawn pose breakable
// (fruit.max_pickable), and a neighbouring face's fruit may be static geoms.
std::vector<controller::ScanWaypoint> ScanForScene(const scenes::SceneInfo& info, int spawn);

// The fruit the mission may pick: a box around the scanned face (out to the crown's or rack's
// aisle side, 0.5 m into it). Fruit elsewhere are left alone (those far from the spawn are static
// in generated scenes: scenes' fruit.max_pickable), and so are fallen fruit.
Eigen::AlignedBox3d WorkAreaForScene(const scenes::SceneInfo& info, int spawn);

// The controller's configuration for this scene (scan, bin, fruit size and mass, altitude floor,
// odometry latency), then `config.controller`'s overrides.
controller::ControllerConfig ControllerConfigForScene(const scenes::SceneInfo& info,
                                                      const scenes::SceneSpec& spec,
                                                      const EpisodeConfig& config);

// Ways a fruit could be held by anything but contact: equality constraints on a fruit other than
// its own stem weld, fruit bodies that are not children of the world, mocap bodies. One line per
// violation, naming the object; empty when the model is honest.
std::vector<std::string> FindFruitAttachments(const sim::WorldModel& model,
                                              const scenes::SceneInfo& info);

}  // namespace ffd::eval
