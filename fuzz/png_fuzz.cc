// libFuzzer entry point for the PNG readers (Image::DecodePng behind Image::LoadPng, and
// DecodeGrayPng behind LoadGrayPng, the elevation images of `foothold map IMAGE.png`): feeds each
// input to both, once as it is and once with every chunk's CRC recomputed, so that mutations also
// get past the CRC check into the decoder and the palette check. A rejected input throws
// InputError (expected); anything else (another exception, a crash, a sanitizer report, an
// allocation above the fuzzer's memory limit) is a bug.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "foothold/base/error.h"
#include "foothold/output/image.h"

namespace {

void Decode(std::string_view bytes) {
  try {
    foothold::Image::DecodePng(bytes, "fuzz.png");
  } catch (const foothold::InputError&) {
  }
  try {
    foothold::DecodeGrayPng(bytes, "fuzz.png");
  } catch (const foothold::InputError&) {
  }
}

// `bytes` with the CRC of every chunk that lies within them set to the CRC of its type and data.
std::string WithCrcsFixed(std::string_view bytes) {
  std::string out(bytes);
  auto* p = reinterpret_cast<unsigned char*>(out.data());
  for (std::size_t at = 8; at + 12 <= out.size();) {
    const std::size_t length = (std::size_t{p[at]} << 24) | (std::size_t{p[at + 1]} << 16) |
                               (std::size_t{p[at + 2]} << 8) | std::size_t{p[at + 3]};
    if (length > out.size() - at - 12) break;
    const auto crc = static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), p + at + 4, static_cast<uInt>(length + 4)));
    for (int k = 0; k < 4; ++k)
      p[at + 8 + length + k] = static_cast<unsigned char>(crc >> (24 - 8 * k));
    at += 12 + length;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  Decode(bytes);
  const std::string fixed = WithCrcsFixed(bytes);
  if (fixed != bytes) Decode(fixed);
  return 0;
}
