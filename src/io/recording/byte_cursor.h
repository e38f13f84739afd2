#pragma once
/// @file
/// A bounds-checked reader of the binary layouts of recordings (not part of the public API): ROS 1
/// bag records and messages (little endian, unaligned), MCAP records (little endian, unaligned)
/// and CDR (either endianness, each primitive aligned to its size relative to the first byte
/// after the 4-byte encapsulation header). Every read past the end throws InputError naming the
/// input (`where`) and the item read.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace foothold::internal {

class ByteCursor {
 public:
  /// Reads `bytes`; `where` starts every error message ("recording 'x.bag', chunk at byte 4117").
  /// With `align`, a primitive of n bytes starts at a multiple of n from the start of `bytes`
  /// (CDR); without, primitives are packed (ROS 1, MCAP).
  ByteCursor(std::string_view bytes, const std::string& where, bool big_endian = false,
             bool align = false)
      : bytes_(bytes), where_(where), big_endian_(big_endian), align_(align) {}

  std::uint8_t U8(std::string_view what);
  std::uint16_t U16(std::string_view what);
  std::uint32_t U32(std::string_view what);
  std::uint64_t U64(std::string_view what);
  std::int32_t I32(std::string_view what) { return static_cast<std::int32_t>(U32(what)); }
  double F64(std::string_view what);
  /// The next `n` bytes (a view into the input).
  std::string_view Bytes(std::uint64_t n, std::string_view what);
  /// Everything left.
  std::string_view Rest();

  std::size_t position() const { return position_; }
  std::size_t remaining() const { return bytes_.size() - position_; }
  bool at_end() const { return position_ == bytes_.size(); }
  const std::string& where() const { return where_; }
  /// Throws InputError("<where>: <problem>").
  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  const unsigned char* Take(std::size_t n, std::string_view what);
  std::string_view bytes_;
  const std::string& where_;
  std::size_t position_{0};
  bool big_endian_;
  bool align_;
};

}  // namespace foothold::internal
