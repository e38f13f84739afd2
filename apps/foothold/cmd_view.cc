// foothold view: a PNG of one layer of a saved elevation map -- elevation (Eq. 10), the valid
// flag (Eq. 11), points per cell, or a PCA feature of Section 3.2 / 4.2 at one radius -- with its
// colour bar or legend, invalid cells in their own colour, axes in metres. Layers and colours:
// docs/REPORT.md; JSON: docs/JSON.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/format.h"
#include "foothold/base/parse.h"
#include "foothold/output/elevation_figure.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/perception/terrain_features.h"

namespace foothold::cli {
namespace {

/// One drawable layer.
struct Layer {
  const char* name;
  const char* unit;       // JSON unit; nullptr for the flag and the RGB normal
  const char* bar_title;  // colour-bar title (layer and unit); nullptr without a bar
  const char* invalid;    // legend text of the cells without a value
  bool feature;           // needs the PCA at --radius
  ColorMapKind colors;
};

// Curvature and slope are "hot = steep / rough", as the cost ramp; the others are viridis.
constexpr Layer kLayers[] = {
    {"elevation", "m", "elevation [m]", "no data (no points, Eq. 11)", false,
     ColorMapKind::kViridis},
    {"valid", nullptr, nullptr, "invalid (no points, Eq. 11)", false, ColorMapKind::kViridis},
    {"points", "points", "points per cell", "no points (Eq. 11)", false, ColorMapKind::kViridis},
    {"normal", nullptr, nullptr, "no normal (PCA invalid)", true, ColorMapKind::kViridis},
    {"curvature", "1", "curvature (Eq. 18) [-]", "no curvature (PCA invalid)", true,
     ColorMapKind::kTurbo},
    {"slope", "deg", "slope f2 [deg]", "no slope (PCA invalid)", true, ColorMapKind::kTurbo},
    {"concavity", "deg", "concavity f3 [deg]", "no concavity (PCA invalid or a height missing)",
     true, ColorMapKind::kViridis},
    {"disk_points", "points", "points within r (Eq. 12)", "no points within r", true,
     ColorMapKind::kViridis},
};

/// Colour of a valid cell on the `valid` layer: a blue none of the other colours uses.
constexpr Rgb kValidColor{40, 110, 190};

struct ViewOptions {
  std::string map, png, layer{"elevation"}, radius{"0.02"}, zoom;
  bool json = false;
};

[[noreturn]] void UsageError(const std::string& sentence) {
  throw CLI::ValidationError(sentence);
}

std::string LayerNames() {
  std::string names;
  for (const Layer& l : kLayers) names += (names.empty() ? "" : ", ") + std::string(l.name);
  return names;
}

const Layer& FindLayer(const std::string& name) {
  for (const Layer& l : kLayers) {
    if (name == l.name) return l;
  }
  UsageError("--layer: unknown layer '" + name + "'; the layers are " + LayerNames() + ".");
}

// --radius must be one of the FeatureMap's radii (Section 4.2); returns its index.
int RadiusIndex(const std::string& text, const FeatureOptions& features) {
  double r = 0.0;
  try {
    r = ParseNumber(text, "--radius");
  } catch (const InputError& e) {
    UsageError(e.what());
  }
  for (int k = 0; k < kFeatureRadiusCount; ++k) {
    if (std::abs(r - features.radii_m[static_cast<std::size_t>(k)]) < 1e-9) return k;
  }
  UsageError("--radius: the PCA radius must be 0.02 or 0.05 m (Section 4.2), got '" + text + "'.");
}

std::optional<MapWindow> ParseZoom(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::vector<double> v;
  try {
    v = ParseNumberList(text, 4, "--zoom");
  } catch (const InputError& e) {
    UsageError(e.what());
  }
  if (!(v[2] > v[0] && v[3] > v[1])) {
    UsageError("--zoom: X1 must exceed X0 and Y1 exceed Y0, got '" + text + "'.");
  }
  for (const double c : v) {
    if (!(std::abs(c) <= kMaxPointCoordinateM)) {
      UsageError("--zoom: '" + text +
                 "' has a coordinate beyond +-1e6 m, the limit of a map's "
                 "coordinates (kMaxPointCoordinateM).");
    }
  }
  return MapWindow{{v[0], v[2]}, {v[1], v[3]}};
}

void RequireDistinctOutput(const std::string& map, const std::string& png) {
  std::error_code ec;
  const bool same =
      std::filesystem::equivalent(map, png, ec) ||
      std::filesystem::weakly_canonical(map, ec) == std::filesystem::weakly_canonical(png, ec);
  if (same) UsageError("--png: the output '" + png + "' is the input map file.");
}

/// The layer's value of every cell (NaN = none) and, for `normal`, its colour.
struct LayerValues {
  std::vector<double> values;
  std::vector<std::optional<Rgb>> normal_rgb;
};

// Normal as colour: each component n in [-1, 1] to round(255 (n + 1) / 2).
Rgb NormalColor(const Eigen::Vector3d& n) {
  const auto c = [](double v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(127.5 * (v + 1.0), 0.0, 255.0)));
  };
  return {c(n.x()), c(n.y()), c(n.z())};
}

LayerValues ComputeLayer(const ElevationMap& map, const Layer& layer, int radius_index) {
  const GridGeometry& g = map.geometry();
  LayerValues out;
  out.values.assign(g.cell_count(), std::nan(""));
  const std::string name = layer.name;
  if (!layer.feature) {
    for (int j = 0; j < g.rows; ++j) {
      for (int i = 0; i < g.cols; ++i) {
        const CellIndex c{i, j};
        if (!map.valid(c)) continue;
        out.values[g.Linear(c)] = name == "elevation" ? *map.elevation(c)
                                  : name == "points"  ? double(map.point_count(c))
                                                      : 1.0;
      }
    }
    return out;
  }
  const FeatureOptions options;  // Section 4.2: 2 cm and 5 cm
  const double r = options.radii_m[static_cast<std::size_t>(radius_index)];
  const FeatureMap features = ComputeFeatureMapFast(map, options);
  if (name == "normal") out.normal_rgb.assign(g.cell_count(), std::nullopt);
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      const CellIndex c{i, j};
      const std::size_t k = g.Linear(c);
      const PcaResult& pca = features.at_linear(k, radius_index);
      if (name == "disk_points") {
        if (pca.points > 0) out.values[k] = pca.points;
        continue;
      }
      if (!pca.valid) continue;
      if (name == "normal") {
        out.values[k] = pca.normal.z();
        out.normal_rgb[k] = NormalColor(pca.normal);
      } else if (name == "curvature") {
        out.values[k] = pca.curvature;
      } else if (name == "slope") {
        out.values[k] = SlopeDeg(pca.normal);
      } else if (const auto f3 = ConcavityDeg(map, c, pca.normal, r)) {
        out.values[k] = *f3;
      }
    }
  }
  return out;
}

/// What was drawn, for the JSON and text output.
struct DrawnSummary {
  std::optional<std::pair<double, double>> range;
  std::size_t cells{0}, valid{0};
  AxisRange x, y;  // World extent drawn [m].
  PixelRect area;  // Where it is in the image [px].
};

DrawnSummary Summarize(const ElevationMap& map, const MapFigureOptions& figure,
                       const std::vector<double>& values) {
  const GridGeometry& g = map.geometry();
  const PlotTransform t = ElevationFigureTransform(map, figure);
  DrawnSummary s;
  s.x = t.x_range();
  s.y = t.y_range();
  s.area = t.area();
  const int i0 = static_cast<int>(std::lround((s.x.min - g.origin.x()) / g.resolution_m));
  const int i1 = static_cast<int>(std::lround((s.x.max - g.origin.x()) / g.resolution_m));
  const int j0 = static_cast<int>(std::lround((s.y.min - g.origin.y()) / g.resolution_m));
  const int j1 = static_cast<int>(std::lround((s.y.max - g.origin.y()) / g.resolution_m));
  for (int j = j0; j < j1; ++j) {
    for (int i = i0; i < i1; ++i) {
      ++s.cells;
      const double v = values[g.Linear({i, j})];
      if (std::isnan(v)) continue;
      ++s.valid;
      if (!s.range) s.range = std::pair<double, double>{v, v};
      s.range->first = std::min(s.range->first, v);
      s.range->second = std::max(s.range->second, v);
    }
  }
  return s;
}

// The figure of `layer`: elevation as the figure draws it, the flag as a class, the normal as
// RGB, any other layer as a scalar overlay over the drawn cells' value range.
MapFigureOptions LayerFigure(const ElevationMap& map, const Layer& layer, const LayerValues& v,
                             const std::optional<MapWindow>& window, const std::string& title) {
  MapFigureOptions figure;
  figure.title = title;
  figure.window = window;
  figure.invalid_legend = layer.invalid;
  const std::string name = layer.name;
  if (name == "elevation") return figure;
  figure.draw_elevation = false;
  if (name == "valid") {
    CellCategoryOverlay classes;
    classes.categories = {{"valid (Eq. 11)", kValidColor, std::nullopt}};
    classes.category.assign(v.values.size(), -1);
    for (std::size_t k = 0; k < v.values.size(); ++k) {
      if (!std::isnan(v.values[k])) classes.category[k] = 0;
    }
    figure.cell_categories = classes;
    return figure;
  }
  if (name == "normal") {
    figure.cell_colors = CellColorOverlay{v.normal_rgb};
    return figure;
  }
  const auto range = Summarize(map, figure, v.values).range;
  CellScalarOverlay overlay;
  overlay.values = v.values;
  overlay.kind = layer.colors;
  overlay.title = layer.bar_title;
  if (range) {
    // A constant layer gets a small span so the colour bar has one.
    const double pad =
        range->second > range->first ? 0.0 : std::max(1e-3, 0.05 * std::abs(range->first));
    overlay.min = range->first - pad;
    overlay.max = range->second + pad;
  }
  figure.cell_overlay = overlay;
  return figure;
}

nlohmann::json Pair(double a, double b) {
  return nlohmann::json::array({a, b});
}

std::function<int()> SetupView(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  app.add_option("MAP", o->map, "map file written by `foothold map` (docs/MAP_FORMAT.md)")
      ->required();
  app.add_option("--png", o->png, "PNG file to write")->required();
  app.add_option("--layer", o->layer, "what to draw: " + LayerNames());
  app.add_option("--radius", o->radius,
                 "PCA radius [m] of normal, curvature, slope, concavity, disk_points: 0.02 "
                 "or 0.05 (Section 4.2)");
  app.add_option("--zoom", o->zoom,
                 "draw only X0,Y0,X1,Y1 [m] (widened to whole cells); default: the whole map");
  app.add_flag("--json", o->json, "print one JSON object on what was drawn");
  app.footer(
      "Cells without a value of the layer (no points, PCA invalid) are drawn grey with a legend "
      "entry. Nothing is written when an error occurs. Layers: docs/REPORT.md.");
  return [o]() {
    const Layer& layer = FindLayer(o->layer);
    const FeatureOptions features;
    const int radius_index = RadiusIndex(o->radius, features);
    const std::optional<MapWindow> window = ParseZoom(o->zoom);
    RequireDistinctOutput(o->map, o->png);
    const ElevationMap map = LoadElevationMap(o->map);
    const GridGeometry& g = map.geometry();
    if (window && (window->x.max <= g.origin.x() || window->y.max <= g.origin.y() ||
                   window->x.min >= g.origin.x() + g.cols * g.resolution_m ||
                   window->y.min >= g.origin.y() + g.rows * g.resolution_m)) {
      UsageError("--zoom: the window '" + o->zoom + "' misses the map '" + o->map +
                 "', which covers x [" + FormatFixed(g.origin.x(), 4) + ", " +
                 FormatFixed(g.origin.x() + g.cols * g.resolution_m, 4) + ") and y [" +
                 FormatFixed(g.origin.y(), 4) + ", " +
                 FormatFixed(g.origin.y() + g.rows * g.resolution_m, 4) + ") m.");
    }
    const double radius = features.radii_m[static_cast<std::size_t>(radius_index)];
    std::string title =
        std::string(layer.name) + " of " + std::filesystem::path(o->map).filename().string();
    if (layer.feature) title += ", r = " + FormatFixed(100.0 * radius, 0) + " cm";
    if (std::string(layer.name) == "normal") title += ", RGB = (n + 1) / 2";
    const LayerValues values = ComputeLayer(map, layer, radius_index);
    const MapFigureOptions figure = LayerFigure(map, layer, values, window, title);
    const Figure image = RenderElevationMapFigure(map, figure);
    image.SavePng(o->png);

    const DrawnSummary s = Summarize(map, figure, values.values);
    const bool scalar = layer.unit != nullptr;
    if (o->json) {
      const nlohmann::ordered_json j = {
          {"map", o->map},
          {"png", o->png},
          {"layer", layer.name},
          {"unit", scalar ? nlohmann::ordered_json(layer.unit) : nullptr},
          {"radius", layer.feature ? nlohmann::ordered_json(radius) : nullptr},
          {"range", scalar && s.range
                        ? nlohmann::ordered_json(Pair(s.range->first, s.range->second))
                        : nullptr},
          {"cells", s.cells},
          {"valid_cells", s.valid},
          {"invalid_cells", s.cells - s.valid},
          {"window", {{"x", Pair(s.x.min, s.x.max)}, {"y", Pair(s.y.min, s.y.max)}}},
          {"image", {image.width(), image.height()}},
          {"plot_area",
           {{"x", s.area.x}, {"y", s.area.y}, {"width", s.area.width}, {"height", s.area.height}}}};
      PrintJson(j);
      return 0;
    }
    std::cout << "layer " << layer.name;
    if (layer.feature) std::cout << " at r = " << FormatFixed(radius, 2) << " m";
    if (scalar && s.range) {
      std::cout << ", values [" << s.range->first << ", " << s.range->second << "] " << layer.unit;
    }
    std::cout << "\n"
              << s.cells << " cells drawn, " << s.valid << " with a value, " << s.cells - s.valid
              << " without\n"
              << "wrote " << o->png << " (" << image.width() << " x " << image.height() << " px)\n";
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("view", "PNG of one layer of a map: elevation, valid, points, features", 22,
                 SetupView);

}  // namespace foothold::cli
