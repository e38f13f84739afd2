// Registering 50 real Kinect depth frames of Microsoft's 7-Scenes dataset (frames 150 to 199 of
// one sequence, used when present, not shipped) frame to map from 2 cm and 1 deg off their
// reference poses (docs/LOCALISATION.md, "Real depth frames").
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "foothold/base/geometry.h"
#include "foothold/io/frame_folder.h"
#include "foothold/perception/frame_registration.h"
#include "foothold/perception/pose_fusion.h"

namespace foothold {
namespace {

const std::string kDir = std::string(FOOTHOLD_SHARED_DATA_DIR) + "/rgbd_frames/seven_scenes";
constexpr int kFirst = 150, kCount = 50;

std::string Name(int frame, const char* suffix) {
  std::ostringstream out;
  out << "frame-" << std::setw(6) << std::setfill('0') << frame << suffix;
  return out.str();
}

// A 4 x 4 camera-to-world matrix of the dataset (optical frame).
Eigen::Isometry3d ReadPose(const std::string& path) {
  std::ifstream in(path);
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) in >> m(k / 4, k % 4);
  EXPECT_TRUE(in.good()) << path;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = m.topLeftCorner<3, 3>();
  X.translation() = m.topRightCorner<3, 1>();
  return X;
}

DepthIntrinsics ReadIntrinsics(const std::string& path) {
  std::ifstream in(path);
  Eigen::Matrix3d K;
  for (int k = 0; k < 9; ++k) in >> K(k / 3, k % 3);
  EXPECT_TRUE(in.good()) << path;
  return {K(0, 0), K(1, 1), K(0, 2), K(1, 2)};
}

// The reference pose moved 2 cm and turned 1 deg about each world axis, the signs alternating
// from frame to frame and from axis to axis.
Eigen::Isometry3d Perturbed(const Eigen::Isometry3d& X, int k) {
  PoseDelta d;
  for (int a = 0; a < 3; ++a) {
    const double sign = (k + a) % 2 == 0 ? 1.0 : -1.0;
    d(a) = 0.02 * sign;
    d(3 + a) = DegToRad(1.0) * sign;
  }
  return ApplyPoseDelta(X, d);
}

struct Frames {
  std::vector<Eigen::Isometry3d> reference;
  std::unique_ptr<FrameFolder> folder;
};

Frames Load() {
  Frames out;
  const DepthCamera camera{ReadIntrinsics(kDir + "/camera-intrinsics.txt"), 0.001};
  std::vector<FramePose> poses;
  for (int k = 0; k < kCount; ++k) {
    const Eigen::Isometry3d X = ReadPose(kDir + "/" + Name(kFirst + k, ".pose.txt"));
    out.reference.push_back(X);
    FramePose f;
    f.file = Name(kFirst + k, ".depth.png");
    f.depth = camera;
    f.truth = PoseToArray(X);
    f.initial = PoseToArray(k == 0 ? X : Perturbed(X, k));
    poses.push_back(f);
  }
  out.folder = std::make_unique<FrameFolder>(kDir, poses, "7-Scenes frames");
  return out;
}

struct Error {
  double m, deg;
};

Error ErrorOf(const Eigen::Isometry3d& X, const Eigen::Isometry3d& reference) {
  const PoseDelta d = PoseDeltaBetween(reference, X);
  return {d.head<3>().norm(), RadToDeg(d.tail<3>().norm())};
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double Max(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

// Frames 1 .. 49: error after registration, verdict, and the calibration constant of the
// information (the error along each constrained eigen-direction times the square root of its
// eigenvalue, in RegistrationOptions units; the largest of the frame's).
struct Summary {
  std::vector<double> m, deg, rmse, constant;
  std::vector<int> free_directions;
  int rejected{0};
  std::string reasons;
};

double InformationConstant(const RegistrationResult& r, const RegistrationOptions& o,
                           const Eigen::Isometry3d& reference) {
  const PoseDelta d = PoseDeltaBetween(reference, r.X_W_C);
  Eigen::Matrix<double, 6, 1> s;  // rotation first, scaled
  s << d.tail<3>() / DegToRad(o.scale_deg), d.head<3>() / o.scale_m;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(r.information_matrix);
  double worst = 0.0;
  for (int k = 0; k < 6; ++k) {
    const double l = eig.eigenvalues()(k);
    if (l >= o.min_information) {
      worst = std::max(worst, std::abs(eig.eigenvectors().col(k).dot(s)) * std::sqrt(l));
    }
  }
  return worst;
}

void Record(const RegistrationResult& r, const RegistrationOptions& o,
            const Eigen::Isometry3d& reference, Summary* s) {
  const Error e = ErrorOf(r.X_W_C, reference);
  s->m.push_back(e.m);
  s->deg.push_back(e.deg);
  s->rmse.push_back(r.rmse_m);
  s->free_directions.push_back(r.free_directions);
  if (r.accepted) {
    s->constant.push_back(InformationConstant(r, o, reference));
  } else {
    ++s->rejected;
    s->reasons += r.reason + "\n";
  }
}

// Frame to map: the first frame at its reference pose defines the map, every next one is
// registered to the frames accepted before it (FrameRegistrar). With `at_reference`, each frame
// is registered to a map of the frames before it placed at their reference poses instead: the
// registration's own error, without the drift of the map.
Summary Register(Frames& frames, const RegistrationOptions& options, bool at_reference) {
  FrameRegistrar registrar(options);
  RegistrationTarget reference_map(options);
  Summary s;
  for (int k = 0; k < kCount; ++k) {
    const FramePoints points = frames.folder->Load(k);
    const Eigen::Isometry3d initial = PoseFromArray(frames.folder->poses()[k].initial);
    if (!at_reference) {
      const RegistrationResult r = registrar.Add(points.points_C, initial);
      if (k > 0) Record(r, options, frames.reference[k], &s);
      continue;
    }
    if (k > 0) {
      Record(RegisterFrame(reference_map, points.points_C, initial, options), options,
             frames.reference[k], &s);
    }
    std::vector<Eigen::Vector3d> points_W;
    for (const Eigen::Vector3d& p : points.points_C) points_W.push_back(frames.reference[k] * p);
    reference_map.Add(points_W);
  }
  return s;
}

void Print(const char* what, const Summary& s) {
  std::printf(
      "%s: error median %.4f m %.3f deg, max %.4f m %.3f deg; rejected %d of %d; rmse %.4f to "
      "%.4f m; free directions %d to %d; information constant median %.2f max %.2f\n",
      what, Median(s.m), Median(s.deg), Max(s.m), Max(s.deg), s.rejected, kCount - 1,
      *std::min_element(s.rmse.begin(), s.rmse.end()), Max(s.rmse),
      *std::min_element(s.free_directions.begin(), s.free_directions.end()),
      *std::max_element(s.free_directions.begin(), s.free_directions.end()),
      s.constant.empty() ? 0.0 : Median(s.constant), s.constant.empty() ? 0.0 : Max(s.constant));
}

// The options for a Kinect v1 (docs/LOCALISATION.md, "Real depth frames"): its depth steps of
// z^2 / (8 f b) (1.1 cm at 2 m, 2.4 cm at 2.9 m) need a wider normal disc, kernel and residual
// limit than the simulated TOF camera's 4 mm.
RegistrationOptions KinectOptions() {
  RegistrationOptions o;
  o.normal_radius_m = 0.10;
  o.tukey_floor_m = 0.04;
  o.max_rmse_m = 0.02;
  return o;
}

bool HaveFrames() {
  return std::filesystem::exists(kDir + "/camera-intrinsics.txt");
}

TEST(RgbdRegistration, SevenScenesFramesWithTheKinectOptionsMeetTheTarget) {
  if (!HaveFrames()) GTEST_SKIP() << "the 7-Scenes frames are not in " << kDir;
  Frames frames = Load();
  const Summary s = Register(frames, KinectOptions(), false);
  Print("Kinect options, frame to map", s);
  EXPECT_LE(Median(s.m), 0.01);
  EXPECT_LE(Median(s.deg), 0.5);
  EXPECT_LE(s.rejected, (kCount - 1) / 10) << s.reasons;
}

// The registration alone, against a map at the reference poses: well within the target, and the
// information bounds its error as on the simulated scenes (constant about 1 at the median).
TEST(RgbdRegistration, SevenScenesFramesAgainstTheReferenceMap) {
  if (!HaveFrames()) GTEST_SKIP() << "the 7-Scenes frames are not in " << kDir;
  Frames frames = Load();
  const Summary s = Register(frames, KinectOptions(), true);
  Print("Kinect options, map at the reference poses", s);
  EXPECT_LE(Median(s.m), 0.008);
  EXPECT_LE(Median(s.deg), 0.3);
  EXPECT_EQ(s.rejected, 0) << s.reasons;
  EXPECT_LE(Median(s.constant), 2.0);
}

}  // namespace
}  // namespace foothold
