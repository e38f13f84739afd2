#pragma once
/// @file
/// Registering one camera frame to the map built so far (frame-to-map): point-to-plane ICP with
/// a robust (Tukey) kernel, from an initial guess of the camera pose, with a verdict that rejects
/// a frame which diverges, overlaps the map too little or leaves a direction of the pose
/// unconstrained (docs/LOCALISATION.md). Section 1 of the paper: "several frames from TOF camera
/// are captured and registered [4-6] to generate the complete point cloud of the terrain".

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace foothold {

/// Parameters of the registration. Not from the paper (ours, docs/LOCALISATION.md).
struct RegistrationOptions {
  /// Side of the target's voxels [m]: one representative point (the mean) per voxel. 2 cm, twice
  /// the map's 1 cm cells: the target keeps the surfaces' shape while a frame's 25,000 points
  /// reduce to a few thousand voxels.
  double voxel_m{0.02};
  /// Radius of the neighbourhood of a target point's normal (PCA of the voxel means within it)
  /// [m]: 5 cm, the paper's larger feature radius (Section 4.2).
  double normal_radius_m{0.05};
  /// A source point's nearest target point farther than this is no correspondence [m]: 0.15 m,
  /// about twice the initial error the registration is meant to recover (5 cm, 3 deg at 2 m).
  double max_correspondence_m{0.15};
  /// Tukey kernel width on the point-to-plane residual [m]: residuals beyond it weigh 0. Starts at
  /// max_correspondence_m and shrinks by half each iteration to this floor: 2 cm, five times the
  /// camera's range noise at 2 m (4 mm, docs/SIMULATION.md).
  double tukey_floor_m{0.02};
  /// Source points used: every k-th so that at most this many remain (ours: 4,000 points fix six
  /// numbers to well below a millimetre on planar surfaces).
  int max_source_points{4000};
  /// Iteration cap, and the step below which the solution is converged: translation [m] and
  /// rotation [deg].
  int max_iterations{40};
  double converged_translation_m{1e-5};
  double converged_rotation_deg{1e-4};
  /// Verdict: the frame is rejected when fewer than this fraction of its source points has an
  /// inlier correspondence at the end (too little overlap with the map) ...
  double min_overlap{0.3};
  /// ... when the inliers' RMS point-to-plane residual exceeds this [m] ...
  double max_rmse_m{0.01};
  /// ... when the solution moved more than this from the initial guess [m] / [deg] (diverged) ...
  double max_correction_m{0.30};
  double max_correction_deg{15.0};
  /// The initial guess's uncertainty (1 sigma per axis), a prior on the solution: translation [m]
  /// and rotation [deg]. 5 cm and 3 deg, the initial error the registration is meant to recover.
  /// Directions the scene does not constrain stay at the initial guess.
  double prior_sigma_m{0.05};
  double prior_sigma_deg{3.0};
  /// Standard deviation of one point-to-plane residual [m], which weighs the data against the
  /// prior: 5 mm, the camera's range noise at 2 m (4 mm, docs/SIMULATION.md) and the target's
  /// voxel means. Neighbouring points' errors are correlated, so the data is trusted less than
  /// this suggests; min_information covers that.
  double residual_sigma_m{0.005};
  /// A direction of the pose (an eigenvector of the data's information relative to the prior's)
  /// is constrained by the scene when its eigenvalue reaches this: the data then shrinks the
  /// prior's sigma at least sqrt(100) = 10 times in it (a floor and a long riser fix neither the
  /// position along the riser nor the rotation about the floor's normal). A frame that
  /// constrains no direction is rejected.
  double min_information{100.0};

  /// Throws UsageError naming the bad option.
  void Validate() const;
};

/// The map so far as the registration sees it: voxel means of the registered points with a
/// normal each (PCA of the means within normal_radius_m), and a 3-d tree over them.
class RegistrationTarget {
 public:
  explicit RegistrationTarget(const RegistrationOptions& options = {});
  ~RegistrationTarget();
  RegistrationTarget(RegistrationTarget&&) noexcept;
  RegistrationTarget& operator=(RegistrationTarget&&) noexcept;
  /// Adds points in the world frame (e.g. a registered frame); non-finite points and points
  /// farther than 1e4 m from the origin are skipped and counted (skipped()).
  void Add(const std::vector<Eigen::Vector3d>& points_W);
  /// Number of voxels.
  std::size_t size() const { return voxels_.size(); }
  /// Points Add skipped.
  std::size_t skipped() const { return skipped_; }
  /// The nearest voxel mean with a normal to `p_W` within max_distance_m, and its unit normal;
  /// false when there is none. The normals and the tree are rebuilt on the first query after an
  /// Add.
  bool Nearest(const Eigen::Vector3d& p_W, double max_distance_m, Eigen::Vector3d* q_W,
               Eigen::Vector3d* n_W) const;

 private:
  struct Index;
  struct Voxel {
    Eigen::Vector3d sum{Eigen::Vector3d::Zero()};
    int count{0};
  };
  void Prepare() const;
  RegistrationOptions options_;
  std::unordered_map<std::int64_t, Voxel> voxels_;
  std::size_t skipped_{0};
  mutable std::unique_ptr<Index> index_;  // null until prepared, reset by Add
};

/// How one frame's registration ended.
struct RegistrationResult {
  Eigen::Isometry3d X_W_C{Eigen::Isometry3d::Identity()};  ///< The estimated camera pose.
  bool accepted{false};
  /// Why it was rejected (one sentence), empty when accepted.
  std::string reason;
  int iterations{0};
  bool converged{false};       ///< The step fell below the convergence thresholds.
  double overlap{0.0};         ///< Fraction of the source points with an inlier correspondence.
  double rmse_m{0.0};          ///< RMS point-to-plane residual of the inliers [m].
  /// Smallest / largest eigenvalue of the data's information in the prior's units.
  double conditioning{0.0};
  /// Directions of the pose the scene left unconstrained (near the initial guess), 0 to 6.
  int free_directions{0};
  /// Those directions as unit 6-vectors in the prior's units (rotation vector about the camera
  /// centre / prior_sigma_deg, translation / prior_sigma_m).
  std::vector<Eigen::Matrix<double, 6, 1>> free_axes;
  int source_points{0};        ///< Source points used.
};

/// Registers `points_C` (a frame in the camera frame C [m]) to `target` from the initial camera
/// pose X_W_C_initial: Gauss-Newton on the Tukey-weighted point-to-plane residuals
/// n . (X p - q) of each source point's nearest target point, the update applied on the left
/// (in W, the rotation about the camera centre), until the step converges or max_iterations;
/// directions the scene does not constrain keep the initial guess (free_directions); then the
/// verdict of RegistrationOptions. A rejected frame's X_W_C is the initial guess. Throws UsageError for bad options.
RegistrationResult RegisterFrame(const RegistrationTarget& target,
                                 const std::vector<Eigen::Vector3d>& points_C,
                                 const Eigen::Isometry3d& X_W_C_initial,
                                 const RegistrationOptions& options = {});

}  // namespace foothold
