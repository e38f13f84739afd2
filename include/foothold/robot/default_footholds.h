#pragma once
/// @file
/// Default footholds of Section 2.2 (Eq. 4-5, read as docs/ROBOT.md, "The default stance"): the
/// foot positions of the standard static gait on flat ground, around the body centre O_c along
/// direction D.

#include <Eigen/Core>
#include <array>

#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/robot/robot_model.h"

namespace foothold {

/// Offset of `leg`'s default foothold from O_c in a frame with x along D and y to its left [m]:
/// LF (d_l/2, b + delta_b), RF (d_r/2, -(b + delta_b)), LB (-d_l/2, b + delta_b),
/// RB (-d_r/2, -(b + delta_b)). Eq. 4's radius sqrt(d^2/4 + (b + delta_b)^2) and angle
/// alpha_leg are this vector in polar form.
Eigen::Vector2d DefaultFootholdOffset(const RobotModel& model, Leg leg);

/// Default foothold of `leg` in the world (map) plane: O_c + R_2d(heading) offset (Eq. 4-5) [m].
Eigen::Vector2d DefaultFoothold(const RobotModel& model, const BodyPose2& pose, Leg leg);

/// The four default footholds in kAllLegs order (LF, RF, LB, RB) [m]. With O_c = (1.50, 1.43),
/// heading 0 and the paper's model: (1.98, 1.73), (2.01, 1.13), (1.02, 1.73), (0.99, 1.13),
/// Table 6.
std::array<Eigen::Vector2d, 4> DefaultFootholds(const RobotModel& model, const BodyPose2& pose);

}  // namespace foothold
