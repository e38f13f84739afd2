#pragma once
/// @file
/// Registering many frames at once: each frame registered to every earlier keyframe it overlaps
/// (frame to keyframe, each a relative pose measured in the directions it constrains), and all
/// poses optimised together in a pose graph, alternating with re-registration from the optimised
/// poses (docs/LOCALISATION.md, "Many frames at once"). Where FrameRegistrar registers each frame
/// to the map of the frames before it and keeps its error, the graph spreads every frame's
/// measurements over all the poses they involve.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "foothold/perception/frame_registration.h"
#include "foothold/perception/pose_graph.h"

namespace foothold {

/// The default RegistrationOptions with coarse_stride 1: every point at every kernel width.
inline RegistrationOptions EveryPointRegistration() {
  RegistrationOptions options;
  options.coarse_stride = 1;
  return options;
}

/// Parameters of RegisterFramesAsGraph. Not from the paper (ours, docs/LOCALISATION.md, "Many
/// frames at once", which also gives the measurements behind the defaults).
struct GraphRegistrationOptions {
  /// How a frame is registered to a keyframe (the verdict applies to the frame's points that lie
  /// in the keyframe's footprint), and the scale units of the information. Every point at every
  /// kernel width (`coarse_stride` 1, not the per-frame default of 3): the graph runs offline,
  /// an edge registers only the part of a frame in one keyframe's footprint, and with every third
  /// point at the widest kernel one of the three seeds of docs/LOCALISATION.md missed the map
  /// target (seed 22: 94.8 % of the cells within 2 cm, the far end 1.7 cm low).
  RegistrationOptions registration{EveryPointRegistration()};
  /// The solver; its scale units are set to the registration's.
  PoseGraphOptions solver;
  /// Side of the voxels of a frame's footprint, the space its points occupy [m]. A frame is
  /// registered to a keyframe with its points that fall in the keyframe's footprint grown by one
  /// voxel. 0.1 m: twice the initial error the registration recovers (5 cm), so that the grown
  /// footprint holds the overlap however the guess is off.
  double footprint_voxel_m{0.1};
  /// A frame becomes a keyframe when no keyframe's footprint holds this fraction of its points.
  /// 0.85: a keyframe about every 0.5 m of the default scan, so that the frames registered to a
  /// keyframe see their common ground in its near and middle field; the registration's error
  /// grows with the distance between the two (its target's far, noisy edge: docs/LOCALISATION.md).
  double keyframe_overlap{0.85};
  /// At most this many keyframes per frame are registered to, those that hold the most of its
  /// points first: bounds the cost of a place seen again and again. 12: on the default scans of
  /// the step scene a frame overlaps at most 7 keyframes, so the cap does not bind there.
  int max_edges_per_frame{12};
  /// Rounds of registering every frame to its keyframes and optimising. The first registers
  /// from the initial poses (each frame's guess refined along the way), the second from the
  /// optimised ones with the points on the keyframes' surfaces only; on the step scene a third
  /// moved no frame by more than 5 mm and left the map's agreement unchanged.
  int passes{2};
  /// An edge disagrees with the others when, after the robust optimisation, its residual along
  /// one of its constrained directions (information L) exceeds this over sqrt(L) [scale units];
  /// it is left out. 3.5: three times the bound sqrt(min_information) / 6 = 1.18 that the
  /// calibration of the information keeps for a correct registration. The same value scales the
  /// Cauchy weights of the robust optimisation.
  double max_edge_residual{3.5};
  /// Throws UsageError naming the bad option.
  void Validate() const;
};

/// How one frame ended.
enum class GraphFrameStatus {
  kMapFrame,    ///< Frame 0: held at its initial pose, it defines the map frame.
  kRegistered,  ///< Placed by the graph, linked to the map frame through its edges.
  kRejected,    ///< No registration to or from it was accepted: kept at its initial pose.
  kIsolated,    ///< Linked only to frames not linked to the map frame (and with no prior).
};

/// One frame of RegisterFramesAsGraph.
struct GraphFrame {
  /// The estimated pose; the initial pose of a rejected or isolated frame.
  Eigen::Isometry3d X_W_C{Eigen::Isometry3d::Identity()};
  GraphFrameStatus status{GraphFrameStatus::kRejected};
  bool keyframe{false};
  int edges{0};           ///< Accepted edges to and from the frame in the last pass.
  int edges_left_out{0};  ///< Registrations to and from it rejected or found inconsistent.
  /// Why a frame was rejected or isolated (one sentence), empty otherwise.
  std::string reason;
};

/// The result of RegisterFramesAsGraph.
struct GraphRegistrationResult {
  std::vector<GraphFrame> frames;
  int keyframes{0};
  int registered{0}, rejected{0}, isolated{0};  ///< Frames by status (frame 0 is none of them).
  /// Edges of the last pass: accepted, rejected by the registration's verdict, left out as
  /// inconsistent after the optimisation.
  int edges{0}, edges_rejected{0}, edges_inconsistent{0};
  PoseGraphResult solution;  ///< The last optimisation.
  /// The edges of the last optimisation (the consistent ones): `from` is the keyframe
  /// registered to, `to` the frame registered.
  std::vector<PoseGraphEdge> graph_edges;
};

/// Registers frames `points_C` (each in its camera frame [m]) with initial poses `initial`:
/// keyframes chosen in order, every frame registered to the earlier keyframes it overlaps, and
/// the poses optimised in a pose graph anchored at frame 0 (GraphRegistrationOptions): least
/// squares, then with Cauchy-weighed edges, then without the edges that still disagree. Each
/// edge's information is kept only in the directions its registration constrains (eigenvalue at
/// least min_information); the others it does not measure. A frame with a prior covariance
/// (`prior_covariances[k]`: over x, y, z and the rotation about the world's x, y, z [m^2, rad^2],
/// ROS PoseWithCovariance order, the perturbation on the left) gets a prior at its initial pose;
/// `prior_covariances` is empty or has one entry per frame. A direction no edge or prior
/// constrains keeps the initial pose. Throws InputError for mismatched sizes or a bad
/// covariance (naming the frame), UsageError for bad options.
GraphRegistrationResult RegisterFramesAsGraph(
    const std::vector<std::vector<Eigen::Vector3d>>& points_C,
    const std::vector<Eigen::Isometry3d>& initial,
    const std::vector<std::optional<PoseMatrix6>>& prior_covariances,
    const GraphRegistrationOptions& options = {});

/// The information of `r` (RegistrationResult::information_matrix, in the scaled units of
/// `options`) restricted to the directions it constrains (eigenvalue >= min_information), in
/// rad and m: the information of a PoseGraphEdge.
PoseMatrix6 EdgeInformation(const RegistrationResult& r, const RegistrationOptions& options);

}  // namespace foothold
