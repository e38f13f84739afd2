// foothold export: writes the layers of a map (elevation, point count, normals, curvature, the
// terrain features and, for a body pose, the cost of each leg) as NumPy .npy files and 16-bit
// PNG images with a layers.json index (docs/RASTER.md).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/base/parse.h"
#include "foothold/output/layer_export.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/map_layers.h"
#include "pose_options.h"

namespace foothold::cli {
namespace {

struct ExportArgs {
  std::string map_path, out, layers, format{"both"}, radii;
  PoseOptionValues pose;
  bool json{false};
};

// The names of `specs`, comma-separated.
std::string Names(const std::vector<LayerSpec>& specs) {
  std::string names;
  for (const LayerSpec& s : specs) names += (names.empty() ? "" : ", ") + s.name;
  return names;
}

// The layers of --layers (all available ones when empty); UsageError naming --layers for an
// unknown name (listing the known ones), a repeated one, or one that needs the pose without it.
std::vector<LayerSpec> ChooseLayers(const std::string& text, const FeatureOptions& options,
                                    bool with_pose) {
  const std::vector<LayerSpec> known = AvailableLayers(options, /*with_pose=*/true);
  if (text.empty()) return AvailableLayers(options, with_pose);
  std::vector<LayerSpec> chosen;
  std::set<std::string> seen;
  for (const std::string& name : SplitCommaList(text)) {
    const auto it = std::find_if(known.begin(), known.end(),
                                 [&](const LayerSpec& s) { return s.name == name; });
    if (it == known.end()) {
      throw UsageError("--layers: unknown layer '" + name + "'; the layers are " + Names(known));
    }
    if (!seen.insert(name).second) throw UsageError("--layers: '" + name + "' is named twice");
    if (it->needs_pose && !with_pose) {
      throw UsageError("--layers: '" + name +
                       "' depends on the walking direction; give --center "
                       "and --heading");
    }
    chosen.push_back(*it);
  }
  return chosen;
}

std::function<int()> SetupExport(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  app.add_option("MAP", args->map_path, "elevation map file (from `foothold map`)")->required();
  app.add_option("--out", args->out, "folder to write the layers to (created if missing)")
      ->required();
  app.add_option("--layers", args->layers,
                 "comma-separated layer names (default: all; uphill_* and cost_* need --center "
                 "and --heading)");
  app.add_option("--format", args->format,
                 JoinEnumNames(kLayerFileFormatNames) + " (default both)");
  AddRadiiOption(app, args->radii, "of the normal and feature layers");
  AddPoseOptions(app, args->pose, /*required=*/false);
  app.add_flag("--json", args->json, "print one JSON object");
  app.footer(
      "Each layer is DIR/<layer>.npy (float64, shape (rows, cols), [j, i]) and/or DIR/<layer>.png "
      "(16-bit grey over the layer's range, 0 = NaN, row 0 the largest y); DIR/layers.json lists "
      "units, ranges and how to turn grey back into values (docs/RASTER.md). Nothing is written "
      "when an option or the map is bad.");
  return [args] {
    const LayerFileFormat format = ParseLayerFileFormat(args->format, "--format");
    const FeatureOptions feature_options = ParseRadii(args->radii);
    RequirePoseComplete(args->pose, "the uphill and cost layers");
    const bool with_pose = args->pose.given();
    const std::vector<LayerSpec> specs = ChooseLayers(args->layers, feature_options, with_pose);
    if (std::filesystem::exists(args->out) && !std::filesystem::is_directory(args->out)) {
      throw UsageError("--out '" + args->out + "' exists and is not a folder");
    }
    ParseOptionValue([&] {
      for (const LayerSpec& s : specs) {
        for (const char* ext : {".npy", ".png"}) {
          RequireDistinctPaths(args->out + "/" + s.name + ext, "--out", args->map_path, "MAP");
        }
      }
      RequireDistinctPaths(args->out + "/layers.json", "--out", args->map_path, "MAP");
    });
    std::optional<LayerPose> pose;
    if (with_pose) {
      const BodyPose2 body = ParsePose(args->pose);
      pose = LayerPose{RobotFromOption(args->pose.robot), LoadWeightsOrPreset(args->pose.weights),
                       body};
    }
    const ElevationMap map = LoadElevationMap(args->map_path);
    if (pose) RequireCenterOnMap(args->pose, pose->pose, map, args->map_path);
    if (format != LayerFileFormat::kNpy) {
      RequireLayerPngFits(map.geometry(), "the map '" + args->map_path + "'");
    }
    const bool need_features = std::any_of(specs.begin(), specs.end(),
                                           [](const LayerSpec& s) { return s.needs_features; });
    if (need_features) WarnIfRadiiTooSmall(feature_options, map, args->map_path);
    const FeatureMap features =
        need_features ? ComputeFeatureMapFast(map, feature_options) : FeatureMap();
    const LayerInputs inputs{map, features, pose};

    LayerExporter exporter(args->out, format, map.geometry(), args->map_path);
    nlohmann::ordered_json layers = nlohmann::ordered_json::array();
    for (const LayerSpec& spec : specs) {
      const MapLayer layer = ComputeMapLayer(inputs, spec);
      exporter.Write(layer);
      const LayerGrayScale scale = GrayScaleOf(layer);
      const auto nan = std::count_if(layer.values.begin(), layer.values.end(),
                                     [](double v) { return !std::isfinite(v); });
      if (args->json) {
        layers.push_back({{"name", layer.name},
                          {"unit", layer.unit},
                          {"min", scale.min ? nlohmann::ordered_json(*scale.min) : nullptr},
                          {"max", scale.max ? nlohmann::ordered_json(*scale.max) : nullptr},
                          {"nan_cells", nan}});
      } else {
        std::cout << layer.name << " [" << layer.unit << "]: ";
        if (scale.min) {
          std::cout << *scale.min << " .. " << *scale.max;
        } else {
          std::cout << "no finite value";
        }
        std::cout << ", " << nan << " of " << layer.values.size() << " cells NaN\n";
      }
    }
    const std::string index = exporter.Finish();
    if (args->json) {
      PrintJson(nlohmann::ordered_json{{"map", args->map_path},
                                       {"out", args->out},
                                       {"format", args->format},
                                       {"cols", map.cols()},
                                       {"rows", map.rows()},
                                       {"layers", layers},
                                       {"index", index},
                                       {"files", exporter.files()}});
    } else {
      std::cout << "wrote " << exporter.files().size() << " files to " << args->out << " (index "
                << index << ")\n";
    }
    return 0;
  };
}

FOOTHOLD_COMMAND("export", "map layers as NumPy .npy and 16-bit PNG files", 25, SetupExport);

}  // namespace
}  // namespace foothold::cli
