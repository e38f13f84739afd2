// The pose list of a frame folder (docs/LOCALISATION.md).
#include "foothold/io/frame_poses.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "foothold/base/error.h"

namespace foothold {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseFramePoses(text, "poses.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FramePoses, RollPitchYawIsZYX) {
  const Eigen::Isometry3d X = PoseFromArray({1, 2, 3, 0, 0, 90});
  EXPECT_TRUE((X.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  const Eigen::Isometry3d P = PoseFromArray({0, 0, 0, 0, 90, 0});
  // Pitch 90 deg about y takes x to -z.
  EXPECT_TRUE((P.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitZ()));
  const PoseArray a{0.5, -1.0, 0.62, 10.0, -33.0, 170.0};
  const PoseArray b = PoseToArray(PoseFromArray(a));
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(a[k], b[k], 1e-9) << k;
}

TEST(FramePoses, WrittenListReadsBackExactly) {
  std::vector<FramePose> list(2);
  list[0] = {"frame_0000.pcd",
             "sr4000 176x144",
             PoseArray{0.1, 0.2, 0.3, 1, 2, 3},
             PoseArray{0.1, 0.2, 0.3, 1, 2, 3},
             std::nullopt,
             ""};
  list[1] = {"frame_0001.pcd",
             "sr4000 176x144",
             std::nullopt,
             PoseArray{1.0 / 3.0, 0.2, 0.3, 1, 2, 3},
             PoseArray{0.3, 0.2, 0.3, 1, 2, 3},
             "registered"};
  const std::vector<FramePose> back = ParseFramePoses(FramePosesToJson(list), "x");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].file, "frame_0000.pcd");
  EXPECT_EQ(back[0].truth, list[0].truth);
  EXPECT_FALSE(back[0].estimated.has_value());
  EXPECT_EQ(back[1].initial, list[1].initial);  // 1/3 bit for bit
  EXPECT_EQ(back[1].estimated, list[1].estimated);
  EXPECT_EQ(back[1].status, "registered");
  EXPECT_EQ(FramePosesToJson(back), FramePosesToJson(list));
}

TEST(FramePoses, MalformedListsNameTheFrameAndTheKey) {
  const std::string ok0 = R"({"file": "a.pcd", "initial": [0, 0, 0, 0, 0, 0]})";
  EXPECT_EQ(ErrorOf("[" + ok0 + "]"), "");
  EXPECT_EQ(ErrorOf("{}"), "poses.json: must be a JSON array of frames");
  EXPECT_EQ(ErrorOf("[]"), "poses.json: lists no frame");
  EXPECT_NE(ErrorOf("[" + ok0).find("poses.json: not valid JSON"), std::string::npos);
  EXPECT_EQ(ErrorOf(R"([{"file": "a.pcd"}])"), "poses.json: frame 0, key \"initial\": missing");
  EXPECT_EQ(ErrorOf("[" + ok0 + R"(, {"initial": [0, 0, 0, 0, 0, 0]}])"),
            "poses.json: frame 1, key \"file\": missing");
  EXPECT_EQ(ErrorOf(R"([{"file": "a.pcd", "initial": [0, 0, 0, 0, 0]}])"),
            "poses.json: frame 0, key \"initial\": a pose is an array of 6 numbers [x, y, z, "
            "roll_deg, pitch_deg, yaw_deg]");
  EXPECT_EQ(ErrorOf(R"([{"file": "a.pcd", "initial": [0, 0, "z", 0, 0, 0]}])"),
            "poses.json: frame 0, key \"initial\": element 2 is not a finite number");
  EXPECT_EQ(ErrorOf(R"([{"file": "../a.pcd", "initial": [0, 0, 0, 0, 0, 0]}])"),
            "poses.json: frame 0, key \"file\": '../a.pcd' must be a file name relative to the "
            "folder, without '..'");
  EXPECT_EQ(ErrorOf(R"([{"file": "/a.pcd", "initial": [0, 0, 0, 0, 0, 0]}])"),
            "poses.json: frame 0, key \"file\": '/a.pcd' must be a file name relative to the "
            "folder, without '..'");
  EXPECT_EQ(ErrorOf("[" + ok0 + "," + ok0 + "]"),
            "poses.json: frame 1, key \"file\": 'a.pcd' is listed twice");
  EXPECT_EQ(ErrorOf(R"([{"file": "a.pcd", "initial": [0, 0, 0, 0, 0, 0], "pose": 1}])"),
            "poses.json: frame 0, key \"pose\": unknown key (expected file, camera, intrinsics, "
            "depth_scale, time, true, initial, covariance, estimated, estimated_covariance, "
            "status)");
  EXPECT_EQ(ErrorOf(R"([{"file": "a.pcd", "camera": "sr4000", "initial": [0, 0, 0, 0, 0, 0]},
                        {"file": "b.pcd", "camera": "kinect", "initial": [0, 0, 0, 0, 0, 0]}])"),
            "poses.json: frame 1, key \"camera\": 'kinect' differs from frame 0's 'sr4000' (a "
            "missing camera is ''); frames of different cameras cannot be mapped together");
  EXPECT_EQ(ErrorOf("[3]"), "poses.json: frame 0: must be an object");
}

// A covariance of 36 numbers: diag(1e-4 m^2 x 3, 3e-4 rad^2 x 3) with x-yaw correlation.
std::string CovarianceText(double xy = 0.0, double yx = 0.0, double zz = 1e-4) {
  std::string text = "[";
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      double v = i == j ? (i < 3 ? 1e-4 : 3e-4) : 0.0;
      if (i == 0 && j == 5) v = 1e-5;
      if (i == 5 && j == 0) v = 1e-5;
      if (i == 0 && j == 1) v = xy;
      if (i == 1 && j == 0) v = yx;
      if (i == 2 && j == 2) v = zz;
      text += (i + j ? ", " : "") + nlohmann::json(v).dump();
    }
  }
  return text + "]";
}

std::string Entry(const std::string& file, const std::string& extra) {
  return R"({"file": ")" + file + R"(", "initial": [0, 0, 0, 0, 0, 0])" + extra + "}";
}

TEST(FramePoses, DepthTimeAndCovarianceReadBackExactly) {
  const std::string text = "[" +
                           Entry("a.png", R"(, "intrinsics": [585, 585, 320, 240.5], )"
                                          R"("depth_scale": 0.001, "time": 0.1, "covariance": )" +
                                              CovarianceText()) +
                           ", " +
                           Entry("b.png", R"(, "intrinsics": [585, 585, 320, 240.5], )"
                                          R"("depth_scale": 0.0002, "time": 0.13333333333333333, )"
                                          R"("estimated_covariance": )" +
                                              CovarianceText()) +
                           "]";
  const std::vector<FramePose> list = ParseFramePoses(text, "poses.json");
  ASSERT_EQ(list.size(), 2u);
  ASSERT_TRUE(list[0].depth.has_value());
  EXPECT_EQ(list[0].depth->intrinsics, (DepthIntrinsics{585, 585, 320, 240.5}));
  EXPECT_EQ(list[0].depth->depth_scale_m, 0.001);
  EXPECT_EQ(list[1].depth->depth_scale_m, 0.0002);
  EXPECT_EQ(list[1].time, 0.13333333333333333);
  ASSERT_TRUE(list[0].covariance.has_value());
  EXPECT_EQ((*list[0].covariance)(0, 5), 1e-5);  // row-major: x with yaw
  EXPECT_EQ((*list[0].covariance)(4, 4), 3e-4);
  EXPECT_FALSE(list[1].covariance.has_value());
  EXPECT_TRUE(list[1].estimated_covariance.has_value());
  const std::string written = FramePosesToJson(list);
  const std::vector<FramePose> back = ParseFramePoses(written, "written");
  EXPECT_EQ(back[0].covariance, list[0].covariance);
  EXPECT_EQ(back[1].time, list[1].time);
  EXPECT_EQ(FramePosesToJson(back), written);
  EXPECT_NE(
      written.find(
          R"("intrinsics":[585.0,585.0,320.0,240.5],"depth_scale":0.001,"time":0.1,"initial")"),
      std::string::npos)
      << written;
}

TEST(FramePoses, BadDepthTimeAndCovarianceNameTheFrameAndTheKey) {
  const std::string ok = Entry("a.png", "");
  const auto one = [&](const std::string& extra) {
    std::string text = "[";
    text += Entry("b.png", extra);
    text += "]";
    return ErrorOf(text);
  };
  EXPECT_EQ(one(R"(, "intrinsics": [1, 1, 0, 0])"),
            "poses.json: frame 0, key \"depth_scale\": missing; a depth image's entry carries both "
            "\"intrinsics\" and \"depth_scale\" (a cloud's neither)");
  EXPECT_EQ(one(R"(, "depth_scale": 0.001)"),
            "poses.json: frame 0, key \"intrinsics\": missing; a depth image's entry carries both "
            "\"intrinsics\" and \"depth_scale\" (a cloud's neither)");
  EXPECT_EQ(one(R"(, "intrinsics": [1, 1, 0], "depth_scale": 1)"),
            "poses.json: frame 0, key \"intrinsics\": the intrinsics are an array of 4 numbers "
            "[fx, fy, cx, cy] in pixels");
  EXPECT_EQ(one(R"(, "intrinsics": [1, -1, 0, 0], "depth_scale": 1)"),
            "poses.json: frame 0, key \"intrinsics\": fy must be a positive finite number of "
            "pixels, got -1");
  EXPECT_EQ(one(R"(, "intrinsics": [1, 1, 0, 0], "depth_scale": 0)"),
            "poses.json: frame 0, key \"depth_scale\": the depth of one unit must be a positive "
            "finite number of metres, got 0");
  EXPECT_EQ(one(R"(, "intrinsics": [1, 1, 0, 0], "depth_scale": "mm")"),
            "poses.json: frame 0, key \"depth_scale\": must be a finite number of metres per unit");
  EXPECT_EQ(one(R"(, "time": "now")"),
            "poses.json: frame 0, key \"time\": must be a finite number of seconds");
  EXPECT_EQ(one(R"(, "covariance": [1, 2])"),
            "poses.json: frame 0, key \"covariance\": a covariance is an array of 36 numbers, the "
            "6 x 6 matrix row by row");
  EXPECT_EQ(one(R"(, "covariance": )" + CovarianceText(1e-6, 2e-6)),
            "poses.json: frame 0, key \"covariance\": not symmetric: element (0, 1) is "
            "9.9999999999999995e-07, (1, 0) 1.9999999999999999e-06 (a covariance is symmetric to "
            "1e-9 of its largest element)");
  EXPECT_EQ(one(R"(, "estimated_covariance": )" + CovarianceText(0, 0, -1e-4)),
            "poses.json: frame 0, key \"estimated_covariance\": not positive definite (smallest "
            "eigenvalue -0.0001); every direction of the pose needs a variance above 0");
  EXPECT_EQ(one(R"(, "covariance": )" + CovarianceText(0, 0, 0)),
            "poses.json: frame 0, key \"covariance\": not positive definite (smallest eigenvalue "
            "0); every direction of the pose needs a variance above 0");
  // Across the list: one camera, times increasing, on every frame or none.
  const std::string depth = R"(, "intrinsics": [585, 585, 320, 240], "depth_scale": 0.001)";
  EXPECT_EQ(
      ErrorOf("[" + Entry("a.png", depth) + ", " +
              Entry("b.png", R"(, "intrinsics": [580, 585, 320, 240], "depth_scale": 0.001)") +
              "]"),
      "poses.json: frame 1, key \"intrinsics\": [580.0,585.0,320.0,240.0] differs from "
      "frame 0's [585.0,585.0,320.0,240.0]; frames of different cameras cannot be mapped "
      "together");
  EXPECT_EQ(ErrorOf("[" + Entry("a.png", depth) + ", " + Entry("b.pcd", "") + "]"),
            "poses.json: frame 1, key \"intrinsics\": none (a cloud file) differs from frame 0's "
            "[585.0,585.0,320.0,240.0]; frames of different cameras cannot be mapped together");
  EXPECT_EQ(ErrorOf("[" + Entry("a.pcd", R"(, "time": 2)") + ", " +
                    Entry("b.pcd", R"(, "time": 1.5)") + "]"),
            "poses.json: frame 1, key \"time\": 1.5 s is not after frame 0's 2 s; frames whose "
            "time goes backwards (or stands still) cannot be ordered");
  EXPECT_EQ(ErrorOf("[" + Entry("a.pcd", R"(, "time": 2)") + ", " +
                    Entry("b.pcd", R"(, "time": 2)") + "]"),
            "poses.json: frame 1, key \"time\": 2 s is not after frame 0's 2 s; frames whose "
            "time goes backwards (or stands still) cannot be ordered");
  EXPECT_EQ(ErrorOf("[" + Entry("a.pcd", R"(, "time": 2)") + ", " + Entry("b.pcd", "") + "]"),
            "poses.json: frame 1, key \"time\": missing, but frame 0 has one; every frame of a "
            "list carries a time, or none does");
  EXPECT_EQ(ErrorOf("[" + ok + ", " + Entry("b.pcd", R"(, "time": 2)") + "]"),
            "poses.json: frame 1, key \"time\": given, but frame 0 has none; every frame of a "
            "list carries a time, or none does");
}

TEST(FramePoses, RequireCovarianceChecksFiniteSymmetricPositiveDefinite) {
  PoseCovariance c = PoseCovariance::Identity() * 1e-4;
  EXPECT_NO_THROW(RequireCovariance(c, "prior"));
  c(0, 1) = 1e-4 * 1e-10;  // asymmetric by 1e-10 of the largest: within 1e-9
  EXPECT_NO_THROW(RequireCovariance(c, "prior"));
  c(3, 2) = NAN;
  EXPECT_THROW(RequireCovariance(c, "prior"), InputError);
  try {
    RequireCovariance(c, "prior");
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "prior: element (3, 2) is not finite");
  }
  PoseCovariance singular = PoseCovariance::Identity();
  singular(5, 5) = 1e-300 * 1e-300;  // 0 after rounding: not positive definite
  EXPECT_THROW(RequireCovariance(singular, "prior"), InputError);
}

TEST(FramePoses, MissingFileIsNamed) {
  try {
    ReadFramePoses("/nonexistent/poses.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/poses.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace foothold
