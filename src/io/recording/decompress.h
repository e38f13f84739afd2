#pragma once
/// @file
/// The decompressors of recording chunks (not part of the public API): bz2 and LZ4 frames (ROS 1
/// bags), LZ4 frames and Zstandard (MCAP). Each must give exactly the size the chunk declares.

#include <cstdint>
#include <string>
#include <string_view>

namespace foothold::internal {

/// Largest uncompressed chunk foothold decompresses [bytes]: 1 GiB. rosbag writes chunks of
/// 768 KiB by default and MCAP writers 1 MiB to 4 MiB; the cap keeps a chunk that lies about its
/// size from allocating without bound before a byte is decompressed.
inline constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 30;

enum class Compression { kNone, kBz2, kLz4Frame, kZstd };

/// `compressed` decompressed with `method`; InputError "<where>: ..." when it is corrupt, or
/// decompresses to more or fewer bytes than `size`, or `size` exceeds kMaxChunkBytes.
std::string Decompress(std::string_view compressed, Compression method, std::uint64_t size,
                       const std::string& where);

}  // namespace foothold::internal
