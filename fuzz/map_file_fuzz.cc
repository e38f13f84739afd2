// libFuzzer entry point for the map file loader. LoadElevationMap reads a file, so each input is
// written to one temporary file per process (its name fixed at the first input) and loaded. A
// rejected input throws InputError (expected); anything else (another exception, a crash, a
// sanitizer report) is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "foothold/core/error.h"
#include "foothold/map/map_io.h"

namespace {

const std::string& FuzzPath() {
  static const std::string path =
      "/tmp/foothold_map_fuzz_" + std::to_string(static_cast<long>(::getpid())) + ".map";
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = FuzzPath();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  if (std::fclose(f) != 0) std::abort();
  try {
    foothold::LoadElevationMap(path);
  } catch (const foothold::InputError&) {
  }
  return 0;
}
