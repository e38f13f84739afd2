#include "png_reader.h"

#include <png.h>
#include <zlib.h>

#include <array>
#include <csetjmp>
#include <cstdio>
#include <cstring>

namespace foothold::internal {

namespace {

constexpr std::size_t kSignatureBytes = 8;
constexpr std::size_t kChunkFrame = 12;               // length, type and CRC [bytes]
constexpr std::uint32_t kMaxPngLength = 0x7fffffffu;  // PNG: lengths and sides below 2^31
constexpr int kPaletteColorType = 3;

std::uint32_t BigEndian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

std::string Hex32(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof(text), "0x%08x", static_cast<unsigned>(v));
  return text;
}

// PNG chunk types are 4 ASCII letters; bit 5 of the first (lower case) marks an ancillary chunk.
bool IsChunkType(std::string_view type) {
  for (const char c : type) {
    if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'))) return false;
  }
  return true;
}

bool IsCritical(std::string_view type) {
  return (static_cast<unsigned char>(type[0]) & 0x20) == 0;
}

// The chunk type as text when it is 4 letters, otherwise its bytes in hex.
std::string TypeName(std::string_view type) {
  if (IsChunkType(type)) return std::string(type);
  return Hex32(BigEndian32(reinterpret_cast<const unsigned char*>(type.data())));
}

// The IHDR fields the checks and the decoder use, and the PLTE size the chunk walk finds.
struct PngHeader {
  int width{0}, height{0};
  int bit_depth{0}, color_type{0}, interlace{0};
  int palette_entries{0};
};

// The bit depths PNG allows for each colour type (0 grey, 2 RGB, 3 palette, 4 grey + alpha,
// 6 RGBA).
bool AllowedDepth(int color_type, int depth) {
  switch (color_type) {
    case 0: return depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16;
    case kPaletteColorType: return depth == 1 || depth == 2 || depth == 4 || depth == 8;
    case 2:
    case 4:
    case 6: return depth == 8 || depth == 16;
    default: return false;
  }
}

// The signature and the IHDR chunk, which must be the first, with the size limits; its CRC is
// checked with every other chunk's by CheckChunks. Returns why the bytes are refused, or "".
std::string CheckHeader(std::string_view bytes, int max_side, long long max_pixels, PngHeader& h) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < kSignatureBytes || std::memcmp(p, "\x89PNG\r\n\x1a\n", 8) != 0) {
    return "it does not start with the PNG signature";
  }
  if (bytes.size() < kSignatureBytes + 8) {
    return "the file ends at byte " + std::to_string(bytes.size()) + ", before its IHDR chunk";
  }
  const std::string_view type = bytes.substr(kSignatureBytes + 4, 4);
  if (type != "IHDR") return "the first chunk is " + TypeName(type) + ", not IHDR";
  const std::uint32_t length = BigEndian32(p + kSignatureBytes);
  if (length != 13) {
    return "the IHDR chunk at byte 8 holds " + std::to_string(length) + " bytes, not 13";
  }
  if (bytes.size() < kSignatureBytes + kChunkFrame + 13) {
    return "the file ends at byte " + std::to_string(bytes.size()) + ", inside its IHDR chunk";
  }
  const unsigned char* fields = p + kSignatureBytes + 8;
  const std::uint32_t width = BigEndian32(fields), height = BigEndian32(fields + 4);
  const std::string size = std::to_string(width) + " x " + std::to_string(height) + " px";
  if (width == 0 || height == 0 || width > kMaxPngLength || height > kMaxPngLength) {
    return "the IHDR chunk gives " + size + ", and PNG allows 1 .. 2^31 - 1 px a side";
  }
  if (width > static_cast<std::uint32_t>(max_side) ||
      height > static_cast<std::uint32_t>(max_side)) {
    return "the image is " + size + ", above " + std::to_string(max_side) + " px a side";
  }
  if (static_cast<long long>(width) * height > max_pixels) {
    return "the image is " + size + ", more than " + std::to_string(max_pixels) + " pixels";
  }
  h.width = static_cast<int>(width);
  h.height = static_cast<int>(height);
  h.bit_depth = fields[8];
  h.color_type = fields[9];
  h.interlace = fields[12];
  if (!AllowedDepth(h.color_type, h.bit_depth)) {
    return "the IHDR chunk gives colour type " + std::to_string(h.color_type) + " with bit depth " +
           std::to_string(h.bit_depth) + ", a combination PNG does not have";
  }
  if (fields[10] != 0) {
    return "the IHDR chunk gives compression method " + std::to_string(fields[10]) +
           ", and PNG has only method 0";
  }
  if (fields[11] != 0) {
    return "the IHDR chunk gives filter method " + std::to_string(fields[11]) +
           ", and PNG has only method 0";
  }
  if (h.interlace > 1) {
    return "the IHDR chunk gives interlace method " + std::to_string(h.interlace) +
           ", and PNG has only 0 (none) and 1 (Adam7)";
  }
  return "";
}

// Walks every chunk from the signature to IEND: each lies within the bytes and its CRC matches;
// IHDR comes first and once, PLTE (required for a palette image, refused for grey) and tRNS
// before the image data, the IDAT chunks are consecutive, IEND is empty and last, nothing
// follows it, and no critical chunk is unknown. Sets h.palette_entries. Returns why the bytes
// are refused, or "".
std::string CheckChunks(std::string_view bytes, PngHeader& h) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool palette = h.color_type == kPaletteColorType;
  const bool grey = h.color_type == 0 || h.color_type == 4;
  bool plte = false, trns = false, idat = false, after_idat = false;
  std::size_t at = kSignatureBytes;
  while (true) {
    if (bytes.size() - at < kChunkFrame) {
      return "the file ends at byte " + std::to_string(bytes.size()) + " before its IEND chunk";
    }
    const std::uint32_t length = BigEndian32(p + at);
    const std::string_view type = bytes.substr(at + 4, 4);
    if (!IsChunkType(type)) {
      return "the chunk at byte " + std::to_string(at) + " has the type " + TypeName(type) +
             ", which is not 4 letters";
    }
    const std::string name = "the " + std::string(type) + " chunk at byte " + std::to_string(at);
    const std::size_t left = bytes.size() - at - kChunkFrame;
    if (length > kMaxPngLength || length > left) {
      return name + " claims " + std::to_string(length) + " bytes, more than the " +
             std::to_string(left) + " bytes left";
    }
    const std::uint32_t stored = BigEndian32(p + at + 8 + length);
    const std::uint32_t computed = static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), p + at + 4, static_cast<uInt>(length) + 4));
    if (stored != computed) {
      return name + " has the CRC " + Hex32(stored) + ", but its type and data give " +
             Hex32(computed);
    }
    if (idat && type != "IDAT") after_idat = true;
    const std::string holds = " holds " + std::to_string(length) + " bytes";
    if (type == "IHDR") {
      if (at != kSignatureBytes) return name + " is a second IHDR chunk";
    } else if (type == "PLTE") {
      if (plte) return name + " is a second PLTE chunk";
      if (idat) return name + " comes after the image data (IDAT)";
      if (grey) return name + " is not allowed in a grey image";
      if (length == 0 || length % 3 != 0 || length > 256 * 3) {
        return name + holds + ", not 3 to 768 in steps of 3 (1 to 256 colours)";
      }
      h.palette_entries = static_cast<int>(length / 3);
      if (palette && h.palette_entries > (1 << h.bit_depth)) {
        return name + " has " + std::to_string(h.palette_entries) + " entries, more than a " +
               std::to_string(h.bit_depth) + "-bit image can index (" +
               std::to_string(1 << h.bit_depth) + ")";
      }
      plte = true;
    } else if (type == "tRNS") {
      if (trns) return name + " is a second tRNS chunk";
      if (idat) return name + " comes after the image data (IDAT)";
      if (h.color_type == 4 || h.color_type == 6) {
        return name + " is not allowed in an image with an alpha channel";
      }
      if (palette) {
        if (!plte) return name + " comes before the PLTE chunk";
        if (length == 0 || length > static_cast<std::uint32_t>(h.palette_entries)) {
          return name + holds + ", and a palette image's holds 1 to " +
                 std::to_string(h.palette_entries) + " (one per palette entry)";
        }
      } else if (length != (h.color_type == 0 ? 2u : 6u)) {
        return name + holds + ", and " +
               (h.color_type == 0 ? "a grey image's 2" : "an RGB image's 6");
      }
      trns = true;
    } else if (type == "IDAT") {
      if (after_idat)
        return "the IDAT chunks are not consecutive: " + name + " follows other chunks";
      if (palette && !plte) {
        return "the palette image has no PLTE chunk before its image data (" + name + ")";
      }
      idat = true;
    } else if (type == "IEND") {
      if (length != 0) return name + holds + ", and IEND holds none";
      if (!idat) return "there is no IDAT chunk (image data) before " + name;
      const std::size_t end = at + kChunkFrame;
      if (end < bytes.size()) return std::to_string(bytes.size() - end) + " bytes follow " + name;
      return "";
    } else if (IsCritical(type)) {
      return "an unknown critical chunk " + std::string(type) + " at byte " + std::to_string(at);
    }
    at += kChunkFrame + length;
  }
}

std::string CheckBeforeDecoding(std::string_view bytes, int max_side, long long max_pixels,
                                PngHeader& h) {
  std::string error = CheckHeader(bytes, max_side, max_pixels, h);
  if (error.empty()) error = CheckChunks(bytes, h);
  return error;
}

// The pixels libpng gives for a checked stream, row-major: one byte a pixel (the palette index)
// for a palette image, otherwise RGBA samples of `depth` bits (16-bit ones big-endian).
struct Pixels {
  std::vector<unsigned char> bytes{};
  bool indexed{false};
  int depth{8};
  std::array<std::uint8_t, 256 * 4> palette{};  ///< RGBA of each PLTE entry (alpha from tRNS).
  std::size_t bad_index_at{std::string::npos};  ///< The first pixel beyond the palette.
};

// What libpng reads from, and the message of the error that stopped it.
struct LibpngInput {
  std::string_view bytes{};
  std::size_t at{0};
  char message[256]{};
};

void ReadFromMemory(png_structp png, png_bytep out, png_size_t count) {
  auto* input = static_cast<LibpngInput*>(png_get_io_ptr(png));
  if (count > input->bytes.size() - input->at) png_error(png, "the file ends inside a chunk");
  std::memcpy(out, input->bytes.data() + input->at, count);
  input->at += count;
}

// libpng's error handler: keeps the message and jumps back to the setjmp in Decode.
[[noreturn]] void OnError(png_structp png, png_const_charp message) {
  auto* input = static_cast<LibpngInput*>(png_get_error_ptr(png));
  std::snprintf(input->message, sizeof(input->message), "%s", message);
  png_longjmp(png, 1);
}

void OnWarning(png_structp, png_const_charp) {}

// Decodes a stream CheckBeforeDecoding accepted into `px`; returns why libpng refused it, or "".
// Every C++ object here is made before setjmp, so libpng's error path (a longjmp back to it)
// skips no destructor; the buffers libpng fills are allocated, and zeroed, before it starts.
std::string Decode(std::string_view bytes, const PngHeader& h, Pixels& px) {
  px.indexed = h.color_type == kPaletteColorType;
  px.depth = h.bit_depth == 16 ? 16 : 8;
  const std::size_t pixel_bytes = px.indexed ? 1 : static_cast<std::size_t>(px.depth / 2);
  const std::size_t row_bytes = static_cast<std::size_t>(h.width) * pixel_bytes;
  const std::size_t pixel_count = static_cast<std::size_t>(h.width) * h.height;
  px.bytes.assign(row_bytes * static_cast<std::size_t>(h.height), 0);
  std::vector<png_bytep> rows(static_cast<std::size_t>(h.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = px.bytes.data() + y * row_bytes;
  LibpngInput input{bytes, 0, {}};

  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &input, &OnError, &OnWarning);
  if (png == nullptr) return "the PNG decoder could not start";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "the PNG decoder could not start";
  }
  if (setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_read_struct(&png, &info, nullptr);
    return std::string("the image data cannot be decoded: ") + input.message;
  }
  png_set_read_fn(png, &input, &ReadFromMemory);
  png_set_crc_action(png, PNG_CRC_ERROR_QUIT, PNG_CRC_ERROR_QUIT);
  png_set_benign_errors(png, 0);  // what libpng would only warn about is an error
  // Only IHDR, PLTE, tRNS, IDAT and IEND matter; every other chunk is skipped unread.
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
  png_read_info(png, info);

  if (px.indexed) {
    png_colorp colors = nullptr;
    int entries = 0;
    if (png_get_PLTE(png, info, &colors, &entries) == 0 || entries != h.palette_entries) {
      png_error(png, "the palette read differs from the PLTE chunk");
    }
    for (int k = 0; k < entries; ++k) {
      px.palette[4 * k] = colors[k].red;
      px.palette[4 * k + 1] = colors[k].green;
      px.palette[4 * k + 2] = colors[k].blue;
      px.palette[4 * k + 3] = 255;
    }
    png_bytep alpha = nullptr;
    int alpha_count = 0;
    png_color_16p key = nullptr;
    if (png_get_tRNS(png, info, &alpha, &alpha_count, &key) != 0 && alpha != nullptr) {
      for (int k = 0; k < alpha_count && k < entries; ++k) px.palette[4 * k + 3] = alpha[k];
    }
    if (h.bit_depth < 8) png_set_packing(png);  // one byte a pixel
  } else {
    const bool key = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
    if (h.color_type == 0 && h.bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (key) png_set_tRNS_to_alpha(png);
    if ((h.color_type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
    if ((h.color_type & PNG_COLOR_MASK_ALPHA) == 0 && !key) {
      png_set_add_alpha(png, px.depth == 16 ? 0xffff : 0xff, PNG_FILLER_AFTER);
    }
  }
  if (h.interlace != 0) png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != row_bytes) {
    png_error(png, "the decoded rows do not have the expected size");
  }
  png_read_image(png, rows.data());
  if (px.indexed) {
    for (std::size_t k = 0; k < pixel_count; ++k) {
      if (px.bytes[k] >= h.palette_entries) {
        px.bad_index_at = k;
        break;
      }
    }
  }
  if (px.bad_index_at == std::string::npos) png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return "";
}

// Checks and decodes; returns why the bytes are refused, or "".
std::string CheckAndDecode(std::string_view bytes, int max_side, long long max_pixels, PngHeader& h,
                           Pixels& px) {
  std::string error = CheckBeforeDecoding(bytes, max_side, max_pixels, h);
  if (error.empty()) error = Decode(bytes, h, px);
  if (error.empty() && px.bad_index_at != std::string::npos) {
    const std::size_t k = px.bad_index_at;
    const std::size_t w = static_cast<std::size_t>(h.width);
    error = "pixel (x " + std::to_string(k % w) + ", y " + std::to_string(k / w) +
            ") has palette index " + std::to_string(px.bytes[k]) + ", and the palette (PLTE) has " +
            std::to_string(h.palette_entries) + " entries";
  }
  return error;
}

}  // namespace

DecodedRgb8 DecodePngRgb8(std::string_view bytes, int max_side, long long max_pixels) {
  DecodedRgb8 out;
  PngHeader h;
  Pixels px;
  out.error = CheckAndDecode(bytes, max_side, max_pixels, h, px);
  if (!out.error.empty()) return out;
  out.width = h.width;
  out.height = h.height;
  const std::size_t count = static_cast<std::size_t>(h.width) * h.height;
  out.rgb.resize(count * 3);
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t c = 0; c < 3; ++c) {
      // A palette entry, an 8-bit sample, or the high byte of a 16-bit one.
      out.rgb[3 * k + c] = px.indexed      ? px.palette[4 * px.bytes[k] + c]
                           : px.depth == 8 ? px.bytes[4 * k + c]
                                           : px.bytes[8 * k + 2 * c];
    }
  }
  return out;
}

DecodedRgba16 DecodePngRgba16(std::string_view bytes, int max_side, long long max_pixels) {
  DecodedRgba16 out;
  PngHeader h;
  Pixels px;
  out.error = CheckAndDecode(bytes, max_side, max_pixels, h, px);
  if (!out.error.empty()) return out;
  out.width = h.width;
  out.height = h.height;
  out.bit_depth = px.depth;
  const std::size_t count = static_cast<std::size_t>(h.width) * h.height;
  out.rgba.resize(count * 4);
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t c = 0; c < 4; ++c) {
      std::uint16_t v = 0;
      if (px.indexed) {
        v = px.palette[4 * px.bytes[k] + c];
      } else if (px.depth == 8) {
        v = px.bytes[4 * k + c];
      } else {
        v = static_cast<std::uint16_t>((px.bytes[8 * k + 2 * c] << 8) |
                                       px.bytes[8 * k + 2 * c + 1]);
      }
      out.rgba[4 * k + c] = v;
    }
  }
  return out;
}

}  // namespace foothold::internal
