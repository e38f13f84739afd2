// The pose graph solver on cases with known answers (foothold/perception/pose_graph.h).
#include "foothold/perception/pose_graph.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"

namespace foothold {
namespace {

using Poses = std::vector<Eigen::Isometry3d>;

Eigen::Isometry3d Pose(double x, double y, double z, double rx, double ry, double rz) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// X moved on the left by (w, v): rotation vector w [rad] about X's origin, translation v [m].
Eigen::Isometry3d Moved(const Eigen::Isometry3d& X, const Eigen::Vector3d& w,
                        const Eigen::Vector3d& v) {
  Eigen::Isometry3d out = X;
  if (w.norm() > 0.0) out.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()) * X.linear();
  out.translation() += v;
  return out;
}

double TranslationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

double RotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// Five poses along a curved, climbing path of a camera looking down and ahead.
Poses TruePath() {
  Poses out;
  for (int k = 0; k < 5; ++k) {
    out.push_back(Pose(0.4 * k, 0.1 * k * k, 0.6 + 0.05 * k, DegToRad(-120.0 + 3.0 * k),
                       DegToRad(2.0 * k), DegToRad(-90.0 + 10.0 * k)));
  }
  return out;
}

PoseGraphEdge ExactEdge(const Poses& truth, int from, int to, const PoseMatrix6& information) {
  PoseGraphEdge e;
  e.from = from;
  e.to = to;
  e.X_from_to =
      truth[static_cast<std::size_t>(from)].inverse() * truth[static_cast<std::size_t>(to)];
  e.information = information;
  return e;
}

PoseMatrix6 Diagonal(double rotation, double translation) {
  PoseMatrix6 m = PoseMatrix6::Zero();
  m.diagonal() << rotation, rotation, rotation, translation, translation, translation;
  return m;
}

// Every start pose but the anchor moved by up to 10 cm and 6 deg in a random direction.
Poses Perturbed(const Poses& truth, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Poses out = truth;
  for (std::size_t k = 1; k < out.size(); ++k) {
    const Eigen::Vector3d w(u(rng), u(rng), u(rng)), v(u(rng), u(rng), u(rng));
    out[k] = Moved(truth[k], DegToRad(6.0) * w.normalized(), 0.1 * v.normalized());
  }
  return out;
}

// A chain of exact relative poses (with a loop closure back to the anchor) and full information
// recovers every pose to 1e-9 from starts 10 cm and 6 deg off.
TEST(PoseGraph, ExactChainRecoversThePoses) {
  const Poses truth = TruePath();
  std::vector<PoseGraphEdge> edges;
  for (int k = 0; k + 1 < 5; ++k) edges.push_back(ExactEdge(truth, k, k + 1, Diagonal(1e6, 1e6)));
  edges.push_back(ExactEdge(truth, 0, 4, Diagonal(1e4, 4e4)));
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const PoseGraphResult r = SolvePoseGraph(Perturbed(truth, seed), edges, {});
    EXPECT_TRUE(r.converged);
    EXPECT_LT(r.iterations, 20);
    EXPECT_GT(r.initial_cost, 1.0);
    EXPECT_LT(r.final_cost, 1e-18);
    for (std::size_t k = 0; k < truth.size(); ++k) {
      EXPECT_LT(TranslationError(r.X_W_C[k], truth[k]), 1e-9) << "node " << k;
      EXPECT_LT(RotationError(r.X_W_C[k], truth[k]), 1e-9) << "node " << k;
    }
  }
}

// The anchor (node 0) is held at its start even when an edge pulls it.
TEST(PoseGraph, NodeZeroIsHeld) {
  const Poses truth = TruePath();
  Poses start = truth;
  start[0] = Moved(truth[0], Eigen::Vector3d(0.0, 0.0, 0.05), Eigen::Vector3d(0.1, 0.0, 0.0));
  const PoseGraphResult r = SolvePoseGraph(start, {ExactEdge(truth, 0, 1, Diagonal(1e6, 1e6))}, {});
  EXPECT_TRUE(r.X_W_C[0].isApprox(start[0], 1e-15));
  // Node 1 follows the anchor: the relative pose is the measured one.
  const Eigen::Isometry3d rel = r.X_W_C[0].inverse() * r.X_W_C[1];
  const Eigen::Isometry3d measured = truth[0].inverse() * truth[1];
  EXPECT_LT(TranslationError(rel, measured), 1e-9);
  EXPECT_LT(RotationError(rel, measured), 1e-9);
}

// A node with a prior and no edge ends at the prior; an edge and a prior of equal weight on one
// translation meet half-way.
TEST(PoseGraph, PriorOnlyNodeEndsAtItsPriorAndPriorsWeighAgainstEdges) {
  const Poses truth = TruePath();
  const Eigen::Isometry3d prior_pose =
      Moved(truth[2], Eigen::Vector3d(0.01, -0.02, 0.03), Eigen::Vector3d(0.02, -0.01, 0.04));
  PosePrior prior{2, prior_pose, PoseMatrix6::Identity() * 1e-6};
  const PoseGraphResult alone = SolvePoseGraph(truth, {}, {prior});
  EXPECT_LT(TranslationError(alone.X_W_C[2], prior_pose), 1e-9);
  EXPECT_LT(RotationError(alone.X_W_C[2], prior_pose), 1e-9);
  EXPECT_TRUE(alone.X_W_C[1].isApprox(truth[1], 1e-15));  // nothing acts on node 1

  // Node 1: an edge from node 0 measures z = 0 relative to the truth with variance 1 mm^2, a
  // prior puts it 2 cm higher with the same variance: the solution is 1 cm higher. The edge
  // measures the translation along the world z (in node 0's axes: R0^T z) only.
  PoseGraphEdge edge = ExactEdge(truth, 0, 1, PoseMatrix6::Zero());
  const Eigen::Vector3d z0 = truth[0].linear().transpose() * Eigen::Vector3d::UnitZ();
  edge.information.bottomRightCorner<3, 3>() = 1e6 * z0 * z0.transpose();
  PoseMatrix6 covariance = PoseMatrix6::Identity() * 1e6;  // ROS order: x, y, z, rx, ry, rz
  covariance(2, 2) = 1e-6;
  const PosePrior high{1, Moved(truth[1], Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.02)),
                       covariance};
  const PoseGraphResult both = SolvePoseGraph(truth, {edge}, {high});
  EXPECT_NEAR(both.X_W_C[1].translation().z(), truth[1].translation().z() + 0.01, 1e-9);
  EXPECT_NEAR(both.X_W_C[1].translation().x(), truth[1].translation().x(), 1e-9);
}

// A prior's covariance is in ROS order, translation first: a tight variance on x and on the
// rotation about the world's z pulls exactly those to the prior, and the rest stays.
TEST(PoseGraph, PriorCovarianceIsTranslationFirstAndOnTheLeft) {
  const Poses truth = TruePath();
  const Eigen::Isometry3d target =
      Moved(truth[3], Eigen::Vector3d(0.0, 0.0, 0.02), Eigen::Vector3d(0.03, 0.0, 0.0));
  PoseMatrix6 covariance = PoseMatrix6::Identity() * 1e8;
  covariance(0, 0) = 1e-8;  // x
  covariance(5, 5) = 1e-8;  // rotation about the world's z
  const PoseGraphResult r = SolvePoseGraph(truth, {}, {{3, target, covariance}});
  EXPECT_NEAR(r.X_W_C[3].translation().x(), target.translation().x(), 1e-6);
  EXPECT_NEAR(r.X_W_C[3].translation().y(), truth[3].translation().y(), 1e-6);
  EXPECT_NEAR(r.X_W_C[3].translation().z(), truth[3].translation().z(), 1e-6);
  // The rotation moved by 0.02 rad about the world's z, on the left.
  const Eigen::AngleAxisd d(r.X_W_C[3].linear() * truth[3].linear().transpose());
  EXPECT_NEAR(d.angle(), 0.02, 1e-6);
  EXPECT_NEAR(std::abs(d.axis().z()), 1.0, 1e-6);
}

// An edge that measures only some directions (a floor: the height and the two tilts in the
// world) moves the node only in those; the position along the floor and the yaw keep the start.
TEST(PoseGraph, EdgeMovesOnlyTheDirectionsItConstrains) {
  const Poses truth = TruePath();
  // The floor's constrained directions in node 0's axes: rotations about the world's x and y,
  // the translation along the world's z.
  const Eigen::Matrix3d R0T = truth[0].linear().transpose();
  PoseMatrix6 information = PoseMatrix6::Zero();
  for (const Eigen::Vector3d axis : {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}) {
    information.topLeftCorner<3, 3>() += 1e6 * R0T * axis * (R0T * axis).transpose();
  }
  information.bottomRightCorner<3, 3>() =
      1e6 * (R0T * Eigen::Vector3d::UnitZ()) * (R0T * Eigen::Vector3d::UnitZ()).transpose();
  Poses start = truth;
  // Off in every direction: 5 cm along each axis, 3 deg about each axis.
  start[1] =
      Moved(truth[1], Eigen::Vector3d::Constant(DegToRad(3.0)), Eigen::Vector3d::Constant(0.05));
  const PoseGraphResult r = SolvePoseGraph(start, {ExactEdge(truth, 0, 1, information)}, {});
  const Eigen::Isometry3d& X = r.X_W_C[1];
  // Height and tilt back to the truth: the camera's z axis (and every axis) has the true
  // inclination, and the height is the true one.
  EXPECT_NEAR(X.translation().z(), truth[1].translation().z(), 1e-9);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(X.linear()(2, c), truth[1].linear()(2, c), 1e-9) << "column " << c;
  }
  // x and y keep the start; the yaw keeps the start's (3 deg about the world's z, to first
  // order in the tilt).
  EXPECT_NEAR(X.translation().x(), start[1].translation().x(), 1e-9);
  EXPECT_NEAR(X.translation().y(), start[1].translation().y(), 1e-9);
  const Eigen::AngleAxisd d(X.linear() * truth[1].linear().transpose());
  EXPECT_NEAR((d.angle() * d.axis()).z(), DegToRad(3.0), 1e-3);
  EXPECT_NEAR(d.angle(), DegToRad(3.0), 1e-3);
}

TEST(PoseGraph, BadInputNamesTheEdgePriorOrNode) {
  const Poses truth = TruePath();
  const auto message = [&](const std::vector<PoseGraphEdge>& edges,
                           const std::vector<PosePrior>& priors) {
    try {
      SolvePoseGraph(truth, edges, priors);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PoseGraphEdge outside = ExactEdge(truth, 0, 1, Diagonal(1, 1));
  outside.to = 7;
  EXPECT_EQ(message({outside}, {}),
            "pose graph edge 0 (node 0 to node 7) names a node outside 0 .. 4");
  PoseGraphEdge self = ExactEdge(truth, 2, 2, Diagonal(1, 1));
  EXPECT_EQ(message({self}, {}), "pose graph edge 0 (node 2 to node 2) joins a node to itself");
  PoseGraphEdge asymmetric = ExactEdge(truth, 0, 1, Diagonal(1, 1));
  asymmetric.information(0, 1) = 0.5;
  EXPECT_EQ(message({asymmetric}, {}),
            "pose graph edge 0 (node 0 to node 1): the information is not symmetric");
  PoseGraphEdge negative = ExactEdge(truth, 0, 1, Diagonal(-1, 1));
  EXPECT_EQ(message({negative}, {}),
            "pose graph edge 0 (node 0 to node 1): the information has a negative eigenvalue");
  EXPECT_EQ(message({}, {{1, truth[1], PoseMatrix6::Zero()}}),
            "pose graph prior 0 (node 1): the covariance is not positive definite");
  Poses bad = truth;
  bad[3].linear() *= 2.0;
  try {
    SolvePoseGraph(bad, {}, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "pose graph node 3: the start pose is not finite or its rotation is not a "
                 "rotation");
  }
  PoseGraphOptions options;
  options.max_iterations = 0;
  EXPECT_THROW(SolvePoseGraph(truth, {}, {}, options), UsageError);
}

}  // namespace
}  // namespace foothold
