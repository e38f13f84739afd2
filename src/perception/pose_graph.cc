#include "foothold/perception/pose_graph.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/base/option_check.h"

namespace foothold {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix3d = Eigen::Matrix3d;
using Vector3d = Eigen::Vector3d;

// The Levenberg-Marquardt damping [scale units^-2]: from kStartDamping, divided by 10 after an
// accepted step and multiplied by 10 after a refused one, within [kMinDamping, kMaxDamping].
// kMinDamping is far below the information of any direction a node moves in (at least
// PoseGraphOptions::min_information, 50 by default).
constexpr double kStartDamping = 1e-4;
constexpr double kMinDamping = 1e-6;
constexpr double kMaxDamping = 1e8;
// A step that lowers the cost by less than this fraction of it ends the iterations: the rest is
// rounding (a residual near 0, as of exact edges, ends on the step size instead).
constexpr double kConvergedCostFraction = 1e-12;

Matrix3d Skew(const Vector3d& v) {
  Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// The rotation vector of R (log of SO(3)).
Vector3d Log(const Matrix3d& R) {
  const Eigen::AngleAxisd a(R);
  return a.angle() * a.axis();
}

// The rotation of the rotation vector w (exp of SO(3)).
Matrix3d Exp(const Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-300) return Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// The inverse of SO(3)'s left Jacobian at rotation vector r: log(exp(d) exp(r)) ~ r + JlInv(r) d.
Matrix3d LeftJacobianInverse(const Vector3d& r) {
  const double t = r.norm();
  const Matrix3d K = Skew(r);
  // 1/t^2 - (1 + cos t) / (2 t sin t), 1/12 + t^2/720 near 0.
  const double c = t < 1e-4 ? 1.0 / 12.0 + t * t / 720.0
                            : 1.0 / (t * t) - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  return Matrix3d::Identity() - 0.5 * K + c * K * K;
}

// The scaled units: a perturbation in scale units times this is in rad and m.
Vector6d Scale(const PoseGraphOptions& o) {
  Vector6d s;
  s << Vector3d::Constant(DegToRad(o.scale_deg)), Vector3d::Constant(o.scale_m);
  return s;
}

// ---------------------------------------------------------------- validation of the input

std::string EdgeName(const std::vector<PoseGraphEdge>& edges, std::size_t k) {
  std::ostringstream out;
  out << "pose graph edge " << k << " (node " << edges[k].from << " to node " << edges[k].to << ")";
  return out.str();
}

// Throws InputError naming `what` unless `m` is finite, symmetric and, with `definite`, positive
// definite, else positive semi-definite (to rounding).
void RequireSymmetric(const PoseMatrix6& m, bool definite, const std::string& what) {
  const double size = m.cwiseAbs().maxCoeff();
  std::string problem;
  if (!m.allFinite()) {
    problem = "is not finite";
  } else if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * size) {
    problem = "is not symmetric";
  } else if (definite && m.llt().info() != Eigen::Success) {
    problem = "is not positive definite";
  } else if (!definite && Eigen::SelfAdjointEigenSolver<PoseMatrix6>(m).eigenvalues().minCoeff() <
                              -1e-9 * size) {
    problem = "has a negative eigenvalue";
  }
  if (!problem.empty()) throw InputError(what + " " + problem);
}

bool IsPose(const Eigen::Isometry3d& X) {
  const Matrix3d& R = X.linear();
  return X.matrix().allFinite() &&
         (R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         R.determinant() > 0.0;
}

void Validate(const std::vector<Eigen::Isometry3d>& start, const std::vector<PoseGraphEdge>& edges,
              const std::vector<PosePrior>& priors) {
  const int n = static_cast<int>(start.size());
  for (int k = 0; k < n; ++k) {
    if (!IsPose(start[static_cast<std::size_t>(k)])) {
      throw InputError("pose graph node " + std::to_string(k) +
                       ": the start pose is not finite or its rotation is not a rotation");
    }
  }
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const PoseGraphEdge& e = edges[k];
    if (e.from < 0 || e.to < 0 || e.from >= n || e.to >= n) {
      throw InputError(EdgeName(edges, k) + " names a node outside 0 .. " + std::to_string(n - 1));
    }
    if (e.from == e.to) throw InputError(EdgeName(edges, k) + " joins a node to itself");
    if (!IsPose(e.X_from_to))
      throw InputError(EdgeName(edges, k) + ": the measured pose is not a pose");
    RequireSymmetric(e.information, false, EdgeName(edges, k) + ": the information");
  }
  for (std::size_t k = 0; k < priors.size(); ++k) {
    const PosePrior& p = priors[k];
    const std::string what =
        "pose graph prior " + std::to_string(k) + " (node " + std::to_string(p.node) + ")";
    if (p.node < 0 || p.node >= n) {
      throw InputError(what + " names a node outside 0 .. " + std::to_string(n - 1));
    }
    if (!IsPose(p.X_W_C)) throw InputError(what + ": the pose is not a pose");
    RequireSymmetric(p.covariance, true, what + ": the covariance");
  }
}

// ---------------------------------------------------------------- residuals and Jacobians

// One factor linearised: its residual, information and the Jacobians on the two nodes it joins
// (`b` = -1 for a prior), with respect to the left perturbation (w, v) of each node in rad, m.
struct Linearised {
  int a{-1}, b{-1};
  Vector6d r{Vector6d::Zero()};
  PoseMatrix6 information{PoseMatrix6::Zero()};
  PoseMatrix6 Ja{PoseMatrix6::Zero()}, Jb{PoseMatrix6::Zero()};
};

Vector6d EdgeResidual(const PoseGraphEdge& e, const Eigen::Isometry3d& X_from,
                      const Eigen::Isometry3d& X_to) {
  const Matrix3d Ri = X_from.linear();
  Vector6d r;
  r << Log(Ri.transpose() * X_to.linear() * e.X_from_to.linear().transpose()),
      Ri.transpose() * (X_to.translation() - X_from.translation()) - e.X_from_to.translation();
  return r;
}

Linearised LineariseEdge(const PoseGraphEdge& e, const std::vector<Eigen::Isometry3d>& X) {
  const Eigen::Isometry3d& Xi = X[static_cast<std::size_t>(e.from)];
  const Eigen::Isometry3d& Xj = X[static_cast<std::size_t>(e.to)];
  Linearised out;
  out.a = e.from;
  out.b = e.to;
  out.r = EdgeResidual(e, Xi, Xj);
  out.information = e.information;
  const Matrix3d RiT = Xi.linear().transpose();
  const Matrix3d J = LeftJacobianInverse(out.r.head<3>()) * RiT;
  out.Ja.topLeftCorner<3, 3>() = -J;
  out.Ja.bottomLeftCorner<3, 3>() = RiT * Skew(Xj.translation() - Xi.translation());
  out.Ja.bottomRightCorner<3, 3>() = -RiT;
  out.Jb.topLeftCorner<3, 3>() = J;
  out.Jb.bottomRightCorner<3, 3>() = RiT;
  return out;
}

// The prior's information in the solver's order (rotation first) from its covariance in ROS
// order (translation first).
PoseMatrix6 PriorInformation(const PosePrior& p) {
  PoseMatrix6 swap = PoseMatrix6::Zero();
  swap.topRightCorner<3, 3>() = Matrix3d::Identity();
  swap.bottomLeftCorner<3, 3>() = Matrix3d::Identity();
  const PoseMatrix6 information = p.covariance.inverse();
  return swap * information * swap.transpose();
}

Linearised LinearisePrior(const PosePrior& p, const std::vector<Eigen::Isometry3d>& X) {
  const Eigen::Isometry3d& Xk = X[static_cast<std::size_t>(p.node)];
  Linearised out;
  out.a = p.node;
  out.r << Log(Xk.linear() * p.X_W_C.linear().transpose()),
      Xk.translation() - p.X_W_C.translation();
  out.information = PriorInformation(p);
  out.Ja.topLeftCorner<3, 3>() = LeftJacobianInverse(out.r.head<3>());
  out.Ja.bottomRightCorner<3, 3>() = Matrix3d::Identity();
  return out;
}

double PriorCost(const PosePrior& p, const std::vector<Eigen::Isometry3d>& X) {
  const Linearised l = LinearisePrior(p, X);
  return l.r.dot(l.information * l.r);
}

double TotalCost(const std::vector<Eigen::Isometry3d>& X, const std::vector<PoseGraphEdge>& edges,
                 const std::vector<PosePrior>& priors) {
  double cost = 0.0;
  for (const PoseGraphEdge& e : edges) cost += EdgeCost(e, X);
  for (const PosePrior& p : priors) {
    if (p.node != 0) cost += PriorCost(p, X);
  }
  return cost;
}

// ---------------------------------------------------------------- the normal equations

// H and g in scale units, by 6 x 6 blocks of the nodes (node 0, held, has none).
struct NormalEquations {
  std::vector<PoseMatrix6> diagonal;                    // H_kk, index k
  std::map<std::pair<int, int>, PoseMatrix6> coupling;  // H_ab for a < b
  std::vector<Vector6d> g;                              // index k
};

void AddFactor(const Linearised& l, const Vector6d& scale, NormalEquations* eq) {
  const int nodes[2] = {l.a, l.b};
  const PoseMatrix6 J[2] = {l.Ja * scale.asDiagonal(), l.Jb * scale.asDiagonal()};
  for (int x = 0; x < 2; ++x) {
    if (nodes[x] <= 0) continue;  // node 0 is held; -1: a prior's missing second node
    const auto a = static_cast<std::size_t>(nodes[x]);
    eq->g[a] += J[x].transpose() * l.information * l.r;
    eq->diagonal[a] += J[x].transpose() * l.information * J[x];
    if (x == 0 && nodes[1] > 0) {
      const PoseMatrix6 H_ab = J[0].transpose() * l.information * J[1];
      const std::pair<int, int> key{std::min(nodes[0], nodes[1]), std::max(nodes[0], nodes[1])};
      PoseMatrix6& block = eq->coupling.try_emplace(key, PoseMatrix6::Zero()).first->second;
      block += nodes[0] < nodes[1] ? H_ab : PoseMatrix6(H_ab.transpose());
    }
  }
}

NormalEquations Assemble(const std::vector<Eigen::Isometry3d>& X,
                         const std::vector<PoseGraphEdge>& edges,
                         const std::vector<PosePrior>& priors, const Vector6d& scale) {
  NormalEquations eq;
  eq.diagonal.assign(X.size(), PoseMatrix6::Zero());
  eq.g.assign(X.size(), Vector6d::Zero());
  for (const PoseGraphEdge& e : edges) AddFactor(LineariseEdge(e, X), scale, &eq);
  for (const PosePrior& p : priors) {
    if (p.node != 0) AddFactor(LinearisePrior(p, X), scale, &eq);
  }
  return eq;
}

// The directions each node may move in: the eigenvectors of its own information H_kk (its
// edges and prior, the other nodes held) whose eigenvalue reaches min_information, as the
// columns of a 6 x m matrix (scale units). Node 0 has none.
std::vector<Eigen::MatrixXd> FreeDirections(const NormalEquations& eq, const PoseGraphOptions& o) {
  std::vector<Eigen::MatrixXd> out(eq.diagonal.size(), Eigen::MatrixXd(6, 0));
  for (std::size_t k = 1; k < eq.diagonal.size(); ++k) {
    const Eigen::SelfAdjointEigenSolver<PoseMatrix6> eig(eq.diagonal[k]);
    std::vector<int> kept;
    for (int c = 0; c < 6; ++c) {
      if (eig.eigenvalues()(c) >= o.min_information) kept.push_back(c);
    }
    out[k].resize(6, static_cast<Eigen::Index>(kept.size()));
    for (std::size_t c = 0; c < kept.size(); ++c) {
      out[k].col(static_cast<Eigen::Index>(c)) = eig.eigenvectors().col(kept[c]);
    }
  }
  return out;
}

// The damped step (U^T H U + damping I) y = -U^T g in the free directions U, returned per node
// as 6-vectors in scale units; false when the factorisation fails.
bool DampedStep(const NormalEquations& eq, const std::vector<Eigen::MatrixXd>& free, double damping,
                std::vector<Vector6d>* step) {
  std::vector<Eigen::Index> offset(free.size() + 1, 0);
  for (std::size_t k = 0; k < free.size(); ++k) offset[k + 1] = offset[k] + free[k].cols();
  const Eigen::Index n = offset.back();
  step->assign(free.size(), Vector6d::Zero());
  if (n == 0) return true;
  std::vector<Eigen::Triplet<double>> triplets;
  const auto add = [&](std::size_t a, std::size_t b, const Eigen::MatrixXd& block) {
    for (Eigen::Index i = 0; i < block.rows(); ++i) {
      for (Eigen::Index j = 0; j < block.cols(); ++j) {
        triplets.emplace_back(offset[a] + i, offset[b] + j, block(i, j));
      }
    }
  };
  Eigen::VectorXd g(n);
  for (std::size_t k = 1; k < free.size(); ++k) {
    add(k, k, free[k].transpose() * eq.diagonal[k] * free[k]);
    g.segment(offset[k], free[k].cols()) = free[k].transpose() * eq.g[k];
  }
  for (const auto& [ab, block] : eq.coupling) {
    const auto a = static_cast<std::size_t>(ab.first), b = static_cast<std::size_t>(ab.second);
    if (a == 0) continue;
    const Eigen::MatrixXd reduced = free[a].transpose() * block * free[b];
    add(a, b, reduced);
    add(b, a, reduced.transpose());
  }
  for (Eigen::Index i = 0; i < n; ++i) triplets.emplace_back(i, i, damping);
  Eigen::SparseMatrix<double> H(n, n);
  H.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::VectorXd y = -ldlt.solve(g);
  if (ldlt.info() != Eigen::Success || !y.allFinite()) return false;
  for (std::size_t k = 1; k < free.size(); ++k) {
    (*step)[k] = free[k] * y.segment(offset[k], free[k].cols());
  }
  return true;
}

// The poses moved by `step` (scale units), each on the left in W.
std::vector<Eigen::Isometry3d> Retract(const std::vector<Eigen::Isometry3d>& X,
                                       const std::vector<Vector6d>& step, const Vector6d& scale) {
  std::vector<Eigen::Isometry3d> out = X;
  for (std::size_t k = 1; k < X.size(); ++k) {
    const Vector6d d = step[k].cwiseProduct(scale);
    out[k].linear() = Exp(d.head<3>()) * X[k].linear();
    out[k].translation() = X[k].translation() + d.tail<3>();
  }
  return out;
}

double LargestStep(const std::vector<Vector6d>& step) {
  double out = 0.0;
  for (const Vector6d& s : step) out = std::max(out, s.cwiseAbs().maxCoeff());
  return out;
}

}  // namespace

void PoseGraphOptions::Validate() const {
  const char* owner = "pose graph option";
  RequirePositive(scale_m, owner, "scale_m");
  RequirePositive(scale_deg, owner, "scale_deg");
  RequireWithin(max_iterations, owner, "max_iterations", 1, 10000, "iterations");
  RequirePositive(converged_step, owner, "converged_step");
  RequirePositive(min_information, owner, "min_information");
}

double EdgeCost(const PoseGraphEdge& edge, const std::vector<Eigen::Isometry3d>& X_W_C,
                Eigen::Matrix<double, 6, 1>* residual) {
  const Vector6d r = EdgeResidual(edge, X_W_C[static_cast<std::size_t>(edge.from)],
                                  X_W_C[static_cast<std::size_t>(edge.to)]);
  if (residual != nullptr) *residual = r;
  return r.dot(edge.information * r);
}

PoseGraphResult SolvePoseGraph(const std::vector<Eigen::Isometry3d>& start,
                               const std::vector<PoseGraphEdge>& edges,
                               const std::vector<PosePrior>& priors,
                               const PoseGraphOptions& options) {
  options.Validate();
  Validate(start, edges, priors);
  PoseGraphResult out;
  out.X_W_C = start;
  out.initial_cost = out.final_cost = TotalCost(start, edges, priors);
  if (start.size() < 2) {
    out.converged = true;
    return out;
  }
  const Vector6d scale = Scale(options);
  double damping = kStartDamping;
  while (out.iterations < options.max_iterations && !out.converged) {
    ++out.iterations;
    const NormalEquations eq = Assemble(out.X_W_C, edges, priors, scale);
    const std::vector<Eigen::MatrixXd> free = FreeDirections(eq, options);
    std::vector<Vector6d> step;
    const bool solved = DampedStep(eq, free, damping, &step);
    const auto moved = solved ? Retract(out.X_W_C, step, scale) : out.X_W_C;
    const double cost = solved ? TotalCost(moved, edges, priors) : out.final_cost;
    if (solved && cost <= out.final_cost) {
      const double decrease = out.final_cost - cost;
      out.X_W_C = moved;
      out.final_cost = cost;
      out.converged =
          LargestStep(step) < options.converged_step || decrease <= kConvergedCostFraction * cost;
      damping = std::max(kMinDamping, damping / 10.0);
    } else if (damping >= kMaxDamping) {
      out.converged = true;  // no step lowers the cost: a minimum to rounding
    } else {
      damping *= 10.0;
    }
  }
  return out;
}

}  // namespace foothold
