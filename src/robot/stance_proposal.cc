#include "foothold/robot/stance_proposal.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/geometry.h"
#include "foothold/robot/urdf_robot.h"

namespace foothold {
namespace {

// Knee angles sampled for a leg's longest and shortest reach [deg].
constexpr double kKneeSampleDeg = 0.5;
// The least longest reach a leg must have to stand [m]: 1 cm.
constexpr double kLeastReachM = 0.01;

// The angle nearest 0 within `r` [rad].
double NearestZero(const JointRange& r) {
  return DegToRad(std::clamp(0.0, r.min_deg, r.max_deg));
}

// The range a joint's angle is sampled over [deg]: its limits, one turn for a continuous joint.
JointRange SampledRange(const LegJoint& j) {
  return j.continuous ? JointRange{-180.0, 180.0} : j.range_deg;
}

// Distance of the foot sphere's centre from the hip-flexion joint's axis at q [m].
double ReachAt(const SerialLeg& chain, const JointAngles& q) {
  const Eigen::Isometry3d body1 = chain.BodyPose(q, 1);
  const Eigen::Vector3d c = body1 * chain.joints()[1].point_B;
  const Eigen::Vector3d a = (body1.linear() * chain.joints()[1].axis_B).normalized();
  const Eigen::Vector3d v = chain.Foot(q) - c;
  return (v - v.dot(a) * a).norm();
}

struct Reach {
  double shortest{0.0}, longest{0.0};
};

// The shortest and longest reach over the knee's range, abduction at q1 and hip at 0.
Reach KneeReach(const SerialLeg& chain, double q1) {
  const JointRange r = SampledRange(chain.joints()[2]);
  Reach out{1e9, 0.0};
  const int n = std::max(1, static_cast<int>(std::ceil((r.max_deg - r.min_deg) / kKneeSampleDeg)));
  for (int k = 0; k <= n; ++k) {
    const double deg = r.min_deg + (r.max_deg - r.min_deg) * k / n;
    const double d = ReachAt(chain, JointAngles{q1, 0.0, DegToRad(deg)});
    out.shortest = std::min(out.shortest, d);
    out.longest = std::max(out.longest, d);
  }
  return out;
}

std::string JointList(const SerialLeg& chain) {
  const auto& j = chain.joints();
  return "'" + j[0].name + "', '" + j[1].name + "', '" + j[2].name + "'";
}

// The foot sphere's centre `depth` below the hip-flexion axis, straight down in B (the lateral
// offset along the axis kept).
Eigen::Vector3d TargetUnderHip(const SerialLeg& chain, double q1, double depth) {
  const JointAngles q{q1, 0.0, 0.0};
  const Eigen::Isometry3d body1 = chain.BodyPose(q, 1);
  const Eigen::Vector3d c = body1 * chain.joints()[1].point_B;
  const Eigen::Vector3d a = (body1.linear() * chain.joints()[1].axis_B).normalized();
  Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  down = (down - down.dot(a) * a).normalized();
  const Eigen::Vector3d along = (chain.Foot(q) - c).dot(a) * a;
  return c + along + depth * down;
}

ProposedLeg ProposeLeg(const UrdfLeg& leg, const std::string& what, const std::string& name) {
  const SerialLeg& chain = leg.chain;
  const double q1 = NearestZero(SampledRange(chain.joints()[0]));
  const Reach reach = KneeReach(chain, q1);
  if (reach.longest < kLeastReachM) {
    throw InputError(what + ": leg " + name + " (joints " + JointList(chain) +
                     ") cannot reach the ground in any stance: its foot stays within " +
                     FormatPrintf("%.4f", reach.longest) + " m of joint '" +
                     chain.joints()[1].name + "'");
  }
  ProposedLeg out;
  out.longest_reach_m = reach.longest;
  out.depth_m =
      std::max(kStanceReachFraction * reach.longest, 0.5 * (reach.shortest + reach.longest));
  const Eigen::Vector3d target = TargetUnderHip(chain, q1, out.depth_m);
  const IkResult ik = chain.SolveIk(target, JointAngles{q1, 0.0, 0.0});
  const double hip_x = chain.joints()[0].point_B.x();
  std::optional<JointAngles> inward, outward;
  for (const JointAngles& q : ik.all_solutions) {
    if (!chain.WithinLimits(q) || std::abs(q.alpha_rad - q1) > 1e-6) continue;
    const double knee_x = chain.Points(q)[2].x() - chain.joints()[1].point_B.x();
    std::optional<JointAngles>& slot = knee_x * hip_x < 0.0 ? inward : outward;
    if (!slot) slot = q;
  }
  if (!inward && !outward) {
    throw InputError(
        what + ": leg " + name + " (joints " + JointList(chain) + ") has no stance with its foot " +
        FormatPrintf("%.4f", out.depth_m) + " m under joint '" + chain.joints()[1].name +
        "' within its limits (" +
        (ik.failure.empty() ? std::string("the solutions turn the abduction joint") : ik.failure) +
        ")");
  }
  out.knee_choice = inward && outward;
  out.knee_inward = inward.has_value();
  out.q = inward ? *inward : *outward;
  return out;
}

}  // namespace

StanceProposal ProposeStance(const UrdfRobot& robot, const std::string& what) {
  StanceProposal out;
  for (Leg leg : kAllLegs) {
    const std::string name(LegName(leg));
    ProposedLeg& p = out.legs[LegIndex(leg)] = ProposeLeg(robot.leg(leg), what, name);
    std::ostringstream note;
    note << name << ": foot " << FormatPrintf("%.4f", p.depth_m) << " m under joint '"
         << robot.leg(leg).chain.joints()[1].name << "' (" << kStanceReachFraction * 100.0
         << " % of its longest reach " << FormatPrintf("%.4f", p.longest_reach_m) << " m), knee "
         << (p.knee_inward ? "towards" : "away from") << " the body's centre"
         << (p.knee_choice ? " (either way within the limits)" : " (as the limits allow)");
    out.notes.push_back(note.str());
  }
  return out;
}

std::string StanceFileText(const UrdfRobot& robot, const std::string& urdf_reference) {
  std::ostringstream out;
  out << "# Stance of " << robot.name << " proposed by foothold from its URDF (docs/ROBOT.md, \"A "
      << "stance from the URDF alone\"): each foot\n# under its hip-flexion joint at "
      << kStanceReachFraction * 100.0
      << " % of the leg's longest reach, the knee towards the body's centre\n# where the joint "
      << "limits allow either way. Edit the angles to your robot's standing pose.\n";
  out << "urdf: " << urdf_reference << "\n";
  out << "feet: {";
  for (Leg leg : kAllLegs) {
    out << (leg == kAllLegs[0] ? "" : ", ") << LegName(leg) << ": " << robot.leg(leg).foot_link;
  }
  out << "}\n";
  out << "# " << robot.leg(kAllLegs[0]).chain.joints()[0].name << ", ... [deg] per leg; the body "
      << "height they give: " << FormatPrintf("%.4f", robot.body_height_m) << " m\n";
  out << "nominal_joints_deg:\n";
  for (Leg leg : kAllLegs) {
    const JointAngles& q = robot.leg(leg).chain.nominal();
    out << "  " << LegName(leg) << ": ["
        << FormatPrintf("%.4f, %.4f, %.4f", RadToDeg(q.alpha_rad), RadToDeg(q.beta_rad),
                        RadToDeg(q.gamma_rad))
        << "]\n";
  }
  out << "foot_radius: " << FormatPrintf("%.4f", robot.foot_radius_m) << "\n";
  return out.str();
}

}  // namespace foothold
