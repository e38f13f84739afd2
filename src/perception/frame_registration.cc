#include "foothold/perception/frame_registration.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"
#include "foothold/perception/symmetric_eigen3.h"

namespace foothold {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void Require(bool ok, const char* option, double value, const char* what) {
  if (ok) return;
  std::ostringstream out;
  out << "registration option " << option << " must be " << what << ", got " << value;
  throw UsageError(out.str());
}

}  // namespace

void RegistrationOptions::Validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  Require(positive(voxel_m) && voxel_m <= 1.0, "voxel_m", voxel_m, "in (0, 1] m");
  Require(positive(normal_radius_m) && normal_radius_m <= 10.0 * voxel_m, "normal_radius_m",
          normal_radius_m, "in (0, 10 voxel_m] m");
  Require(positive(max_correspondence_m) && max_correspondence_m <= 2.0, "max_correspondence_m",
          max_correspondence_m, "in (0, 2] m");
  Require(positive(tukey_floor_m), "tukey_floor_m", tukey_floor_m, "> 0");
  Require(max_source_points >= 6, "max_source_points", max_source_points, "at least 6");
  Require(max_iterations >= 1 && max_iterations <= 1000, "max_iterations", max_iterations,
          "in [1, 1000]");
  Require(positive(converged_translation_m), "converged_translation_m", converged_translation_m,
          "> 0");
  Require(positive(converged_rotation_deg), "converged_rotation_deg", converged_rotation_deg,
          "> 0");
  Require(min_overlap >= 0.0 && min_overlap <= 1.0, "min_overlap", min_overlap, "in [0, 1]");
  Require(positive(max_rmse_m), "max_rmse_m", max_rmse_m, "> 0");
  Require(positive(max_correction_m), "max_correction_m", max_correction_m, "> 0");
  Require(positive(max_correction_deg), "max_correction_deg", max_correction_deg, "> 0");
  Require(positive(scale_m), "scale_m", scale_m, "> 0");
  Require(positive(scale_deg), "scale_deg", scale_deg, "> 0");
  Require(iterations_per_width >= 1, "iterations_per_width", iterations_per_width, "at least 1");
  Require(coarse_stride >= 1 && coarse_stride <= 64, "coarse_stride", coarse_stride, "in [1, 64]");
  Require(max_surface_variation > 0.0 && max_surface_variation <= 1.0 / 3.0,
          "max_surface_variation", max_surface_variation, "in (0, 1/3]");
  Require(positive(min_information), "min_information", min_information, "> 0");
  Require(positive(residual_sigma_m), "residual_sigma_m", residual_sigma_m, "> 0");
}

namespace {

// Voxel keys: 21 bits per axis, the voxel index plus 2^20. Points within 2^20 - 64 voxels of the
// origin have keys whose neighbours up to 64 voxels away are keys too (no field overflows).
constexpr std::int64_t kKeyOffset = std::int64_t{1} << 20;
constexpr double kMaxVoxelIndex = static_cast<double>(kKeyOffset - 64);
constexpr int kKeyShiftY = 21, kKeyShiftX = 42;  // where the y and x fields start
constexpr std::int64_t kKeyY = std::int64_t{1} << kKeyShiftY;
constexpr std::int64_t kFieldMask = kKeyY - 1;  // one field of a key

// The voxel index of `p` (floor of p / voxel per axis); false when beyond kMaxVoxelIndex.
bool VoxelIndex(const Eigen::Vector3d& p, double voxel, Eigen::Vector3d* c) {
  *c = (p / voxel).array().floor();
  return c->allFinite() && c->cwiseAbs().maxCoeff() <= kMaxVoxelIndex;
}

std::int64_t KeyOf(const Eigen::Vector3d& c) {
  return ((static_cast<std::int64_t>(c.x()) + kKeyOffset) << kKeyShiftX) |
         ((static_cast<std::int64_t>(c.y()) + kKeyOffset) << kKeyShiftY) |
         (static_cast<std::int64_t>(c.z()) + kKeyOffset);
}

constexpr std::int64_t Cube(std::int64_t n) {
  return n * n * n;
}

// Voxels a normal_radius_m disc around a voxel mean can reach, in voxels each way: two means
// within r of each other have keys at most floor(r / voxel) + 1 apart.
int NormalReach(const RegistrationOptions& o) {
  return static_cast<int>(std::floor(o.normal_radius_m / o.voxel_m)) + 1;
}

// The offsets of the voxels that can hold a mean within normal_radius_m
// of a mean in the centre voxel: the two boxes are at least voxel * sqrt(sum of (|d| - 1)^2 over
// |d| > 1) apart.
std::vector<std::array<int, 3>> DiscOffsets(const RegistrationOptions& options) {
  const int reach = NormalReach(options);
  const double r = options.normal_radius_m / options.voxel_m;
  std::vector<std::array<int, 3>> out;
  for (int dx = -reach; dx <= reach; ++dx) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dz = -reach; dz <= reach; ++dz) {
        double gap2 = 0.0;
        for (const int d : {dx, dy, dz}) {
          const double beyond = std::max(0, std::abs(d) - 1);
          gap2 += beyond * beyond;
        }
        if (gap2 <= r * r * (1.0 + 1e-9)) out.push_back({dx, dy, dz});
      }
    }
  }
  return out;
}

// The 27 voxels around each of a brick's 64 as the bricks they are in (by their place among the
// 27 around, ((dx + 1) * 3 + dy + 1) * 3 + dz + 1) and which of their voxels they are.
struct BlockBrick {
  int around;
  std::uint64_t voxels;
};
struct BlockBricks {
  std::array<BlockBrick, 8> brick;
  int count{0};
};
const std::array<BlockBricks, 64> kBlockBricks = [] {
  std::array<BlockBricks, 64> out{};
  for (int in = 0; in < 64; ++in) {
    std::array<std::uint64_t, 27> voxels{};
    const int x = in >> 4, y = (in >> 2) & 3, z = in & 3;
    for (int i = x - 1; i <= x + 1; ++i) {
      for (int j = y - 1; j <= y + 1; ++j) {
        for (int k = z - 1; k <= z + 1; ++k) {
          voxels[(((i >> 2) + 1) * 3 + ((j >> 2) + 1)) * 3 + ((k >> 2) + 1)] |=
              std::uint64_t{1} << ((((i & 3) << 2) | (j & 3)) << 2 | (k & 3));
        }
      }
    }
    for (int a = 0; a < 27; ++a) {
      if (voxels[a] != 0) out[in].brick[out[in].count++] = {a, voxels[a]};
    }
  }
  return out;
}();

// The normal of the PCA of the points `means` (about any origin) when they form a plane
// (max_surface_variation), else none.
std::optional<Eigen::Vector3d> PlaneNormal(const Eigen::Vector3d* means, int count,
                                           double max_surface_variation) {
  if (count < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < count; ++k) mean += means[k];
  mean /= static_cast<double>(count);
  double a00 = 0.0, a01 = 0.0, a02 = 0.0, a11 = 0.0, a12 = 0.0, a22 = 0.0;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d d = means[k] - mean;
    a00 += d.x() * d.x();
    a01 += d.x() * d.y();
    a02 += d.x() * d.z();
    a11 += d.y() * d.y();
    a12 += d.y() * d.z();
    a22 += d.z() * d.z();
  }
  const internal::SymmetricEigen3Result eig =
      internal::SolveSymmetricEigen3(a00, a01, a02, a11, a12, a22);
  if (!(eig.l2 > 1e-9 * std::max(eig.l3, 1e-12))) return std::nullopt;  // collinear, one spot
  if (eig.l1 > max_surface_variation * (eig.l1 + eig.l2 + eig.l3)) {
    return std::nullopt;  // an edge, a corner, a streak
  }
  return eig.v1;
}

}  // namespace

// The voxels: per voxel (in the order they were added) the sum and count of its points, its mean
// and its normal. A normal is computed when a query first needs it (the voxel is nearer than
// the answer) and kept until an Add changes a voxel within reach of it. The voxels are found
// through bricks of 4^3, each the indices of its voxels and the bricks around it; an
// open-addressing table (linear probing, at most half full) maps a brick's key to the brick.
struct RegistrationTarget::Voxels {
  static constexpr int kBrickBits = 2;
  static constexpr std::int64_t kBrickSide = std::int64_t{1} << kBrickBits;
  static constexpr int kBrickVoxels = 64;
  static constexpr std::int64_t kEmpty = -1;  // keys are non-negative
  // What is known of a voxel's normal.
  enum class Normal : std::uint8_t { kStale, kPlane, kNone };
  struct Brick {
    std::array<std::int32_t, kBrickVoxels> voxel;  // by InBrick; -1: none
    std::array<std::int32_t, 27> near;  // the bricks around, by Around(dx, dy, dz); -1: none
    std::uint64_t occupied{0};          // bit InBrick: voxel >= 0
    std::int64_t key{kEmpty};
    std::uint32_t changed{0};  // the Add that last changed one of its voxels
    std::uint32_t staled{0};   // the Add that last marked its normals stale
  };
  static const Brick kNoBrick;  // the brick of no voxels
  struct Slot {
    std::int64_t key{kEmpty};
    std::int32_t brick{-1};
  };
  // The voxel a query point is in (its key) and that voxel's brick (-1: none); the centre of the
  // block of 27 voxels a query looks at first.
  struct Block {
    std::int64_t key{kEmpty};
    std::int32_t home{-1};
  };
  // The answer of a query: the voxel (-1: none), the nearest other voxel that may have a plane
  // (-1: none), and a lower bound on the distance from the query point of every voxel with a
  // plane but those two.
  struct Answer {
    std::int32_t voxel{-1}, second{-1};
    double rest_m{0.0};
  };
  struct Search;
  // For a place in a brick, a brick around (its index in `around`) that the place's disc
  // (DiscOffsets) reaches, and which of its voxels it reaches.
  struct DiscBrick {
    std::int32_t around;
    std::uint64_t voxels;
  };

  explicit Voxels(const RegistrationOptions& options)
      : reach_bricks((NormalReach(options) + kBrickSide - 1) / kBrickSide),
        around(static_cast<std::size_t>(Cube(2 * reach_bricks + 1))),
        max_surface_variation(options.max_surface_variation),
        normal_r2(options.normal_radius_m * options.normal_radius_m),
        scratch(DiscOffsets(options).size()) {
    MakeDiscBricks(DiscOffsets(options));
  }

  // Key arithmetic: a brick's key from its coordinates (voxel fields >> kBrickBits), a voxel's
  // brick, a voxel's place in its brick, a brick's place among the 27 around one (`near`).
  static std::int64_t BrickKey(std::int64_t bx, std::int64_t by, std::int64_t bz) {
    return (bx << kKeyShiftX) | (by << kKeyShiftY) | bz;
  }
  static std::int64_t BrickOf(std::int64_t key) {
    return BrickKey((key >> kKeyShiftX) >> kBrickBits,
                    ((key >> kKeyShiftY) & kFieldMask) >> kBrickBits,
                    (key & kFieldMask) >> kBrickBits);
  }
  static int InBrick(std::int64_t x, std::int64_t y, std::int64_t z) {
    const std::int64_t m = kBrickSide - 1;
    return static_cast<int>((((x & m) << kBrickBits) | (y & m)) << kBrickBits | (z & m));
  }
  static int InBrick(std::int64_t key) {
    return InBrick(key >> kKeyShiftX, (key >> kKeyShiftY) & kFieldMask, key & kFieldMask);
  }
  static int Around(int dx, int dy, int dz) { return ((dx + 1) * 3 + (dy + 1)) * 3 + (dz + 1); }

  // The table.
  std::size_t Home(std::int64_t brick_key) const {
    const std::uint64_t h = static_cast<std::uint64_t>(brick_key) * 0x9E3779B97F4A7C15ull;
    return static_cast<std::size_t>(h ^ (h >> 29)) & (slots.size() - 1);
  }
  std::int32_t FindBrick(std::int64_t brick_key) const {
    for (std::size_t i = Home(brick_key);; i = (i + 1) & (slots.size() - 1)) {
      const Slot& s = slots[i];
      if (s.key == brick_key) return s.brick;
      if (s.key == kEmpty) return -1;
    }
  }
  // The brick (dx, dy, dz) bricks from brick b: through its links when adjacent.
  std::int32_t BrickNear(std::int32_t b, std::int64_t dx, std::int64_t dy, std::int64_t dz) const {
    if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) <= 1) {
      return bricks[b]
          .near[Around(static_cast<int>(dx), static_cast<int>(dy), static_cast<int>(dz))];
    }
    const std::int64_t k = bricks[b].key;
    return FindBrick(BrickKey((k >> kKeyShiftX) + dx, ((k >> kKeyShiftY) & kFieldMask) + dy,
                              (k & kFieldMask) + dz));
  }
  // The capacity of `other`'s arrays, so that a copy grows as the original does.
  void ReserveLike(const Voxels& other) {
    bricks.reserve(other.bricks.capacity());
    sum.reserve(other.sum.capacity());
    count.reserve(other.count.capacity());
    mean.reserve(other.mean.capacity());
    normal.reserve(other.normal.capacity());
    state.reserve(other.state.capacity());
    brick_of.reserve(other.brick_of.capacity());
    place.reserve(other.place.capacity());
    added.reserve(other.added.capacity());
  }

  // Adding points.
  std::int32_t InsertBrick(std::int64_t brick_key);
  void LinkBrick(std::int32_t b);
  void Grow();
  std::int32_t InsertVoxel(std::int64_t key);
  void Accumulate(const Eigen::Vector3d& p, std::int64_t key);
  void MarkStaleAround(std::int32_t b);
  void Refresh();
  // Normals.
  void MakeDiscBricks(const std::vector<std::array<int, 3>>& disc);
  void LoadAround(std::int32_t home);
  int GatherDisc(std::int32_t v);
  bool HasPlane(std::int32_t v);
  // Queries.
  void Examine(const std::int32_t* voxel, int count, Search* s);
  void ExamineBrick(std::int32_t b, std::uint64_t voxels, Search* s);
  std::int32_t BrickAround(const Block& block, int around) const;
  void ExamineBlock(const Block& block, Search* s);
  double BrickGap2(std::int64_t bx, std::int64_t by, std::int64_t bz, const Eigen::Vector3d& p,
                   double voxel_m) const;
  void SearchBricks(double voxel_m, const Block& block, Search* s);
  Answer Nearest(const Eigen::Vector3d& p, double voxel_m, double max_d2, std::int32_t start,
                 double margin, Block* block);

  // The table and the bricks.
  std::vector<Slot> slots = std::vector<Slot>(256);  // a power of two
  std::vector<Brick> bricks;
  // Per voxel, in the order added.
  std::vector<Eigen::Vector3d> sum;
  std::vector<std::int32_t> count;
  std::vector<Eigen::Vector3d> mean;  // sum / count after every Add
  std::vector<Eigen::Vector3d> normal;
  std::vector<Normal> state;
  std::vector<std::int32_t> brick_of;
  std::vector<std::uint8_t> place;   // InBrick
  std::vector<std::uint32_t> added;  // the Add that last gave it points
  // Adding points: the Add calls that added points, the voxels and bricks the current one changed
  // and the brick of its last point.
  std::uint32_t adds{0};
  std::vector<std::int32_t> dirty;
  std::vector<std::int32_t> changed_bricks;
  std::int64_t last_brick_key{kEmpty};
  std::int32_t last_brick{-1};
  // Normals: disc_bricks by place in a brick, the bricks a disc can reach each way, the bricks
  // around the voxel whose normal is computed and the means of its disc.
  std::array<std::vector<DiscBrick>, kBrickVoxels> disc_bricks;
  std::int64_t reach_bricks;
  std::vector<const Brick*> around;
  double max_surface_variation, normal_r2;
  std::vector<Eigen::Vector3d> scratch;
};

// Stands in for the bricks that do not exist.
const RegistrationTarget::Voxels::Brick RegistrationTarget::Voxels::kNoBrick = [] {
  Brick b;
  b.voxel.fill(-1);
  b.near.fill(-1);
  return b;
}();

std::int32_t RegistrationTarget::Voxels::InsertBrick(std::int64_t brick_key) {
  if (2 * (bricks.size() + 1) > slots.size()) Grow();
  for (std::size_t i = Home(brick_key);; i = (i + 1) & (slots.size() - 1)) {
    Slot& s = slots[i];
    if (s.key == brick_key) return s.brick;
    if (s.key == kEmpty) {
      const auto b = static_cast<std::int32_t>(bricks.size());
      s = {brick_key, b};
      Brick& brick = bricks.emplace_back();
      brick.voxel.fill(-1);
      brick.near.fill(-1);
      brick.key = brick_key;
      LinkBrick(b);
      return b;
    }
  }
}

// Links a new brick with the bricks around it, both ways.
void RegistrationTarget::Voxels::LinkBrick(std::int32_t b) {
  const std::int64_t k = bricks[b].key;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const std::int32_t n = FindBrick(BrickKey(
            (k >> kKeyShiftX) + dx, ((k >> kKeyShiftY) & kFieldMask) + dy, (k & kFieldMask) + dz));
        if (n < 0) continue;
        bricks[b].near[Around(dx, dy, dz)] = n;
        bricks[n].near[Around(-dx, -dy, -dz)] = b;
      }
    }
  }
}

void RegistrationTarget::Voxels::Grow() {
  std::vector<Slot> old(2 * slots.size());
  old.swap(slots);
  for (const Slot& s : old) {
    if (s.key == kEmpty) continue;
    std::size_t i = Home(s.key);
    while (slots[i].key != kEmpty) i = (i + 1) & (slots.size() - 1);
    slots[i] = s;
  }
}

// The voxel of `key`, added empty when new.
std::int32_t RegistrationTarget::Voxels::InsertVoxel(std::int64_t key) {
  // Consecutive points of a frame mostly fall into the same brick.
  const std::int64_t brick_key = BrickOf(key);
  if (brick_key != last_brick_key) {
    last_brick_key = brick_key;
    last_brick = InsertBrick(brick_key);
  }
  const std::int32_t b = last_brick;
  const int in = InBrick(key);
  std::int32_t& v = bricks[b].voxel[in];
  if (v >= 0) return v;
  v = static_cast<std::int32_t>(mean.size());
  bricks[b].occupied |= std::uint64_t{1} << in;
  sum.emplace_back(Eigen::Vector3d::Zero());
  count.push_back(0);
  mean.emplace_back(Eigen::Vector3d::Zero());
  normal.emplace_back(Eigen::Vector3d::Zero());
  state.push_back(Normal::kStale);
  brick_of.push_back(b);
  place.push_back(static_cast<std::uint8_t>(in));
  added.push_back(0);
  return v;
}

void RegistrationTarget::Voxels::Accumulate(const Eigen::Vector3d& p, std::int64_t key) {
  const std::int32_t v = InsertVoxel(key);
  sum[v] += p;
  ++count[v];
  if (added[v] != adds) {
    added[v] = adds;
    dirty.push_back(v);
  }
}

// Marks stale the normals of every voxel in the bricks a disc from brick b can reach.
void RegistrationTarget::Voxels::MarkStaleAround(std::int32_t b) {
  const std::int64_t r = reach_bricks;
  for (std::int64_t dx = -r; dx <= r; ++dx) {
    for (std::int64_t dy = -r; dy <= r; ++dy) {
      for (std::int64_t dz = -r; dz <= r; ++dz) {
        const std::int32_t n = BrickNear(b, dx, dy, dz);
        if (n < 0 || bricks[n].staled == adds) continue;
        Brick& brick = bricks[n];
        brick.staled = adds;
        for (std::uint64_t bits = brick.occupied; bits != 0; bits &= bits - 1) {
          state[brick.voxel[std::countr_zero(bits)]] = Normal::kStale;
        }
      }
    }
  }
}

// After an Add: the means of the voxels it gave points, and the normals they can change marked
// stale.
void RegistrationTarget::Voxels::Refresh() {
  changed_bricks.clear();
  for (const std::int32_t v : dirty) {
    mean[v] = sum[v] / static_cast<double>(count[v]);
    Brick& brick = bricks[brick_of[v]];
    if (brick.changed == adds) continue;
    brick.changed = adds;
    changed_bricks.push_back(brick_of[v]);
  }
  for (const std::int32_t b : changed_bricks) MarkStaleAround(b);
  dirty.clear();
}

// disc_bricks from the disc's offsets (DiscOffsets).
void RegistrationTarget::Voxels::MakeDiscBricks(const std::vector<std::array<int, 3>>& disc) {
  const std::int64_t r = reach_bricks, side = 2 * r + 1;
  for (int in = 0; in < kBrickVoxels; ++in) {
    std::vector<std::uint64_t> voxels(static_cast<std::size_t>(side * side * side), 0);
    const int m = static_cast<int>(kBrickSide) - 1;
    const int xyz[3] = {in >> (2 * kBrickBits), (in >> kBrickBits) & m, in & m};
    for (const std::array<int, 3>& d : disc) {
      std::int64_t a = 0;
      for (int axis = 0; axis < 3; ++axis) a = a * side + ((xyz[axis] + d[axis]) >> kBrickBits) + r;
      voxels[static_cast<std::size_t>(a)] |=
          std::uint64_t{1} << InBrick(xyz[0] + d[0], xyz[1] + d[1], xyz[2] + d[2]);
    }
    for (std::size_t a = 0; a < voxels.size(); ++a) {
      if (voxels[a] != 0) disc_bricks[in].push_back({static_cast<std::int32_t>(a), voxels[a]});
    }
  }
}

// The bricks a disc from brick `home` can reach into `around` (kNoBrick: none).
void RegistrationTarget::Voxels::LoadAround(std::int32_t home) {
  const std::int64_t r = reach_bricks;
  std::size_t a = 0;
  for (std::int64_t dx = -r; dx <= r; ++dx) {
    for (std::int64_t dy = -r; dy <= r; ++dy) {
      for (std::int64_t dz = -r; dz <= r; ++dz, ++a) {
        const std::int32_t b = BrickNear(home, dx, dy, dz);
        around[a] = b < 0 ? &kNoBrick : &bricks[b];
      }
    }
  }
}

// The means within normal_radius_m of voxel v's mean (v's own included), less v's mean, into
// scratch; returns how many. Only the voxels that exist in the bricks the disc reaches are
// looked at.
int RegistrationTarget::Voxels::GatherDisc(std::int32_t v) {
  LoadAround(brick_of[v]);
  const Eigen::Vector3d& centre = mean[v];
  int n = 0;
  for (const DiscBrick& disc : disc_bricks[place[v]]) {
    const Brick& brick = *around[static_cast<std::size_t>(disc.around)];
    for (std::uint64_t bits = brick.occupied & disc.voxels; bits != 0; bits &= bits - 1) {
      const Eigen::Vector3d d = mean[brick.voxel[std::countr_zero(bits)]] - centre;
      scratch[n] = d;
      n += d.squaredNorm() <= normal_r2 ? 1 : 0;
    }
  }
  return n;
}

// Whether voxel v's neighbourhood is a plane; computes its normal first when stale.
bool RegistrationTarget::Voxels::HasPlane(std::int32_t v) {
  if (state[v] == Normal::kStale) {
    const std::optional<Eigen::Vector3d> n =
        PlaneNormal(scratch.data(), GatherDisc(v), max_surface_variation);
    state[v] = n ? Normal::kPlane : Normal::kNone;
    normal[v] = n.value_or(Eigen::Vector3d::Zero());
  }
  return state[v] == Normal::kPlane;
}

// A search for the voxel with a plane nearest to p, nearer than sqrt(max_d2): the best so far,
// the nearest other voxel seen that may have a plane, and a lower bound on the distance of every
// other plane. Beyond the best, the search looks on by `margin`, so that the bound proves the
// answer for points near p (SourceQueries).
struct RegistrationTarget::Voxels::Search {
  Eigen::Vector3d p;
  double max_d2, margin;
  std::int32_t best{-1};
  double best_d2{kInf};  // best's squared distance
  std::int32_t second{-1};
  double second_d2{kInf};
  double rest_d2{kInf};  // no plane but best and second seen so far is nearer than this
  // The squared radius within which the voxels still matter.
  double Limit() const {
    if (best < 0) return max_d2;
    const double r = std::sqrt(best_d2) + margin;
    return std::min(max_d2, r * r);
  }
  // Voxel v at squared distance d2, which may have a plane and is not the best.
  void Other(double d2, std::int32_t v) {
    if (d2 < second_d2) {
      rest_d2 = std::min(rest_d2, second_d2);
      second = v;
      second_d2 = d2;
    } else {
      rest_d2 = std::min(rest_d2, d2);
    }
  }
};

// Looks at `count` voxels (at most 64): the nearest with a plane that beats the search's best
// becomes it (nearest first, so that only the normals of the voxels nearer than the answer are
// computed); the others within the search's limit bound the other planes (those known to have
// none aside).
void RegistrationTarget::Voxels::Examine(const std::int32_t* voxel, int count, Search* s) {
  std::array<double, kBrickVoxels> d2;
  for (int i = 0; i < count; ++i) d2[i] = (mean[voxel[i]] - s->p).squaredNorm();
  for (;;) {
    int nearest = -1;
    double nearest_d2 = std::min(s->best_d2, s->max_d2);
    for (int i = 0; i < count; ++i) {
      if (d2[i] < nearest_d2 && voxel[i] != s->best) {
        nearest = i;
        nearest_d2 = d2[i];
      }
    }
    if (nearest < 0) break;
    d2[nearest] = kInf;  // looked at
    if (!HasPlane(voxel[nearest])) continue;
    if (s->best >= 0) s->Other(s->best_d2, s->best);
    s->best = voxel[nearest];
    s->best_d2 = nearest_d2;
    break;
  }
  const double limit = s->Limit();
  for (int i = 0; i < count; ++i) {
    if (d2[i] < limit && voxel[i] != s->best && state[voxel[i]] != Normal::kNone) {
      s->Other(d2[i], voxel[i]);
    }
  }
}

// Examines the voxels of brick b that `voxels` (bits by InBrick) selects.
void RegistrationTarget::Voxels::ExamineBrick(std::int32_t b, std::uint64_t voxels, Search* s) {
  const Brick& brick = bricks[b];
  std::array<std::int32_t, kBrickVoxels> voxel;
  int count = 0;
  for (std::uint64_t bits = brick.occupied & voxels; bits != 0; bits &= bits - 1) {
    voxel[count++] = brick.voxel[std::countr_zero(bits)];
  }
  Examine(voxel.data(), count, s);
}

// The brick `around` (by Around) from the block's voxel's brick, -1: none.
std::int32_t RegistrationTarget::Voxels::BrickAround(const Block& block, int around) const {
  if (block.home >= 0) return bricks[block.home].near[around];
  const std::int64_t k = block.key;
  return FindBrick(BrickKey(((k >> kKeyShiftX) >> kBrickBits) + around / 9 - 1,
                            (((k >> kKeyShiftY) & kFieldMask) >> kBrickBits) + around / 3 % 3 - 1,
                            ((k & kFieldMask) >> kBrickBits) + around % 3 - 1));
}

// Examines the 27 voxels around the block's.
void RegistrationTarget::Voxels::ExamineBlock(const Block& block, Search* s) {
  std::array<std::int32_t, 27> voxel;
  int count = 0;
  const BlockBricks& near = kBlockBricks[InBrick(block.key)];
  for (int k = 0; k < near.count; ++k) {
    const std::int32_t b = BrickAround(block, near.brick[k].around);
    if (b < 0) continue;
    const Brick& brick = bricks[b];
    for (std::uint64_t bits = brick.occupied & near.brick[k].voxels; bits != 0; bits &= bits - 1) {
      voxel[count++] = brick.voxel[std::countr_zero(bits)];
    }
  }
  Examine(voxel.data(), count, s);
}

// The squared distance from p to the box of the brick at (bx, by, bz) (key fields); infinite
// beyond the key range (no voxels there).
double RegistrationTarget::Voxels::BrickGap2(std::int64_t bx, std::int64_t by, std::int64_t bz,
                                             const Eigen::Vector3d& p, double v) const {
  const double brick_m = v * kBrickSide;
  const std::array<std::int64_t, 3> b = {bx, by, bz};
  double gap2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (b[a] < 0 || b[a] > (kFieldMask >> kBrickBits)) return kInf;
    const double lo = static_cast<double>((b[a] << kBrickBits) - kKeyOffset) * v;
    const double gap = std::max({0.0, lo - p[a], p[a] - (lo + brick_m)});
    gap2 += gap * gap;
  }
  return gap2;
}

// Continues the search in the bricks its limit reaches (the block's voxels already examined):
// the bricks around the block's through its links when the limit reaches no farther, else those
// of the cube of bricks around it that the limit reaches (every brick when the cube holds more
// bricks than the map).
void RegistrationTarget::Voxels::SearchBricks(double v, const Block& block, Search* s) {
  const double reach_bricks = std::ceil(std::sqrt(s->Limit()) / (v * kBrickSide)),
               span = 2.0 * reach_bricks + 1.0;
  const auto gap_of = [&](std::int32_t b) {
    const std::int64_t k = bricks[b].key;
    return BrickGap2(k >> kKeyShiftX, (k >> kKeyShiftY) & kFieldMask, k & kFieldMask, s->p, v);
  };
  if (block.home >= 0 && reach_bricks <= 1.0) {
    std::array<std::uint64_t, 27> examined{};
    const BlockBricks& near = kBlockBricks[InBrick(block.key)];
    for (int k = 0; k < near.count; ++k) examined[near.brick[k].around] = near.brick[k].voxels;
    const std::array<std::int32_t, 27>& around = bricks[block.home].near;
    for (int a = 0; a < 27; ++a) {
      if (around[a] >= 0 && gap_of(around[a]) < s->Limit()) {
        ExamineBrick(around[a], ~examined[a], s);
      }
    }
  } else if (span * span * span <= static_cast<double>(bricks.size())) {
    const auto reach = static_cast<std::int64_t>(reach_bricks);  // below the cube root of bricks
    const std::int64_t k = block.key, hx = (k >> kKeyShiftX) >> kBrickBits,
                       hy = ((k >> kKeyShiftY) & kFieldMask) >> kBrickBits,
                       hz = (k & kFieldMask) >> kBrickBits;
    for (std::int64_t x = hx - reach; x <= hx + reach; ++x) {
      for (std::int64_t y = hy - reach; y <= hy + reach; ++y) {
        for (std::int64_t z = hz - reach; z <= hz + reach; ++z) {
          if (BrickGap2(x, y, z, s->p, v) >= s->Limit()) continue;
          const std::int32_t b = FindBrick(BrickKey(x, y, z));
          if (b >= 0) ExamineBrick(b, ~std::uint64_t{0}, s);
        }
      }
    }
  } else {
    for (const Slot& slot : slots) {
      if (slot.key != kEmpty && gap_of(slot.brick) < s->Limit()) {
        ExamineBrick(slot.brick, ~std::uint64_t{0}, s);
      }
    }
  }
  s->rest_d2 = std::min(s->rest_d2, s->Limit());  // nothing beyond was looked at
}

// The voxel with a plane nearest to p nearer than sqrt(max_d2) (-1: none) and a lower bound on
// the distance of every other plane, from `start` (a voxel with a plane, or -1): from the 27
// voxels around p (`block`, loaded unless it holds them) when they decide, else from the bricks
// around.
RegistrationTarget::Voxels::Answer RegistrationTarget::Voxels::Nearest(const Eigen::Vector3d& p,
                                                                       double v, double max_d2,
                                                                       std::int32_t start,
                                                                       double margin,
                                                                       Block* block) {
  Search s{p, max_d2, margin};
  if (start >= 0) {
    const double d2 = (mean[start] - p).squaredNorm();
    if (d2 < max_d2) {
      s.best = start;
      s.best_d2 = d2;
    }
  }
  const Eigen::Vector3d c = (p / v).array().floor();  // p is within the key range
  const std::int64_t key = KeyOf(c);
  if (block->key != key) *block = {key, FindBrick(BrickOf(key))};
  ExamineBlock(*block, &s);
  // The 27 voxels around p decide when what they hold is nearer than the block's boundary: every
  // point outside them is at least `guard` from p.
  const Eigen::Array3d in = p.array() - c.array() * v;  // p's place within its voxel, [0, v)
  const double guard = v + std::max(0.0, in.min(v - in).minCoeff()) - 1e-9;  // 1 nm: rounding
  if (s.Limit() > guard * guard) {
    SearchBricks(v, *block, &s);
  } else {
    s.rest_d2 = std::min(s.rest_d2, s.Limit());  // nothing beyond was looked at
  }
  if (s.best < 0) return {};
  return {s.best, s.second, std::sqrt(s.rest_d2)};
}

RegistrationTarget::RegistrationTarget(const RegistrationOptions& options) : options_(options) {
  options_.Validate();
  voxels_ = std::make_unique<Voxels>(options_);
}
RegistrationTarget::~RegistrationTarget() = default;
RegistrationTarget::RegistrationTarget(const RegistrationTarget& other)
    : options_(other.options_),
      voxels_(other.voxels_ ? std::make_unique<Voxels>(*other.voxels_) : nullptr),
      skipped_(other.skipped_) {
  if (voxels_) voxels_->ReserveLike(*other.voxels_);
}
RegistrationTarget& RegistrationTarget::operator=(const RegistrationTarget& other) {
  if (this != &other) *this = RegistrationTarget(other);
  return *this;
}
RegistrationTarget::RegistrationTarget(RegistrationTarget&&) noexcept = default;
RegistrationTarget& RegistrationTarget::operator=(RegistrationTarget&&) noexcept = default;

std::size_t RegistrationTarget::size() const {
  return voxels_ ? voxels_->mean.size() : 0;
}

void RegistrationTarget::Add(const std::vector<Eigen::Vector3d>& points_W) {
  Voxels& voxels = *voxels_;
  ++voxels.adds;
  for (const Eigen::Vector3d& p : points_W) {
    Eigen::Vector3d c;
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e4 || !VoxelIndex(p, options_.voxel_m, &c)) {
      ++skipped_;
      continue;
    }
    voxels.Accumulate(p, KeyOf(c));
  }
  voxels.Refresh();
}

bool RegistrationTarget::Nearest(const Eigen::Vector3d& p_W, double max_distance_m,
                                 Eigen::Vector3d* q_W, Eigen::Vector3d* n_W) const {
  Voxels& voxels = *voxels_;
  Eigen::Vector3d c;
  if (!(max_distance_m > 0.0)) return false;
  if (!VoxelIndex(p_W, options_.voxel_m, &c)) return false;  // no voxel is there (Add)
  Voxels::Block block;
  const std::int32_t v =
      voxels.Nearest(p_W, options_.voxel_m, max_distance_m * max_distance_m, -1, 0.0, &block).voxel;
  if (v < 0) return false;
  *q_W = voxels.mean[v];
  *n_W = voxels.normal[v];
  return true;
}

std::vector<RegistrationTarget::Plane> RegistrationTarget::Planes() const {
  Voxels& voxels = *voxels_;
  std::vector<Plane> out;
  for (std::int32_t v = 0; v < static_cast<std::int32_t>(voxels.mean.size()); ++v) {
    if (voxels.HasPlane(v)) out.push_back({voxels.mean[v], voxels.normal[v]});
  }
  return out;
}

// The queries of one registration (the target does not change between them): per source point,
// its last answer, the nearest other voxel that may have a plane, the point they were found for
// and the bound on every other plane's distance from there. A point that moved by d from there
// is answered by the nearer of those two while it is nearer than the bound less d (no other
// plane can have come nearer); else it is searched again, from its last answer.
class RegistrationTarget::SourceQueries {
 public:
  SourceQueries(const RegistrationTarget& target, std::size_t points)
      : target_(target), last_(points), blocks_(points) {}
  // RegistrationTarget::Nearest for source point i at p_W.
  // A point that is to keep its answer while it moves a little (`keep`) is searched a little
  // past the answer (kMarginVoxels), so that the answer's lead is known.
  bool Nearest(std::size_t i, const Eigen::Vector3d& p_W, double max_distance_m, bool keep,
               Eigen::Vector3d* q_W, Eigen::Vector3d* n_W) {
    if (!(max_distance_m > 0.0)) return false;
    Voxels& voxels = *target_.voxels_;
    const double max_d2 = max_distance_m * max_distance_m;
    Last& last = last_[i];
    std::int32_t v = Proven(last, p_W, max_d2);
    if (v == kUnknown) {
      Eigen::Vector3d c;
      if (!VoxelIndex(p_W, target_.options_.voxel_m, &c)) return false;  // no voxel is there
      // From its last answer, else from the last answer found (for a point near the last one).
      const std::int32_t start = last.voxel >= 0 ? last.voxel : previous_;
      const double margin = keep ? kMarginVoxels * target_.options_.voxel_m : 0.0;
      const Voxels::Answer a =
          voxels.Nearest(p_W, target_.options_.voxel_m, max_d2, start, margin, &blocks_[i]);
      last = {p_W, a.voxel, a.second, a.rest_m};
      v = a.voxel;
    }
    if (v < 0) return false;
    previous_ = v;
    *q_W = voxels.mean[v];
    *n_W = voxels.normal[v];
    return true;
  }

 private:
  // How far past its answer a search looks, in voxels: the bound it leaves lets the point move
  // by about half of it.
  static constexpr double kMarginVoxels = 0.25;
  static constexpr std::int32_t kUnknown = -2;
  struct Last {
    Eigen::Vector3d p{Eigen::Vector3d::Constant(kInf)};
    std::int32_t voxel{-1}, second{-1};
    double rest_m{0.0};
  };
  // The answer at p that `last` proves, else kUnknown: the nearer of last's voxel and second
  // that has a plane, when it is nearer than max and than every other plane can be (1 nm:
  // rounding).
  std::int32_t Proven(const Last& last, const Eigen::Vector3d& p, double max_d2) const {
    if (last.voxel < 0) return kUnknown;
    Voxels& voxels = *target_.voxels_;
    std::int32_t v = last.voxel;
    double d2 = (voxels.mean[v] - p).squaredNorm();
    if (last.second >= 0) {
      const double second_d2 = (voxels.mean[last.second] - p).squaredNorm();
      if (second_d2 < d2 && voxels.HasPlane(last.second)) {
        v = last.second;
        d2 = second_d2;
      }
    }
    const double bound = last.rest_m - (p - last.p).norm() - 1e-9;
    return d2 < max_d2 && bound > 0.0 && d2 < bound * bound ? v : kUnknown;
  }
  const RegistrationTarget& target_;
  std::vector<Last> last_;
  std::vector<Voxels::Block> blocks_;  // the voxel of each point's last search and its brick
  std::int32_t previous_{-1};          // the last answer
};

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Every k-th finite point of the frame, so that at most max_points remain.
std::vector<Eigen::Vector3d> SampleSource(const std::vector<Eigen::Vector3d>& points_C,
                                          int max_points) {
  std::size_t finite = 0;
  for (const Eigen::Vector3d& p : points_C) finite += p.allFinite() ? 1 : 0;
  const auto cap = static_cast<std::size_t>(max_points);
  const std::size_t stride = std::max<std::size_t>(1, (finite + cap - 1) / cap);
  std::vector<Eigen::Vector3d> source;
  std::size_t seen = 0;
  for (const Eigen::Vector3d& p : points_C) {
    if (!p.allFinite()) continue;
    if (seen++ % stride == 0) source.push_back(p);
  }
  return source;
}

// The Tukey-weighted normal equations of the point-to-plane residuals n . (X p - q) at the pose
// (R, t), in the scaled units S (rotation about the camera centre / scale_deg, translation /
// scale_m), and the inliers (|r| below the kernel) with their squared residuals; of every
// `stride`-th source point, q and n from nearest(i, p, &q, &n) for source point i at p.
struct NormalEquations {
  Matrix6d H{Matrix6d::Zero()};
  Vector6d g{Vector6d::Zero()};
  int inliers{0};
  double squared{0.0};
};

template <class NearestOf>
NormalEquations Linearise(NearestOf& nearest, const std::vector<Eigen::Vector3d>& source,
                          const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double kernel,
                          const Vector6d& scale, std::size_t stride = 1) {
  NormalEquations out;
  for (std::size_t i = 0; i < source.size(); i += stride) {
    const Eigen::Vector3d p = R * source[i] + t;
    Eigen::Vector3d q, n;
    if (!nearest(i, p, &q, &n)) continue;
    const double r = n.dot(p - q);
    if (std::abs(r) >= kernel) continue;
    const double u = 1.0 - (r / kernel) * (r / kernel);
    const double w = u * u;  // Tukey's biweight
    Vector6d J;
    J << (p - t).cross(n), n;  // d r / d(omega, dt) for p -> exp(omega)(p - t) + t + dt
    J = J.cwiseProduct(scale);
    out.H += w * J * J.transpose();
    out.g += w * r * J;
    ++out.inliers;
    out.squared += r * r;
  }
  return out;
}

// The Gauss-Newton step restricted to the directions the data constrains: the eigenvectors of
// the information H / sigma^2 (times `points_per_residual`: the source points each residual of
// eq stands for) with eigenvalue at least min_information. In scaled units.
Vector6d ConstrainedStep(const NormalEquations& eq, const RegistrationOptions& options,
                         double points_per_residual) {
  const double weight = points_per_residual / (options.residual_sigma_m * options.residual_sigma_m);
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(weight * eq.H);
  Vector6d step = Vector6d::Zero();
  for (int k = 0; k < 6; ++k) {
    const double l = eig.eigenvalues()(k);
    if (!(l >= options.min_information)) continue;
    const Vector6d v = eig.eigenvectors().col(k);
    step -= v * (v.dot(weight * eq.g) / l);
  }
  return step;
}

// The rotation of the rotation vector w (Rodrigues).
Eigen::Matrix3d Rotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// The source points a step at kernel width `kernel` uses: every coarse_stride-th at the widest.
std::size_t StrideAt(double kernel, const RegistrationOptions& options) {
  return kernel == options.max_correspondence_m ? static_cast<std::size_t>(options.coarse_stride)
                                                : 1;
}

// Iterates ConstrainedStep from (R, t), the kernel halving from max_correspondence_m to
// tukey_floor_m each time the step converges at the current width (coarse to fine: a wide
// kernel first lets far-off surfaces pull, a narrow one last keeps outliers out).
template <class NearestOf>
void Iterate(NearestOf& nearest, const std::vector<Eigen::Vector3d>& source,
             const RegistrationOptions& options, const Vector6d& scale, Eigen::Matrix3d* R,
             Eigen::Vector3d* t, RegistrationResult* out) {
  double kernel = options.max_correspondence_m;
  int at_width = 0;
  while (out->iterations < options.max_iterations) {
    const std::size_t stride = StrideAt(kernel, options);
    const NormalEquations eq = Linearise(nearest, source, *R, *t, kernel, scale, stride);
    const Vector6d step =
        scale.cwiseProduct(ConstrainedStep(eq, options, static_cast<double>(stride)));
    ++out->iterations;
    ++at_width;
    if (!step.allFinite()) return;
    *R = Rotation(step.head<3>()) * *R;
    *t += step.tail<3>();
    const bool small = step.tail<3>().norm() < options.converged_translation_m &&
                       RadToDeg(step.head<3>().norm()) < options.converged_rotation_deg;
    if (!small && at_width < options.iterations_per_width) continue;
    if (kernel <= options.tukey_floor_m) {
      out->converged = small;
      return;
    }
    kernel = std::max(options.tukey_floor_m, 0.5 * kernel);
    at_width = 0;
  }
}

// The verdict at the solution: overlap and residual of the inliers within tukey_floor_m, the
// directions constrained, and the reason to reject (empty to accept).
template <class NearestOf>
void Judge(NearestOf& nearest, const std::vector<Eigen::Vector3d>& source,
           const RegistrationOptions& options, const Vector6d& scale,
           const Eigen::Isometry3d& initial, const Eigen::Isometry3d& X, RegistrationResult* out) {
  const NormalEquations eq =
      Linearise(nearest, source, X.linear(), X.translation(), options.tukey_floor_m, scale);
  out->overlap = static_cast<double>(eq.inliers) / static_cast<double>(source.size());
  out->rmse_m = eq.inliers > 0 ? std::sqrt(eq.squared / eq.inliers) : kInf;
  const double weight = 1.0 / (options.residual_sigma_m * options.residual_sigma_m);
  out->information_matrix = weight * eq.H;
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(out->information_matrix);
  out->information = eig.eigenvalues();
  for (int k = 0; k < 6; ++k) {
    if (!(eig.eigenvalues()(k) >= options.min_information)) {
      out->free_axes.push_back(eig.eigenvectors().col(k));
    }
  }
  out->free_directions = static_cast<int>(out->free_axes.size());
  const double moved_m = (X.translation() - initial.translation()).norm();
  const double moved_deg =
      RadToDeg(Eigen::AngleAxisd(initial.linear().transpose() * X.linear()).angle());
  std::ostringstream why;
  if (!X.matrix().allFinite()) {
    why << "the solution is not finite";
  } else if (moved_m > options.max_correction_m || moved_deg > options.max_correction_deg) {
    why << "diverged: moved " << moved_m << " m and " << moved_deg
        << " deg from the initial guess (limits " << options.max_correction_m << " m, "
        << options.max_correction_deg << " deg)";
  } else if (out->overlap < options.min_overlap) {
    why << "too little overlap with the map: " << eq.inliers << " of " << source.size()
        << " points (" << 100.0 * out->overlap << " %) lie within " << options.tukey_floor_m
        << " m of it, at least " << 100.0 * options.min_overlap << " % are needed";
  } else if (out->rmse_m > options.max_rmse_m) {
    why << "the residual stays " << out->rmse_m << " m RMS (limit " << options.max_rmse_m << " m)";
  } else if (out->free_directions == 6) {
    why << "the frame constrains no direction of the pose";
  }
  out->reason = why.str();
  out->accepted = out->reason.empty();
}

}  // namespace

RegistrationResult RegisterFrame(const RegistrationTarget& target,
                                 const std::vector<Eigen::Vector3d>& points_C,
                                 const Eigen::Isometry3d& X_W_C_initial,
                                 const RegistrationOptions& options) {
  options.Validate();
  RegistrationResult out;
  out.X_W_C = X_W_C_initial;
  const std::vector<Eigen::Vector3d> source = SampleSource(points_C, options.max_source_points);
  out.source_points = static_cast<int>(source.size());
  if (source.size() < 6) {
    out.reason = "the frame has fewer than 6 finite points";
    return out;
  }
  if (target.size() == 0) {
    out.reason = "the map holds no points to register to";
    return out;
  }
  Vector6d scale;
  scale << Eigen::Vector3d::Constant(DegToRad(options.scale_deg)),
      Eigen::Vector3d::Constant(options.scale_m);
  // The points keep their answers from the second step on (the first moves them by about the
  // initial error).
  RegistrationTarget::SourceQueries queries(target, source.size());
  const auto nearest = [&](std::size_t i, const Eigen::Vector3d& p, Eigen::Vector3d* q,
                           Eigen::Vector3d* n) {
    return queries.Nearest(i, p, options.max_correspondence_m, out.iterations > 0, q, n);
  };
  Eigen::Matrix3d R = X_W_C_initial.linear();
  Eigen::Vector3d t = X_W_C_initial.translation();
  Iterate(nearest, source, options, scale, &R, &t, &out);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = t;
  Judge(nearest, source, options, scale, X_W_C_initial, X, &out);
  if (out.accepted) out.X_W_C = X;
  return out;
}

FrameRegistrar::FrameRegistrar(const RegistrationOptions& options)
    : options_(options), target_(options) {}

RegistrationResult FrameRegistrar::Add(const std::vector<Eigen::Vector3d>& points_C,
                                       const Eigen::Isometry3d& X_W_C_initial) {
  RegistrationResult r;
  if (accepted_ == 0) {
    r.X_W_C = X_W_C_initial;
    r.accepted = true;
    r.converged = true;
    r.source_points = static_cast<int>(points_C.size());
  } else {
    r = RegisterFrame(target_, points_C, X_W_C_initial, options_);
  }
  if (!r.accepted) {
    ++rejected_;
    return r;
  }
  ++accepted_;
  std::vector<Eigen::Vector3d> points_W;
  points_W.reserve(points_C.size());
  for (const Eigen::Vector3d& p : points_C) points_W.push_back(r.X_W_C * p);
  target_.Add(points_W);
  return r;
}

}  // namespace foothold
