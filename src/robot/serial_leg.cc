#include "foothold/robot/serial_leg.h"

#include <algorithm>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <limits>
#include <numbers>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/geometry.h"

namespace foothold {
namespace {

constexpr double kPi = std::numbers::pi;
// Axes closer than this to parallel (|sin| of the angle between them) are parallel [1].
constexpr double kParallelTolerance = 1e-9;
// Shortest thigh or shank (distance between the parallel axes of joints 2 and 3, and of the
// foot from joint 3's axis) of a leg [m]: below it the leg has two joints about one line.
constexpr double kMinLinkM = 1e-3;
// Axes closer than this to parallel (|sin| of the angle between them, 0.057 deg) that pass
// within kMinLinkM of each other turn about one line.
constexpr double kCoaxialSin = 1e-3;
// A solution whose foot misses the target by more than this is dropped [m]: the closed form's
// round-off is about 1e-15 m, the numeric solver converges to 1e-10 m.
constexpr double kSolutionToleranceM = 1e-8;

Eigen::Isometry3d TurnAboutLine(const LegJoint& j, double angle_rad) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(angle_rad, j.axis_B).toRotationMatrix();
  t.translation() = j.point_B - t.linear() * j.point_B;
  return t;
}

double Angle(const JointAngles& q, int k) {
  return k == 0 ? q.alpha_rad : (k == 1 ? q.beta_rad : q.gamma_rad);
}
double& Angle(JointAngles& q, int k) {
  return k == 0 ? q.alpha_rad : (k == 1 ? q.beta_rad : q.gamma_rad);
}

bool SameAngles(const JointAngles& p, const JointAngles& q) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(RemainderTwoPi(Angle(p, k) - Angle(q, k))) > 1e-9) return false;
  }
  return true;
}

double CosineDistance(const JointAngles& p, const JointAngles& q) {
  double score = 0.0;
  for (int k = 0; k < 3; ++k) score += std::cos(Angle(p, k) - Angle(q, k));
  return -score;
}

// Solutions t of A cos t + B sin t = C: none (false), or two that may coincide. `clamped` is set
// when |C| exceeded |(A, B)| by round-off and was clamped (the solutions are then approximate).
// Each root comes with its cosine and sine, from the same numbers (no further sincos).
struct Root {
  double angle, c, s;
};
bool SolveCosSin(double A, double B, double C, std::array<Root, 2>& t, bool& clamped) {
  const double r = std::hypot(A, B);
  if (r < 1e-15 || std::abs(C) > r * (1.0 + 1e-12)) return false;
  clamped = clamped || std::abs(C) >= r;
  const double x = std::clamp(C / r, -1.0, 1.0), y = std::sqrt(std::max(0.0, 1.0 - x * x));
  const double cb = A / r, sb = B / r;
  const double base = std::atan2(B, A), spread = std::acos(x);
  t = {Root{base + spread, cb * x - sb * y, sb * x + cb * y},
       Root{base - spread, cb * x + sb * y, sb * x - cb * y}};
  return true;
}

Eigen::Vector3d Perp(const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  return v - v.dot(w) * w;
}

}  // namespace

SerialLeg::SerialLeg(std::array<LegJoint, 3> joints, const Eigen::Vector3d& foot_B,
                     const std::string& what)
    : joints_(std::move(joints)), foot_B_(foot_B) {
  for (const LegJoint& j : joints_) {
    if (!j.point_B.allFinite() || !j.axis_B.allFinite() || std::abs(j.axis_B.norm() - 1.0) > 1e-9) {
      throw InputError(what + ": joint '" + j.name + "' has no unit axis");
    }
    constexpr double kAnySpan = std::numeric_limits<double>::infinity();
    if (!j.continuous && !IsValidJointRange(j.range_deg, kMaxUrdfJointAngleDeg, kAnySpan)) {
      throw InputError(what + ": joint '" + j.name + "' has the range [" +
                       FormatPrintf("%g", j.range_deg.min_deg) + ", " +
                       FormatPrintf("%g", j.range_deg.max_deg) + "] deg; it needs " +
                       JointRangeRule(kMaxUrdfJointAngleDeg, kAnySpan));
    }
  }
  // Two consecutive joints about one line move the foot as one joint, and a foot on the last
  // joint's axis is not moved by it: either way the leg cannot place its foot in 3D. Checked for
  // every leg, closed form or not.
  for (int k = 0; k < 2; ++k) {
    const LegJoint& i = joints_[k];
    const LegJoint& j = joints_[k + 1];
    if (i.axis_B.cross(j.axis_B).norm() < kCoaxialSin &&
        Perp(j.point_B - i.point_B, i.axis_B).norm() < kMinLinkM) {
      throw InputError(what + ": the leg of joints '" + i.name + "' and '" + j.name +
                       "' is degenerate: the two joints turn about one line (less than 1 mm "
                       "apart), so the leg cannot place its foot in 3D");
    }
  }
  if (Perp(foot_B_ - joints_[2].point_B, joints_[2].axis_B).norm() < kMinLinkM) {
    throw InputError(what + ": the leg of joints '" + joints_[1].name + "' and '" +
                     joints_[2].name +
                     "' is degenerate: the foot lies on the last joint's axis (less than 1 mm "
                     "apart), so the leg cannot place its foot in 3D");
  }
  for (int k = 0; k < 3; ++k) {
    // The limits in radians, widened by kJointLimitToleranceDeg, and the middles.
    const JointRange& r = joints_[k].range_deg;
    lo_rad_[k] = DegToRad(r.min_deg - kJointLimitToleranceDeg);
    hi_rad_[k] = DegToRad(r.max_deg + kJointLimitToleranceDeg);
    mid_rad_[k] = DegToRad(0.5 * (r.min_deg + r.max_deg));
  }
  const Eigen::Vector3d& a1 = joints_[0].axis_B;
  const Eigen::Vector3d& a2 = joints_[1].axis_B;
  const Eigen::Vector3d& a3 = joints_[2].axis_B;
  closed_form_ = a2.cross(a3).norm() < kParallelTolerance && a1.cross(a2).norm() > 1e-3;
  if (closed_form_) {
    Planar& p = planar_;
    p.w = a2;
    p.w_perp = Perp(a2, a1);
    p.a1_cross_w = a1.cross(a2);
    p.w_dot_a1 = a2.dot(a1);
    p.s3 = a3.dot(a2) > 0.0 ? 1.0 : -1.0;
    p.h_plus =
        (foot_B_ - joints_[1].point_B).dot(a2) + (joints_[1].point_B - joints_[0].point_B).dot(a2);
    const Eigen::Vector3d k = Perp(joints_[2].point_B - joints_[1].point_B, a2);
    const Eigen::Vector3d g = Perp(foot_B_ - joints_[2].point_B, a2);
    p.A3 = k.dot(g);
    p.B3 = k.dot(a2.cross(g));
    p.kg2 = k.squaredNorm() + g.squaredNorm();
    p.reach = k.norm() + g.norm();
    p.inner = std::abs(k.norm() - g.norm());
  }
  for (int k = 0; k < 3; ++k) {
    const JointRange& r = joints_[k].range_deg;
    Angle(nominal_, k) = DegToRad(0.5 * (r.min_deg + r.max_deg));
  }
}

void SerialLeg::set_nominal(const JointAngles& q) {
  nominal_ = q;
  if (!closed_form_) return;
  // The branches whose first solution for the nominal foot is the nominal configuration.
  const Eigen::Vector3d foot = Foot(q);
  for (int b = 0; b < 4; ++b) {
    planar_.branch1 = b >> 1;
    planar_.branch3 = b & 1;
    ClosedForm cf;
    Solve(foot, cf, /*first_within_limits=*/false);
    if (cf.count > 0 && SameAngles(cf.solutions[0], Normalised(q))) return;
  }
  planar_.branch1 = planar_.branch3 = 0;
}

Eigen::Isometry3d SerialLeg::BodyPose(const JointAngles& q, int k) const {
  FOOTHOLD_CHECK(k >= 0 && k <= 3, "body index " << k << " outside 0..3");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < k; ++i) t = t * TurnAboutLine(joints_[i], Angle(q, i));
  return t;
}

std::array<Eigen::Isometry3d, 4> SerialLeg::BodyPoses(const JointAngles& q) const {
  std::array<Eigen::Isometry3d, 4> out;
  out[0] = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) out[i + 1] = out[i] * TurnAboutLine(joints_[i], Angle(q, i));
  return out;
}

Eigen::Vector3d SerialLeg::Foot(const JointAngles& q) const {
  return BodyPose(q, 3) * foot_B_;
}

std::array<Eigen::Vector3d, 4> SerialLeg::Points(const JointAngles& q) const {
  std::array<Eigen::Vector3d, 4> out;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    out[i] = t * joints_[i].point_B;  // joint i moves with body i
    t = t * TurnAboutLine(joints_[i], Angle(q, i));
  }
  out[3] = t * foot_B_;
  return out;
}

Eigen::Matrix3d SerialLeg::Jacobian(const JointAngles& q) const {
  Eigen::Matrix3d jac;
  const Eigen::Vector3d foot = Foot(q);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d axis = t.linear() * joints_[i].axis_B;
    jac.col(i) = axis.cross(foot - t * joints_[i].point_B);
    t = t * TurnAboutLine(joints_[i], Angle(q, i));
  }
  return jac;
}

bool SerialLeg::WithinLimits(const JointAngles& q) const {
  for (int k = 0; k < 3; ++k) {
    const double a = Angle(q, k);
    if (!joints_[k].continuous && !(a >= lo_rad_[k] && a <= hi_rad_[k])) return false;
  }
  return true;
}

std::string SerialLeg::DescribeLimitViolations(const JointAngles& q) const {
  std::string out;
  for (int k = 0; k < 3; ++k) {
    const JointRange& r = joints_[k].range_deg;
    const double deg = RadToDeg(Angle(q, k));
    if (joints_[k].continuous || r.Contains(deg, kJointLimitToleranceDeg)) continue;
    if (!out.empty()) out += ", ";
    out += FormatPrintf("%s = %.4f deg outside [%.4f, %.4f]", joints_[k].name.c_str(), deg,
                        r.min_deg, r.max_deg);
  }
  return out;
}

JointAngles SerialLeg::Normalised(const JointAngles& q) const {
  JointAngles out = q;
  for (int k = 0; k < 3; ++k) {
    const double a = Angle(q, k);
    Angle(out, k) = a - 2.0 * kPi * std::nearbyint((a - mid_rad_[k]) * (0.5 / kPi));
  }
  return out;
}

IkResult SerialLeg::SolveIk(const Eigen::Vector3d& p_B,
                            const std::optional<JointAngles>& reference) const {
  FOOTHOLD_CHECK(p_B.allFinite(), "IK target is not finite: " << p_B.transpose());

  IkResult result = closed_form_ ? SolveIkClosedForm(p_B) : SolveIkNumeric(p_B, reference);
  if (result.all_solutions.empty()) return result;
  ChooseSolution(result, reference);
  return result;
}

// A point turned about joint `joint`'s line (c, a) by `angle_rad` (Rodrigues' formula).
Eigen::Vector3d SerialLeg::Turn(int joint, double angle_rad, const Eigen::Vector3d& p) const {
  return Turn(joint, std::cos(angle_rad), std::sin(angle_rad), p);
}

// As above, from the angle's cosine and sine.
Eigen::Vector3d SerialLeg::Turn(int joint, double c, double s, const Eigen::Vector3d& p) const {
  const LegJoint& j = joints_[joint];
  const Eigen::Vector3d v = p - j.point_B;
  return j.point_B + c * v + s * j.axis_B.cross(v) + (1.0 - c) * j.axis_B.dot(v) * j.axis_B;
}

// The closed form (docs/ROBOT.md, "Inverse kinematics of a URDF leg"): joints 2 and 3 turn about
// parallel axes w, so the foot's offset along w from joint 2 is the constant h whatever q2 and q3
// are; that fixes q1 (A cos + B sin = C); the distance of the target from joint 2's axis then
// fixes q3 (the law of cosines in the plane normal to w), and q2 turns the foot onto the target.
void SerialLeg::Solve(const Eigen::Vector3d& t, ClosedForm& out, bool first_within_limits) const {
  const Planar& p = planar_;
  const Eigen::Vector3d& c1 = joints_[0].point_B;
  const Eigen::Vector3d& c2 = joints_[1].point_B;
  out.count = 0;
  // 1. q1: R(a1, -q1) v . w = v.w_par + cos(q1) v.w_perp + sin(q1) v.(a1 x w) = h + (c2 - c1).w.
  const Eigen::Vector3d v = t - c1;
  const double A = v.dot(p.w_perp), B = v.dot(p.a1_cross_w);
  const double C = p.h_plus - v.dot(joints_[0].axis_B) * p.w_dot_a1;
  std::array<Root, 2> q1s;
  bool clamped = false;
  if (!SolveCosSin(A, B, C, q1s, clamped)) {
    out.no_abduction = true;
    out.singular = std::hypot(A, B) < 1e-12;
    return;
  }
  // The nominal stance's branches first (the knee direction), so a reachability test mostly
  // stops at its first solution.
  for (int b1 = 0; b1 < 2; ++b1) {
    const Root& r1 = q1s[b1 ^ p.branch1];
    const double q1 = r1.angle;
    const Eigen::Vector3d x = Turn(0, r1.c, -r1.s, t);
    const Eigen::Vector3d xv = Perp(x - c2, p.w);
    const double rho = xv.norm();
    if (b1 == 0) out.nearest_rho = rho;
    // 2. q3: |k + R(w, s3 q3) g| = rho.
    std::array<Root, 2> u3s;
    bool clamped3 = clamped;
    if (!SolveCosSin(p.A3, p.B3, 0.5 * (rho * rho - p.kg2), u3s, clamped3)) continue;
    for (int b3 = 0; b3 < 2; ++b3) {
      const Root& r3 = u3s[b3 ^ p.branch3];
      const double q3 = p.s3 * r3.angle;
      // 3. q2: turn E_3(q3) f about (c2, w) onto x.
      const Eigen::Vector3d yv = Perp(Turn(2, r3.c, p.s3 * r3.s, foot_B_) - c2, p.w);
      // The target on joint 2's axis (the leg folded onto it): every q2 places the foot there;
      // the nominal one is kept. One of the two alone on the axis: no solution.
      const bool x_on_axis = rho < 1e-12, y_on_axis = yv.norm() < 1e-12;
      if (x_on_axis != y_on_axis) continue;
      const double q2 =
          x_on_axis ? nominal_.beta_rad : std::atan2(p.w.dot(yv.cross(xv)), yv.dot(xv));
      const JointAngles q = Normalised(JointAngles{q1, q2, q3});
      // Exact but for a clamped cosine: then the foot is checked against the target.
      if (clamped3 &&
          (Turn(0, q.alpha_rad, Turn(1, q.beta_rad, Turn(2, q.gamma_rad, foot_B_))) - t).norm() >
              kSolutionToleranceM) {
        continue;
      }
      if (first_within_limits) {
        if (!WithinLimits(q)) continue;
        out.solutions[0] = q;
        out.count = 1;
        return;
      }
      bool duplicate = false;
      for (int k = 0; k < out.count; ++k) duplicate = duplicate || SameAngles(q, out.solutions[k]);
      if (!duplicate) out.solutions[out.count++] = q;
    }
  }
}

bool SerialLeg::Reachable(const Eigen::Vector3d& p_B) const {
  if (!closed_form_) return SolveIk(p_B).ok();
  ClosedForm cf;
  Solve(p_B, cf, /*first_within_limits=*/true);
  return cf.count > 0;
}

IkResult SerialLeg::SolveIkClosedForm(const Eigen::Vector3d& t) const {
  IkResult result;
  ClosedForm cf;
  Solve(t, cf, /*first_within_limits=*/false);
  result.all_solutions.assign(cf.solutions.begin(), cf.solutions.begin() + cf.count);
  if (cf.count > 0) return result;
  const std::string& j1 = joints_[0].name;
  const std::string& j2 = joints_[1].name;
  if (cf.no_abduction) {
    result.failure_kind = cf.singular ? IkFailure::kSingular : IkFailure::kOutOfReach;
    result.failure =
        cf.singular ? FormatPrintf("singular: the foot (%.4f, %.4f, %.4f) m lies on the axis of %s",
                                   t.x(), t.y(), t.z(), j1.c_str())
                    : FormatPrintf(
                          "out of reach: no turn of %s brings the foot (%.4f, %.4f, %.4f) m into "
                          "the plane the leg's other joints move it in",
                          j1.c_str(), t.x(), t.y(), t.z());
    return result;
  }
  const bool far = cf.nearest_rho > planar_.reach;
  result.failure_kind = far ? IkFailure::kOutOfReach : IkFailure::kTooClose;
  result.failure = far ? FormatPrintf(
                             "out of reach: the foot is %.4f m from the axis of %s but the "
                             "stretched leg reaches %.4f m",
                             cf.nearest_rho, j2.c_str(), planar_.reach)
                       : FormatPrintf(
                             "too close: the foot is %.4f m from the axis of %s, nearer than the "
                             "folded leg's %.4f m",
                             cf.nearest_rho, j2.c_str(), planar_.inner);
  return result;
}

IkResult SerialLeg::SolveIkNumeric(const Eigen::Vector3d& t,
                                   const std::optional<JointAngles>& reference) const {
  // The leg as a KDL chain whose segment frames all stay at B at zero angles: a joint about the
  // line (c_k, a_k) then moves the rest exactly as E_k does.
  KDL::Chain chain;
  for (const LegJoint& j : joints_) {
    const KDL::Joint joint(j.name, KDL::Vector(j.point_B.x(), j.point_B.y(), j.point_B.z()),
                           KDL::Vector(j.axis_B.x(), j.axis_B.y(), j.axis_B.z()),
                           KDL::Joint::RotAxis);
    chain.addSegment(KDL::Segment(joint, KDL::Frame::Identity()));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed),
                                KDL::Frame(KDL::Vector(foot_B_.x(), foot_B_.y(), foot_B_.z()))));
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1.0, 1.0, 1.0, 0.0, 0.0, 0.0;  // position only
  KDL::ChainIkSolverPos_LMA solver(chain, weights, 1e-12, 500, 1e-15);
  std::vector<JointAngles> seeds{nominal_};
  if (reference) seeds.push_back(*reference);
  for (int corner = 0; corner < 8; ++corner) {  // the middles of the range's halves
    JointAngles seed;
    for (int k = 0; k < 3; ++k) {
      const JointRange& r = joints_[k].range_deg;
      const double quarter = 0.25 * (r.max_deg - r.min_deg);
      Angle(seed, k) = DegToRad(r.min_deg + ((corner >> k) & 1 ? 3.0 : 1.0) * quarter);
    }
    seeds.push_back(seed);
  }
  IkResult result;
  const KDL::Frame goal(KDL::Vector(t.x(), t.y(), t.z()));
  for (const JointAngles& seed : seeds) {
    KDL::JntArray q_init(3), q_out(3);
    for (int k = 0; k < 3; ++k) q_init(k) = Angle(seed, k);
    solver.CartToJnt(q_init, goal, q_out);
    const JointAngles q = Normalised(JointAngles{q_out(0), q_out(1), q_out(2)});
    if (!q_out.data.allFinite() || (Foot(q) - t).norm() > kSolutionToleranceM) continue;
    const bool duplicate =
        std::any_of(result.all_solutions.begin(), result.all_solutions.end(),
                    [&](const JointAngles& other) { return SameAngles(q, other); });
    if (!duplicate) result.all_solutions.push_back(q);
  }
  if (result.all_solutions.empty()) {
    result.failure_kind = IkFailure::kOutOfReach;
    result.failure = FormatPrintf(
        "out of reach: the numeric solver found no joint angles that put the foot at (%.4f, "
        "%.4f, %.4f) m",
        t.x(), t.y(), t.z());
  }
  return result;
}

void SerialLeg::ChooseSolution(IkResult& result,
                               const std::optional<JointAngles>& reference) const {
  const JointAngles& target = reference ? *reference : nominal_;
  const JointAngles* chosen = nullptr;
  for (const JointAngles& q : result.all_solutions) {
    if (!WithinLimits(q)) continue;
    if (chosen == nullptr || CosineDistance(q, target) < CosineDistance(*chosen, target)) {
      chosen = &q;
    }
  }
  if (chosen != nullptr) {
    result.joints = *chosen;
    result.failure_kind = IkFailure::kNone;
    result.failure.clear();
    return;
  }
  const auto excess = [&](const JointAngles& q) {
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) {
      const JointRange& r = joints_[k].range_deg;
      const double deg = RadToDeg(Angle(q, k));
      sum += std::max({0.0, r.min_deg - deg, deg - r.max_deg});
    }
    return sum;
  };
  const JointAngles* nearest = &result.all_solutions.front();
  for (const JointAngles& q : result.all_solutions) {
    if (excess(q) < excess(*nearest)) nearest = &q;
  }
  result.failure_kind = IkFailure::kJointLimits;
  result.failure = "joint limits: the nearest of " + std::to_string(result.all_solutions.size()) +
                   " solutions has " + DescribeLimitViolations(*nearest);
}

}  // namespace foothold
