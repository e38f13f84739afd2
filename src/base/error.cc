#include "foothold/base/error.h"

namespace foothold::internal {

void ThrowInternal(const char* condition, const char* file, int line, const std::string& detail) {
  std::ostringstream out;
  out << "internal error (" << file << ":" << line << "): check '" << condition << "' failed";
  if (!detail.empty()) out << ": " << detail;
  throw InternalError(out.str());
}

}  // namespace foothold::internal
