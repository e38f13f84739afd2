// Registering simulated TOF frames of the step scene to the map built from the frames before
// them (docs/LOCALISATION.md).
#include "foothold/perception/frame_registration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/simulation/tof_scan.h"
#include "foothold/simulation/world.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

// The frames of the default scan path over `terrain` (camera frame points and true poses).
struct Frames {
  std::vector<std::vector<Eigen::Vector3d>> points_C;
  std::vector<Eigen::Isometry3d> X_W_C;
};

Frames Capture(const Terrain& terrain, int count, const TofNoiseOptions& noise) {
  const RobotModel model = RobotModel::Paper();
  World world(model, terrain);
  const TofCameraParams params;
  const TofCamera camera(params);
  Frames out;
  TofFrame frame;
  std::uint64_t seed = 1;
  for (const Eigen::Isometry3d& base : DefaultScanPath(terrain, model, params, count)) {
    world.SetBasePose(base);
    const Eigen::Isometry3d X_W_C = world.BasePose() * params.X_B_C();
    camera.Capture(world, X_W_C, noise, seed++, &frame);
    out.points_C.push_back(frame.points_C);
    out.X_W_C.push_back(X_W_C);
  }
  return out;
}

std::vector<Eigen::Vector3d> ToWorld(const Eigen::Isometry3d& X,
                                     const std::vector<Eigen::Vector3d>& p) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(p.size());
  for (const Eigen::Vector3d& q : p) out.push_back(X * q);
  return out;
}

// The initial guess: the truth moved by `m` metres in a random direction and turned by `deg` about
// a random axis (through the camera).
Eigen::Isometry3d Perturbed(const Eigen::Isometry3d& X, double m, double deg,
                            std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d dt(n(rng), n(rng), n(rng)), axis(n(rng), n(rng), n(rng));
  Eigen::Isometry3d out = X;
  out.translation() += m * dt.normalized();
  out.linear() = Eigen::AngleAxisd(DegToRad(deg), axis.normalized()) * X.linear();
  return out;
}

struct PoseError {
  double m, deg;
};

PoseError ErrorOf(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d d = truth.inverse() * estimate;
  return {(estimate.translation() - truth.translation()).norm(),
          RadToDeg(Eigen::AngleAxisd(d.linear()).angle())};
}

// The error of `estimate` against `truth` in the directions `r` constrains: the error as a
// 6-vector (rotation vector about the camera centre, translation) with its components along the
// frame's free axes removed.
PoseError ConstrainedError(const RegistrationResult& r, const Eigen::Isometry3d& truth) {
  const RegistrationOptions o;
  Eigen::Matrix<double, 6, 1> sigma;  // the free axes are in the prior's units
  sigma << Eigen::Vector3d::Constant(DegToRad(o.scale_deg)), Eigen::Vector3d::Constant(o.scale_m);
  Eigen::Matrix<double, 6, 1> e;
  const Eigen::AngleAxisd d(r.X_W_C.linear() * truth.linear().transpose());
  e << d.angle() * d.axis(), r.X_W_C.translation() - truth.translation();
  e = e.cwiseQuotient(sigma);
  for (const auto& v : r.free_axes) e -= v.dot(e) * v;
  e = e.cwiseProduct(sigma);
  return {e.tail<3>().norm(), RadToDeg(e.head<3>().norm())};
}

// Registers every frame from the 5th on to the map of the frames before it (at their true
// poses) from `m` / `deg` of initial error; every accepted frame's error in the directions it
// constrains must be under 1 cm / 0.5 deg.
struct SweepResult {
  int full{0}, partial{0}, rejected{0};
  double worst_m{0.0}, worst_deg{0.0};  // frames that constrain every direction
  double worst_free_m{0.0};             // the whole error of partly constrained frames
  int by_free[7]{};
  double worst_constrained_m{0.0}, worst_constrained_deg{0.0};  // every accepted frame // accepted
                                                                // frames by their free directions
};

SweepResult Sweep(const Terrain& terrain, int count, double m, double deg) {
  const Frames frames = Capture(terrain, count, TofNoiseOptions::All());
  RegistrationTarget target;
  std::mt19937_64 rng(2019);
  SweepResult out;
  for (std::size_t k = 0; k < frames.X_W_C.size(); ++k) {
    if (k >= 4) {
      const Eigen::Isometry3d guess = Perturbed(frames.X_W_C[k], m, deg, rng);
      const RegistrationResult r = RegisterFrame(target, frames.points_C[k], guess);
      if (!r.accepted) {
        ++out.rejected;
        if (out.rejected <= 3) std::printf("frame %zu: %s\n", k, r.reason.c_str());
        EXPECT_TRUE(r.X_W_C.isApprox(guess)) << "a rejected frame keeps its initial guess";
      } else {
        const PoseError c = ConstrainedError(r, frames.X_W_C[k]);
        EXPECT_LT(c.m, 0.01) << terrain.name() << " frame " << k;
        EXPECT_LT(c.deg, 0.5) << terrain.name() << " frame " << k;
        ++out.by_free[r.free_directions];
        out.worst_constrained_m = std::max(out.worst_constrained_m, c.m);
        out.worst_constrained_deg = std::max(out.worst_constrained_deg, c.deg);
        if (r.free_directions == 0) {
          ++out.full;
          out.worst_m = std::max(out.worst_m, c.m);
          out.worst_deg = std::max(out.worst_deg, c.deg);
        } else {
          ++out.partial;
          out.worst_free_m = std::max(out.worst_free_m, ErrorOf(r.X_W_C, frames.X_W_C[k]).m);
        }
      }
    }
    target.Add(ToWorld(frames.X_W_C[k], frames.points_C[k]));
  }
  std::printf(
      "%s: %d frames constrain every direction (worst %.4f m, %.3f deg), %d leave some "
      "free (worst whole error %.4f m), %d rejected\n",
      terrain.name().c_str(), out.full, out.worst_m, out.worst_deg, out.partial, out.worst_free_m,
      out.rejected);
  std::printf("  worst error in the constrained directions %.4f m, %.3f deg\n",
              out.worst_constrained_m, out.worst_constrained_deg);
  for (int k = 0; k <= 6; ++k) std::printf("  %d free: %d frames\n", k, out.by_free[k]);
  return out;
}

int ConstrainingAtLeast(const SweepResult& r, int directions) {
  int n = 0;
  for (int k = 0; k <= 6 - directions; ++k) n += r.by_free[k];
  return n;
}

// The training terrain's blocks: from 5 cm / 3 deg every frame converges to under 1 cm / 0.5 deg
// in the directions it constrains, all camera noise models on, and the directions it leaves free
// keep the initial guess; most frames constrain four directions or more.
TEST(FrameRegistration, BlocksConvergeFromFiveCentimetresAndThreeDegrees) {
  const auto terrain = MakeTrainingTerrain(7);
  const SweepResult r = Sweep(*terrain, 30, 0.05, 3.0);
  EXPECT_EQ(r.rejected, 0);
  EXPECT_GE(ConstrainingAtLeast(r, 4), 20);
  EXPECT_LE(r.worst_free_m, 0.05 + 1e-3);
}

// The walk's step seen head-on: the floor fixes the height and the two tilts, the near riser the
// position across it; the position along the 2 m risers stays free. In the constrained
// directions every frame converges as on the blocks.
TEST(FrameRegistration, StepSceneConvergesInTheDirectionsItConstrains) {
  const auto terrain = MakeStepTerrain();
  const SweepResult r = Sweep(*terrain, 30, 0.05, 3.0);
  EXPECT_EQ(r.rejected, 0);
  EXPECT_EQ(ConstrainingAtLeast(r, 3), 26);
  EXPECT_GE(ConstrainingAtLeast(r, 4), 8);
  EXPECT_LE(r.worst_free_m, 0.05 + 1e-3);
}

// A frame of flat ground alone constrains three directions; one that sees nothing of the map is
// rejected and keeps its pose.
TEST(FrameRegistration, NoOverlapAndFlatGroundAreRejectedWithTheReason) {
  const auto flat = MakeFlatTerrain();
  const Frames frames = Capture(*flat, 10, TofNoiseOptions::None());
  RegistrationTarget target;
  target.Add(ToWorld(frames.X_W_C[0], frames.points_C[0]));
  // Flat ground fixes the height and the two tilts only.
  const RegistrationResult flat_r = RegisterFrame(target, frames.points_C[1], frames.X_W_C[1]);
  EXPECT_TRUE(flat_r.accepted) << flat_r.reason;
  EXPECT_EQ(flat_r.free_directions, 3);
  Eigen::Isometry3d far = frames.X_W_C[1];
  far.translation().x() += 20.0;
  RegistrationOptions wide;
  wide.max_correction_m = 100.0;
  const RegistrationResult none = RegisterFrame(target, frames.points_C[1], far, wide);
  EXPECT_FALSE(none.accepted);
  EXPECT_TRUE(none.X_W_C.isApprox(far));
  const RegistrationResult empty = RegisterFrame(RegistrationTarget(), frames.points_C[1], far);
  EXPECT_EQ(empty.reason, "the map holds no points to register to");
}

TEST(FrameRegistration, BadOptionsNameTheOption) {
  RegistrationOptions o;
  o.voxel_m = 0.0;
  try {
    o.Validate();
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "registration option voxel_m must be in (0, 1] m, got 0");
  }
}

// The calibration behind residual_sigma_m and min_information: registered from the truth with
// every direction free to move, each frame's error along each direction its information L
// constrains (L >= min_information) is below sqrt(min_information) / 6 / sqrt(L) scale units, so
// that every constrained direction is within a sixth of the scale (8 mm, 0.5 deg).
TEST(FrameRegistration, InformationBoundsTheErrorOnStepAndBlocks) {
  const RegistrationOptions defaults;
  Eigen::Matrix<double, 6, 1> scale;
  scale << Eigen::Vector3d::Constant(DegToRad(defaults.scale_deg)),
      Eigen::Vector3d::Constant(defaults.scale_m);
  double worst = 0.0;
  int directions = 0;
  for (int scene = 0; scene < 2; ++scene) {
    const auto terrain = scene == 0 ? MakeStepTerrain() : MakeTrainingTerrain(7);
    const Frames frames = Capture(*terrain, 24, TofNoiseOptions::All());
    RegistrationTarget target;
    RegistrationOptions all_free;
    all_free.min_information = 1e-9;  // Gauss-Newton in every direction
    RegistrationOptions none;
    none.min_information = 1e12;  // no step: free_axes are the eigenvectors at the solution
    for (std::size_t k = 0; k < frames.X_W_C.size(); ++k) {
      if (k >= 4) {
        const Eigen::Isometry3d& truth = frames.X_W_C[k];
        const RegistrationResult r = RegisterFrame(target, frames.points_C[k], truth, all_free);
        const RegistrationResult at = RegisterFrame(target, frames.points_C[k], r.X_W_C, none);
        Eigen::Matrix<double, 6, 1> e;
        const Eigen::AngleAxisd d(r.X_W_C.linear() * truth.linear().transpose());
        e << d.angle() * d.axis(), r.X_W_C.translation() - truth.translation();
        e = e.cwiseQuotient(scale);
        ASSERT_EQ(at.free_axes.size(), 6u);
        for (int j = 0; j < 6; ++j) {
          const double L = at.information[j];
          if (L < defaults.min_information) continue;
          ++directions;
          worst = std::max(
              worst, std::abs(at.free_axes[static_cast<std::size_t>(j)].dot(e)) * std::sqrt(L));
        }
      }
      target.Add(ToWorld(frames.X_W_C[k], frames.points_C[k]));
    }
  }
  std::printf("%d constrained directions: |error| sqrt(L) at most %.2f\n", directions, worst);
  EXPECT_GE(directions, 100);
  EXPECT_LT(worst, std::sqrt(defaults.min_information) / 6.0);
}

}  // namespace
}  // namespace foothold
