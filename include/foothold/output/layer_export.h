#pragma once
/// @file
/// Map layers as files for NumPy and image viewers (`foothold export`, docs/RASTER.md): NumPy
/// .npy (format version 1.0, little-endian float64, C order, shape (rows, cols), indexed [j, i]),
/// 16-bit greyscale PNG (linear over the layer's finite range, grey 0 = NaN, row 0 the largest
/// y), and a layers.json index with the units, ranges and the grey-to-value rule.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/base/enum_names.h"
#include "foothold/base/file_util.h"
#include "foothold/io/gray_image.h"
#include "foothold/io/png.h"
#include "foothold/perception/map_layer.h"

namespace foothold {

/// Which files `foothold export` writes per layer.
enum class LayerFileFormat { kNpy, kPng, kBoth };

/// The names of the LayerFileFormat values, one per value, in the order messages list them.
inline constexpr EnumNameTable<LayerFileFormat, 3> kLayerFileFormatNames{
    {{LayerFileFormat::kNpy, "npy"},
     {LayerFileFormat::kPng, "png"},
     {LayerFileFormat::kBoth, "both"}}};

/// "npy", "png" or "both"; throws UsageError naming `option` and the value otherwise.
LayerFileFormat ParseLayerFileFormat(std::string_view text, std::string_view option);

/// Largest grey value of a layer PNG; grey 1 .. kLayerGrayMax are the layer's finite range.
inline constexpr std::uint16_t kLayerGrayMax = 65535;

/// The linear map from a layer's finite values to grey 1 .. 65535 (grey 0 is NaN):
/// value = min + (grey - 1) * step, step = (max - min) / 65534 (0 for a constant layer).
struct LayerGrayScale {
  std::optional<double> min;  ///< Smallest finite value; nullopt when no value is finite.
  std::optional<double> max;  ///< Largest finite value.
  double step{0.0};           ///< Value of one grey step [the layer's unit].
  /// The grey of `value`: 0 for NaN (or any non-finite value), else 1 + round((v - min) / step).
  std::uint16_t Gray(double value) const;
  /// The value of `gray`: NaN for 0, else min + (gray - 1) * step.
  double Value(std::uint16_t gray) const;
};

/// The finite range of `layer` and its grey step.
LayerGrayScale GrayScaleOf(const MapLayer& layer);

/// The .npy file of `layer` (version 1.0 header, '<f8', shape (rows, cols), then the values in
/// [j, i] order). Precondition (checked): values sized to the grid.
std::string EncodeNpy(const MapLayer& layer);

/// The picture of `layer` at 16 bits: pixel (x, y) is cell (x, rows - 1 - y), as
/// ElevationMapFromImage reads an image. Precondition (checked): the grid is at most 32768
/// cells a side (RequireLayerPngFits).
GrayImage LayerToGray16(const MapLayer& layer, const LayerGrayScale& scale);

/// Largest side of a layer PNG [cells]: 32768, the limit of the PNG reader (kMaxPngSide in
/// foothold/io/png.h), so that every PNG written can be read back.
inline constexpr int kMaxLayerPngSide = kMaxPngSide;

/// Throws InputError naming `what` when `geometry` has a side above kMaxLayerPngSide.
void RequireLayerPngFits(const GridGeometry& geometry, const std::string& what);

/// Writes layers into a folder, one file per layer and format, each atomically
/// (WriteFileAtomically), then the index layers.json (Finish).
class LayerExporter {
 public:
  /// Creates folder `dir` (and its parents) if missing. `map_name` is recorded in the index.
  /// @throws InputError naming `dir` when it cannot be created or is not a folder.
  LayerExporter(std::string dir, LayerFileFormat format, const GridGeometry& geometry,
                std::string map_name);
  LayerExporter(const LayerExporter&) = delete;
  LayerExporter& operator=(const LayerExporter&) = delete;
  /// An exporter destroyed before Finish (an error on the way) leaves nothing: its files are
  /// removed, and the folder too when the exporter created it.
  ~LayerExporter();

  /// Writes `layer`'s files beside their targets (OutputBatch); they are moved into place by
  /// Finish. Precondition (checked): layer on the exporter's grid.
  /// @throws InputError naming the file on a write failure.
  void Write(const MapLayer& layer);
  /// Writes DIR/layers.json for the layers written so far, then moves every file into place;
  /// returns the index's path.
  std::string Finish();
  /// The paths written so far, in order.
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::string dir_;
  LayerFileFormat format_;
  GridGeometry geometry_;
  std::string map_name_;
  std::vector<std::string> files_;
  nlohmann::ordered_json entries_ = nlohmann::ordered_json::array();  // the index's "layers"
  void Stage(const std::string& path, const std::string& bytes);

  std::vector<std::filesystem::path> created_;  // folders made by the constructor, deepest last
  bool finished_{false};
  OutputBatch batch_;
};

}  // namespace foothold
