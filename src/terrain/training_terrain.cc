// The training terrain of Fig. 7a: groups of wooden blocks placed apart on a floor.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/random.h"
#include "foothold/terrain/terrain.h"
#include "terrain_internal.h"

namespace foothold {

namespace {

enum class GroupKind { kSingle, kAdjacent, kStacked };

// A stacked block stands at least this far inside the edges of the block under it [m], so the
// lower level shows as a ledge around it.
constexpr double kStackInset_m = 0.05;
// Placement attempts per group before the group is skipped.
constexpr int kTriesPerGroup = 200;

/// True when the footprints of a and b are apart by at least gap_m along one of their four edge
/// normals (separating axis test); then their distance is at least gap_m.
bool SeparatedBy(const TerrainBox& a, const TerrainBox& b, double gap_m) {
  const auto ca = a.Corners();
  const auto cb = b.Corners();
  const Eigen::Vector2d axes[4] = {Rotation2d(a.yaw_rad).col(0), Rotation2d(a.yaw_rad).col(1),
                                   Rotation2d(b.yaw_rad).col(0), Rotation2d(b.yaw_rad).col(1)};
  for (const auto& axis : axes) {
    double a_lo = INFINITY, a_hi = -INFINITY, b_lo = INFINITY, b_hi = -INFINITY;
    for (const auto& p : ca) {
      a_lo = std::min(a_lo, p.dot(axis));
      a_hi = std::max(a_hi, p.dot(axis));
    }
    for (const auto& p : cb) {
      b_lo = std::min(b_lo, p.dot(axis));
      b_hi = std::max(b_hi, p.dot(axis));
    }
    if (a_hi + gap_m <= b_lo || b_hi + gap_m <= a_lo) return true;
  }
  return false;
}

class TrainingTerrainBuilder {
 public:
  explicit TrainingTerrainBuilder(const TrainingTerrainSpec& spec)
      : spec_(spec), random_(spec.seed) {
    n_min_ = static_cast<int>(std::ceil(spec.min_height_m / spec.height_step_m - 1e-9));
    n_max_ = static_cast<int>(std::floor(spec.max_height_m / spec.height_step_m + 1e-9));
    n_change_ = static_cast<int>(std::ceil(spec.min_level_change_m / spec.height_step_m - 1e-9));
  }

  std::vector<TerrainBox> Build() {
    std::vector<TerrainBox> boxes;
    for (int g = 0; g < spec_.group_count; ++g) {
      // The first two groups are one of each step kind, so every scene has both.
      GroupKind kind = GroupKind::kAdjacent;
      if (g == 1) {
        kind = GroupKind::kStacked;
      } else if (g > 1) {
        const double u = random_.Uniform01();
        kind =
            u < 0.35 ? GroupKind::kSingle : (u < 0.75 ? GroupKind::kAdjacent : GroupKind::kStacked);
      }
      if (kind == GroupKind::kStacked && !StackFits()) kind = GroupKind::kAdjacent;
      if (kind == GroupKind::kAdjacent && n_max_ - n_min_ < n_change_) kind = GroupKind::kSingle;
      const bool yawed = g % 2 == 1;  // half the groups axis-aligned, as most blocks in Fig. 7a
      for (int attempt = 0; attempt < kTriesPerGroup; ++attempt) {
        const std::vector<TerrainBox> group = DrawGroup(kind, yawed);
        if (Fits(group, boxes)) {
          boxes.insert(boxes.end(), group.begin(), group.end());
          break;
        }
      }
    }
    return boxes;
  }

 private:
  double Height(int n) const { return n * spec_.height_step_m; }
  int DrawHeightUnits(int lo, int hi) {  // uniform in [lo, hi]
    return lo + static_cast<int>(
                    random_.UniformIndexMultiplyShift32(static_cast<std::uint64_t>(hi - lo + 1)));
  }
  // A side length in whole centimetres within [lo, hi].
  double DrawSide(double lo, double hi) {
    const double side = std::round(random_.Uniform(lo, hi) * 100.0) / 100.0;
    return std::clamp(side, lo, hi);
  }
  bool StackFits() const {
    return spec_.max_side_m >= spec_.min_side_m + 2.0 * kStackInset_m &&
           n_max_ - n_min_ >= n_change_;
  }

  std::vector<TerrainBox> DrawGroup(GroupKind kind, bool yawed) {
    const Eigen::Vector4d& e = spec_.extent;
    TerrainBox base;
    base.center_W = {random_.Uniform(e[0], e[1]), random_.Uniform(e[2], e[3])};
    base.yaw_rad = yawed ? random_.Uniform(-spec_.max_yaw_rad, spec_.max_yaw_rad) : 0.0;
    const double min_base_side =
        kind == GroupKind::kStacked ? spec_.min_side_m + 2.0 * kStackInset_m : spec_.min_side_m;
    base.length_m = DrawSide(min_base_side, spec_.max_side_m);
    base.width_m = DrawSide(min_base_side, spec_.max_side_m);
    const Eigen::Matrix2d R_WB = Rotation2d(base.yaw_rad);
    switch (kind) {
      case GroupKind::kSingle: {
        base.height_m = Height(DrawHeightUnits(n_min_, n_max_));
        return {base};
      }
      case GroupKind::kAdjacent: {
        const int n1 = DrawHeightUnits(n_min_, n_max_);
        // Second height at least n_change_ away from the first: pick among the allowed units.
        std::vector<int> allowed;
        for (int n = n_min_; n <= n_max_; ++n) {
          if (std::abs(n - n1) >= n_change_) allowed.push_back(n);
        }
        const int n2 = allowed[random_.UniformIndexMultiplyShift32(allowed.size())];
        base.height_m = Height(n1);
        TerrainBox next = base;
        next.height_m = Height(n2);
        next.length_m = DrawSide(spec_.min_side_m, spec_.max_side_m);
        next.width_m = DrawSide(spec_.min_side_m, spec_.max_side_m);
        // Flush against one of the base's four sides, the shorter of the two touching sides
        // entirely along the longer one.
        const std::uint64_t side = random_.UniformIndexMultiplyShift32(4);
        const double sign = side % 2 == 0 ? 1.0 : -1.0;
        Eigen::Vector2d offset_B;
        if (side < 2) {
          const double slack = 0.5 * std::abs(base.width_m - next.width_m);
          offset_B = {sign * 0.5 * (base.length_m + next.length_m), random_.Uniform(-slack, slack)};
        } else {
          const double slack = 0.5 * std::abs(base.length_m - next.length_m);
          offset_B = {random_.Uniform(-slack, slack), sign * 0.5 * (base.width_m + next.width_m)};
        }
        next.center_W = base.center_W + R_WB * offset_B;
        return {base, next};
      }
      case GroupKind::kStacked: {
        const int n1 = DrawHeightUnits(n_min_, n_max_ - n_change_);
        const int n2 = DrawHeightUnits(n1 + n_change_, n_max_);
        base.height_m = Height(n1);
        TerrainBox top = base;
        top.height_m = Height(n2);
        top.length_m = DrawSide(spec_.min_side_m, base.length_m - 2.0 * kStackInset_m);
        top.width_m = DrawSide(spec_.min_side_m, base.width_m - 2.0 * kStackInset_m);
        const double slack_x = 0.5 * (base.length_m - top.length_m) - kStackInset_m;
        const double slack_y = 0.5 * (base.width_m - top.width_m) - kStackInset_m;
        top.center_W = base.center_W + R_WB * Eigen::Vector2d(random_.Uniform(-slack_x, slack_x),
                                                              random_.Uniform(-slack_y, slack_y));
        return {base, top};
      }
    }
    return {};
  }

  bool Fits(const std::vector<TerrainBox>& group, const std::vector<TerrainBox>& placed) const {
    const Eigen::Vector4d& e = spec_.extent;
    const double m = spec_.edge_margin_m;
    for (const auto& b : group) {
      for (const auto& c : b.Corners()) {
        if (c.x() < e[0] + m || c.x() > e[1] - m || c.y() < e[2] + m || c.y() > e[3] - m) {
          return false;
        }
      }
      for (const auto& other : placed) {
        if (!SeparatedBy(b, other, spec_.min_gap_m)) return false;
      }
    }
    return true;
  }

  const TrainingTerrainSpec& spec_;
  DeterministicRandom random_;
  int n_min_{0}, n_max_{0}, n_change_{0};
};

void ValidateSpec(const TrainingTerrainSpec& s) {
  internal::ValidateExtent(s.extent, "training terrain");
  auto bad = [](const std::string& what, double value, const std::string& need) {
    std::ostringstream out;
    out << "training terrain: " << what << " = " << value << " must be " << need;
    throw InputError(out.str());
  };
  if (s.group_count < 0) bad("group_count", s.group_count, "non-negative");
  if (!(s.height_step_m > 0.0) || !std::isfinite(s.height_step_m)) {
    bad("height_step_m", s.height_step_m, "positive");
  }
  if (!(s.min_height_m > 0.0) || !std::isfinite(s.min_height_m)) {
    bad("min_height_m", s.min_height_m, "positive");
  }
  if (!(s.max_height_m >= s.min_height_m) || !std::isfinite(s.max_height_m)) {
    bad("max_height_m", s.max_height_m, "at least min_height_m");
  }
  if (std::ceil(s.min_height_m / s.height_step_m - 1e-9) >
      std::floor(s.max_height_m / s.height_step_m + 1e-9)) {
    bad("height_step_m", s.height_step_m, "small enough to give a height in the height range");
  }
  if (!(s.min_side_m > 0.0) || !std::isfinite(s.min_side_m)) {
    bad("min_side_m", s.min_side_m, "positive");
  }
  if (!(s.max_side_m >= s.min_side_m) || !std::isfinite(s.max_side_m)) {
    bad("max_side_m", s.max_side_m, "at least min_side_m");
  }
  if (!(s.min_level_change_m > 0.0) || !std::isfinite(s.min_level_change_m)) {
    bad("min_level_change_m", s.min_level_change_m, "positive");
  }
  if (!(s.min_gap_m >= 0.0) || !std::isfinite(s.min_gap_m)) {
    bad("min_gap_m", s.min_gap_m, "non-negative");
  }
  if (!(s.edge_margin_m >= 0.0) || !std::isfinite(s.edge_margin_m)) {
    bad("edge_margin_m", s.edge_margin_m, "non-negative");
  }
  if (!(s.max_yaw_rad >= 0.0) || !std::isfinite(s.max_yaw_rad)) {
    bad("max_yaw_rad", s.max_yaw_rad, "non-negative");
  }
}

}  // namespace

std::unique_ptr<Terrain> MakeTrainingTerrain(const TrainingTerrainSpec& spec) {
  ValidateSpec(spec);
  return MakeBoxTerrain(TrainingTerrainBuilder(spec).Build(), spec.extent, 0.0, "steps");
}

std::unique_ptr<Terrain> MakeTrainingTerrain(std::uint64_t seed) {
  TrainingTerrainSpec spec;
  spec.seed = seed;
  return MakeTrainingTerrain(spec);
}

}  // namespace foothold
