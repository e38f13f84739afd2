#pragma once
/// @file
/// Saving and loading elevation maps in the binary "FOOTHOLDMAP" format (docs/MAP_FORMAT.md): a
/// fixed 64-byte header, then the elevation grid, the cell moments and the point counts, all
/// little-endian, so that NumPy can read the grid with np.fromfile and no foothold code.

#include <cstddef>
#include <cstdint>
#include <string>

#include "foothold/base/file_util.h"
#include "foothold/perception/elevation_map.h"

namespace foothold {

/// Facts of the format (docs/MAP_FORMAT.md).
namespace map_format {
/// The first 12 bytes of every map file: "FOOTHOLDMAP" and a NUL.
inline constexpr char kMagic[12] = {'F', 'O', 'O', 'T', 'H', 'O', 'L', 'D', 'M', 'A', 'P', '\0'};
/// Version 1: the measured layer only. Written for a map without a filled layer.
inline constexpr std::uint32_t kVersion = 1;
/// Version 2: version 1 plus the hole-filling width in the header and the filled layer.
inline constexpr std::uint32_t kVersionFilled = 2;
/// Bytes before the first array: version 1.
inline constexpr std::size_t kHeaderBytes = 64;
/// Bytes before the first array: version 2 (the width, an f64, at offset 64).
inline constexpr std::size_t kHeaderBytesFilled = 72;
/// Bytes per cell, version 1: elevation (8) + nine moments (72) + count (4).
inline constexpr std::size_t kBytesPerCell = 84;
/// Bytes per cell, version 2: version 1 + the filled height (8).
inline constexpr std::size_t kBytesPerCellFilled = 92;
/// Largest number of cells accepted when loading: kMaxMapCells (24,403,223, from the 4 GiB of
/// kMaxMapBytes), as BuildElevationMap allows, so a file of at most 72 + 92 x kMaxMapCells bytes
/// (2.25 GB): every map foothold writes can be read back.
inline constexpr std::uint64_t kMaxCells = kMaxMapCells;
static_assert(kHeaderBytesFilled + kBytesPerCellFilled * kMaxCells <= kMaxReadFileBytes,
              "a map at the cell limit must fit the 4 GiB a file may have");
}  // namespace map_format

/// Writes `map` to `path` atomically (WriteFileAtomically: no partial file on failure). The file
/// holds the geometry, z_ref and every CellMoments field bit-exactly, plus the elevation G(i, j)
/// of Eq. 10 (NaN for an invalid cell) so that the grid can be read without the moments, and the
/// filled layer when the map has one (version 2; version 1 otherwise).
/// @throws InputError naming `path` when the map has no cells, its moments are not finite or
///   are inconsistent with its counts (the checks LoadElevationMap makes), or on an I/O failure.
void SaveElevationMap(const std::string& path, const ElevationMap& map);

/// SaveElevationMap's checks, then its writer, to be written beside other outputs as one
/// (WriteFilesAtomically). The writer refers to `map`, which must outlive it.
OutputFile ElevationMapOutput(const std::string& path, const ElevationMap& map);

/// Reads a map written by SaveElevationMap; the result equals the saved map field for field.
/// Everything is validated: the magic and version, the header's grid size against kMaxCells and
/// against the file length before anything is allocated (a lying header, a truncated or padded
/// file is rejected), then the body is read in chunks straight into the map, finite origin,
/// resolution > 0 and z_ref, finite moments, all-zero moments in empty cells, non-negative squares
/// and local coordinates within their cell in the others, and every stored elevation equal to the
/// one the moments give; in version 2 a finite width and filled heights that are NaN on every
/// measured cell and finite or NaN elsewhere.
/// @throws InputError (one sentence naming `path`) if the file is missing, a directory,
///   unreadable, empty, truncated, or not a valid map file.
ElevationMap LoadElevationMap(const std::string& path);

}  // namespace foothold
