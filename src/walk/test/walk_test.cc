#include <gtest/gtest.h>

#include <cstdio>

#include "foothold/walk/trial.h"

namespace foothold {
namespace {

TEST(Walk, FlatGround) {
  TrialOptions o;
  TrialScene scene;
  scene.flat_goal_m = 1.0;
  TrialRecord rec;
  const TrialResult r = RunTrial(scene, Strategy::kStatic, PaperWeights(), o, &rec);
  std::printf("success %d cause %s detail %s t %.2f dist %.3f swings %d roll %.2f pitch %.2f margin %.3f slide %.4f\n",
              r.success, std::string(FailureCauseName(r.failure.cause)).c_str(),
              r.failure.detail.c_str(), r.sim_time_s, r.distance_m, r.swings, r.max_abs_roll_deg,
              r.max_abs_pitch_deg, r.min_stability_margin_m, r.max_slide_m);
  EXPECT_TRUE(r.success);
}

}  // namespace
}  // namespace foothold

#include <cstdlib>
#include "foothold/walk/experiment.h"
namespace foothold {
TEST(Walk, DISABLED_Driver) {
  ExperimentOptions e;
  const char* s = std::getenv("WALK_STRATEGY");
  e.strategies = {ParseStrategy(s ? s : "static", "s")};
  e.trials = std::atoi(std::getenv("WALK_TRIALS") ? std::getenv("WALK_TRIALS") : "10");
  e.threads = 2;
  if (const char* m = std::getenv("WALK_MAP")) e.trial.map_source = ParseMapSource(m, "m");
  const ExperimentResult r = RunExperiment(e, PaperWeights());
  for (const auto& t : r.trials[0]) {
    std::printf("%3d x %.3f yaw %5.1f %s %-9s t %6.2f sw %3d roll %.2f pitch %.2f marg %.3f slide %.3f rej %d %s\n", t.index,
                t.step->center_x_m, t.step->yaw_rad * 57.2958, t.success ? "OK  " : "FAIL",
                std::string(FailureCauseName(t.failure.cause)).c_str(), t.sim_time_s, t.swings,
                t.max_abs_roll_deg, t.max_abs_pitch_deg, t.min_stability_margin_m, t.max_slide_m,
                t.rejected_by_check, t.failure.detail.c_str());
  }
  std::printf("%s\n", SummaryToJson(r.summaries[0]).dump().c_str());
}
}  // namespace foothold
