// The grey PNG reader and writer (DecodeGrayPng, EncodeGrayPng16) and the layer files of
// `foothold export` (EncodeNpy, LayerToGray16, LayerExporter), read back byte by byte.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/output/image.h"
#include "foothold/output/layer_export.h"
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

// PNG files built chunk by chunk, with correct CRCs unless a test breaks one on purpose.
struct PngChunk {
  std::string type, data;
};

std::string Be32(std::uint32_t v) {
  std::string out;
  testing::png_detail::Put32(out, v);
  return out;
}

std::string Header(int width, int height, int bit_depth, int color_type, int interlace = 0) {
  std::string h =
      Be32(static_cast<std::uint32_t>(width)) + Be32(static_cast<std::uint32_t>(height));
  h += {static_cast<char>(bit_depth), static_cast<char>(color_type), '\0', '\0',
        static_cast<char>(interlace)};
  return h;
}

std::string Deflate(const std::string& raw) {
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string z(size, '\0');
  EXPECT_EQ(compress(reinterpret_cast<Bytef*>(z.data()), &size,
                     reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size())),
            Z_OK);
  z.resize(size);
  return z;
}

std::string JoinPng(const std::vector<PngChunk>& chunks) {
  std::string png("\x89PNG\r\n\x1a\n", 8);
  for (const PngChunk& c : chunks) testing::png_detail::Chunk(png, c.type, c.data);
  return png;
}

std::vector<PngChunk> SplitPng(const std::string& png) {
  std::vector<PngChunk> chunks;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::size_t length = (std::size_t{static_cast<std::uint8_t>(png[at])} << 24) |
                               (std::size_t{static_cast<std::uint8_t>(png[at + 1])} << 16) |
                               (std::size_t{static_cast<std::uint8_t>(png[at + 2])} << 8) |
                               std::size_t{static_cast<std::uint8_t>(png[at + 3])};
    chunks.push_back({png.substr(at + 4, 4), png.substr(at + 8, length)});
    at += 12 + length;
  }
  return chunks;
}

// Scanlines of palette indices packed `bit_depth` bits each (filter 0, none).
std::string PackedRows(int width, int height, int bit_depth, const std::vector<int>& indices) {
  std::string raw;
  for (int y = 0; y < height; ++y) {
    raw.push_back('\0');
    const std::size_t row_start = raw.size();
    raw.append((static_cast<std::size_t>(width) * bit_depth + 7) / 8, '\0');
    for (int x = 0; x < width; ++x) {
      const int bit = x * bit_depth;
      const int v = indices.at(static_cast<std::size_t>(y) * width + x);
      raw[row_start + bit / 8] = static_cast<char>(
          static_cast<std::uint8_t>(raw[row_start + bit / 8]) | (v << (8 - bit_depth - bit % 8)));
    }
  }
  return raw;
}

// A palette image whose PLTE has the grey entries 0, 10, 20, ... (entry k is R = G = B = 10 k).
std::string PalettePng(int width, int height, int bit_depth, int entries,
                       const std::vector<int>& indices, const std::string& trns = "") {
  std::string plte;
  for (int k = 0; k < entries; ++k) plte.append(3, static_cast<char>(10 * k));
  std::vector<PngChunk> chunks{{"IHDR", Header(width, height, bit_depth, 3)}, {"PLTE", plte}};
  if (!trns.empty()) chunks.push_back({"tRNS", trns});
  chunks.push_back({"IDAT", Deflate(PackedRows(width, height, bit_depth, indices))});
  chunks.push_back({"IEND", ""});
  return JoinPng(chunks);
}

TEST(PalettePngTest, EntriesAreExpandedAndTheirTransparencyKept) {
  // 4 x 2 px at 2 bits a pixel; entry 0 transparent through tRNS.
  const std::string png = PalettePng(4, 2, 2, 4, {0, 1, 2, 3, 3, 2, 1, 0}, std::string("\0", 1));
  const GrayImage g = DecodeGrayPng(png, "pal.png");
  EXPECT_EQ(g.bit_depth, 8);
  EXPECT_EQ(g.values, (std::vector<std::uint16_t>{0, 10, 20, 30, 30, 20, 10, 0}));
  EXPECT_EQ(g.transparent, (std::vector<std::uint8_t>{1, 0, 0, 0, 0, 0, 0, 1}));
  const Image rgb = Image::DecodePng(png, "pal.png");
  EXPECT_EQ(static_cast<int>(rgb.pixel(3, 0).r), 30);
  EXPECT_EQ(static_cast<int>(rgb.pixel(1, 1).g), 20);
  EXPECT_EQ(static_cast<int>(rgb.pixel(3, 1).b), 0);
}

// The hostile-input case: an 8 x 8 image with 8 palette entries and one pixel of index 200. The
// PLTE holds 8 colours, so index 200 has no colour; the error is the same on every run.
TEST(PalettePngTest, AnIndexBeyondThePaletteNamesThePixelTheIndexAndTheSize) {
  std::vector<int> indices(64);
  for (int k = 0; k < 64; ++k) indices[static_cast<std::size_t>(k)] = k % 8;
  indices[3 * 8 + 5] = 200;
  const std::string png = PalettePng(8, 8, 8, 8, indices);
  const std::string expected =
      "pal.png is not a PNG image that can be read (pixel (x 5, y 3) has palette index 200, and "
      "the palette (PLTE) has 8 entries).";
  for (int run = 0; run < 3; ++run) {
    EXPECT_EQ(ErrorOf([&] { DecodeGrayPng(png, "pal.png"); }), expected);
    EXPECT_EQ(ErrorOf([&] { Image::DecodePng(png, "pal.png"); }), expected);
  }
  // Below 8 bits a pixel: index 3 of a 2-bit image with 3 entries.
  EXPECT_NE(ErrorOf([] {
              DecodeGrayPng(PalettePng(4, 1, 2, 3, {0, 1, 2, 3}), "p2.png");
            }).find("pixel (x 3, y 0) has palette index 3, and the palette (PLTE) has 3 entries"),
            std::string::npos);
}

TEST(PngChunkTest, ACorruptChunkNamesItsTypeAndOffset) {
  const std::string good = MakePng(3, 2, 8, testing::kPngGray, {1, 2, 3, 4, 5, 6});
  ASSERT_EQ(good.substr(37, 4), "IDAT");  // the IDAT chunk starts at byte 33
  std::string data = good;
  data[41] = static_cast<char>(data[41] ^ 0x01);  // the first byte of IDAT's data
  EXPECT_NE(ErrorOf([&] { DecodeGrayPng(data, "bad.png"); })
                .find("bad.png is not a PNG image that can be read (the IDAT chunk at byte 33 "
                      "has the CRC 0x"),
            std::string::npos)
      << ErrorOf([&] { DecodeGrayPng(data, "bad.png"); });
  std::string crc = good;
  crc[crc.size() - 12 - 1] = static_cast<char>(crc[crc.size() - 12 - 1] ^ 0x80);  // IDAT's CRC
  EXPECT_NE(ErrorOf([&] { Image::DecodePng(crc, "crc.png"); }).find("the IDAT chunk at byte 33"),
            std::string::npos);
  // An ancillary chunk is checked too.
  std::vector<PngChunk> chunks = SplitPng(good);
  chunks.insert(chunks.begin() + 1, {"tEXt", std::string("Title\0x", 7)});
  std::string text = JoinPng(chunks);
  text[33 + 8] = 'X';
  EXPECT_NE(ErrorOf([&] { DecodeGrayPng(text, "t.png"); }).find("the tEXt chunk at byte 33"),
            std::string::npos);
  EXPECT_EQ(DecodeGrayPng(JoinPng(chunks), "t.png").values,
            (std::vector<std::uint16_t>{1, 2, 3, 4, 5, 6}));
}

// A length that lies but stays within the file: the chunk's CRC is then taken over other bytes.
TEST(PngChunkTest, ALengthThatLiesWithinTheFileIsRefused) {
  std::string png = MakePng(3, 2, 8, testing::kPngGray, {1, 2, 3, 4, 5, 6});
  png[36] = static_cast<char>(png[36] - 4);  // IDAT's length, 4 bytes short
  const std::string e = ErrorOf([&] { DecodeGrayPng(png, "short.png"); });
  EXPECT_NE(e.find("short.png is not a PNG image that can be read (the IDAT chunk at byte 33 "),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("CRC"), std::string::npos) << e;
}

TEST(PngChunkTest, TheChunkStructureIsChecked) {
  const std::string good = MakePng(2, 2, 8, testing::kPngGray, {1, 2, 3, 4});
  const std::vector<PngChunk> chunks = SplitPng(good);  // IHDR, IDAT, IEND
  ASSERT_EQ(chunks.size(), 3u);
  const auto error = [](const std::string& png) {
    return ErrorOf([&] { DecodeGrayPng(png, "s.png"); });
  };
  EXPECT_NE(
      error(JoinPng({chunks[1], chunks[0], chunks[2]})).find("the first chunk is IDAT, not IHDR"),
      std::string::npos)
      << error(JoinPng({chunks[1], chunks[0], chunks[2]}));
  EXPECT_NE(error(JoinPng({chunks[0], chunks[2]})).find("no IDAT chunk"), std::string::npos)
      << error(JoinPng({chunks[0], chunks[2]}));
  const std::string no_end = JoinPng({chunks[0], chunks[1]});
  EXPECT_NE(error(no_end).find("the file ends at byte " + std::to_string(no_end.size()) +
                               " before its IEND chunk"),
            std::string::npos)
      << error(no_end);
  EXPECT_NE(error(good + "extra").find("5 bytes follow the IEND chunk"), std::string::npos)
      << error(good + "extra");
  const PngChunk half1{"IDAT", chunks[1].data.substr(0, 4)};
  const PngChunk half2{"IDAT", chunks[1].data.substr(4)};
  const PngChunk text{"tEXt", std::string("a\0b", 3)};
  EXPECT_EQ(DecodeGrayPng(JoinPng({chunks[0], half1, half2, chunks[2]}), "split.png").values,
            (std::vector<std::uint16_t>{1, 2, 3, 4}));
  EXPECT_NE(error(JoinPng({chunks[0], half1, text, half2, chunks[2]}))
                .find("IDAT chunks are not consecutive"),
            std::string::npos)
      << error(JoinPng({chunks[0], half1, text, half2, chunks[2]}));
  EXPECT_NE(error(JoinPng({chunks[0], {"PLTE", "abc"}, chunks[1], chunks[2]})).find("PLTE"),
            std::string::npos);
  EXPECT_NE(error(JoinPng({chunks[0], {"ABCD", ""}, chunks[1], chunks[2]}))
                .find("unknown critical chunk ABCD"),
            std::string::npos)
      << error(JoinPng({chunks[0], {"ABCD", ""}, chunks[1], chunks[2]}));
  // A palette image without PLTE, and an image data stream that ends early.
  EXPECT_NE(error(JoinPng({{"IHDR", Header(2, 2, 8, 3)}, chunks[1], chunks[2]})).find("no PLTE"),
            std::string::npos)
      << error(JoinPng({{"IHDR", Header(2, 2, 8, 3)}, chunks[1], chunks[2]}));
  const std::string one_row = Deflate(std::string("\0\1\2", 3));
  EXPECT_NE(error(JoinPng({chunks[0], {"IDAT", one_row}, chunks[2]})).find("image data"),
            std::string::npos)
      << error(JoinPng({chunks[0], {"IDAT", one_row}, chunks[2]}));
}

// Adam7 interlacing: the 7 passes of a 5 x 5 grey image give the same pixels as the plain one.
TEST(PngChunkTest, AnInterlacedImageGivesThePixelsOfThePlainOne) {
  std::vector<std::uint16_t> v(25);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<std::uint16_t>(7 * k + 3);
  constexpr int kPass[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                               {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};  // x0, y0, dx, dy
  std::string raw;
  for (const auto& p : kPass) {
    for (int y = p[1]; y < 5; y += p[3]) {
      if (p[0] >= 5) break;
      raw.push_back('\0');
      for (int x = p[0]; x < 5; x += p[2]) raw.push_back(static_cast<char>(v[y * 5 + x]));
    }
  }
  const std::string png =
      JoinPng({{"IHDR", Header(5, 5, 8, 0, 1)}, {"IDAT", Deflate(raw)}, {"IEND", ""}});
  EXPECT_EQ(DecodeGrayPng(png, "adam7.png").values, v);
}

// A 3 x 2 layer with a NaN cell: values (i, j) at [j * 3 + i].
MapLayer SmallLayer() {
  MapLayer layer;
  layer.name = "elevation";
  layer.unit = "m";
  layer.geometry.origin = {1.0, 2.0};
  layer.geometry.resolution_m = 0.05;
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
