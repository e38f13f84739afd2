// Timing of one simulated TOF frame: the SR4000's 176 x 144 = 25,344 rays cast with mj_ray against
// a terrain scene, with every noise model on (docs/SIMULATION.md).
//   BM_TofFrame/0  flat floor (one plane)
//   BM_TofFrame/1  the wooden step of Section 6.2 (plane + box)
//   BM_TofFrame/2  rough ground (1 cm height field)
// Run: build/bench/foothold_bench_sim (Release build).
#include <benchmark/benchmark.h>

#include <memory>

#include "foothold/robot/robot_model.h"
#include "foothold/simulation/tof_camera.h"
#include "foothold/simulation/world.h"
#include "foothold/terrain/terrain.h"

namespace foothold {
namespace {

std::unique_ptr<Terrain> SceneForArg(int arg) {
  switch (arg) {
    case 0: return MakeFlatTerrain();
    case 1: return MakeStepTerrain();
    default: return MakeRoughTerrain(1, 0.05);
  }
}

void BM_TofFrame(benchmark::State& state) {
  const std::unique_ptr<Terrain> terrain = SceneForArg(static_cast<int>(state.range(0)));
  World world(RobotModel::Paper(), *terrain);
  const TofCamera camera;
  // The trunk 1 m before the step's front edge, looking at it.
  world.SetBasePose(LevelBasePose(BodyPose2{{0.8, 1.5}, 0.0}, 0.62));
  const Eigen::Isometry3d X_W_C = world.BasePose() * camera.params().X_B_C();
  const TofNoiseOptions noise = TofNoiseOptions::All();
  TofFrame frame;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    camera.Capture(world, X_W_C, noise, seed++, &frame);
    benchmark::DoNotOptimize(frame.points_C.data());
  }
  state.counters["rays"] = camera.params().pixel_count();
  state.counters["points"] = static_cast<double>(frame.points_C.size());
  state.SetItemsProcessed(state.iterations() * camera.params().pixel_count());
}
BENCHMARK(BM_TofFrame)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace foothold

BENCHMARK_MAIN();
