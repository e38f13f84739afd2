#include "byte_cursor.h"

#include <bit>

#include "foothold/base/error.h"

namespace foothold::internal {

void ByteCursor::Fail(const std::string& problem) const {
  throw InputError(where_ + ": " + problem);
}

const unsigned char* ByteCursor::Take(std::size_t n, std::string_view what) {
  if (align_ && n > 1) {
    const std::size_t pad = (n - position_ % n) % n;
    if (pad > remaining()) {
      Fail("ends inside the padding before " + std::string(what) + " at byte " +
           std::to_string(position_));
    }
    position_ += pad;
  }
  if (n > remaining()) {
    Fail("ends inside " + std::string(what) + " at byte " + std::to_string(position_) + " (" +
         std::to_string(n) + " bytes needed, " + std::to_string(remaining()) + " left)");
  }
  const auto* p = reinterpret_cast<const unsigned char*>(bytes_.data()) + position_;
  position_ += n;
  return p;
}

namespace {
// A little- or big-endian unsigned integer of sizeof(T) bytes at `p`.
template <typename T>
T Load(const unsigned char* p, bool big_endian) {
  T value = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    value |= static_cast<T>(static_cast<T>(p[big_endian ? sizeof(T) - 1 - i : i]) << (8 * i));
  }
  return value;
}
}  // namespace

std::uint8_t ByteCursor::U8(std::string_view what) {
  return *Take(1, what);
}
std::uint16_t ByteCursor::U16(std::string_view what) {
  return Load<std::uint16_t>(Take(2, what), big_endian_);
}
std::uint32_t ByteCursor::U32(std::string_view what) {
  return Load<std::uint32_t>(Take(4, what), big_endian_);
}
std::uint64_t ByteCursor::U64(std::string_view what) {
  return Load<std::uint64_t>(Take(8, what), big_endian_);
}
double ByteCursor::F64(std::string_view what) {
  return std::bit_cast<double>(Load<std::uint64_t>(Take(8, what), big_endian_));
}

std::string_view ByteCursor::Bytes(std::uint64_t n, std::string_view what) {
  if (n > remaining()) {
    Fail("declares " + std::to_string(n) + " bytes of " + std::string(what) + " at byte " +
         std::to_string(position_) + ", but only " + std::to_string(remaining()) + " follow");
  }
  const std::string_view out = bytes_.substr(position_, static_cast<std::size_t>(n));
  position_ += static_cast<std::size_t>(n);
  return out;
}

std::string_view ByteCursor::Rest() {
  return Bytes(remaining(), "the rest");
}

}  // namespace foothold::internal
