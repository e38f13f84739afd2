#include "json_fields.h"

#include <sstream>

#include "foothold/base/error.h"

namespace foothold::internal {

void BadKey(std::string_view what, std::string_view key, std::string_view problem) {
  std::ostringstream m;
  m << what << ": \"" << key << "\" " << problem;
  throw InputError(m.str());
}

void RequireKeysOf(const OJson& j, const OJson& expected, std::string_view what) {
  if (!j.is_object()) throw InputError(std::string(what) + ": not a JSON object");
  auto it = j.begin();
  for (const auto& [key, value] : expected.items()) {
    if (it == j.end() || it.key() != key) BadKey(what, key, "is missing or out of order");
    ++it;
  }
  if (it != j.end()) BadKey(what, it.key(), "is not a key of this object");
}

const OJson& ValueAt(const OJson& j, const char* key, std::string_view what) {
  if (!j.is_object()) throw InputError(std::string(what) + ": not a JSON object");
  const auto it = j.find(key);
  if (it == j.end()) BadKey(what, key, "is missing");
  return *it;
}

double NumberAt(const OJson& j, const char* key, std::string_view what) {
  const OJson& v = ValueAt(j, key, what);
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number()) BadKey(what, key, "is not a number");
  return v.get<double>();
}

std::uint64_t WholeAt(const OJson& j, const char* key, std::string_view what, std::uint64_t max,
                      std::uint64_t min) {
  const OJson& v = ValueAt(j, key, what);
  const bool whole = v.is_number_unsigned() || (v.is_number_integer() && v.get<long long>() >= 0);
  if (!whole || v.get<std::uint64_t>() > max || v.get<std::uint64_t>() < min) {
    std::ostringstream m;
    m << "is not a whole number from " << min << " to " << max;
    BadKey(what, key, m.str());
  }
  return v.get<std::uint64_t>();
}

int IntAt(const OJson& j, const char* key, std::string_view what) {
  return static_cast<int>(WholeAt(j, key, what));
}

const std::string& StringAt(const OJson& j, const char* key, std::string_view what) {
  const OJson& v = ValueAt(j, key, what);
  if (!v.is_string()) BadKey(what, key, "is not a string");
  return v.get_ref<const std::string&>();
}

}  // namespace foothold::internal
