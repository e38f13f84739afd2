// foothold probe: one cell of a saved elevation map -- elevation, validity, point count, and per
// radius the PCA normal and curvature (Section 3.2, Eq. 12-18) with the terrain features of
// Section 4.2; given a body pose and a leg, also the 11-D feature vector xi of Eq. 20.
// Definitions: docs/FEATURES.md.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/geometry.h"
#include "foothold/base/leg.h"
#include "foothold/base/parse.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/perception/terrain_features.h"
#include "foothold/planning/feature_vector.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/robot_model.h"
#include "pose_options.h"

namespace foothold::cli {
namespace {

struct ProbeOptions {
  std::string map, at, heading, leg, center, robot, radii;
  bool json = false;
};

nlohmann::json OptionalNumber(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string OptionalText(const std::optional<double>& v, int digits, const std::string& why) {
  return v ? FormatFixed(*v, digits) : "invalid (" + why + ")";
}

// The pose options go together: all three or none.
struct PoseRequest {
  double heading_rad;
  Leg leg;
  Eigen::Vector2d center;
};

std::optional<PoseRequest> ParsePose(const ProbeOptions& o) {
  const bool h = !o.heading.empty(), l = !o.leg.empty(), c = !o.center.empty();
  if (!h && !l && !c) return std::nullopt;
  if (!(h && l && c)) {
    std::string missing;
    if (!h) missing += " --heading";
    if (!l) missing += " --leg";
    if (!c) missing += " --center";
    throw CLI::ValidationError(
        "--heading, --leg and --center go together (the feature vector needs all "
        "three); missing:" +
        missing);
  }
  // A non-finite --heading or --center is a bad option value (exit 2), as is an unknown --leg.
  return ParseOptionValue([&] {
    const auto xy = ParseNumberList(o.center, 2, "--center");
    return PoseRequest{DegToRad(ParseNumber(o.heading, "--heading")),
                       ParseLegOrThrow(o.leg, "--leg"), Eigen::Vector2d(xy[0], xy[1])};
  });
}

std::function<int()> SetupProbe(CLI::App& app) {
  auto o = std::make_shared<ProbeOptions>();
  app.add_option("MAP", o->map, "map file written by `foothold map` (docs/MAP_FORMAT.md)")
      ->required();
  app.add_option("--at", o->at, "world point X,Y [m]; the cell containing it is probed")
      ->required();
  app.add_option("--heading", o->heading,
                 "walking direction D [deg] from +x, counter-clockwise; default: none (no f4)")
      ->type_name("FLOAT")
      ->check(FiniteHeading());
  app.add_option(
      "--leg", o->leg,
      "leg whose default foothold is p_d: " + JoinEnumNames(kLegNames) + "; default: none (no f4)");
  app.add_option("--center", o->center, "body centre O_c X,Y [m] (Eq. 4); default: none (no f4)");
  app.add_option("--robot", o->robot, kRobotOptionHelp)->check(NonEmptyValue());
  AddRadiiOption(app, o->radii, "of the normals, curvatures and features");
  app.add_flag("--json", o->json, "print one JSON object");
  app.footer(
      "Without --heading/--leg/--center the uphill angle f4 and the feature vector are not "
      "computed (they need the walking direction and the default foothold); give all three or "
      "none. Invalid values are printed as invalid (null in JSON), never replaced.");
  return [o]() {
    const auto at = ParseOptionValue([&] { return ParseNumberList(o->at, 2, "--at"); });
    const std::optional<PoseRequest> pose = ParsePose(*o);
    const FeatureOptions feature_options = ParseRadii(o->radii);
    const ElevationMap map = LoadElevationMap(o->map);
    WarnIfRadiiTooSmall(feature_options, map, o->map);
    const GridGeometry& g = map.geometry();
    const Eigen::Vector2d p_at(at[0], at[1]);
    const auto cell = g.CellAt(p_at);
    if (!cell) {
      throw InputError("--at: the point (" + o->at + ") lies outside the map '" + o->map +
                       "', which covers x [" + FormatFixed(g.origin.x(), 4) + ", " +
                       FormatFixed(g.origin.x() + g.cols * g.resolution_m, 4) + ") and y [" +
                       FormatFixed(g.origin.y(), 4) + ", " +
                       FormatFixed(g.origin.y() + g.rows * g.resolution_m, 4) + ") m");
    }
    const std::optional<double> heading =
        pose ? std::optional<double>(pose->heading_rad) : std::nullopt;
    std::array<TerrainFeatures, kFeatureRadiusCount> terrain;  // replaced by xi's when posed
    for (int k = 0; k < kFeatureRadiusCount && !pose; ++k) {
      const double r = feature_options.radii_m[static_cast<std::size_t>(k)];
      terrain[static_cast<std::size_t>(k)] =
          ComputeTerrainFeatures(map, *cell, ComputeCellPcaFast(map, *cell, r), r, heading);
    }
    std::optional<FeatureEvaluation> xi;
    Eigen::Vector2d p_default = Eigen::Vector2d::Zero();
    if (pose) {
      const RobotModel model = RobotFromOption(o->robot);
      BodyPose2 body;
      body.p_W_center = pose->center;
      body.heading_rad = pose->heading_rad;
      p_default = DefaultFoothold(model, body, pose->leg);
      xi = EvaluateFeaturesOnDemand(map, *cell, p_default, pose->heading_rad, feature_options);
      terrain = xi->terrain;
    }
    const Eigen::Vector2d p_c = g.CellCenter(*cell);
    const auto elevation = map.elevation(*cell);
    const CellSource source = map.source(*cell);
    const auto filled = map.filled_elevation(*cell);
    // Why the terrain features (or, with a pose, the vector) are incomplete; none when complete.
    InvalidReason reason =
        WhyInvalid(map, *cell, {&terrain[0].pca, &terrain[1].pca}, feature_options);
    if (reason == InvalidReason::kUphill && (!pose || xi->complete()))
      reason = InvalidReason::kNone;

    if (o->json) {
      nlohmann::json radii = nlohmann::json::array();
      for (const auto& t : terrain) {
        nlohmann::json r;
        r["radius"] = t.radius_m;
        r["valid"] = t.pca.valid;
        r["status"] = std::string(PcaStatusName(t.pca.status));
        r["points"] = t.pca.points;
        r["normal"] =
            t.pca.valid
                ? nlohmann::json::array({t.pca.normal.x(), t.pca.normal.y(), t.pca.normal.z()})
                : nlohmann::json(nullptr);
        r["curvature"] = OptionalNumber(t.curvature);
        r["slope_deg"] = OptionalNumber(t.slope_deg);
        r["concavity_deg"] = OptionalNumber(t.concavity_deg);
        r["uphill_deg"] = OptionalNumber(t.uphill_deg);
        radii.push_back(r);
      }
      nlohmann::json j;
      j["map"] = o->map;
      j["at"] = {p_at.x(), p_at.y()};
      j["cell"] = {cell->i, cell->j};
      j["cell_center"] = {p_c.x(), p_c.y()};
      j["valid"] = map.valid(*cell);
      j["elevation"] = OptionalNumber(elevation);
      j["source"] = std::string(CellSourceName(source));
      j["filled_elevation"] = OptionalNumber(filled);
      j["invalid_reason"] = reason == InvalidReason::kNone
                                ? nlohmann::json(nullptr)
                                : nlohmann::json(std::string(InvalidReasonName(reason)));
      j["points"] = map.point_count(*cell);
      j["heading_deg"] = pose ? nlohmann::json(RadToDeg(pose->heading_rad)) : nullptr;
      j["radii"] = radii;
      if (xi) {
        nlohmann::json values = nlohmann::json::array();
        for (int k = 0; k < kFeatureCount; ++k) {
          values.push_back(xi->valid[static_cast<std::size_t>(k)] ? nlohmann::json(xi->values(k))
                                                                  : nlohmann::json(nullptr));
        }
        j["leg"] = std::string(LegName(pose->leg));
        j["center"] = {pose->center.x(), pose->center.y()};
        j["default_foothold"] = {p_default.x(), p_default.y()};
        j["feature_names"] = kFeatureNames;
        j["features"] = values;
        j["features_complete"] = xi->complete();
      }
      PrintJson(j);
      return 0;
    }
    std::cout << "cell (" << cell->i << ", " << cell->j << "), centre (" << FormatFixed(p_c.x(), 4)
              << ", " << FormatFixed(p_c.y(), 4) << ") m\n";
    std::cout << "points " << map.point_count(*cell) << ", "
              << (elevation ? "valid, elevation " + FormatFixed(*elevation, 4) + " m"
                            : std::string("invalid (no points, Eq. 11)"))
              << ", " << CellSourceName(source)
              << (filled ? ", filled height " + FormatFixed(*filled, 4) + " m" : std::string())
              << "\n";
    if (reason != InvalidReason::kNone) {
      std::cout << "features invalid: " << InvalidReasonName(reason)
                << " (docs/SELECTION.md, \"Why a cell is invalid\")\n";
    }
    for (const auto& t : terrain) {
      std::cout << "radius " << FormatFixed(100.0 * t.radius_m, 1) << " cm: " << t.pca.points
                << " points, ";
      if (!t.pca.valid) {
        std::cout << "PCA invalid (" << PcaStatusName(t.pca.status) << ")\n";
        continue;
      }
      std::cout << "normal (" << FormatFixed(t.pca.normal.x(), 5) << ", "
                << FormatFixed(t.pca.normal.y(), 5) << ", " << FormatFixed(t.pca.normal.z(), 5)
                << ")\n";
      std::cout << "  curvature " << FormatFixed(*t.curvature, 6) << ", slope "
                << FormatFixed(*t.slope_deg, 3) << " deg, concavity "
                << OptionalText(t.concavity_deg, 3, "a height on its circle is missing")
                << (t.concavity_deg ? " deg" : "") << ", uphill "
                << OptionalText(t.uphill_deg, 3,
                                pose ? "normal perpendicular to D" : "needs --heading")
                << (t.uphill_deg ? " deg" : "") << "\n";
    }
    if (xi) {
      std::cout << "leg " << LegName(pose->leg) << ", default foothold ("
                << FormatFixed(p_default.x(), 4) << ", " << FormatFixed(p_default.y(), 4)
                << ") m, features" << (xi->complete() ? "" : " (incomplete)") << ":\n";
      for (int k = 0; k < kFeatureCount; ++k) {
        std::cout << "  " << kFeatureNames[static_cast<std::size_t>(k)] << " "
                  << (xi->valid[static_cast<std::size_t>(k)] ? FormatFixed(xi->values(k), 6)
                                                             : std::string("invalid"))
                  << "\n";
      }
    }
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("probe", "one map cell: elevation, normals, curvature, features", 21, SetupProbe);

}  // namespace foothold::cli
