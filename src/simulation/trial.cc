#include "foothold/simulation/trial.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/option_check.h"
#include "foothold/base/random.h"
#include "foothold/perception/live_map.h"
#include "foothold/planning/body_fit.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/urdf_robot.h"
#include "foothold/simulation/robot_mjcf.h"
#include "foothold/simulation/tof_scan.h"

namespace foothold {
namespace {

// The first words of every message of an option check here (option_check.h).
constexpr std::string_view kOwner = "trial option";

constexpr double kInf = std::numeric_limits<double>::infinity();
// Passes of CrawlRun::ShiftTarget's centre-of-mass correction.
constexpr int kShiftPasses = 3;

/// The map's empty grid over the extent.
// The live map of a localisation other than truth: the walk's grid in M = W at the first frame,
// registration with kCamera, the odometry model's biases estimated.
LiveMapOptions LiveOptions(const TrialOptions& o);

ElevationMap MakeEmptyMap(const TrialOptions& o) {
  GridGeometry g;
  g.origin = Eigen::Vector2d(o.map_extent_W[0], o.map_extent_W[2]);
  g.resolution_m = o.map_resolution_m;
  g.cols = static_cast<int>(std::ceil((o.map_extent_W[1] - o.map_extent_W[0]) / g.resolution_m));
  g.rows = static_cast<int>(std::ceil((o.map_extent_W[3] - o.map_extent_W[2]) / g.resolution_m));
  return ElevationMap(g, 0.0);
}

LiveMapOptions LiveOptions(const TrialOptions& o) {
  LiveMapOptions live;
  live.X_B_C = o.camera.X_B_C();
  live.grid = MakeEmptyMap(o).geometry();
  live.register_frames = o.localisation == Localisation::kCamera;
  live.registration = o.registration;
  live.filter = o.odometry.FilterOptions();
  live.gravity_sigma_deg = kGravitySigmaDeg;
  return live;
}

/// Runs the crawl gait in one world; every physics step is watched by the failure monitor.
class CrawlRun {
 public:
  CrawlRun(const TrialScene& scene, Strategy strategy, const CostWeights& weights,
           const TrialOptions& options, const Terrain& terrain, TrialRecord* record)
      : scene_(scene),
        strategy_(strategy),
        weights_(weights),
        o_(options),
        model_(options.robot),
        gait_(options.gait),
        terrain_(terrain),
        world_(options.robot, terrain, options.world),
        monitor_(world_, options.failure),
        camera_(options.camera),
        map_(MakeEmptyMap(options)),
        odometry_(options.odometry, MixSeed(scene.seed, 0x0D0E)),
        live_(LiveOptions(options)),
        camera_name_(options.camera.Name()),
        record_(record) {
    const std::vector<TerrainBox> boxes = terrain.boxes();
    if (!boxes.empty()) step_box_ = boxes.front();
    result_.seed = scene.seed;
    result_.step = scene.step;
    result_.strategy = strategy;
    result_.min_stability_margin_m = kInf;
  }

  TrialResult Run() {
    RunGait();
    result_.sim_time_s = world_.time_s();
    result_.distance_m = world_.BasePose().translation().x();
    result_.frames = frame_count_;
    result_.max_slide_m = monitor_.max_slide_m();
    if (!std::isfinite(result_.min_stability_margin_m)) result_.min_stability_margin_m = 0.0;
    return result_;
  }

 private:
  void RunGait();
  // Body command: planar centre, height and tilt of the trunk, heading +x.
  struct BodyCommand {
    Eigen::Vector2d xy{0, 0};
    double z{0.0};
    TrunkTilt tilt{};  // level unless GaitParams::fit_trunk_tilt
  };

  BodyPose2 Pose(const BodyCommand& b) const {
    return BodyPose2{b.xy, 0.0, b.tilt.pitch_rad, b.tilt.roll_rad};
  }
  // The trunk's tilt over the feet where they stand: the plane through the four feet
  // (TiltToSupportPlane), or level. (Tilting to the plane with the swing foot already at its
  // foothold, before it moved, made the stance feet slide: docs/SIMULATION.md.)
  TrunkTilt StanceTilt() const {
    if (!gait_.fit_trunk_tilt) return {};
    const std::vector<Eigen::Vector3d> feet(foot_W_.begin(), foot_W_.end());
    return TiltToSupportPlane(FitSupportPlane(BodyPose2{}, feet), gait_.max_trunk_tilt_deg);
  }

  // Map building.
  void AddFrame(const Eigen::Isometry3d& X_W_B);
  // Removes the mixed pixels of frame_ (TrialOptions::filter_mixed_pixels), counted.
  void RemoveFrameMixedPixels() {
    OrganizedPoints organized{frame_.width_px, frame_.height_px, std::move(frame_.points_C),
                              std::move(frame_.point_pixel)};
    result_.mixed_pixels_removed +=
        static_cast<int>(RemoveMixedPixels(&organized, o_.mixed_pixels));
    frame_.points_C = std::move(organized.points_C);
    frame_.point_pixel = std::move(organized.pixel);
  }
  void BuildInitialMap();

  // One physics step with the current targets; false when the trial ended (failure set).
  bool StepWorld();
  // Sets the joint targets from body_ and the foot targets; false on an IK failure.
  bool ApplyTargets();
  // Advances `duration` seconds, calling `update(t)` at every control period before the
  // targets are applied (t = time since the start of this phase).
  template <typename Update>
  bool Advance(double duration, const Update& update);

  void Fail(FailureCause cause, std::optional<Leg> leg, std::string detail) {
    if (result_.failure.cause != FailureCause::kNone) return;
    result_.failure = Failure{cause, world_.time_s(), leg, std::move(detail)};
  }
  bool failed() const { return result_.failure.cause != FailureCause::kNone; }

  // Step frame x of a planar point (the step's depth axis), or nullopt on flat ground.
  std::optional<double> StepFrameX(const Eigen::Vector2d& p) const {
    if (!step_box_) return std::nullopt;
    return step_box_->ToBoxFrame(p).x();
  }
  bool Goal() const;
  double StanceHeight(const PerLeg<Eigen::Vector3d>& feet) const {
    double z = 0.0;
    for (const auto& f : feet) z += f.z();
    return z / 4.0 + model_.body_height_m;
  }
  bool Reachable(const BodyCommand& body, Leg leg, const Eigen::Vector3d& p,
                 std::string* why) const;
  struct SwingPlan {
    SwingProfile profile;
    double body_z_W{0.0};
    TrunkTilt tilt{};
  };
  // The swing of `leg` from its stance position to `foothold` with the trunk shifted to
  // `body_xy`: the highest clearance (swing_clearance_m down to min_swing_clearance_m) and the
  // trunk height nearest to `z_nominal` (within max_raise_m) at which every stance foot and the
  // whole swing path are reachable. nullopt (reason in `why`) when there is none.
  std::optional<SwingPlan> PlanSwing(Leg leg, const Eigen::Vector3d& foothold,
                                     const Eigen::Vector2d& body_xy, double z_nominal,
                                     std::string* why) const;
  void Sample();
  // Localisation: advances the odometry to the trunk pose X_W_B and, with kCamera, corrects it
  // by registering the frame just captured (camera pose X_W_C) to the map.
  void Localise(const Eigen::Isometry3d& X_W_B);
  // Rebuilds map_ from the belief's frames as the robot sees them now (no-op with kTruth).
  void RebuildBeliefMap();

  // The steps of RunGait and of each of its swings, in order. Each returns false when the walk
  // is over (a failure was set), but StopAtGoal, which returns true then.
  //
  // Stands the robot level at the default height over the origin, every foot in the default
  // stance, and lets it settle.
  bool StandAndSettle();
  // The j-th swing of the sequence, from the trunk's shift to the foot's touchdown; the nominal
  // body path starts at x_start.
  bool TakeStep(int j, double x_start);
  // Adds the camera's frame at the trunk's pose (with the camera map) and rebuilds the belief's
  // map.
  void UpdateMap();
  // The trunk target for lifting `leg`: the nominal point p_nominal moved into the support
  // triangle of the other three feet, shrunk by the stability margin; nullopt (failure set) when
  // the margin leaves nothing of the triangle.
  std::optional<Eigen::Vector2d> ShiftTarget(Leg leg, const Eigen::Vector2d& p_nominal);
  // GaitParams::balance_com: the trunk target that keeps the whole robot's centre of mass, with
  // the lifted foot where it is and at its next default foothold, inside `support` by the
  // stability margin, starting from the trunk-centre target `xy`.
  Eigen::Vector2d BalanceCenterOfMass(Leg leg, const Eigen::Vector2d& p_nominal,
                                      const SupportTriangle& support, Eigen::Vector2d xy) const;
  // The ground projection of the whole robot's centre of mass with the trunk at `body` and the
  // feet at `feet` (joints by inverse kinematics); nullopt when a foot is out of reach.
  std::optional<Eigen::Vector2d> CenterOfMassXy(const BodyCommand& body,
                                                const PerLeg<Eigen::Vector3d>& feet) const;
  // The foothold of `leg`, forced (TrialOptions::forced_foothold) or chosen by the strategy on
  // the current map, for the trunk shifted to shift_xy; nullopt (failure set) when there is none.
  // z_stance is StanceFeetZSum(leg).
  std::optional<FootholdChoice> ChooseStepFoothold(int j, Leg leg, const Eigen::Vector2d& p_nominal,
                                                   const Eigen::Vector2d& shift_xy,
                                                   double z_stance);
  // The swing to `foothold` and the trunk height that make every foot reachable all along;
  // nullopt (failure set) when there is none.
  std::optional<SwingPlan> PlanStepSwing(Leg leg, const Eigen::Vector3d& foothold,
                                         const Eigen::Vector2d& shift_xy, double z_stance);
  // Shifts the trunk to `target` with all four feet down.
  bool ShiftTrunk(const BodyCommand& target);
  // Swings `leg` along `profile` to the chosen foothold (lift, transfer, lower until the foot
  // touches) and records the swing; false unless the foot touched down.
  bool SwingLeg(Leg leg, const FootholdChoice& choice, const SwingProfile& profile);
  // At the goal (Goal()): lets the last foot take its load, still watched, and returns true.
  bool StopAtGoal();

  // The parts of those steps.
  // The support triangle of the three feet other than `lifted`.
  SupportTriangle SupportWithout(Leg lifted) const;
  // Sum of the stance target heights of the three feet other than `lifted` [m].
  double StanceFeetZSum(Leg lifted) const;
  // The trunk height over the four feet with the fourth on `p`; z_stance is StanceFeetZSum of
  // the other three [m].
  double BodyZWithFootAt(double z_stance, const Eigen::Vector3d& p) const {
    return (z_stance + p.z()) / 4.0 + model_.body_height_m;
  }
  // The map's horizontal uncertainty relative to the robot over the candidate region of
  // `request` [m^2]: the largest LiveMap covariance of the frames that last measured its cells
  // (zero with kTruth or without TrialOptions::uncertain_map).
  Eigen::Matrix2d RegionCovariance(const FootholdRequest& request,
                                   const SelectionOptions& selection) const;
  // The strategy's request for the foothold of `leg`, with rect+check's checks.
  FootholdRequest StepFootholdRequest(Leg leg, const Eigen::Vector2d& p_nominal,
                                      const Eigen::Vector2d& shift_xy, double z_stance) const;
  // The forced foothold at p_W_forced, at the map's height there.
  FootholdChoice ForcedFoothold(const Eigen::Vector2d& p_W_forced) const;
  // Ends the stance of `leg`, makes it the swing leg and starts the record of its swing.
  SwingEvent LiftFoot(Leg leg, const FootholdChoice& choice);
  // Moves the swing foot along `profile` until it touches the ground; false on a failure.
  bool MoveSwingFootToGround(Leg leg, const SwingProfile& profile);
  // One control period of the swing: advances the swing clock *tau (slowed down where a joint
  // would move too fast) and applies the joint targets; false on a failure.
  bool AdvanceSwingTarget(Leg leg, const SwingProfile& profile, double* tau);
  // Normal force of the terrain on the foot of `leg` in the last step's contacts [N];
  // *terrain_geom is the terrain geom of its last contact (unchanged when there is none).
  double SwingFootForce(Leg leg, int* terrain_geom) const;
  // Sets `leg`'s stance at the touchdown point (preloaded) and completes the record of its swing.
  void PutFootDown(SwingEvent* swing);
  // Keeps the current targets for duration_s, watched.
  bool Hold(double duration_s) {
    return Advance(duration_s, [](double) { return true; });
  }

  const TrialScene& scene_;
  Strategy strategy_;
  const CostWeights& weights_;
  const TrialOptions& o_;
  const RobotModel& model_;
  const GaitParams& gait_;
  const Terrain& terrain_;
  World world_;
  FailureMonitor monitor_;
  TofCamera camera_;
  TofFrame frame_;
  ElevationMap map_;
  // Localisation other than truth: the odometry, the frames' points in the belief's frame (the
  // map is rebuilt from them, seen from the belief now, before every foothold choice), the
  // registration's target and the trunk pose at the last frame.
  Odometry odometry_;
  LiveMap live_;
  std::string camera_name_;
  std::vector<int> cell_frame_;  // per cell of map_: the last kept frame that measured it
  std::optional<Eigen::Isometry3d> last_frame_body_;
  double pose_error_sum_m_{0.0};
  double pose_sigma_sum_m_{0.0};
  TrialRecord* record_;
  std::optional<TerrainBox> step_box_;
  int frame_count_{0};

  TrialResult result_;
  BodyCommand body_;
  PerLeg<Eigen::Vector3d> foot_W_{};  // stance targets (and the swing target below)
  std::optional<Leg> swing_leg_;
  Eigen::Vector3d swing_target_W_{0, 0, 0};
  PerLeg<JointAngles> q_ref_{};
  std::vector<RobotContact> contacts_;
  int physics_per_control_{1};
  int step_counter_{0};
  double next_sample_s_{0.0};
  double stability_min_{kInf};
};

void CrawlRun::AddFrame(const Eigen::Isometry3d& X_W_B) {
  const Eigen::Isometry3d X_W_C = X_W_B * o_.camera.X_B_C();
  camera_.Capture(world_, X_W_C, o_.noise, MixSeed(scene_.seed, frame_count_), &frame_);
  ++frame_count_;
  if (o_.filter_mixed_pixels) RemoveFrameMixedPixels();
  if (o_.localisation == Localisation::kTruth) {
    for (const Eigen::Vector3d& p_C : frame_.points_C) map_.AddPoint(X_W_C * p_C);
    return;
  }
  Localise(X_W_B);
  const PlanarError& e = odometry_.error();
  const double error_m = ((e.Transform() * X_W_B).translation() - X_W_B.translation()).norm();
  pose_error_sum_m_ += error_m;
  result_.pose_error_max_m = std::max(result_.pose_error_max_m, error_m);
  result_.pose_error_max_deg = std::max(result_.pose_error_max_deg, std::abs(RadToDeg(e.yaw_rad)));
  const double frames = static_cast<double>(live_.frames());
  result_.pose_error_mean_m = pose_error_sum_m_ / frames;
  result_.pose_sigma_mean_m = pose_sigma_sum_m_ / frames;
  result_.rejected_frames = live_.rejected_frames();
  result_.gated_frames = live_.gated_frames();
}

void CrawlRun::Localise(const Eigen::Isometry3d& X_W_B) {
  // 1. Odometry: the measured increment since the last frame (the drift model's belief before
  // and after it, the belief kept equal to the live map's).
  const double t = world_.time_s();
  LiveFrame frame;
  frame.time_s = t;
  frame.camera = camera_name_;
  if (!last_frame_body_) {
    frame.X_M_B_guess = X_W_B;  // the first frame defines the map frame: M = W
    frame.guess_covariance = PoseCovariance::Zero();
  } else {
    const Eigen::Isometry3d belief_before = odometry_.error().Transform() * *last_frame_body_;
    odometry_.Move(*last_frame_body_, X_W_B);
    const Eigen::Isometry3d belief_after = odometry_.error().Transform() * X_W_B;
    const double length_m = (X_W_B.translation() - last_frame_body_->translation()).norm();
    live_.AddOdometry(t, belief_before.inverse() * belief_after,
                      o_.odometry.IncrementCovariance(length_m));
  }
  last_frame_body_ = X_W_B;
  // 2. The frame: registered and fused (kCamera), with the inertial sensor's roll and pitch; its
  // points enter the map at the belief, whose planar part becomes the drift model's.
  frame.points_C = frame_.points_C;
  frame.gravity_up_B = X_W_B.linear().transpose() * Eigen::Vector3d::UnitZ();
  live_.AddFrame(frame);
  odometry_.Correct(PlanarError::FromTransform(live_.pose() * X_W_B.inverse()));
  const PoseCovariance P = live_.covariance();
  const double sigma_m = std::sqrt(std::max(0.0, P(0, 0) + P(1, 1)));
  pose_sigma_sum_m_ += sigma_m;
  result_.pose_sigma_max_m = std::max(result_.pose_sigma_max_m, sigma_m);
}

void CrawlRun::RebuildBeliefMap() {
  if (o_.localisation == Localisation::kTruth) return;
  map_ = live_.MapSeenFrom(odometry_.error().Transform().inverse(), map_.geometry(), &cell_frame_);
}

void CrawlRun::BuildInitialMap() {
  switch (o_.map_source) {
    case MapSource::kCamera: {
      // The approach on flat ground: the trunk at the default height, legs in the default stance.
      const int n = static_cast<int>(std::floor(o_.approach_m / o_.approach_spacing_m + 1e-9));
      for (int k = n; k >= 1; --k) {
        const BodyPose2 pose{Eigen::Vector2d(-k * o_.approach_spacing_m, 0.0), 0.0};
        world_.SetBasePose(LevelBasePose(pose, terrain_.floor_height() + model_.body_height_m));
        AddFrame(world_.BasePose());
      }
      break;
    }
    case MapSource::kPrior: {
      TofScanOptions scan;
      scan.camera = o_.camera;
      scan.noise = o_.noise;
      scan.seed = scene_.seed;
      const auto path = DefaultScanPath(terrain_, model_, o_.camera);
      const TofScanResult r = ScanWithTof(world_, path, scan);
      for (const Eigen::Vector3d& p : r.cloud.points) map_.AddPoint(p);
      break;
    }
    case MapSource::kExact: map_ = ExactTrialMap(terrain_, o_, scene_.seed); break;
  }
  world_.Reset();
}

bool CrawlRun::Reachable(const BodyCommand& body, Leg leg, const Eigen::Vector3d& p,
                         std::string* why) const {
  const IkResult ik = LegIkWorld(model_, leg, Pose(body), body.z, p, q_ref_[leg]);
  if (!ik.ok() && why != nullptr) *why = std::string(LegName(leg)) + " " + ik.failure;
  return ik.ok();
}

std::optional<CrawlRun::SwingPlan> CrawlRun::PlanSwing(Leg leg, const Eigen::Vector3d& foothold,
                                                       const Eigen::Vector2d& body_xy,
                                                       double z_nominal, std::string* why) const {
  SwingPlan plan;
  plan.profile.start_W = foot_W_[leg];
  plan.profile.end_W = foothold;
  const MapHeightStats path =
      HeightsAlongSegment(map_, foot_W_[leg].head<2>(), foothold.head<2>(), gait_.swing_corridor_m);
  double top = std::max(foot_W_[leg].z(), foothold.z());
  if (path.valid > 0) top = std::max(top, path.max_z);
  const int raises = static_cast<int>(std::floor(gait_.max_raise_m / gait_.raise_step_m + 1e-9));
  // The swing path is sampled every 10 ms, with the first search_reach_m of the search below the
  // foothold (deeper search targets are followed only if reachable).
  const double t_end =
      SwingProfile::NominalDuration(gait_) +
      std::min(gait_.search_reach_m, gait_.search_depth_m) / gait_.search_speed_mps;
  std::string first_why;
  BodyCommand body;
  body.xy = body_xy;
  body.tilt = StanceTilt();
  plan.tilt = body.tilt;
  for (const double clearance :
       {gait_.swing_clearance_m, 0.5 * (gait_.swing_clearance_m + gait_.min_swing_clearance_m),
        gait_.min_swing_clearance_m}) {
    plan.profile.apex_z_W = top + clearance;
    // Offsets 0, +1, -1, +2, -2, ... steps: the smallest change of height that works.
    for (int r = 0; r <= 2 * raises; ++r) {
      const int k = (r + 1) / 2;
      body.z = z_nominal + (r % 2 == 1 ? k : -k) * gait_.raise_step_m;
      std::string reason;
      bool ok = true;
      for (const Leg other : kAllLegs) {
        if (!Reachable(body, other, foot_W_[other], &reason)) {
          ok = false;
          break;
        }
      }
      for (double t = 0.0; ok && t <= t_end + 1e-9; t += 0.01) {
        if (!Reachable(body, leg, plan.profile.At(t, gait_), &reason)) ok = false;
      }
      if (ok) {
        plan.body_z_W = body.z;
        return plan;
      }
      if (first_why.empty()) first_why = reason;
    }
  }
  if (why != nullptr) *why = first_why;
  return std::nullopt;
}

bool CrawlRun::ApplyTargets() {
  PerLeg<JointAngles> q;
  for (const Leg leg : kAllLegs) {
    const Eigen::Vector3d& p = (swing_leg_ && *swing_leg_ == leg) ? swing_target_W_ : foot_W_[leg];
    const IkResult ik = LegIkWorld(model_, leg, Pose(body_), body_.z, p, q_ref_[leg]);
    if (!ik.ok()) {
      Fail(FailureCause::kStuck, leg,
           "no joint targets for " + std::string(LegName(leg)) + ": " + ik.failure);
      return false;
    }
    q[leg] = *ik.joints;
  }
  q_ref_ = q;
  world_.SetJointTargets(q.values());
  return true;
}

void CrawlRun::Sample() {
  const double t = world_.time_s();
  const Eigen::Isometry3d X = world_.BasePose();
  const Eigen::Vector2d rp = RollPitch(X.rotation());
  result_.max_abs_roll_deg = std::max(result_.max_abs_roll_deg, std::abs(RadToDeg(rp.x())));
  result_.max_abs_pitch_deg = std::max(result_.max_abs_pitch_deg, std::abs(RadToDeg(rp.y())));
  if (record_ == nullptr || t + 1e-9 < next_sample_s_) return;
  next_sample_s_ = t + o_.record_period_s;
  record_->time_s.push_back(t);
  record_->roll_deg.push_back(RadToDeg(rp.x()));
  record_->pitch_deg.push_back(RadToDeg(rp.y()));
  record_->body_z_W.push_back(X.translation().z());
  record_->body_pose_W.push_back(X);
  record_->joints.push_back(world_.JointPositions());
  for (const Leg leg : kAllLegs) {
    const Eigen::Vector3d p_B = X.inverse() * world_.FootPosition(leg);
    record_->foot_z_B[leg].push_back(p_B.z());
  }
}

bool CrawlRun::StepWorld() {
  if (!world_.Step()) {
    Fail(FailureCause::kFall, std::nullopt, "simulation diverged: " + world_.last_warning());
    return false;
  }
  if (std::optional<Failure> f =
          monitor_.Check(world_, body_.z,
                         Eigen::Vector2d(body_.tilt.roll_rad, body_.tilt.pitch_rad), &contacts_)) {
    result_.failure = *f;
    return false;
  }
  if (swing_leg_) {
    // Static stability while a foot is in the air: the CoM in the other feet's triangle.
    const Eigen::Vector2d p_W_com = world_.RobotCenterOfMass().head<2>();
    stability_min_ =
        std::min(stability_min_, SignedDistanceInTriangle(SupportWithout(*swing_leg_), p_W_com));
  }
  Sample();
  if (world_.time_s() > o_.failure.time_limit_s) {
    Fail(FailureCause::kStuck, std::nullopt,
         "time limit of " + FormatFixed(o_.failure.time_limit_s, 0) + " s reached");
    return false;
  }
  return true;
}

template <typename Update>
bool CrawlRun::Advance(double duration, const Update& update) {
  const double dt = world_.options().timestep_s;
  const int steps = std::max(1, static_cast<int>(std::lround(duration / dt)));
  for (int s = 0; s < steps; ++s) {
    if (s % physics_per_control_ == 0) {
      if (!update((s + 1) * dt)) return false;
      if (!ApplyTargets()) return false;
    }
    if (!StepWorld()) return false;
  }
  return true;
}

bool CrawlRun::Goal() const {
  if (!step_box_) return body_.xy.x() >= scene_.flat_goal_m - 1e-9;
  // Every foot in stance past the far edge of the step.
  for (const Eigen::Vector3d& f : foot_W_) {
    if (*StepFrameX(f.head<2>()) <= 0.5 * step_box_->length_m + model_.foot_radius_m) return false;
  }
  return true;
}

void CrawlRun::RunGait() {
  gait_.Validate();
  physics_per_control_ = std::max(
      1, static_cast<int>(std::lround(gait_.control_period_s / world_.options().timestep_s)));
  BuildInitialMap();
  if (!StandAndSettle()) return;
  const double x_start = body_.xy.x();
  for (int j = 0;; ++j) {
    if (!TakeStep(j, x_start)) return;
  }
}

bool CrawlRun::StandAndSettle() {
  body_.xy = Eigen::Vector2d(0.0, 0.0);
  body_.z = terrain_.floor_height() + model_.body_height_m;
  world_.SetBasePose(LevelBasePose(Pose(body_), body_.z));
  q_ref_ = world_.stance_joints();
  for (const Leg leg : kAllLegs) {
    foot_W_[leg] = world_.FootPosition(leg);
  }
  for (const Leg leg : kAllLegs) monitor_.BeginStance(world_, leg);
  return Hold(gait_.settle_time_s);
}

bool CrawlRun::TakeStep(int j, double x_start) {
  const Leg leg = gait_.sequence[static_cast<std::size_t>(j % 4)];
  UpdateMap();
  // The nominal body path advances a quarter stride per swing.
  const Eigen::Vector2d p_nominal(x_start + (j + 1) * gait_.stride_m / 4.0, 0.0);
  const std::optional<Eigen::Vector2d> shift_xy = ShiftTarget(leg, p_nominal);
  if (!shift_xy) return false;
  const double z_stance = StanceFeetZSum(leg);
  const std::optional<FootholdChoice> choice =
      ChooseStepFoothold(j, leg, p_nominal, *shift_xy, z_stance);
  if (!choice) return false;
  const std::optional<SwingPlan> plan = PlanStepSwing(leg, *choice->p_W, *shift_xy, z_stance);
  if (!plan) return false;
  if (!ShiftTrunk(BodyCommand{*shift_xy, plan->body_z_W, plan->tilt})) return false;
  if (!SwingLeg(leg, *choice, plan->profile)) return false;
  return !StopAtGoal();
}

void CrawlRun::UpdateMap() {
  if (o_.map_source == MapSource::kCamera) AddFrame(world_.BasePose());
  RebuildBeliefMap();
}

SupportTriangle CrawlRun::SupportWithout(Leg lifted) const {
  SupportTriangle tri;
  int k = 0;
  for (const Leg leg : kAllLegs) {
    if (leg == lifted) continue;
    tri[static_cast<std::size_t>(k++)] = foot_W_[leg].head<2>();
  }
  return tri;
}

double CrawlRun::StanceFeetZSum(Leg lifted) const {
  double z_stance = 0.0;
  for (const Leg leg : kAllLegs) {
    if (leg != lifted) z_stance += foot_W_[leg].z();
  }
  return z_stance;
}

std::optional<Eigen::Vector2d> CrawlRun::CenterOfMassXy(const BodyCommand& body,
                                                        const PerLeg<Eigen::Vector3d>& feet) const {
  LegJointArray q;
  for (const Leg leg : kAllLegs) {
    const IkResult ik = LegIkWorld(model_, leg, Pose(body), body.z, feet[leg], q_ref_[leg]);
    if (!ik.ok()) return std::nullopt;
    q[LegIndex(leg)] = *ik.joints;
  }
  Eigen::Isometry3d X_W_B = Eigen::Isometry3d::Identity();
  X_W_B.linear() = Pose(body).Rotation();
  X_W_B.translation() = Eigen::Vector3d(body.xy.x(), body.xy.y(), body.z);
  return world_.CenterOfMassAt(X_W_B, q).head<2>();
}

std::optional<Eigen::Vector2d> CrawlRun::ShiftTarget(Leg leg, const Eigen::Vector2d& p_nominal) {
  const SupportTriangle support = SupportWithout(leg);
  const std::optional<SupportTriangle> inset = InsetTriangle(support, gait_.stability_margin_m);
  if (!inset) {
    Fail(FailureCause::kStuck, leg,
         "the support triangle for lifting " + std::string(LegName(leg)) +
             " is too small for the stability margin");
    return std::nullopt;
  }
  const Eigen::Vector2d centre_target = ClosestPointInTriangle(*inset, p_nominal);
  return gait_.balance_com ? BalanceCenterOfMass(leg, p_nominal, support, centre_target)
                           : centre_target;
}

Eigen::Vector2d CrawlRun::BalanceCenterOfMass(Leg leg, const Eigen::Vector2d& p_nominal,
                                              const SupportTriangle& support,
                                              Eigen::Vector2d xy) const {
  // The lifted foot where it stands and where it goes: its default foothold a lookahead ahead
  // (Eq. 4), as the selection's region is centred on it.
  PerLeg<Eigen::Vector3d> feet_after = foot_W_;
  const Eigen::Vector2d ahead(gait_.lookahead_cycles * gait_.stride_m, 0.0);
  feet_after[leg].head<2>() =
      DefaultFoothold(model_, Pose(BodyCommand{p_nominal + ahead, 0.0, body_.tilt}), leg);
  // The trunk moves by the offset of the mean of the two centres of mass, and the margin grows
  // by half their distance, so that both keep it. A few passes: the offset changes a little with
  // the trunk's position.
  for (int pass = 0; pass < kShiftPasses; ++pass) {
    const BodyCommand body{xy, body_.z, body_.tilt};
    const std::optional<Eigen::Vector2d> before = CenterOfMassXy(body, foot_W_);
    const std::optional<Eigen::Vector2d> after = CenterOfMassXy(body, feet_after);
    if (!before || !after) break;  // a foot out of reach there: the last target stands
    const Eigen::Vector2d offset = 0.5 * (*before + *after) - xy;
    const std::optional<SupportTriangle> inner =
        InsetTriangle(support, gait_.stability_margin_m + 0.5 * (*after - *before).norm());
    if (!inner) break;
    xy = ClosestPointInTriangle(*inner, p_nominal + offset) - offset;
  }
  return xy;
}

FootholdRequest CrawlRun::StepFootholdRequest(Leg leg, const Eigen::Vector2d& p_nominal,
                                              const Eigen::Vector2d& shift_xy,
                                              double z_stance) const {
  const double stride = gait_.stride_m;
  FootholdRequest request;
  request.leg = leg;
  request.selection_pose = Pose(BodyCommand{
      p_nominal + Eigen::Vector2d(gait_.lookahead_cycles * stride, 0.0), 0.0, body_.tilt});
  request.selection_body_z_W = StanceHeight(foot_W_);
  // rect+check: the touchdown pose and the nominal poses of the following stance, at the height
  // and tilt the trunk will have with this foot on the candidate, and the swing itself.
  request.check_poses = [this, p_nominal, shift_xy, z_stance, stride](const Eigen::Vector3d& p) {
    const double z = BodyZWithFootAt(z_stance, p);
    const TrunkTilt tilt = StanceTilt();
    return std::vector<CheckPose>{
        CheckPose{Pose(BodyCommand{shift_xy, z, tilt}), z},
        CheckPose{Pose(BodyCommand{p_nominal + Eigen::Vector2d(0.5 * stride, 0.0), z, tilt}), z},
        CheckPose{Pose(BodyCommand{p_nominal + Eigen::Vector2d(stride, 0.0), z, tilt}), z}};
  };
  request.swing_check = [this, leg, shift_xy,
                         z_stance](const Eigen::Vector3d& p) -> std::optional<std::string> {
    std::string why;
    if (PlanSwing(leg, p, shift_xy, BodyZWithFootAt(z_stance, p), &why)) return std::nullopt;
    return "swing out of reach: " + why;
  };
  return request;
}

FootholdChoice CrawlRun::ForcedFoothold(const Eigen::Vector2d& p_W_forced) const {
  FootholdChoice choice;
  choice.p_W_default = p_W_forced;
  const std::optional<double> z =
      FootholdElevation(map_, p_W_forced, o_.strategy.static_fallback_radius_m);
  if (z)
    choice.p_W = Eigen::Vector3d(p_W_forced.x(), p_W_forced.y(), *z);
  else
    choice.reason = "the forced foothold is unmapped";
  return choice;
}

Eigen::Matrix2d CrawlRun::RegionCovariance(const FootholdRequest& request,
                                           const SelectionOptions& selection) const {
  if (cell_frame_.empty() || !o_.uncertain_map) return Eigen::Matrix2d::Zero();
  const GridGeometry& g = map_.geometry();
  const Eigen::Vector2d p_default = DefaultFoothold(model_, request.selection_pose, request.leg);
  // The default foothold in M (the covariance depends on the point through the rotations' lever
  // arms only), and the frames that last measured the region's cells.
  const Eigen::Isometry3d X_M_W = odometry_.error().Transform();
  const Eigen::Vector3d p_M =
      X_M_W * Eigen::Vector3d(p_default.x(), p_default.y(), request.selection_body_z_W);
  std::vector<int> frames;
  for (const CellIndex c :
       CandidateRegionCells(g, p_default, request.selection_pose.heading_rad, selection)) {
    if (g.Contains(c) && cell_frame_[g.Linear(c)] >= 0) frames.push_back(cell_frame_[g.Linear(c)]);
  }
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  // The largest (by trace) of their covariances, turned from M's axes into the map's (W).
  Eigen::Matrix2d largest = Eigen::Matrix2d::Zero();
  for (const int k : frames) {
    const Eigen::Matrix2d C = live_.RelativeHorizontalCovariance(static_cast<std::size_t>(k), p_M);
    if (C.trace() > largest.trace()) largest = C;
  }
  const Eigen::Matrix2d R = X_M_W.linear().topLeftCorner<2, 2>();
  Eigen::Matrix2d C_W = R.transpose() * largest * R;
  C_W(0, 1) = C_W(1, 0) = 0.5 * (C_W(0, 1) + C_W(1, 0));
  return C_W;
}

std::optional<FootholdChoice> CrawlRun::ChooseStepFoothold(int j, Leg leg,
                                                           const Eigen::Vector2d& p_nominal,
                                                           const Eigen::Vector2d& shift_xy,
                                                           double z_stance) {
  const FootholdRequest request = StepFootholdRequest(leg, p_nominal, shift_xy, z_stance);
  FootholdChoice choice;
  std::optional<Eigen::Vector2d> forced;
  if (o_.forced_foothold) forced = o_.forced_foothold(j, leg);
  if (forced)
    choice = ForcedFoothold(*forced);
  else {
    StrategyOptions strategy = o_.strategy;
    strategy.selection.position_covariance_m2 = RegionCovariance(request, strategy.selection);
    choice = ChooseFoothold(strategy_, model_, map_, weights_, request, strategy);
    if (!choice.p_W && !strategy.selection.position_covariance_m2.isZero(0.0)) {
      // Nothing is certain enough: the map as measured, counted.
      strategy.selection.position_covariance_m2.setZero();
      choice = ChooseFoothold(strategy_, model_, map_, weights_, request, strategy);
      ++result_.uncertainty_fallbacks;
    }
  }
  result_.rejected_by_check += choice.rejected_by_check;
  if (choice.check_fallback) ++result_.check_fallbacks;
  if (choice.widened) ++result_.widened_choices;
  if (!choice.p_W) {
    Fail(FailureCause::kStuck, leg, "no foothold: " + choice.reason);
    return std::nullopt;
  }
  return choice;
}

std::optional<CrawlRun::SwingPlan> CrawlRun::PlanStepSwing(Leg leg, const Eigen::Vector3d& foothold,
                                                           const Eigen::Vector2d& shift_xy,
                                                           double z_stance) {
  std::string why;
  std::optional<SwingPlan> plan =
      PlanSwing(leg, foothold, shift_xy, BodyZWithFootAt(z_stance, foothold), &why);
  if (!plan) Fail(FailureCause::kStuck, leg, "the swing is out of reach: " + why);
  return plan;
}

bool CrawlRun::ShiftTrunk(const BodyCommand& target) {
  const BodyCommand from = body_;
  if (!Advance(gait_.shift_time_s, [&](double t) {
        const double s = SmoothStep(t / gait_.shift_time_s);
        body_.xy = from.xy + s * (target.xy - from.xy);
        body_.z = from.z + s * (target.z - from.z);
        body_.tilt.pitch_rad =
            from.tilt.pitch_rad + s * (target.tilt.pitch_rad - from.tilt.pitch_rad);
        body_.tilt.roll_rad = from.tilt.roll_rad + s * (target.tilt.roll_rad - from.tilt.roll_rad);
        return true;
      })) {
    return false;
  }
  body_ = target;
  return true;
}

bool CrawlRun::SwingLeg(Leg leg, const FootholdChoice& choice, const SwingProfile& profile) {
  SwingEvent swing = LiftFoot(leg, choice);
  const bool touched = MoveSwingFootToGround(leg, profile);
  swing.stability_margin_m = stability_min_;
  result_.min_stability_margin_m = std::min(result_.min_stability_margin_m, stability_min_);
  if (touched) PutFootDown(&swing);
  if (record_ != nullptr) record_->swings.push_back(swing);
  return touched;
}

SwingEvent CrawlRun::LiftFoot(Leg leg, const FootholdChoice& choice) {
  SwingEvent swing;
  swing.leg = leg;
  swing.lift_s = world_.time_s();
  swing.from_W = foot_W_[leg];
  swing.target_W = *choice.p_W;
  swing.default_W = choice.p_W_default;
  swing.candidates = choice.candidates;
  swing.rejected_by_check = choice.rejected_by_check;
  monitor_.EndStance(leg);
  swing_leg_ = leg;
  swing_target_W_ = foot_W_[leg];
  stability_min_ = kInf;
  return swing;
}

bool CrawlRun::MoveSwingFootToGround(Leg leg, const SwingProfile& profile) {
  bool airborne = false;
  // The swing's own clock tau runs at real time unless a joint would have to move faster than
  // the servos can follow (max_joint_speed_rad_s), then it slows down.
  double tau = 0.0;
  for (;;) {
    if (profile.SearchExhausted(tau, gait_)) {
      Fail(FailureCause::kStuck, leg,
           std::string(LegName(leg)) + " found no ground " + FormatFixed(gait_.search_depth_m, 2) +
               " m below its planned foothold at z = " + FormatFixed(profile.end_W.z(), 3) + " m");
      return false;
    }
    if (step_counter_++ % physics_per_control_ == 0 && !AdvanceSwingTarget(leg, profile, &tau)) {
      return false;
    }
    if (!StepWorld()) return false;
    int geom = -1;
    const double force_N = SwingFootForce(leg, &geom);
    // Airborne once the foot is free of the ground and clearly above its lift-off point.
    if (force_N <= 0.0 && world_.FootPosition(leg).z() > profile.start_W.z() + 0.01) {
      airborne = true;
    }
    if (force_N < gait_.touchdown_force_N) continue;
    if (!profile.BeforeLowering(tau, gait_)) return true;
    if (airborne) {
      Fail(FailureCause::kCollision, leg,
           std::string(LegName(leg)) + " swing foot struck " + world_.GeomName(geom) +
               " before its descent");
      return false;
    }
    // Still unloading at lift-off.
  }
}

bool CrawlRun::AdvanceSwingTarget(Leg leg, const SwingProfile& profile, double* tau) {
  const double dt_control = physics_per_control_ * world_.options().timestep_s;
  double dtau = dt_control;
  Eigen::Vector3d next = profile.At(*tau + dtau, gait_);
  IkResult ik = LegIkWorld(model_, leg, Pose(body_), body_.z, next, q_ref_[leg]);
  if (ik.ok()) {
    const JointAngles& q0 = q_ref_[leg];
    const JointAngles& q1 = *ik.joints;
    const double change =
        std::max({std::abs(q1.alpha_rad - q0.alpha_rad), std::abs(q1.beta_rad - q0.beta_rad),
                  std::abs(q1.gamma_rad - q0.gamma_rad)});
    const double ratio = change / (gait_.max_joint_speed_rad_s * dt_control);
    if (ratio > 1.0) {
      dtau /= ratio;
      next = profile.At(*tau + dtau, gait_);
      ik = LegIkWorld(model_, leg, Pose(body_), body_.z, next, q_ref_[leg]);
    }
  }
  if (!ik.ok()) {
    const double foothold_z = profile.end_W.z();
    if (*tau + dtau > SwingProfile::NominalDuration(gait_)) {
      Fail(FailureCause::kStuck, leg,
           std::string(LegName(leg)) + " found no ground within its reach, " +
               FormatFixed(foothold_z - next.z(), 3) +
               " m below its planned foothold at z = " + FormatFixed(foothold_z, 3) + " m");
    } else {
      Fail(FailureCause::kStuck, leg,
           "no joint targets for the swing of " + std::string(LegName(leg)) + ": " + ik.failure);
    }
    return false;
  }
  *tau += dtau;
  swing_target_W_ = next;
  return ApplyTargets();
}

double CrawlRun::SwingFootForce(Leg leg, int* terrain_geom) const {
  double force_N = 0.0;
  for (const RobotContact& c : contacts_) {
    if (c.part == RobotPart::kFoot && c.leg && *c.leg == leg) {
      force_N += c.normal_force_N;
      *terrain_geom = c.terrain_geom;
    }
  }
  return force_N;
}

void CrawlRun::PutFootDown(SwingEvent* swing) {
  const Leg leg = swing->leg;
  swing->touched_down = true;
  swing->touchdown_s = world_.time_s();
  swing->landed_W = world_.FootPosition(leg);
  foot_W_[leg] = swing->landed_W - Eigen::Vector3d(0, 0, gait_.preload_m);
  swing_leg_.reset();
  monitor_.BeginStance(world_, leg);
  ++result_.swings;
}

bool CrawlRun::StopAtGoal() {
  if (!Goal()) return false;
  // Let the last foot take its load, still watched.
  if (Hold(0.2)) result_.success = true;
  return true;
}

}  // namespace

void PlacementRange::Validate() const {
  if (!(std::isfinite(min_center_x_m) && std::isfinite(max_center_x_m) &&
        min_center_x_m <= max_center_x_m)) {
    throw UsageError("step placement range [" + std::to_string(min_center_x_m) + ", " +
                     std::to_string(max_center_x_m) + "] m is empty or not finite");
  }
  if (!(std::isfinite(max_yaw_deg) && max_yaw_deg >= 0.0 && max_yaw_deg < 45.0)) {
    throw UsageError("step yaw range +-" + std::to_string(max_yaw_deg) +
                     " deg must be in [0, 45) deg");
  }
}

void TrialOptions::Validate() const {
  robot.Validate();
  MakeRobotMjcf(robot, world.robot);  // the simulated robot must be buildable from the model
  gait.Validate();
  mixed_pixels.Validate();
  failure.Validate();
  placement.Validate();
  strategy.selection.Validate();
  camera.Validate();
  noise.Validate();
  RequirePositive(approach_spacing_m, kOwner, "approach_spacing_m");
  if (!(std::isfinite(approach_m) && approach_m >= 0.0)) {
    throw UsageError("trial option approach_m must be a number >= 0, got " +
                     std::to_string(approach_m));
  }
  RequirePositive(map_resolution_m, kOwner, "map_resolution_m");
  odometry.Validate();
  registration.Validate();
  if (localisation != Localisation::kTruth && map_source != MapSource::kCamera) {
    throw UsageError("trial option localisation " + std::string(LocalisationName(localisation)) +
                     " needs the camera map (map_source camera), not " +
                     std::string(MapSourceName(map_source)));
  }
  RequirePositive(step_depth_m, kOwner, "step_depth_m");
  RequirePositive(step_height_m, kOwner, "step_height_m");
  RequirePositive(step_width_m, kOwner, "step_width_m");
  RequirePositive(flat_goal_m, kOwner, "flat_goal_m");
  RequirePositive(record_period_s, kOwner, "record_period_s");
  if (!(map_extent_W[1] > map_extent_W[0] && map_extent_W[3] > map_extent_W[2])) {
    throw UsageError("trial option map_extent_W is empty");
  }
}

TrialOptions TrialOptionsForRobot(const RobotModel& robot) {
  TrialOptions o;
  o.robot = robot;
  const UrdfRobot* urdf = robot.kinematics->Urdf();
  if (urdf == nullptr) return o;  // the paper's robot's numbers: the reference
  const RobotScale scale = RobotScaleOf(robot);
  const double s = scale.length, w = scale.mass;
  const UrdfGait& g = urdf->gait;
  GaitParams& gait = o.gait;
  gait.stride_m = g.stride_m.value_or(s * gait.stride_m);
  gait.swing_clearance_m = g.swing_height_m.value_or(s * gait.swing_clearance_m);
  gait.min_swing_clearance_m = std::min(
      gait.swing_clearance_m, g.min_swing_height_m.value_or(s * gait.min_swing_clearance_m));
  gait.stability_margin_m = g.stability_margin_m.value_or(s * gait.stability_margin_m);
  gait.max_raise_m = g.max_raise_m.value_or(s * gait.max_raise_m);
  gait.touchdown_force_N = g.touchdown_force_N.value_or(w * gait.touchdown_force_N);
  gait.raise_step_m *= s;
  gait.search_speed_mps *= s;
  gait.search_depth_m *= s;
  gait.search_reach_m *= s;
  // The corridor is the foot sphere's radius plus a margin (GaitParams).
  gait.swing_corridor_m =
      robot.foot_radius_m + s * (gait.swing_corridor_m - RobotModel{}.foot_radius_m);
  gait.preload_m *= s;
  FailureThresholds& f = o.failure;
  // A slide is measured in foot radii (the paper's 3 cm limit is one radius of its 3 cm foot): a
  // foot slides when its contact moves off the patch it landed on, whatever the robot's size.
  f.slide_limit_m *= robot.foot_radius_m / RobotModel{}.foot_radius_m;
  f.fall_drop_m *= s;
  f.ankle_length_m *= s;
  f.edge_min_force_N *= w;
  f.collision_min_force_N *= w;
  // The leg check's support disc and tolerance in foot radii (LegCheckOptionsForFoot).
  o.strategy.check = LegCheckOptionsForFoot(robot);
  SelectionOptions& sel = o.strategy.selection;
  sel.ahead_m *= s;
  sel.behind_m *= s;
  sel.side_m *= s;
  o.strategy.static_fallback_radius_m *= s;
  o.placement.min_center_x_m *= s;
  o.placement.max_center_x_m *= s;
  // The camera 5 cm (scaled) ahead of the trunk box's front face and above the body centre.
  const TofCameraParams paper_camera;
  const UrdfRobot& u = *urdf;
  o.camera.p_B_camera = Eigen::Vector3d(u.trunk_center_B.x() + u.trunk_half_extents.x() +
                                            s * (paper_camera.p_B_camera.x() - RobotModel{}.a),
                                        0.0, s * paper_camera.p_B_camera.z());
  o.approach_m *= s;
  o.approach_spacing_m *= s;
  o.map_extent_W *= s;
  o.step_depth_m *= s;
  o.step_height_m *= s;
  o.step_width_m *= s;
  o.flat_goal_m *= s;
  return o;
}

StepPlacement DrawStepPlacement(std::uint64_t seed, int index, const PlacementRange& range) {
  range.Validate();
  DeterministicRandom rng(MixSeed(seed, 2 * static_cast<std::uint64_t>(index)));
  StepPlacement p;
  p.center_x_m =
      range.min_center_x_m + (range.max_center_x_m - range.min_center_x_m) * rng.Uniform01();
  p.center_y_m = 0.0;
  p.yaw_rad = DegToRad(range.max_yaw_deg * (2.0 * rng.Uniform01() - 1.0));
  return p;
}

TrialScene MakeTrialScene(std::uint64_t seed, int index, const PlacementRange& range) {
  TrialScene scene;
  scene.step = DrawStepPlacement(seed, index, range);
  scene.seed = MixSeed(seed, 2 * static_cast<std::uint64_t>(index) + 1);
  return scene;
}

std::unique_ptr<Terrain> MakeTrialTerrain(const TrialScene& scene, const TrialOptions& options) {
  if (!scene.step) return MakeFlatTerrain(0.0, options.map_extent_W);
  StepSpec spec;
  spec.depth_m = options.step_depth_m;
  spec.height_m = options.step_height_m;
  spec.width_m = options.step_width_m;
  spec.center_W = Eigen::Vector2d(scene.step->center_x_m, scene.step->center_y_m);
  spec.yaw_rad = scene.step->yaw_rad;
  spec.extent = options.map_extent_W;
  return MakeStepTerrain(spec);
}

ElevationMap ExactTrialMap(const Terrain& terrain, const TrialOptions& options,
                           std::uint64_t seed) {
  ElevationMap map = MakeEmptyMap(options);
  SampleOptions sample;
  sample.seed = seed;
  sample.density_per_m2 = 4.0 / (options.map_resolution_m * options.map_resolution_m);
  for (const Eigen::Vector3d& p : SampleTerrain(terrain, sample).points) map.AddPoint(p);
  return map;
}

TrialResult RunTrial(const TrialScene& scene, Strategy strategy, const CostWeights& weights,
                     const TrialOptions& options, TrialRecord* record) {
  options.Validate();
  const std::unique_ptr<Terrain> terrain = MakeTrialTerrain(scene, options);
  if (record != nullptr) *record = TrialRecord{};
  try {
    CrawlRun run(scene, strategy, weights, options, *terrain, record);
    return run.Run();
  } catch (const MujocoError& e) {
    // An error MuJoCo raised outside World::Step (building the world, a forward pass): the
    // trial ends as a simulation failure with MuJoCo's reason, like a diverged step.
    TrialResult result;
    result.seed = scene.seed;
    result.step = scene.step;
    result.strategy = strategy;
    result.failure = Failure{FailureCause::kFall, 0.0, std::nullopt,
                             std::string("simulation error: ") + e.what()};
    return result;
  }
}

}  // namespace foothold
