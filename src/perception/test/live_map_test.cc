#include "foothold/perception/live_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "foothold/base/geometry.h"

namespace foothold {
namespace {

// A room corner: the floor z = 0, a wall x = 3 facing the robot and a wall y = 1.2 beside it,
// each a lattice of points 2 cm apart; the points the camera at X_W_C sees within 4 m, in C.
std::vector<Eigen::Vector3d> CornerFrame(const Eigen::Isometry3d& X_W_C) {
  std::vector<Eigen::Vector3d> points_W;
  for (double a = -1.2; a <= 3.0; a += 0.02) {
    for (double b = -1.2; b <= 1.2; b += 0.02) points_W.emplace_back(a, b, 0.0);  // floor
  }
  for (double b = -1.2; b <= 1.2; b += 0.02) {
    for (double z = 0.0; z <= 1.0; z += 0.02) points_W.emplace_back(3.0, b, z);  // wall ahead
  }
  for (double a = -1.2; a <= 3.0; a += 0.02) {
    for (double z = 0.0; z <= 1.0; z += 0.02) points_W.emplace_back(a, 1.2, z);  // wall beside
  }
  std::vector<Eigen::Vector3d> points_C;
  const Eigen::Isometry3d X_C_W = X_W_C.inverse();
  for (const Eigen::Vector3d& p : points_W) {
    const Eigen::Vector3d q = X_C_W * p;
    if (q.z() > 0.1 && q.norm() < 4.0 && std::abs(q.x()) < q.z() && std::abs(q.y()) < q.z()) {
      points_C.push_back(q);
    }
  }
  return points_C;
}

// The camera 0.5 m up, looking along x and 30 deg down, turned 20 deg towards the side wall.
Eigen::Isometry3d CameraInBody() {
  Eigen::Isometry3d X_B_C = Eigen::Isometry3d::Identity();
  const Eigen::Matrix3d optical_to_body =
      (Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();  // z forward, x right
  X_B_C.linear() = Eigen::AngleAxisd(DegToRad(20), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(DegToRad(30), Eigen::Vector3d::UnitY()) * optical_to_body;
  X_B_C.translation() = Eigen::Vector3d(0.3, 0, 0.5);
  return X_B_C;
}

LiveMapOptions CornerOptions(bool register_frames) {
  LiveMapOptions o;
  o.X_B_C = CameraInBody();
  o.grid.origin = Eigen::Vector2d(-1.5, -1.5);
  o.grid.resolution_m = 0.02;
  o.grid.cols = 250;
  o.grid.rows = 150;
  o.register_frames = register_frames;
  return o;
}

Eigen::Isometry3d BodyAt(double x) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, 0, 0);
  return X;
}

PoseCovariance IncrementCovariance() {
  PoseDelta v;
  v << 1e-4, 1e-4, 1e-6, 1e-6, 1e-6, 1e-4;
  return v.asDiagonal();
}

// Walks 1 m in 10 cm steps along x with odometry that overstates each step by 5 %.
LiveMap WalkCorner(bool register_frames, double* final_error_m) {
  LiveMap live(CornerOptions(register_frames));
  Eigen::Isometry3d increment = BodyAt(0.1 * 1.05);
  for (int k = 0; k <= 10; ++k) {
    LiveFrame f;
    f.time_s = 0.1 * k;
    f.camera = "test camera";
    f.points_C = CornerFrame(BodyAt(0.1 * k) * CameraInBody());
    if (k > 0) live.AddOdometry(f.time_s, increment, IncrementCovariance());
    live.AddFrame(f);
  }
  *final_error_m = (live.pose().translation() - BodyAt(1.0).translation()).norm();
  return live;
}

TEST(LiveMap, RegistrationRemovesTheOdometrysDrift) {
  double odometry_error = 0.0, camera_error = 0.0;
  const LiveMap odometry = WalkCorner(false, &odometry_error);
  const LiveMap camera = WalkCorner(true, &camera_error);
  EXPECT_NEAR(odometry_error, 0.05, 1e-9);  // ten steps of 5 mm
  EXPECT_LT(camera_error, 0.005);
  EXPECT_EQ(camera.rejected_frames(), 0);
  EXPECT_EQ(camera.gated_frames(), 0);
  EXPECT_EQ(camera.frames(), 11);
  // The filter's covariance shrinks with the registrations and grows without them.
  EXPECT_LT(camera.covariance()(0, 0), odometry.covariance()(0, 0));
  EXPECT_NEAR(odometry.covariance()(0, 0), 10 * 1e-4, 1e-12);
}

TEST(LiveMap, RelativeSigmaOfTheFirstFrameIsTheBeliefsWithDeadReckoning) {
  double error = 0.0;
  const LiveMap live = WalkCorner(false, &error);
  // The first frame defines M (its pose is exact): what it measured is as uncertain relative to
  // the robot as the robot's belief itself; the last frame's points are exact relative to it.
  const PoseCovariance P = live.covariance();
  const Eigen::Vector3d here = live.pose().translation();
  EXPECT_NEAR(live.RelativeSigma(10, here), 0.0, 1e-12);
  EXPECT_NEAR(live.RelativeSigma(0, here), std::sqrt(P(0, 0) + P(1, 1)), 1e-12);
  // A point 2 m ahead adds the yaw's lever arm of the last frame's pose relative to frame 5's.
  EXPECT_GT(live.RelativeSigma(5, here + Eigen::Vector3d(2, 0, 0)), live.RelativeSigma(5, here));
  std::vector<int> last_frame;
  const ElevationMap map =
      live.MapSeenFrom(Eigen::Isometry3d::Identity(), live.map().map().geometry(), &last_frame);
  // Every measured cell names the last frame that put a point in it, the others none.
  int measured = 0;
  for (std::size_t c = 0; c < last_frame.size(); ++c) {
    const CellIndex cell{static_cast<int>(c % map.geometry().cols),
                         static_cast<int>(c / map.geometry().cols)};
    if (map.valid(cell)) {
      ++measured;
      EXPECT_GE(last_frame[c], 0);
      EXPECT_LT(last_frame[c], 11);
    } else {
      EXPECT_EQ(last_frame[c], -1);
    }
  }
  EXPECT_GT(measured, 1000);
  EXPECT_EQ(live.kept_frames(), 11u);
}

TEST(LiveMap, MisuseIsATypedError) {
  LiveMap live(CornerOptions(true));
  EXPECT_THROW(live.pose(), LiveMapError);
  EXPECT_THROW(live.map(), LiveMapError);
  EXPECT_THROW(live.AddOdometry(0.0, BodyAt(0.1), IncrementCovariance()), LiveMapError);
  const std::string camera_a = "camera a", camera_b = "camera b";
  LiveFrame f;
  f.time_s = 1.0;
  f.camera = camera_a;
  f.points_C = CornerFrame(CameraInBody());
  f.X_M_B_guess = BodyAt(0);
  EXPECT_THROW(live.AddFrame(f), LiveMapError);  // a guess without covariance
  f.X_M_B_guess.reset();
  live.AddFrame(f);
  f.camera = camera_b;
  EXPECT_THROW(live.AddFrame(f), LiveMapError);
  f.camera = camera_a;
  f.time_s = 0.5;
  EXPECT_THROW(live.AddFrame(f), LiveMapError);
  Eigen::Isometry3d nan = BodyAt(0);
  nan.translation().x() = NAN;
  EXPECT_THROW(live.AddOdometry(2.0, nan, IncrementCovariance()), LiveMapError);
  try {
    live.AddOdometry(0.2, BodyAt(0.1), IncrementCovariance());
    FAIL();
  } catch (const LiveMapError& e) {
    EXPECT_NE(std::strstr(e.what(), "time goes backwards"), nullptr) << e.what();
  }
}

}  // namespace
}  // namespace foothold
