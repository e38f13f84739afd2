// Frames registered in a pose graph (foothold/perception/graph_registration.h) on sampled floor
// patches whose poses are known; the simulated camera's scans are in src/simulation/test.
#include "foothold/perception/graph_registration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

using Poses = std::vector<Eigen::Isometry3d>;

// A camera 1 m above the floor looking straight down, its centre over (x, y).
Eigen::Isometry3d Looking(double x, double y) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(DegToRad(180.0), Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, 1.0);
  return X;
}

// The floor's points under a camera at X (a 1 m x 1 m patch, 2 mm noise), in its frame.
std::vector<Eigen::Vector3d> Patch(const Eigen::Isometry3d& X, std::uint64_t seed) {
  const Eigen::Vector3d c = X.translation();
  const auto floor = MakeFlatTerrain(0.0, {c.x() - 0.5, c.x() + 0.5, c.y() - 0.5, c.y() + 0.5});
  SampleOptions sample;
  sample.density_per_m2 = 10000.0;
  sample.noise_sigma_m = 0.002;
  sample.seed = seed;
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : SampleTerrain(*floor, sample).points) {
    out.push_back(X.inverse() * p);
  }
  return out;
}

// X moved 3 cm along x and 2 cm up, tilted by 1 deg about x and turned by 2 deg about z (on the
// left, about its centre).
Eigen::Isometry3d Off(const Eigen::Isometry3d& X) {
  Eigen::Isometry3d out = X;
  out.linear() = (Eigen::AngleAxisd(DegToRad(2.0), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(DegToRad(1.0), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix() *
                 X.linear();
  out.translation() += Eigen::Vector3d(0.03, 0.0, 0.02);
  return out;
}

// Frames 0-5 along a strip of floor 0.2 m apart; frames 6 and 7 side by side 3 m away, seeing
// nothing of the others.
struct Frames {
  std::vector<std::vector<Eigen::Vector3d>> points_C;
  Poses truth, initial;
};

Frames FloorFrames() {
  Frames out;
  std::vector<Eigen::Vector2d> centres;
  for (int k = 0; k < 6; ++k) centres.emplace_back(0.2 * k, 0.0);
  centres.emplace_back(3.5, 0.0);
  centres.emplace_back(3.7, 0.0);
  for (std::size_t k = 0; k < centres.size(); ++k) {
    out.truth.push_back(Looking(centres[k].x(), centres[k].y()));
    out.points_C.push_back(Patch(out.truth.back(), k + 1));
    out.initial.push_back(k == 0 ? out.truth.back() : Off(out.truth.back()));
  }
  return out;
}

// The angle between the optical axes of a and b [deg]: the tilt of one against the other.
double TiltDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double c = a.linear().col(2).dot(b.linear().col(2));
  return RadToDeg(std::acos(std::min(1.0, c)));
}

// A floor fixes the height and the tilts of every frame linked to frame 0; the position along it
// and the yaw keep the initial pose. The two frames far away are linked only to each other.
TEST(GraphRegistrationFloor, HeightAndTiltsFollowTheFloorIslandsAreIsolated) {
  const Frames f = FloorFrames();
  const GraphRegistrationResult r = RegisterFramesAsGraph(f.points_C, f.initial, {});
  ASSERT_EQ(r.frames.size(), 8u);
  EXPECT_EQ(r.frames[0].status, GraphFrameStatus::kMapFrame);
  EXPECT_EQ(r.registered, 5);
  EXPECT_EQ(r.isolated, 2);
  EXPECT_EQ(r.rejected, 0);
  for (std::size_t k = 1; k < 6; ++k) {
    const GraphFrame& g = r.frames[k];
    ASSERT_EQ(g.status, GraphFrameStatus::kRegistered) << "frame " << k << ": " << g.reason;
    EXPECT_GE(g.edges, 1);
    EXPECT_NEAR(g.X_W_C.translation().z(), 1.0, 0.002) << "frame " << k;
    EXPECT_LT(TiltDeg(g.X_W_C, f.truth[k]), 0.1) << "frame " << k;
    // Along the floor: the initial pose's position and yaw.
    EXPECT_NEAR(g.X_W_C.translation().x(), f.initial[k].translation().x(), 1e-3) << "frame " << k;
    EXPECT_NEAR(g.X_W_C.translation().y(), f.initial[k].translation().y(), 1e-3) << "frame " << k;
  }
  for (std::size_t k = 6; k < 8; ++k) {
    const GraphFrame& g = r.frames[k];
    EXPECT_EQ(g.status, GraphFrameStatus::kIsolated) << "frame " << k;
    EXPECT_EQ(g.reason, "its edges link it only to frames that are not linked to the map frame");
    EXPECT_TRUE(g.X_W_C.isApprox(f.initial[k], 1e-12))
        << "an isolated frame keeps its initial pose";
  }
  EXPECT_TRUE(r.frames[6].keyframe) << "new ground starts a keyframe";
}

// A prior anchors the island: its frames are registered, at the height their prior gives.
TEST(GraphRegistrationFloor, APriorAnchorsAFrameNotLinkedToTheMapFrame) {
  const Frames f = FloorFrames();
  std::vector<std::optional<PoseMatrix6>> priors(f.initial.size());
  PoseMatrix6 covariance = PoseMatrix6::Zero();  // x, y, z [m^2], then rotations [rad^2]
  covariance.diagonal() << 1e-4, 1e-4, 1e-6, 1e-6, 1e-6, 1e-4;
  priors[6] = covariance;
  const GraphRegistrationResult r = RegisterFramesAsGraph(f.points_C, f.initial, priors);
  EXPECT_EQ(r.isolated, 0);
  ASSERT_EQ(r.frames[6].status, GraphFrameStatus::kRegistered) << r.frames[6].reason;
  ASSERT_EQ(r.frames[7].status, GraphFrameStatus::kRegistered) << r.frames[7].reason;
  // Frame 6 stays at its prior (its initial pose: 2 cm high); frame 7 follows it on the floor.
  EXPECT_NEAR(r.frames[6].X_W_C.translation().z(), f.initial[6].translation().z(), 1e-3);
  EXPECT_NEAR(r.frames[7].X_W_C.translation().z(), r.frames[6].X_W_C.translation().z(), 0.003);
  EXPECT_LT(TiltDeg(r.frames[7].X_W_C, r.frames[6].X_W_C), 0.1);
}

// A frame the registration cannot place (its points far from every other frame's and no later
// frame overlapping it) is rejected with the reason.
TEST(GraphRegistrationFloor, AFrameWithNoAcceptedRegistrationIsRejected) {
  Frames f = FloorFrames();
  f.points_C.resize(7);
  f.truth.resize(7);
  f.initial.resize(7);
  const GraphRegistrationResult r = RegisterFramesAsGraph(f.points_C, f.initial, {});
  EXPECT_EQ(r.frames[6].status, GraphFrameStatus::kRejected);
  EXPECT_EQ(r.frames[6].reason, "it overlaps no earlier keyframe and no later frame");
  EXPECT_EQ(r.rejected, 1);
}

TEST(GraphRegistrationFloor, BadInputIsOneSentence) {
  const Frames f = FloorFrames();
  Poses two(f.initial.begin(), f.initial.begin() + 2);
  try {
    RegisterFramesAsGraph(f.points_C, two, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "graph registration: 8 frames, 2 initial poses and 0 prior covariances; give one "
                 "pose per frame and one covariance (or none) per frame");
  }
  std::vector<std::optional<PoseMatrix6>> priors(f.initial.size());
  priors[3] = PoseMatrix6::Zero();
  try {
    RegisterFramesAsGraph(f.points_C, f.initial, priors);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "pose graph prior 0 (node 3): the covariance is not positive definite");
  }
  GraphRegistrationOptions o;
  o.keyframe_overlap = 1.5;
  EXPECT_THROW(RegisterFramesAsGraph(f.points_C, f.initial, {}, o), UsageError);
}

// EdgeInformation keeps the eigen-directions of at least min_information and converts the
// scaled units (scale_deg, scale_m) to rad and m.
TEST(GraphRegistrationFloor, EdgeInformationKeepsTheConstrainedDirections) {
  RegistrationOptions o;
  RegistrationResult r;
  r.information_matrix.diagonal() << 100.0, 20.0, 1000.0, 5.0, 60.0, 49.9;
  const PoseMatrix6 info = EdgeInformation(r, o);
  const double rad = DegToRad(o.scale_deg), m = o.scale_m;
  Eigen::Matrix<double, 6, 1> expected;
  expected << 100.0 / (rad * rad), 0.0, 1000.0 / (rad * rad), 0.0, 60.0 / (m * m), 0.0;
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(info(k, k), expected(k), 1e-9 * expected.maxCoeff());
  EXPECT_LT((info - PoseMatrix6(info.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace foothold
