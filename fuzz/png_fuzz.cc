// libFuzzer entry point for the PNG readers (Image::DecodePng behind Image::LoadPng, and
// DecodeGrayPng behind LoadGrayPng, the elevation images of `foothold map IMAGE.png`): feeds each
// input to both. A rejected input throws InputError (expected); anything else (another exception,
// a crash, a sanitizer report, an allocation above the fuzzer's memory limit) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "foothold/core/error.h"
#include "foothold/report/image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    foothold::Image::DecodePng(bytes, "fuzz.png");
  } catch (const foothold::InputError&) {
  }
  try {
    foothold::DecodeGrayPng(bytes, "fuzz.png");
  } catch (const foothold::InputError&) {
  }
  return 0;
}
