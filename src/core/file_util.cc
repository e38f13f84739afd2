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

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& writer,
                         bool binary) {
  const fs::path target(path);
  if (fs::is_directory(target)) throw InputError("output '" + path + "' is a directory");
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
    std::error_code ec;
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

std::string ReadWholeFile(const std::string& path, const std::string& what) {
  RequireReadableFile(path, what);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(what + " '" + path + "' could not be read completely");
  return ss.str();
}

std::string LowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace foothold
