#include "foothold/robot/kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/urdf_robot.h"

namespace foothold {

namespace internal {
namespace {

constexpr double kPi = std::numbers::pi;

// Representative of `angle_rad` (mod 2 pi) nearest the middle of `range`: inside the range when
// any representative is, since every valid range is narrower than 360 deg.
double WrapToRange(double angle_rad, const JointRange& range) {
  const double mid = DegToRad(0.5 * (range.min_deg + range.max_deg));
  return mid + std::remainder(angle_rad - mid, 2.0 * kPi);
}

// Degrees by which q lies outside the Table 2 ranges (0 when inside).
double LimitExcess(const RobotModel& model, const JointAngles& q) {
  auto excess = [](double deg, const JointRange& r) {
    return std::max({0.0, r.min_deg - deg, deg - r.max_deg});
  };
  return excess(RadToDeg(q.alpha_rad), model.alpha_deg) +
         excess(RadToDeg(q.beta_rad), model.beta_deg) +
         excess(RadToDeg(q.gamma_rad), model.gamma_deg);
}

bool SameAngles(const JointAngles& p, const JointAngles& q) {
  auto same = [](double x, double y) { return std::abs(std::remainder(x - y, 2.0 * kPi)) < 1e-12; };
  return same(p.alpha_rad, q.alpha_rad) && same(p.beta_rad, q.beta_rad) &&
         same(p.gamma_rad, q.gamma_rad);
}

}  // namespace
}  // namespace internal

Eigen::Isometry3d DhTransform(const DhRow& row) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(row.theta_rad, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0.0, 0.0, row.d_m));
  t.translate(Eigen::Vector3d(row.a_m, 0.0, 0.0));
  t.rotate(Eigen::AngleAxisd(row.alpha_rad, Eigen::Vector3d::UnitX()));
  return t;
}

std::array<DhRow, 4> PaperDhTable(const RobotModel& m, const JointAngles& q) {
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  // Table 3, rows 1-4: (a_i, d_i, theta_i, alpha_i).
  return {DhRow{-m.b, 0.0, 0.0, kHalfPi}, DhRow{-m.c, -m.a, kHalfPi + q.alpha_rad, kHalfPi},
          DhRow{-m.d, 0.0, -kHalfPi + q.beta_rad, 0.0},
          DhRow{-m.e, 0.0, std::numbers::pi - q.gamma_rad, 0.0}};
}

std::vector<Eigen::Vector3d> DhFrameOrigins(const std::vector<DhRow>& rows) {
  std::vector<Eigen::Vector3d> origins;
  origins.reserve(rows.size());
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (const DhRow& row : rows) {
    t = t * DhTransform(row);
    origins.push_back(t.translation());
  }
  return origins;
}

Eigen::Vector3d RightBackFootDh(const RobotModel& model, const JointAngles& q) {
  const auto table = PaperDhTable(model, q);
  return DhFrameOrigins({table.begin(), table.end()}).back();
}

Eigen::Vector3d DhBodyToBody(const Eigen::Vector3d& p_0) {
  return {-p_0.y(), p_0.x(), p_0.z()};
}

namespace {

// The hip frame and Eq. 1 belong to the paper's kinematics; a URDF robot has neither.
void RequireEq1Robot(const RobotModel& m, const char* function) {
  if (m.is_urdf()) {
    throw InputError(std::string(function) +
                     ": the hip frame of Eq. 1 belongs to the paper's kinematics, but the robot "
                     "was read from the URDF '" +
                     m.urdf->urdf_path + "' (use the body frame)");
  }
}

}  // namespace

Eigen::Vector3d FootInHipEq1(const RobotModel& m, const JointAngles& q) {
  RequireEq1Robot(m, "FootInHipEq1");
  // Eq. 1.
  const double r = m.d * std::sin(q.beta_rad) + m.e * std::sin(q.gamma_rad - q.beta_rad) + m.c;
  return {m.d * std::cos(q.beta_rad) - m.e * std::cos(q.gamma_rad - q.beta_rad),
          r * std::sin(q.alpha_rad), -r * std::cos(q.alpha_rad)};
}

IkResult SolveLegIkHip(const RobotModel& m, const Eigen::Vector3d& p_H,
                       const std::optional<JointAngles>& reference) {
  RequireEq1Robot(m, "SolveLegIkHip");
  IkResult result;
  const double X = p_H.x(), Y = p_H.y(), Z = p_H.z();
  FOOTHOLD_CHECK(p_H.allFinite(), "IK target is not finite: " << p_H.transpose());
  const double s = std::hypot(Y, Z);  // distance from the side-sway axis Z1
  constexpr double kTiny = 1e-12;
  if (s < kTiny) {
    result.failure_kind = IkFailure::kSingular;
    result.failure = FormatPrintf(
        "singular: the foot (%.4f, %.4f, %.4f) m lies on the side-sway axis Z1, so alpha is "
        "undetermined",
        X, Y, Z);
    return result;
  }
  const double reach = m.d + m.e;
  const double inner = std::abs(m.d - m.e);
  double nearest_L = 0.0;  // distance hip joint -> foot of the leg-below-axis branch
  // Two side-sway branches: the leg plane's radial coordinate r = +-s.
  for (int branch = 0; branch < 2; ++branch) {
    const double r = branch == 0 ? s : -s;
    const double alpha = branch == 0 ? std::atan2(Y, -Z) : std::atan2(-Y, Z);
    const double rho = r - m.c;  // in-plane coordinate of the foot from the hip joint
    const double L = std::hypot(X, rho);
    if (branch == 0) nearest_L = L;
    // Tolerance: a foot produced by FK at gamma = 180 deg must still be solvable.
    const double tol = 1e-12 * std::max(1.0, reach);
    if (L > reach + tol || L < inner - tol || L < kTiny) continue;
    const double cos_gamma =
        std::clamp((m.d * m.d + m.e * m.e - L * L) / (2.0 * m.d * m.e), -1.0, 1.0);
    const double g1 = std::acos(cos_gamma);
    for (double gamma : {g1, -g1}) {
      // (X, rho) = R(beta) (d - e cos gamma, e sin gamma).
      const double beta =
          std::atan2(rho, X) - std::atan2(m.e * std::sin(gamma), m.d - m.e * std::cos(gamma));
      JointAngles q{internal::WrapToRange(alpha, m.alpha_deg),
                    internal::WrapToRange(beta, m.beta_deg),
                    internal::WrapToRange(gamma, m.gamma_deg)};
      const bool duplicate =
          std::any_of(result.all_solutions.begin(), result.all_solutions.end(),
                      [&](const JointAngles& other) { return internal::SameAngles(q, other); });
      if (!duplicate) result.all_solutions.push_back(q);
    }
  }
  if (result.all_solutions.empty()) {
    const double distance = p_H.norm();
    if (nearest_L > reach) {
      result.failure_kind = IkFailure::kOutOfReach;
      result.failure = FormatPrintf(
          "out of reach: the foot is %.4f m from the hip joint but the straight leg d + e is "
          "%.4f m (%.4f m from the hip, c + d + e = %.4f m)",
          nearest_L, reach, distance, m.MaxReach());
    } else {
      result.failure_kind = IkFailure::kTooClose;
      result.failure = FormatPrintf(
          "too close: the foot is %.4f m from the hip joint, nearer than |d - e| = %.4f m",
          nearest_L, inner);
    }
    return result;
  }
  const JointAngles* chosen = nullptr;
  double best_score = -1e300;
  for (const JointAngles& q : result.all_solutions) {
    if (!WithinLimits(m, q)) continue;
    if (!reference) {
      chosen = &q;
      break;
    }
    const double score = std::cos(q.alpha_rad - reference->alpha_rad) +
                         std::cos(q.beta_rad - reference->beta_rad) +
                         std::cos(q.gamma_rad - reference->gamma_rad);
    if (score > best_score) {
      best_score = score;
      chosen = &q;
    }
  }
  if (chosen != nullptr) {
    result.joints = *chosen;
    return result;
  }
  const JointAngles* nearest = &result.all_solutions.front();
  for (const JointAngles& q : result.all_solutions) {
    if (internal::LimitExcess(m, q) < internal::LimitExcess(m, *nearest)) nearest = &q;
  }
  result.failure_kind = IkFailure::kJointLimits;
  result.failure = "joint limits: the nearest of " + std::to_string(result.all_solutions.size()) +
                   " solutions has " + DescribeLimitViolations(m, *nearest);
  return result;
}

namespace {

// A URDF leg places the centre of its foot sphere; the foot point of foothold (Eq. 1's) is the
// sphere's lowest point with the body level, foot_radius below the centre along body z.
Eigen::Vector3d SphereCentreAbove(const RobotModel& m, const Eigen::Vector3d& foot_point_B) {
  return foot_point_B + Eigen::Vector3d(0.0, 0.0, m.foot_radius);
}

}  // namespace

Eigen::Vector3d HipPositionInBody(const RobotModel& m, Leg leg) {
  if (m.is_urdf()) return m.urdf->leg(leg).chain.joints()[0].point_B;
  return {IsFront(leg) ? m.a : -m.a, IsLeft(leg) ? m.b : -m.b, 0.0};
}

Eigen::Vector3d HipMirror(Leg leg) {
  return {IsFront(leg) ? -1.0 : 1.0, IsLeft(leg) ? -1.0 : 1.0, 1.0};
}

Eigen::Vector3d HipToBody(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_H) {
  RequireEq1Robot(m, "HipToBody");
  return HipPositionInBody(m, leg) + HipMirror(leg).cwiseProduct(p_H);
}

Eigen::Vector3d BodyToHip(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_B) {
  RequireEq1Robot(m, "BodyToHip");
  return HipMirror(leg).cwiseProduct(p_B - HipPositionInBody(m, leg));
}

Eigen::Vector3d FootInBody(const RobotModel& m, Leg leg, const JointAngles& q) {
  if (m.is_urdf()) {
    return m.urdf->leg(leg).chain.Foot(q) - Eigen::Vector3d(0.0, 0.0, m.foot_radius);
  }
  return HipToBody(m, leg, FootInHipEq1(m, q));
}

IkResult LegIkBody(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_B_foot,
                   const std::optional<JointAngles>& reference) {
  if (m.is_urdf()) return m.urdf->leg(leg).chain.SolveIk(SphereCentreAbove(m, p_B_foot), reference);
  return SolveLegIkHip(m, BodyToHip(m, leg, p_B_foot), reference);
}

LegSegments LegSegmentsInBody(const RobotModel& m, Leg leg, const JointAngles& q) {
  if (m.is_urdf()) {
    const auto p = m.urdf->leg(leg).chain.Points(q);
    return LegSegments{p[0], p[1], p[2], FootInBody(m, leg, q)};
  }
  const double sa = std::sin(q.alpha_rad), ca = std::cos(q.alpha_rad);
  // The joints in the hip frame, the partial sums of Eq. 1.
  const Eigen::Vector3d link_c_end_H(0.0, m.c * sa, -m.c * ca);
  const double r_knee = m.c + m.d * std::sin(q.beta_rad);
  const Eigen::Vector3d knee_H(m.d * std::cos(q.beta_rad), r_knee * sa, -r_knee * ca);
  return LegSegments{HipPositionInBody(m, leg), HipToBody(m, leg, link_c_end_H),
                     HipToBody(m, leg, knee_H), FootInBody(m, leg, q)};
}

Eigen::Vector3d BodyToWorld(const BodyPose2& pose, double body_z_W, const Eigen::Vector3d& p_B) {
  const Eigen::Vector3d origin(pose.p_W_center.x(), pose.p_W_center.y(), body_z_W);
  if (!pose.level()) return origin + pose.Rotation() * p_B;
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  return {pose.p_W_center.x() + c * p_B.x() - s * p_B.y(),
          pose.p_W_center.y() + s * p_B.x() + c * p_B.y(), body_z_W + p_B.z()};
}

Eigen::Vector3d WorldToBody(const BodyPose2& pose, double body_z_W, const Eigen::Vector3d& p_W) {
  if (!pose.level()) {
    const Eigen::Vector3d origin(pose.p_W_center.x(), pose.p_W_center.y(), body_z_W);
    return pose.Rotation().transpose() * (p_W - origin);
  }
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  const double dx = p_W.x() - pose.p_W_center.x(), dy = p_W.y() - pose.p_W_center.y();
  return {c * dx + s * dy, -s * dx + c * dy, p_W.z() - body_z_W};
}

Eigen::Vector3d HipPositionInWorld(const RobotModel& m, Leg leg, const BodyPose2& pose,
                                   double body_z_W) {
  return BodyToWorld(pose, body_z_W, HipPositionInBody(m, leg));
}

Eigen::Vector3d FootInWorld(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                            const JointAngles& q) {
  return BodyToWorld(pose, body_z_W, FootInBody(m, leg, q));
}

IkResult LegIkWorld(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                    const Eigen::Vector3d& p_W_foot, const std::optional<JointAngles>& reference) {
  return LegIkBody(m, leg, WorldToBody(pose, body_z_W, p_W_foot), reference);
}

LegSegments LegSegmentsInWorld(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                               const JointAngles& q) {
  const LegSegments b = LegSegmentsInBody(m, leg, q);
  return LegSegments{BodyToWorld(pose, body_z_W, b.hip), BodyToWorld(pose, body_z_W, b.link_c_end),
                     BodyToWorld(pose, body_z_W, b.knee), BodyToWorld(pose, body_z_W, b.foot)};
}

Eigen::Vector3d DefaultFootInBody(const RobotModel& m, Leg leg) {
  const Eigen::Vector2d xy = DefaultFootholdOffset(m, leg);
  return {xy.x(), xy.y(), -m.body_height};
}

IkResult DefaultStanceIk(const RobotModel& m, Leg leg) {
  return LegIkBody(m, leg, DefaultFootInBody(m, leg));
}

}  // namespace foothold
