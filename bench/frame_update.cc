// Per-frame mapping (docs/PERFORMANCE.md, "Per-frame mapping"): one simulated SR4000 frame of the
// step scene (176 x 144 = 25,344 rays, every noise model on) added to a 5 m x 3 m map at 1 cm
// (500 x 300 cells) that holds the frames of the default scan path (both lanes) before it: the
// frame in the middle of the second lane is added, so the earlier frames span the whole grid.
//   BM_FrameUpdateIncremental  IncrementalMap::AddPoints + UpdateFeatures (one thread)
//   BM_FrameAddPoints          AddPoints alone (the rest of the update is UpdateFeatures)
//   BM_FrameRebuild            BuildElevationMap of all the points + ComputeFeatureMapFast of the
//                              whole map (arg: threads; 1 for the comparison)
//   BM_FrameRegister           RegisterFrame of the frame to the earlier frames' target, from
//                              5 cm / 3 deg off its true pose (docs/LOCALISATION.md), the
//                              normals it needs that the previous frame made stale included
//   BM_FrameTargetUpdate       RegistrationTarget::Add of the frame (its normals made stale)
//   BM_FrameWhole              the three in turn: registration, target update, map update
//   BM_MemoryBandwidth         memcpy of 256 MB: the machine's streaming bandwidth, for the
//                              floor counters of BM_FrameUpdateIncremental
// Linked into foothold_bench when the MuJoCo part is built.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <sstream>
#include <vector>

#include "bench_stats.h"
#include "foothold/perception/elevation_map.h"
#include "foothold/perception/feature_map.h"
#include "foothold/perception/frame_registration.h"
#include "foothold/perception/incremental_map.h"
#include "foothold/robot/robot_model.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/simulation/tof_scan.h"
#include "foothold/simulation/world.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

constexpr double kCellM = 0.01;  // Table 6
constexpr int kCols = 500;       // 5 m
constexpr int kRows = 300;       // 3 m
// Bytes a point, a cell's moments and a cell's features take (PointCloud, CellMoments, FeatureMap).
constexpr double kPointBytes = sizeof(Eigen::Vector3d);
constexpr double kMomentBytes = sizeof(CellMoments);
constexpr double kFeatureBytes = kFeatureBytesPerCell;

struct FrameScene {
  PointCloud earlier;                    // the frames before the added one, in W
  std::size_t previous_begin{0};         // where the frame before the added one starts in `earlier`
  std::vector<Eigen::Vector3d> frame;    // the added frame, in W
  std::vector<Eigen::Vector3d> frame_C;  // the added frame, in the camera frame
  Eigen::Isometry3d X_W_C{Eigen::Isometry3d::Identity()};  // its true camera pose
  MapOptions options;  // the 5 m x 3 m grid at 1 cm, no hole filling
};

// The frames of the default scan path over the step up to the added one.
FrameScene MakeFrameScene() {
  const auto terrain = MakeStepTerrain();
  const RobotModel robot = RobotModel::Paper();
  World world(robot, *terrain);
  const TofCameraParams params;
  const TofCamera camera(params);
  const auto path = DefaultScanPath(*terrain, robot, params, 0, 0);  // both lanes
  const std::size_t added = 3 * path.size() / 4;  // the middle of the second lane
  FrameScene s;
  TofFrame frame;
  for (std::size_t k = 0; k <= added; ++k) {
    world.SetBasePose(path[k]);
    const Eigen::Isometry3d X_W_C = world.BasePose() * params.X_B_C();
    camera.Capture(world, X_W_C, TofNoiseOptions::All(), k + 1, &frame);
    if (k + 1 == added) s.previous_begin = s.earlier.points.size();
    auto& out = k < added ? s.earlier.points : s.frame;
    for (const Eigen::Vector3d& p : frame.points_C) out.push_back(X_W_C * p);
    if (k == added) {
      s.frame_C = frame.points_C;
      s.X_W_C = X_W_C;
    }
  }
  s.options.resolution_m = kCellM;
  s.options.origin = Eigen::Vector2d(0.0, 0.0);
  s.options.crop =
      std::array<double, 6>{0.0, kCols * kCellM - 1e-6, 0.0, kRows * kCellM - 1e-6, -1.0, 2.0};
  s.options.fill_holes_m = 0.0;  // the features do not read the filled layer
  return s;
}

const FrameScene& TheFrameScene() {
  static const FrameScene scene = MakeFrameScene();
  return scene;
}

// Two 256 MB buffers and one copy between them; returns the seconds it took.
struct CopyBuffers {
  static constexpr std::size_t kBytes = std::size_t{256} << 20;
  std::vector<char> from = std::vector<char>(kBytes, 1), to = std::vector<char>(kBytes, 0);
  double Copy() {
    const auto t0 = std::chrono::steady_clock::now();
    std::memcpy(to.data(), from.data(), kBytes);
    benchmark::ClobberMemory();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

// Bytes per second a copy moves (read + written), best of five copies; measured once.
double CopyBandwidth() {
  static const double bandwidth = [] {
    CopyBuffers b;
    double best = b.Copy();
    for (int k = 0; k < 4; ++k) best = std::min(best, b.Copy());
    return 2.0 * CopyBuffers::kBytes / best;
  }();
  return bandwidth;
}

void BM_MemoryBandwidth(benchmark::State& state) {
  CopyBuffers b;
  for (auto _ : state) b.Copy();
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * 2 *
                          static_cast<std::int64_t>(CopyBuffers::kBytes));
}
BENCHMARK(BM_MemoryBandwidth)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", bench::Min);

void BM_FrameUpdateIncremental(benchmark::State& state) {
  const FrameScene& s = TheFrameScene();
  const MapBuildResult built = BuildElevationMap(s.earlier, s.options, "earlier frames");
  if (built.map.cols() != kCols || built.map.rows() != kRows) {
    std::ostringstream m;
    m << "the earlier frames span " << built.map.cols() << " x " << built.map.rows()
      << " cells, not " << kCols << " x " << kRows;
    state.SkipWithError(m.str().c_str());
    return;
  }
  const IncrementalMap before(built.map, {}, 1);
  IncrementalMap map = before;
  AddPointsStats added;
  std::size_t touched = 0, recomputed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    map = before;  // the map of the earlier frames again
    state.ResumeTiming();
    added = map.AddPoints(s.frame);
    touched = map.pending_cells();
    recomputed = map.UpdateFeatures();
    benchmark::DoNotOptimize(map.features().at_linear(0, 0));
  }
  // The floor: the points read, the touched cells' moments read and written, the recomputed
  // cells' moments read and features written, at the copy bandwidth.
  const double bytes = kPointBytes * static_cast<double>(s.frame.size()) +
                       2.0 * kMomentBytes * static_cast<double>(touched) +
                       (kMomentBytes + kFeatureBytes) * static_cast<double>(recomputed);
  state.counters["points"] = static_cast<double>(s.frame.size());
  state.counters["off_grid"] = static_cast<double>(added.off_grid + added.non_finite);
  state.counters["touched"] = static_cast<double>(touched);
  state.counters["recomputed"] = static_cast<double>(recomputed);
  state.counters["floor_MB"] = bytes / 1e6;
  state.counters["floor_us"] = 1e6 * bytes / CopyBandwidth();
  // The measured time over the floor: seconds per iteration over floor seconds per iteration.
  state.counters["x_floor"] =
      benchmark::Counter(bytes / CopyBandwidth(), benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
}
BENCHMARK(BM_FrameUpdateIncremental)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", bench::Min);

// The first half of BM_FrameUpdateIncremental alone: the frame's points into the moments.
void BM_FrameAddPoints(benchmark::State& state) {
  const FrameScene& s = TheFrameScene();
  const IncrementalMap before(BuildElevationMap(s.earlier, s.options, "earlier frames").map, {}, 1);
  IncrementalMap map = before;
  for (auto _ : state) {
    state.PauseTiming();
    map = before;
    state.ResumeTiming();
    benchmark::DoNotOptimize(map.AddPoints(s.frame));
  }
  state.counters["touched"] = static_cast<double>(map.pending_cells());
}
BENCHMARK(BM_FrameAddPoints)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", bench::Min);

void BM_FrameRebuild(benchmark::State& state) {
  const FrameScene& s = TheFrameScene();
  PointCloud all = s.earlier;
  all.points.insert(all.points.end(), s.frame.begin(), s.frame.end());
  std::size_t cells = 0;
  for (auto _ : state) {
    const MapBuildResult built = BuildElevationMap(all, s.options, "all frames");
    const FeatureMap features =
        ComputeFeatureMapFast(built.map, {}, static_cast<int>(state.range(0)));
    cells = built.map.geometry().cell_count();
    benchmark::DoNotOptimize(features.at_linear(0, 0));
  }
  state.counters["points"] = static_cast<double>(all.size());
  state.counters["cells"] = static_cast<double>(cells);
}
BENCHMARK(BM_FrameRebuild)
    ->ArgName("threads")
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", bench::Min);

// The target of the earlier frames as the walk leaves it after the frame before the added one:
// the normals of the frames before that one computed (as their registrations would have), those
// near the previous frame's voxels stale.
const RegistrationTarget& TheEarlierTarget() {
  static const RegistrationTarget target = [] {
    const FrameScene& s = TheFrameScene();
    const auto previous = s.earlier.points.begin() + static_cast<std::ptrdiff_t>(s.previous_begin);
    RegistrationTarget t;
    t.Add({s.earlier.points.begin(), previous});
    benchmark::DoNotOptimize(t.Planes().size());  // every normal computed
    t.Add({previous, s.earlier.points.end()});
    return t;
  }();
  return target;
}

// The initial guess of the added frame's pose: 4.7 cm and 3 deg off the truth.
Eigen::Isometry3d TheGuess() {
  const FrameScene& s = TheFrameScene();
  Eigen::Isometry3d guess = s.X_W_C;
  guess.translation() += Eigen::Vector3d(0.03, -0.03, 0.02);
  guess.linear() =
      Eigen::AngleAxisd(3.0 * 3.14159265358979 / 180.0, Eigen::Vector3d(1, 1, 1).normalized()) *
      s.X_W_C.linear();
  return guess;
}

// The registration's part of a frame: registering it to the target of the earlier frames from an
// initial guess 5 cm and 3 deg off. Each iteration starts from a copy of that target (untimed),
// so that every normal the queries compute (those the previous frame made stale) is computed
// inside the timed part, as after every frame.
void BM_FrameRegister(benchmark::State& state) {
  const FrameScene& s = TheFrameScene();
  const Eigen::Isometry3d guess = TheGuess();
  RegistrationResult r;
  for (auto _ : state) {
    state.PauseTiming();
    const RegistrationTarget target = TheEarlierTarget();
    state.ResumeTiming();
    r = RegisterFrame(target, s.frame_C, guess);
    benchmark::DoNotOptimize(r.X_W_C);
  }
  state.counters["iterations"] = r.iterations;
  state.counters["source_points"] = r.source_points;
  state.counters["free_directions"] = r.free_directions;
  state.counters["error_mm"] = 1e3 * (r.X_W_C.translation() - s.X_W_C.translation()).norm();
}
BENCHMARK(BM_FrameRegister)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", bench::Min);

// The registration target's part: the registered frame's points added, the normals near them
// made stale, and one query (the voxels around it answer). The next frame's registration
// computes the stale normals it needs (BM_FrameRegister).
void BM_FrameTargetUpdate(benchmark::State& state) {
  const FrameScene& s = TheFrameScene();
  for (auto _ : state) {
    state.PauseTiming();
    RegistrationTarget target = TheEarlierTarget();
    state.ResumeTiming();
    target.Add(s.frame);
    Eigen::Vector3d q, n;
    benchmark::DoNotOptimize(target.Nearest(s.frame.front(), 0.01, &q, &n));
  }
}
BENCHMARK(BM_FrameTargetUpdate)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", bench::Min);

// A frame's whole update, the three parts above in turn: the frame registered to the earlier
// frames' target, its points at the estimated pose added to the target and to the incremental
// map, and the map's features updated. The target and the map start from copies (untimed).
void BM_FrameWhole(benchmark::State& state) {
  const FrameScene& s = TheFrameScene();
  const IncrementalMap before(BuildElevationMap(s.earlier, s.options, "earlier frames").map, {}, 1);
  IncrementalMap map = before;
  const Eigen::Isometry3d guess = TheGuess();
  std::vector<Eigen::Vector3d> points_W(s.frame_C.size());
  for (auto _ : state) {
    state.PauseTiming();
    RegistrationTarget target = TheEarlierTarget();
    map = before;
    state.ResumeTiming();
    const RegistrationResult r = RegisterFrame(target, s.frame_C, guess);
    for (std::size_t k = 0; k < points_W.size(); ++k) points_W[k] = r.X_W_C * s.frame_C[k];
    target.Add(points_W);
    map.AddPoints(points_W);
    benchmark::DoNotOptimize(map.UpdateFeatures());
  }
}
BENCHMARK(BM_FrameWhole)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->ComputeStatistics("min", bench::Min);

}  // namespace
}  // namespace foothold
