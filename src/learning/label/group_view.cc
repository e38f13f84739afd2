#include "foothold/learning/label/group_view.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "foothold/base/error.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/leg_shapes.h"

namespace foothold {
namespace {

nlohmann::ordered_json Point(const Eigen::Vector3d& p) {
  return nlohmann::ordered_json::array({p.x(), p.y(), p.z()});
}

nlohmann::ordered_json Point(const Eigen::Vector2d& p) {
  return nlohmann::ordered_json::array({p.x(), p.y()});
}

nlohmann::ordered_json OptionalNumber(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json JointsDeg(const JointAngles& q) {
  return nlohmann::ordered_json::array(
      {RadToDeg(q.alpha_rad), RadToDeg(q.beta_rad), RadToDeg(q.gamma_rad)});
}

// The leg standing on world point p_W_foot: IK (nearest to the default stance) and joint points.
void AddLeg(const RobotModel& model, Leg leg, const BodyPose2& pose, double body_z_W,
            const Eigen::Vector3d& p_W_foot, nlohmann::ordered_json& out) {
  const IkResult stance = DefaultStanceIk(model, leg);
  const IkResult ik = LegIkWorld(model, leg, pose, body_z_W, p_W_foot, stance.joints);
  out["reachable"] = ik.ok();
  out["ik"] = ik.failure;
  if (ik.ok()) {
    out["joints_deg"] = JointsDeg(*ik.joints);
    out["segments"] = LegSegmentsToJson(LegSegmentsInWorld(model, leg, pose, body_z_W, *ik.joints));
    out["capsules"] = LegCapsulesToJson(LegCapsulesInWorld(model, leg, pose, body_z_W, *ik.joints));
    out["foot_sphere"] = {
        {"center",
         Point(BodyToWorld(pose, body_z_W, FootSphereCentreInBody(model, leg, *ik.joints)))},
        {"radius", model.foot_radius_m}};
  } else {
    out["joints_deg"] = nullptr;
    out["segments"] = nullptr;
    out["capsules"] = nullptr;
    out["foot_sphere"] = nullptr;
  }
}

// The group's pose, the robot's dimensions and the candidate rectangle of the default foothold
// (at elevation default_z).
nlohmann::ordered_json GroupHeaderJson(const RobotModel& model, const ElevationMap& map,
                                       const TrainingGroup& group, int group_id,
                                       const std::optional<double>& default_z,
                                       const SelectionOptions& selection) {
  const BodyPose2& pose = group.pose;
  const GridGeometry& grid = map.geometry();
  nlohmann::ordered_json j;
  j["group_id"] = group_id;
  j["leg"] = LegName(group.leg);
  j["center"] = Point(pose.p_W_center);
  j["heading_deg"] = RadToDeg(pose.heading_rad);
  j["body_z"] = group.body_z_W;
  j["trunk"] = {{"half_length_m", model.a}, {"half_width_m", model.b}};
  j["foot_radius_m"] = model.foot_radius_m;
  j["resolution_m"] = grid.resolution_m;
  j["default"] = Point(group.p_W_default);
  j["default_z"] = OptionalNumber(default_z);
  j["rectangle"] = nlohmann::ordered_json::array();
  for (const Eigen::Vector2d& corner :
       CandidateRectangle(group.p_W_default, pose.heading_rad, selection)) {
    j["rectangle"].push_back(Point(corner));
  }
  return j;
}

// Candidate k of the group: where it is, its features and the leg standing on it.
nlohmann::ordered_json CandidateJson(const RobotModel& model, const ElevationMap& map,
                                     const TrainingGroup& group, std::size_t k,
                                     const std::optional<double>& default_z) {
  const CellIndex cell = group.cells[k];
  const std::optional<double> z = map.elevation(cell);
  FOOTHOLD_CHECK(z.has_value(), "candidate cell (" << cell.i << ", " << cell.j
                                                   << ") is unmapped but has features");
  const Eigen::Vector2d& p = group.p_W_candidates[k];
  const FeatureVector& xi = group.features[k];
  nlohmann::ordered_json c;
  c["index"] = k;
  c["color"] = kCandidateColorNames[k];
  c["position"] = Point(Eigen::Vector3d(p.x(), p.y(), *z));
  c["cell"] = {cell.i, cell.j};
  c["forward_m"] = xi[kForward];
  c["lateral_m"] = xi[kLateral];
  c["distance_m"] = xi[kDistance];
  c["rise_m"] = default_z ? nlohmann::ordered_json(*z - *default_z) : nullptr;
  c["features"] = nlohmann::ordered_json::array();
  for (int f = 0; f < kFeatureCount; ++f) c["features"].push_back(xi[f]);
  // The leg and stance features by their registered names (docs/FEATURES.md).
  c["leg_features"] = nlohmann::ordered_json::object();
  const CandidateValues values{&xi, &group.leg_features[k]};
  for (const FeatureDefinition& f : FeatureRegistry()) {
    if (f.group == FeatureGroup::kLeg) c["leg_features"][std::string(f.name)] = f.value(values);
  }
  AddLeg(model, group.leg, group.pose, group.body_z_W, Eigen::Vector3d(p.x(), p.y(), *z), c);
  return c;
}

nlohmann::ordered_json CandidatesJson(const RobotModel& model, const ElevationMap& map,
                                      const TrainingGroup& group,
                                      const std::optional<double>& default_z) {
  nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < group.cells.size(); ++k) {
    candidates.push_back(CandidateJson(model, map, group, k, default_z));
  }
  return candidates;
}

// The other three legs on their default footholds.
nlohmann::ordered_json StanceJson(const RobotModel& model, const ElevationMap& map,
                                  const TrainingGroup& group) {
  nlohmann::ordered_json stance = nlohmann::ordered_json::array();
  for (const Leg leg : kAllLegs) {
    if (leg == group.leg) continue;
    const Eigen::Vector2d& foot = group.p_W_feet[leg];
    const std::optional<double> z = map.ElevationAt(foot);
    nlohmann::ordered_json s;
    s["leg"] = LegName(leg);
    s["default"] = Point(foot);
    s["default_z"] = OptionalNumber(z);
    if (z) {
      AddLeg(model, leg, group.pose, group.body_z_W, Eigen::Vector3d(foot.x(), foot.y(), *z), s);
    } else {
      s["reachable"] = false;
      s["ik"] = "the default foothold is on an unmapped cell";
      s["joints_deg"] = nullptr;
      s["segments"] = nullptr;
    }
    stance.push_back(std::move(s));
  }
  return stance;
}

// The elevations of the patch's cells (rounded to the height quantum), row after row.
nlohmann::ordered_json PatchJson(const ElevationMap& map, const MapPatch& patch,
                                 const GroupViewOptions& options) {
  const GridGeometry& grid = map.geometry();
  nlohmann::ordered_json heights = nlohmann::ordered_json::array();
  double z_min = std::numeric_limits<double>::infinity();
  double z_max = -std::numeric_limits<double>::infinity();
  const double q = options.height_quantum_m;
  for (int r = 0; r < patch.rows; ++r) {
    for (int c = 0; c < patch.cols; ++c) {
      const CellIndex cell{patch.first.i + c * patch.stride, patch.first.j + r * patch.stride};
      const std::optional<double> z = map.elevation(cell);
      if (!z) {
        heights.push_back(nullptr);
        continue;
      }
      z_min = std::min(z_min, *z);
      z_max = std::max(z_max, *z);
      heights.push_back(q > 0.0 ? std::round(*z / q) * q : *z);
    }
  }
  nlohmann::ordered_json pj;
  pj["first_cell"] = {patch.first.i, patch.first.j};
  pj["origin"] = Point(grid.CellCenter(patch.first));
  pj["spacing_m"] = grid.resolution_m * patch.stride;
  pj["stride"] = patch.stride;
  pj["cols"] = patch.cols;
  pj["rows"] = patch.rows;
  pj["z_min"] = std::isfinite(z_min) ? nlohmann::ordered_json(z_min) : nullptr;
  pj["z_max"] = std::isfinite(z_max) ? nlohmann::ordered_json(z_max) : nullptr;
  pj["heights"] = std::move(heights);
  return pj;
}

}  // namespace

MapPatch GroupPatch(const RobotModel& model, const ElevationMap& map, const TrainingGroup& group,
                    const SelectionOptions& selection, const GroupViewOptions& options) {
  FOOTHOLD_CHECK(options.margin_m >= 0.0 && options.max_patch_cells >= 1,
                 "bad view options: margin " << options.margin_m << " m, max cells "
                                             << options.max_patch_cells);
  const BodyPose2& pose = group.pose;
  Eigen::Vector2d lo = pose.p_W_center, hi = pose.p_W_center;
  const auto grow = [&](const Eigen::Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      grow(pose.p_W_center + sx * model.a * pose.direction() + sy * model.b * pose.left());
    }
  }
  for (const Eigen::Vector2d& foot : group.p_W_feet) {
    grow(foot);
    for (const Eigen::Vector2d& corner : CandidateRectangle(foot, pose.heading_rad, selection)) {
      grow(corner);
    }
  }
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(options.margin_m);
  const GridGeometry& grid = map.geometry();
  const CellIndex a = grid.UncheckedCellAt(lo - margin);
  const CellIndex b = grid.UncheckedCellAt(hi + margin);
  const int i0 = std::clamp(a.i, 0, grid.cols - 1), i1 = std::clamp(b.i, 0, grid.cols - 1);
  const int j0 = std::clamp(a.j, 0, grid.rows - 1), j1 = std::clamp(b.j, 0, grid.rows - 1);
  MapPatch patch;
  patch.first = CellIndex{i0, j0};
  for (patch.stride = 1;; ++patch.stride) {
    patch.cols = (i1 - i0) / patch.stride + 1;
    patch.rows = (j1 - j0) / patch.stride + 1;
    if (static_cast<long long>(patch.cols) * patch.rows <= options.max_patch_cells) break;
  }
  return patch;
}

nlohmann::ordered_json LegCapsulesToJson(const std::vector<LegCapsule>& capsules) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const LegCapsule& c : capsules) {
    j.push_back(
        {{"a", Point(c.a_B)}, {"b", Point(c.b_B)}, {"radius", c.radius_m}, {"link", c.link}});
  }
  return j;
}

nlohmann::ordered_json LegSegmentsToJson(const LegSegments& segments) {
  nlohmann::ordered_json j;
  j["hip"] = Point(segments.hip);
  j["rod_end"] = Point(segments.link_c_end);
  j["knee"] = Point(segments.knee);
  j["foot"] = Point(segments.foot);
  return j;
}

nlohmann::ordered_json GroupViewToJson(const RobotModel& model, const ElevationMap& map,
                                       const TrainingGroup& group, int group_id,
                                       const SelectionOptions& selection,
                                       const GroupViewOptions& options) {
  const std::optional<double> default_z = map.ElevationAt(group.p_W_default);
  nlohmann::ordered_json j = GroupHeaderJson(model, map, group, group_id, default_z, selection);
  j["candidates"] = CandidatesJson(model, map, group, default_z);
  j["stance"] = StanceJson(model, map, group);
  j["patch"] = PatchJson(map, GroupPatch(model, map, group, selection, options), options);
  return j;
}

}  // namespace foothold
