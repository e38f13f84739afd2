#include "foothold/output/color_map.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "foothold/output/plot_axes.h"

namespace foothold {

namespace {

struct Stop {
  double t;
  Rgb color;
};

// viridis sampled at nine evenly spaced points (the standard #440154 ... #fde725 stops);
// linear interpolation between them stays within a few levels of the full table.
constexpr std::array<Stop, 9> kViridis{{{0.0, {68, 1, 84}},
                                        {0.125, {71, 45, 123}},
                                        {0.25, {59, 82, 139}},
                                        {0.375, {44, 114, 142}},
                                        {0.5, {33, 145, 140}},
                                        {0.625, {40, 174, 128}},
                                        {0.75, {94, 201, 98}},
                                        {0.875, {173, 220, 48}},
                                        {1.0, {253, 231, 37}}}};

// A turbo-like rainbow: dark ends keep both extremes visible on white paper.
constexpr std::array<Stop, 9> kTurbo{{{0.0, {48, 18, 59}},
                                      {0.15, {67, 103, 226}},
                                      {0.3, {40, 187, 236}},
                                      {0.45, {50, 241, 152}},
                                      {0.6, {164, 252, 60}},
                                      {0.72, {237, 208, 58}},
                                      {0.85, {251, 128, 34}},
                                      {0.95, {208, 47, 5}},
                                      {1.0, {122, 4, 3}}}};

template <std::size_t N>
Rgb Interpolate(const std::array<Stop, N>& stops, double t) {
  t = std::clamp(t, 0.0, 1.0);
  for (std::size_t k = 1; k < N; ++k) {
    if (t <= stops[k].t) {
      const double a = (t - stops[k - 1].t) / (stops[k].t - stops[k - 1].t);
      return Blend(stops[k - 1].color, stops[k].color, a);
    }
  }
  return stops[N - 1].color;
}

}  // namespace

Rgb ColorMap(double t, ColorMapKind kind) {
  if (std::isnan(t)) return kInvalidColor;
  switch (kind) {
    case ColorMapKind::kViridis: return Interpolate(kViridis, t);
    case ColorMapKind::kTurbo: return Interpolate(kTurbo, t);
  }
  return kInvalidColor;
}

Rgb ColorMapRange(double value, double min, double max, ColorMapKind kind) {
  if (std::isnan(value)) return kInvalidColor;
  if (!(max > min)) return ColorMap(0.5, kind);
  return ColorMap((value - min) / (max - min), kind);
}

namespace {

struct BarTick {
  double value;
  std::string label;
};

std::vector<BarTick> ColorBarTicks(const ColorBarOptions& options, int bar_height_px) {
  std::vector<BarTick> ticks;
  if (!(options.max > options.min)) {
    ticks.push_back({options.min, FormatTick(options.min, 1e-3)});
    return ticks;
  }
  const int label_height = TextHeight("0", options.label_size);
  const int max_ticks = std::max(2, bar_height_px / (label_height * 3));
  const std::vector<double> values = NiceTicks(options.min, options.max, max_ticks);
  const double step = values.size() > 1 ? values[1] - values[0] : options.max - options.min;
  for (double v : values) ticks.push_back({v, FormatTick(v, step)});
  return ticks;
}

}  // namespace

int ColorBarWidth(const ColorBarOptions& options, int bar_width_px, int bar_height_px) {
  int widest = 0;
  for (const BarTick& t : ColorBarTicks(options, bar_height_px)) {
    widest = std::max(widest, TextWidth(t.label, options.label_size));
  }
  const int with_labels = bar_width_px + 1 + 10 + widest;
  const int title = options.title.empty() ? 0 : TextWidth(options.title, options.label_size);
  return std::max(with_labels, title);
}

int ColorBarTitleHeight(const ColorBarOptions& options) {
  if (options.title.empty()) return 0;
  return TextHeight(options.title, options.label_size) + 12;
}

void DrawColorBar(Canvas& image, const PixelRect& bar, const ColorBarOptions& options) {
  if (bar.empty()) return;
  // Row r (top = 0) shows the value at the row's centre: a one-column raster stretched across.
  Image gradient(1, bar.height);
  for (int r = 0; r < bar.height; ++r) {
    const double t = bar.height == 1 ? 0.5 : 1.0 - (r + 0.5) / bar.height;
    gradient.SetPixel(0, r, ColorMap(t, options.kind));
  }
  image.DrawRaster(gradient,
                   {bar.x - 0.5, bar.y - 0.5, bar.x + bar.width - 0.5, bar.y + bar.height - 0.5});
  image.DrawRect({bar.x - 1, bar.y - 1, bar.width + 2, bar.height + 2}, options.text_color);
  const TextStyle tick_style{options.label_size, TextAlign::kLeft, TextBaseline::kMiddle};
  for (const BarTick& t : ColorBarTicks(options, bar.height)) {
    double frac = 0.5;
    if (options.max > options.min) frac = (t.value - options.min) / (options.max - options.min);
    const int y = bar.y + static_cast<int>(std::lround((1.0 - frac) * bar.height - 0.5));
    image.FillRect({bar.x + bar.width + 1, y, 6, 1}, options.text_color);
    image.DrawText(bar.x + bar.width + 10, y, t.label, options.text_color, tick_style);
  }
  if (!options.title.empty()) {
    const TextStyle title_style{options.label_size, TextAlign::kLeft, TextBaseline::kBottom};
    image.DrawText(bar.x, bar.y - 12, options.title, options.text_color, title_style);
  }
}

}  // namespace foothold
