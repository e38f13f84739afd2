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
  const double limit = kMaxPointCoordinateM + g.resolution;
  const auto inside = [&](double v) { return std::abs(v) <= limit; };
  return g.resolution <= kMaxPointCoordinateM && inside(g.origin.x()) && inside(g.origin.y()) &&
         inside(g.origin.x() + g.cols * g.resolution) &&
         inside(g.origin.y() + g.rows * g.resolution);
}

void ValidateGeometry(const GridGeometry& g, double z_ref, const std::string& what) {
  std::ostringstream out;
  out.precision(17);
  if (!g.origin.allFinite()) {
    out << what << " has a non-finite origin (" << g.origin.x() << ", " << g.origin.y() << ")";
  } else if (!(g.resolution > 0.0) || !std::isfinite(g.resolution)) {
    out << what << " has resolution " << g.resolution << ", not a positive number of metres";
  } else if (!std::isfinite(z_ref)) {
    out << what << " has a non-finite reference height z_ref = " << z_ref;
  } else if (!WithinCoordinateLimit(g)) {
    out.precision(6);
    out << what << " covers x [" << g.origin.x() << ", " << g.origin.x() + g.cols * g.resolution
        << "] and y [" << g.origin.y() << ", " << g.origin.y() + g.rows * g.resolution
        << "] m at resolution " << g.resolution << " m, beyond the coordinate limit of +-1e6 m "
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
  const double half = 0.5 * g.resolution * (1.0 + kCellBoundSlack);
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
            PutF64(buf, g.resolution);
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
  const std::string what = "map file '" + path + "'";
  RequireReadableFile(path, "map file");
  std::error_code ec;
  const std::uintmax_t file_bytes = fs::file_size(path, ec);
  if (ec) throw InputError(what + " cannot be read: " + ec.message());
  if (file_bytes == 0) throw InputError(what + " is empty, not a map");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + " cannot be opened");

  unsigned char header[kHeaderBytes];
  const std::size_t header_got =
      static_cast<std::size_t>(std::min<std::uintmax_t>(file_bytes, kHeaderBytes));
  in.read(reinterpret_cast<char*>(header), static_cast<std::streamsize>(header_got));
  if (static_cast<std::size_t>(in.gcount()) != header_got) {
    throw InputError(what + " could not be read");
  }
  // The magic first, so that a file of another kind is called that rather than "truncated".
  if (header_got < sizeof(map_format::kMagic) ||
      std::memcmp(header, map_format::kMagic, sizeof(map_format::kMagic)) != 0) {
    throw InputError(what + " does not start with the FOOTHOLDMAP magic: not a foothold map");
  }
  if (header_got < kHeaderBytes) {
    throw InputError(what + " is truncated: " + std::to_string(file_bytes) +
                     " bytes, shorter than the " + std::to_string(kHeaderBytes) + "-byte header");
  }
  const std::uint32_t version = GetU32(header + 12);
  if (version != map_format::kVersion && version != map_format::kVersionFilled) {
    throw InputError(what + " has format version " + std::to_string(version) +
                     "; this program reads versions 1 and 2");
  }
  const bool has_filled = version == map_format::kVersionFilled;
  const std::size_t header_bytes = has_filled ? map_format::kHeaderBytesFilled : kHeaderBytes;
  const std::size_t bytes_per_cell = has_filled ? map_format::kBytesPerCellFilled : kBytesPerCell;
  double fill_width = 0.0;
  if (has_filled) {
    unsigned char width[8];
    in.read(reinterpret_cast<char*>(width), 8);
    if (in.gcount() != 8) {
      throw InputError(what + " is truncated: " + std::to_string(file_bytes) +
                       " bytes, shorter than the " + std::to_string(header_bytes) +
                       "-byte header of version 2");
    }
    fill_width = GetF64(width);
    if (!std::isfinite(fill_width) || !(fill_width > 0.0)) {
      std::ostringstream out;
      out << what << " has a hole-filling width of " << fill_width << " m, not a positive number";
      throw InputError(out.str());
    }
  }
  const std::uint32_t cols = GetU32(header + 16);
  const std::uint32_t rows = GetU32(header + 20);
  GridGeometry g;
  g.origin = {GetF64(header + 24), GetF64(header + 32)};
  g.resolution = GetF64(header + 40);
  const double z_ref = GetF64(header + 48);
  const std::uint64_t cell_count = GetU64(header + 56);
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
  g.cols = static_cast<int>(cols);
  g.rows = static_cast<int>(rows);
  ValidateGeometry(g, z_ref, what);

  ElevationMap map(g, z_ref);
  std::vector<CellMoments>& cells = map.mutable_moments();
  const std::size_t n = static_cast<std::size_t>(product);
  // The three arrays in file order, read in chunks straight into the map (no second copy of the
  // grid): the moments and counts first, then the elevations checked against them.
  const auto read_array = [&](std::uint64_t offset, std::size_t bytes_per_cell, const auto& take) {
    constexpr std::size_t kChunkCells = 1 << 16;
    std::vector<unsigned char> chunk(kChunkCells * bytes_per_cell);
    in.seekg(static_cast<std::streamoff>(offset));
    for (std::size_t k0 = 0; k0 < n; k0 += kChunkCells) {
      const std::size_t count = std::min(kChunkCells, n - k0);
      in.read(reinterpret_cast<char*>(chunk.data()),
              static_cast<std::streamsize>(count * bytes_per_cell));
      if (static_cast<std::size_t>(in.gcount()) != count * bytes_per_cell) {
        throw InputError(what + " could not be read completely: it ended before byte " +
                         std::to_string(offset + (k0 + count) * bytes_per_cell) + " of its " +
                         std::to_string(file_bytes));
      }
      for (std::size_t q = 0; q < count; ++q) take(k0 + q, chunk.data() + q * bytes_per_cell);
    }
  };
  // Version 2 puts the filled layer after the elevations, so its later arrays move by 8 N.
  const std::uint64_t moments_at = header_bytes + (has_filled ? 16 : 8) * product;
  read_array(moments_at, 8 * kMomentCount, [&](std::size_t k, const unsigned char* p) {
    double a[kMomentCount];
    for (int q = 0; q < kMomentCount; ++q) a[q] = GetF64(p + 8 * q);
    ArrayToMoments(a, cells[k]);
  });
  read_array(moments_at + 72 * product, 4,
             [&](std::size_t k, const unsigned char* p) { cells[k].count = GetU32(p); });
  read_array(header_bytes, 8, [&](std::size_t k, const unsigned char* p) {
    const double stored = GetF64(p);
    ValidateCell(g, k, cells[k], z_ref, &stored, what);
  });
  if (has_filled) {
    std::vector<double> filled(n);
    read_array(header_bytes + 8 * product, 8, [&](std::size_t k, const unsigned char* p) {
      const double z = GetF64(p);
      if (!std::isnan(z) && (cells[k].count > 0 || !std::isfinite(z))) {
        std::ostringstream out;
        out.precision(17);
        out << what << " is corrupt: " << CellName(g, k) << " has a filled height of " << z << " m"
            << (cells[k].count > 0 ? " but is measured" : "");
        throw InputError(out.str());
      }
      filled[k] = z;
    });
    map.SetFilledLayer(std::move(filled), fill_width);
  }
  return map;
}

}  // namespace foothold
