#include "foothold/simulation/failure.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/geometry.h"
#include "foothold/base/option_check.h"

namespace foothold {
namespace {

// The first words of every message of an option check here (option_check.h).
constexpr std::string_view kOwner = "failure threshold";

}  // namespace

std::string_view FailureCauseName(FailureCause cause) {
  const std::optional<std::string_view> name = EnumName(kFailureCauseNames, cause);
  FOOTHOLD_CHECK(name, "unknown failure cause " << static_cast<int>(cause));
  return *name;
}

void FailureThresholds::Validate() const {
  RequirePositive(slide_limit_m, kOwner, "slide_limit_m");
  RequirePositive(edge_normal_tilt_deg, kOwner, "edge_normal_tilt_deg");
  RequirePositive(edge_min_force_N, kOwner, "edge_min_force_N");
  RequirePositive(fall_tilt_deg, kOwner, "fall_tilt_deg");
  RequirePositive(fall_drop_m, kOwner, "fall_drop_m");
  RequirePositive(time_limit_s, kOwner, "time_limit_s");
  RequirePositive(collision_min_force_N, kOwner, "collision_min_force_N");
  if (!(std::isfinite(ankle_length_m) && ankle_length_m >= 0.0)) {
    throw UsageError("failure threshold ankle_length_m must be a number >= 0");
  }
}

Eigen::Vector2d RollPitch(const Eigen::Matrix3d& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch), R(2,1) = cos(pitch) sin(roll),
  // R(2,2) = cos(pitch) cos(roll).
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  return {roll, pitch};
}

FailureMonitor::FailureMonitor(const World& world, const FailureThresholds& thresholds)
    : thresholds_(thresholds) {
  thresholds_.Validate();
  step_geoms_ = world.TerrainBoxGeoms();
}

bool FailureMonitor::IsFootContact(const World& world, const RobotContact& c) const {
  if (c.part == RobotPart::kFoot) return true;
  if (c.part != RobotPart::kShank || !c.leg) return false;
  // The shank's end inside the foot's reach (its ankle) belongs to the foot.
  const double reach = world.robot().foot_radius_m + thresholds_.ankle_length_m;
  return (c.p_W - world.FootSphereCenter(*c.leg)).norm() <= reach;
}

bool FailureMonitor::IsStepGeom(int geom) const {
  for (const int g : step_geoms_) {
    if (g == geom) return true;
  }
  return false;
}

void FailureMonitor::BeginStance(const World& world, Leg leg) {
  stance_[leg] = true;
  stance_center_W_[leg] = world.FootPosition(leg);
}

void FailureMonitor::EndStance(Leg leg) {
  stance_[leg] = false;
}

std::optional<Failure> FailureMonitor::Check(const World& world, double planned_body_z_W,
                                             const Eigen::Vector2d& planned_roll_pitch_rad,
                                             std::vector<RobotContact>* contacts) {
  const double t = world.time_s();
  // 1. Fall: trunk tilt away from the plan, or sinking.
  const Eigen::Isometry3d X_W_B = world.BasePose();
  const Eigen::Vector2d rp = RollPitch(X_W_B.rotation());
  const Eigen::Vector2d off = rp - planned_roll_pitch_rad;
  const double limit = DegToRad(thresholds_.fall_tilt_deg);
  if (std::abs(off.x()) > limit || std::abs(off.y()) > limit) {
    std::string detail = "trunk roll " + FormatFixed(RadToDeg(rp.x()), 1) + " deg, pitch " +
                         FormatFixed(RadToDeg(rp.y()), 1) + " deg";
    if (!planned_roll_pitch_rad.isZero()) {
      detail += " (planned " + FormatFixed(RadToDeg(planned_roll_pitch_rad.x()), 1) + " and " +
                FormatFixed(RadToDeg(planned_roll_pitch_rad.y()), 1) + ")";
    }
    return Failure{FailureCause::kFall, t, std::nullopt, detail};
  }
  const double drop = planned_body_z_W - X_W_B.translation().z();
  if (drop > thresholds_.fall_drop_m) {
    return Failure{FailureCause::kFall, t, std::nullopt,
                   "trunk " + FormatFixed(drop, 3) + " m below its planned height"};
  }
  // 2. Collision: any robot geom but a foot touching the terrain.
  world.CollectContacts(contacts);
  for (const RobotContact& c : *contacts) {
    if (IsFootContact(world, c)) continue;
    if (c.normal_force_N < thresholds_.collision_min_force_N) continue;
    std::string who = c.leg ? std::string(LegName(*c.leg)) + " " : std::string();
    const std::string phase =
        c.leg ? (in_stance(*c.leg) ? " in its stance" : " in its swing") : std::string();
    return Failure{FailureCause::kCollision, t, c.leg,
                   who + std::string(RobotPartName(c.part)) + " touched " +
                       world.GeomName(c.terrain_geom) + phase};
  }
  // 3. Edge: a stance foot sliding or resting on an edge.
  const double cos_tilt = std::cos(DegToRad(thresholds_.edge_normal_tilt_deg));
  for (const RobotContact& c : *contacts) {
    if (!c.leg || !in_stance(*c.leg) || !IsFootContact(world, c)) continue;
    if (c.normal_force_N >= thresholds_.edge_min_force_N && c.normal_W.z() < cos_tilt) {
      const double tilt = RadToDeg(std::acos(std::clamp(c.normal_W.z(), -1.0, 1.0)));
      return Failure{FailureCause::kEdge, t, c.leg,
                     std::string(LegName(*c.leg)) + " foot rests on an edge of " +
                         world.GeomName(c.terrain_geom) + " (contact normal " +
                         FormatFixed(tilt, 0) + " deg from vertical, " +
                         FormatFixed(c.normal_force_N, 0) + " N)"};
    }
  }
  for (const Leg leg : kAllLegs) {
    if (!stance_[leg]) continue;
    const Eigen::Vector3d d = world.FootPosition(leg) - stance_center_W_[leg];
    const double slide = d.head<2>().norm();
    max_slide_m_ = std::max(max_slide_m_, slide);
    if (slide > thresholds_.slide_limit_m) {
      return Failure{
          FailureCause::kEdge, t, leg,
          std::string(LegName(leg)) + " foot slid " + FormatFixed(slide, 3) + " m in stance"};
    }
  }
  return std::nullopt;
}

}  // namespace foothold
