// libFuzzer entry point for the PLY reader: feeds each input to ReadPointCloudFromBuffer. A
// rejected input throws InputError (expected); anything else (another exception, a crash, a
// sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "foothold/base/error.h"
#include "foothold/io/point_cloud_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    foothold::ReadPointCloudFromBuffer(bytes, foothold::PointCloudFormat::kPly, "fuzz.ply");
  } catch (const foothold::InputError&) {
  }
  return 0;
}
