#include "foothold/perception/map_io.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/io/point_cloud.h"

namespace foothold {

namespace {

namespace fs = std::filesystem;
using map_format::kBytesPerCell;
using map_format::kHeaderBytes;

// Local coordinates and their squares may exceed half a cell by the index epsilon of
// docs/MAP_FORMAT.md, "The grid" (1e-9 cell) and by rounding; this relative slack covers both with
// room to spare.
constexpr double kCellBoundSlack = 1e-6;

// --- little-endian encoding, independent of the host's byte order --------------------------

void PutU32(std::string& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xFFu));
}
void PutU64(std::string& out, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xFFu));
}
void PutF64(std::string& out, double v) {
  PutU64(out, std::bit_cast<std::uint64_t>(v));
}

std::uint32_t GetU32(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int b = 3; b >= 0; --b) v = (v << 8) | p[b];
  return v;
}
std::uint64_t GetU64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int b = 7; b >= 0; --b) v = (v << 8) | p[b];
  return v;
}
double GetF64(const unsigned char* p) {
  return std::bit_cast<double>(GetU64(p));
}

// The nine moments in file order.
constexpr int kMomentCount = 9;
void MomentsToArray(const CellMoments& m, double (&a)[kMomentCount]) {
  a[0] = m.sx;
  a[1] = m.sy;
  a[2] = m.sz;
  a[3] = m.sxx;
  a[4] = m.sxy;
  a[5] = m.sxz;
  a[6] = m.syy;
  a[7] = m.syz;
  a[8] = m.szz;
}
void ArrayToMoments(const double (&a)[kMomentCount], CellMoments& m) {
  m.sx = a[0];
  m.sy = a[1];
  m.sz = a[2];
  m.sxx = a[3];
  m.sxy = a[4];
  m.sxz = a[5];
  m.syy = a[6];
  m.syz = a[7];
  m.szz = a[8];
}

// The elevation the file stores for a cell: G(i, j) of Eq. 10, or NaN when the cell is invalid.
// The same expression as ElevationMap::elevation, so the loader can demand bitwise equality.
double StoredElevation(const CellMoments& m, double z_ref) {
  if (m.count == 0) return std::numeric_limits<double>::quiet_NaN();
  return z_ref + m.sz / m.count;
}

std::string CellName(const GridGeometry& g, std::size_t k) {
  std::ostringstream out;
  out << "cell (" << k % static_cast<std::size_t>(g.cols) << ", "
      << k / static_cast<std::size_t>(g.cols) << ")";
  return out.str();
}

// Throws InputError (prefixed with `what`) when the geometry or a cell is not what a map built
// by ElevationMap::AddPoint can hold. `stored_elevation` (may be null) is checked against the
// moments.
// A map's cells lie where points may (kMaxPointCoordinateM), give or take a cell: a header's
// origin of 1e300 m would overflow every figure's and sampler's arithmetic.
bool WithinCoordinateLimit(const GridGeometry& g) {
  const double limit = kMaxPointCoordinateM + g.resolution_m;
  const auto inside = [&](double v) { return std::abs(v) <= limit; };
  return g.resolution_m <= kMaxPointCoordinateM && inside(g.origin.x()) && inside(g.origin.y()) &&
         inside(g.origin.x() + g.cols * g.resolution_m) &&
         inside(g.origin.y() + g.rows * g.resolution_m);
}

void ValidateGeometry(const GridGeometry& g, double z_ref, const std::string& what) {
  std::ostringstream out;
  out.precision(17);
  if (!g.origin.allFinite()) {
    out << what << " has a non-finite origin (" << g.origin.x() << ", " << g.origin.y() << ")";
  } else if (!(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m)) {
    out << what << " has resolution " << g.resolution_m << ", not a positive number of metres";
  } else if (!std::isfinite(z_ref)) {
    out << what << " has a non-finite reference height z_ref = " << z_ref;
  } else if (!WithinCoordinateLimit(g)) {
    out.precision(6);
    out << what << " covers x [" << g.origin.x() << ", " << g.origin.x() + g.cols * g.resolution_m
        << "] and y [" << g.origin.y() << ", " << g.origin.y() + g.rows * g.resolution_m
        << "] m at resolution " << g.resolution_m << " m, beyond the coordinate limit of +-1e6 m "
        << "(kMaxPointCoordinateM) plus one cell";
  } else if (!(std::abs(z_ref) <= kMaxPointCoordinateM)) {
    out << what << " has a reference height z_ref = " << z_ref
        << " beyond the coordinate limit of +-1e6 m (kMaxPointCoordinateM)";
  } else {
    return;
  }
  throw InputError(out.str());
}

void ValidateCell(const GridGeometry& g, std::size_t k, const CellMoments& m, double z_ref,
                  const double* stored_elevation, const std::string& what) {
  double a[kMomentCount];
  MomentsToArray(m, a);
  auto fail = [&](const std::string& problem) {
    throw InputError(what + " is corrupt: " + CellName(g, k) + " " + problem);
  };
  if (m.count == 0) {
    for (double v : a) {
      if (v != 0.0) fail("has no points but non-zero moments");
    }
    if (stored_elevation && !std::isnan(*stored_elevation)) {
      fail("has no points but an elevation of " + std::to_string(*stored_elevation) + " m");
    }
    return;
  }
  for (double v : a) {
    if (!std::isfinite(v)) fail("has a non-finite moment");
  }
  const double n = m.count;
  const double half = 0.5 * g.resolution_m * (1.0 + kCellBoundSlack);
  if (std::abs(m.sx) > n * half || std::abs(m.sy) > n * half || m.sxx < 0.0 || m.syy < 0.0 ||
      m.szz < 0.0 || m.sxx > n * half * half || m.syy > n * half * half) {
    fail("has point moments that do not fit inside the cell (" + std::to_string(m.count) +
         " points)");
  }
  if (stored_elevation) {
    const double expected = StoredElevation(m, z_ref);
    if (!(*stored_elevation == expected)) {
      std::ostringstream out;
      out.precision(17);
      out << "stores elevation " << *stored_elevation << " m but its " << m.count << " points give "
          << expected << " m";
      fail(out.str());
    }
  }
}

// --- loading ---------------------------------------------------------------------------------

// A map file open for reading, its size [bytes] and its name in messages.
struct MapFile {
  std::ifstream in;
  std::uintmax_t bytes{0};
  std::string what;
};

// What a map file's header says (docs/MAP_FORMAT.md), checked against the file's size.
struct MapHeader {
  GridGeometry geometry;
  double z_ref{0.0};            // reference height [m]
  bool has_filled{false};       // version 2: a filled layer follows the elevations
  double fill_width_m{0.0};     // version 2's hole-filling width [m]
  std::size_t header_bytes{0};  // the header's size [bytes]
  std::uint64_t cell_count{0};  // cols x rows
};

// Opens the map file at `path`; InputError when it cannot be read or is empty.
MapFile OpenMapFile(const std::string& path) {
  MapFile file;
  file.what = "map file '" + path + "'";
  RequireReadableFile(path, "map file");
  std::error_code ec;
  file.bytes = fs::file_size(path, ec);
  if (ec) throw InputError(file.what + " cannot be read: " + ec.message());
  if (file.bytes == 0) throw InputError(file.what + " is empty, not a map");
  file.in.open(path, std::ios::binary);
  if (!file.in) throw InputError(file.what + " cannot be opened");
  return file;
}

// Reads the kHeaderBytes of the version 1 header into `header`; InputError for a file of
// another kind or shorter than that.
void ReadFixedHeader(MapFile& file, unsigned char (&header)[kHeaderBytes]) {
  const std::size_t header_got =
      static_cast<std::size_t>(std::min<std::uintmax_t>(file.bytes, kHeaderBytes));
  file.in.read(reinterpret_cast<char*>(header), static_cast<std::streamsize>(header_got));
  if (static_cast<std::size_t>(file.in.gcount()) != header_got) {
    throw InputError(file.what + " could not be read");
  }
  // The magic first, so that a file of another kind is called that rather than "truncated".
  if (header_got < sizeof(map_format::kMagic) ||
      std::memcmp(header, map_format::kMagic, sizeof(map_format::kMagic)) != 0) {
    throw InputError(file.what + " does not start with the FOOTHOLDMAP magic: not a foothold map");
  }
  if (header_got < kHeaderBytes) {
    throw InputError(file.what + " is truncated: " + std::to_string(file.bytes) +
                     " bytes, shorter than the " + std::to_string(kHeaderBytes) + "-byte header");
  }
}

// Reads version 2's hole-filling width [m], which follows the fixed header; InputError when
// missing or not positive.
double ReadFillWidthM(MapFile& file, std::size_t header_bytes) {
  unsigned char width[8];
  file.in.read(reinterpret_cast<char*>(width), 8);
  if (file.in.gcount() != 8) {
    throw InputError(file.what + " is truncated: " + std::to_string(file.bytes) +
                     " bytes, shorter than the " + std::to_string(header_bytes) +
                     "-byte header of version 2");
  }
  const double fill_width = GetF64(width);
  if (!std::isfinite(fill_width) || !(fill_width > 0.0)) {
    std::ostringstream out;
    out << file.what << " has a hole-filling width of " << fill_width
        << " m, not a positive number";
    throw InputError(out.str());
  }
  return fill_width;
}

// InputError unless the header's grid of cols x rows = cell_count cells is within the limits
// and the file has exactly the bytes of such a map.
void CheckGridSize(const MapFile& file, std::uint32_t cols, std::uint32_t rows,
                   std::uint64_t cell_count, std::size_t header_bytes, std::size_t bytes_per_cell) {
  const std::string& what = file.what;
  const std::uintmax_t file_bytes = file.bytes;
  if (cols == 0 || rows == 0 ||
      cols > static_cast<std::uint32_t>(std::numeric_limits<int>::max()) ||
      rows > static_cast<std::uint32_t>(std::numeric_limits<int>::max())) {
    throw InputError(what + " has an invalid grid size of " + std::to_string(cols) + " x " +
                     std::to_string(rows) + " cells");
  }
  const std::uint64_t product = static_cast<std::uint64_t>(cols) * rows;
  if (cell_count != product) {
    throw InputError(what + " is corrupt: its header gives " + std::to_string(cols) + " x " +
                     std::to_string(rows) + " cells but a cell count of " +
                     std::to_string(cell_count));
  }
  if (product > map_format::kMaxCells) {
    throw InputError(
        what + " declares a grid of " + std::to_string(cols) + " x " + std::to_string(rows) +
        " = " + std::to_string(product) + " cells in its header, more than the limit of " +
        std::to_string(map_format::kMaxCells) + " cells (" + std::to_string(kMaxMapBytes) +
        " bytes with the features; a corrupt header, or a map "
        "too large to load; its file has " +
        std::to_string(file_bytes) + " bytes)");
  }
  const std::uint64_t expected_bytes = header_bytes + bytes_per_cell * product;
  if (file_bytes != expected_bytes) {
    throw InputError(
        what + (file_bytes < expected_bytes ? " is truncated" : " has trailing bytes") + ": a " +
        std::to_string(cols) + " x " + std::to_string(rows) + " map takes " +
        std::to_string(expected_bytes) + " bytes but the file has " + std::to_string(file_bytes));
  }
}

// Reads and checks the header of the map file (any version), leaving the stream after it.
MapHeader ReadMapHeader(MapFile& file) {
  unsigned char header[kHeaderBytes];
  ReadFixedHeader(file, header);
  const std::uint32_t version = GetU32(header + 12);
  if (version != map_format::kVersion && version != map_format::kVersionFilled) {
    throw InputError(file.what + " has format version " + std::to_string(version) +
                     "; this program reads versions 1 and 2");
  }
  MapHeader h;
  h.has_filled = version == map_format::kVersionFilled;
  h.header_bytes = h.has_filled ? map_format::kHeaderBytesFilled : kHeaderBytes;
  const std::size_t bytes_per_cell = h.has_filled ? map_format::kBytesPerCellFilled : kBytesPerCell;
  if (h.has_filled) h.fill_width_m = ReadFillWidthM(file, h.header_bytes);
  const std::uint32_t cols = GetU32(header + 16);
  const std::uint32_t rows = GetU32(header + 20);
  h.geometry.origin = {GetF64(header + 24), GetF64(header + 32)};
  h.geometry.resolution_m = GetF64(header + 40);
  h.z_ref = GetF64(header + 48);
  h.cell_count = GetU64(header + 56);
  CheckGridSize(file, cols, rows, h.cell_count, h.header_bytes, bytes_per_cell);
  h.geometry.cols = static_cast<int>(cols);
  h.geometry.rows = static_cast<int>(rows);
  ValidateGeometry(h.geometry, h.z_ref, file.what);
  return h;
}

// Reads the array of `cell_count` entries of bytes_per_cell bytes at byte `offset`, in chunks,
// calling take(cell index, entry) for each; InputError when the file ends before it.
template <typename Take>
void ReadArray(MapFile& file, std::uint64_t offset, std::size_t cell_count,
               std::size_t bytes_per_cell, const Take& take) {
  constexpr std::size_t kChunkCells = 1 << 16;
  const std::size_t n = cell_count;
  std::vector<unsigned char> chunk(kChunkCells * bytes_per_cell);
  file.in.seekg(static_cast<std::streamoff>(offset));
  for (std::size_t k0 = 0; k0 < n; k0 += kChunkCells) {
    const std::size_t count = std::min(kChunkCells, n - k0);
    file.in.read(reinterpret_cast<char*>(chunk.data()),
                 static_cast<std::streamsize>(count * bytes_per_cell));
    if (static_cast<std::size_t>(file.in.gcount()) != count * bytes_per_cell) {
      throw InputError(file.what + " could not be read completely: it ended before byte " +
                       std::to_string(offset + (k0 + count) * bytes_per_cell) + " of its " +
                       std::to_string(file.bytes));
    }
    for (std::size_t q = 0; q < count; ++q) take(k0 + q, chunk.data() + q * bytes_per_cell);
  }
}

// Byte offset of the moments array; version 2 puts the filled layer after the elevations, so its
// later arrays move by 8 N.
std::uint64_t MomentsOffset(const MapHeader& h) {
  return h.header_bytes + (h.has_filled ? 16 : 8) * h.cell_count;
}

// Reads the nine moments and the point count of every cell into `cells`.
void ReadMomentsAndCounts(MapFile& file, const MapHeader& h, std::vector<CellMoments>& cells) {
  const std::uint64_t product = h.cell_count;
  const std::size_t n = static_cast<std::size_t>(product);
  const std::uint64_t moments_at = MomentsOffset(h);
  ReadArray(file, moments_at, n, 8 * kMomentCount, [&](std::size_t k, const unsigned char* p) {
    double a[kMomentCount];
    for (int q = 0; q < kMomentCount; ++q) a[q] = GetF64(p + 8 * q);
    ArrayToMoments(a, cells[k]);
  });
  ReadArray(file, moments_at + 72 * product, n, 4,
            [&](std::size_t k, const unsigned char* p) { cells[k].count = GetU32(p); });
}

// Reads the stored elevations and checks every cell's moments and elevation (ValidateCell).
void CheckStoredElevations(MapFile& file, const MapHeader& h,
                           const std::vector<CellMoments>& cells) {
  ReadArray(file, h.header_bytes, static_cast<std::size_t>(h.cell_count), 8,
            [&](std::size_t k, const unsigned char* p) {
              const double stored = GetF64(p);
              ValidateCell(h.geometry, k, cells[k], h.z_ref, &stored, file.what);
            });
}

// Reads version 2's filled layer [m]: NaN or a finite height, only for unmeasured cells.
std::vector<double> ReadFilledLayer(MapFile& file, const MapHeader& h,
                                    const std::vector<CellMoments>& cells) {
  const std::uint64_t product = h.cell_count;
  const std::size_t n = static_cast<std::size_t>(product);
  std::vector<double> filled(n);
  ReadArray(file, h.header_bytes + 8 * product, n, 8, [&](std::size_t k, const unsigned char* p) {
    const double z = GetF64(p);
    if (!std::isnan(z) && (cells[k].count > 0 || !std::isfinite(z))) {
      std::ostringstream out;
      out.precision(17);
      out << file.what << " is corrupt: " << CellName(h.geometry, k) << " has a filled height of "
          << z << " m" << (cells[k].count > 0 ? " but is measured" : "");
      throw InputError(out.str());
    }
    filled[k] = z;
  });
  return filled;
}

}  // namespace

void SaveElevationMap(const std::string& path, const ElevationMap& map) {
  WriteFileAtomically(path, ElevationMapOutput(path, map).writer);
}

OutputFile ElevationMapOutput(const std::string& path, const ElevationMap& map) {
  const std::string what = "the map to save as '" + path + "'";
  const GridGeometry& g = map.geometry();
  if (g.cols <= 0 || g.rows <= 0) {
    throw InputError(what + " has no cells (" + std::to_string(g.cols) + " x " +
                     std::to_string(g.rows) + ")");
  }
  ValidateGeometry(g, map.z_ref(), what);
  const std::vector<CellMoments>& cells = map.all_moments();
  FOOTHOLD_CHECK(cells.size() == g.cell_count(),
                 cells.size() << " cells for a " << g.cols << "x" << g.rows << " grid");
  for (std::size_t k = 0; k < cells.size(); ++k) {
    ValidateCell(g, k, cells[k], map.z_ref(), nullptr, what);
  }

  return {path, [&map](std::ostream& out) {
            const GridGeometry& g = map.geometry();
            const std::vector<CellMoments>& cells = map.all_moments();
            std::string buf;
            buf.reserve(1 << 20);
            auto flush_if_full = [&](bool force) {
              if (force || buf.size() >= (1u << 20) - 128) {
                out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
                buf.clear();
              }
            };
            const bool filled = !map.filled_layer().empty();
            buf.append(map_format::kMagic, sizeof(map_format::kMagic));
            PutU32(buf, filled ? map_format::kVersionFilled : map_format::kVersion);
            PutU32(buf, static_cast<std::uint32_t>(g.cols));
            PutU32(buf, static_cast<std::uint32_t>(g.rows));
            PutF64(buf, g.origin.x());
            PutF64(buf, g.origin.y());
            PutF64(buf, g.resolution_m);
            PutF64(buf, map.z_ref());
            PutU64(buf, static_cast<std::uint64_t>(cells.size()));
            if (filled) PutF64(buf, map.fill_holes_m());
            FOOTHOLD_CHECK(buf.size() == (filled ? map_format::kHeaderBytesFilled : kHeaderBytes),
                           "header of " << buf.size() << " bytes");
            for (const auto& m : cells) {
              PutF64(buf, StoredElevation(m, map.z_ref()));
              flush_if_full(false);
            }
            if (filled) {
              for (std::size_t k = 0; k < cells.size(); ++k) {
                PutF64(buf, cells[k].count > 0 ? std::numeric_limits<double>::quiet_NaN()
                                               : map.filled_layer()[k]);
                flush_if_full(false);
              }
            }
            for (const auto& m : cells) {
              double a[kMomentCount];
              MomentsToArray(m, a);
              for (double v : a) PutF64(buf, v);
              flush_if_full(false);
            }
            for (const auto& m : cells) {
              PutU32(buf, m.count);
              flush_if_full(false);
            }
            flush_if_full(true);
          }};
}

ElevationMap LoadElevationMap(const std::string& path) {
  MapFile file = OpenMapFile(path);
  const MapHeader header = ReadMapHeader(file);
  ElevationMap map(header.geometry, header.z_ref);
  std::vector<CellMoments>& cells = map.mutable_moments();
  // The three arrays in file order, read in chunks straight into the map (no second copy of the
  // grid): the moments and counts first, then the elevations checked against them.
  ReadMomentsAndCounts(file, header, cells);
  CheckStoredElevations(file, header, cells);
  if (header.has_filled) {
    map.SetFilledLayer(ReadFilledLayer(file, header, cells), header.fill_width_m);
  }
  return map;
}

}  // namespace foothold
