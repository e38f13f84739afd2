#pragma once
/// @file
/// A pose graph of camera poses: nodes are the poses X_W_C of frames, edges the relative poses
/// measured between two frames (each only in the directions its registration constrains), and
/// optional priors on single poses. Solved by Levenberg-Marquardt on SO(3) x R^3 with a sparse
/// Cholesky factorisation (docs/LOCALISATION.md, "Many frames at once"). Node 0 is held at its
/// start: it defines the map frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace foothold {

/// A 6 x 6 matrix over a pose's perturbation.
using PoseMatrix6 = Eigen::Matrix<double, 6, 6>;

/// A relative pose measured between two nodes: the pose of node `to` in the frame of node `from`.
struct PoseGraphEdge {
  int from{0};
  int to{0};
  Eigen::Isometry3d X_from_to{Eigen::Isometry3d::Identity()};
  /// Information of the measurement [rad^-2, m^-2, rad^-1 m^-1], rotation first, over the
  /// perturbation (w, v) of X_from_to = (R, t) that gives (exp(w) R, t + v): w and v in the axes
  /// of `from`, the rotation about the origin of `to` (the form RegisterFrame reports, in its
  /// scaled units: EdgeInformation converts). Positive semi-definite; its null space is what the
  /// edge does not measure.
  PoseMatrix6 information{PoseMatrix6::Zero()};
};

/// A prior on one node's pose.
struct PosePrior {
  int node{0};
  Eigen::Isometry3d X_W_C{Eigen::Isometry3d::Identity()};
  /// Covariance [m^2, rad^2] over (x, y, z, rotation about the world's x, y, z) in this order
  /// (ROS PoseWithCovariance), the perturbation on the left: the pose (R, t) is (exp(w) R0,
  /// t0 + v) for the prior's (R0, t0), v and w in W. Symmetric positive definite.
  PoseMatrix6 covariance{PoseMatrix6::Identity()};
};

/// Parameters of the solver.
struct PoseGraphOptions {
  /// The units that weigh a rotation against a translation in the damping and the convergence
  /// test: 5 cm and 3 deg, as RegistrationOptions.
  double scale_m{0.05};
  double scale_deg{3.0};
  /// Iteration cap (accepted and refused steps together).
  int max_iterations{100};
  /// Converged when no node moves more than this in a step [scale units].
  double converged_step{1e-10};
  /// A node moves only in the eigen-directions of its own information (its edges' and its
  /// prior's, the other nodes held, in scale units, at each step) that reach this; the others
  /// keep the start. 50, RegistrationOptions::min_information: what a frame must give a direction
  /// for the registration to move it. Edges that each fix a node's height and tilts only combine
  /// into small information on its yaw and position along the floor (their constrained
  /// directions are not exactly those of the floor), which would otherwise let those follow the
  /// noise.
  double min_information{50.0};
  /// Throws UsageError naming the bad option.
  void Validate() const;
};

/// The solution.
struct PoseGraphResult {
  std::vector<Eigen::Isometry3d> X_W_C;  ///< One pose per node; node 0 unchanged.
  int iterations{0};
  bool converged{false};
  double initial_cost{0.0};  ///< Sum of the squared weighted residuals at the start.
  double final_cost{0.0};    ///< ... and at the solution.
};

/// The weighted squared residual r^T information r of `edge` at the poses `X_W_C`, and r itself
/// (rotation first: log(R_from^T R_to R_measured^T), R_from^T (t_to - t_from) - t_measured).
double EdgeCost(const PoseGraphEdge& edge, const std::vector<Eigen::Isometry3d>& X_W_C,
                Eigen::Matrix<double, 6, 1>* residual = nullptr);

/// Minimises the sum of the edges' and priors' weighted squared residuals over the poses of nodes
/// 1 .. n-1 from `start` (node 0 is held: a prior on it has no effect), updating each pose on the
/// left in W (R <- exp(w) R, t <- t + v) by Levenberg-Marquardt steps, each node only in the
/// directions its own information constrains (PoseGraphOptions::min_information); the others
/// keep the start. Throws InputError naming the edge, the
/// prior or the node for a node index out of range, an edge from a node to itself, a
/// non-finite, asymmetric or indefinite information or covariance, or a start pose that is not
/// finite or not a rotation; UsageError for bad options.
PoseGraphResult SolvePoseGraph(const std::vector<Eigen::Isometry3d>& start,
                               const std::vector<PoseGraphEdge>& edges,
                               const std::vector<PosePrior>& priors,
                               const PoseGraphOptions& options = {});

}  // namespace foothold
