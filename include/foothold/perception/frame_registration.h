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
#include <vector>

namespace foothold {

/// Parameters of the registration. Not from the paper (ours, docs/LOCALISATION.md, which also
/// gives the measurements behind the defaults).
struct RegistrationOptions {
  /// Side of the target's voxels [m]: one representative point (the mean) per voxel. 2 cm, twice
  /// the map's 1 cm cells: the target keeps the surfaces' shape while a frame's 25,000 points
  /// reduce to a few thousand voxels.
  double voxel_m{0.02};
  /// Radius of the neighbourhood of a target point's normal (PCA of the voxel means within it)
  /// [m]: 5 cm, the paper's larger feature radius (Section 3.2). At most 10 voxels.
  double normal_radius_m{0.05};
  /// A target point whose neighbourhood is not a plane is left out: surface variation (smallest
  /// PCA eigenvalue over their sum) above this. 0.04: a plane under the camera's noise measures
  /// about 0.01, a neighbourhood across a riser's edge 0.05 and more. Edges, corners and the
  /// streaks of mixed pixels along them look different from every viewpoint and bias the pose.
  double max_surface_variation{0.04};
  /// A source point's nearest target point farther than this is no correspondence [m]: 0.15 m,
  /// about twice the initial error the registration is meant to recover (5 cm, 3 deg at 2 m).
  double max_correspondence_m{0.15};
  /// Tukey kernel width on the point-to-plane residual [m]: residuals beyond it weigh 0. Starts at
  /// max_correspondence_m and halves each time the solution converges at the current width, down
  /// to this floor: 2 cm, five times the camera's range noise at 2 m (4 mm, docs/SIMULATION.md).
  double tukey_floor_m{0.02};
  /// Source points used: every k-th so that at most this many remain.
  int max_source_points{4000};
  /// While the kernel is at its widest (max_correspondence_m), the steps use every k-th source
  /// point only, each residual's information taken k times: those steps bring the frame near
  /// the map from the initial guess, where the narrower kernels use every point. 3: the
  /// registration's errors are those of every point throughout (1), within the spread of the
  /// initial guesses (docs/LOCALISATION.md), at about a third of the cost of those steps.
  int coarse_stride{3};
  /// Iteration cap in all and per kernel width, and the step below which the solution has
  /// converged: translation [m] and rotation [deg].
  int max_iterations{80};
  int iterations_per_width{15};
  double converged_translation_m{1e-4};
  double converged_rotation_deg{1e-3};
  /// Verdict: the frame is rejected when fewer than this fraction of its source points has an
  /// inlier correspondence at the end (too little overlap with the map) ...
  double min_overlap{0.3};
  /// ... when the inliers' RMS point-to-plane residual exceeds this [m] ...
  double max_rmse_m{0.01};
  /// ... when the solution moved more than this from the initial guess [m] / [deg] (diverged) ...
  double max_correction_m{0.30};
  double max_correction_deg{15.0};
  /// ... or when it constrains no direction of the pose (below).
  ///
  /// The units that weigh a rotation against a translation: 5 cm and 3 deg, the initial error
  /// the registration is meant to recover. The information, its eigenvectors and free_axes are
  /// in these units.
  double scale_m{0.05};
  double scale_deg{3.0};
  /// The effective standard deviation of one point-to-plane residual [m]. Measured, not the
  /// camera's 4 mm: neighbouring residuals share their errors (the target's voxel means, the
  /// normals' discs), and with 5 mm the information overstates what a frame fixes about 12
  /// times. With 6 cm, a frame's error along a direction with information L is at most
  /// about 1 / sqrt(L) scale units on the step and training scenes (measured: 0.86 to 1.10 over
  /// 150 to 190 directions of 26 and 20 frames each).
  double residual_sigma_m{0.06};
  /// A direction of the pose (an eigenvector of the information) is constrained by the frame when
  /// its eigenvalue reaches this: 50, so that 1.18 / sqrt(50) = 1/6 of the scale (8 mm, 0.5 deg)
  /// bounds its error (the test InformationBoundsTheErrorOnStepAndBlocks keeps the measured
  /// constant below 1.18).
  /// The solution moves only in constrained directions; the others keep the initial guess (a
  /// floor fixes the height and the two tilts only; a long riser adds the position across it and
  /// the yaw, never the position along it).
  double min_information{50.0};

  /// Throws UsageError naming the bad option.
  void Validate() const;
};

struct RegistrationResult;

/// The map so far as the registration sees it: voxel means of the registered points with a
/// normal each (PCA of the means within normal_radius_m), kept in bricks of 4^3 voxels. A
/// voxel's normal is computed when a query first needs it (the voxel is nearer than the answer)
/// and again only after an Add changed a voxel within reach of it, so that every normal is the
/// one a recomputation from the current means gives. Queries fill that cache: one target is not
/// to be queried from two threads at once.
class RegistrationTarget {
 public:
  explicit RegistrationTarget(const RegistrationOptions& options = {});
  ~RegistrationTarget();
  /// A copy holds the same voxels and normals.
  RegistrationTarget(const RegistrationTarget& other);
  RegistrationTarget& operator=(const RegistrationTarget& other);
  RegistrationTarget(RegistrationTarget&&) noexcept;
  RegistrationTarget& operator=(RegistrationTarget&&) noexcept;
  /// Adds points in the world frame (e.g. a registered frame); non-finite points and points
  /// farther than 1e4 m from the origin (or than 2^20 - 64 voxels) are skipped and counted
  /// (skipped()).
  void Add(const std::vector<Eigen::Vector3d>& points_W);
  /// Number of voxels.
  std::size_t size() const;
  /// Points Add skipped.
  std::size_t skipped() const { return skipped_; }
  /// A voxel mean whose neighbourhood is a plane, and that plane's unit normal.
  struct Plane {
    Eigen::Vector3d mean_W;
    Eigen::Vector3d normal_W;
  };
  /// Every voxel mean with a normal (the points Nearest answers from), in no particular order;
  /// computes the normals not computed yet.
  std::vector<Plane> Planes() const;
  /// The nearest voxel mean with a normal to `p_W` within max_distance_m, and its unit normal;
  /// false when there is none. A query is answered from the 27 voxels around `p_W` when they
  /// decide it (the nearest mean among them is nearer than any voxel outside them can be), else
  /// from the bricks the sphere of the distance to the best mean so far reaches (every brick
  /// when the sphere holds more bricks than the map); the voxels are examined nearest first, so
  /// that only the normals of those nearer than the answer are computed. Exact: the nearest of
  /// all the means with a normal, ties aside.
  bool Nearest(const Eigen::Vector3d& p_W, double max_distance_m, Eigen::Vector3d* q_W,
               Eigen::Vector3d* n_W) const;

 private:
  struct Voxels;        // the voxels: sums, counts, means and normals, found through bricks
  class SourceQueries;  // the queries of one registration (RegisterFrame)
  friend RegistrationResult RegisterFrame(const RegistrationTarget& target,
                                          const std::vector<Eigen::Vector3d>& points_C,
                                          const Eigen::Isometry3d& X_W_C_initial,
                                          const RegistrationOptions& options);
  RegistrationOptions options_;
  std::unique_ptr<Voxels> voxels_;  // its normals are a cache, filled by the queries (const)
  std::size_t skipped_{0};
};

/// How one frame's registration ended.
struct RegistrationResult {
  /// The estimated camera pose; a rejected frame's is the initial guess.
  Eigen::Isometry3d X_W_C{Eigen::Isometry3d::Identity()};
  bool accepted{false};
  /// Why it was rejected (one sentence), empty when accepted.
  std::string reason;
  int iterations{0};
  bool converged{false};  ///< The last step fell below the convergence thresholds.
  double overlap{0.0};    ///< Fraction of the source points with an inlier correspondence.
  double rmse_m{0.0};     ///< RMS point-to-plane residual of the inliers [m].
  /// Eigenvalues of the information at the solution, ascending (RegistrationOptions units).
  Eigen::Matrix<double, 6, 1> information{Eigen::Matrix<double, 6, 1>::Zero()};
  /// The information itself at the solution (H / residual_sigma_m^2 in RegistrationOptions
  /// units, rotation first): `information` are its eigenvalues. A filter fuses the solution with
  /// it in the directions the frame constrains (docs/LOCALISATION.md, "The filter").
  Eigen::Matrix<double, 6, 6> information_matrix{Eigen::Matrix<double, 6, 6>::Zero()};
  /// Directions of the pose the frame left unconstrained (kept at the initial guess), 0 to 6, as
  /// unit 6-vectors in the scaled units (rotation vector about the camera centre / scale_deg in
  /// radians, translation / scale_m).
  int free_directions{0};
  std::vector<Eigen::Matrix<double, 6, 1>> free_axes;
  int source_points{0};  ///< Source points used.
};

/// Registers `points_C` (a frame in the camera frame C [m]) to `target` from the initial camera
/// pose X_W_C_initial: Gauss-Newton on the Tukey-weighted point-to-plane residuals
/// n . (X p - q) of each source point's nearest target point, the update applied on the left
/// (in W, the rotation about the camera centre) and only in the directions the frame constrains,
/// coarse to fine in the kernel width (every coarse_stride-th point at the widest); then the
/// verdict of RegistrationOptions. A source point's query starts from its last answer, and one
/// that moved less than that answer's lead over every other mean keeps it (exactly the answer a
/// new query gives). Queries fill the target's normals. Throws UsageError for bad options.
RegistrationResult RegisterFrame(const RegistrationTarget& target,
                                 const std::vector<Eigen::Vector3d>& points_C,
                                 const Eigen::Isometry3d& X_W_C_initial,
                                 const RegistrationOptions& options = {});

/// Registers a sequence of frames one at a time, each to the map of the frames accepted before it
/// (frame-to-map). The first frame defines the map frame: it is kept at its initial pose.
class FrameRegistrar {
 public:
  explicit FrameRegistrar(const RegistrationOptions& options = {});
  /// Registers `points_C` from `X_W_C_initial` (the first frame: accepted as it is) and, when
  /// accepted, adds its points at the estimated pose to the target. A rejected frame leaves the
  /// target unchanged.
  RegistrationResult Add(const std::vector<Eigen::Vector3d>& points_C,
                         const Eigen::Isometry3d& X_W_C_initial);
  const RegistrationTarget& target() const { return target_; }
  int accepted() const { return accepted_; }
  int rejected() const { return rejected_; }

 private:
  RegistrationOptions options_;
  RegistrationTarget target_;
  int accepted_{0};
  int rejected_{0};
};

}  // namespace foothold
