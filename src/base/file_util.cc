#include "foothold/base/file_util.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <sstream>

#include "foothold/base/error.h"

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

// The file a path names once written, for comparing outputs that may not exist yet: its links
// followed, then made absolute and normal (the part that exists canonical).
fs::path OutputIdentity(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(ResolveOutputLinks(path), ec);
  if (ec) p = fs::absolute(ResolveOutputLinks(path), ec).lexically_normal();
  return p;
}

}  // namespace

namespace detail {

// An output written to a temporary file beside its target, renamed into place by Commit; the
// temporary file is removed unless committed.
class StagedOutput {
 public:
  explicit StagedOutput(const OutputFile& file) : path_(file.path) {
    // Through a symbolic link the file it points to is replaced: the link stays a link.
    target_ = ResolveOutputLinks(path_);
    std::error_code ec;
    status_ = fs::status(target_, ec);
    exists_ = fs::exists(status_);
    if (fs::is_directory(status_)) throw InputError("output '" + path_ + "' is a directory");
    // A rename over a device, fifo or socket would replace it (as root, /dev/null) with a file.
    if (exists_ && !fs::is_regular_file(status_)) {
      throw InputError("output '" + path_ +
                       "' is not a regular file; foothold writes only regular files");
    }
    std::random_device rd;
    tmp_ = target_.string() + ".tmp" + std::to_string(rd() % 1000000);
    std::ofstream out(tmp_, file.binary ? std::ios::binary | std::ios::out : std::ios::out);
    if (!out) {
      const fs::path folder = target_.parent_path();
      if (!folder.empty() && !fs::is_directory(folder, ec)) {
        throw InputError("cannot open output '" + path_ + "' for writing: its folder '" +
                         folder.string() + "' does not exist");
      }
      throw InputError("cannot open output '" + path_ + "' for writing");
    }
    try {
      file.writer(out);
      out.flush();
      if (!out) throw InputError("failed while writing output '" + path_ + "'");
    } catch (...) {  // the destructor of an object left unconstructed does not run
      out.close();
      std::error_code ignored;
      fs::remove(tmp_, ignored);
      throw;
    }
    staged_ = true;
  }
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;
  ~StagedOutput() {
    std::error_code ignored;
    if (staged_) fs::remove(tmp_, ignored);
  }

  const std::string& path() const { return path_; }

  void Commit() {
    std::error_code ec;
    // The new content keeps the permissions of the file it replaces.
    if (exists_) fs::permissions(tmp_, status_.permissions(), ec);
    fs::rename(tmp_, target_, ec);
    if (ec) throw InputError("cannot move output into place at '" + path_ + "': " + ec.message());
    staged_ = false;
  }

 private:
  std::string path_;
  fs::path target_, tmp_;
  fs::file_status status_;
  bool exists_{false}, staged_{false};
};

}  // namespace detail

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool binary) {
  WriteFilesAtomically({OutputFile{path, writer, binary}});
}

OutputBatch::OutputBatch() = default;
OutputBatch::~OutputBatch() = default;

void OutputBatch::Add(const OutputFile& file) {
  for (const auto& earlier : staged_) {
    RequireDistinctOutputs(file.path, "output", earlier->path(), "output");
  }
  staged_.push_back(std::make_unique<detail::StagedOutput>(file));
}

void OutputBatch::Commit() {
  for (auto& s : staged_) s->Commit();
  staged_.clear();
}

void OutputBatch::Discard() {
  staged_.clear();
}

void WriteFilesAtomically(const std::vector<OutputFile>& files) {
  OutputBatch batch;
  for (const OutputFile& f : files) batch.Add(f);
  batch.Commit();
}

void RequireDistinctOutputs(const std::string& a, std::string_view a_option, const std::string& b,
                            std::string_view b_option) {
  std::error_code ec;
  const bool same = OutputIdentity(a) == OutputIdentity(b) || fs::equivalent(a, b, ec);
  if (!same) return;
  throw UsageError(std::string(a_option) + " '" + a + "' and " + std::string(b_option) + " '" + b +
                   "' name the same file; one would overwrite the other, so choose two paths");
}

void RequireReadableFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec == std::errc::too_many_symbolic_link_levels) {
    throw InputError(what + " '" + path + "' is a loop of symbolic links");
  }
  if (ec || !fs::exists(status)) {
    std::error_code link_ec;
    if (fs::is_symlink(fs::symlink_status(path, link_ec))) {
      throw InputError(what + " '" + path + "' is a symbolic link to nothing (a dangling link)");
    }
    throw InputError(what + " '" + path + "' does not exist");
  }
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

namespace {

std::mutex& StagedFoldersMutex() {
  static std::mutex m;
  return m;
}
std::set<std::string>& StagedFolderSet() {
  static std::set<std::string> folders;
  return folders;
}

}  // namespace

StagedFolder::StagedFolder(const std::string& out, std::string_view option)
    : out_(out), option_(option) {
  const std::string quoted = option_ + " '" + out + "'";
  if (out.empty()) throw UsageError(option_ + ": the folder name is empty");
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(out, ec);
  const fs::file_status status = fs::status(out, ec);
  if (fs::is_symlink(link) && !fs::exists(status)) {
    const bool loop = ec == std::errc::too_many_symbolic_link_levels;
    throw UsageError(quoted + (loop ? " is a loop of symbolic links"
                                    : " is a symbolic link to nothing (a dangling link)"));
  }
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) throw UsageError(quoted + " exists and is not a folder");
    if (!fs::is_empty(out, ec) || ec) {
      throw UsageError(quoted + " is a folder that is not empty; give a new or an empty folder");
    }
  }
  // Through a link, the folder it leads to; the temporary folder beside that one, so that the
  // rename stays on one file system.
  const fs::path target = fs::weakly_canonical(fs::absolute(out, ec), ec);
  target_ = target.string();
  std::string name = ".";  // appended piece by piece: GCC 12 misreads "." + string (-Wrestrict)
  name += target.filename().string();
  name += ".partial-";
  name += std::to_string(::getpid());
  temp_ = (target.parent_path() / name).string();
  fs::remove_all(temp_, ec);
  fs::create_directories(temp_, ec);
  if (ec) {
    throw InputError(quoted + ": cannot create the folder '" + temp_ + "' beside it (" +
                     ec.message() + ")");
  }
  std::lock_guard<std::mutex> lock(StagedFoldersMutex());
  StagedFolderSet().insert(temp_);
}

StagedFolder::~StagedFolder() {
  {
    std::lock_guard<std::mutex> lock(StagedFoldersMutex());
    StagedFolderSet().erase(temp_);
  }
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(temp_, ec);
}

void StagedFolder::Commit() {
  std::error_code ec;
  if (fs::exists(target_, ec)) fs::remove(target_, ec);  // the empty folder the constructor saw
  if (ec) {
    throw InputError(option_ + " '" + out_ + "': cannot replace the empty folder (" + ec.message() +
                     ")");
  }
  fs::rename(temp_, target_, ec);
  if (ec) {
    throw InputError(option_ + " '" + out_ + "': cannot move the finished folder into place (" +
                     ec.message() + ")");
  }
  committed_ = true;
}

void RemoveStagedFolders() {
  std::lock_guard<std::mutex> lock(StagedFoldersMutex());
  std::error_code ec;
  for (const std::string& folder : StagedFolderSet()) fs::remove_all(folder, ec);
  StagedFolderSet().clear();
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
