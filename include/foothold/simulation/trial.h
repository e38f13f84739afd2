#pragma once
/// @file
/// One walking trial of the Section 6.2 experiment in the simulator: the robot starts on flat
/// ground with the wooden step placed at random ahead of it, maps the terrain with its own TOF
/// camera as it walks the static crawl gait (gait.h), chooses every foothold with a strategy
/// (foothold_strategy.h), and either crosses the step or fails (failure.h).
///
/// Frames: W is the world frame (z up); the robot starts with its body centre over the origin,
/// heading +x (the walking direction D), and walks along the x axis.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "foothold/base/leg.h"
#include "foothold/perception/frame_registration.h"
#include "foothold/perception/mixed_pixels.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/failure.h"
#include "foothold/simulation/foothold_strategy.h"
#include "foothold/simulation/gait.h"
#include "foothold/simulation/localisation.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/simulation/walk_map.h"
#include "foothold/simulation/world.h"
#include "foothold/terrain/terrain.h"

namespace foothold {

/// Where the step lies in one trial.
struct StepPlacement {
  double center_x_m{1.0};  ///< x of the step's centre (the robot starts at x = 0) [m].
  double center_y_m{0.0};  ///< y of the step's centre [m].
  double yaw_rad{0.0};     ///< Rotation of the step's depth axis from +x [rad].
};

/// The random range of step placements (docs/EXPERIMENT.md, "Trial protocol").
struct PlacementRange {
  /// The step's centre is drawn uniformly in [min, max] ahead of the start [m]. The near edge
  /// (0.15 m before the centre) is then 0.60-0.90 m ahead of the body centre, 0.09-0.42 m
  /// ahead of the front feet: the front feet need one to three strides to reach it, and the
  /// 0.30 m range is longer than a stride, so every foot meets the edges at every phase.
  double min_center_x_m{0.75};
  double max_center_x_m{1.05};
  /// The step's yaw is drawn uniformly in [-max, max] [deg]: "randomly placed in front of the
  /// robot" (Section 6.2), still a step the robot walks straight across.
  double max_yaw_deg{10.0};

  /// Throws InputError naming the field when the range is empty or not finite.
  void Validate() const;
};

/// The scene and goal of one trial.
struct TrialScene {
  /// The step; nullopt walks on flat ground.
  std::optional<StepPlacement> step;
  /// On flat ground, the body centre must walk this far along +x [m].
  double flat_goal_m{1.0};
  /// Seed of the trial's sensor noise (frame k draws from its own stream of it).
  std::uint64_t seed{1};
};

/// The placement of trial `index` of an experiment with seed `seed`: a function of (seed, index)
/// alone, so every strategy and every thread count meets the same steps.
StepPlacement DrawStepPlacement(std::uint64_t seed, int index, const PlacementRange& range);

/// The scene of trial `index`: DrawStepPlacement and a noise seed derived from (seed, index).
TrialScene MakeTrialScene(std::uint64_t seed, int index, const PlacementRange& range);

/// Everything that configures a trial besides the scene and the strategy.
struct TrialOptions {
  RobotModel robot{RobotModel::Paper()};
  WorldOptions world;
  GaitParams gait;
  FailureThresholds failure;
  StrategyOptions strategy;
  PlacementRange placement;
  MapSource map_source{MapSource::kCamera};
  TofCameraParams camera;
  /// Camera noise (docs/SIMULATION.md); every model on by default.
  TofNoiseOptions noise{TofNoiseOptions::All()};
  /// Camera map: before the start the robot walked this far on flat ground towards the start,
  /// capturing one frame every approach_spacing_m; those frames are in its map [m].
  double approach_m{2.0};
  double approach_spacing_m{0.10};
  /// Map grid: 1 cm cells (Table 6) over [xmin, xmax] x [ymin, ymax] [m].
  double map_resolution_m{0.01};
  Eigen::Vector4d map_extent_W{-1.5, 4.0, -1.2, 1.2};
  /// The step of Section 6.2: "the width of the step is 30 cm" (its depth along the walk), "the
  /// height is 10 cm"; 2 m across (ours, wider than the robot's path) [m].
  double step_depth_m{0.30};
  double step_height_m{0.10};
  double step_width_m{2.0};
  /// Where the robot believes it is (docs/LOCALISATION.md): the camera map's frames enter the map
  /// at the believed camera pose, and the robot plans on that map from where it believes it is.
  /// Needs map_source kCamera unless kTruth.
  Localisation localisation{Localisation::kTruth};
  OdometryModel odometry;
  RegistrationOptions registration;
  /// Localisation other than truth: the selection widens its height-spread disk by the map's
  /// uncertainty relative to the robot over the candidate region (SelectionOptions::
  /// position_sigma_m from LiveMap::MapSeenFrom's sigma; docs/LOCALISATION.md). false: the map
  /// is taken as exact (the default: on the step scene the widening measured no better, 10 % of
  /// 100 camera trials against 9 %; docs/LOCALISATION.md).
  bool uncertain_map{false};
  /// With the camera map: remove the mixed pixels of every frame (FindMixedPixels) before it
  /// reaches the map and the localisation (`walk --mixed-filter on`; docs/SIMULATION.md).
  bool filter_mixed_pixels{false};
  MixedPixelOptions mixed_pixels;
  /// On flat ground (ExperimentOptions::flat_ground) the body centre walks this far [m].
  double flat_goal_m{1.0};
  /// The record (if asked for) keeps one sample every this many seconds [s].
  double record_period_s{0.01};
  /// Test hook: when set and returning a point for (swing index, leg), that planar point is the
  /// foothold instead of the strategy's choice (its height comes from the map).
  std::function<std::optional<Eigen::Vector2d>(int swing, Leg leg)> forced_foothold;

  /// Validates every part (InputError naming the field).
  void Validate() const;
};

/// The options of a trial for `robot`: the defaults for the paper's robot; for a URDF robot
/// (docs/SIMULATION.md, "URDF robots") every length of the gait, the failure thresholds, the
/// selection region, the camera mount, the map extent, the approach and the scene (step size,
/// placement, flat goal) is the paper's times RobotScaleOf(robot).length (its body height over
/// 0.62 m), every force the paper's times RobotScaleOf(robot).mass, and the stance file's
/// `gait:` keys (UrdfGait) replace the scaled value they name. Times, the map resolution
/// (Table 6) and the camera's optics are the paper's.
TrialOptions TrialOptionsForRobot(const RobotModel& robot);

/// One swing of a leg.
struct SwingEvent {
  Leg leg{Leg::kLF};
  double lift_s{0.0};                 ///< Lift-off time [s].
  double touchdown_s{0.0};            ///< Touchdown time (0 if none) [s].
  Eigen::Vector3d from_W{0, 0, 0};    ///< Stance position before the swing [m].
  Eigen::Vector3d target_W{0, 0, 0};  ///< Chosen foothold [m].
  Eigen::Vector3d landed_W{0, 0, 0};  ///< Where the foot touched down [m].
  Eigen::Vector2d default_W{0, 0};    ///< Default foothold of the request [m].
  int candidates{0};                  ///< Selector candidates (0 for static).
  int rejected_by_check{0};           ///< rect+check rejections.
  double stability_margin_m{0.0};     ///< Smallest CoM margin in the support triangle [m].
  bool touched_down{false};
};

/// Time series of one trial, for the figures (Fig. 14, Fig. 15).
struct TrialRecord {
  std::vector<double> time_s;
  std::vector<double> roll_deg;
  std::vector<double> pitch_deg;
  std::vector<double> body_z_W;
  /// Foot (Eq. 1 point) height in the body frame per leg, kAllLegs order [m] (Fig. 15).
  PerLeg<std::vector<double>> foot_z_B;
  /// Trunk pose in W and the joint angles at each sample, for drawing the robot (Figs. 12-13).
  std::vector<Eigen::Isometry3d> body_pose_W;
  std::vector<LegJointArray> joints;
  std::vector<SwingEvent> swings;
};

/// The result of one trial.
struct TrialResult {
  int index{0};           ///< Trial index in its experiment.
  std::uint64_t seed{0};  ///< The scene's noise seed.
  std::optional<StepPlacement> step;
  Strategy strategy{Strategy::kStatic};
  bool success{false};
  Failure failure;         ///< cause kNone on success.
  double sim_time_s{0.0};  ///< Simulated time when the trial ended [s].
  double distance_m{0.0};  ///< Distance the body centre walked along +x [m].
  int swings{0};           ///< Completed swings.
  int frames{0};           ///< Camera frames added to the map (approach included).
  double max_abs_roll_deg{0.0};
  double max_abs_pitch_deg{0.0};
  double min_stability_margin_m{0.0};  ///< Smallest CoM margin over all swings [m].
  double max_slide_m{0.0};             ///< Largest stance-foot slide [m].
  int rejected_by_check{0};            ///< rect+check rejections over the trial.
  int check_fallbacks{0};              ///< rect+check choices without full clearance.
  /// rect+check choices from the widened rectangle (StrategyOptions::widen_factor).
  int widened_choices{0};
  /// Localisation error of the trunk at every frame (0 with kTruth): mean and largest distance
  /// [m] and yaw [deg] between the believed and the true pose; frames whose registration was
  /// rejected (kCamera; such a frame enters the map at the odometry's pose).
  double pose_error_mean_m{0.0};
  double pose_error_max_m{0.0};
  double pose_error_max_deg{0.0};
  int rejected_frames{0};
  /// The filter's belief (docs/LOCALISATION.md, "The filter"; 0 with kTruth): its horizontal
  /// 1-sigma position sqrt(P_xx + P_yy) at the frames, mean and largest [m], and the frames whose
  /// accepted registration the filter's gate refused as inconsistent with the belief.
  double pose_sigma_mean_m{0.0};
  double pose_sigma_max_m{0.0};
  int gated_frames{0};
  /// Choices where the map's uncertainty (TrialOptions::uncertain_map) left no foothold and the
  /// map as measured was used.
  int uncertainty_fallbacks{0};
  /// Points removed from the camera's frames as mixed pixels (TrialOptions::filter_mixed_pixels).
  int mixed_pixels_removed{0};
};

/// Runs one trial. `record` (optional) receives the time series. Throws InputError for bad
/// options; a failure of the robot is a result, not an exception.
TrialResult RunTrial(const TrialScene& scene, Strategy strategy, const CostWeights& weights,
                     const TrialOptions& options, TrialRecord* record = nullptr);

/// The map of MapSource::kExact: `terrain` sampled at 4 points per cell (jittered by `seed`)
/// over the options' map extent and resolution.
ElevationMap ExactTrialMap(const Terrain& terrain, const TrialOptions& options, std::uint64_t seed);

/// The terrain of a scene: the step of Section 6.2 (TrialOptions::step_depth_m, step_height_m,
/// step_width_m) at the placement, or flat ground, over the map extent.
std::unique_ptr<Terrain> MakeTrialTerrain(const TrialScene& scene, const TrialOptions& options);

}  // namespace foothold
