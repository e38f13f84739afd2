#include "foothold/io/point_cloud_io.h"

#include <cmath>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "parse_util.h"
#include "pcd_format.h"
#include "ply_format.h"
#include "text_format.h"

namespace foothold {
namespace {

using CloudFormat = PointCloudFormat;

// Read and written alike.
constexpr const char* kSupportedExtensions = ".pcd, .ply, .xyz, .txt, .csv";

// Throws InputError naming point `index` of `path` when a finite coordinate of `p` lies beyond
// kMaxPointCoordinateM (non-finite ones are dropped and counted instead).
void RequireRepresentable(const Eigen::Vector3d& p, std::size_t index, const std::string& path) {
  for (int axis = 0; axis < 3; ++axis) {
    if (!std::isfinite(p[axis]) || std::abs(p[axis]) <= kMaxPointCoordinateM) continue;
    std::string value;
    internal::AppendShortest(value, p[axis]);
    std::ostringstream out;
    out.precision(17);  // the limit as 1000000
    out << "has point " << index << " with "
        << "xyz"[axis] << " = " << value << " m, beyond the coordinate limit of +-"
        << kMaxPointCoordinateM << " m (a unit or a corrupt value?)";
    internal::ThrowCloudError(path, out.str());
  }
}

}  // namespace

PointCloudFormat PointCloudFormatFromPath(const std::string& path, const std::string& role) {
  const std::string ext = LowerExtension(path);
  if (ext == ".pcd") return CloudFormat::kPcd;
  if (ext == ".ply") return CloudFormat::kPly;
  if (ext == ".xyz" || ext == ".txt") return CloudFormat::kXyz;
  if (ext == ".csv") return CloudFormat::kCsv;
  const std::string which =
      ext.empty() ? "has no file extension" : "has the unsupported extension '" + ext + "'";
  throw InputError(role + " '" + path + "' " + which + " (supported: " + kSupportedExtensions +
                   ")");
}

CloudReadResult ReadPointCloud(const std::string& path) {
  RequireReadableFile(path, "point cloud");
  const CloudFormat format = PointCloudFormatFromPath(path, "point cloud");
  return ReadPointCloudFromBuffer(ReadWholeFile(path, "point cloud"), format, path);
}

CloudReadResult ReadPointCloudFromBuffer(std::string_view bytes, PointCloudFormat format,
                                         const std::string& path) {
  if (bytes.empty()) internal::ThrowCloudError(path, "is empty (0 bytes)");

  internal::ParsedCloud parsed;
  switch (format) {
    case CloudFormat::kPcd: parsed = internal::ParsePcd(bytes, path); break;
    case CloudFormat::kPly: parsed = internal::ParsePly(bytes, path); break;
    case CloudFormat::kXyz: parsed = internal::ParseText(bytes, path, "xyz"); break;
    case CloudFormat::kCsv: parsed = internal::ParseText(bytes, path, "csv"); break;
  }

  CloudReadResult result;
  result.format = std::move(parsed.format);
  result.points_read = parsed.points.size();
  if (result.points_read == 0) internal::ThrowCloudError(path, "holds no points");
  // Compact the finite points in place, keeping file order.
  std::vector<Eigen::Vector3d>& points = parsed.points;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    RequireRepresentable(points[i], i, path);
    if (points[i].allFinite()) points[kept++] = points[i];
  }
  result.dropped_nonfinite = points.size() - kept;
  if (kept == 0) {
    internal::ThrowCloudError(path, "has no finite points; " +
                                        std::to_string(result.dropped_nonfinite) +
                                        " NaN/infinite dropped");
  }
  points.resize(kept);
  result.cloud.points = std::move(points);
  return result;
}

void WritePointCloud(const std::string& path, const PointCloud& cloud, bool ascii) {
  const CloudFormat format = PointCloudFormatFromPath(path, "output point cloud");
  if (cloud.empty()) {
    throw InputError("output point cloud '" + path +
                     "' would hold no points; refusing to write an "
                     "empty cloud");
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    RequireRepresentable(cloud.points[i], i, path);  // what ReadPointCloud would reject
    if (!cloud.points[i].allFinite()) {
      const Eigen::Vector3d& p = cloud.points[i];
      throw InputError("output point cloud '" + path + "' would hold the non-finite point " +
                       std::to_string(i) + " (" + std::to_string(p.x()) + ", " +
                       std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")");
    }
  }
  std::string bytes;
  switch (format) {
    case CloudFormat::kPcd: bytes = internal::SerializePcd(cloud, ascii); break;
    case CloudFormat::kPly: bytes = internal::SerializePly(cloud, ascii); break;
    case CloudFormat::kXyz: bytes = internal::SerializeText(cloud, false); break;
    case CloudFormat::kCsv: bytes = internal::SerializeText(cloud, true); break;
  }
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace foothold
