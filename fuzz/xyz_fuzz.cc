// libFuzzer entry point for the text readers: feeds each input to ReadPointCloudFromBuffer as
// XYZ (space separated) and as CSV. A rejected input throws InputError (expected); anything
// else (another exception, a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "foothold/base/error.h"
#include "foothold/io/point_cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (const auto format : {foothold::PointCloudFormat::kXyz, foothold::PointCloudFormat::kCsv}) {
    try {
      foothold::ReadPointCloudFromBuffer(bytes, format, "fuzz.xyz");
    } catch (const foothold::InputError&) {
    }
  }
  return 0;
}
