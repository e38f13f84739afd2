#include "decompress.h"

#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>

#include <memory>

#include "foothold/base/error.h"

namespace foothold::internal {
namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& problem) {
  throw InputError(where + ": " + problem);
}

std::string SizeText(std::uint64_t n) {
  return std::to_string(n) + " bytes";
}

void Bz2(std::string_view in, std::string& out, const std::string& where) {
  unsigned int produced = static_cast<unsigned int>(out.size());
  if (in.size() > 0xffffffffu) Fail(where, "holds more than 4 GiB of bz2 data");
  const int rc = BZ2_bzBuffToBuffDecompress(out.data(), &produced, const_cast<char*>(in.data()),
                                            static_cast<unsigned int>(in.size()), 0, 0);
  if (rc == BZ_OUTBUFF_FULL) {
    Fail(where, "decompresses (bz2) to more than the declared " + SizeText(out.size()));
  }
  if (rc != BZ_OK) Fail(where, "is not valid bz2 data (libbz2 error " + std::to_string(rc) + ")");
  if (produced != out.size()) {
    Fail(where, "decompresses (bz2) to " + SizeText(produced) + ", not the declared " +
                    SizeText(out.size()));
  }
}

void Lz4Frame(std::string_view in, std::string& out, const std::string& where) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    throw InternalError("LZ4F_createDecompressionContext failed");
  }
  const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(
      raw, &LZ4F_freeDecompressionContext);
  std::size_t in_pos = 0, out_pos = 0, hint = 1;
  while (true) {  // until the frame ends or a call makes no progress (input or output used up)
    std::size_t in_n = in.size() - in_pos;
    std::size_t out_n = out.size() - out_pos;
    hint = LZ4F_decompress(ctx.get(), out.data() + out_pos, &out_n, in.data() + in_pos, &in_n,
                           nullptr);
    if (LZ4F_isError(hint)) {
      Fail(where, std::string("is not a valid LZ4 frame (") + LZ4F_getErrorName(hint) + ")");
    }
    in_pos += in_n;
    out_pos += out_n;
    if (hint == 0 || (in_n == 0 && out_n == 0)) break;
  }
  if (hint != 0) {
    Fail(where, out_pos == out.size()
                    ? "decompresses (lz4) to more than the declared " + SizeText(out.size())
                    : "ends inside its LZ4 frame after " + SizeText(out_pos) + " of the declared " +
                          SizeText(out.size()));
  }
  if (out_pos != out.size()) {
    Fail(where, "decompresses (lz4) to " + SizeText(out_pos) + ", not the declared " +
                    SizeText(out.size()));
  }
  if (in_pos != in.size()) {
    Fail(where, "has " + SizeText(in.size() - in_pos) + " after the end of its LZ4 frame");
  }
}

void Zstd(std::string_view in, std::string& out, const std::string& where) {
  const std::size_t rc = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
  if (ZSTD_isError(rc)) {
    Fail(where, std::string("is not valid Zstandard data of the declared ") + SizeText(out.size()) +
                    " (" + ZSTD_getErrorName(rc) + ")");
  }
  if (rc != out.size()) {
    Fail(where,
         "decompresses (zstd) to " + SizeText(rc) + ", not the declared " + SizeText(out.size()));
  }
}

// Refuses, before allocating, a declared size the compressed bytes cannot give: an LZ4 frame
// expands at most about 255 times (a match of 255 + 4 bytes per byte of length), a Zstandard
// frame that records its content size must give exactly that.
void RequirePossibleSize(std::string_view in, Compression method, std::uint64_t size,
                         const std::string& where) {
  if (method == Compression::kLz4Frame && size > 256 * std::uint64_t{in.size()} + 1024) {
    Fail(where, "declares " + SizeText(size) + " uncompressed, more than its " +
                    SizeText(in.size()) + " of LZ4 can hold");
  }
  if (method == Compression::kZstd) {
    const unsigned long long content = ZSTD_getFrameContentSize(in.data(), in.size());
    if (content == ZSTD_CONTENTSIZE_ERROR) Fail(where, "does not start with a Zstandard frame");
    if (content != ZSTD_CONTENTSIZE_UNKNOWN && content != size) {
      Fail(where, "declares " + SizeText(size) + " uncompressed, but its Zstandard frame holds " +
                      SizeText(content));
    }
  }
}

}  // namespace

std::string Decompress(std::string_view compressed, Compression method, std::uint64_t size,
                       const std::string& where) {
  if (method == Compression::kNone) {
    if (compressed.size() != size) {
      Fail(where, "holds " + SizeText(compressed.size()) + " uncompressed, not the declared " +
                      SizeText(size));
    }
    return std::string(compressed);
  }
  if (size > kMaxChunkBytes) {
    Fail(where, "declares " + SizeText(size) + " uncompressed, above the limit of " +
                    SizeText(kMaxChunkBytes));
  }
  RequirePossibleSize(compressed, method, size, where);
  std::string out(static_cast<std::size_t>(size), '\0');
  switch (method) {
    case Compression::kBz2: Bz2(compressed, out, where); break;
    case Compression::kLz4Frame: Lz4Frame(compressed, out, where); break;
    case Compression::kZstd: Zstd(compressed, out, where); break;
    case Compression::kNone: break;
  }
  return out;
}

}  // namespace foothold::internal
