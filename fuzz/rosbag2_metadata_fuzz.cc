// libFuzzer entry point for the rosbag2 metadata reader (ParseRosbag2Metadata, the metadata.yaml of
// a rosbag2 folder). What parses must have a storage of sqlite3 or mcap and at least one file. A
// rejected input throws InputError (expected).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "foothold/base/error.h"
#include "foothold/io/recording/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const foothold::Rosbag2Metadata m = foothold::ParseRosbag2Metadata(bytes, "metadata.yaml");
    if ((m.storage != "sqlite3" && m.storage != "mcap") || m.files.empty()) std::abort();
  } catch (const foothold::InputError&) {
  }
  return 0;
}
