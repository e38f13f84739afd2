#pragma once
/// @file
/// The two message types foothold decodes from a recording (docs/ROS.md), in ROS 1's
/// serialisation or in CDR (ROS 2, either endianness, from its 4-byte encapsulation header):
/// sensor_msgs/PointCloud2 and the transforms of tf2_msgs/TFMessage (and ROS 1's tf/tfMessage,
/// which has the same layout).

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "foothold/io/recording/recording.h"

namespace foothold {

/// A frame id as TF compares it: without a leading '/' ("/base" and "base" are one frame).
std::string NormalizeFrameId(std::string_view frame_id);

/// The x, y, z of a PointCloud2.
struct CloudMessage {
  std::string frame_id;      ///< As in the message (NormalizeFrameId to compare it).
  std::int64_t stamp_ns{0};  ///< The header's stamp [ns since the epoch].
  std::uint32_t width{0}, height{0};
  bool is_dense{false};
  std::vector<Eigen::Vector3d> points;  ///< The finite points, in row-major order.
  std::size_t nonfinite{0};  ///< Points with a NaN or infinite x, y or z: counted, not kept.
  std::size_t points_total() const { return points.size() + nonfinite; }
};

/// Decodes a sensor_msgs/PointCloud2: fields x, y and z by name, each FLOAT32 (7) or FLOAT64 (8),
/// at any offsets within point_step, either is_bigendian, rows row_step apart.
/// @throws InputError "<where>: ..." when the message is cut short or has bytes left over, a
///   field x, y or z is missing, of another datatype or ends beyond point_step, point_step is 0
///   for a non-empty cloud, row_step is below width * point_step, the data holds fewer bytes than
///   height * row_step, or a finite coordinate lies beyond kMaxPointCoordinateM.
CloudMessage DecodePointCloud2(std::string_view data, MessageEncoding encoding,
                               const std::string& where);

/// One transform of a TF message: the pose of `child` in `parent`.
struct StampedTransform {
  std::string parent, child;  ///< Normalised (NormalizeFrameId).
  std::int64_t stamp_ns{0};
  Eigen::Isometry3d parent_from_child{Eigen::Isometry3d::Identity()};
};

/// Decodes a tf2_msgs/TFMessage (or tf/tfMessage): every geometry_msgs/TransformStamped.
/// @throws InputError "<where>: ..." when cut short or with bytes left over, a frame id is empty,
///   a transform is its own parent, a translation or rotation is not finite, or a rotation's
///   quaternion is not of unit length (within 1e-3; it is normalised).
std::vector<StampedTransform> DecodeTfMessage(std::string_view data, MessageEncoding encoding,
                                              const std::string& where);

}  // namespace foothold
