#include "foothold/base/shipped_data.h"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#ifndef FOOTHOLD_BUILD_DIR
#define FOOTHOLD_BUILD_DIR ""
#endif
#ifndef FOOTHOLD_INSTALL_DATADIR
#define FOOTHOLD_INSTALL_DATADIR "share"
#endif
#ifndef FOOTHOLD_CONFIGURED_SHARE_DIR
#define FOOTHOLD_CONFIGURED_SHARE_DIR ""
#endif

namespace foothold {
namespace {

namespace fs = std::filesystem;

// Folders above the module's folder searched for share/foothold: <prefix>/lib/python3.X/
// dist-packages is three below <prefix>.
constexpr int kModuleLevelsUp = 3;

struct PackageShareDir {
  std::mutex mutex;
  std::string dir;
};

PackageShareDir& PackageDir() {
  static PackageShareDir package;
  return package;
}

std::string PackageShareDirValue() {
  PackageShareDir& package = PackageDir();
  const std::lock_guard<std::mutex> lock(package.mutex);
  return package.dir;
}

// `path` absolute and with its symbolic links resolved where it exists.
std::string Canonical(const fs::path& path) {
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? path.string() : resolved.string();
}

// True when `path` is `dir` or lies below it (both canonical).
bool IsWithin(const std::string& path, const std::string& dir) {
  if (dir.empty() || path.size() < dir.size() || path.compare(0, dir.size(), dir) != 0) {
    return false;
  }
  return path.size() == dir.size() || path[dir.size()] == '/';
}

bool Exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

}  // namespace

std::string ShippedDataOriginText(ShippedDataOrigin origin) {
  switch (origin) {
    case ShippedDataOrigin::kEnvironment: return kShareDirVariable;
    case ShippedDataOrigin::kBuildTree: return "the build tree";
    case ShippedDataOrigin::kModule: return "next to " + LoadedModulePath();
    case ShippedDataOrigin::kPackage: return "the CMake package";
    case ShippedDataOrigin::kConfigured: return "the configured prefix";
  }
  return "?";
}

std::string LoadedModulePath() {
  // The link map of the object holding this function: the main program's has an empty name
  // (dladdr would give argv[0] for it, which may be relative or a name found on PATH).
  Dl_info info{};
  link_map* map = nullptr;
  void* const self = reinterpret_cast<void*>(&LoadedModulePath);
  if (dladdr1(self, &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) != 0 &&
      map != nullptr && map->l_name != nullptr && map->l_name[0] != '\0') {
    return Canonical(map->l_name);
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.string();
}

bool RunningFromBuildTree() {
  static const bool in_build_tree = [] {
    const std::string build_dir = FOOTHOLD_BUILD_DIR;
    return !build_dir.empty() && IsWithin(LoadedModulePath(), Canonical(build_dir));
  }();
  return in_build_tree;
}

bool RegisterPackageShareDir(const std::string& dir) {
  PackageShareDir& package = PackageDir();
  const std::lock_guard<std::mutex> lock(package.mutex);
  package.dir = dir;
  return true;
}

std::vector<ShippedDataPlace> ShippedDataPlaces(std::string_view item,
                                                const std::string& build_tree_path) {
  std::vector<ShippedDataPlace> places;
  const auto add = [&](const fs::path& dir, ShippedDataOrigin origin) {
    places.push_back({(dir / item).string(), origin});
  };
  if (const char* env = std::getenv(kShareDirVariable); env != nullptr && *env != '\0') {
    add(env, ShippedDataOrigin::kEnvironment);
  }
  if (!build_tree_path.empty() && RunningFromBuildTree()) {
    places.push_back({build_tree_path, ShippedDataOrigin::kBuildTree});
  }
  if (const std::string module = LoadedModulePath(); !module.empty()) {
    fs::path dir = fs::path(module).parent_path();
    for (int up = 0; up <= kModuleLevelsUp && !dir.empty(); ++up, dir = dir.parent_path()) {
      add(dir / FOOTHOLD_INSTALL_DATADIR / "foothold", ShippedDataOrigin::kModule);
      if (dir == dir.root_path()) break;
    }
  }
  if (const std::string package = PackageShareDirValue(); !package.empty()) {
    add(package, ShippedDataOrigin::kPackage);
  }
  const std::string configured = FOOTHOLD_CONFIGURED_SHARE_DIR;
  if (!configured.empty()) add(configured, ShippedDataOrigin::kConfigured);
  return places;
}

std::optional<ShippedDataPlace> FindShippedData(std::string_view item,
                                                const std::string& build_tree_path) {
  for (ShippedDataPlace& place : ShippedDataPlaces(item, build_tree_path)) {
    if (Exists(place.path)) return std::move(place);
  }
  return std::nullopt;
}

std::string ShippedDataPlacesText(std::string_view item, const std::string& build_tree_path) {
  std::string text;
  for (const ShippedDataPlace& place : ShippedDataPlaces(item, build_tree_path)) {
    if (!text.empty()) text += ", ";
    text.append(1, '\'').append(place.path).append("' (");
    text += ShippedDataOriginText(place.origin);
    text.append(1, ')');
  }
  return text;
}

}  // namespace foothold
