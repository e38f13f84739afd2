// libFuzzer target: the input as the content of a frame folder's pose list (poses.json), read by
// ParseFramePoses (the reader behind `foothold map --frames-dir`). A list read is written back
// (FramePosesToJson) and read again, and must come back the same text. Finds: a crash, an
// exception other than InputError, or a list the writer changes.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "foothold/base/error.h"
#include "foothold/io/frame_poses.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace foothold;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<FramePose> poses;
  try {
    poses = ParseFramePoses(text, "fuzz input");
  } catch (const InputError&) {
    return 0;  // a bad file, told as such
  }
  const std::string written = FramePosesToJson(poses);
  if (FramePosesToJson(ParseFramePoses(written, "written list")) != written) std::abort();
  return 0;
}
