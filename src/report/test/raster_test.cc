// The grey PNG reader and writer (DecodeGrayPng, EncodeGrayPng16) and the layer files of
// `foothold export` (EncodeNpy, LayerToGray16, LayerExporter), read back byte by byte.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "foothold/core/error.h"
#include "foothold/core/file_util.h"
#include "foothold/report/image.h"
#include "foothold/report/layer_export.h"
#include "foothold_testing/npy_reader.h"
#include "foothold_testing/png_bytes.h"
#include "foothold_testing/scratch_dir.h"

namespace foothold {
namespace {

using ::foothold::testing::MakePng;
using ::foothold::testing::Npy;
using ::foothold::testing::ParseNpy;
using ::foothold::testing::ScratchPath;
namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(GrayPngTest, EightBitGreyKeepsEveryValue) {
  const std::vector<std::uint16_t> v{0, 1, 2, 127, 128, 254, 255, 77};
  const GrayImage g = DecodeGrayPng(MakePng(4, 2, 8, testing::kPngGray, v), "g8.png");
  EXPECT_EQ(g.width, 4);
  EXPECT_EQ(g.height, 2);
  EXPECT_EQ(g.bit_depth, 8);
  EXPECT_EQ(g.max_value(), 255u);
  EXPECT_EQ(g.values, v);
  EXPECT_EQ(g.transparent, std::vector<std::uint8_t>(8, 0));
}

TEST(GrayPngTest, SixteenBitGreyIsReadAtFullPrecision) {
  // Values whose low byte matters: an 8-bit reduction would merge 256 and 257 or lose 1.
  const std::vector<std::uint16_t> v{0, 1, 256, 257, 40000, 65534, 65535, 12345, 9};
  const GrayImage g = DecodeGrayPng(MakePng(3, 3, 16, testing::kPngGray, v), "g16.png");
  EXPECT_EQ(g.bit_depth, 16);
  EXPECT_EQ(g.max_value(), 65535u);
  EXPECT_EQ(g.values, v);
}

TEST(GrayPngTest, AlphaZeroIsTransparentAtBothDepths) {
  for (const int depth : {8, 16}) {
    SCOPED_TRACE(depth);
    const std::uint16_t opaque = depth == 16 ? 65535 : 255;
    // grey, alpha per pixel: opaque, transparent, half transparent.
    const std::vector<std::uint16_t> s{10, opaque, 20, 0, 30, 1};
    const GrayImage g = DecodeGrayPng(MakePng(3, 1, depth, testing::kPngGrayAlpha, s), "ga.png");
    EXPECT_EQ(g.values, (std::vector<std::uint16_t>{10, 20, 30}));
    EXPECT_EQ(g.transparent, (std::vector<std::uint8_t>{0, 1, 0}));
  }
}

TEST(GrayPngTest, ColourWithEqualChannelsIsGreyAndUnequalNamesThePixel) {
  const std::vector<std::uint16_t> rgb{5, 5, 5, 9, 9, 9, 200, 200, 200, 7, 7, 7};
  EXPECT_EQ(DecodeGrayPng(MakePng(2, 2, 8, testing::kPngRgb, rgb), "rgb.png").values,
            (std::vector<std::uint16_t>{5, 9, 200, 7}));
  const std::vector<std::uint16_t> rgba{5, 5, 5, 255, 9, 9, 9, 0, 300, 300, 300, 255, 1, 1, 1, 255};
  const GrayImage g = DecodeGrayPng(MakePng(2, 2, 16, testing::kPngRgba, rgba), "rgba.png");
  EXPECT_EQ(g.values, (std::vector<std::uint16_t>{5, 9, 300, 1}));
  EXPECT_EQ(g.transparent, (std::vector<std::uint8_t>{0, 1, 0, 0}));
  // Pixel (x 0, y 1) is the first whose channels differ.
  const std::vector<std::uint16_t> bad{5, 5, 5, 9, 9, 9, 200, 201, 200, 7, 8, 7};
  const std::string e =
      ErrorOf([&] { DecodeGrayPng(MakePng(2, 2, 8, testing::kPngRgb, bad), "colour.png"); });
  EXPECT_NE(e.find("colour.png is not greyscale: pixel (x 0, y 1) has R, G, B = 200, 201, 200"),
            std::string::npos)
      << e;
}

TEST(GrayPngTest, WhatIsNotAPngNamesTheFile) {
  EXPECT_NE(ErrorOf([] {
              DecodeGrayPng("plain text", "fake.png");
            }).find("fake.png is not a PNG image that can be read"),
            std::string::npos);
  const std::string path = ScratchPath("missing.png");
  EXPECT_NE(ErrorOf([&] { LoadGrayPng(path); }).find(path), std::string::npos);
}

TEST(GrayPngTest, SixteenBitEncoderRoundTripsExactly) {
  GrayImage g;
  g.width = 300;
  g.height = 5;
  g.bit_depth = 16;
  for (std::size_t k = 0; k < g.pixel_count(); ++k) {
    g.values.push_back(static_cast<std::uint16_t>(k * 217 % 65536));
  }
  g.transparent.assign(g.pixel_count(), 0);
  const std::string png = EncodeGrayPng16(g);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const GrayImage back = DecodeGrayPng(png, "encoded.png");
  EXPECT_EQ(back.bit_depth, 16);
  EXPECT_EQ(back.width, 300);
  EXPECT_EQ(back.values, g.values);
}

// A 3 x 2 layer with a NaN cell: values (i, j) at [j * 3 + i].
MapLayer SmallLayer() {
  MapLayer layer;
  layer.name = "elevation";
  layer.unit = "m";
  layer.geometry.origin = {1.0, 2.0};
  layer.geometry.resolution = 0.05;
  layer.geometry.cols = 3;
  layer.geometry.rows = 2;
  layer.values = {0.125, -0.5, kNaN, 1.0 / 3.0, 2.75, 1e-300};
  return layer;
}

TEST(LayerExportTest, NpyHoldsTheValuesBitForBitIndexedJI) {
  const MapLayer layer = SmallLayer();
  const Npy npy = ParseNpy(EncodeNpy(layer));
  EXPECT_EQ(npy.descr, "<f8");
  EXPECT_FALSE(npy.fortran);
  EXPECT_EQ(npy.rows, 2);
  EXPECT_EQ(npy.cols, 3);
  ASSERT_EQ(npy.data.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(std::memcmp(&npy.data[k], &layer.values[k], sizeof(double)), 0) << k;
  }
}

TEST(LayerExportTest, GreyScaleMapsTheFiniteRangeAndZeroIsNaN) {
  const MapLayer layer = SmallLayer();
  const LayerGrayScale s = GrayScaleOf(layer);
  ASSERT_TRUE(s.min && s.max);
  EXPECT_EQ(*s.min, -0.5);
  EXPECT_EQ(*s.max, 2.75);
  EXPECT_EQ(s.step, 3.25 / 65534);
  EXPECT_EQ(s.Gray(-0.5), 1);
  EXPECT_EQ(s.Gray(2.75), 65535);
  EXPECT_EQ(s.Gray(kNaN), 0);
  EXPECT_TRUE(std::isnan(s.Value(0)));
  EXPECT_EQ(s.Value(1), -0.5);
  // Picture rows: pixel row 0 is j = 1 (the largest y).
  const GrayImage g = LayerToGray16(layer, s);
  EXPECT_EQ(g.values[0], s.Gray(1.0 / 3.0));  // (x 0, y 0) = cell (0, 1)
  EXPECT_EQ(g.values[5], 0);                  // (x 2, y 1) = cell (2, 0), NaN
  // A layer without finite values is all grey 0, a constant one all grey 1.
  MapLayer empty = layer;
  empty.values.assign(6, kNaN);
  EXPECT_FALSE(GrayScaleOf(empty).min.has_value());
  MapLayer constant = layer;
  constant.values.assign(6, 4.0);
  const LayerGrayScale c = GrayScaleOf(constant);
  EXPECT_EQ(c.step, 0.0);
  EXPECT_EQ(c.Gray(4.0), 1);
  EXPECT_EQ(c.Value(1), 4.0);
}

TEST(LayerExportTest, ExporterWritesNpyPngAndTheIndexThatDecodesThem) {
  const std::string dir = ScratchPath("export/nested");
  MapLayer layer = SmallLayer();
  LayerExporter exporter(dir, LayerFileFormat::kBoth, layer.geometry, "small.map");
  exporter.Write(layer);
  layer.name = "points";
  layer.unit = "count";
  layer.values = {0, 1, 2, 3, 4, 5};
  exporter.Write(layer);
  const std::string index_path = exporter.Finish();
  EXPECT_EQ(index_path, dir + "/layers.json");
  EXPECT_EQ(exporter.files().size(), 5u);
  const nlohmann::json index = nlohmann::json::parse(ReadWholeFile(index_path, "index"));
  EXPECT_EQ(index["cols"], 3);
  EXPECT_EQ(index["rows"], 2);
  EXPECT_EQ(index["resolution"], 0.05);
  ASSERT_EQ(index["layers"].size(), 2u);
  const nlohmann::json& e = index["layers"][0];
  EXPECT_EQ(e["name"], "elevation");
  EXPECT_EQ(e["unit"], "m");
  EXPECT_EQ(e["npy"], "elevation.npy");
  EXPECT_EQ(e["png"], "elevation.png");
  EXPECT_EQ(e["min"], -0.5);
  EXPECT_EQ(e["max"], 2.75);
  const MapLayer original = SmallLayer();
  EXPECT_EQ(ParseNpy(ReadWholeFile(dir + "/elevation.npy", "npy")).data.size(), 6u);
  // PNG round trip: every cell within one grey step, NaN as NaN.
  const GrayImage g = LoadGrayPng(dir + "/elevation.png");
  const LayerGrayScale scale{e["min"].get<double>(), e["max"].get<double>(),
                             e["png_step"].get<double>()};
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 3; ++i) {
      const double v = original.values[static_cast<std::size_t>(j * 3 + i)];
      const double back = scale.Value(g.values[static_cast<std::size_t>((1 - j) * 3 + i)]);
      if (std::isnan(v)) {
        EXPECT_TRUE(std::isnan(back)) << i << "," << j;
      } else {
        EXPECT_NEAR(back, v, scale.step) << i << "," << j;
      }
    }
  }
  // The import range given for the elevation layer puts grey g back at min + (g - 1) step.
  const double z_min = e["png_height_range"][0], z_max = e["png_height_range"][1];
  EXPECT_NEAR(z_min + 1.0 / 65535 * (z_max - z_min), -0.5, 1e-12);
  EXPECT_FALSE(index["layers"][1].contains("png_height_range"));
}

TEST(LayerExportTest, AFileInPlaceOfTheFolderAndHugeGridsAreErrors) {
  const std::string file = ScratchPath("not_a_folder");
  WriteFileAtomically(file, [](std::ostream& out) { out << "x"; });
  EXPECT_NE(ErrorOf([&] {
              LayerExporter(file, LayerFileFormat::kNpy, {}, "m");
            }).find("the export folder '" + file + "' cannot be created"),
            std::string::npos);
  GridGeometry wide;
  wide.cols = 40000;
  wide.rows = 2;
  EXPECT_NE(ErrorOf([&] {
              RequireLayerPngFits(wide, "the map 'w.map'");
            }).find("the map 'w.map' is 40000 x 2 cells, more than the 32768 a side"),
            std::string::npos);
  EXPECT_THROW(ParseLayerFileFormat("tiff", "--format"), UsageError);
  EXPECT_EQ(ParseLayerFileFormat("both", "--format"), LayerFileFormat::kBoth);
}

}  // namespace
}  // namespace foothold
