// foothold compare-maps: two elevation maps of the same place compared cell by cell, e.g. the map
// of registered camera frames against the map their true poses give (docs/LOCALISATION.md, "Many
// frames at once").
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "foothold/base/error.h"
#include "foothold/base/parse.h"
#include "foothold/perception/map_comparison.h"
#include "foothold/perception/map_io.h"

namespace foothold::cli {
namespace {

struct CompareMapsOptions {
  std::string reference, map;
  double tolerance_m{0.02};
  std::string region;
  bool json = false;
};

MapComparisonOptions ParseComparisonOptions(const CompareMapsOptions& o) {
  MapComparisonOptions options;
  options.tolerance_m = o.tolerance_m;
  if (!o.region.empty()) {
    const auto v = ParseNumberList(o.region, 4, "--region");
    options.region = Eigen::Vector4d(v[0], v[1], v[2], v[3]);
  }
  return options;
}

void PrintComparison(const CompareMapsOptions& o, const MapComparison& c) {
  std::cout << o.map << " against " << o.reference << (o.region.empty() ? "" : " in ") << o.region
            << ":\n";
  std::cout << "covers " << c.shared_cells << " of the reference's " << c.reference_cells
            << " measured cells (" << 100.0 * c.coverage() << " %)\n";
  std::cout << c.agreeing_cells << " of the " << c.shared_cells << " shared cells ("
            << 100.0 * c.agreement() << " %) lie within " << o.tolerance_m << " m\n";
  std::cout << "height error (map - reference): mean " << c.mean_error_m << " m, RMS "
            << c.rms_error_m << " m, largest " << c.max_abs_error_m << " m\n";
}

std::function<int()> SetupCompareMaps(CLI::App& app) {
  auto o = std::make_shared<CompareMapsOptions>();
  app.add_option("REFERENCE", o->reference, "the reference map (docs/MAP_FORMAT.md)")->required();
  app.add_option("MAP", o->map, "the map compared with it, on the same grid")->required();
  app.add_option("--tolerance", o->tolerance_m,
                 "a shared cell agrees when the heights differ by at most this [m]")
      ->check(FiniteIn(0.0, 1e6, true))
      ->capture_default_str();
  app.add_option("--region", o->region,
                 "count only the reference's cells whose centre lies in XMIN,XMAX,YMIN,YMAX [m]; "
                 "default: all");
  app.add_flag("--json", o->json, "print one JSON object");
  app.footer(
      "Only measured cells count (filled ones are unknown). Both maps must have the same cell "
      "side and origins a whole number of cells apart: build them with the same --resolution "
      "and --origin.");
  return [o]() {
    const MapComparisonOptions options =
        ParseOptionValue([&] { return ParseComparisonOptions(*o); });
    const MapComparison c =
        CompareElevationMaps(LoadElevationMap(o->reference), LoadElevationMap(o->map), options);
    if (o->json) {
      PrintJson(nlohmann::ordered_json{{"reference_cells", c.reference_cells},
                                       {"shared_cells", c.shared_cells},
                                       {"agreeing_cells", c.agreeing_cells},
                                       {"coverage", c.coverage()},
                                       {"agreement", c.agreement()},
                                       {"mean_error_m", c.mean_error_m},
                                       {"rms_error_m", c.rms_error_m},
                                       {"max_abs_error_m", c.max_abs_error_m}});
      return 0;
    }
    PrintComparison(*o, c);
    return 0;
  };
}

}  // namespace

FOOTHOLD_COMMAND("compare-maps", "two elevation maps compared cell by cell", 23, SetupCompareMaps);

}  // namespace foothold::cli
