#include "foothold/planning/body_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/option_check.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"

namespace foothold {
namespace {

// Mean elevation of the mapped cells under the trunk footprint (2a x 2b, Table 1); nullopt when
// none is mapped.
std::optional<double> MeanHeightUnderTrunk(const RobotModel& model, const ElevationMap& map,
                                           const BodyPose2& pose) {
  const Eigen::Vector2d d = pose.direction();
  const Eigen::Vector2d l = pose.left();
  double sum = 0.0;
  std::size_t n = 0;
  const double res = map.resolution_m();
  const GridGeometry& grid = map.geometry();
  // Sample the trunk footprint on the grid's own spacing, or coarser on a very fine grid: at most
  // kMaxTrunkSamples per axis (a robot of 2a = 10 m at 1 cm), so the time is bounded whatever the
  // map's resolution.
  constexpr double kMaxTrunkSamples = 1000.0;
  const double step = std::max(res, 2.0 * std::max(model.a, model.b) / kMaxTrunkSamples);
  for (double x = -model.a; x <= model.a + 1e-12; x += step) {
    for (double y = -model.b; y <= model.b + 1e-12; y += step) {
      if (const auto c = grid.CellAt(pose.p_W_center + x * d + y * l)) {
        const double h = map.GroundElevationLinear(grid.Linear(*c));
        if (!std::isnan(h)) {
          sum += h;
          ++n;
        }
      }
    }
  }
  if (n == 0) return std::nullopt;
  return sum / static_cast<double>(n);
}

[[noreturn]] void ThrowOffMap(const BodyPose2& pose) {
  std::ostringstream out;
  out << "the robot at (" << pose.p_W_center.x() << ", " << pose.p_W_center.y()
      << ") is off the map: no mapped cell under its trunk or near its default footholds";
  throw InputError(out.str());
}

// The support plane through the ground under the default footholds that have one.
SupportPlane FitPlane(const RobotModel& model, const BodyPose2& pose, const BodyFit& fit) {
  std::vector<Eigen::Vector3d> ground;
  for (Leg leg : kAllLegs) {
    if (!fit.ground_z_W[leg]) continue;
    const Eigen::Vector2d p = DefaultFoothold(model, pose, leg);
    ground.emplace_back(p.x(), p.y(), *fit.ground_z_W[leg]);
  }
  return FitSupportPlane(pose, ground);
}

void TiltToPlane(const SupportPlane& plane, const BodyFitOptions& options, BodyFit& fit) {
  const TrunkTilt tilt = TiltToSupportPlane(plane, options.max_tilt_deg);
  fit.tilt_clamped = tilt.clamped;
  fit.pose.pitch_rad = tilt.pitch_rad;
  fit.pose.roll_rad = tilt.roll_rad;
}

// The cells of each leg's candidate region that have a ground height, as world points.
struct RegionPoints {
  Eigen::ArrayXd x, y, z;
};

PerLeg<RegionPoints> RegionGround(const RobotModel& model, const ElevationMap& map,
                                  const BodyPose2& pose, const SelectionOptions& selection) {
  PerLeg<RegionPoints> out;
  const GridGeometry& grid = map.geometry();
  for (Leg leg : kAllLegs) {
    std::vector<Eigen::Vector3d> points;
    for (const CellIndex& c : CandidateRegionCells(grid, DefaultFoothold(model, pose, leg),
                                                   pose.heading_rad, selection)) {
      if (!grid.Contains(c)) continue;
      const double h = map.GroundElevationLinear(grid.Linear(c));
      if (!std::isnan(h)) points.emplace_back(grid.CellCenter(c).x(), grid.CellCenter(c).y(), h);
    }
    RegionPoints& r = out[leg];
    const auto n = static_cast<Eigen::Index>(points.size());
    r.x.resize(n);
    r.y.resize(n);
    r.z.resize(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      r.x[k] = points[static_cast<std::size_t>(k)].x();
      r.y[k] = points[static_cast<std::size_t>(k)].y();
      r.z[k] = points[static_cast<std::size_t>(k)].z();
    }
  }
  return out;
}

// How many of `r`'s points the leg reaches with the body at (pose, z).
int ReachableCount(const RobotModel& model, Leg leg, const BodyPose2& pose, double z,
                   const RegionPoints& r) {
  std::vector<signed char> quick(static_cast<std::size_t>(r.x.size()));
  if (quick.empty()) return 0;
  ClassifyReach(model, leg, pose, z, r.x, r.y, r.z, quick.data());
  int count = 0;
  for (Eigen::Index k = 0; k < r.x.size(); ++k) {
    const signed char q = quick[static_cast<std::size_t>(k)];
    if (q == 1 ||
        (q < 0 && LegIkWorld(model, leg, pose, z, Eigen::Vector3d(r.x[k], r.y[k], r.z[k])).ok())) {
      ++count;
    }
  }
  return count;
}

// The least share of a leg's region reached at height z, and the counts.
double LeastShare(const RobotModel& model, const BodyPose2& pose, double z,
                  const PerLeg<RegionPoints>& regions, PerLeg<int>* reached) {
  double least = 1.0;
  for (Leg leg : kAllLegs) {
    const int n = static_cast<int>(regions[leg].x.size());
    const int k = ReachableCount(model, leg, pose, z, regions[leg]);
    if (reached != nullptr) (*reached)[leg] = k;
    if (n > 0) least = std::min(least, static_cast<double>(k) / n);
  }
  return least;
}

// Step 4: the height nearest `z_plane` at which the least share is largest.
void SearchHeight(const RobotModel& model, const ElevationMap& map,
                  const SelectionOptions& selection, const BodyFitOptions& options, BodyFit& fit) {
  const PerLeg<RegionPoints> regions = RegionGround(model, map, fit.pose, selection);
  for (Leg leg : kAllLegs) fit.region_cells[leg] = static_cast<int>(regions[leg].x.size());
  const double step = options.height_step_share * model.body_height_m;
  const int steps =
      static_cast<int>(std::floor(options.height_range_share / options.height_step_share + 1e-9));
  double best = -1.0;
  for (int k = 0; k <= 2 * steps; ++k) {
    // 0, +1, -1, +2, -2, ...: the first of equal shares is the nearest to the plane's height.
    const int offset = (k + 1) / 2 * (k % 2 == 1 ? 1 : -1);
    const double z = fit.plane_body_z_W + offset * step;
    const double share = LeastShare(model, fit.pose, z, regions, nullptr);
    if (share > best) {
      best = share;
      fit.body_z_W = z;
    }
    if (best >= 1.0) break;
  }
  fit.least_reachable_share =
      LeastShare(model, fit.pose, fit.body_z_W, regions, &fit.reachable_cells);
}

std::string Summary(const BodyFit& fit) {
  std::ostringstream out;
  out << "body fitted: z " << FormatPrintf("%.4f", fit.body_z_W) << " m, pitch "
      << FormatPrintf("%.2f", RadToDeg(fit.pose.pitch_rad)) << " deg, roll "
      << FormatPrintf("%.2f", RadToDeg(fit.pose.roll_rad))
      << " deg (the plane through the ground under " << fit.legs_on_plane
      << " default footholds rises " << FormatPrintf("%.3f", fit.slope.x())
      << " along the heading and " << FormatPrintf("%.3f", fit.slope.y()) << " to the left"
      << (fit.tilt_clamped ? ", tilt clamped" : "") << "; the body height above it: z "
      << FormatPrintf("%.4f", fit.plane_body_z_W) << " m); the legs reach";
  for (Leg leg : kAllLegs) {
    out << " " << LegName(leg) << " " << fit.reachable_cells[leg] << "/" << fit.region_cells[leg];
  }
  out << " cells of their regions";
  return out.str();
}

}  // namespace

std::optional<double> MedianGroundHeight(const ElevationMap& map, const Eigen::Vector2d& p,
                                         double radius_m) {
  const GridGeometry& grid = map.geometry();
  const CellDisk disk(radius_m, grid.resolution_m);
  // Far off the grid no disk cell is on it (and a cell index there may not fit an int).
  const double u = (p.x() - grid.origin.x()) / grid.resolution_m;
  const double v = (p.y() - grid.origin.y()) / grid.resolution_m;
  const double reach = disk.reach() + 1.0;
  if (!(u > -reach && v > -reach && u < grid.cols + reach && v < grid.rows + reach)) {
    return std::nullopt;
  }
  const CellIndex c = grid.UncheckedCellAt(p);
  std::vector<double> z;
  z.reserve(disk.size());
  for (const CellOffset& o : disk.offsets()) {
    const CellIndex q{c.i + o.di, c.j + o.dj};
    if (!grid.Contains(q)) continue;
    const double h = map.GroundElevationLinear(grid.Linear(q));
    if (!std::isnan(h)) z.push_back(h);
  }
  if (z.empty()) return std::nullopt;
  const auto mid = z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2);
  std::nth_element(z.begin(), mid, z.end());
  return *mid;
}

double BodyHeightOverMap(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose) {
  double sum = 0.0;
  int legs = 0;
  for (const Leg leg : kAllLegs) {
    const auto z =
        MedianGroundHeight(map, DefaultFoothold(model, pose, leg), kBodyHeightFootRadiusM);
    if (!z) continue;
    sum += *z;
    ++legs;
  }
  if (legs > 0) return sum / legs + model.body_height_m;
  if (const auto z = MeanHeightUnderTrunk(model, map, pose)) return *z + model.body_height_m;
  ThrowOffMap(pose);
}

SupportPlane FitSupportPlane(const BodyPose2& pose, const std::vector<Eigen::Vector3d>& ground_W) {
  FOOTHOLD_CHECK(!ground_W.empty(), "a support plane through no point");
  SupportPlane plane;
  for (const Eigen::Vector3d& g : ground_W) plane.z0 += g.z();
  plane.z0 /= static_cast<double>(ground_W.size());
  if (ground_W.size() < 3) return plane;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(ground_W.size()), 3);
  Eigen::VectorXd b(a.rows());
  for (Eigen::Index k = 0; k < a.rows(); ++k) {
    const Eigen::Vector3d& g = ground_W[static_cast<std::size_t>(k)];
    const Eigen::Vector2d off = g.head<2>() - pose.p_W_center;
    a.row(k) << 1.0, off.dot(pose.direction()), off.dot(pose.left());
    b[k] = g.z();
  }
  const Eigen::Vector3d x = a.colPivHouseholderQr().solve(b);
  plane.z0 = x[0];
  plane.slope = x.tail<2>();
  return plane;
}

// R = Ry(pitch) Rx(roll) takes z to (cos roll sin pitch, -sin roll, cos roll cos pitch), and the
// plane's normal in the heading frame is (-s.x, -s.y, 1)/N: pitch = -atan(s.x), roll =
// asin(s.y / N).
TrunkTilt TiltToSupportPlane(const SupportPlane& plane, double max_tilt_deg) {
  const double n = std::sqrt(1.0 + plane.slope.squaredNorm());
  const double pitch = -std::atan(plane.slope.x());
  const double roll = std::asin(plane.slope.y() / n);
  const double max = DegToRad(max_tilt_deg);
  TrunkTilt tilt;
  tilt.clamped = std::abs(pitch) > max || std::abs(roll) > max;
  tilt.pitch_rad = std::clamp(pitch, -max, max);
  tilt.roll_rad = std::clamp(roll, -max, max);
  return tilt;
}

void BodyFitOptions::Validate() const {
  constexpr const char* kOwner = "body fit option";
  RequireWithin(max_tilt_deg, kOwner, "max_tilt_deg", 0.0, kMaxTrunkTiltDeg, "degrees");
  RequireWithin(height_range_share, kOwner, "height_range_share", 0.0, 1.0, "shares");
  RequireWithin(height_step_share, kOwner, "height_step_share", 1e-6, 0.5, "shares");
}

BodyFit FitBodyPose(const RobotModel& model, const ElevationMap& map, const BodyPose2& pose,
                    const SelectionOptions& selection, const BodyFitOptions& options) {
  options.Validate();
  selection.Validate();
  BodyFit fit;
  fit.pose = BodyPose2{pose.p_W_center, pose.heading_rad};
  // 1. The ground under each default foothold.
  for (Leg leg : kAllLegs) {
    fit.ground_z_W[leg] =
        MedianGroundHeight(map, DefaultFoothold(model, fit.pose, leg), kBodyHeightFootRadiusM);
    if (fit.ground_z_W[leg]) ++fit.legs_on_plane;
  }
  if (fit.legs_on_plane == 0) {
    // No support: level, over the mean under the trunk (as BodyHeightOverMap).
    fit.plane_body_z_W = BodyHeightOverMap(model, map, fit.pose);
    fit.plane_z_W = fit.plane_body_z_W - model.body_height_m;
  } else {
    // 2. The support plane and the trunk's tilt.
    const SupportPlane plane = FitPlane(model, fit.pose, fit);
    fit.slope = plane.slope;
    fit.plane_z_W = plane.z0;
    if (options.fit_attitude) TiltToPlane(plane, options, fit);
    // 3. The body height above the plane along its normal (level: straight up).
    const double n = options.fit_attitude ? std::sqrt(1.0 + plane.slope.squaredNorm()) : 1.0;
    fit.plane_body_z_W = plane.z0 + model.body_height_m * n;
  }
  // 4. The height that keeps every leg within reach.
  SearchHeight(model, map, selection, options, fit);
  fit.summary = Summary(fit);
  return fit;
}

}  // namespace foothold
