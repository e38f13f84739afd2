// Depth images turned into points (DepthImageToPoints) and frame folders of depth images
// (FrameFolder), against analytic answers.
#include "foothold/io/depth_image.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/io/frame_folder.h"
#include "foothold/io/png.h"
#include "foothold_testing/png_bytes.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::kPngGray;
using ::foothold::testing::kPngGrayAlpha;
using ::foothold::testing::MakePng;
using ::foothold::testing::ScratchPath;

GrayImage Image16(int width, int height, std::vector<std::uint16_t> values) {
  GrayImage image;
  image.width = width;
  image.height = height;
  image.bit_depth = 16;
  image.values = std::move(values);
  image.transparent.assign(image.values.size(), 0);
  return image;
}

std::string ErrorOf(const GrayImage& image, const DepthCamera& camera) {
  try {
    DepthImageToPoints(image, camera, "depth.png");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A plane facing the camera at 1.5 m: every point has z = 1.5 and lies on its pixel's ray
// through the pixel's centre; pixel (cx, cy) is the optical axis.
TEST(DepthImage, PlaneAtKnownDepthOnThePixelCentres) {
  const DepthCamera camera{{2.0, 4.0, 1.0, 1.0}, 0.001};
  const GrayImage image = Image16(4, 3, std::vector<std::uint16_t>(12, 1500));
  const DepthPoints out = DepthImageToPoints(image, camera, "plane");
  ASSERT_EQ(out.points_C.size(), 12u);
  EXPECT_EQ(out.pixels, 12u);
  EXPECT_EQ(out.no_measurement, 0u);
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) {
      const Eigen::Vector3d& p = out.points_C[v * 4 + u];
      EXPECT_DOUBLE_EQ(p.z(), 1.5);
      EXPECT_DOUBLE_EQ(p.x(), (u - 1.0) * 1.5 / 2.0) << u << " " << v;
      EXPECT_DOUBLE_EQ(p.y(), (v - 1.0) * 1.5 / 4.0) << u << " " << v;
    }
  }
  EXPECT_EQ(out.points_C[1 * 4 + 1], Eigen::Vector3d(0.0, 0.0, 1.5));  // pixel (1, 1): the axis
  EXPECT_LT(out.points_C[0].x(), 0.0);  // column 0 is left (x < 0), row 0 the top (y < 0)
  EXPECT_LT(out.points_C[0].y(), 0.0);
}

// A tilted plane n . p = d rendered pixel by pixel (depth rounded to the unit): each point lies
// within half a unit of depth of the plane, measured along its ray.
TEST(DepthImage, TiltedPlaneWithinHalfAUnit) {
  const DepthCamera camera{{500.0, 500.0, 31.5, 23.5}, 0.0002};
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.4, 1.0).normalized();
  const double d = 1.2;
  std::vector<std::uint16_t> values;
  std::vector<double> ray_dot;  // n . (x/z, y/z, 1) of each pixel
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      const Eigen::Vector3d ray((u - 31.5) / 500.0, (v - 23.5) / 500.0, 1.0);
      ray_dot.push_back(n.dot(ray));
      values.push_back(static_cast<std::uint16_t>(std::lround(d / n.dot(ray) / 0.0002)));
    }
  }
  const DepthPoints out = DepthImageToPoints(Image16(64, 48, values), camera, "tilted");
  ASSERT_EQ(out.points_C.size(), values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    EXPECT_LE(std::abs(n.dot(out.points_C[k]) - d), 0.5 * 0.0002 * ray_dot[k] + 1e-12) << k;
  }
}

// Pixels of value 0 have no measurement: counted, no point; the others keep their order.
TEST(DepthImage, ZeroPixelsAreCountedNotPoints) {
  const DepthCamera camera{{1.0, 1.0, 0.0, 0.0}, 0.01};
  const GrayImage image = Image16(3, 2, {0, 100, 0, 65535, 0, 0});
  const DepthPoints out = DepthImageToPoints(image, camera, "sparse");
  EXPECT_EQ(out.pixels, 6u);
  EXPECT_EQ(out.no_measurement, 4u);
  ASSERT_EQ(out.points_C.size(), 2u);
  EXPECT_EQ(out.points_C[0], Eigen::Vector3d(1.0, 0.0, 1.0));        // pixel (1, 0), 1 m
  EXPECT_EQ(out.points_C[1], Eigen::Vector3d(0.0, 655.35, 655.35));  // pixel (0, 1), the largest
}

// Decoded from a 16-bit grey PNG (DecodeGrayPng keeps 16 bits).
TEST(DepthImage, FromA16BitPng) {
  const std::string png = MakePng(2, 1, 16, kPngGray, {0x1234, 0});
  const GrayImage image = DecodeGrayPng(png, "depth.png");
  const DepthPoints out = DepthImageToPoints(image, {{1.0, 1.0, 0.0, 0.0}, 0.001}, "depth.png");
  ASSERT_EQ(out.points_C.size(), 1u);
  EXPECT_DOUBLE_EQ(out.points_C[0].z(), 0x1234 * 0.001);
  EXPECT_EQ(out.no_measurement, 1u);
}

TEST(DepthImage, BadImagesAndCamerasAreNamed) {
  const DepthCamera ok{{1.0, 1.0, 0.0, 0.0}, 0.001};
  GrayImage eight = Image16(1, 1, {3});
  eight.bit_depth = 8;
  EXPECT_EQ(ErrorOf(eight, ok), "depth.png: has 8-bit samples; a depth image is a 16-bit grey PNG");
  GrayImage clear = Image16(2, 1, {3, 3});
  clear.transparent[1] = 1;
  EXPECT_EQ(ErrorOf(clear, ok),
            "depth.png: pixel (x 1, y 0) is transparent; a depth image has no alpha (0 marks a "
            "pixel without measurement)");
  GrayImage short_values = Image16(2, 2, {3, 3, 3});
  EXPECT_EQ(ErrorOf(short_values, ok), "depth.png: holds 3 values for 2 x 2 pixels");
  EXPECT_EQ(ErrorOf(Image16(1, 1, {3}), {{0.0, 1.0, 0.0, 0.0}, 0.001}),
            "depth.png: intrinsics: fx must be a positive finite number of pixels, got 0");
  EXPECT_EQ(ErrorOf(Image16(1, 1, {3}), {{1.0, 1.0, 0.0, NAN}, 0.001}),
            "depth.png: intrinsics: cy must be a finite number of pixels, got nan");
  EXPECT_EQ(ErrorOf(Image16(1, 1, {3}), {{1.0, 1.0, 0.0, 0.0}, -1.0}),
            "depth.png: depth_scale: the depth of one unit must be a positive finite number of "
            "metres, got -1");
  // A point beyond kMaxPointCoordinateM (1e6 m) is refused, naming the pixel.
  EXPECT_NE(ErrorOf(Image16(2, 1, {1, 65535}), {{1e-9, 1.0, 0.0, 0.0}, 1.0})
                .find("depth.png: pixel (x 1, y 0) of value 65535 is the point"),
            std::string::npos);
}

// A folder of depth frames as `foothold map --frames-dir` reads it.
class DepthFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ScratchPath(::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void Write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ + "/" + name, std::ios::binary) << bytes;
  }
  void WritePoses(int frames) {
    std::string text = "[";
    for (int k = 0; k < frames; ++k) {
      text +=
          std::string(k ? "," : "") + R"({"file": "d)" + std::to_string(k) +
          R"(.png", "intrinsics": [1, 1, 0, 0], "depth_scale": 0.001, "initial": [0, 0, 0, 0, 0, 0]})";
    }
    std::ofstream(dir_ + "/poses.json") << text << "]";
  }
  std::string ErrorOfLoad(std::size_t k) {
    try {
      FrameFolder folder(dir_);
      folder.Load(k);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string dir_;
};

TEST_F(DepthFolder, LoadsDepthFramesAndCountsTheirEmptyPixels) {
  Write("d0.png", MakePng(2, 2, 16, kPngGray, {1000, 0, 2000, 0}));
  Write("d1.png", MakePng(2, 2, 16, kPngGray, {0, 0, 0, 500}));
  WritePoses(2);
  FrameFolder folder(dir_);
  ASSERT_EQ(folder.poses().size(), 2u);
  const FramePoints second = folder.Load(1);  // frame 0's size is read for it first
  ASSERT_EQ(second.points_C.size(), 1u);
  EXPECT_EQ(second.points_C[0], Eigen::Vector3d(0.5, 0.5, 0.5));  // pixel (1, 1) at 0.5 m
  EXPECT_EQ(second.points_read, 4u);
  EXPECT_EQ(second.no_measurement, 3u);
  EXPECT_EQ(second.width, 2);
  const FramePoints first = folder.Load(0);
  EXPECT_EQ(first.points_C.size(), 2u);
  EXPECT_EQ(first.points_C[1], Eigen::Vector3d(0.0, 2.0, 2.0));  // pixel (0, 1) at 2 m
}

TEST_F(DepthFolder, BadDepthFramesNameTheListTheFrameAndTheFile) {
  const std::string list = "pose list '" + dir_ + "/poses.json': ";
  Write("d0.png", MakePng(2, 2, 16, kPngGray, {1000, 0, 2000, 0}));
  Write("d1.png", MakePng(3, 2, 16, kPngGray, std::vector<std::uint16_t>(6, 7)));
  WritePoses(2);
  EXPECT_EQ(ErrorOfLoad(1), list +
                                "frame 1, key \"file\": 'd1.png': is 3 x 2 px, frame 0's image 2 x "
                                "2 px; the frames of one camera have one size");
  Write("d1.png", MakePng(2, 2, 8, kPngGray, {1, 2, 3, 4}));
  EXPECT_EQ(ErrorOfLoad(1), list +
                                "frame 1, key \"file\": 'd1.png': has 8-bit samples; a depth image "
                                "is a 16-bit grey PNG");
  Write("d1.png", MakePng(2, 2, 16, kPngGrayAlpha, {1, 65535, 2, 0, 3, 65535, 4, 65535}));
  EXPECT_EQ(ErrorOfLoad(1), list +
                                "frame 1, key \"file\": 'd1.png': pixel (x 1, y 0) is transparent; "
                                "a depth image has no alpha (0 marks a pixel without measurement)");
  Write("d1.png", MakePng(2, 2, 16, kPngGray, {0, 0, 0, 0}));
  EXPECT_EQ(ErrorOfLoad(1), list +
                                "frame 1, key \"file\": 'd1.png': no pixel of the 4 has a "
                                "measurement (all are 0); an empty frame cannot be placed");
  Write("d1.png", "not a png");
  EXPECT_EQ(ErrorOfLoad(1).rfind(list + "frame 1, key \"file\": 'd1.png' is not a PNG image", 0),
            0u)
      << ErrorOfLoad(1);
}

// A list built in memory (another dataset's pose files) gets the checks of a list read.
TEST_F(DepthFolder, ListsInMemoryAreChecked) {
  Write("d0.png", MakePng(1, 1, 16, kPngGray, {1000}));
  FramePose f;
  f.file = "d0.png";
  f.depth = DepthCamera{{1.0, 1.0, 0.0, 0.0}, 0.0};
  try {
    FrameFolder(dir_, {f}, "my frames");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "my frames: frame 0, key \"depth_scale\": the depth of one unit must be a positive "
              "finite number of metres, got 0");
  }
  f.depth->depth_scale_m = 0.001;
  FrameFolder folder(dir_, {f}, "my frames");
  EXPECT_DOUBLE_EQ(folder.Load(0).points_C.at(0).z(), 1.0);
}

}  // namespace
}  // namespace foothold
