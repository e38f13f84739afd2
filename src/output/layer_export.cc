#include "foothold/output/layer_export.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/output/image.h"

namespace foothold {

namespace {

// Grey steps between min and max: grey 1 is min, grey 65535 is max.
constexpr double kGraySteps = kLayerGrayMax - 1;
// .npy: the magic, version 1.0, and the header padded so that the data starts at a multiple of
// 64 bytes (numpy's own writer aligns to 64).
constexpr char kNpyMagic[] = "\x93NUMPY";
constexpr std::size_t kNpyAlignment = 64;

nlohmann::ordered_json OptionalNumber(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

LayerFileFormat ParseLayerFileFormat(std::string_view text, std::string_view option) {
  if (const auto format = ParseEnum(kLayerFileFormatNames, text)) return *format;
  throw UsageError(std::string(option) + ": '" + std::string(text) +
                   "' is not a layer file format; use " + JoinEnumNames(kLayerFileFormatNames));
}

std::uint16_t LayerGrayScale::Gray(double value) const {
  if (!std::isfinite(value) || !min) return 0;
  if (!(step > 0.0)) return 1;
  const double g = 1.0 + std::round((value - *min) / step);
  return static_cast<std::uint16_t>(std::clamp(g, 1.0, static_cast<double>(kLayerGrayMax)));
}

double LayerGrayScale::Value(std::uint16_t gray) const {
  if (gray == 0 || !min) return std::numeric_limits<double>::quiet_NaN();
  return *min + (gray - 1) * step;
}

LayerGrayScale GrayScaleOf(const MapLayer& layer) {
  LayerGrayScale scale;
  for (const double v : layer.values) {
    if (!std::isfinite(v)) continue;
    scale.min = scale.min ? std::min(*scale.min, v) : v;
    scale.max = scale.max ? std::max(*scale.max, v) : v;
  }
  if (scale.min) scale.step = (*scale.max - *scale.min) / kGraySteps;
  return scale;
}

std::string EncodeNpy(const MapLayer& layer) {
  static_assert(std::endian::native == std::endian::little,
                "the .npy writer stores the doubles as they are in memory: '<f8'");
  const GridGeometry& g = layer.geometry;
  FOOTHOLD_CHECK(layer.values.size() == g.cell_count(),
                 "layer " << layer.name << " has " << layer.values.size() << " values for "
                          << g.cell_count() << " cells");
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" +
                       std::to_string(g.rows) + ", " + std::to_string(g.cols) + "), }";
  const std::size_t prefix = sizeof(kNpyMagic) - 1 + 2 + 2;  // magic, version, header length
  const std::size_t total =
      (prefix + header.size() + 1 + kNpyAlignment - 1) / kNpyAlignment * kNpyAlignment;
  header.append(total - prefix - header.size() - 1, ' ');
  header.push_back('\n');
  std::string out(kNpyMagic, sizeof(kNpyMagic) - 1);
  out.push_back('\x01');
  out.push_back('\x00');
  out.push_back(static_cast<char>(header.size() & 0xff));
  out.push_back(static_cast<char>(header.size() >> 8));
  out += header;
  const std::size_t data_at = out.size();
  out.resize(data_at + layer.values.size() * sizeof(double));
  std::memcpy(out.data() + data_at, layer.values.data(), layer.values.size() * sizeof(double));
  return out;
}

void RequireLayerPngFits(const GridGeometry& geometry, const std::string& what) {
  if (geometry.cols <= kMaxLayerPngSide && geometry.rows <= kMaxLayerPngSide) return;
  throw InputError(what + " is " + std::to_string(geometry.cols) + " x " +
                   std::to_string(geometry.rows) + " cells, more than the " +
                   std::to_string(kMaxLayerPngSide) +
                   " a side a layer PNG can hold; export it as .npy (--format npy)");
}

GrayImage LayerToGray16(const MapLayer& layer, const LayerGrayScale& scale) {
  const GridGeometry& g = layer.geometry;
  FOOTHOLD_CHECK(g.cols <= kMaxLayerPngSide && g.rows <= kMaxLayerPngSide &&
                     layer.values.size() == g.cell_count(),
                 "layer " << layer.name << " of " << g.cols << " x " << g.rows << " cells");
  GrayImage image;
  image.width = g.cols;
  image.height = g.rows;
  image.bit_depth = 16;
  image.values.resize(image.pixel_count());
  image.transparent.assign(image.pixel_count(), 0);
  for (int y = 0; y < g.rows; ++y) {
    for (int x = 0; x < g.cols; ++x) {
      image.values[static_cast<std::size_t>(y) * g.cols + x] =
          scale.Gray(layer.values[g.Linear({x, g.rows - 1 - y})]);
    }
  }
  return image;
}

LayerExporter::LayerExporter(std::string dir, LayerFileFormat format, const GridGeometry& geometry,
                             std::string map_name)
    : dir_(std::move(dir)), format_(format), geometry_(geometry), map_name_(std::move(map_name)) {
  std::error_code ec;
  // The folders that do not exist yet, outermost first, to remove again if the export fails.
  for (std::filesystem::path p = std::filesystem::absolute(dir_, ec).lexically_normal();
       !p.empty() && !std::filesystem::exists(p, ec) && p != p.parent_path(); p = p.parent_path()) {
    created_.insert(created_.begin(), p);
  }
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_)) {
    throw InputError("the export folder '" + dir_ + "' cannot be created (" +
                     (ec ? ec.message() : std::string("it exists and is not a folder")) + ")");
  }
}

void LayerExporter::Stage(const std::string& path, const std::string& bytes) {
  batch_.Add({path, [&](std::ostream& out) {
                out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
              }});
}

LayerExporter::~LayerExporter() {
  if (finished_) return;
  // The batch's temporary files go first (its destructor runs after this body), so the folders
  // are emptied by hand: only those this exporter created, and only when empty.
  batch_.Discard();
  std::error_code ec;
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) std::filesystem::remove(*it, ec);
}

void LayerExporter::Write(const MapLayer& layer) {
  FOOTHOLD_CHECK(layer.geometry.cols == geometry_.cols && layer.geometry.rows == geometry_.rows,
                 "layer " << layer.name << " on another grid");
  const LayerGrayScale scale = GrayScaleOf(layer);
  nlohmann::ordered_json entry = {{"name", layer.name},
                                  {"unit", layer.unit},
                                  {"meaning", layer.meaning},
                                  {"min", OptionalNumber(scale.min)},
                                  {"max", OptionalNumber(scale.max)}};
  if (format_ != LayerFileFormat::kPng) {
    const std::string file = layer.name + ".npy";
    Stage(dir_ + "/" + file, EncodeNpy(layer));
    files_.push_back(dir_ + "/" + file);
    entry["npy"] = file;
  }
  if (format_ != LayerFileFormat::kNpy) {
    const std::string file = layer.name + ".png";
    Stage(dir_ + "/" + file, EncodeGrayPng16(LayerToGray16(layer, scale)));
    files_.push_back(dir_ + "/" + file);
    entry["png"] = file;
    entry["png_step"] = scale.step;
    if (layer.name == "elevation" && scale.step > 0.0) {
      // `foothold map elevation.png --height-range` with these gives grey g the height
      // min + (g - 1) step again (ElevationMapFromImage: z = ZMIN + g / 65535 (ZMAX - ZMIN)).
      entry["png_height_range"] = {*scale.min - scale.step, *scale.max};
    }
  }
  entries_.push_back(std::move(entry));
}

std::string LayerExporter::Finish() {
  nlohmann::ordered_json index = {
      {"map", map_name_},
      {"cols", geometry_.cols},
      {"rows", geometry_.rows},
      {"origin", {geometry_.origin.x(), geometry_.origin.y()}},
      {"resolution", geometry_.resolution_m},
      {"npy_indexing",
       "array[j, i], shape (rows, cols): row j along y (j = 0 the smallest y), column i along x; "
       "cell (i, j) is centred at (x0 + (i + 0.5) res, y0 + (j + 0.5) res)"},
      {"png_indexing", "pixel row 0 is j = rows - 1 (the largest y), pixel column is i"},
      {"png_decoding",
       "16-bit grey g: 0 is NaN (undefined), g >= 1 is min + (g - 1) * png_step, png_step = "
       "(max - min) / 65534"},
      {"layers", entries_}};
  const std::string path = dir_ + "/layers.json";
  Stage(path, index.dump(2) + "\n");
  files_.push_back(path);
  batch_.Commit();
  finished_ = true;
  return path;
}

}  // namespace foothold
