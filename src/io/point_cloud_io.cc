#include "foothold/io/point_cloud_io.h"

#include "foothold/core/error.h"
#include "foothold/core/file_util.h"
#include "parse_util.h"
#include "pcd_format.h"
#include "ply_format.h"
#include "text_format.h"

namespace foothold {
namespace {

enum class CloudFormat { kPcd, kPly, kXyz, kCsv };

// Read and written alike.
constexpr const char* kSupportedExtensions = ".pcd, .ply, .xyz, .txt, .csv";

CloudFormat FormatFromExtension(const std::string& path, const char* role) {
  const std::string ext = LowerExtension(path);
  if (ext == ".pcd") return CloudFormat::kPcd;
  if (ext == ".ply") return CloudFormat::kPly;
  if (ext == ".xyz" || ext == ".txt") return CloudFormat::kXyz;
  if (ext == ".csv") return CloudFormat::kCsv;
  const std::string which =
      ext.empty() ? "has no file extension" : "has the unsupported extension '" + ext + "'";
  throw InputError(std::string(role) + " '" + path + "' " + which +
                   " (supported: " + kSupportedExtensions + ")");
}

}  // namespace

CloudReadResult ReadPointCloud(const std::string& path) {
  RequireReadableFile(path, "point cloud");
  const CloudFormat format = FormatFromExtension(path, "point cloud");
  const std::string bytes = ReadWholeFile(path, "point cloud");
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
  const CloudFormat format = FormatFromExtension(path, "output point cloud");
  if (cloud.empty()) {
    throw InputError("output point cloud '" + path +
                     "' would hold no points; refusing to write an "
                     "empty cloud");
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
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
