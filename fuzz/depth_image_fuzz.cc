// libFuzzer target: a depth image and its camera, read as `foothold map --frames-dir` reads a
// depth frame: DecodeGrayPng, then DepthImageToPoints. The input is 40 bytes of camera (fx, fy,
// cx, cy and the depth scale as five native doubles, any bits) followed by the PNG's bytes, once
// as they are and once with every chunk's CRC recomputed (as the png target does). Finds: a
// crash, an exception other than InputError, or points that break DepthImageToPoints' promise
// (one point per pixel of non-zero value, finite, within kMaxPointCoordinateM, z > 0).
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "foothold/base/error.h"
#include "foothold/io/depth_image.h"
#include "foothold/io/png.h"
#include "foothold/io/point_cloud.h"

namespace {

// Images above this are decoded but not converted: 2^22 px (a 640 x 480 frame is 2^18.2) keeps
// the points within the fuzzer's memory limit.
constexpr std::size_t kMaxConvertedPixels = std::size_t{1} << 22;

void Convert(const foothold::GrayImage& image, const foothold::DepthCamera& camera) {
  if (image.pixel_count() > kMaxConvertedPixels) return;
  foothold::DepthPoints out;
  try {
    out = foothold::DepthImageToPoints(image, camera, "fuzz.png");
  } catch (const foothold::InputError&) {
    return;
  }
  std::size_t nonzero = 0;
  for (const std::uint16_t v : image.values) nonzero += v != 0 ? 1 : 0;
  if (out.points_C.size() != nonzero || out.no_measurement + nonzero != image.pixel_count() ||
      out.pixels != image.pixel_count()) {
    std::abort();
  }
  for (const Eigen::Vector3d& p : out.points_C) {
    if (!p.allFinite() || !(p.z() > 0.0) ||
        p.cwiseAbs().maxCoeff() > foothold::kMaxPointCoordinateM) {
      std::abort();
    }
  }
}

void Decode(std::string_view png, const foothold::DepthCamera& camera) {
  foothold::GrayImage image;
  try {
    image = foothold::DecodeGrayPng(png, "fuzz.png");
  } catch (const foothold::InputError&) {
    return;
  }
  Convert(image, camera);
}

// `bytes` with the CRC of every chunk that lies within them set to the CRC of its type and data.
std::string WithCrcsFixed(std::string_view bytes) {
  std::string out(bytes);
  auto* p = reinterpret_cast<unsigned char*>(out.data());
  for (std::size_t at = 8; at + 12 <= out.size();) {
    const std::size_t length = (std::size_t{p[at]} << 24) | (std::size_t{p[at + 1]} << 16) |
                               (std::size_t{p[at + 2]} << 8) | std::size_t{p[at + 3]};
    if (length > out.size() - at - 12) break;
    const auto crc = static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), p + at + 4, static_cast<uInt>(length + 4)));
    for (int k = 0; k < 4; ++k)
      p[at + 8 + length + k] = static_cast<unsigned char>(crc >> (24 - 8 * k));
    at += 12 + length;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kCamera = 5 * sizeof(double);
  if (size < kCamera) return 0;
  double v[5];
  std::memcpy(v, data, kCamera);
  const foothold::DepthCamera camera{{v[0], v[1], v[2], v[3]}, v[4]};
  const std::string_view png(reinterpret_cast<const char*>(data) + kCamera, size - kCamera);
  Decode(png, camera);
  const std::string fixed = WithCrcsFixed(png);
  if (fixed != png) Decode(fixed, camera);
  return 0;
}
