#include "parse_util.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "foothold/base/error.h"

namespace foothold::internal {

static_assert(std::endian::native == std::endian::little,
              "the binary point cloud readers assume a little-endian host");

void ThrowCloudError(const std::string& path, const std::string& problem) {
  throw InputError("point cloud '" + path + "' " + problem);
}

namespace {
bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const char ca = (a[i] >= 'A' && a[i] <= 'Z') ? static_cast<char>(a[i] - 'A' + 'a') : a[i];
    if (ca != b[i]) return false;
  }
  return true;
}
}  // namespace

std::optional<double> ParseDoubleToken(std::string_view token) {
  bool negative = false;
  if (!token.empty() && (token.front() == '+' || token.front() == '-')) {
    negative = token.front() == '-';
    token.remove_prefix(1);
  }
  // Only a digit or '.' may follow the sign; from_chars would accept another '-'.
  if (token.empty() || token.front() == '+' || token.front() == '-') return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (end != token.data() + token.size()) {
    // from_chars does not accept every spelling strtod does ("Infinity", "NAN" handled below).
    if (EqualsIgnoreCase(token, "nan")) return std::numeric_limits<double>::quiet_NaN();
    if (EqualsIgnoreCase(token, "inf") || EqualsIgnoreCase(token, "infinity")) {
      return negative ? -std::numeric_limits<double>::infinity()
                      : std::numeric_limits<double>::infinity();
    }
    return std::nullopt;
  }
  if (ec == std::errc::result_out_of_range) {
    // Beyond the double range: decide overflow (infinity, counted as non-finite later) or
    // underflow (zero) from the wider long double; beyond even that the token is rejected.
    long double wide = 0.0L;
    const auto [wide_end, wide_ec] =
        std::from_chars(token.data(), token.data() + token.size(), wide);
    if (wide_ec != std::errc() || wide_end != token.data() + token.size()) return std::nullopt;
    value = wide > 1.0L ? std::numeric_limits<double>::infinity() : 0.0;
  } else if (ec != std::errc()) {
    return std::nullopt;
  }
  return negative ? -value : value;
}

std::optional<std::uint64_t> ParseCountToken(std::string_view token) {
  if (token.empty()) return std::nullopt;
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

void SplitWhitespace(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < n && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
}

std::string_view Trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::string Excerpt(std::string_view text) {
  constexpr std::size_t kMaxChars = 24;
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < kMaxChars; ++i) {
    const char c = text[i];
    out.push_back(c >= 0x20 && c < 0x7f ? c : '?');
  }
  if (text.size() > kMaxChars) out += "...";
  return out;
}

bool LineCursor::Next(std::string_view& line) {
  if (position_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', position_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(position_, stop - position_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  position_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++next_line_number_;
  return true;
}

std::size_t ScalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUInt8: return 1;
    case ScalarType::kInt16:
    case ScalarType::kUInt16: return 2;
    case ScalarType::kInt32:
    case ScalarType::kUInt32:
    case ScalarType::kFloat32: return 4;
    case ScalarType::kInt64:
    case ScalarType::kUInt64:
    case ScalarType::kFloat64: return 8;
  }
  FOOTHOLD_CHECK(false, "unknown scalar type " << static_cast<int>(type));
}

namespace {
template <typename T>
double Load(const unsigned char* bytes, bool big_endian) {
  unsigned char buffer[sizeof(T)];
  std::memcpy(buffer, bytes, sizeof(T));
  if (big_endian) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(buffer[i], buffer[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, buffer, sizeof(T));
  return static_cast<double>(value);
}
}  // namespace

double LoadScalar(const unsigned char* bytes, ScalarType type, bool big_endian) {
  switch (type) {
    case ScalarType::kInt8: return Load<std::int8_t>(bytes, big_endian);
    case ScalarType::kUInt8: return Load<std::uint8_t>(bytes, big_endian);
    case ScalarType::kInt16: return Load<std::int16_t>(bytes, big_endian);
    case ScalarType::kUInt16: return Load<std::uint16_t>(bytes, big_endian);
    case ScalarType::kInt32: return Load<std::int32_t>(bytes, big_endian);
    case ScalarType::kUInt32: return Load<std::uint32_t>(bytes, big_endian);
    case ScalarType::kInt64: return Load<std::int64_t>(bytes, big_endian);
    case ScalarType::kUInt64: return Load<std::uint64_t>(bytes, big_endian);
    case ScalarType::kFloat32: return Load<float>(bytes, big_endian);
    case ScalarType::kFloat64: return Load<double>(bytes, big_endian);
  }
  FOOTHOLD_CHECK(false, "unknown scalar type " << static_cast<int>(type));
}

double RoundToDeclaredType(double value, ScalarType type) {
  if (type != ScalarType::kFloat32 || !std::isfinite(value)) return value;
  if (std::abs(value) > static_cast<double>(std::numeric_limits<float>::max())) {
    return std::copysign(std::numeric_limits<double>::infinity(), value);
  }
  // volatile: GCC 12.2 at -O2/-O3 (SLP vectorizer) can drop the rounding of a
  // double -> float -> double round trip as a no-op.
  const volatile float rounded = static_cast<float>(value);
  return static_cast<double>(rounded);
}

void AppendShortest(std::string& out, double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  FOOTHOLD_CHECK(ec == std::errc(), "to_chars failed for " << value);
  out.append(buffer, end);
}

void AppendCoordinates(std::string& out, const PointCloud& cloud, char separator) {
  if (separator == '\0') {
    const std::size_t start = out.size();
    out.resize(start + cloud.size() * 3 * sizeof(double));
    char* dst = out.data() + start;
    for (const Eigen::Vector3d& p : cloud.points) {
      std::memcpy(dst, p.data(), 3 * sizeof(double));
      dst += 3 * sizeof(double);
    }
    return;
  }
  out.reserve(out.size() + cloud.size() * 3 * 12);
  for (const Eigen::Vector3d& p : cloud.points) {
    AppendShortest(out, p.x());
    out += separator;
    AppendShortest(out, p.y());
    out += separator;
    AppendShortest(out, p.z());
    out += '\n';
  }
}

}  // namespace foothold::internal
