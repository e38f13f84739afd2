#include "foothold/terrain/terrain.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "foothold/base/error.h"
#include "terrain_internal.h"

namespace foothold {

namespace internal {

void ValidateExtent(const Eigen::Vector4d& extent, const std::string& what) {
  if (!extent.allFinite() || !(extent[1] > extent[0]) || !(extent[3] > extent[2])) {
    std::ostringstream out;
    out << what << ": the extent [" << extent[0] << ", " << extent[1] << "] x [" << extent[2]
        << ", " << extent[3] << "] m is empty or not finite";
    throw InputError(out.str());
  }
}

bool BoxCovers(const TerrainBox& box, double cos_yaw, double sin_yaw, const Eigen::Vector2d& p_W) {
  const double dx = p_W.x() - box.center_W.x();
  const double dy = p_W.y() - box.center_W.y();
  // Rotate into the box frame by -yaw.
  const double x_B = cos_yaw * dx + sin_yaw * dy;
  const double y_B = -sin_yaw * dx + cos_yaw * dy;
  return std::abs(x_B) <= 0.5 * box.length_m + kBoxBoundaryTolerance_m &&
         std::abs(y_B) <= 0.5 * box.width_m + kBoxBoundaryTolerance_m;
}

}  // namespace internal

bool TerrainBox::Covers(const Eigen::Vector2d& p_W) const {
  return internal::BoxCovers(*this, std::cos(yaw_rad), std::sin(yaw_rad), p_W);
}

Eigen::Vector2d TerrainBox::ToBoxFrame(const Eigen::Vector2d& p_W) const {
  return Rotation2d(-yaw_rad) * (p_W - center_W);
}

std::array<Eigen::Vector2d, 4> TerrainBox::Corners() const {
  const Eigen::Matrix2d R_WB = Rotation2d(yaw_rad);
  const double hx = 0.5 * length_m;
  const double hy = 0.5 * width_m;
  return {center_W + R_WB * Eigen::Vector2d(-hx, -hy), center_W + R_WB * Eigen::Vector2d(hx, -hy),
          center_W + R_WB * Eigen::Vector2d(hx, hy), center_W + R_WB * Eigen::Vector2d(-hx, hy)};
}

namespace {

/// A floor with boxes on it: flat, step and steps are all this.
class BoxTerrain final : public Terrain {
 public:
  BoxTerrain(std::vector<TerrainBox> boxes, const Eigen::Vector4d& extent, double floor_z_m,
             std::string name)
      : boxes_(std::move(boxes)), extent_(extent), floor_z_m_(floor_z_m), name_(std::move(name)) {
    cos_sin_.reserve(boxes_.size());
    for (const auto& b : boxes_) cos_sin_.emplace_back(std::cos(b.yaw_rad), std::sin(b.yaw_rad));
  }

  double HeightAt(double x, double y) const override {
    const Eigen::Vector2d p_W(x, y);
    double top_above_floor_m = 0.0;
    for (std::size_t k = 0; k < boxes_.size(); ++k) {
      const TerrainBox& b = boxes_[k];
      if (b.height_m > top_above_floor_m &&
          internal::BoxCovers(b, cos_sin_[k].first, cos_sin_[k].second, p_W)) {
        top_above_floor_m = b.height_m;  // overlapping boxes: the highest top wins
      }
    }
    return floor_z_m_ + top_above_floor_m;
  }
  std::string name() const override { return name_; }
  Eigen::Vector4d extent() const override { return extent_; }
  std::vector<TerrainBox> boxes() const override { return boxes_; }
  double floor_height() const override { return floor_z_m_; }

 private:
  std::vector<TerrainBox> boxes_;
  std::vector<std::pair<double, double>> cos_sin_;
  Eigen::Vector4d extent_;
  double floor_z_m_;
  std::string name_;
};

}  // namespace

std::unique_ptr<Terrain> MakeBoxTerrain(std::vector<TerrainBox> boxes,
                                        const Eigen::Vector4d& extent, double floor_z_m,
                                        const std::string& name) {
  internal::ValidateExtent(extent, "terrain '" + name + "'");
  if (!std::isfinite(floor_z_m)) {
    throw InputError("terrain '" + name + "': the floor height " + std::to_string(floor_z_m) +
                     " m is not finite");
  }
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const TerrainBox& b = boxes[k];
    if (!b.center_W.allFinite() || !std::isfinite(b.yaw_rad) || !(b.length_m > 0.0) ||
        !(b.width_m > 0.0) || !(b.height_m >= 0.0) || !std::isfinite(b.length_m) ||
        !std::isfinite(b.width_m) || !std::isfinite(b.height_m)) {
      std::ostringstream out;
      out << "terrain '" << name << "': box " << k << " (centre " << b.center_W.x() << ", "
          << b.center_W.y() << ", " << b.length_m << " x " << b.width_m << " x " << b.height_m
          << " m, yaw " << b.yaw_rad << " rad) needs finite values, positive sides and a "
          << "non-negative height";
      throw InputError(out.str());
    }
  }
  return std::make_unique<BoxTerrain>(std::move(boxes), extent, floor_z_m, name);
}

std::unique_ptr<Terrain> MakeFlatTerrain(double z_m, const Eigen::Vector4d& extent) {
  return MakeBoxTerrain({}, extent, z_m, "flat");
}

std::unique_ptr<Terrain> MakeStepTerrain(const StepSpec& spec) {
  TerrainBox step;
  step.center_W = spec.center_W;
  step.yaw_rad = spec.yaw_rad;
  step.length_m = spec.depth_m;  // along the walking direction when yaw = 0 (Section 6.2)
  step.width_m = spec.width_m;
  step.height_m = spec.height_m;
  return MakeBoxTerrain({step}, spec.extent, 0.0, "step");
}

std::unique_ptr<Terrain> MakeTerrainByName(const std::string& name, std::uint64_t seed) {
  if (name == "flat") return MakeFlatTerrain();
  if (name == "step") return MakeStepTerrain();
  if (name == "steps") return MakeTrainingTerrain(seed);
  if (name == "rough") return MakeRoughTerrain(seed);
  throw InputError("unknown terrain scene '" + name + "'; expected flat, step, steps or rough");
}

}  // namespace foothold
