// Perception to targets: a detection box and the depth image inside it become a 3-D fruit position
// in the world, through the camera intrinsics, the camera extrinsics and the odometry.
#pragma once

#include <Eigen/Geometry>

#include <vector>

#include "controller/detection.h"
#include "controller/observation.h"
#include "controller/rigid_state.h"

namespace ffd::controller {

struct LocalisationParams {
  double central_fraction = 0.5;  // side of the central region sampled, as a fraction of the box
  double min_depth = 0.1;         // m, nearer readings are ignored (lens, own arm)
  double max_depth = 6.0;         // m, farther readings are ignored
  int min_valid_pixels = 4;       // fewer valid depth pixels: no position
  double centre_behind_surface = 0.035;  // m, fruit centre behind its visible surface (a radius)
  // Shorter over longer box side. Fruit are round: a flatter box is a fruit partly hidden (by the
  // vehicle's own gripper as it closes in, or by leaves) or cut by the image border, and its
  // centre is not the fruit's (seen in MuJoCo episodes: 2-3 cm off while grasping).
  double min_box_aspect = 0.6;
  // The box's longer side against a fruit of radius centre_behind_surface at the measured depth:
  // more than this relative difference means the depth is of something else (a leaf in front,
  // the canopy behind a small fruit) and the position would be wrong by decimetres.
  double size_tolerance = 0.4;
  // m, largest spread (10th to 90th percentile) of the central region's depths: a fruit's own
  // surface there spans a few millimetres, so more is a leaf or branch across part of it, and the
  // median mixed the two (orchard fruit seen through leaves were placed 5-15 cm off).
  double max_depth_spread = 0.03;
  // A region whose depths spread wider is not refused outright when its farthest layer (readings
  // within max_depth_spread of each other) holds at least this share of them: in the central half
  // of a round fruit's box anything nearer than the fruit is in front of it, so the farthest layer
  // is the fruit's surface (orchard fruit 40 % behind a leaf had every box refused and their
  // tracks were lost on approach). 0 or more than 1: refuse every mixed region, as before.
  double min_layer_fraction = 0.25;
  // m, a fruit is hidden (ShouldSee) when the depth at its projection is this much nearer than
  // its visible surface: a leaf or branch in front.
  double occlusion_margin = 0.05;
  // A box narrower one way than the other whose short side is cut on one end (the image border,
  // or something occlusion_margin nearer than the fruit just past that edge: the vehicle's own
  // open gripper at the stop, a leaf) is of a round fruit whose hidden part lies beyond that
  // edge: its centre is put a half-diameter (the longer side) from the opposite, uncut edge. The
  // box centre itself put fruit at the stop 1 cm too high, the gripper hiding their lower part,
  // and the pads pushed them off their stems as the arm reached (issue 17's knock-offs).
  bool recentre_cut_boxes = true;
};

enum class LocalisationStatus {
  kOk,
  kOutsideImage,  // the box's central region has no pixel inside the image
  kNoDepth,       // too few valid depth readings in it
  kPartial,       // the box is far from square (min_box_aspect) away from the border: partly hidden
  kSizeMismatch,  // box size and depth disagree for a fruit of the expected radius
  kMixedDepth,    // the central region's depths spread wider than a fruit's surface
};
const char* LocalisationStatusName(LocalisationStatus status);

struct LocalisedTarget {
  LocalisationStatus status = LocalisationStatus::kNoDepth;
  Eigen::Vector3d p_camera = Eigen::Vector3d::Zero();  // m, fruit centre, camera (OpenCV) frame
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();   // m, fruit centre, world
  double depth = 0;  // m, median depth of the central region (the visible surface)
  // The depth is that of the region's farthest layer, something nearer covered part of it
  // (LocalisationParams::min_layer_fraction).
  bool layered = false;
  double score = 0;  // the detection's
  bool ok() const { return status == LocalisationStatus::kOk; }
};

// The fruit centre behind `detection`: the ray through the box centre, at the median depth of the
// box's central region (of its farthest layer when the region mixes depths) plus
// `centre_behind_surface` along the ray.
LocalisedTarget LocaliseDetection(const Detection& detection, const CameraView& camera,
                                  const RigidState& odometry, const LocalisationParams& params);

// The ray from the camera centre through the box centre, in the world: the bearing of a box whose
// depth was refused (no_depth, mixed_depth, size_mismatch). `direction` is a unit vector.
void BoxRay(const Detection& detection, const CameraView& camera, const RigidState& odometry,
            Eigen::Vector3d* origin, Eigen::Vector3d* direction);

// The range along the box's ray (m) of a fruit of radius centre_behind_surface whose longer box
// side is the box's: the depth a box's size alone gives.
double SizeRange(const Detection& detection, const CameraView& camera,
                 const LocalisationParams& params);

// Which boxes repeat a higher-scored box of the same frame: IoU with it at least `iou` (0: none
// do). FFD has no NMS and may put a second, lower-scored box on a fruit at a tile border; as a
// measurement of its own it starts a track beside the fruit's and starves it (issue 17). Ties in
// score keep the earlier box.
std::vector<bool> DuplicateBoxes(const std::vector<Detection>& detections, double iou);

// Whether a fruit centred at `p_world` should have been detected in this frame: in front of the
// camera within [min_depth, max_depth], its whole disc inside the image, and not behind something
// nearer in the depth image (a hole there says nothing, so it counts as seen).
bool ShouldSee(const Eigen::Vector3d& p_world, const CameraView& camera, const RigidState& odometry,
               const LocalisationParams& params);

// The valid depths (within [min_depth, max_depth]) in pixel rectangle [u0, u1) x [v0, v1), clipped
// to the image.
std::vector<float> ValidDepths(const CameraView& camera, int u0, int v0, int u1, int v1,
                               double min_depth, double max_depth);

// Median of the valid depths (within [min_depth, max_depth]) in pixel rectangle [u0, u1) x [v0,
// v1), clipped to the image; 0 when fewer than `min_valid` are valid. `count` gets the number of
// valid.
double MedianDepth(const CameraView& camera, int u0, int v0, int u1, int v1, double min_depth,
                   double max_depth, int min_valid, int* count);

}  // namespace ffd::controller
