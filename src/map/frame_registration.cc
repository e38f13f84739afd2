#include "foothold/map/frame_registration.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <unordered_set>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "foothold/core/error.h"

namespace foothold {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double RadToDegLocal(double r) { return r * 180.0 / std::numbers::pi; }

void Require(bool ok, const char* option, double value, const char* what) {
  if (ok) return;
  std::ostringstream out;
  out << "registration option " << option << " must be " << what << ", got " << value;
  throw UsageError(out.str());
}

// A static 3-d tree over points (median splits), for nearest-neighbour queries.
class KdTree {
 public:
  explicit KdTree(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
    index_.resize(points_.size());
    for (std::size_t k = 0; k < index_.size(); ++k) index_[k] = static_cast<int>(k);
    Build(0, static_cast<int>(index_.size()), 0);
  }

  // Indices of the points within `radius` of p.
  void Radius(const Eigen::Vector3d& p, double radius, std::vector<int>* out) const {
    out->clear();
    RadiusSearch(0, static_cast<int>(index_.size()), 0, p, radius * radius, out);
  }

  // Index of the nearest point within `radius` of p, or -1.
  int Nearest(const Eigen::Vector3d& p, double radius) const {
    int best = -1;
    double best_d2 = radius * radius;
    Search(0, static_cast<int>(index_.size()), 0, p, &best, &best_d2);
    return best;
  }

 private:
  void Build(int lo, int hi, int axis) {
    if (hi - lo <= 1) return;
    const int mid = (lo + hi) / 2;
    std::nth_element(index_.begin() + lo, index_.begin() + mid, index_.begin() + hi,
                     [&](int a, int b) { return points_[a][axis] < points_[b][axis]; });
    Build(lo, mid, (axis + 1) % 3);
    Build(mid + 1, hi, (axis + 1) % 3);
  }

  void Search(int lo, int hi, int axis, const Eigen::Vector3d& p, int* best,
              double* best_d2) const {
    if (hi <= lo) return;
    const int mid = (lo + hi) / 2;
    const Eigen::Vector3d& q = points_[index_[mid]];
    const double d2 = (q - p).squaredNorm();
    if (d2 < *best_d2) {
      *best_d2 = d2;
      *best = index_[mid];
    }
    const double diff = p[axis] - q[axis];
    const int next = (axis + 1) % 3;
    if (diff < 0.0) {
      Search(lo, mid, next, p, best, best_d2);
      if (diff * diff < *best_d2) Search(mid + 1, hi, next, p, best, best_d2);
    } else {
      Search(mid + 1, hi, next, p, best, best_d2);
      if (diff * diff < *best_d2) Search(lo, mid, next, p, best, best_d2);
    }
  }

  void RadiusSearch(int lo, int hi, int axis, const Eigen::Vector3d& p, double r2,
                    std::vector<int>* out) const {
    if (hi <= lo) return;
    const int mid = (lo + hi) / 2;
    const Eigen::Vector3d& q = points_[index_[mid]];
    if ((q - p).squaredNorm() <= r2) out->push_back(index_[mid]);
    const double diff = p[axis] - q[axis];
    const int next = (axis + 1) % 3;
    if (diff < 0.0 || diff * diff <= r2) RadiusSearch(lo, mid, next, p, r2, out);
    if (diff >= 0.0 || diff * diff <= r2) RadiusSearch(mid + 1, hi, next, p, r2, out);
  }

  std::vector<Eigen::Vector3d> points_;
  std::vector<int> index_;
};

}  // namespace

void RegistrationOptions::Validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(positive(voxel_m) && voxel_m <= 1.0, "voxel_m", voxel_m, "in (0, 1] m");
  Require(positive(normal_radius_m) && normal_radius_m <= 10.0 * voxel_m, "normal_radius_m",
          normal_radius_m, "in (0, 10 voxel_m] m");
  Require(positive(max_correspondence_m) && max_correspondence_m <= 2.0, "max_correspondence_m",
          max_correspondence_m, "in (0, 2] m");
  Require(positive(tukey_floor_m), "tukey_floor_m", tukey_floor_m, "> 0");
  Require(max_source_points >= 6, "max_source_points", max_source_points, "at least 6");
  Require(max_iterations >= 1 && max_iterations <= 1000, "max_iterations", max_iterations,
          "in [1, 1000]");
  Require(positive(converged_translation_m), "converged_translation_m", converged_translation_m,
          "> 0");
  Require(positive(converged_rotation_deg), "converged_rotation_deg", converged_rotation_deg,
          "> 0");
  Require(min_overlap >= 0.0 && min_overlap <= 1.0, "min_overlap", min_overlap, "in [0, 1]");
  Require(positive(max_rmse_m), "max_rmse_m", max_rmse_m, "> 0");
  Require(positive(max_correction_m), "max_correction_m", max_correction_m, "> 0");
  Require(positive(max_correction_deg), "max_correction_deg", max_correction_deg, "> 0");
  Require(positive(scale_m), "scale_m", scale_m, "> 0");
  Require(positive(scale_deg), "scale_deg", scale_deg, "> 0");
  Require(iterations_per_width >= 1, "iterations_per_width", iterations_per_width, "at least 1");
  Require(max_surface_variation > 0.0 && max_surface_variation <= 1.0 / 3.0,
          "max_surface_variation", max_surface_variation, "in (0, 1/3]");
  Require(positive(min_information), "min_information", min_information, "> 0");
  Require(positive(residual_sigma_m), "residual_sigma_m", residual_sigma_m, "> 0");
}

namespace {

std::int64_t VoxelKey(const Eigen::Vector3d& p, double voxel) {
  constexpr std::int64_t kOffset = 1 << 20;  // 21 bits per axis: +-1e6 voxels
  const Eigen::Vector3d c = (p / voxel).array().floor();
  return ((static_cast<std::int64_t>(c.x()) + kOffset) << 42) |
         ((static_cast<std::int64_t>(c.y()) + kOffset) << 21) |
         (static_cast<std::int64_t>(c.z()) + kOffset);
}

}  // namespace

struct RegistrationTarget::Index {
  std::vector<Eigen::Vector3d> points;   // voxel means with a normal
  std::vector<Eigen::Vector3d> normals;  // unit normals
  std::unique_ptr<KdTree> tree;          // over `points`
};

RegistrationTarget::RegistrationTarget(const RegistrationOptions& options) : options_(options) {
  options_.Validate();
}
RegistrationTarget::~RegistrationTarget() = default;
RegistrationTarget::RegistrationTarget(RegistrationTarget&&) noexcept = default;
RegistrationTarget& RegistrationTarget::operator=(RegistrationTarget&&) noexcept = default;

void RegistrationTarget::Add(const std::vector<Eigen::Vector3d>& points_W) {
  // 1e4 m from the origin keeps the voxel index inside its 21 bits at 1 cm voxels and up.
  for (const Eigen::Vector3d& p : points_W) {
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e4) {
      ++skipped_;
      continue;
    }
    const std::int64_t key = VoxelKey(p, options_.voxel_m);
    Voxel& v = voxels_[key];
    if (v.count == 0 || !v.dirty) dirty_.push_back(key);
    v.sum += p;
    ++v.count;
    v.dirty = true;
  }
  if (!dirty_.empty()) index_.reset();
}

namespace {

// The keys of the (2 reach + 1)^3 voxels around (and including) `key`.
std::vector<std::int64_t> Block(std::int64_t key, int reach) {
  constexpr std::int64_t kY = std::int64_t{1} << 21, kX = std::int64_t{1} << 42;
  std::vector<std::int64_t> out;
  out.reserve(static_cast<std::size_t>((2 * reach + 1) * (2 * reach + 1) * (2 * reach + 1)));
  for (int dx = -reach; dx <= reach; ++dx) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dz = -reach; dz <= reach; ++dz) out.push_back(key + dx * kX + dy * kY + dz);
    }
  }
  return out;
}

}  // namespace

// Voxels a normal_radius_m disc around a voxel mean can reach, in voxels each way: two means
// within r of each other have keys at most floor(r / voxel) + 1 <= ceil(r / voxel) + 1 apart;
// ceil suffices unless r is a whole number of voxels.
int NormalReach(const RegistrationOptions& o) {
  return static_cast<int>(std::floor(o.normal_radius_m / o.voxel_m)) + 1;
}

void RegistrationTarget::UpdateNormal(std::int64_t key, Voxel& v) const {
  // PCA of the voxel means within normal_radius_m of the voxel's mean.
  const Eigen::Vector3d centre = v.sum / v.count;
  const double r2 = options_.normal_radius_m * options_.normal_radius_m;
  std::vector<Eigen::Vector3d>& means = scratch_;
  means.clear();
  for (const std::int64_t k : Block(key, NormalReach(options_))) {
    const auto it = voxels_.find(k);
    if (it == voxels_.end()) continue;
    const Eigen::Vector3d m = it->second.sum / it->second.count;
    if ((m - centre).squaredNorm() <= r2) means.push_back(m);
  }
  v.has_normal = false;
  if (means.size() < 3) return;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& m : means) mean += m;
  mean /= static_cast<double>(means.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& m : means) scatter += (m - mean) * (m - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d l = eig.eigenvalues();
  if (!(l(1) > 1e-9 * std::max(l(2), 1e-12))) return;          // collinear or one spot
  if (l(0) > options_.max_surface_variation * l.sum()) return;  // an edge, a corner, a streak
  v.normal = eig.eigenvectors().col(0);
  v.has_normal = true;
}

void RegistrationTarget::Prepare() const {
  // 1. The normals of the voxels whose block holds a voxel changed since the last Prepare.
  std::unordered_set<std::int64_t> affected;
  for (const std::int64_t key : dirty_) {
    for (const std::int64_t k : Block(key, NormalReach(options_))) {
      if (voxels_.count(k) != 0) affected.insert(k);
    }
  }
  for (const std::int64_t key : affected) UpdateNormal(key, voxels_.at(key));
  for (const std::int64_t key : dirty_) voxels_.at(key).dirty = false;
  dirty_.clear();
  // 2. The voxel means with a normal, in key order (hash order differs between platforms), and
  //    a tree over them.
  std::vector<std::int64_t> keys;
  keys.reserve(voxels_.size());
  for (const auto& [key, v] : voxels_) {
    if (v.has_normal) keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());
  auto index = std::make_unique<Index>();
  index->points.reserve(keys.size());
  index->normals.reserve(keys.size());
  for (const std::int64_t key : keys) {
    const Voxel& v = voxels_.at(key);
    index->points.push_back(v.sum / v.count);
    index->normals.push_back(v.normal);
  }
  index->tree = std::make_unique<KdTree>(index->points);
  index_ = std::move(index);
}

bool RegistrationTarget::Nearest(const Eigen::Vector3d& p_W, double max_distance_m,
                                 Eigen::Vector3d* q_W, Eigen::Vector3d* n_W) const {
  if (!index_) Prepare();
  const int k = index_->tree->Nearest(p_W, max_distance_m);
  if (k < 0) return false;
  *q_W = index_->points[static_cast<std::size_t>(k)];
  *n_W = index_->normals[static_cast<std::size_t>(k)];
  return true;
}

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Every k-th finite point of the frame, so that at most max_points remain.
std::vector<Eigen::Vector3d> SampleSource(const std::vector<Eigen::Vector3d>& points_C,
                                          int max_points) {
  std::size_t finite = 0;
  for (const Eigen::Vector3d& p : points_C) finite += p.allFinite() ? 1 : 0;
  const auto cap = static_cast<std::size_t>(max_points);
  const std::size_t stride = std::max<std::size_t>(1, (finite + cap - 1) / cap);
  std::vector<Eigen::Vector3d> source;
  std::size_t seen = 0;
  for (const Eigen::Vector3d& p : points_C) {
    if (!p.allFinite()) continue;
    if (seen++ % stride == 0) source.push_back(p);
  }
  return source;
}

// The Tukey-weighted normal equations of the point-to-plane residuals n . (X p - q) at the pose
// (R, t), in the scaled units S (rotation about the camera centre / scale_deg, translation /
// scale_m), and the inliers (|r| below the kernel) with their squared residuals.
struct NormalEquations {
  Matrix6d H{Matrix6d::Zero()};
  Vector6d g{Vector6d::Zero()};
  int inliers{0};
  double squared{0.0};
};

NormalEquations Linearise(const RegistrationTarget& target,
                          const std::vector<Eigen::Vector3d>& source, const Eigen::Matrix3d& R,
                          const Eigen::Vector3d& t, double kernel, const Vector6d& scale,
                          double max_distance) {
  NormalEquations out;
  for (const Eigen::Vector3d& p_C : source) {
    const Eigen::Vector3d p = R * p_C + t;
    Eigen::Vector3d q, n;
    if (!target.Nearest(p, max_distance, &q, &n)) continue;
    const double r = n.dot(p - q);
    if (std::abs(r) >= kernel) continue;
    const double u = 1.0 - (r / kernel) * (r / kernel);
    const double w = u * u;  // Tukey's biweight
    Vector6d J;
    J << (p - t).cross(n), n;  // d r / d(omega, dt) for p -> exp(omega)(p - t) + t + dt
    J = J.cwiseProduct(scale);
    out.H += w * J * J.transpose();
    out.g += w * r * J;
    ++out.inliers;
    out.squared += r * r;
  }
  return out;
}

// The Gauss-Newton step restricted to the directions the data constrains: the eigenvectors of
// the information H / sigma^2 with eigenvalue at least min_information. In scaled units.
Vector6d ConstrainedStep(const NormalEquations& eq, const RegistrationOptions& options) {
  const double weight = 1.0 / (options.residual_sigma_m * options.residual_sigma_m);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(weight * eq.H);
  Vector6d step = Vector6d::Zero();
  for (int k = 0; k < 6; ++k) {
    const double l = eig.eigenvalues()(k);
    if (!(l >= options.min_information)) continue;
    const Vector6d v = eig.eigenvectors().col(k);
    step -= v * (v.dot(weight * eq.g) / l);
  }
  return step;
}

// The rotation of the rotation vector w (Rodrigues).
Eigen::Matrix3d Rotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Iterates ConstrainedStep from (R, t), the kernel halving from max_correspondence_m to
// tukey_floor_m each time the step converges at the current width (coarse to fine: a wide
// kernel first lets far-off surfaces pull, a narrow one last keeps outliers out).
void Iterate(const RegistrationTarget& target, const std::vector<Eigen::Vector3d>& source,
             const RegistrationOptions& options, const Vector6d& scale, Eigen::Matrix3d* R,
             Eigen::Vector3d* t, RegistrationResult* out) {
  double kernel = options.max_correspondence_m;
  int at_width = 0;
  while (out->iterations < options.max_iterations) {
    const NormalEquations eq =
        Linearise(target, source, *R, *t, kernel, scale, options.max_correspondence_m);
    const Vector6d step = scale.cwiseProduct(ConstrainedStep(eq, options));
    ++out->iterations;
    ++at_width;
    if (!step.allFinite()) return;
    *R = Rotation(step.head<3>()) * *R;
    *t += step.tail<3>();
    const bool small = step.tail<3>().norm() < options.converged_translation_m &&
                       RadToDegLocal(step.head<3>().norm()) < options.converged_rotation_deg;
    if (!small && at_width < options.iterations_per_width) continue;
    if (kernel <= options.tukey_floor_m) {
      out->converged = small;
      return;
    }
    kernel = std::max(options.tukey_floor_m, 0.5 * kernel);
    at_width = 0;
  }
}

// The verdict at the solution: overlap and residual of the inliers within tukey_floor_m, the
// directions constrained, and the reason to reject (empty to accept).
void Judge(const RegistrationTarget& target, const std::vector<Eigen::Vector3d>& source,
           const RegistrationOptions& options, const Vector6d& scale,
           const Eigen::Isometry3d& initial, const Eigen::Isometry3d& X,
           RegistrationResult* out) {
  const NormalEquations eq = Linearise(target, source, X.linear(), X.translation(),
                                       options.tukey_floor_m, scale, options.max_correspondence_m);
  out->overlap = static_cast<double>(eq.inliers) / static_cast<double>(source.size());
  out->rmse_m = eq.inliers > 0 ? std::sqrt(eq.squared / eq.inliers) : kInf;
  const double weight = 1.0 / (options.residual_sigma_m * options.residual_sigma_m);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(weight * eq.H);
  out->information = eig.eigenvalues();
  for (int k = 0; k < 6; ++k) {
    if (!(eig.eigenvalues()(k) >= options.min_information)) {
      out->free_axes.push_back(eig.eigenvectors().col(k));
    }
  }
  out->free_directions = static_cast<int>(out->free_axes.size());
  const double moved_m = (X.translation() - initial.translation()).norm();
  const double moved_deg =
      RadToDegLocal(Eigen::AngleAxisd(initial.linear().transpose() * X.linear()).angle());
  std::ostringstream why;
  if (!X.matrix().allFinite()) {
    why << "the solution is not finite";
  } else if (moved_m > options.max_correction_m || moved_deg > options.max_correction_deg) {
    why << "diverged: moved " << moved_m << " m and " << moved_deg
        << " deg from the initial guess (limits " << options.max_correction_m << " m, "
        << options.max_correction_deg << " deg)";
  } else if (out->overlap < options.min_overlap) {
    why << "too little overlap with the map: " << eq.inliers << " of " << source.size()
        << " points (" << 100.0 * out->overlap << " %) lie within " << options.tukey_floor_m
        << " m of it, at least " << 100.0 * options.min_overlap << " % are needed";
  } else if (out->rmse_m > options.max_rmse_m) {
    why << "the residual stays " << out->rmse_m << " m RMS (limit " << options.max_rmse_m
        << " m)";
  } else if (out->free_directions == 6) {
    why << "the frame constrains no direction of the pose";
  }
  out->reason = why.str();
  out->accepted = out->reason.empty();
}

}  // namespace

RegistrationResult RegisterFrame(const RegistrationTarget& target,
                                 const std::vector<Eigen::Vector3d>& points_C,
                                 const Eigen::Isometry3d& X_W_C_initial,
                                 const RegistrationOptions& options) {
  options.Validate();
  RegistrationResult out;
  out.X_W_C = X_W_C_initial;
  const std::vector<Eigen::Vector3d> source = SampleSource(points_C, options.max_source_points);
  out.source_points = static_cast<int>(source.size());
  if (source.size() < 6) {
    out.reason = "the frame has fewer than 6 finite points";
    return out;
  }
  if (target.size() == 0) {
    out.reason = "the map holds no points to register to";
    return out;
  }
  Vector6d scale;
  scale << Eigen::Vector3d::Constant(options.scale_deg * std::numbers::pi / 180.0),
      Eigen::Vector3d::Constant(options.scale_m);
  Eigen::Matrix3d R = X_W_C_initial.linear();
  Eigen::Vector3d t = X_W_C_initial.translation();
  Iterate(target, source, options, scale, &R, &t, &out);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = t;
  Judge(target, source, options, scale, X_W_C_initial, X, &out);
  if (out.accepted) out.X_W_C = X;
  return out;
}

FrameRegistrar::FrameRegistrar(const RegistrationOptions& options)
    : options_(options), target_(options) {}

RegistrationResult FrameRegistrar::Add(const std::vector<Eigen::Vector3d>& points_C,
                                       const Eigen::Isometry3d& X_W_C_initial) {
  RegistrationResult r;
  if (accepted_ == 0) {
    r.X_W_C = X_W_C_initial;
    r.accepted = true;
    r.converged = true;
    r.source_points = static_cast<int>(points_C.size());
  } else {
    r = RegisterFrame(target_, points_C, X_W_C_initial, options_);
  }
  if (!r.accepted) {
    ++rejected_;
    return r;
  }
  ++accepted_;
  std::vector<Eigen::Vector3d> points_W;
  points_W.reserve(points_C.size());
  for (const Eigen::Vector3d& p : points_C) points_W.push_back(r.X_W_C * p);
  target_.Add(points_W);
  return r;
}

}  // namespace foothold
