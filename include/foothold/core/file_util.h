#pragma once
/// @file
/// File helpers that keep the "no partial output" promise: output is written to a temporary
/// file beside the target and renamed into place only when writing succeeded.

#include <functional>
#include <ostream>
#include <string>

namespace foothold {

/// Writes `path` through `writer`; on any exception or stream failure the target is left
/// untouched (no partial file) and InputError names `path`. `binary` opens in binary mode.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool binary = true);

/// Reads a whole file into a string; InputError if it is missing, a directory or unreadable.
/// `what` names the file's role in the message, e.g. "point cloud".
std::string ReadWholeFile(const std::string& path, const std::string& what);

/// Throws InputError unless `path` names an existing regular, readable file.
void RequireReadableFile(const std::string& path, const std::string& what);

/// Lower-case extension with the dot, e.g. ".pcd"; empty if none.
std::string LowerExtension(const std::string& path);

}  // namespace foothold
