// foothold_real_data: the selection on real maps over seeded random body poses, the numbers of
// docs/REAL_DATA.md. Not a test and not a benchmark: a measurement.
//
//   build/bench/foothold_real_data [--poses N] [--seed S] [--weights W] NAME=MAP[@R1,R2] ...
//   build/bench/foothold_real_data --sparse
//
// For each map: its cells (measured, filled, unknown), then N body poses drawn uniformly over its
// measured cells with a uniform heading, the paper's selection at each (shipped weights, level
// trunk at the default body height), and per leg: chosen or not and why, whether the leg was
// eligible (at least half of its candidate region measured, and some measured cell of it within
// reach), and the measured height spread within 2 cm of every chosen foothold.
//
// --sparse: how the PCA degrades as points thin out. Analytic terrains (a 20 deg plane and rough
// ground) sampled at 8 down to 0.25 points per 1 cm cell with 2 mm noise; per density and radius,
// the share of measured cells whose PCA is valid and whose f3 circle is complete, and the median
// and 95th percentile angle between the PCA normal and the terrain's true normal (from its
// height function's gradient).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/perception/cell_disk.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/map_io.h"
#include "foothold/perception/terrain_features.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/robot_model.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

struct Tally {
  int legs{0}, chosen{0}, eligible{0}, eligible_chosen{0}, poses_off_map{0};
  ExclusionCounts excluded;           // summed over the legs without a foothold
  ExclusionCounts excluded_eligible;  // the same, over the eligible ones
  int no_choice_unreachable_only{0};
  double max_spread{0.0}, sum_spread{0.0};
  int check_rejects{0};  // chosen footholds (by cost alone) that the leg check rejects
};

double MeasuredSpread(const ElevationMap& map, CellIndex c, double radius) {
  const CellDisk disk(radius, map.resolution_m());
  double lo = 1e300, hi = -1e300;
  for (const CellOffset& o : disk.offsets()) {
    const CellIndex q{c.i + o.di, c.j + o.dj};
    if (!map.geometry().Contains(q)) continue;
    if (const auto z = map.elevation(q)) {
      lo = std::min(lo, *z);
      hi = std::max(hi, *z);
    }
  }
  return hi > lo ? hi - lo : 0.0;
}

// The radius of the reported height spread [m]: 2 cm, or one cell on a coarser map (where 2 cm
// holds the cell alone).
double SpreadProbeRadius(const ElevationMap& map) {
  return std::max(0.02, map.resolution_m());
}

// At least half of the region's cells measured and one of them within reach.
bool Eligible(const RobotModel& model, const ElevationMap& map, const SelectionResult& r,
              const LegSelection& s) {
  int measured = 0;
  bool reachable = false;
  for (const RegionCell& c : s.cells) {
    if (!map.geometry().Contains(c.cell)) continue;
    const auto z = map.elevation(c.cell);
    if (!z) continue;
    ++measured;
    if (!reachable) {
      reachable =
          LegIkWorld(model, s.leg, r.pose, r.body_z_W, Eigen::Vector3d(c.p_W.x(), c.p_W.y(), *z))
              .ok();
    }
  }
  return 2 * measured >= static_cast<int>(s.cells.size()) && reachable;
}

void Study(const std::string& name, const std::string& path, int poses, unsigned seed,
           const CostWeights& weights, const SelectionOptions& options) {
  const ElevationMap map = LoadElevationMap(path);
  const RobotModel model = RobotModel::Paper();
  const GridGeometry& g = map.geometry();
  std::vector<CellIndex> measured;
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.cols; ++i) {
      if (map.valid({i, j})) measured.push_back({i, j});
    }
  }
  std::printf("%s: %s, %d x %d cells of %.3f m, measured %zu (%.1f %%), filled %zu, unknown %zu\n",
              name.c_str(), path.c_str(), g.cols, g.rows, g.resolution_m, measured.size(),
              100.0 * static_cast<double>(measured.size()) / static_cast<double>(g.cell_count()),
              map.filled_cell_count(), g.cell_count() - measured.size() - map.filled_cell_count());
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, measured.size() - 1);
  std::uniform_real_distribution<double> heading(0.0, 2.0 * std::numbers::pi);
  Tally t;
  for (int p = 0; p < poses; ++p) {
    const BodyPose2 pose{g.CellCenter(measured[pick(rng)]), heading(rng)};
    SelectionResult r;
    try {
      r = SelectFootholds(model, map, weights, pose, options);
    } catch (const InputError&) {
      ++t.poses_off_map;
      continue;
    }
    const CheckedSelectionResult checked =
        SelectFootholdsChecked(model, map, weights, pose, options);
    for (const LegSelection& s : r.legs) {
      const LegCheckSearch& c = checked.CheckOf(s.leg);
      t.check_rejects += s.chosen && c.unchecked && c.chosen != c.unchecked;
      ++t.legs;
      const bool eligible = Eligible(model, map, r, s);
      t.eligible += eligible;
      if (s.chosen) {
        ++t.chosen;
        t.eligible_chosen += eligible;
        const double spread = MeasuredSpread(map, s.cells[*s.chosen].cell, SpreadProbeRadius(map));
        t.max_spread = std::max(t.max_spread, spread);
        t.sum_spread += spread;
      } else {
        t.excluded += s.excluded;
        if (eligible) t.excluded_eligible += s.excluded;
      }
    }
  }
  const auto print_reasons = [](const char* which, const ExclusionCounts& e) {
    const InvalidCounts& w = e.why_invalid;
    std::printf(
        "  region cells of the %s legs without a foothold: invalid %d (off map %d, no "
        "height %d, too few points %d, degenerate %d, circle %d, uphill %d), filled %d, "
        "curvature %d, slope %d, height spread %d, unreachable %d\n",
        which, e.invalid, w.off_map, w.no_height, w.too_few_points, w.degenerate, w.circle,
        w.uphill, e.filled, e.curvature, e.slope, e.height_spread, e.unreachable);
  };
  std::printf(
      "  poses %d (off the map %d), legs %d: foothold %d (%.1f %%); eligible %d: foothold "
      "%d (%.1f %%)\n",
      poses, t.poses_off_map, t.legs, t.chosen, 100.0 * t.chosen / std::max(1, t.legs), t.eligible,
      t.eligible_chosen, 100.0 * t.eligible_chosen / std::max(1, t.eligible));
  std::printf("  chosen footholds the leg check rejects: %d of %d (%.1f %%)\n", t.check_rejects,
              t.chosen, 100.0 * t.check_rejects / std::max(1, t.chosen));
  print_reasons("", t.excluded);
  print_reasons("eligible", t.excluded_eligible);
  std::printf(
      "  measured height spread within %.0f cm of the chosen footholds: mean %.4f m, max "
      "%.4f m\n",
      100.0 * SpreadProbeRadius(map), t.chosen ? t.sum_spread / t.chosen : 0.0, t.max_spread);
}

// The true unit normal of `terrain` at (x, y), from central differences of its height [1].
Eigen::Vector3d TrueNormal(const Terrain& terrain, double x, double y) {
  constexpr double h = 1e-5;
  const double dx = (terrain.HeightAt(x + h, y) - terrain.HeightAt(x - h, y)) / (2 * h);
  const double dy = (terrain.HeightAt(x, y + h) - terrain.HeightAt(x, y - h)) / (2 * h);
  return Eigen::Vector3d(-dx, -dy, 1.0).normalized();
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// A plane rising along x at `slope` [1].
struct TiltedPlane final : Terrain {
  double slope;
  explicit TiltedPlane(double s) : slope(s) {}
  double HeightAt(double x, double) const override { return slope * x; }
  std::string name() const override { return "tilted plane"; }
  Eigen::Vector4d extent() const override { return {0.0, 1.0, 0.0, 1.0}; }
};

void SparseStudy() {
  const TiltedPlane plane(std::tan(20.0 * std::numbers::pi / 180.0));
  const std::unique_ptr<Terrain> rough = MakeRoughTerrain(3, 0.05, {0.0, 1.0, 0.0, 1.0});
  const std::vector<std::pair<const char*, const Terrain*>> scenes = {{"plane 20 deg", &plane},
                                                                      {"rough 5 cm", rough.get()}};
  std::printf(
      "| terrain | points per cell | radius | PCA valid | f3 circle complete | median "
      "normal error [deg] | 95th percentile [deg] |\n|---|---|---|---|---|---|---|\n");
  for (const auto& [name, terrain_ptr] : scenes) {
    const Terrain& terrain = *terrain_ptr;
    for (const double per_cell : {8.0, 4.0, 2.0, 1.0, 0.5, 0.25}) {
      SampleOptions sample;
      sample.density_per_m2 = per_cell * 1e4;  // 1 cm cells
      sample.noise_sigma_m = 0.002;
      sample.seed = 11;
      MapOptions options;
      options.resolution_m = 0.01;
      options.origin = Eigen::Vector2d(0.0, 0.0);
      const ElevationMap map = BuildElevationMap(SampleTerrain(terrain, sample), options).map;
      const FeatureMap features = ComputeFeatureMapFast(map);
      const GridGeometry& g = map.geometry();
      for (int k = 0; k < kFeatureRadiusCount; ++k) {
        std::vector<double> errors;
        std::size_t measured = 0, valid = 0, circle = 0;
        for (int j = 6; j < g.rows - 6; ++j) {  // away from the map's edge
          for (int i = 6; i < g.cols - 6; ++i) {
            if (!map.valid({i, j})) continue;
            ++measured;
            const PcaResult& r = features.at({i, j}, k);
            if (!r.valid) continue;
            ++valid;
            const Eigen::Vector2d c = g.CellCenter({i, j});
            const Eigen::Vector3d n = TrueNormal(terrain, c.x(), c.y());
            errors.push_back(std::acos(std::min(1.0, std::abs(n.dot(r.normal)))) * 180.0 /
                             std::numbers::pi);
            circle += ConcavityDeg(map, {i, j}, r.normal, features.radius_m(k)).has_value();
          }
        }
        std::printf("| %s | %.2f | %.0f cm | %.1f %% | %.1f %% | %.2f | %.2f |\n", name, per_cell,
                    100.0 * features.radius_m(k),
                    100.0 * static_cast<double>(valid) / static_cast<double>(measured),
                    100.0 * static_cast<double>(circle) / static_cast<double>(measured),
                    Percentile(errors, 0.5), Percentile(errors, 0.95));
      }
    }
  }
}

}  // namespace
}  // namespace foothold

int main(int argc, char** argv) {
  int poses = 100;
  unsigned seed = 2019;  // the paper's year; any fixed value
  std::string weights = "default";
  std::vector<std::string> maps;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--poses" && a + 1 < argc) {
      poses = std::stoi(argv[++a]);
    } else if (arg == "--seed" && a + 1 < argc) {
      seed = static_cast<unsigned>(std::stoul(argv[++a]));
    } else if (arg == "--weights" && a + 1 < argc) {
      weights = argv[++a];
    } else if (arg == "--sparse") {
      foothold::SparseStudy();
      return 0;
    } else if (arg.find('=') != std::string::npos) {
      maps.push_back(arg);
    } else {
      std::cerr << "usage: foothold_real_data [--poses N] [--seed S] [--weights W] "
                   "NAME=MAP[@R1,R2]... | --sparse\n";
      return 2;
    }
  }
  try {
    const foothold::CostWeights w = foothold::LoadWeightsOrPreset(weights);
    for (const std::string& m : maps) {
      // NAME=MAP or NAME=MAP@R1,R2: PCA radii (and R1 as the spread radius) for a coarse map.
      const auto eq = m.find('=');
      const auto at = m.find('@', eq);
      foothold::SelectionOptions options;
      if (at != std::string::npos) {
        const std::string radii = m.substr(at + 1);
        const auto comma = radii.find(',');
        options.features.radii_m = {std::stod(radii.substr(0, comma)),
                                    std::stod(radii.substr(comma + 1))};
        options.spread_radius_m = options.features.radii_m[0];
      }
      foothold::Study(m.substr(0, eq), m.substr(eq + 1, at == std::string::npos ? at : at - eq - 1),
                      poses, seed, w, options);
    }
  } catch (const foothold::InputError& e) {
    std::cerr << "foothold_real_data: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
