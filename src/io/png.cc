#include "foothold/io/png.h"

#include <cstdint>
#include <limits>
#include <sstream>
#include <utility>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "png_reader.h"

namespace foothold {

namespace {

// A file of 2 GiB or more is refused unread: far above any PNG within the pixel limit (2^26 px of
// 16-bit RGBA stored uncompressed is 0.5 GiB).
void RequireDecodableSize(std::string_view bytes, const std::string& what) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw InputError(what + ": " + std::to_string(bytes.size()) +
                     " bytes is too large to decode as a PNG.");
  }
}

}  // namespace

Rgb8Pixels DecodeRgb8Png(std::string_view bytes, const std::string& what) {
  RequireDecodableSize(bytes, what);
  internal::DecodedRgb8 decoded = internal::DecodePngRgb8(bytes, kMaxPngSide, kMaxPngPixels);
  if (decoded.rgb.empty()) {
    throw InputError(what + " is not a PNG image that can be read (" + decoded.error + ").");
  }
  return Rgb8Pixels{decoded.width, decoded.height, std::move(decoded.rgb)};
}

GrayImage DecodeGrayPng(std::string_view bytes, const std::string& what) {
  RequireDecodableSize(bytes, what);
  internal::DecodedRgba16 decoded = internal::DecodePngRgba16(bytes, kMaxPngSide, kMaxPngPixels);
  if (decoded.rgba.empty()) {
    throw InputError(what + " is not a PNG image that can be read (" + decoded.error + ").");
  }
  GrayImage image;
  image.width = decoded.width;
  image.height = decoded.height;
  image.bit_depth = decoded.bit_depth;
  image.values.resize(image.pixel_count());
  image.transparent.resize(image.pixel_count());
  for (std::size_t k = 0; k < image.pixel_count(); ++k) {
    const std::uint16_t* p = decoded.rgba.data() + 4 * k;
    if (p[0] != p[1] || p[0] != p[2]) {
      std::ostringstream out;
      out << what << " is not greyscale: pixel (x " << k % image.width << ", y " << k / image.width
          << ") has R, G, B = " << p[0] << ", " << p[1] << ", " << p[2]
          << ", and an elevation image needs R = G = B in every pixel.";
      throw InputError(out.str());
    }
    image.values[k] = p[0];
    image.transparent[k] = p[3] == 0 ? 1 : 0;
  }
  return image;
}

GrayImage LoadGrayPng(const std::string& path) {
  return DecodeGrayPng(ReadWholeFile(path, "PNG image"), "PNG image '" + path + "'");
}

}  // namespace foothold
