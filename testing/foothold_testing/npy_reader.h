#pragma once
/// @file
/// The tests' tiny reader of NumPy .npy files (format version 1.0, as `foothold export` writes
/// them): checks the header with GoogleTest expectations and returns the shape and the doubles.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace foothold::testing {

/// A parsed .npy file of doubles.
struct Npy {
  std::string descr;         ///< e.g. "<f8".
  bool fortran{true};        ///< fortran_order.
  int rows{-1};              ///< shape[0].
  int cols{-1};              ///< shape[1].
  std::vector<double> data;  ///< The values in file order.
};

/// Parses `bytes` as a version 1.0 .npy file of a 2-D array of little-endian doubles.
inline Npy ParseNpy(const std::string& bytes) {
  Npy npy;
  EXPECT_EQ(bytes.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ(bytes.at(6), '\x01');
  EXPECT_EQ(bytes.at(7), '\x00');
  const std::size_t header_len =
      static_cast<std::uint8_t>(bytes.at(8)) | (static_cast<std::uint8_t>(bytes.at(9)) << 8);
  const std::string header = bytes.substr(10, header_len);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  EXPECT_EQ(header.back(), '\n');
  const auto after = [&](const std::string& key) { return header.find(key) + key.size(); };
  npy.descr = header.substr(after("'descr': '"), 3);
  npy.fortran = header.find("'fortran_order': False") == std::string::npos;
  std::sscanf(header.c_str() + after("'shape': ("), "%d, %d", &npy.rows, &npy.cols);
  const std::size_t n = (bytes.size() - 10 - header_len) / sizeof(double);
  EXPECT_EQ(bytes.size(), 10 + header_len + n * sizeof(double));
  npy.data.resize(n);
  std::memcpy(npy.data.data(), bytes.data() + 10 + header_len, n * sizeof(double));
  return npy;
}

}  // namespace foothold::testing
