#pragma once
/// @file
/// The static crawl gait of the walking experiment (Section 6.2 of the paper; docs/EXPERIMENT.md):
/// one leg in the air at a time in a fixed sequence, the trunk shifted before every lift so that
/// the centre of mass lies inside the support triangle of the other three feet with a margin,
/// the trunk at RobotModel::body_height_m above the ground under it (level, or tilted to its feet:
/// GaitParams::fit_trunk_tilt), and the swing foot
/// lifted over the highest mapped point of its path. This header holds the gait's parameters and
/// its pure geometry (support triangles, swing profiles); trial.h runs it in the simulator.
///
/// Frames: W is the world (map) frame, z up. Planar points are world (x, y) [m].

#include <Eigen/Core>
#include <array>
#include <optional>

#include "foothold/base/leg.h"

namespace foothold {

/// The leg sequence of the crawl gait: right back, right front, left back, left front (the
/// lateral sequence walk of quadrupeds; each side's legs swing one after the other, so the trunk
/// sways to one side only once per half cycle).
inline constexpr std::array<Leg, 4> kCrawlSequence{Leg::kRB, Leg::kRF, Leg::kLB, Leg::kLF};

/// Parameters of the crawl gait. The paper gives the body height (0.62 m, Section 6.2) and the
/// level trunk; the rest is ours (docs/EXPERIMENT.md explains each value).
struct GaitParams {
  /// Body advance per gait cycle (four swings) [m]; each foot moves by this much per cycle.
  double stride_m{0.20};
  /// Leg order, one swing each per cycle.
  std::array<Leg, 4> sequence{kCrawlSequence};
  /// A swinging leg's default foothold is taken at the nominal body pose this fraction of a
  /// cycle ahead, so that a foot spends its stance from +stride/2 to -stride/2 around its default
  /// position relative to the trunk.
  double lookahead_cycles{0.5};
  /// Shortest horizontal distance from the trunk's centre to each side of the support triangle
  /// before a foot is lifted [m] (static stability margin).
  double stability_margin_m{0.05};
  /// Duration of the trunk shift before each lift [s].
  double shift_time_s{0.50};
  /// Vertical lift of the swing foot at the start of the swing [s].
  double lift_time_s{0.25};
  /// Horizontal transfer of the swing foot at the apex height [s].
  double transfer_time_s{0.60};
  /// Lowering from the apex to the planned foothold height [s].
  double lower_time_s{0.25};
  /// After reaching the planned height the foot keeps descending at this speed until it touches
  /// [m/s] ...
  double search_speed_mps{0.20};
  /// ... at most this far below the planned height [m]; no touchdown by then is a missed step.
  double search_depth_m{0.06};
  /// Before a swing, the path and this much of the search must be reachable [m]; deeper search
  /// targets are followed only while the leg can reach them.
  double search_reach_m{0.02};
  /// Swing apex: this much above the highest mapped point along the swing path [m].
  double swing_clearance_m{0.05};
  /// When the swing is out of reach with that clearance, it is tried with less, down to this
  /// [m] (the foot cannot be lifted far above a 10 cm step from a 0.62 m trunk).
  double min_swing_clearance_m{0.02};
  /// Mapped cells within this horizontal distance of the swing path count for its height [m]
  /// (the foot sphere's radius plus a margin).
  double swing_corridor_m{0.05};
  /// When a swing is out of reach at the nominal trunk height (the knee of Table 2 cannot fold
  /// far enough to lift a foot 10 cm over the step with the hips 0.62 m up, nor can a lagging
  /// back leg stretch to the ground with the front feet on the step) the trunk moves up or down
  /// in steps of raise_step_m, at most max_raise_m, the smallest change first, until every foot
  /// is reachable [m].
  double max_raise_m{0.10};
  double raise_step_m{0.01};
  /// The swing foot's path is slowed down wherever a joint would move faster than this
  /// [rad/s]: each servo delivers at most 600 N m against 300 N m s/rad of joint damping
  /// (RobotSimParams), i.e. 2 rad/s unloaded, and a leg near full stretch needs large joint
  /// motions for small foot motions.
  double max_joint_speed_rad_s{1.0};
  /// A touchdown is a foot contact with at least this normal force [N].
  double touchdown_force_N{40.0};
  /// After touchdown the stance target is the touched point this far into the ground [m], so
  /// that the foot takes its share of the weight.
  double preload_m{0.001};
  /// Joint targets are recomputed by inverse kinematics at this period [s].
  double control_period_s{0.002};
  /// Time to stand still before the first shift [s].
  double settle_time_s{0.30};
  /// Before each swing, tilt the trunk to the plane through its four feet where they stand,
  /// with the rule of `select --fit-body` (TiltToSupportPlane), instead of keeping it level as
  /// the paper's robot does (Section 6.2). docs/SIMULATION.md, "The trunk's attitude".
  bool fit_trunk_tilt{false};
  /// Largest trunk pitch and roll of fit_trunk_tilt [deg].
  double max_trunk_tilt_deg{20.0};
  /// Before each lift, keep the whole robot's centre of mass (the legs' share of the mass
  /// included, with the lifted foot where it stands and at its next default foothold) inside the
  /// support triangle by stability_margin_m, instead of the trunk's centre as the paper's static
  /// gait does. docs/SIMULATION.md, "Balance".
  bool balance_com{false};

  /// Throws InputError naming the field when a value is out of its domain.
  void Validate() const;
};

/// A triangle of three planar support points [m].
using SupportTriangle = std::array<Eigen::Vector2d, 3>;

/// Signed distance of `p` from the boundary of `triangle` [m]: positive inside (the distance to
/// the nearest side), negative outside. Precondition: a non-degenerate triangle (checked).
double SignedDistanceInTriangle(const SupportTriangle& triangle, const Eigen::Vector2d& p);

/// The triangle whose sides lie `margin_m` inside the sides of `triangle`; nullopt when the
/// margin is at least the inradius (nothing is left).
std::optional<SupportTriangle> InsetTriangle(const SupportTriangle& triangle, double margin_m);

/// The point of `triangle` (closed) nearest to `p`.
Eigen::Vector2d ClosestPointInTriangle(const SupportTriangle& triangle, const Eigen::Vector2d& p);

/// The position of a swing foot along its path, as a function of the time since lift-off:
/// a vertical lift to `apex_z_W`, a horizontal transfer with a smooth (cubic ease) velocity
/// profile, and a descent to `end_W`.z, then a search below it (see GaitParams).
struct SwingProfile {
  Eigen::Vector3d start_W{0, 0, 0};  ///< Lift-off point [m].
  Eigen::Vector3d end_W{0, 0, 0};    ///< Planned foothold [m].
  double apex_z_W{0.0};              ///< Height of the transfer [m].

  /// Duration of lift + transfer + lower [s] (the search follows).
  static double NominalDuration(const GaitParams& gait) {
    return gait.lift_time_s + gait.transfer_time_s + gait.lower_time_s;
  }
  /// Foot target at time `t_s` after lift-off [m]. Past the nominal duration the target keeps
  /// descending below end_W at search_speed_mps, down to search_depth_m below it.
  Eigen::Vector3d At(double t_s, const GaitParams& gait) const;
  /// True once `t_s` is past the search (the foot went search_depth_m below the plan).
  bool SearchExhausted(double t_s, const GaitParams& gait) const;
  /// True while the foot is still in the lift or transfer part (before it starts down).
  bool BeforeLowering(double t_s, const GaitParams& gait) const {
    return t_s < gait.lift_time_s + gait.transfer_time_s;
  }
};

/// Smooth step 3 s^2 - 2 s^3 of s clamped to [0, 1].
double SmoothStep(double s);

}  // namespace foothold
