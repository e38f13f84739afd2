#include "lzf.h"

#include <cstring>

namespace foothold::internal {

// Stream format (liblzf lzf_d.c): a control byte c; c < 32 starts a literal run of c + 1
// bytes; otherwise the top 3 bits give a match length L (7 means "add the next byte") and a
// back reference of ((c & 0x1f) << 8 | next byte) + 1 bytes; the match copies L + 2 bytes.
std::optional<std::size_t> LzfDecompress(std::span<const unsigned char> input,
                                         std::span<unsigned char> output) {
  const unsigned char* in = input.data();
  const unsigned char* const in_end = in + input.size();
  unsigned char* const out_begin = output.data();
  unsigned char* out = out_begin;
  unsigned char* const out_end = out_begin + output.size();
  while (in < in_end) {
    const unsigned int control = *in++;
    if (control < (1u << 5)) {
      const std::size_t length = control + 1;
      if (static_cast<std::size_t>(in_end - in) < length) return std::nullopt;
      if (static_cast<std::size_t>(out_end - out) < length) return std::nullopt;
      std::memcpy(out, in, length);
      in += length;
      out += length;
    } else {
      std::size_t length = control >> 5;
      if (length == 7) {
        if (in >= in_end) return std::nullopt;
        length += *in++;
      }
      if (in >= in_end) return std::nullopt;
      const std::size_t distance = (static_cast<std::size_t>(control & 0x1f) << 8) + *in++ + 1;
      length += 2;
      if (static_cast<std::size_t>(out - out_begin) < distance) return std::nullopt;
      if (static_cast<std::size_t>(out_end - out) < length) return std::nullopt;
      const unsigned char* ref = out - distance;
      // Byte by byte: the source may overlap the bytes being written (run-length style).
      for (std::size_t i = 0; i < length; ++i) *out++ = *ref++;
    }
  }
  return static_cast<std::size_t>(out - out_begin);
}

}  // namespace foothold::internal
