#include "foothold/robot/default_footholds.h"

#include <gtest/gtest.h>

#include <cmath>

namespace foothold {
namespace {

// docs/MAP_FORMAT.md, "The grid": i = floor((x - x0) / res + 1e-9), j likewise (robot does not link
// the map).
CellIndex CellOf(const Eigen::Vector2d& p, const Eigen::Vector2d& origin, double res) {
  return {static_cast<int>(std::floor((p.x() - origin.x()) / res + 1e-9)),
          static_cast<int>(std::floor((p.y() - origin.y()) / res + 1e-9))};
}

TEST(DefaultFootholdsTest, Table6) {
  const RobotModel m = RobotModel::Paper();
  const BodyPose2 pose{Eigen::Vector2d(1.50, 1.43), 0.0};
  const auto feet = DefaultFootholds(m, pose);
  // Table 6, columns F_lf, F_rf, F_lb, F_rb.
  const Eigen::Vector2d expected[4] = {{1.98, 1.73}, {2.01, 1.13}, {1.02, 1.73}, {0.99, 1.13}};
  const CellIndex cells[4] = {{198, 173}, {201, 113}, {102, 173}, {99, 113}};
  for (Leg leg : kAllLegs) {
    const int k = LegIndex(leg);
    EXPECT_NEAR(feet[k].x(), expected[k].x(), 1e-12) << LegName(leg);
    EXPECT_NEAR(feet[k].y(), expected[k].y(), 1e-12) << LegName(leg);
    EXPECT_EQ(CellOf(feet[k], Eigen::Vector2d::Zero(), 0.01), cells[k]) << LegName(leg);
    EXPECT_EQ(DefaultFoothold(m, pose, leg), feet[k]);
  }
}

TEST(DefaultFootholdsTest, Eq4PolarForm) {
  // Eq. 4 writes each foothold as O_c + sqrt(d^2/4 + (b + db)^2) R_2d(alpha_leg) D.
  const RobotModel m = RobotModel::Paper();
  for (Leg leg : kAllLegs) {
    const double dd = IsLeft(leg) ? m.d_l : m.d_r;
    EXPECT_NEAR(DefaultFootholdOffset(m, leg).norm(),
                std::sqrt(dd * dd / 4 + (m.b + m.delta_b) * (m.b + m.delta_b)), 1e-12);
  }
}

TEST(DefaultFootholdsTest, RotatesWithHeading) {
  const RobotModel m = RobotModel::Paper();
  const Eigen::Vector2d c(1.50, 1.43);
  // Heading 90 deg: D = +y, left = -x. LF = c + (-(b + db), d_l / 2).
  const auto feet = DefaultFootholds(m, BodyPose2{c, DegToRad(90.0)});
  EXPECT_NEAR(feet[LegIndex(Leg::kLF)].x(), 1.50 - 0.30, 1e-12);
  EXPECT_NEAR(feet[LegIndex(Leg::kLF)].y(), 1.43 + 0.48, 1e-12);
  EXPECT_NEAR(feet[LegIndex(Leg::kRB)].x(), 1.50 + 0.30, 1e-12);
  EXPECT_NEAR(feet[LegIndex(Leg::kRB)].y(), 1.43 - 0.51, 1e-12);
  // Any heading: distances to the centre and between feet are preserved, and each foot's
  // coordinates along D / left of D are the offsets.
  const BodyPose2 pose{c, DegToRad(-123.4)};
  const auto rotated = DefaultFootholds(m, pose);
  for (Leg leg : kAllLegs) {
    const Eigen::Vector2d rel = rotated[LegIndex(leg)] - c;
    const Eigen::Vector2d off = DefaultFootholdOffset(m, leg);
    EXPECT_NEAR(rel.dot(pose.direction()), off.x(), 1e-12);
    EXPECT_NEAR(rel.dot(pose.left()), off.y(), 1e-12);
  }
  EXPECT_NEAR((rotated[0] - rotated[2]).norm(), m.d_l, 1e-12);  // LF-LB
  EXPECT_NEAR((rotated[1] - rotated[3]).norm(), m.d_r, 1e-12);  // RF-RB
}

TEST(DefaultFootholdsTest, FollowsTheModel) {
  RobotModel m = RobotModel::Paper();
  m.delta_b = 0.2;
  m.d_l = 0.9;
  const auto feet = DefaultFootholds(m, BodyPose2{});
  EXPECT_NEAR(feet[LegIndex(Leg::kLF)].x(), 0.45, 1e-12);
  EXPECT_NEAR(feet[LegIndex(Leg::kLF)].y(), 0.375, 1e-12);
  EXPECT_NEAR(feet[LegIndex(Leg::kRF)].y(), -0.375, 1e-12);
}

}  // namespace
}  // namespace foothold
