#pragma once
/// @file
/// File helpers that keep the "no partial output" promise: output is written to a temporary
/// file beside the target and renamed into place only when writing succeeded.

#include <cstdint>
#include <functional>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>

namespace foothold {

/// Writes `path` through `writer`; on any exception or stream failure the target is left
/// untouched (no partial file) and InputError names `path`. `binary` opens in binary mode.
/// The content goes to a temporary file beside the target, renamed over it at the end; an
/// existing target keeps its permissions. When `path` is a symbolic link (or a chain of them,
/// at most 40), the file it points to is replaced and the link stays. Throws InputError, before
/// writing anything, when the target is a directory or exists and is not a regular file (a
/// device such as /dev/null, a fifo, a socket): foothold writes only regular files.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool binary = true);

/// Largest file ReadWholeFile reads [bytes]: 4 GiB. The whole file is held in memory and a
/// parser builds its result beside it (a point cloud of 4 GiB of float32 x, y, z is 3.6e8 points,
/// 8.6 GB as doubles), so this is the largest input that fits the 24 GiB machines foothold runs
/// on with room to spare; real scans are far smaller (docs/POINT_CLOUDS.md).
inline constexpr std::uint64_t kMaxReadFileBytes = std::uint64_t{4} << 30;

/// Reads a whole file into a string. The size is taken from the file system first: a file larger
/// than `max_bytes` is rejected before anything is allocated, and a read that delivers fewer (or
/// more) bytes than that size is an error, never a silently shorter result.
/// `what` names the file's role in the message, e.g. "point cloud".
/// @throws InputError naming `path` if it is missing, a directory, unreadable, larger than
///   `max_bytes` (the message gives both sizes), or read short (the message gives the byte counts).
std::string ReadWholeFile(const std::string& path, const std::string& what,
                          std::uint64_t max_bytes = kMaxReadFileBytes);

/// The reading step of ReadWholeFile: reads exactly `size` bytes from `in`, in chunks.
/// @throws InputError naming `path` (as `what`) when the stream ends before `size` bytes (the
///   message gives how many arrived) or holds more than `size` bytes (the file grew while read).
std::string ReadExactly(std::istream& in, std::uint64_t size, const std::string& path,
                        const std::string& what);

/// Throws InputError unless `path` names an existing regular, readable file.
void RequireReadableFile(const std::string& path, const std::string& what);

/// Throws UsageError when `output` and `input` name the same existing file (also through
/// symbolic or hard links: std::filesystem::equivalent), so that writing the output cannot
/// destroy the input. The message names both, by `output_option` (e.g. "-o") and `input_name`
/// (e.g. "LABELS"). An output that does not exist yet is always distinct.
void RequireDistinctPaths(const std::string& output, std::string_view output_option,
                          const std::string& input, std::string_view input_name);

/// Lower-case extension with the dot, e.g. ".pcd"; empty if none.
std::string LowerExtension(const std::string& path);

/// Refuses to overwrite an input: throws InputError naming both options when `output` already
/// exists and is the same file as `input` (std::filesystem::equivalent, so also through symbolic
/// and hard links). A missing `output` or `input` passes. `output_option` and `input_name` name
/// them in the message, e.g. "-o" and "CLOUD". Commands turn the error into a usage error (exit 2).
void RequireDistinctPaths(const std::string& output, std::string_view output_option,
                          const std::string& input, std::string_view input_name);

}  // namespace foothold
