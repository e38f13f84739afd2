#pragma once
/// @file
/// LZF decompression (the format of liblzf, used by PCD "binary_compressed"), with every
/// read and write bounds-checked so that corrupt input cannot overrun a buffer.

#include <cstddef>
#include <optional>
#include <span>

namespace foothold::internal {

/// Decompresses the LZF stream `input` into `output`. Returns the number of bytes written,
/// or std::nullopt if the stream is corrupt (a back reference before the start of the output,
/// a run or literal past the end of the input) or would not fit into `output`.
std::optional<std::size_t> LzfDecompress(std::span<const unsigned char> input,
                                         std::span<unsigned char> output);

}  // namespace foothold::internal
