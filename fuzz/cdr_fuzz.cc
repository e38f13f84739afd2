// libFuzzer entry point for the message decoders (ros_messages.h): the first byte picks the
// message (bit 0: PointCloud2 or TFMessage) and the serialisation (bit 1: ROS 1 or CDR); the rest
// is the message. A decoded cloud's points must be finite and counted; a decoded transform must be
// finite and rigid. A rejected input throws InputError (expected).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "foothold/base/error.h"
#include "foothold/io/recording/ros_messages.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto encoding =
      (data[0] & 2) ? foothold::MessageEncoding::kCdr : foothold::MessageEncoding::kRos1;
  try {
    if (data[0] & 1) {
      for (const auto& t : foothold::DecodeTfMessage(bytes, encoding, "fuzz")) {
        const Eigen::Matrix3d R = t.parent_from_child.linear();
        if (!t.parent_from_child.matrix().allFinite()) std::abort();
        if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-9)) std::abort();
      }
    } else {
      const foothold::CloudMessage c = foothold::DecodePointCloud2(bytes, encoding, "fuzz");
      for (const auto& p : c.points) {
        if (!p.allFinite()) std::abort();
      }
      if (c.points_total() > std::size_t{c.width} * c.height) std::abort();
    }
  } catch (const foothold::InputError&) {
  }
  return 0;
}
