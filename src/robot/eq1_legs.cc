#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"

// The paper's kinematics: Eq. 1 and its inverse in the mirrored hip frames, Table 2's limits,
// the default stance of Eq. 2-5, the capsule leg, and the LegKinematics that serves them.

namespace foothold {

namespace internal {
namespace {

// Representative of `angle_rad` (mod 2 pi) nearest the middle of `range`: inside the range when
// any representative is, since every valid range is narrower than 360 deg.
double WrapToRange(double angle_rad, const JointRange& range) {
  const double mid = DegToRad(0.5 * (range.min_deg + range.max_deg));
  return mid + RemainderTwoPi(angle_rad - mid);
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
  auto same = [](double x, double y) { return std::abs(RemainderTwoPi(x - y)) < 1e-12; };
  return same(p.alpha_rad, q.alpha_rad) && same(p.beta_rad, q.beta_rad) &&
         same(p.gamma_rad, q.gamma_rad);
}

}  // namespace
}  // namespace internal

namespace {

// Table 2 shared by the four legs: WithinLimits(model, q) without its check.
bool WithinTable2(const RobotModel& model, const JointAngles& q) {
  constexpr double tol = kJointLimitToleranceDeg;
  return model.alpha_deg.Contains(RadToDeg(q.alpha_rad), tol) &&
         model.beta_deg.Contains(RadToDeg(q.beta_rad), tol) &&
         model.gamma_deg.Contains(RadToDeg(q.gamma_rad), tol);
}

std::string DescribeTable2Violations(const RobotModel& model, const JointAngles& q) {
  const std::tuple<const char*, double, JointRange> joints[] = {
      {"alpha", RadToDeg(q.alpha_rad), model.alpha_deg},
      {"beta", RadToDeg(q.beta_rad), model.beta_deg},
      {"gamma", RadToDeg(q.gamma_rad), model.gamma_deg}};
  std::string out;
  for (const auto& [name, deg, range] : joints) {
    if (range.Contains(deg, kJointLimitToleranceDeg)) continue;
    if (!out.empty()) out += ", ";
    out +=
        FormatPrintf("%s = %.4f deg outside [%.4f, %.4f]", name, deg, range.min_deg, range.max_deg);
  }
  return out;
}

// The sines and cosines of Eq. 1 at q, computed once for the foot and the joints.
struct Eq1Trig {
  explicit Eq1Trig(const JointAngles& q)
      : sa(std::sin(q.alpha_rad)),
        ca(std::cos(q.alpha_rad)),
        sb(std::sin(q.beta_rad)),
        cb(std::cos(q.beta_rad)),
        sgb(std::sin(q.gamma_rad - q.beta_rad)),
        cgb(std::cos(q.gamma_rad - q.beta_rad)) {}
  double sa, ca, sb, cb, sgb, cgb;
};

// Eq. 1 without the check of RequireEq1HipFrames.
Eigen::Vector3d Eq1Foot(const RobotModel& m, const Eq1Trig& t) {
  // Eq. 1.
  const double r = m.d * t.sb + m.e * t.sgb + m.c;
  return {m.d * t.cb - m.e * t.cgb, r * t.sa, -r * t.ca};
}
Eigen::Vector3d Eq1Foot(const RobotModel& m, const JointAngles& q) {
  return Eq1Foot(m, Eq1Trig(q));
}

// SolveLegIkHip without the check of RequireEq1HipFrames.
IkResult Eq1Ik(const RobotModel& m, const Eigen::Vector3d& p_H,
               const std::optional<JointAngles>& reference) {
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
    const double foot_angle = std::atan2(rho, X);
    for (double gamma : {g1, -g1}) {
      // (X, rho) = R(beta) (d - e cos gamma, e sin gamma).
      const double beta =
          foot_angle - std::atan2(m.e * std::sin(gamma), m.d - m.e * std::cos(gamma));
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
  // With a reference, the solution within the limits nearest it; a lone one needs no score
  // (its score from a finite reference, at least -3, beats the initial one).
  const bool lone = reference && std::isfinite(reference->alpha_rad) &&
                    std::isfinite(reference->beta_rad) && std::isfinite(reference->gamma_rad) &&
                    std::count_if(result.all_solutions.begin(), result.all_solutions.end(),
                                  [&](const JointAngles& q) { return WithinTable2(m, q); }) == 1;
  for (const JointAngles& q : result.all_solutions) {
    if (!WithinTable2(m, q)) continue;
    if (!reference || lone) {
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
                   " solutions has " + DescribeTable2Violations(m, *nearest);
  return result;
}

// The reachability test of the selection (ClassifyReach), LegIkWorld(...).ok(), answered without
// the full inverse kinematics where the answer is certain. LegIkWorld's first solution is the
// side-sway branch with the leg below the Z1 axis and the knee angle gamma = +acos(...) in [0, 180]
// deg; when that solution lies inside all three Table 2 ranges by kMarginRad, far beyond the
// rounding by which this arithmetic and LegIkWorld's differ (about 1e-15 rad away from the singular
// configurations, which are left to LegIkWorld), LegIkWorld finds it too and answers "reachable".
// Beyond the straight leg (d + e, with margin) no branch has a solution and the answer is
// "unreachable". Everything else goes to LegIkWorld, so the verdict is LegIkWorld's in every case.
class Eq1ReachTest {
 public:
  Eq1ReachTest(const RobotModel& model, Leg leg, const BodyPose2& pose, double body_z_W)
      : model_(model), pose_(pose), body_z_W_(body_z_W) {
    world_to_body_ = pose.Rotation().transpose();  // WorldToBody
    hip_B_ = HipPositionInBody(model, leg);
    mirror_ = HipMirror(leg);
    const auto sector = [&](const JointRange& r, Sector& out) {
      // The angle test below needs a range narrower than half a turn; others go to LegIkWorld.
      if (!(r.max_deg - r.min_deg < 179.0)) return false;
      out.cos_lo = std::cos(DegToRad(r.min_deg));
      out.sin_lo = std::sin(DegToRad(r.min_deg));
      out.cos_hi = std::cos(DegToRad(r.max_deg));
      out.sin_hi = std::sin(DegToRad(r.max_deg));
      return true;
    };
    enabled_ = sector(model.alpha_deg, alpha_) && sector(model.beta_deg, beta_) &&
               sector(model.gamma_deg, gamma_);
    // Squared bounds on the distance L from the hip joint: beyond the straight leg d + e with
    // margin no branch reaches; the closed form is used within [|d - e|, d + e] less margins.
    const double straight = model.d + model.e, folded = std::abs(model.d - model.e);
    out_of_reach2_ = (straight + kMarginM) * (straight + kMarginM);
    reach2_ = (straight - kMarginM) * (straight - kMarginM);
    inner2_ = (folded + kMarginM) * (folded + kMarginM);
    inv_2de_ = 1.0 / (2.0 * model.d * model.e);
  }

  /// For the feet (x[q], y[q], z[q]) in the world frame [m]: quick[q] = 1 when
  /// LegIkWorld(model, leg, pose, body_z_W, foot).ok() is certainly true, 0 when it is certainly
  /// false, -1 when only LegIkWorld can tell. One pass of array arithmetic over all the feet.
  void Quick(const Eigen::ArrayXd& x, const Eigen::ArrayXd& y, const Eigen::ArrayXd& z,
             signed char* quick) const {
    const Eigen::Index n = x.size();
    if (!enabled_) {
      std::fill_n(quick, n, static_cast<signed char>(-1));
      return;
    }
    // WorldToBody, then BodyToHip.
    const Eigen::ArrayXd dx = x - pose_.p_W_center.x(), dy = y - pose_.p_W_center.y();
    const Eigen::ArrayXd dz = z - body_z_W_;
    const Eigen::Matrix3d& r = world_to_body_;
    const auto body = [&](int row) -> Eigen::ArrayXd {
      if (r(row, 2) == 0.0) return r(row, 0) * dx + r(row, 1) * dy;  // level: as WorldToBody
      return r(row, 0) * dx + r(row, 1) * dy + r(row, 2) * dz;
    };
    const Eigen::ArrayXd X = mirror_.x() * (body(0) - hip_B_.x());
    const Eigen::ArrayXd Y = mirror_.y() * (body(1) - hip_B_.y());
    const Eigen::ArrayXd Z =
        mirror_.z() * ((pose_.level() ? Eigen::ArrayXd(dz) : body(2)) - hip_B_.z());
    const Eigen::ArrayXd s = (Y * Y + Z * Z).sqrt();  // distance from the side-sway axis Z1
    const double d = model_.d, e = model_.e;
    const Eigen::ArrayXd rho = s - model_.c;      // in the leg plane, from the hip joint
    const Eigen::ArrayXd L2 = X * X + rho * rho;  // squared distance from the hip joint
    const Eigen::ArrayXd cos_gamma = (d * d + e * e - L2) * inv_2de_;
    const Eigen::ArrayXd sin_gamma = (1.0 - cos_gamma * cos_gamma).max(0.0).sqrt();
    // beta = atan2(rho, X) - atan2(e sin gamma, d - e cos gamma): the direction of the product
    // of (X, rho) and the conjugate of (d - e cos gamma, e sin gamma).
    const Eigen::ArrayXd p = d - e * cos_gamma, q = e * sin_gamma;
    const Eigen::ArrayXd bx = X * p + rho * q, by = rho * p - X * q;
    using Flags = Eigen::Array<bool, Eigen::Dynamic, 1>;
    const Flags axis = s > kMarginM;  // away from the side-sway axis (alpha defined)
    // The other branch has |rho| = s + c >= |s - c|: farther still.
    const Flags beyond = axis && L2 > out_of_reach2_;
    const Flags in_alpha = alpha_.Contains(-Z, Y);
    const Flags in_gamma = gamma_.Contains(cos_gamma, sin_gamma);
    const Flags in_beta = beta_.Contains(bx, by);
    const Flags inside = axis && L2 < reach2_ && L2 > inner2_ && in_alpha && in_gamma && in_beta;
    for (Eigen::Index k = 0; k < n; ++k) {
      quick[k] = inside[k] ? 1 : (beyond[k] ? 0 : -1);
    }
  }

 private:
  struct Sector {
    double cos_lo{1}, sin_lo{0}, cos_hi{1}, sin_hi{0};
    // Per element: true when the direction (x, y) lies strictly inside [lo, hi] by more than
    // kMarginRad.
    Eigen::Array<bool, Eigen::Dynamic, 1> Contains(const Eigen::ArrayXd& x,
                                                   const Eigen::ArrayXd& y) const {
      const Eigen::ArrayXd from_lo = cos_lo * y - sin_lo * x;  // |(x, y)| sin(angle - lo)
      const Eigen::ArrayXd to_hi = x * sin_hi - y * cos_hi;    // |(x, y)| sin(hi - angle)
      const Eigen::ArrayXd margin2 = kMarginRad * kMarginRad * (x * x + y * y);
      return from_lo > 0.0 && to_hi > 0.0 && from_lo * from_lo > margin2 && to_hi * to_hi > margin2;
    }
  };
  static constexpr double kMarginRad = 1e-9;  // against a rounding of about 1e-15 rad
  static constexpr double kMarginM = 1e-6;    // keeps acos and the branch test well conditioned

  const RobotModel& model_;
  BodyPose2 pose_;
  double body_z_W_;
  Eigen::Matrix3d world_to_body_;
  Eigen::Vector3d hip_B_, mirror_;
  Sector alpha_, beta_, gamma_;
  bool enabled_{false};
  double out_of_reach2_{0}, reach2_{0}, inner2_{0}, inv_2de_{0};  // [m^2], [m^2], [m^2], [1/m^2]
};

// The hip frame and Eq. 1 belong to the paper's kinematics; a URDF robot has neither.
void RequireEq1HipFrames(const RobotModel& m, const char* function) {
  if (m.kinematics->HasEq1HipFrames()) return;
  throw InputError(std::string(function) +
                   ": the hip frame of Eq. 1 belongs to the paper's kinematics, but the robot was "
                   "read from " +
                   m.kinematics->Source() + " (use the body frame)");
}

}  // namespace

Eigen::Vector3d FootInHipEq1(const RobotModel& m, const JointAngles& q) {
  RequireEq1HipFrames(m, "FootInHipEq1");
  return Eq1Foot(m, q);
}

IkResult SolveLegIkHip(const RobotModel& m, const Eigen::Vector3d& p_H,
                       const std::optional<JointAngles>& reference) {
  RequireEq1HipFrames(m, "SolveLegIkHip");
  return Eq1Ik(m, p_H, reference);
}

Eigen::Vector3d HipMirror(Leg leg) {
  return {IsFront(leg) ? -1.0 : 1.0, IsLeft(leg) ? -1.0 : 1.0, 1.0};
}

Eigen::Vector3d HipToBody(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_H) {
  RequireEq1HipFrames(m, "HipToBody");
  return HipPositionInBody(m, leg) + HipMirror(leg).cwiseProduct(p_H);
}

Eigen::Vector3d BodyToHip(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_B) {
  RequireEq1HipFrames(m, "BodyToHip");
  return HipMirror(leg).cwiseProduct(p_B - HipPositionInBody(m, leg));
}

bool WithinLimits(const RobotModel& model, const JointAngles& q) {
  FOOTHOLD_CHECK(model.kinematics->HasEq1HipFrames(),
                 "WithinLimits of " << model.kinematics->Source() << " needs the leg");
  return WithinTable2(model, q);
}

std::string DescribeLimitViolations(const RobotModel& model, const JointAngles& q) {
  FOOTHOLD_CHECK(model.kinematics->HasEq1HipFrames(),
                 "DescribeLimitViolations of " << model.kinematics->Source() << " needs the leg");
  return DescribeTable2Violations(model, q);
}

namespace {

std::string Num(double v) {
  return FormatSignificant(v, 10);
}

class Eq1Legs final : public LegKinematics {
 public:
  std::string Source() const override { return "the paper's kinematics (Eq. 1)"; }
  bool HasEq1HipFrames() const override { return true; }
  const UrdfRobot* Urdf() const override { return nullptr; }

  void ValidateStance(const RobotModel& m) const override {
    // Eq. 2, lower part: 0 < d_l <= d_r (positivity checked above).
    if (!(m.d_l <= m.d_r)) {
      throw InputError("robot model: Eq. 2 requires 0 < d_l <= d_r, got d_l = " + Num(m.d_l) +
                       " m > d_r = " + Num(m.d_r) + " m");
    }
    // Eq. 3: 0 < delta_b <= h tan(alpha_max), alpha_max the largest outward side-sway
    // (42.6426 deg in the paper).
    const double alpha_max_deg = -m.alpha_deg.min_deg;
    if (!(alpha_max_deg > 0.0 && alpha_max_deg < 90.0)) {
      throw InputError(
          "robot model: Eq. 3 needs an outward side-sway limit alpha_max = "
          "-alpha_deg[0] in (0, 90) deg, got alpha_deg[0] = " +
          Num(m.alpha_deg.min_deg) + " deg");
    }
    const double bound = m.body_height_m * std::tan(DegToRad(alpha_max_deg));
    if (!(m.delta_b <= bound)) {
      throw InputError(
          "robot model: Eq. 3 requires 0 < delta_b <= h tan(alpha_max), got delta_b = " +
          Num(m.delta_b) + " m > " + Num(m.body_height_m) + " m * tan(" + Num(alpha_max_deg) +
          " deg) = " + Num(bound) + " m");
    }
  }

  std::vector<std::string> Warnings(const RobotModel& m) const override {
    std::vector<std::string> warnings;
    // Eq. 2, upper part: d_r <= 2a. The paper's own d_r = 1.02 m exceeds 2a = 1.0014 m.
    if (m.d_r > 2.0 * m.a) {
      warnings.push_back("Eq. 2 upper bound d_r <= 2a is broken: d_r = " + Num(m.d_r) +
                         " m > 2a = " + Num(2.0 * m.a) +
                         " m (the paper's own values break it too)");
    }
    if (m.d_l > 2.0 * m.a) {
      warnings.push_back("Eq. 2 upper bound d_l <= 2a is broken: d_l = " + Num(m.d_l) +
                         " m > 2a = " + Num(2.0 * m.a) + " m");
    }
    return warnings;
  }

  Eigen::Vector3d HipInBody(const RobotModel& m, Leg leg) const override {
    return {IsFront(leg) ? m.a : -m.a, IsLeft(leg) ? m.b : -m.b, 0.0};
  }

  Eigen::Vector3d FootInBody(const RobotModel& m, Leg leg, const JointAngles& q) const override {
    return FootInBody(m, leg, Eq1Trig(q));
  }

  IkResult FootIkBody(const RobotModel& m, Leg leg, const Eigen::Vector3d& p_B_foot,
                      const std::optional<JointAngles>& reference) const override {
    return Eq1Ik(m, HipMirror(leg).cwiseProduct(p_B_foot - HipInBody(m, leg)),  // BodyToHip
                 reference);
  }

  LegSegments SegmentsInBody(const RobotModel& m, Leg leg, const JointAngles& q) const override {
    const Eq1Trig t(q);
    // The joints in the hip frame, the partial sums of Eq. 1.
    const Eigen::Vector3d link_c_end_H(0.0, m.c * t.sa, -m.c * t.ca);
    const double r_knee = m.c + m.d * t.sb;
    const Eigen::Vector3d knee_H(m.d * t.cb, r_knee * t.sa, -r_knee * t.ca);
    const Eigen::Vector3d hip = HipInBody(m, leg), mirror = HipMirror(leg);
    return LegSegments{hip, hip + mirror.cwiseProduct(link_c_end_H),
                       hip + mirror.cwiseProduct(knee_H), FootInBody(m, leg, t)};
  }

  bool FootLinkIsFootPoint() const override { return true; }
  std::string FootLinkName() const override { return "foot"; }
  Eigen::Vector3d FootLinkInBody(const RobotModel& m, Leg leg,
                                 const JointAngles& q) const override {
    return FootInBody(m, leg, q);
  }
  IkResult FootLinkIkBody(const RobotModel& m, Leg leg,
                          const Eigen::Vector3d& p_B_link) const override {
    return FootIkBody(m, leg, p_B_link, std::nullopt);
  }
  std::string IkChoiceRule() const override { return "first in the order of kinematics.h"; }

  std::array<std::string, 3> JointNames(Leg) const override { return {"alpha", "beta", "gamma"}; }
  std::array<JointRange, 3> JointRanges(const RobotModel& m, Leg) const override {
    return {m.alpha_deg, m.beta_deg, m.gamma_deg};
  }
  std::string LimitsName() const override { return "the Table 2 limits"; }
  bool WithinLimits(const RobotModel& m, Leg, const JointAngles& q) const override {
    return WithinTable2(m, q);
  }
  std::string DescribeLimitViolations(const RobotModel& m, Leg,
                                      const JointAngles& q) const override {
    return DescribeTable2Violations(m, q);
  }

  // The capsule leg of docs/ROBOT.md: the rod c, the thigh d and the shank e.
  std::vector<LegCapsule> CapsulesInBody(const RobotModel& m, Leg leg,
                                         const JointAngles& q) const override {
    const LegSegments seg = SegmentsInBody(m, leg, q);
    return {LegCapsule{1, seg.hip, seg.link_c_end, m.rod_radius, "rod"},
            LegCapsule{2, seg.link_c_end, seg.knee, m.thigh_radius, "thigh"},
            LegCapsule{3, seg.knee, seg.foot + Eigen::Vector3d(0.0, 0.0, m.foot_radius_m),
                       m.shank_radius, "shank"}};  // FootSphereCentreInBody
  }
  double MaxCapsuleRadius(const RobotModel& m) const override {
    return std::max({m.rod_radius, m.thigh_radius, m.shank_radius});
  }

  // Eq. 4 as read in docs/ROBOT.md, "The default stance": the left pair is d_l apart, the right
  // pair d_r, both b + delta_b out from the body axis.
  Eigen::Vector2d DefaultFootXy(const RobotModel& m, Leg leg) const override {
    const double half_length = 0.5 * (IsLeft(leg) ? m.d_l : m.d_r);
    const double lateral = m.b + m.delta_b;
    return {IsFront(leg) ? half_length : -half_length, IsLeft(leg) ? lateral : -lateral};
  }

  void ClassifyReach(const RobotModel& m, Leg leg, const BodyPose2& pose, double body_z_W,
                     const Eigen::ArrayXd& x, const Eigen::ArrayXd& y, const Eigen::ArrayXd& z,
                     signed char* reach) const override {
    Eq1ReachTest(m, leg, pose, body_z_W).Quick(x, y, z, reach);
  }

 private:
  // FootInBody from the sines and cosines of q.
  Eigen::Vector3d FootInBody(const RobotModel& m, Leg leg, const Eq1Trig& t) const {
    return HipInBody(m, leg) + HipMirror(leg).cwiseProduct(Eq1Foot(m, t));  // HipToBody
  }
};

}  // namespace

std::shared_ptr<const LegKinematics> Eq1LegKinematics() {
  static const std::shared_ptr<const LegKinematics> legs = std::make_shared<const Eq1Legs>();
  return legs;
}

}  // namespace foothold
