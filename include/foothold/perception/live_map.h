#pragma once
/// @file
/// The live interface for a robot's stack (docs/LIVE.md): one object that takes the camera's
/// frames and the odometry's increments as they arrive, locates the robot on the map the frames
/// build (registration fused with odometry in PoseFilter), and keeps that map. Section 6.2 of the
/// paper: "The TOF camera is the only sensor to construct the map and position it on the map."
/// The walk of foothold::simulation drives exactly this object.
///
/// Frames: M is the map frame (defined by the first frame's body pose), B the trunk, C the camera.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/frame_registration.h"
#include "foothold/perception/incremental_map.h"
#include "foothold/perception/pose_filter.h"

namespace foothold {

/// A misuse of LiveMap: a pose or map query before the first frame, time that goes backwards, a
/// frame of another camera, a NaN increment. The message names the call and the problem.
class LiveMapError : public InputError {
 public:
  using InputError::InputError;
};

/// Options of the live map. Not from the paper (ours, docs/LIVE.md).
struct LiveMapOptions {
  Eigen::Isometry3d X_B_C{Eigen::Isometry3d::Identity()};  ///< The camera in the trunk.
  /// The map's grid in M; the first frame's trunk is M's origin, so a grid centred on it, e.g.
  /// origin (-5, -5) m for a 10 m square.
  GridGeometry grid;
  FeatureOptions features;
  /// Register every frame to the map of the frames before it and fuse it (false: odometry and the
  /// frames' own guesses only).
  bool register_frames{true};
  RegistrationOptions registration;
  PoseFilterOptions filter;
  /// The inertial sensor's roll and pitch, 1 sigma [deg], for frames that carry gravity.
  double gravity_sigma_deg{0.05};
  /// Frames kept for MapSeenFrom [count]; the oldest is dropped (counted) beyond it. 2,000 frames
  /// of 25,000 points take 1.2 GB.
  std::size_t max_kept_frames{2000};
  /// Throws UsageError naming the bad option.
  void Validate() const;
};

/// One frame as it arrives.
struct LiveFrame {
  double time_s{0.0};  ///< Capture time [s]; never earlier than the last frame's or increment's.
  std::vector<Eigen::Vector3d> points_C;  ///< The points in the camera frame [m].
  /// The camera model, e.g. "tof 176x144 px 43.6x34.6 deg 0.1-5 m"; every frame names the first's.
  std::string camera;
  /// The stack's own estimate of X_M_B with its covariance (both or neither): the first frame's
  /// pose defines M (identity when absent); a later one is fused as a measurement.
  std::optional<Eigen::Isometry3d> X_M_B_guess;
  std::optional<PoseCovariance> guess_covariance;
  /// The inertial sensor's up direction in B (gravity reversed), fused as roll and pitch.
  std::optional<Eigen::Vector3d> gravity_up_B;
};

/// What one frame did.
struct LiveFrameReport {
  int index{0};                     ///< 0 for the first frame.
  bool registered{false};           ///< It was registered (from the second frame, register_frames).
  RegistrationResult registration;  ///< When registered.
  PoseFilterUpdate fusion;          ///< The registration's update of the belief, when registered.
  Eigen::Isometry3d X_M_B{Eigen::Isometry3d::Identity()};  ///< The belief after the frame.
  PoseCovariance covariance{PoseCovariance::Zero()};       ///< Its covariance.
  AddPointsStats points;  ///< What the frame's points did in the map.
};

/// The live map. Not thread-safe: one caller at a time.
class LiveMap {
 public:
  /// Throws UsageError for bad options.
  explicit LiveMap(const LiveMapOptions& options);

  /// The odometry's measured increment of the trunk since the previous one, X_Bold_Bnew, with its
  /// covariance (PoseFilter::Predict). LiveMapError before the first frame, for a time earlier
  /// than the last call's, or a non-finite increment or covariance.
  void AddOdometry(double time_s, const Eigen::Isometry3d& X_Bold_Bnew,
                   const PoseCovariance& covariance);

  /// Adds a frame: 1. its guess and gravity fused, 2. registered to the map from the belief and
  /// fused where it constrains the pose (a rejected or gated registration is counted, the frame
  /// still enters the map at the belief), 3. its points added at the belief. LiveMapError for
  /// time going backwards, another camera, a guess without covariance.
  LiveFrameReport AddFrame(const LiveFrame& frame);

  /// True once a frame was added.
  bool has_pose() const { return filter_.has_value(); }
  /// The belief X_M_B and its covariance; LiveMapError before the first frame.
  const Eigen::Isometry3d& pose() const;
  PoseCovariance covariance() const;
  /// The estimated odometry biases (PoseFilterOptions); LiveMapError before the first frame.
  const PoseFilter& filter() const;

  /// The map in M (every frame at the belief it was added at) and its features, updated per
  /// frame. LiveMapError before the first frame.
  const IncrementalMap& map() const;

  /// The kept frames' points as seen from frame F (points X_F_M p_M) on `grid`: the map the robot
  /// plans on when its belief moves the old frames (e.g. F = the world of a simulator, X_F_M =
  /// the belief's error inverse). *last_frame, when given, receives per cell the kept index of
  /// the last frame that put a point in it (-1 where none did), for RelativeSigma.
  ElevationMap MapSeenFrom(const Eigen::Isometry3d& X_F_M, const GridGeometry& grid,
                           std::vector<int>* last_frame = nullptr) const;

  /// Frames kept for MapSeenFrom, oldest first.
  std::size_t kept_frames() const { return kept_.size(); }
  /// How far a point p_M that kept frame `kept_index` measured may lie from where the robot now
  /// believes it, horizontally, 1 sigma [m]: sqrt of the trace of the horizontal block of
  /// PoseFilter::RelativePositionCovariance (the cross-covariance of the belief then and now is
  /// tracked, so the common part of their errors cancels). LiveMapError for an index beyond
  /// kept_frames().
  double RelativeSigma(std::size_t kept_index, const Eigen::Vector3d& p_M) const;
  /// The horizontal block of that covariance, M's x and y [m^2] (SelectionOptions::
  /// position_covariance_m2 in M's axes).
  Eigen::Matrix2d RelativeHorizontalCovariance(std::size_t kept_index,
                                               const Eigen::Vector3d& p_M) const;

  int frames() const { return frames_; }
  int rejected_frames() const { return rejected_; }  ///< Registrations rejected.
  int gated_frames() const { return gated_; }        ///< Registrations the filter's gate refused.
  std::size_t dropped_frames() const { return dropped_; }  ///< Beyond max_kept_frames.

 private:
  void RequireTime(double time_s, const char* call);
  void Register(const LiveFrame& frame, LiveFrameReport* report);
  void KeepFrame(std::vector<Eigen::Vector3d> points_M);

  struct KeptFrame {
    std::vector<Eigen::Vector3d> points_M;
    int clone{0};  // the filter's clone of the belief the frame was added at
  };
  LiveMapOptions options_;
  std::optional<PoseFilter> filter_;
  std::optional<IncrementalMap> map_;
  RegistrationTarget target_;
  std::vector<KeptFrame> kept_;
  std::string camera_;
  double last_time_s_{0.0};
  int frames_{0};
  int rejected_{0};
  int gated_{0};
  std::size_t dropped_{0};
};

}  // namespace foothold
