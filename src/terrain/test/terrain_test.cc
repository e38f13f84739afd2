#include "foothold/terrain/terrain.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <set>

#include "foothold/base/error.h"
#include "foothold/base/random.h"

namespace foothold {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Boxes, flat, step

TEST(TerrainBox, ClosedFootprintAndCorners) {
  TerrainBox box;
  box.center_W = {1.0, 2.0};
  box.length_m = 0.4;
  box.width_m = 0.2;
  EXPECT_TRUE(box.Covers({1.0, 2.0}));
  EXPECT_TRUE(box.Covers({1.2, 2.1}));   // corner: closed boundary
  EXPECT_TRUE(box.Covers({0.8, 1.95}));  // edge
  EXPECT_FALSE(box.Covers({1.2 + 1e-6, 2.0}));
  EXPECT_FALSE(box.Covers({1.0, 1.9 - 1e-6}));
  box.yaw_rad = kPi / 6.0;
  const auto corners = box.Corners();
  const Eigen::Matrix2d R = Rotation2d(kPi / 6.0);
  EXPECT_TRUE(corners[0].isApprox(box.center_W + R * Eigen::Vector2d(-0.2, -0.1), 1e-15));
  EXPECT_TRUE(corners[2].isApprox(box.center_W + R * Eigen::Vector2d(0.2, 0.1), 1e-15));
  for (const auto& c : corners) {
    EXPECT_TRUE(box.Covers(c));
    // Just outside, along the diagonal from the centre.
    EXPECT_FALSE(box.Covers(c + 1e-6 * (c - box.center_W).normalized()));
    const Eigen::Vector2d c_B = box.ToBoxFrame(c);
    EXPECT_NEAR(std::abs(c_B.x()), 0.2, 1e-15);
    EXPECT_NEAR(std::abs(c_B.y()), 0.1, 1e-15);
  }
}

TEST(FlatTerrain, HeightEverywhere) {
  const auto flat = MakeFlatTerrain(0.25, {-1.0, 1.0, -2.0, 2.0});
  EXPECT_EQ(flat->name(), "flat");
  EXPECT_EQ(flat->extent(), Eigen::Vector4d(-1.0, 1.0, -2.0, 2.0));
  EXPECT_TRUE(flat->boxes().empty());
  EXPECT_EQ(flat->floor_height(), 0.25);
  for (double x : {-100.0, -1.0, 0.0, 0.5, 1e3}) {
    for (double y : {-7.0, 0.0, 2.0}) EXPECT_EQ(flat->HeightAt(x, y), 0.25);
  }
  EXPECT_THROW(MakeFlatTerrain(0.0, {1.0, 1.0, 0.0, 1.0}), InputError);
  EXPECT_THROW(MakeFlatTerrain(0.0, {0.0, 1.0, 0.0, NAN}), InputError);
  EXPECT_THROW(MakeFlatTerrain(INFINITY), InputError);
}

TEST(StepTerrain, HeightsOnOffAndAtTheEdges) {
  const auto step = MakeStepTerrain();  // centre (2.0, 1.5), 0.30 deep, 2 m wide, 0.10 high
  EXPECT_EQ(step->name(), "step");
  EXPECT_EQ(step->extent(), Eigen::Vector4d(0.0, 4.0, 0.0, 3.0));
  EXPECT_EQ(step->HeightAt(2.0, 1.5), 0.10);
  EXPECT_EQ(step->HeightAt(1.0, 1.5), 0.0);
  EXPECT_EQ(step->HeightAt(3.0, 1.5), 0.0);
  EXPECT_EQ(step->HeightAt(2.0, 0.2), 0.0);
  // Edges at x = 1.85 and 2.15, y = 0.5 and 2.5; the boundary is on the step (closed).
  EXPECT_EQ(step->HeightAt(1.85, 1.5), 0.10);
  EXPECT_EQ(step->HeightAt(2.15, 1.5), 0.10);
  EXPECT_EQ(step->HeightAt(2.0, 0.5), 0.10);
  EXPECT_EQ(step->HeightAt(2.0, 2.5), 0.10);
  EXPECT_EQ(step->HeightAt(1.85, 0.5), 0.10);
  EXPECT_EQ(step->HeightAt(2.15, 2.5), 0.10);
  EXPECT_EQ(step->HeightAt(1.85 - 1e-6, 1.5), 0.0);
  EXPECT_EQ(step->HeightAt(2.15 + 1e-6, 1.5), 0.0);
  EXPECT_EQ(step->HeightAt(2.0, 0.5 - 1e-6), 0.0);
  EXPECT_EQ(step->HeightAt(2.0, 2.5 + 1e-6), 0.0);
  EXPECT_EQ(step->HeightAt(1.85 + 1e-6, 2.5 - 1e-6), 0.10);
}

TEST(StepTerrain, Dimensions) {
  const auto step = MakeStepTerrain();
  ASSERT_EQ(step->boxes().size(), 1u);
  const TerrainBox b = step->boxes()[0];
  EXPECT_EQ(b.length_m, 0.30);  // Section 6.2: 30 cm
  EXPECT_EQ(b.height_m, 0.10);  // Section 6.2: 10 cm
  EXPECT_EQ(b.width_m, 2.0);
  EXPECT_EQ(step->floor_height(), 0.0);
  // Measure depth and width by scanning at 0.1 mm.
  auto covered_length = [&](bool along_x) {
    int on = 0;
    for (int k = 0; k <= 40000; ++k) {
      const double t = k * 1e-4;
      on += (along_x ? step->HeightAt(t, 1.5) : step->HeightAt(2.0, t)) == 0.10;
    }
    return on * 1e-4;
  };
  EXPECT_NEAR(covered_length(true), 0.30, 1.5e-4);
  EXPECT_NEAR(covered_length(false), 2.0, 1.5e-4);
}

TEST(StepTerrain, Rotated) {
  StepSpec spec;
  spec.center_W = {1.0, 1.0};
  spec.yaw_rad = kPi / 2.0;  // depth now along world y
  const auto step = MakeStepTerrain(spec);
  EXPECT_EQ(step->HeightAt(1.0, 1.0), 0.10);
  EXPECT_EQ(step->HeightAt(1.0, 1.149), 0.10);
  EXPECT_EQ(step->HeightAt(1.0, 1.151), 0.0);
  EXPECT_EQ(step->HeightAt(1.99, 1.0), 0.10);
  EXPECT_EQ(step->HeightAt(2.01, 1.0), 0.0);
  EXPECT_EQ(step->HeightAt(1.0, 1.15), 0.10);  // on the edge despite cos(pi/2) != 0
  EXPECT_EQ(step->HeightAt(0.0, 1.0), 0.10);

  spec.yaw_rad = DegToRad(30.0);
  const auto tilted = MakeStepTerrain(spec);
  const Eigen::Matrix2d R = Rotation2d(spec.yaw_rad);
  auto at = [&](double x_B, double y_B) {
    const Eigen::Vector2d p = spec.center_W + R * Eigen::Vector2d(x_B, y_B);
    return tilted->HeightAt(p.x(), p.y());
  };
  EXPECT_EQ(at(0.15, 0.0), 0.10);
  EXPECT_EQ(at(-0.15, 0.0), 0.10);
  EXPECT_EQ(at(0.0, 1.0), 0.10);
  EXPECT_EQ(at(0.149, 0.999), 0.10);
  EXPECT_EQ(at(0.15 + 1e-6, 0.0), 0.0);
  EXPECT_EQ(at(0.0, -1.0 - 1e-6), 0.0);
  // An axis-aligned probe that would be on an unrotated step is off the rotated one.
  EXPECT_EQ(tilted->HeightAt(1.14, 1.9), 0.0);
}

TEST(BoxTerrain, OverlappingBoxesTakeTheHighestTop) {
  TerrainBox low{{0.0, 0.0}, 1.0, 1.0, 0.1, 0.0};
  TerrainBox high{{0.5, 0.0}, 0.4, 0.4, 0.2, 0.3};
  const auto t = MakeBoxTerrain({low, high}, {-1.0, 1.0, -1.0, 1.0}, 0.5, "pair");
  EXPECT_EQ(t->name(), "pair");
  EXPECT_EQ(t->HeightAt(-0.3, 0.0), 0.5 + 0.1);
  EXPECT_EQ(t->HeightAt(0.5, 0.0), 0.5 + 0.2);   // both cover: max
  EXPECT_EQ(t->HeightAt(0.65, 0.0), 0.5 + 0.2);  // only the high one
  EXPECT_EQ(t->HeightAt(0.9, 0.9), 0.5);
  // The order of the boxes does not matter.
  const auto swapped = MakeBoxTerrain({high, low}, {-1.0, 1.0, -1.0, 1.0}, 0.5);
  for (double x = -1.0; x <= 1.0; x += 0.01)
    EXPECT_EQ(t->HeightAt(x, 0.05), swapped->HeightAt(x, 0.05));
  EXPECT_THROW(MakeBoxTerrain({TerrainBox{{0, 0}, 0.0, 1.0, 0.1, 0.0}}, {0, 1, 0, 1}), InputError);
  EXPECT_THROW(MakeBoxTerrain({TerrainBox{{0, 0}, 1.0, 1.0, -0.1, 0.0}}, {0, 1, 0, 1}), InputError);
  EXPECT_THROW(MakeBoxTerrain({TerrainBox{{NAN, 0}, 1.0, 1.0, 0.1, 0.0}}, {0, 1, 0, 1}),
               InputError);
}

// ---------------------------------------------------------------------------------------------
// Training terrain

// Smallest distance between two convex footprints (0 when they touch or overlap).
double FootprintDistance(const TerrainBox& a, const TerrainBox& b) {
  const auto ca = a.Corners();
  const auto cb = b.Corners();
  for (const auto& p : ca) {
    if (b.Covers(p)) return 0.0;
  }
  for (const auto& p : cb) {
    if (a.Covers(p)) return 0.0;
  }
  auto point_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& s0,
                          const Eigen::Vector2d& s1) {
    const Eigen::Vector2d d = s1 - s0;
    const double t = std::clamp((p - s0).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (s0 + t * d - p).norm();
  };
  double best = INFINITY;
  for (int k = 0; k < 4; ++k) {
    for (const auto& p : ca) best = std::min(best, point_segment(p, cb[k], cb[(k + 1) % 4]));
    for (const auto& p : cb) best = std::min(best, point_segment(p, ca[k], ca[(k + 1) % 4]));
  }
  // Crossing edges without a corner inside cannot happen for rectangles unless they overlap
  // (a cross shape); catch it with the centre test.
  if (a.Covers(b.center_W) || b.Covers(a.center_W)) return 0.0;
  return best;
}

TEST(TrainingTerrain, BlocksAreWithinTheSpecification) {
  const TrainingTerrainSpec spec;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    SCOPED_TRACE(seed);
    const auto t = MakeTrainingTerrain(seed);
    EXPECT_EQ(t->name(), "steps");
    EXPECT_EQ(t->extent(), Eigen::Vector4d(0.0, 3.0, 0.0, 3.0));
    const auto boxes = t->boxes();
    EXPECT_GE(boxes.size(), 6u);
    for (const auto& b : boxes) {
      EXPECT_GE(b.height_m, 0.05 - 1e-12);
      EXPECT_LE(b.height_m, 0.20 + 1e-12);
      EXPECT_NEAR(b.height_m * 100.0, std::round(b.height_m * 100.0), 1e-9);  // whole cm
      EXPECT_GE(b.length_m, 0.20 - 1e-12);
      EXPECT_LE(b.length_m, 0.60 + 1e-12);
      EXPECT_GE(b.width_m, 0.20 - 1e-12);
      EXPECT_LE(b.width_m, 0.60 + 1e-12);
      EXPECT_LE(std::abs(b.yaw_rad), DegToRad(30.0));
      for (const auto& c : b.Corners()) {
        EXPECT_GE(c.x(), 0.15 - 1e-12);
        EXPECT_LE(c.x(), 2.85 + 1e-12);
        EXPECT_GE(c.y(), 0.15 - 1e-12);
        EXPECT_LE(c.y(), 2.85 + 1e-12);
      }
    }
    // Blocks either touch (one group) or stand at least min_gap apart (flat floor between).
    int touching_pairs = 0;
    for (std::size_t a = 0; a < boxes.size(); ++a) {
      for (std::size_t b = a + 1; b < boxes.size(); ++b) {
        const double d = FootprintDistance(boxes[a], boxes[b]);
        if (d <= 1e-9) {
          ++touching_pairs;
        } else {
          EXPECT_GE(d, spec.min_gap_m - 1e-9) << "boxes " << a << " and " << b;
        }
      }
    }
    EXPECT_GE(touching_pairs, 2);
    EXPECT_LT(touching_pairs, static_cast<int>(boxes.size()));  // not all one heap
    // Heights seen on a 2 cm lattice: only the floor and block tops; plenty of floor.
    int floor_points = 0, points = 0;
    std::set<double> levels;
    for (double x = 0.01; x < 3.0; x += 0.02) {
      for (double y = 0.01; y < 3.0; y += 0.02) {
        const double z = t->HeightAt(x, y);
        ++points;
        floor_points += z == 0.0;
        levels.insert(z);
      }
    }
    EXPECT_GT(static_cast<double>(floor_points) / points, 0.5);
    EXPECT_LT(static_cast<double>(floor_points) / points, 0.9);
    EXPECT_GE(levels.size(), 4u);
    for (double z : levels) {
      const bool is_top = std::any_of(boxes.begin(), boxes.end(),
                                      [&](const TerrainBox& b) { return b.height_m == z; });
      EXPECT_TRUE(z == 0.0 || is_top) << z;
    }
  }
}

TEST(TrainingTerrain, HasSideBySideAndStackedSteps) {
  for (std::uint64_t seed : {1u, 7u, 42u, 1234u}) {
    SCOPED_TRACE(seed);
    const auto t = MakeTrainingTerrain(seed);
    const auto boxes = t->boxes();
    int side_by_side = 0, stacked = 0;
    for (const auto& a : boxes) {
      for (const auto& b : boxes) {
        if (&a == &b || a.yaw_rad != b.yaw_rad) continue;
        const Eigen::Vector2d d = a.ToBoxFrame(b.center_W);
        const Eigen::Matrix2d R = Rotation2d(a.yaw_rad);
        // b flush against a's +x side (axis 0) or +y side (axis 1): a step from a's top to b's
        // top across that side.
        for (int axis = 0; axis < 2; ++axis) {
          const int other = 1 - axis;
          const Eigen::Vector2d a_size(a.length_m, a.width_m), b_size(b.length_m, b.width_m);
          if (std::abs(d[axis] - 0.5 * (a_size[axis] + b_size[axis])) > 1e-9) continue;
          const double lo = std::max(-0.5 * a_size[other], d[other] - 0.5 * b_size[other]);
          const double hi = std::min(0.5 * a_size[other], d[other] + 0.5 * b_size[other]);
          ASSERT_GT(hi - lo, 0.19);  // they share at least a block side
          Eigen::Vector2d mid, normal = Eigen::Vector2d::Zero();
          mid[axis] = 0.5 * a_size[axis];
          mid[other] = 0.5 * (lo + hi);
          normal[axis] = 1e-3;
          const Eigen::Vector2d in_a = a.center_W + R * (mid - normal);
          const Eigen::Vector2d in_b = a.center_W + R * (mid + normal);
          EXPECT_EQ(t->HeightAt(in_a.x(), in_a.y()), a.height_m);
          EXPECT_EQ(t->HeightAt(in_b.x(), in_b.y()), b.height_m);
          EXPECT_GE(std::abs(a.height_m - b.height_m), 0.05 - 1e-12);
          ++side_by_side;
        }
        // b standing inside a, higher: a two-level step with a ledge of at least 5 cm.
        // One copy of the corners: begin() and end() of two temporaries would be two arrays.
        const auto corners = b.Corners();
        const bool inside = std::all_of(corners.begin(), corners.end(), [&](auto c) {
          const Eigen::Vector2d c_A = a.ToBoxFrame(c);
          return std::abs(c_A.x()) <= 0.5 * a.length_m - 0.05 + 1e-9 &&
                 std::abs(c_A.y()) <= 0.5 * a.width_m - 0.05 + 1e-9;
        });
        if (inside) {
          EXPECT_GE(b.height_m, a.height_m + 0.05 - 1e-12);
          EXPECT_EQ(t->HeightAt(b.center_W.x(), b.center_W.y()), b.height_m);
          ++stacked;
        }
      }
    }
    EXPECT_GE(side_by_side, 1);
    EXPECT_GE(stacked, 1);
  }
}

TEST(TrainingTerrain, SeededAndValidated) {
  const auto a = MakeTrainingTerrain(99)->boxes();
  const auto b = MakeTrainingTerrain(99)->boxes();
  const auto c = MakeTrainingTerrain(100)->boxes();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].center_W, b[k].center_W);
    EXPECT_EQ(a[k].length_m, b[k].length_m);
    EXPECT_EQ(a[k].width_m, b[k].width_m);
    EXPECT_EQ(a[k].height_m, b[k].height_m);
    EXPECT_EQ(a[k].yaw_rad, b[k].yaw_rad);
  }
  EXPECT_NE(a[0].center_W, c[0].center_W);
  EXPECT_EQ(MakeTrainingTerrain()->boxes()[0].center_W,
            MakeTrainingTerrain(7)->boxes()[0].center_W);

  TrainingTerrainSpec bad;
  bad.min_height_m = 0.3;  // above max_height_m
  EXPECT_THROW(MakeTrainingTerrain(bad), InputError);
  bad = {};
  bad.min_side_m = -0.1;
  EXPECT_THROW(MakeTrainingTerrain(bad), InputError);
  bad = {};
  bad.extent = {0.0, 0.0, 0.0, 3.0};
  EXPECT_THROW(MakeTrainingTerrain(bad), InputError);
  // No room for any block: a valid, empty scene.
  TrainingTerrainSpec tiny;
  tiny.extent = {0.0, 0.3, 0.0, 0.3};
  EXPECT_TRUE(MakeTrainingTerrain(tiny)->boxes().empty());
}

// ---------------------------------------------------------------------------------------------
// Rough terrain

TEST(RoughTerrain, AmplitudeSmoothnessAndDeterminism) {
  const double amplitude = 0.05;
  const auto t = MakeRoughTerrain(5, amplitude);
  EXPECT_EQ(t->name(), "rough");
  EXPECT_TRUE(t->boxes().empty());
  // On the 1 cm scaling lattice the peak |z| is the amplitude; between, at most ~0.1 % more.
  double lattice_peak = 0.0;
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int i = 0; i <= 300; ++i) {
    for (int j = 0; j <= 300; ++j) {
      const double z = t->HeightAt(i * 0.01, j * 0.01);
      lattice_peak = std::max(lattice_peak, std::abs(z));
      sum += z;
      sum_sq += z * z;
      ++n;
    }
  }
  EXPECT_NEAR(lattice_peak, amplitude, 1e-15);
  const double mean = sum / n;
  const double stddev = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_GT(stddev, 0.1 * amplitude);  // genuinely rough, not one lone bump
  DeterministicRandom random(11);
  double max_slope = 0.0, max_curvature = 0.0;
  const double h = 1e-3;
  for (int k = 0; k < 20000; ++k) {
    const double x = random.Uniform(0.0, 3.0), y = random.Uniform(0.0, 3.0);
    const double z = t->HeightAt(x, y);
    EXPECT_LE(std::abs(z), amplitude * 1.002);
    const double zx = t->HeightAt(x + h, y), zy = t->HeightAt(x, y + h);
    max_slope = std::max(max_slope, std::hypot(zx - z, zy - z) / h);
    max_curvature =
        std::max(max_curvature, std::abs(zx - 2.0 * z + t->HeightAt(x - h, y)) / (h * h));
  }
  // Bumps at least 12 cm wide: gentle slopes (< 30 deg) and curvature, no steps.
  EXPECT_LT(max_slope, std::tan(DegToRad(30.0)));
  EXPECT_GT(max_slope, 0.05);
  EXPECT_LT(max_curvature, 20.0);  // |z''| [1/m]
  // Far from the extent the bumps fade to the floor.
  EXPECT_EQ(t->HeightAt(50.0, 50.0), 0.0);
  // Same seed, same surface (bitwise); another seed, another surface.
  const auto again = MakeRoughTerrain(5, amplitude);
  const auto other = MakeRoughTerrain(6, amplitude);
  int differ = 0;
  for (int k = 0; k < 1000; ++k) {
    const double x = random.Uniform(-0.5, 3.5), y = random.Uniform(-0.5, 3.5);
    EXPECT_EQ(t->HeightAt(x, y), again->HeightAt(x, y));
    differ += t->HeightAt(x, y) != other->HeightAt(x, y);
  }
  EXPECT_GT(differ, 990);
  // Amplitude scales linearly; zero amplitude is flat.
  const auto doubled = MakeRoughTerrain(5, 2.0 * amplitude);
  EXPECT_NEAR(doubled->HeightAt(1.234, 2.345), 2.0 * t->HeightAt(1.234, 2.345), 1e-15);
  EXPECT_EQ(MakeRoughTerrain(5, 0.0)->HeightAt(1.0, 1.0), 0.0);
  EXPECT_THROW(MakeRoughTerrain(5, -0.01), InputError);
  EXPECT_THROW(MakeRoughTerrain(5, NAN), InputError);
  EXPECT_THROW(MakeRoughTerrain(5, 0.05, {0.0, 100.0, 0.0, 100.0}), InputError);
}

TEST(TerrainByName, MakesEachSceneAndRejectsOthers) {
  for (const std::string name : {"flat", "step", "steps", "rough"}) {
    EXPECT_EQ(MakeTerrainByName(name)->name(), name);
  }
  EXPECT_EQ(MakeTerrainByName("steps", 3)->boxes()[0].center_W,
            MakeTrainingTerrain(3)->boxes()[0].center_W);
  EXPECT_EQ(MakeTerrainByName("rough", 3)->HeightAt(1.0, 1.0),
            MakeRoughTerrain(3)->HeightAt(1.0, 1.0));
  try {
    MakeTerrainByName("stairs");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'stairs'"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
// Sampling

TEST(SampleTerrain, CountFollowsDensityAndEveryLatticeCellHasOnePoint) {
  const auto flat = MakeFlatTerrain(0.0, {0.0, 3.0, 0.0, 2.0});
  const PointCloud dense = SampleTerrain(*flat);  // 40000 per m^2: 600 x 400
  EXPECT_EQ(dense.size(), 240000u);
  for (double density : {1000.0, 2500.0, 12345.0}) {
    SampleOptions o;
    o.density_per_m2 = density;
    const PointCloud c = SampleTerrain(*flat, o);
    EXPECT_NEAR(static_cast<double>(c.size()), density * 6.0, 0.02 * density * 6.0) << density;
  }
  // Jitter: one point in each cell of the 0.5 cm lattice, all inside the extent.
  std::vector<int> per_cell(240000, 0);
  for (const auto& p : dense.points) {
    ASSERT_GE(p.x(), 0.0);
    ASSERT_LE(p.x(), 3.0);
    ASSERT_GE(p.y(), 0.0);
    ASSERT_LE(p.y(), 2.0);
    EXPECT_EQ(p.z(), 0.0);
    const int i = std::min(599, static_cast<int>(p.x() / 0.005));
    const int j = std::min(399, static_cast<int>(p.y() / 0.005));
    ++per_cell[j * 600 + i];
  }
  // A point within rounding of a lattice line may be counted in the neighbouring cell.
  const auto ones = std::count(per_cell.begin(), per_cell.end(), 1);
  EXPECT_GT(ones, 239990);
  EXPECT_THROW(SampleTerrain(*flat, {0.0, 0.0, 1, true}), InputError);
  EXPECT_THROW(SampleTerrain(*flat, {100.0, -1.0, 1, true}), InputError);
  EXPECT_THROW(SampleTerrain(*flat, {1e12, 0.0, 1, true}), InputError);
}

TEST(SampleTerrain, LatticeGivesExactHeightsAtCellCentres) {
  const auto step = MakeStepTerrain();  // extent 4 m x 3 m
  SampleOptions o;
  o.density_per_m2 = 10000.0;  // 1 cm lattice: 400 x 300
  o.jitter = false;
  const PointCloud c = SampleTerrain(*step, o);
  ASSERT_EQ(c.size(), 120000u);
  int on_step = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const auto& p = c.points[k];
    const std::size_t i = k % 400, j = k / 400;
    EXPECT_EQ(p.x(), (static_cast<double>(i) + 0.5) * 0.01);
    EXPECT_EQ(p.y(), (static_cast<double>(j) + 0.5) * 0.01);
    EXPECT_EQ(p.z(), step->HeightAt(p.x(), p.y()));
    on_step += p.z() == 0.10;
  }
  // Centres x = 1.855 .. 2.145 (30 columns) and y = 0.505 .. 2.495 (200 rows) are on the step.
  EXPECT_EQ(on_step, 30 * 200);
}

TEST(SampleTerrain, NoiseHasTheRequestedSigma) {
  const auto flat = MakeFlatTerrain(1.0);
  SampleOptions o;
  o.noise_sigma_m = 0.01;
  o.seed = 21;
  const PointCloud c = SampleTerrain(*flat, o);  // 360000 points
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& p : c.points) {
    sum += p.z() - 1.0;
    sum_sq += (p.z() - 1.0) * (p.z() - 1.0);
  }
  const double n = static_cast<double>(c.size());
  const double mean = sum / n;
  const double sigma = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(sigma, 0.01, 0.01 * 0.01);  // 1 %: about 8 standard errors of the estimate
}

TEST(SampleTerrain, SameSeedSameCloudBitForBit) {
  const auto rough = MakeRoughTerrain(2);
  SampleOptions o;
  o.density_per_m2 = 5000.0;
  o.noise_sigma_m = 0.003;
  o.seed = 77;
  const PointCloud a = SampleTerrain(*rough, o);
  const PointCloud b = SampleTerrain(*rough, o);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.points.data(), b.points.data(), a.size() * sizeof(Eigen::Vector3d)), 0);
  o.seed = 78;
  const PointCloud c = SampleTerrain(*rough, o);
  ASSERT_EQ(a.size(), c.size());
  EXPECT_NE(std::memcmp(a.points.data(), c.points.data(), a.size() * sizeof(Eigen::Vector3d)), 0);
  // Golden values: the jitter depends only on mt19937_64 and exact arithmetic, so these hold on
  // every platform.
  const auto flat = MakeFlatTerrain();
  SampleOptions g;
  g.density_per_m2 = 100.0;  // 30 x 30 lattice of 0.1 m cells
  g.seed = 1;
  const PointCloud golden = SampleTerrain(*flat, g);
  DeterministicRandom random(1);
  const double u = random.Uniform01(), v = random.Uniform01();
  EXPECT_EQ(golden.points[0].x(), u * 0.1);
  EXPECT_EQ(golden.points[0].y(), v * 0.1);
  std::mt19937_64 engine(1);
  EXPECT_EQ(golden.points[0].x(), static_cast<double>(engine() >> 11) * 0x1.0p-53 * 0.1);
}

}  // namespace
}  // namespace foothold
