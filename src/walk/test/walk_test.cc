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
