#include "foothold/simulation/terrain_mjcf.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/option_check.h"
#include "mjcf_util.h"

namespace foothold {

namespace {

// The first words of every message of an option check here (option_check.h).
constexpr std::string_view kOwner = "terrain conversion option";

// Half-size of the floor boxes ringing the height field, and their thickness [m]. 50 m is far
// beyond the camera's 5 m range.
constexpr double kFloorRingExtent_m = 50.0;
constexpr double kFloorRingThickness_m = 1.0;

std::string TerrainGeomAttributes(const TerrainMjcfOptions& options) {
  std::ostringstream out;
  out << " group=\"" << kTerrainGeomGroup << "\" contype=\"1\" conaffinity=\"0\" condim=\"3\""
      << " friction=\"" << internal::Num(options.friction) << " 0.005 0.0001\""
      << " rgba=\"0.6 0.55 0.45 1\"";
  return out.str();
}

void AppendBox(std::ostringstream& xml, const std::string& name, double cx, double cy, double cz,
               double hx, double hy, double hz, double yaw_rad, const std::string& attributes) {
  xml << "    <geom name=\"" << name << "\" type=\"box\" pos=\"" << internal::Num(cx) << ' '
      << internal::Num(cy) << ' ' << internal::Num(cz) << "\" size=\"" << internal::Num(hx) << ' '
      << internal::Num(hy) << ' ' << internal::Num(hz) << '"';
  if (yaw_rad != 0.0) {
    xml << " quat=\"" << internal::Num(std::cos(0.5 * yaw_rad)) << " 0 0 "
        << internal::Num(std::sin(0.5 * yaw_rad)) << '"';
  }
  xml << attributes << "/>\n";
}

void AppendPlane(std::ostringstream& xml, double z_m, const std::string& attributes) {
  // size 0 0: an infinite plane (MuJoCo renders and ray-casts it without bounds).
  xml << "    <geom name=\"terrain_floor\" type=\"plane\" pos=\"0 0 " << internal::Num(z_m)
      << "\" size=\"0 0 0.1\"" << attributes << "/>\n";
}

void CheckOptions(const TerrainMjcfOptions& options) {
  RequirePositive(options.hfield_spacing_m, kOwner, "hfield_spacing_m");
  RequirePositive(options.hfield_base_m, kOwner, "hfield_base_m");
  RequirePositive(options.friction, kOwner, "friction");
  if (!(std::isfinite(options.hfield_margin_m) && options.hfield_margin_m >= 0.0)) {
    throw InputError("terrain conversion: hfield_margin_m = " +
                     std::to_string(options.hfield_margin_m) + " must be finite and >= 0");
  }
}

// The floor plane and one box geom per box of positive height.
TerrainMjcf BoxesMjcf(const std::vector<TerrainBox>& boxes, double floor_z,
                      const std::string& attributes) {
  TerrainMjcf out;
  std::ostringstream xml;
  out.kind = "boxes";
  AppendPlane(xml, floor_z, attributes);
  out.geom_count = 1;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const TerrainBox& b = boxes[k];
    if (!(b.height_m > 0.0)) continue;  // a zero-height box adds nothing above the floor
    AppendBox(xml, internal::kTerrainBoxGeomPrefix + std::to_string(k), b.center_W.x(),
              b.center_W.y(), floor_z + 0.5 * b.height_m, 0.5 * b.length_m, 0.5 * b.width_m,
              0.5 * b.height_m, b.yaw_rad, attributes);
    ++out.geom_count;
  }
  out.worldbody_xml = xml.str();
  return out;
}

// The floor plane alone.
TerrainMjcf PlaneMjcf(double floor_z, const std::string& attributes) {
  TerrainMjcf out;
  std::ostringstream xml;
  out.kind = "plane";
  AppendPlane(xml, floor_z, attributes);
  out.geom_count = 1;
  out.worldbody_xml = xml.str();
  return out;
}

// The terrain's height on a grid of ncol x nrow samples h apart from (x0, y0), row-major.
struct HeightSamples {
  double x0{0.0}, y0{0.0}, h{0.0};
  int ncol{0}, nrow{0};
  std::vector<double> z;
  double zmin{0.0}, zmax{0.0};
};

// Samples the height on the grid over the terrain's extent and the margin (at most 25 million
// samples).
HeightSamples SampleHeights(const Terrain& terrain, const TerrainMjcfOptions& options) {
  const Eigen::Vector4d extent = terrain.extent();
  HeightSamples s;
  const double h = options.hfield_spacing_m;
  const double x0 = extent[0] - options.hfield_margin_m;
  const double y0 = extent[2] - options.hfield_margin_m;
  const int ncol =
      static_cast<int>(std::ceil((extent[1] + options.hfield_margin_m - x0) / h - 1e-9)) + 1;
  const int nrow =
      static_cast<int>(std::ceil((extent[3] + options.hfield_margin_m - y0) / h - 1e-9)) + 1;
  if (static_cast<double>(ncol) * static_cast<double>(nrow) > 25e6) {
    std::ostringstream msg;
    msg << "terrain conversion: a height field of " << ncol << " x " << nrow << " samples at " << h
        << " m spacing is too large (at most 25 million)";
    throw InputError(msg.str());
  }
  s.x0 = x0;
  s.y0 = y0;
  s.h = h;
  s.ncol = ncol;
  s.nrow = nrow;
  s.z.resize(static_cast<std::size_t>(ncol) * static_cast<std::size_t>(nrow));
  double zmin = std::numeric_limits<double>::infinity();
  double zmax = -zmin;
  for (int r = 0; r < nrow; ++r) {
    for (int c = 0; c < ncol; ++c) {
      const double zrc = terrain.HeightAt(x0 + c * h, y0 + r * h);
      FOOTHOLD_CHECK(std::isfinite(zrc), "terrain '" << terrain.name() << "' height is " << zrc
                                                     << " at (" << x0 + c * h << ", " << y0 + r * h
                                                     << ")");
      s.z[static_cast<std::size_t>(r) * ncol + c] = zrc;
      zmin = std::min(zmin, zrc);
      zmax = std::max(zmax, zrc);
    }
  }
  s.zmin = zmin;
  s.zmax = zmax;
  return s;
}

// The largest |z - floor_z| of the samples on the grid's border.
double BorderStep(const HeightSamples& s, double floor_z) {
  double border_step = 0.0;
  for (int r = 0; r < s.nrow; ++r) {
    for (int c = 0; c < s.ncol; ++c) {
      if (r == 0 || c == 0 || r == s.nrow - 1 || c == s.ncol - 1) {
        border_step = std::max(border_step,
                               std::abs(s.z[static_cast<std::size_t>(r) * s.ncol + c] - floor_z));
      }
    }
  }
  return border_step;
}

// The floor around the height field [x0, x1] x [y0, y1] (centre cx, cy, half-sizes hx, hy): four
// boxes whose tops are the floor, tiling the plane outside it.
void AppendFloorRing(std::ostringstream& xml, double x0, double y0, double x1, double y1, double cx,
                     double cy, double hx, double hy, double floor_z,
                     const std::string& attributes) {
  const double L = kFloorRingExtent_m;
  const double t = kFloorRingThickness_m;
  const double zc = floor_z - 0.5 * t;
  AppendBox(xml, "terrain_floor_xneg", x0 - 0.5 * L, cy, zc, 0.5 * L, hy + L, 0.5 * t, 0.0,
            attributes);
  AppendBox(xml, "terrain_floor_xpos", x1 + 0.5 * L, cy, zc, 0.5 * L, hy + L, 0.5 * t, 0.0,
            attributes);
  AppendBox(xml, "terrain_floor_yneg", cx, y0 - 0.5 * L, zc, hx, 0.5 * L, 0.5 * t, 0.0, attributes);
  AppendBox(xml, "terrain_floor_ypos", cx, y1 + 0.5 * L, zc, hx, 0.5 * L, 0.5 * t, 0.0, attributes);
}

// The height field of the samples (heights normalised to [0, 1] over [zmin, zmax]) and the floor
// ring around it.
TerrainMjcf HeightFieldMjcf(const HeightSamples& s, double floor_z,
                            const TerrainMjcfOptions& options, const std::string& attributes) {
  TerrainMjcf out;
  std::ostringstream xml;
  const double x0 = s.x0, y0 = s.y0, h = s.h, zmin = s.zmin, zmax = s.zmax;
  const int ncol = s.ncol, nrow = s.nrow;
  out.kind = "hfield";
  out.hfield_nrow = nrow;
  out.hfield_ncol = ncol;
  out.hfield_x0 = x0;
  out.hfield_y0 = y0;
  out.hfield_x1 = x0 + (ncol - 1) * h;
  out.hfield_y1 = y0 + (nrow - 1) * h;
  out.hfield_zmin = zmin;
  out.hfield_zmax = zmax;
  const double span = zmax - zmin;
  out.hfield_data.resize(s.z.size());
  for (std::size_t k = 0; k < s.z.size(); ++k) {
    out.hfield_data[k] = static_cast<float>((s.z[k] - zmin) / span);
  }
  out.hfield_border_step_m = BorderStep(s, floor_z);

  const double hx = 0.5 * (out.hfield_x1 - x0);
  const double hy = 0.5 * (out.hfield_y1 - y0);
  const double cx = x0 + hx;
  const double cy = y0 + hy;
  std::ostringstream asset;
  asset << "    <hfield name=\"terrain_hfield\" nrow=\"" << nrow << "\" ncol=\"" << ncol
        << "\" size=\"" << internal::Num(hx) << ' ' << internal::Num(hy) << ' '
        << internal::Num(span) << ' ' << internal::Num(options.hfield_base_m) << "\"/>\n";
  out.asset_xml = asset.str();
  xml << "    <geom name=\"terrain_hfield\" type=\"hfield\" hfield=\"terrain_hfield\" pos=\""
      << internal::Num(cx) << ' ' << internal::Num(cy) << ' ' << internal::Num(zmin) << '"'
      << attributes << "/>\n";
  AppendFloorRing(xml, x0, y0, out.hfield_x1, out.hfield_y1, cx, cy, hx, hy, floor_z, attributes);
  out.geom_count = 5;
  out.worldbody_xml = xml.str();
  return out;
}

}  // namespace

TerrainMjcf MakeTerrainMjcf(const Terrain& terrain, const TerrainMjcfOptions& options) {
  CheckOptions(options);
  const std::string attributes = TerrainGeomAttributes(options);
  const double floor_z = terrain.floor_height();
  const std::vector<TerrainBox> boxes = terrain.boxes();
  if (!boxes.empty()) return BoxesMjcf(boxes, floor_z, attributes);
  const HeightSamples samples = SampleHeights(terrain, options);
  // A terrain that is the floor everywhere becomes a plane.
  if (samples.zmin == floor_z && samples.zmax == floor_z) return PlaneMjcf(floor_z, attributes);
  return HeightFieldMjcf(samples, floor_z, options, attributes);
}

}  // namespace foothold
