#include "foothold/core/file_util.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "foothold/core/error.h"

namespace foothold {
namespace fs = std::filesystem;

namespace {

// The file a write to `path` lands in: `path` itself, or the end of its chain of symbolic links
// (a relative link is relative to the link's folder). The result may not exist yet.
fs::path ResolveOutputLinks(const std::string& path) {
  // Linux's own limit on the links followed in one path lookup (MAXSYMLINKS, path_resolution(7)).
  constexpr int kMaxLinks = 40;
  fs::path target(path);
  for (int hops = 0;; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(target, ec))) return target;
    if (hops == kMaxLinks) {
      throw InputError("output '" + path + "' is a chain of more than " +
                       std::to_string(kMaxLinks) + " symbolic links");
    }
    const fs::path link = fs::read_symlink(target, ec);
    if (ec) throw InputError("output '" + path + "': cannot read its link: " + ec.message());
    target = link.is_absolute() ? link : target.parent_path() / link;
  }
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool binary) {
  // Through a symbolic link the file it points to is replaced: the link stays a link.
  const fs::path target = ResolveOutputLinks(path);
  std::error_code ec;
  const fs::file_status status = fs::status(target, ec);
  const bool exists = fs::exists(status);
  if (fs::is_directory(status)) throw InputError("output '" + path + "' is a directory");
  // A rename over a device, fifo or socket would replace it (as root, /dev/null) with a file.
  if (exists && !fs::is_regular_file(status)) {
    throw InputError("output '" + path +
                     "' is not a regular file; foothold writes only regular files");
  }
  std::random_device rd;
  const fs::path tmp = target.string() + ".tmp" + std::to_string(rd() % 1000000);
  try {
    {
      std::ofstream out(tmp, binary ? std::ios::binary | std::ios::out : std::ios::out);
      if (!out) throw InputError("cannot open output '" + path + "' for writing");
      writer(out);
      out.flush();
      if (!out) throw InputError("failed while writing output '" + path + "'");
    }
    // The new content keeps the permissions of the file it replaces.
    if (exists) fs::permissions(tmp, status.permissions(), ec);
    fs::rename(tmp, target, ec);
    if (ec) throw InputError("cannot move output into place at '" + path + "': " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

void RequireReadableFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw InputError(what + " '" + path + "' does not exist");
  if (fs::is_directory(status))
    throw InputError(what + " '" + path + "' is a directory, not a file");
  if (!fs::is_regular_file(status))
    throw InputError(what + " '" + path + "' is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + " '" + path + "' cannot be read");
}

std::string ReadWholeFile(const std::string& path, const std::string& what,
                          std::uint64_t max_bytes) {
  RequireReadableFile(path, what);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(what + " '" + path + "' has no readable size: " + ec.message());
  if (size > max_bytes) {
    throw InputError(what + " '" + path + "' has " + std::to_string(size) +
                     " bytes, more than the limit of " + std::to_string(max_bytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(what + " '" + path + "' cannot be read");
  return ReadExactly(in, size, path, what);
}

std::string ReadExactly(std::istream& in, std::uint64_t size, const std::string& path,
                        const std::string& what) {
  // One read() call of several GiB may deliver less than asked for; chunks keep every call small.
  constexpr std::uint64_t kChunkBytes = std::uint64_t{64} << 20;
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::uint64_t got = 0;
  while (got < size) {
    const std::uint64_t want = std::min(kChunkBytes, size - got);
    in.read(bytes.data() + got, static_cast<std::streamsize>(want));
    const auto n = static_cast<std::uint64_t>(std::max<std::streamsize>(in.gcount(), 0));
    got += n;
    if (n < want) break;
  }
  if (got != size) {
    throw InputError(what + " '" + path + "' could not be read completely: got " +
                     std::to_string(got) + " of its " + std::to_string(size) + " bytes");
  }
  if (in.peek() != std::char_traits<char>::eof()) {
    throw InputError(what + " '" + path + "' holds more than the " + std::to_string(size) +
                     " bytes it had when reading began (it changed while being read)");
  }
  return bytes;
}

std::string LowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void RequireDistinctPaths(const std::string& output, std::string_view output_option,
                          const std::string& input, std::string_view input_name) {
  std::error_code ec;  // set when either does not exist: a new output is never an input
  if (!fs::equivalent(output, input, ec) || ec) return;
  throw UsageError(std::string(output_option) + " '" + output + "' is the same file as " +
                   std::string(input_name) + " '" + input +
                   "'; writing it would destroy the input, so choose another output path");
}

}  // namespace foothold
