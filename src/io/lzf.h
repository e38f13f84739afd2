#pragma once
/// @file
/// LZF decompression (the format of liblzf, used by PCD "binary_compressed"), with every
/// read and write bounds-checked so that corrupt input cannot overrun a buffer.

#include <cstddef>
#include <optional>
#include <span>

namespace foothold::internal {

/// Most bytes one byte of an LZF stream unpacks to: a back reference of 3 bytes copies at most
/// 7 + 255 + 2 = 264 bytes (liblzf lzf_d.c), so a stream of n bytes never unpacks to more than
/// 88 n. Readers check a declared size against this before allocating it.
inline constexpr std::size_t kLzfMaxExpansion = 88;

/// Decompresses the LZF stream `input` into `output`. Returns the number of bytes written,
/// or std::nullopt if the stream is corrupt (a back reference before the start of the output,
/// a run or literal past the end of the input) or would not fit into `output`.
std::optional<std::size_t> LzfDecompress(std::span<const unsigned char> input,
                                         std::span<unsigned char> output);

}  // namespace foothold::internal
