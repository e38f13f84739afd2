#pragma once
/// @file
/// File helpers that keep the "no partial output" promise: output is written to a temporary
/// file beside the target and renamed into place only when writing succeeded.

#include <functional>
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

/// Reads a whole file into a string; InputError if it is missing, a directory or unreadable.
/// `what` names the file's role in the message, e.g. "point cloud".
std::string ReadWholeFile(const std::string& path, const std::string& what);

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

}  // namespace foothold
