#pragma once
/// @file
/// The robot at the key moments of a crossing, after the paper's Figs. 12 and 13 (left panels):
/// the trunk and legs of the kinematics (LegSegmentsInBody: hip, end of the rod c, knee, foot)
/// at a recorded sample, drawn from above on an elevation map and from the side over the
/// terrain's profile.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/output/canvas.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/trial.h"
#include "foothold/terrain/terrain.h"

namespace foothold {

/// A moment of the crossing: the first touchdown of a front foot (Fig. 12) or a back foot
/// (Fig. 13) on top of the step.
struct CrossingMoment {
  Leg leg{Leg::kLF};      ///< The foot that touched down on the step.
  double t_s{0.0};        ///< Its touchdown time [s].
  std::size_t sample{0};  ///< The record's first sample at or after t_s.
};

/// The two moments of `record`: [0] a front foot onto the step, [1] a back foot onto it; a
/// moment the trial did not reach is nullopt. A foot is on the step when it touched down higher
/// than half of `step_height_m` (the floor is at 0).
std::array<std::optional<CrossingMoment>, 2> CrossingKeyMoments(const TrialRecord& record,
                                                                double step_height_m);

/// The robot's joint points in W: per leg (kAllLegs order) hip, end of the rod c, knee, foot.
using RobotSkeleton = PerLeg<std::array<Eigen::Vector3d, 4>>;

/// The skeleton of `robot` with the trunk at X_W_B and the joints at `q` (forward kinematics).
RobotSkeleton SkeletonInWorld(const RobotModel& robot, const Eigen::Isometry3d& X_W_B,
                              const LegJointArray& q);

/// Top view: `map` (its elevation) around the trunk with the trunk outline (the four hips) and
/// each leg's links drawn over it, feet as dots labelled with the leg.
Figure RenderRobotTopView(const ElevationMap& map, const RobotSkeleton& skeleton,
                          const std::string& title);

/// Side view (x forward, z up, equal scales): the terrain's profile under the trunk's centre
/// line and each leg's links projected on the x-z plane, left legs solid, right legs dashed.
Figure RenderRobotSideView(const Terrain& terrain, const RobotSkeleton& skeleton,
                           const std::string& title);

}  // namespace foothold
