#pragma once
/// @file
/// File helpers that keep the "no partial output" promise: output is written to a temporary
/// file beside the target and renamed into place only when writing succeeded.

#include <cstdint>
#include <functional>
#include <istream>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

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

/// Throws UsageError when two outputs of one command would land in the same file: the same path,
/// spelt differently ("a/./m.map"), or through symbolic links, whether or not it exists yet. The
/// message names both by their options (e.g. "-o" and "--poses-out").
void RequireDistinctOutputs(const std::string& a, std::string_view a_option, const std::string& b,
                            std::string_view b_option);

/// One output of WriteFilesAtomically.
struct OutputFile {
  std::string path;
  std::function<void(std::ostream&)> writer;
  bool binary{true};
};

namespace detail {
class StagedOutput;
}  // namespace detail

/// Outputs of one command, written one at a time and moved into place together: Add writes a
/// file to a temporary file beside its target (with WriteFileAtomically's checks, and refusing a
/// target an earlier Add names: RequireDistinctOutputs), Commit renames them all into place, and
/// a batch destroyed before Commit (an error on the way) removes its temporary files, leaving
/// every target untouched. Only the temporary files' names are held, not their content.
class OutputBatch {
 public:
  OutputBatch();
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;
  ~OutputBatch();

  /// Writes `file` beside its target. Throws InputError naming it on a write failure, UsageError
  /// when an earlier output of the batch names the same file.
  void Add(const OutputFile& file);
  /// Moves every file into place, in the order added.
  void Commit();
  /// Removes every temporary file now (as the destructor would).
  void Discard();

 private:
  std::vector<std::unique_ptr<detail::StagedOutput>> staged_;
};

/// Writes several outputs as one (an OutputBatch): an error while writing any of them (a
/// missing folder, a full disk) leaves every target untouched and no temporary file behind.
void WriteFilesAtomically(const std::vector<OutputFile>& files);

/// An output folder built under a temporary name beside it (".NAME.partial-PID") and moved into
/// place by Commit, so that a failed or interrupted command leaves no partial folder. The folder
/// named must not exist or be an empty folder; a symbolic link to an empty folder stays a link
/// and its folder gets the content. While it is staged the temporary folder is listed for
/// RemoveStagedFolders (a command's SIGINT and SIGTERM handler calls it).
class StagedFolder {
 public:
  /// Throws UsageError naming `option` for an empty name, a dangling or looping link, a path
  /// that exists and is not a folder, or a folder that is not empty; InputError when the
  /// temporary folder cannot be created.
  StagedFolder(const std::string& out, std::string_view option);
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  /// Removes the temporary folder and its content unless committed.
  ~StagedFolder();

  /// Where the content is written until Commit.
  const std::string& path() const { return temp_; }
  /// Moves the temporary folder to the folder named (replacing the empty folder there).
  void Commit();

 private:
  std::string out_, target_, temp_, option_;
  bool committed_{false};
};

/// Removes every folder that a StagedFolder of this process stages now; for a signal handler
/// that runs in an ordinary thread (it takes a lock and allocates).
void RemoveStagedFolders();

/// Lower-case extension with the dot, e.g. ".pcd"; empty if none.
std::string LowerExtension(const std::string& path);

}  // namespace foothold
