// The pose list of a frame folder (docs/LOCALISATION.md).
#include "foothold/io/frame_poses.h"

#include <gtest/gtest.h>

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
            "poses.json: frame 0, key \"pose\": unknown key (expected file, camera, true, "
            "initial, estimated, status)");
  EXPECT_EQ(ErrorOf(R"([{"file": "a.pcd", "camera": "sr4000", "initial": [0, 0, 0, 0, 0, 0]},
                        {"file": "b.pcd", "camera": "kinect", "initial": [0, 0, 0, 0, 0, 0]}])"),
            "poses.json: frame 1, key \"camera\": 'kinect' differs from frame 0's 'sr4000' (a "
            "missing camera is ''); frames of different cameras cannot be mapped together");
  EXPECT_EQ(ErrorOf("[3]"), "poses.json: frame 0: must be an object");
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
