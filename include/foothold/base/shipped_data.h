#pragma once
/// @file
/// Where the data foothold ships (the robots, the default weights, the label page) is found at run
/// time, so that an installed copy works wherever its prefix was installed or moved to
/// (docs/ARCHITECTURE.md, "Shipped data"). The installed data lives in <prefix>/share/foothold
/// (CMAKE_INSTALL_DATADIR); the build tree uses the source tree's files.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace foothold {

/// Name of the environment variable that names the data folder (an installed
/// <prefix>/share/foothold, or a copy of it); checked before every other place.
inline constexpr const char* kShareDirVariable = "FOOTHOLD_SHARE_DIR";

/// How a place searched for shipped data was chosen.
enum class ShippedDataOrigin {
  kEnvironment,  ///< The folder named by FOOTHOLD_SHARE_DIR.
  kBuildTree,    ///< The source tree's file, for code running from the build tree.
  kModule,       ///< <ancestor>/share/foothold of the program or shared library holding the code.
  kPackage,      ///< The folder the CMake package told a program built against it.
  kConfigured,   ///< The install prefix the build was configured with (CMAKE_INSTALL_PREFIX).
};

/// "FOOTHOLD_SHARE_DIR", "the build tree", "next to <module>", "the CMake package" or "the
/// configured prefix".
std::string ShippedDataOriginText(ShippedDataOrigin origin);

/// One place searched for a shipped item.
struct ShippedDataPlace {
  std::string path;  ///< The item's full path there.
  ShippedDataOrigin origin{ShippedDataOrigin::kConfigured};
};

/// The file of the program or shared library that holds foothold's code (absolute, symbolic links
/// resolved): the shared object when foothold::base is a shared library or linked into one (the
/// Python module), else the executable (/proc/self/exe); empty when it cannot be told.
std::string LoadedModulePath();

/// True when LoadedModulePath() lies inside the build tree this code was built in.
bool RunningFromBuildTree();

/// Records the data folder of the installed CMake package a program was built against
/// (footholdConfig.cmake sets FOOTHOLD_PACKAGE_SHARE_DIR for its sources, and the header below
/// calls this before main). Returns true.
bool RegisterPackageShareDir(const std::string& dir);

/// The places searched for the shipped item `item` (a path below share/foothold, e.g. "robots" or
/// "weights/default.json"), in order:
///  1. $FOOTHOLD_SHARE_DIR/item, when the variable is set and not empty;
///  2. `build_tree_path` (the source tree's copy), only when RunningFromBuildTree() and it is not
///     empty;
///  3. <ancestor>/share/foothold/item for the folder of LoadedModulePath() and its parents up to
///     three levels above it (the program in <prefix>/bin, a library in <prefix>/lib, the Python
///     module in <prefix>/lib/python3.X/dist-packages);
///  4. the package's folder (RegisterPackageShareDir)/item, for a program built against the
///     installed CMake package;
///  5. <configured prefix>/share/foothold/item.
std::vector<ShippedDataPlace> ShippedDataPlaces(std::string_view item,
                                                const std::string& build_tree_path);

/// The first of ShippedDataPlaces(item, build_tree_path) that exists; nullopt when none does.
std::optional<ShippedDataPlace> FindShippedData(std::string_view item,
                                                const std::string& build_tree_path);

/// The places of ShippedDataPlaces as one phrase for a message: "'A' (how), 'B' (how), ...".
std::string ShippedDataPlacesText(std::string_view item, const std::string& build_tree_path);

}  // namespace foothold

// A program built against the installed CMake package records the package's data folder before
// main (footholdConfig.cmake defines FOOTHOLD_PACKAGE_SHARE_DIR for it; the library itself is built
// without it).
#ifdef FOOTHOLD_PACKAGE_SHARE_DIR
namespace foothold::package_detail {
inline const bool kShareDirRegistered = RegisterPackageShareDir(FOOTHOLD_PACKAGE_SHARE_DIR);
}  // namespace foothold::package_detail
#endif
