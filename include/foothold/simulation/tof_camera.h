#pragma once
/// @file
/// A time-of-flight (TOF) camera like the paper's (Section 3: "TOF camera is used to perceive
/// terrain information"): a pinhole range camera with the defaults of the MESA Imaging
/// SwissRanger SR4000 data sheet, casting one MuJoCo ray per pixel against the terrain only,
/// with switchable, seeded noise models (docs/SIMULATION.md, "TOF camera").
///
/// Frames: C is the camera's optical frame, origin at the optical centre, z along the optical
/// axis, x to the right of the image and y down it (the usual computer-vision convention). Pixel
/// (u, v) has u = column 0..width-1 (left to right), v = row 0..height-1 (top to bottom).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace foothold {

class World;

/// Camera intrinsics, range limits and mounting on the trunk.
struct TofCameraParams {
  int width_px{176};        ///< Pixels per row (SR4000 data sheet: 176 x 144).
  int height_px{144};       ///< Pixel rows (SR4000 data sheet).
  double hfov_deg{43.6};    ///< Horizontal field of view [deg] (SR4000 data sheet, standard lens).
  double vfov_deg{34.6};    ///< Vertical field of view [deg] (SR4000 data sheet).
  double min_range_m{0.1};  ///< Nearest measurable range [m] (SR4000 data sheet: 0.1-5.0 m).
  double max_range_m{5.0};  ///< Farthest measurable range [m] (SR4000 data sheet, 30 MHz).
  /// Optical centre in the trunk's body frame B (x forward, y left, z up) [m]: 5 cm ahead of the
  /// trunk's front face (a = 0.5007 m, Table 1) and 5 cm above the body centre.
  Eigen::Vector3d p_B_camera{0.55, 0.0, 0.05};
  /// Downward pitch of the optical axis below B's x axis [deg]. 33 deg: with the body 0.62 m up,
  /// the image spans the ground from about 0.55 m to 2.4 m ahead of the camera.
  double pitch_down_deg{33.0};
  /// Yaw of the optical axis from B's x axis towards +y [deg].
  double yaw_deg{0.0};

  /// Pose of the optical frame C in B.
  Eigen::Isometry3d X_B_C() const;
  /// The camera's name in a pose list and in the live map, e.g. "tof 176x144 px 43.6x34.6 deg
  /// 0.1-5 m": frames of one camera share it.
  std::string Name() const;
  /// Throws InputError naming the field when a parameter is out of its domain.
  void Validate() const;
  /// Number of pixels (rays) per frame.
  int pixel_count() const { return width_px * height_px; }
};

/// Noise models, each switchable; all draw from a seeded std::mt19937_64 with the library's own
/// uniform and normal transforms, so a seed reproduces a frame bit for bit.
struct TofNoiseOptions {
  /// Range noise: the measured range is r + N(0, sigma(r)^2) with
  /// sigma(r) = range_sigma0_m + range_sigma2_per_m * r^2. The defaults give the SR4000 data
  /// sheet's repeatability (1 sigma) of 4 mm at 2 m (2 mm + 0.5 mm/m^2 * 4 m^2), growing with
  /// the square of the range like the return amplitude's 1/r^2 fall-off; 14.5 mm at 5 m, still
  /// inside the data sheet's +-1 cm absolute accuracy up to about 3.5 m.
  bool range_noise{false};
  double range_sigma0_m{0.002};
  double range_sigma2_per_m{0.0005};
  /// Mixed ("flying") pixels at depth discontinuities. Neighbouring pixels (4-neighbours) on
  /// one continuous surface seen at an incidence angle up to max_incidence_deg differ in range
  /// by at most about r dtheta tan(max_incidence_deg), dtheta the angular pixel pitch
  /// (fov / pixels); a pixel whose clean range differs from a neighbour's by more than
  /// mixed_jump_m plus that amount sits at a depth discontinuity. It straddles the edge with
  /// probability mixed_probability (one of the two pixels at a jump, on average) and then returns
  /// a range interpolated between foreground and background, r_fg + w (r_bg - r_fg) with
  /// w ~ U(0, 1), along its own ray.
  bool mixed_pixels{false};
  double mixed_jump_m{0.03};
  double mixed_probability{0.5};
  /// Dropouts at grazing incidence: no return when the angle between the ray and the surface
  /// normal exceeds max_incidence_deg (the reflected amplitude, proportional to the cosine of
  /// the incidence angle, falls below the noise floor). max_incidence_deg also sets the mixed
  /// pixels' jump threshold above.
  bool grazing_dropout{false};
  double max_incidence_deg{80.0};

  /// No noise at all (ranges exact; out-of-range pixels are still dropped).
  static TofNoiseOptions None() { return {}; }
  /// Every model on, with the defaults above.
  static TofNoiseOptions All();
  /// Parses a comma list of "none", "range", "mixed", "dropout", "all" (e.g. "range,mixed");
  /// InputError naming `option` for an unknown or empty item.
  static TofNoiseOptions Parse(const std::string& list, const std::string& option);
  /// The enabled models, comma-separated ("none" when none), e.g. "range,mixed".
  std::string EnabledList() const;
  /// Throws InputError naming the field when a parameter is out of its domain.
  void Validate() const;
};

/// What became of one pixel.
enum class TofPixel : std::uint8_t {
  kValid,       ///< A range was measured (possibly with range noise).
  kMixed,       ///< A mixed pixel: a range interpolated across a depth edge.
  kNoReturn,    ///< The ray met no terrain.
  kOutOfRange,  ///< The terrain is nearer than min_range_m or farther than max_range_m.
  kGrazing,     ///< Dropped: incidence angle above max_incidence_deg.
};

/// Pixels without a measurement, by cause.
struct TofDropCounts {
  std::size_t no_return{0};
  std::size_t out_of_range{0};
  std::size_t grazing{0};
  std::size_t total() const { return no_return + out_of_range + grazing; }
  TofDropCounts& operator+=(const TofDropCounts& o) {
    no_return += o.no_return;
    out_of_range += o.out_of_range;
    grazing += o.grazing;
    return *this;
  }
};

/// One captured frame. Buffers are reused by TofCamera::Capture.
struct TofFrame {
  int width_px{0};
  int height_px{0};
  /// Measured range per pixel, row-major (v * width + u) [m]; NaN where nothing was measured.
  std::vector<double> range_m;
  /// Exact range per pixel before noise [m]; NaN where the ray met no terrain.
  std::vector<double> clean_range_m;
  /// Angle between each pixel's ray and the surface normal where it hit [deg]; NaN for no hit.
  std::vector<double> incidence_deg;
  /// Fate of each pixel, row-major.
  std::vector<TofPixel> status;
  /// The measured points in the camera frame C [m], in pixel order (valid and mixed pixels).
  std::vector<Eigen::Vector3d> points_C;
  /// Row-major pixel index of each point in points_C.
  std::vector<int> point_pixel;
  TofDropCounts dropped;
  std::size_t mixed{0};  ///< Number of mixed pixels (included in points_C).
};

/// A pinhole TOF camera. Precomputes the unit ray of every pixel; Capture allocates nothing once
/// the frame's buffers have grown.
class TofCamera {
 public:
  /// Validates `params` (InputError).
  explicit TofCamera(const TofCameraParams& params = {});

  const TofCameraParams& params() const { return params_; }
  /// Unit ray of pixel (u, v) in C: through the pixel centre, (tan_x, tan_y, 1) normalised with
  /// tan_x = tan(hfov/2) ((2u + 1)/width - 1) and tan_y = tan(vfov/2) ((2v + 1)/height - 1).
  const Eigen::Vector3d& Ray_C(int u, int v) const { return rays_C_[v * params_.width_px + u]; }

  /// Captures a frame from camera pose X_W_C (the optical frame in W): one ray per pixel against
  /// the terrain geoms of `world` (the robot is invisible), then the enabled noise models in
  /// this order: out-of-range test on the clean range, grazing dropout, mixed pixels (decided on
  /// clean ranges), range noise. `seed` fixes every random draw of the frame. Noise options are
  /// Validate()d (InputError).
  void Capture(const World& world, const Eigen::Isometry3d& X_W_C, const TofNoiseOptions& noise,
               std::uint64_t seed, TofFrame* frame) const;

 private:
  TofCameraParams params_;
  std::vector<Eigen::Vector3d> rays_C_;
};

}  // namespace foothold
