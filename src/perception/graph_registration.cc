#include "foothold/perception/graph_registration.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <unordered_set>
#include <utility>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/base/option_check.h"

namespace foothold {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Poses = std::vector<Eigen::Isometry3d>;

// ---------------------------------------------------------------- footprints

// Voxel keys: 21 bits per axis, the voxel index plus 2^20; points farther out have no key.
constexpr std::int64_t kKeyOffset = std::int64_t{1} << 20;

std::optional<std::int64_t> VoxelKey(const Eigen::Vector3d& p, double voxel) {
  const Eigen::Vector3d c = (p / voxel).array().floor();
  if (!c.allFinite() || c.cwiseAbs().maxCoeff() >= static_cast<double>(kKeyOffset - 2)) {
    return std::nullopt;
  }
  const auto field = [](double v) { return static_cast<std::int64_t>(v) + kKeyOffset; };
  return (field(c.x()) << 42) | (field(c.y()) << 21) | field(c.z());
}

using Footprint = std::unordered_set<std::int64_t>;

// The voxels the points `sample_C` occupy at pose X, grown by one voxel each way.
Footprint GrownFootprint(const std::vector<Eigen::Vector3d>& sample_C, const Eigen::Isometry3d& X,
                         double voxel) {
  Footprint out;
  for (const Eigen::Vector3d& p : sample_C) {
    const Eigen::Vector3d q = X * p;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (const auto key = VoxelKey(q + voxel * Eigen::Vector3d(dx, dy, dz), voxel)) {
            out.insert(*key);
          }
        }
      }
    }
  }
  return out;
}

// The points of `sample_C` that fall in `footprint` at pose X.
std::vector<Eigen::Vector3d> PointsIn(const std::vector<Eigen::Vector3d>& sample_C,
                                      const Eigen::Isometry3d& X, const Footprint& footprint,
                                      double voxel) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : sample_C) {
    const auto key = VoxelKey(X * p, voxel);
    if (key && footprint.count(*key) > 0) out.push_back(p);
  }
  return out;
}

// Every k-th finite point so that at most max_points remain: the sampling of RegisterFrame, so
// that the points registered to a keyframe are as dense as a whole frame's and the calibration
// of the information holds.
std::vector<Eigen::Vector3d> Sample(const std::vector<Eigen::Vector3d>& points, int max_points) {
  std::size_t finite = 0;
  for (const Eigen::Vector3d& p : points) finite += p.allFinite() ? 1 : 0;
  const auto cap = static_cast<std::size_t>(max_points);
  const std::size_t stride = std::max<std::size_t>(1, (finite + cap - 1) / cap);
  std::vector<Eigen::Vector3d> out;
  std::size_t seen = 0;
  for (const Eigen::Vector3d& p : points) {
    if (p.allFinite() && seen++ % stride == 0) out.push_back(p);
  }
  return out;
}

// ---------------------------------------------------------------- keyframes and edges

struct Keyframe {
  int frame{0};
  RegistrationTarget target;  // the frame's points in its own camera frame
  Footprint footprint;        // at the current pose
};

// An accepted registration of frame `to` to keyframe `from`, with its constrained directions
// (eigenvalue, unit eigenvector in scale units).
struct Edge {
  PoseGraphEdge edge;
  std::vector<std::pair<double, Vector6d>> directions;
};

// The registrations of one pass: the accepted edges, and per frame the registrations to or from
// it that were rejected, with the last reason.
struct PassEdges {
  std::vector<Edge> accepted;
  std::vector<int> rejected_at;
  std::vector<std::string> reason;
  int rejected{0};
};

Vector6d ScaleOf(const RegistrationOptions& o) {
  Vector6d s;
  s << Eigen::Vector3d::Constant(DegToRad(o.scale_deg)), Eigen::Vector3d::Constant(o.scale_m);
  return s;
}

// The constrained eigenpairs of `r`'s information (scale units).
std::vector<std::pair<double, Vector6d>> Directions(const RegistrationResult& r,
                                                    const RegistrationOptions& o) {
  const Eigen::SelfAdjointEigenSolver<PoseMatrix6> eig(r.information_matrix);
  std::vector<std::pair<double, Vector6d>> out;
  for (int k = 0; k < 6; ++k) {
    if (eig.eigenvalues()(k) >= o.min_information) {
      out.emplace_back(eig.eigenvalues()(k), eig.eigenvectors().col(k));
    }
  }
  return out;
}

PoseMatrix6 RestrictedInformation(const std::vector<std::pair<double, Vector6d>>& directions,
                                  const Vector6d& scale) {
  PoseMatrix6 scaled = PoseMatrix6::Zero();
  for (const auto& [l, v] : directions) scaled += l * v * v.transpose();
  const Vector6d inv = scale.cwiseInverse();
  return inv.asDiagonal() * scaled * inv.asDiagonal();
}

// Counts the registration of `source` to `target`: an edge when accepted, else a rejection at
// both frames.
void Record(int target, int source, const RegistrationResult& r, const GraphRegistrationOptions& o,
            PassEdges* out) {
  if (!r.accepted) {
    ++out->rejected;
    for (const int k : {target, source}) {
      ++out->rejected_at[static_cast<std::size_t>(k)];
      out->reason[static_cast<std::size_t>(k)] = r.reason;
    }
    return;
  }
  Edge e;
  e.edge.from = target;
  e.edge.to = source;
  e.edge.X_from_to = r.X_W_C;
  e.directions = Directions(r, o.registration);
  e.edge.information = RestrictedInformation(e.directions, ScaleOf(o.registration));
  out->accepted.push_back(std::move(e));
}

PassEdges EmptyPass(std::size_t frames) {
  PassEdges out;
  out.rejected_at.assign(frames, 0);
  out.reason.assign(frames, "");
  return out;
}

// ---------------------------------------------------------------- the passes

struct Frames {
  const std::vector<std::vector<Eigen::Vector3d>>* points_C{nullptr};
  std::vector<std::vector<Eigen::Vector3d>> sample_C;  // Sample of each frame
};

// A keyframe that frame j overlaps, and j's points in the keyframe's footprint.
struct Pair {
  std::size_t keyframe{0};              // index into the keyframes
  std::vector<Eigen::Vector3d> points;  // of frame j, in its camera frame
  std::size_t overlap{0};               // frame j's points in the keyframe's footprint
};

// The points of `points_C` (at pose X_t_s in the target's frame) whose nearest voxel mean of the
// target lies within one voxel along its plane: points on the target's surfaces, not beyond
// their edges. A point beyond the edge of a noisy target would match the edge's voxel means,
// which lie lower and tilt, since the points that reach farthest are those whose range noise
// carried them out (and so down) along the ray; they tilt the pose (docs/LOCALISATION.md,
// "Many frames at once").
std::vector<Eigen::Vector3d> InsideTarget(const RegistrationTarget& target,
                                          const std::vector<Eigen::Vector3d>& points_C,
                                          const Eigen::Isometry3d& X_t_s,
                                          const RegistrationOptions& o) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : points_C) {
    const Eigen::Vector3d q = X_t_s * p;
    Eigen::Vector3d mean, normal;
    if (!target.Nearest(q, o.max_correspondence_m, &mean, &normal)) continue;
    const Eigen::Vector3d d = q - mean;
    if ((d - normal * normal.dot(d)).norm() <= o.voxel_m) out.push_back(p);
  }
  return out;
}

// The earlier keyframes that hold at least 6 of frame j's points at the poses X, those that hold
// the most first, at most max_edges_per_frame, with the points to register.
std::vector<Pair> Pairs(int j, const Frames& f, const Poses& X,
                        const std::vector<Keyframe>& keyframes, const GraphRegistrationOptions& o) {
  const auto& sample = f.sample_C[static_cast<std::size_t>(j)];
  const Eigen::Isometry3d& X_j = X[static_cast<std::size_t>(j)];
  std::vector<Pair> out;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    if (keyframes[k].frame >= j) continue;
    Pair p;
    p.keyframe = k;
    p.points = PointsIn(sample, X_j, keyframes[k].footprint, o.footprint_voxel_m);
    p.overlap = p.points.size();
    if (p.overlap >= 6) out.push_back(std::move(p));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Pair& a, const Pair& b) { return a.overlap > b.overlap; });
  if (out.size() > static_cast<std::size_t>(o.max_edges_per_frame)) {
    out.resize(static_cast<std::size_t>(o.max_edges_per_frame));
  }
  return out;
}

// How a pass registers: the first from the initial poses, refining each frame's guess by its
// first accepted registration (to the keyframe that holds most of it), with all the points in a
// keyframe's footprint, as the guess may be off by the initial error; a later one from the
// optimised poses, with only the points on the keyframe's surfaces (InsideTarget) between frames
// the previous pass placed.
struct PassMode {
  bool first{true};
  const std::vector<bool>* placed{nullptr};  // later passes: the frames placed before
};

// Registers frame j to its keyframes from the poses X (X_j refined in the first pass); true when
// one registration was accepted.
bool RegisterPairs(int j, const Frames& f, const std::vector<Keyframe>& keyframes,
                   const PassMode& mode, const GraphRegistrationOptions& o, Poses* X,
                   PassEdges* out) {
  bool accepted = false;
  Eigen::Isometry3d& X_j = (*X)[static_cast<std::size_t>(j)];
  for (const Pair& p : Pairs(j, f, *X, keyframes, o)) {
    const Keyframe& kf = keyframes[p.keyframe];
    const Eigen::Isometry3d& X_k = (*X)[static_cast<std::size_t>(kf.frame)];
    const Eigen::Isometry3d guess = X_k.inverse() * X_j;
    const bool inside = !mode.first && (*mode.placed)[static_cast<std::size_t>(j)] &&
                        (*mode.placed)[static_cast<std::size_t>(kf.frame)];
    const std::vector<Eigen::Vector3d> points =
        inside ? InsideTarget(kf.target, p.points, guess, o.registration) : p.points;
    if (points.size() < 6) continue;  // it overlaps the footprint, not the surfaces
    const RegistrationResult r = RegisterFrame(kf.target, points, guess, o.registration);
    Record(kf.frame, j, r, o, out);
    if (r.accepted && mode.first && !accepted) X_j = X_k * r.X_W_C;
    accepted = accepted || r.accepted;
  }
  return accepted;
}

// The largest fraction of frame j's points that one keyframe's footprint holds at pose X_j.
double LargestOverlap(const std::vector<Eigen::Vector3d>& sample_C, const Eigen::Isometry3d& X_j,
                      const std::vector<Keyframe>& keyframes, double voxel) {
  double best = 0.0;
  for (const Keyframe& kf : keyframes) {
    const double in = static_cast<double>(PointsIn(sample_C, X_j, kf.footprint, voxel).size());
    best = std::max(best, in / static_cast<double>(std::max<std::size_t>(1, sample_C.size())));
  }
  return best;
}

void AddKeyframe(int j, const Frames& f, const Eigen::Isometry3d& X_j,
                 const GraphRegistrationOptions& o, std::vector<Keyframe>* keyframes) {
  Keyframe kf;
  kf.frame = j;
  kf.target = RegistrationTarget(o.registration);
  kf.target.Add((*f.points_C)[static_cast<std::size_t>(j)]);
  kf.footprint = GrownFootprint(f.sample_C[static_cast<std::size_t>(j)], X_j, o.footprint_voxel_m);
  keyframes->push_back(std::move(kf));
}

// The first pass, frame by frame from the initial poses: each frame registered to the earlier
// keyframes it overlaps, its guess refined by the first accepted registration; then it becomes a
// keyframe if no keyframe holds keyframe_overlap of it, and either a registration was accepted
// or it sees new ground (no keyframe holds min_overlap of it: too little for the registration's
// verdict). A frame that overlaps a keyframe that much and still fails keeps an initial pose
// beyond what the registration recovers, and would mislead the frames registered to it.
PassEdges FirstPass(const Frames& f, const Poses& initial, const GraphRegistrationOptions& o,
                    std::vector<Keyframe>* keyframes) {
  PassEdges out = EmptyPass(initial.size());
  Poses guess = initial;
  AddKeyframe(0, f, guess[0], o, keyframes);
  for (int j = 1; j < static_cast<int>(initial.size()); ++j) {
    const bool placed = RegisterPairs(j, f, *keyframes, PassMode{}, o, &guess, &out);
    const auto k = static_cast<std::size_t>(j);
    const double overlap = LargestOverlap(f.sample_C[k], guess[k], *keyframes, o.footprint_voxel_m);
    if (overlap < o.keyframe_overlap && (placed || overlap < o.registration.min_overlap)) {
      AddKeyframe(j, f, guess[k], o, keyframes);
    }
  }
  return out;
}

// A later pass: every frame registered to its keyframes from the poses X (the keyframes'
// footprints moved there first).
PassEdges Reregister(const Frames& f, const Poses& X, const std::vector<bool>& placed,
                     const GraphRegistrationOptions& o, std::vector<Keyframe>* keyframes) {
  for (Keyframe& kf : *keyframes) {
    kf.footprint = GrownFootprint(f.sample_C[static_cast<std::size_t>(kf.frame)],
                                  X[static_cast<std::size_t>(kf.frame)], o.footprint_voxel_m);
  }
  PassEdges out = EmptyPass(X.size());
  Poses poses = X;
  for (int j = 1; j < static_cast<int>(X.size()); ++j) {
    RegisterPairs(j, f, *keyframes, PassMode{false, &placed}, o, &poses, &out);
  }
  return out;
}

// ---------------------------------------------------------------- groups of linked frames

// The root of k in the union-find `parent`.
std::size_t Root(std::vector<std::size_t>& parent, std::size_t k) {
  while (parent[k] != k) k = parent[k] = parent[parent[k]];
  return k;
}

// For every frame: whether its group of linked frames holds frame 0 or a frame with a prior.
std::vector<bool> Anchored(std::size_t frames, const std::vector<Edge>& edges,
                           const std::vector<PosePrior>& priors) {
  std::vector<std::size_t> parent(frames);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  for (const Edge& e : edges) {
    parent[Root(parent, static_cast<std::size_t>(e.edge.from))] =
        Root(parent, static_cast<std::size_t>(e.edge.to));
  }
  std::vector<bool> root_anchored(frames, false);
  root_anchored[Root(parent, 0)] = true;
  for (const PosePrior& p : priors)
    root_anchored[Root(parent, static_cast<std::size_t>(p.node))] = true;
  std::vector<bool> out(frames);
  for (std::size_t k = 0; k < frames; ++k) out[k] = root_anchored[Root(parent, k)];
  return out;
}

// The edges within groups anchored to the map frame or by a prior: a group linked only within
// itself cannot be placed, and would only slow the solver (its motion as a whole costs nothing).
std::vector<Edge> AnchoredEdges(std::size_t frames, const std::vector<Edge>& edges,
                                const std::vector<PosePrior>& priors) {
  const std::vector<bool> anchored = Anchored(frames, edges, priors);
  std::vector<Edge> out;
  for (const Edge& e : edges) {
    if (anchored[static_cast<std::size_t>(e.edge.from)]) out.push_back(e);
  }
  return out;
}

// ---------------------------------------------------------------- optimisation

std::vector<PoseGraphEdge> GraphEdges(const std::vector<Edge>& edges) {
  std::vector<PoseGraphEdge> out;
  out.reserve(edges.size());
  for (const Edge& e : edges) out.push_back(e.edge);
  return out;
}

// The largest residual of `e` at X along one of its constrained directions, times sqrt(L)
// [scale units].
double NormalisedResidual(const Edge& e, const Poses& X, const Vector6d& scale) {
  Vector6d r;
  EdgeCost(e.edge, X, &r);
  const Vector6d rs = r.cwiseQuotient(scale);
  double worst = 0.0;
  for (const auto& [l, v] : e.directions)
    worst = std::max(worst, std::abs(v.dot(rs)) * std::sqrt(l));
  return worst;
}

// The edges with their information weighed by Cauchy's weight 1 / (1 + (r / c)^2) of their
// normalised residuals r at X (c = max_edge_residual): an edge far from agreeing with the others
// pulls little.
std::vector<PoseGraphEdge> WeighedEdges(const std::vector<Edge>& edges, const Poses& X,
                                        const GraphRegistrationOptions& o) {
  const Vector6d scale = ScaleOf(o.registration);
  std::vector<PoseGraphEdge> out;
  out.reserve(edges.size());
  for (const Edge& e : edges) {
    const double r = NormalisedResidual(e, X, scale) / o.max_edge_residual;
    out.push_back(e.edge);
    out.back().information /= 1.0 + r * r;
  }
  return out;
}

// Leaves out the edges whose normalised residual at X exceeds max_edge_residual, counted at their
// frames; the number left out.
int LeaveOutInconsistent(const Poses& X, const GraphRegistrationOptions& o, PassEdges* pass) {
  const Vector6d scale = ScaleOf(o.registration);
  std::vector<Edge> kept;
  int left_out = 0;
  for (Edge& e : pass->accepted) {
    const double r = NormalisedResidual(e, X, scale);
    if (r <= o.max_edge_residual) {
      kept.push_back(std::move(e));
      continue;
    }
    ++left_out;
    for (const int k : {e.edge.from, e.edge.to}) {
      ++pass->rejected_at[static_cast<std::size_t>(k)];
      std::ostringstream why;
      why << "its edge with frame " << (k == e.edge.from ? e.edge.to : e.edge.from)
          << " disagrees with the others (residual " << r << " over its information, limit "
          << o.max_edge_residual << ")";
      pass->reason[static_cast<std::size_t>(k)] = why.str();
    }
  }
  pass->accepted = std::move(kept);
  return left_out;
}

// Rounds of the robust optimisation (iteratively reweighted): the weights settle within a few.
constexpr int kReweighRounds = 5;

// Optimises from `start` (least squares), then with Cauchy-weighed edges (kReweighRounds rounds
// of reweighing), leaves out the edges that still disagree and optimises the rest.
PoseGraphResult Optimise(const Poses& start, const std::vector<PosePrior>& priors,
                         const GraphRegistrationOptions& o, PassEdges* pass, int* inconsistent) {
  const auto anchored_edges = [&] { return AnchoredEdges(start.size(), pass->accepted, priors); };
  PoseGraphResult solution = SolvePoseGraph(start, GraphEdges(anchored_edges()), priors, o.solver);
  for (int round = 0; round < kReweighRounds; ++round) {
    solution = SolvePoseGraph(solution.X_W_C, WeighedEdges(anchored_edges(), solution.X_W_C, o),
                              priors, o.solver);
  }
  *inconsistent = LeaveOutInconsistent(solution.X_W_C, o, pass);
  return SolvePoseGraph(solution.X_W_C, GraphEdges(anchored_edges()), priors, o.solver);
}

std::vector<PosePrior> Priors(const Poses& initial,
                              const std::vector<std::optional<PoseMatrix6>>& covariances) {
  std::vector<PosePrior> out;
  for (std::size_t k = 0; k < covariances.size(); ++k) {
    if (covariances[k]) out.push_back({static_cast<int>(k), initial[k], *covariances[k]});
  }
  return out;
}

// ---------------------------------------------------------------- the verdict per frame

// The frames a solution places: frame 0 and every frame with an edge in a group anchored to the
// map frame or by a prior.
std::vector<bool> Placed(std::size_t frames, const std::vector<Edge>& edges,
                         const std::vector<PosePrior>& priors) {
  std::vector<bool> has_edge(frames, false);
  for (const Edge& e : edges) {
    has_edge[static_cast<std::size_t>(e.edge.from)] = true;
    has_edge[static_cast<std::size_t>(e.edge.to)] = true;
  }
  const std::vector<bool> anchored = Anchored(frames, edges, priors);
  std::vector<bool> out(frames, false);
  for (std::size_t k = 0; k < frames; ++k) out[k] = k == 0 || (has_edge[k] && anchored[k]);
  return out;
}

// Frame k's status, reason and counter in `out`: edges_at its accepted edges, anchored whether its
// group is linked to the map frame or has a prior.
void JudgeFrame(std::size_t k, int edges_at, bool anchored, const PassEdges& pass,
                GraphRegistrationResult* out) {
  GraphFrame& f = out->frames[k];
  if (k == 0) {
    f.status = GraphFrameStatus::kMapFrame;
  } else if (edges_at == 0) {
    f.status = GraphFrameStatus::kRejected;
    f.reason = pass.reason[k].empty()
                   ? "it overlaps no earlier keyframe and no later frame"
                   : "no registration was accepted (" + std::to_string(pass.rejected_at[k]) +
                         " tried; the last: " + pass.reason[k] + ")";
    ++out->rejected;
  } else if (!anchored) {
    f.status = GraphFrameStatus::kIsolated;
    f.reason = "its edges link it only to frames that are not linked to the map frame";
    ++out->isolated;
  } else {
    f.status = GraphFrameStatus::kRegistered;
    ++out->registered;
  }
}

// Every frame's verdict and pose: the solution's for the map frame and the registered ones, the
// initial pose for the others.
void Judge(const Poses& initial, const PassEdges& pass, const std::vector<PosePrior>& priors,
           const PoseGraphResult& solution, GraphRegistrationResult* out) {
  const std::size_t n = initial.size();
  std::vector<int> edges_at(n, 0);
  for (const Edge& e : pass.accepted) {
    ++edges_at[static_cast<std::size_t>(e.edge.from)];
    ++edges_at[static_cast<std::size_t>(e.edge.to)];
  }
  const std::vector<bool> anchored = Anchored(n, pass.accepted, priors);
  for (std::size_t k = 0; k < n; ++k) {
    JudgeFrame(k, edges_at[k], anchored[k], pass, out);
    GraphFrame& f = out->frames[k];
    f.edges = edges_at[k];
    f.edges_left_out = pass.rejected_at[k];
    const bool placed =
        f.status == GraphFrameStatus::kMapFrame || f.status == GraphFrameStatus::kRegistered;
    f.X_W_C = placed ? solution.X_W_C[k] : initial[k];
  }
}

// InputError unless there is one initial pose per frame and no or one covariance per frame.
void RequireOnePerFrame(std::size_t frames, std::size_t poses, std::size_t covariances) {
  if (frames == poses && (covariances == 0 || covariances == poses)) return;
  std::ostringstream out;
  out << "graph registration: " << frames << " frames, " << poses << " initial poses and "
      << covariances
      << " prior covariances; give one pose per frame and one covariance (or none) per frame";
  throw InputError(out.str());
}

}  // namespace

void GraphRegistrationOptions::Validate() const {
  registration.Validate();
  solver.Validate();
  const char* owner = "graph registration option";
  RequireWithin(footprint_voxel_m, owner, "footprint_voxel_m", 1e-3, 10.0, "m");
  RequireWithin(keyframe_overlap, owner, "keyframe_overlap", 0.0, 1.0, "fraction");
  RequireWithin(max_edges_per_frame, owner, "max_edges_per_frame", 1, 1000, "edges");
  RequireWithin(passes, owner, "passes", 1, 100, "passes");
  RequirePositive(max_edge_residual, owner, "max_edge_residual");
}

PoseMatrix6 EdgeInformation(const RegistrationResult& r, const RegistrationOptions& options) {
  return RestrictedInformation(Directions(r, options), ScaleOf(options));
}

GraphRegistrationResult RegisterFramesAsGraph(
    const std::vector<std::vector<Eigen::Vector3d>>& points_C, const Poses& initial,
    const std::vector<std::optional<PoseMatrix6>>& prior_covariances,
    const GraphRegistrationOptions& options) {
  GraphRegistrationOptions o = options;
  o.solver.scale_m = o.registration.scale_m;
  o.solver.scale_deg = o.registration.scale_deg;
  o.Validate();
  RequireOnePerFrame(points_C.size(), initial.size(), prior_covariances.size());
  GraphRegistrationResult out;
  out.frames.resize(initial.size());
  if (initial.empty()) return out;
  const std::vector<PosePrior> priors = Priors(initial, prior_covariances);
  Frames f;
  f.points_C = &points_C;
  for (const auto& p : points_C) f.sample_C.push_back(Sample(p, o.registration.max_source_points));
  std::vector<Keyframe> keyframes;
  PassEdges pass = FirstPass(f, initial, o, &keyframes);
  Poses X = initial;
  for (int k = 0; k < o.passes; ++k) {
    if (k > 0) pass = Reregister(f, X, Placed(X.size(), pass.accepted, priors), o, &keyframes);
    out.solution = Optimise(X, priors, o, &pass, &out.edges_inconsistent);
    X = out.solution.X_W_C;
  }
  out.keyframes = static_cast<int>(keyframes.size());
  for (const Keyframe& kf : keyframes)
    out.frames[static_cast<std::size_t>(kf.frame)].keyframe = true;
  out.edges = static_cast<int>(pass.accepted.size());
  out.graph_edges = GraphEdges(pass.accepted);
  out.edges_rejected = pass.rejected;
  Judge(initial, pass, priors, out.solution, &out);
  return out;
}

}  // namespace foothold
