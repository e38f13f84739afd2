// Timings of the hot path on the terrain of docs/PERFORMANCE.md: a seeded 3 m x 3 m rough
// terrain sampled with 250,000 points, mapped at 1 cm (300 x 300 cells).
//   BM_BuildMap              cloud -> ElevationMap (Section 3.1) (arg: 0 no hole filling, 1 with)
//   BM_FeatureMapFast        PCA of every cell at 2 cm and 5 cm from the moments (arg: threads)
//   BM_FeatureMapReference   the same, literally from the points (Fig. 5, Eq. 13-18)
//   BM_FeatureMapOpen3D      outside baseline: Open3D KD-tree radius search + PCA per cell
//   BM_SelectFourFeet        selection for four feet, features on demand (args: 0 rect, 1 line;
//                            robot; feature set 0 paper, 1 extended)
//   BM_LegFeatures           leg and stance features of one leg's rect candidates (arg: robot)
//   BM_Frame*, BM_Memory*    per-frame mapping, in frame_update.cc (with the MuJoCo part)
// Run: build/bench/foothold_bench (Release build).
#include <benchmark/benchmark.h>
#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/utility/Eigen.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "bench_stats.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/pca.h"
#include "foothold/perception/point_buckets.h"
#include "foothold/perception/symmetric_eigen3.h"
#include "foothold/planning/checked_selection.h"
#include "foothold/planning/cost_weights.h"
#include "foothold/planning/foothold_selector.h"
#include "foothold/planning/leg_features.h"
#include "foothold/planning/tree_ensemble.h"
#include "foothold/robot/default_footholds.h"
#include "foothold/robot/kinematics.h"
#include "foothold/robot/leg_kinematics.h"
#include "foothold/robot/robot_model.h"
#include "foothold/robot/urdf_robot.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

constexpr std::uint64_t kSeed = 2019;  // the paper's year; any fixed value
constexpr double kExtentM = 3.0;       // 3 m x 3 m
constexpr double kPoints = 250000.0;   // 500 x 500 jittered samples
constexpr double kResolutionM = 0.01;  // Table 6: 1 cm cells

struct Scene {
  PointCloud cloud;
  ElevationMap map;
  std::unique_ptr<PointBuckets> buckets;
};

const Scene& TheScene() {
  static const Scene scene = [] {
    Scene s;
    const auto terrain = MakeRoughTerrain(kSeed, 0.05, {0.0, kExtentM, 0.0, kExtentM});
    SampleOptions options;
    options.density_per_m2 = kPoints / (kExtentM * kExtentM);
    options.noise_sigma_m = 0.002;
    options.seed = kSeed;
    s.cloud = SampleTerrain(*terrain, options);
    MapOptions map_options;
    map_options.resolution_m = kResolutionM;
    s.map = BuildElevationMap(s.cloud, map_options, "bench terrain").map;
    s.buckets = std::make_unique<PointBuckets>(s.map.geometry(), s.cloud);
    return s;
  }();
  return scene;
}

using bench::Min;

void SetCellCounters(benchmark::State& state, const ElevationMap& map) {
  const double cells = static_cast<double>(map.geometry().cell_count());
  state.counters["cells"] = cells;
  state.counters["cells_per_s"] =
      benchmark::Counter(cells, benchmark::Counter::kIsIterationInvariantRate);
}

// Arg: 0 without hole filling, 1 with the default (MapOptions::fill_holes_m, 0.1 m).
void BM_BuildMap(benchmark::State& state) {
  const Scene& s = TheScene();
  MapOptions options;
  options.resolution_m = kResolutionM;
  if (state.range(0) == 0) options.fill_holes_m = 0.0;
  for (auto _ : state) {
    MapBuildResult built = BuildElevationMap(s.cloud, options, "bench terrain");
    benchmark::DoNotOptimize(built.map.all_moments().data());
  }
  state.counters["points"] = static_cast<double>(s.cloud.size());
  state.counters["points_per_s"] = benchmark::Counter(
      static_cast<double>(s.cloud.size()), benchmark::Counter::kIsIterationInvariantRate);
  const MapBuildResult built = BuildElevationMap(s.cloud, options, "bench terrain");
  state.counters["cells"] = static_cast<double>(built.map.geometry().cell_count());
  state.counters["unmeasured"] =
      static_cast<double>(built.map.geometry().cell_count() - built.map.valid_cell_count());
  state.counters["filled"] = static_cast<double>(built.stats.filled_cells);
}
BENCHMARK(BM_BuildMap)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", Min);

void BM_FeatureMapFast(benchmark::State& state) {
  const Scene& s = TheScene();
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    FeatureMap f = ComputeFeatureMapFast(s.map, {}, threads);
    benchmark::DoNotOptimize(f.at_linear(0, 0).curvature);
  }
  SetCellCounters(state, s.map);
}
BENCHMARK(BM_FeatureMapFast)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", Min);

void BM_FeatureMapReference(benchmark::State& state) {
  const Scene& s = TheScene();
  for (auto _ : state) {
    FeatureMap f = ComputeFeatureMapReference(s.map, *s.buckets);
    benchmark::DoNotOptimize(f.at_linear(0, 0).curvature);
  }
  SetCellCounters(state, s.map);
}
BENCHMARK(BM_FeatureMapReference)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", Min);

// Outside baseline: the usual point-cloud way, a KD-tree radius search around the cell centre
// at its elevation (a sphere, as in Fig. 4) and a PCA of the neighbours (Open3D's covariance,
// then the same closed-form solver as the fast path, so the difference is the neighbour search).
// Cells without an elevation have no query point and are skipped.
void BM_FeatureMapOpen3D(benchmark::State& state) {
  const Scene& s = TheScene();
  open3d::geometry::PointCloud o3d_cloud(s.cloud.points);
  const open3d::geometry::KDTreeFlann tree(o3d_cloud);
  const GridGeometry& g = s.map.geometry();
  const FeatureOptions options;
  std::vector<int> indices;
  std::vector<double> distance2;
  std::size_t valid = 0;
  for (auto _ : state) {
    valid = 0;
    for (int j = 0; j < g.rows; ++j) {
      for (int i = 0; i < g.cols; ++i) {
        const auto z = s.map.elevation({i, j});
        if (!z) continue;
        const Eigen::Vector2d c = g.CellCenter({i, j});
        const Eigen::Vector3d query(c.x(), c.y(), *z);
        for (double r : options.radii_m) {
          const int n = tree.SearchRadius(query, r, indices, distance2);
          if (n < static_cast<int>(kPcaMinPoints)) continue;
          const Eigen::Matrix3d cov =
              open3d::utility::ComputeCovariance(o3d_cloud.points_, indices);
          const auto e = internal::SolveSymmetricEigen3(cov(0, 0), cov(0, 1), cov(0, 2), cov(1, 1),
                                                        cov(1, 2), cov(2, 2));
          valid += e.l1 >= 0.0;
          benchmark::DoNotOptimize(e.v1);
        }
      }
    }
  }
  state.counters["valid_pca"] = static_cast<double>(valid);
  SetCellCounters(state, s.map);
}
BENCHMARK(BM_FeatureMapOpen3D)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", Min);

// Foothold selection for the four legs (Section 6.1) with the features computed on demand for
// the cells of the four rectangles only: what a robot recomputes every step. Arg: 0 = rect
// mode, 1 = line mode; second arg: 0 = the paper's robot (Eq. 1), 1 = Go1 read from its URDF,
// 2 = the paper's robot read from data/robots/paper.urdf. The body walks a fixed sequence of
// poses over the map so the cells differ from one iteration to the next.
RobotModel BenchRobot(std::int64_t which) {
  if (which == 1) return LoadRobotModel("go1");
  if (which == 2) return LoadRobotModel(ShippedRobotsDir() + "/paper.urdf");
  return RobotModel::Paper();
}

// Weights of the extended set: Table 4 for the 11 features of Eq. 20 and one weight per leg
// feature (their values do not change the work).
CostWeights ExtendedBenchWeights() {
  CostWeights w = CostWeights::Zero(FeatureSet::Extended());
  const CostWeights paper = PaperWeights();
  for (const Leg l : kAllLegs) {
    w.legs[l].head(kFeatureCount) = paper.legs[l];
    w.legs[l].tail(w.legs[l].size() - kFeatureCount).setConstant(-1e-3);
  }
  return w;
}

// A boosted model of the extended set with the shape of `train --model boosted`'s defaults
// (docs/LEARNING.md): 1000 trees of depth 2 per leg, splits on seeded features and thresholds
// (the time of an evaluation depends on the shape, not on what was learned).
CostWeights BoostedBenchWeights() {
  const FeatureSet& set = FeatureSet::Extended();
  std::mt19937_64 rng(2019);
  std::uniform_int_distribution<int> feature(0, set.size() - 1);
  std::uniform_real_distribution<float> value(-1.0F, 1.0F);
  PerLeg<TreeEnsemble> trees;
  for (const Leg l : kAllLegs) {
    TreeEnsemble& e = trees[l];
    e.feature_count = set.size();
    e.base_score = 0.5F;
    for (int t = 0; t < 1000; ++t) {
      Tree tree;
      for (int n = 0; n < 3; ++n) {  // node n splits into 2n + 1 and 2n + 2
        TreeNode split;
        split.feature = feature(rng);
        split.threshold = 0.05F * value(rng);
        split.left = 2 * n + 1;
        split.right = 2 * n + 2;
        tree.nodes.push_back(split);
      }
      for (int n = 0; n < 4; ++n) {
        TreeNode leaf;
        leaf.value = 0.01F * value(rng);
        tree.nodes.push_back(leaf);
      }
      e.trees.push_back(std::move(tree));
    }
  }
  return CostWeights::Boosted(set, std::move(trees));
}

// The weights of BM_SelectFourFeet's third argument: 0 Table 4, 1 the extended set, 2 a boosted
// model of the extended set.
CostWeights SelectBenchWeights(std::int64_t which) {
  if (which == 0) return PaperWeights();
  return which == 1 ? ExtendedBenchWeights() : BoostedBenchWeights();
}

void BM_SelectFourFeet(benchmark::State& state) {
  const Scene& scene = TheScene();
  const RobotModel model = BenchRobot(state.range(1));
  const CostWeights weights = SelectBenchWeights(state.range(2));
  SelectionOptions options;
  options.mode = state.range(0) == 0 ? SelectionMode::kRect : SelectionMode::kLine;
  std::size_t k = 0;
  int candidates = 0;
  for (auto _ : state) {
    const BodyPose2 pose{{1.2 + 0.01 * static_cast<double>(k % 60), 1.5}, DegToRad(5.0 * (k % 7))};
    ++k;
    const SelectionResult result = SelectFootholds(model, scene.map, weights, pose, options);
    candidates = result.legs[Leg::kLF].candidates;
    benchmark::DoNotOptimize(result.legs[Leg::kRB].chosen);
  }
  state.counters["candidates_LF"] = candidates;
}
BENCHMARK(BM_SelectFourFeet)
    ->ArgsProduct({{0, 1}, {0, 1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime()
    ->ComputeStatistics("min", Min);

// The leg and stance features (ComputeLegFeatures) of the candidates of LB's rect region at one
// body pose, the cost an extended feature set adds to every selection of one leg. Arg: the robot
// as BM_SelectFourFeet's second arg. The counter us_per_candidate is the time per candidate.
void BM_LegFeatures(benchmark::State& state) {
  const Scene& scene = TheScene();
  const RobotModel model = BenchRobot(state.range(0));
  const BodyPose2 pose{{1.5, 1.5}, DegToRad(5.0)};
  const SelectionResult selection = SelectFootholds(model, scene.map, PaperWeights(), pose);
  const LegSelection& lb = selection.ForLeg(Leg::kLB);
  std::vector<Eigen::Vector3d> candidates;
  for (const RegionCell& cell : lb.cells) {
    if (cell.verdict == CellVerdict::kCandidate) {
      candidates.push_back(CandidateFootPoint(scene.map, cell));
    }
  }
  const std::array<Eigen::Vector2d, 4> feet = DefaultFootholds(model, pose);
  for (auto _ : state) {
    const std::vector<LegFeatures> f =
        ComputeLegFeatures(model, scene.map, Leg::kLB, pose, selection.body_z_W, feet, candidates);
    benchmark::DoNotOptimize(f.data());
  }
  state.counters["candidates"] = static_cast<double>(candidates.size());
  state.counters["us_per_candidate"] = benchmark::Counter(
      1e-6 * static_cast<double>(candidates.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LegFeatures)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime()
    ->ComputeStatistics("min", Min);

// Inverse kinematics of one leg for a sequence of reachable feet near the default stance. Arg:
// 0 = Eq. 1's closed form (the paper's robot, LegIkBody), 1 = Go1's closed form
// (SerialLeg::SolveIk), 2 = Go1 with the numeric solver (SerialLeg::SolveIkNumeric).
void BM_LegIk(benchmark::State& state) {
  const RobotModel model = state.range(0) == 0 ? RobotModel::Paper() : LoadRobotModel("go1");
  const Eigen::Vector3d stance = DefaultFootInBody(model, Leg::kLF);
  std::vector<Eigen::Vector3d> feet;
  for (int k = 0; k < 64; ++k) {
    feet.push_back(stance +
                   Eigen::Vector3d(0.002 * (k % 8 - 4), 0.002 * (k / 8 - 4), 0.001 * (k % 5)));
  }
  std::size_t k = 0;
  int solved = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& p = feet[k++ % feet.size()];
    IkResult ik;
    if (state.range(0) == 0) {
      ik = LegIkBody(model, Leg::kLF, p);
    } else if (state.range(0) == 1) {
      ik = model.kinematics->Urdf()->leg(Leg::kLF).chain.SolveIk(p);
    } else {
      ik = model.kinematics->Urdf()->leg(Leg::kLF).chain.SolveIkNumeric(p);
    }
    solved += ik.ok() || !ik.all_solutions.empty();
    benchmark::DoNotOptimize(ik.all_solutions.data());
  }
  state.counters["solved"] = static_cast<double>(solved) / static_cast<double>(k);
}
BENCHMARK(BM_LegIk)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kNanosecond)
    ->ComputeStatistics("min", Min);

}  // namespace
}  // namespace foothold

BENCHMARK_MAIN();
