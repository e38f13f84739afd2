// foothold_real_data: the selection on real maps over seeded random body poses, the numbers of
// docs/REAL_DATA.md. Not a test and not a benchmark: a measurement.
//
//   build/bench/foothold_real_data [--poses N] [--seed S] [--weights W] NAME=MAP ...
//
// For each map: its cells (measured, filled, unknown), then N body poses drawn uniformly over its
// measured cells with a uniform heading, the paper's selection at each (shipped weights, level
// trunk at the default body height), and per leg: chosen or not and why, whether the leg was
// eligible (at least half of its candidate region measured, and some measured cell of it within
// reach), and the measured height spread within 2 cm of every chosen foothold.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "foothold/core/error.h"
#include "foothold/cost/cost_weights.h"
#include "foothold/features/cell_disk.h"
#include "foothold/map/map_io.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/robot_model.h"
#include "foothold/select/foothold_selector.h"

namespace foothold {
namespace {

struct Tally {
  int legs{0}, chosen{0}, eligible{0}, eligible_chosen{0}, poses_off_map{0};
  ExclusionCounts excluded;           // summed over the legs without a foothold
  ExclusionCounts excluded_eligible;  // the same, over the eligible ones
  int no_choice_unreachable_only{0};
  double max_spread{0.0}, sum_spread{0.0};
};

double MeasuredSpread(const ElevationMap& map, CellIndex c, double radius) {
  const CellDisk disk(radius, map.resolution());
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
      reachable = LegIkWorld(model, s.leg, r.pose, r.body_z_W,
                             Eigen::Vector3d(c.p_W.x(), c.p_W.y(), *z))
                      .ok();
    }
  }
  return 2 * measured >= static_cast<int>(s.cells.size()) && reachable;
}

void Add(ExclusionCounts& sum, const ExclusionCounts& e) {
  sum.invalid += e.invalid;
  sum.curvature += e.curvature;
  sum.unreachable += e.unreachable;
  sum.filled += e.filled;
  sum.slope += e.slope;
  sum.height_spread += e.height_spread;
  InvalidCounts& w = sum.why_invalid;
  const InvalidCounts& v = e.why_invalid;
  w.off_map += v.off_map;
  w.no_height += v.no_height;
  w.too_few_points += v.too_few_points;
  w.degenerate += v.degenerate;
  w.circle += v.circle;
  w.uphill += v.uphill;
}

void Study(const std::string& name, const std::string& path, int poses, unsigned seed,
           const CostWeights& weights) {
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
              name.c_str(), path.c_str(), g.cols, g.rows, g.resolution, measured.size(),
              100.0 * static_cast<double>(measured.size()) / static_cast<double>(g.cell_count()),
              map.filled_cell_count(),
              g.cell_count() - measured.size() - map.filled_cell_count());
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, measured.size() - 1);
  std::uniform_real_distribution<double> heading(0.0, 2.0 * std::numbers::pi);
  Tally t;
  const SelectionOptions options;
  for (int p = 0; p < poses; ++p) {
    const BodyPose2 pose{g.CellCenter(measured[pick(rng)]), heading(rng)};
    SelectionResult r;
    try {
      r = SelectFootholds(model, map, weights, pose, options);
    } catch (const InputError&) {
      ++t.poses_off_map;
      continue;
    }
    for (const LegSelection& s : r.legs) {
      ++t.legs;
      const bool eligible = Eligible(model, map, r, s);
      t.eligible += eligible;
      if (s.chosen) {
        ++t.chosen;
        t.eligible_chosen += eligible;
        const double spread = MeasuredSpread(map, s.cells[*s.chosen].cell, 0.02);
        t.max_spread = std::max(t.max_spread, spread);
        t.sum_spread += spread;
      } else {
        Add(t.excluded, s.excluded);
        if (eligible) Add(t.excluded_eligible, s.excluded);
      }
    }
  }
  const auto print_reasons = [](const char* which, const ExclusionCounts& e) {
    const InvalidCounts& w = e.why_invalid;
    std::printf("  region cells of the %s legs without a foothold: invalid %d (off map %d, no "
                "height %d, too few points %d, degenerate %d, circle %d, uphill %d), filled %d, "
                "curvature %d, slope %d, height spread %d, unreachable %d\n",
                which, e.invalid, w.off_map, w.no_height, w.too_few_points, w.degenerate,
                w.circle, w.uphill, e.filled, e.curvature, e.slope, e.height_spread,
                e.unreachable);
  };
  std::printf("  poses %d (off the map %d), legs %d: foothold %d (%.1f %%); eligible %d: foothold "
              "%d (%.1f %%)\n",
              poses, t.poses_off_map, t.legs, t.chosen, 100.0 * t.chosen / std::max(1, t.legs),
              t.eligible, t.eligible_chosen, 100.0 * t.eligible_chosen / std::max(1, t.eligible));
  print_reasons("", t.excluded);
  print_reasons("eligible", t.excluded_eligible);
  std::printf("  measured height spread within 2 cm of the chosen footholds: mean %.4f m, max "
              "%.4f m\n",
              t.chosen ? t.sum_spread / t.chosen : 0.0, t.max_spread);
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
    } else if (arg.find('=') != std::string::npos) {
      maps.push_back(arg);
    } else {
      std::cerr << "usage: foothold_real_data [--poses N] [--seed S] [--weights W] NAME=MAP...\n";
      return 2;
    }
  }
  try {
    const foothold::CostWeights w = foothold::LoadWeightsOrPreset(weights);
    for (const std::string& m : maps) {
      const auto eq = m.find('=');
      foothold::Study(m.substr(0, eq), m.substr(eq + 1), poses, seed, w);
    }
  } catch (const foothold::InputError& e) {
    std::cerr << "foothold_real_data: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
