#include "foothold/output/image.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/file_util.h"
#include "foothold/io/png.h"
#include "stb_bridge.h"

namespace foothold {

namespace {

constexpr int kMaxImageSide = kMaxPngSide;

double Clamp01(double v) {
  return std::clamp(v, 0.0, 1.0);
}

}  // namespace

Rgb Blend(Rgb a, Rgb b, double alpha) {
  const double t = Clamp01(alpha);
  auto mix = [t](std::uint8_t p, std::uint8_t q) {
    return static_cast<std::uint8_t>(std::lround((1.0 - t) * p + t * q));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Image::Image(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide) {
    std::ostringstream msg;
    msg << "image size " << width << " x " << height << " is not within 1 .. " << kMaxImageSide
        << " pixels per side.";
    throw InputError(msg.str());
  }
  data_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  Fill(background);
}

Rgb Image::pixel(int x, int y) const {
  FOOTHOLD_CHECK(Contains(x, y), "pixel (" << x << ", " << y << ") outside a " << width_ << " x "
                                           << height_ << " image");
  const std::size_t o = Offset(x, y);
  return {data_[o], data_[o + 1], data_[o + 2]};
}

void Image::SetPixel(int x, int y, Rgb color) {
  if (!Contains(x, y)) return;
  const std::size_t o = Offset(x, y);
  data_[o] = color.r;
  data_[o + 1] = color.g;
  data_[o + 2] = color.b;
}

void Image::Fill(Rgb color) {
  for (std::size_t o = 0; o < data_.size(); o += 3) {
    data_[o] = color.r;
    data_[o + 1] = color.g;
    data_[o + 2] = color.b;
  }
}

std::string Image::EncodePng() const {
  FOOTHOLD_CHECK(width_ > 0 && height_ > 0, "cannot encode an empty image");
  std::string png = internal::EncodePngRgb8(width_, height_, data_.data());
  FOOTHOLD_CHECK(!png.empty(),
                 "PNG encoding of a " << width_ << " x " << height_ << " image failed");
  return png;
}

void Image::SavePng(const std::string& path) const {
  const std::string png = EncodePng();
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(png.data(), static_cast<std::streamsize>(png.size()));
  });
}

Image Image::DecodePng(std::string_view bytes, const std::string& what) {
  Rgb8Pixels decoded = DecodeRgb8Png(bytes, what);
  Image image(decoded.width, decoded.height);
  image.data_ = std::move(decoded.rgb);
  return image;
}

Image Image::LoadPng(const std::string& path) {
  return DecodePng(ReadWholeFile(path, "PNG image"), "PNG image '" + path + "'");
}

std::string EncodeGrayPng16(const GrayImage& image) {
  FOOTHOLD_CHECK(image.bit_depth == 16 && image.width > 0 && image.height > 0 &&
                     image.width <= kMaxImageSide && image.height <= kMaxImageSide &&
                     image.values.size() == image.pixel_count(),
                 "cannot encode a " << image.width << " x " << image.height << " image of "
                                    << image.bit_depth << " bits with " << image.values.size()
                                    << " values as a 16-bit PNG");
  std::string png = internal::EncodePngGray16(image.width, image.height, image.values.data());
  FOOTHOLD_CHECK(!png.empty(), "16-bit PNG encoding of a " << image.width << " x " << image.height
                                                           << " image failed");
  return png;
}

}  // namespace foothold
