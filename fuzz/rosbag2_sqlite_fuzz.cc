// libFuzzer entry point for rosbag2's sqlite3 storage (ReadRosbag2SqliteFromBuffer, SQLite on the
// bytes in memory): every input is read with every topic kept, then each PointCloud2 and TF message
// is decoded and the clouds are looked up in the TF tree (recording_fuzz.h). A rejected input
// throws InputError (expected); anything else (another exception, a crash, a sanitizer report) is a
// bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "recording_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  foothold::RecordingReadOptions keep;
  keep.keep_all = true;
  try {
    foothold::fuzz::DecodeEverything(
        foothold::ReadRosbag2SqliteFromBuffer(bytes, "fuzz.db3", keep));
  } catch (const foothold::InputError&) {
  }
  return 0;
}
