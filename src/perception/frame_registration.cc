#include "foothold/perception/frame_registration.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "foothold/base/error.h"
#include "foothold/base/geometry.h"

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
constexpr std::int64_t kKeyY = std::int64_t{1} << 21, kKeyX = std::int64_t{1} << 42;
constexpr std::int64_t kFieldMask = kKeyY - 1;  // one field of a key

// The voxel index of `p` (floor of p / voxel per axis); false when beyond kMaxVoxelIndex.
bool VoxelIndex(const Eigen::Vector3d& p, double voxel, Eigen::Vector3d* c) {
  *c = (p / voxel).array().floor();
  return c->allFinite() && c->cwiseAbs().maxCoeff() <= kMaxVoxelIndex;
}

std::int64_t KeyOf(const Eigen::Vector3d& c) {
  return ((static_cast<std::int64_t>(c.x()) + kKeyOffset) << 42) |
         ((static_cast<std::int64_t>(c.y()) + kKeyOffset) << 21) |
         (static_cast<std::int64_t>(c.z()) + kKeyOffset);
}

// The key offsets of the (2 reach + 1)^3 voxels around (and including) a voxel.
std::vector<std::int64_t> BlockOffsets(int reach) {
  std::vector<std::int64_t> out;
  out.reserve(static_cast<std::size_t>((2 * reach + 1) * (2 * reach + 1) * (2 * reach + 1)));
  for (int dx = -reach; dx <= reach; ++dx) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dz = -reach; dz <= reach; ++dz) out.push_back(dx * kKeyX + dy * kKeyY + dz);
    }
  }
  return out;
}

// Voxels a normal_radius_m disc around a voxel mean can reach, in voxels each way: two means
// within r of each other have keys at most floor(r / voxel) + 1 apart.
int NormalReach(const RegistrationOptions& o) {
  return static_cast<int>(std::floor(o.normal_radius_m / o.voxel_m)) + 1;
}

// The 27 voxels around one, the voxel itself first, then those sharing a face, an edge, a corner.
struct NearVoxel {
  std::array<int, 3> d;
  std::int64_t offset;
};
const std::array<NearVoxel, 27> kNearVoxels = [] {
  std::array<NearVoxel, 27> out{};
  int k = 0;
  for (int order = 0; order <= 3; ++order) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (std::abs(dx) + std::abs(dy) + std::abs(dz) != order) continue;
          out[static_cast<std::size_t>(k++)] = {{dx, dy, dz}, dx * kKeyX + dy * kKeyY + dz};
        }
      }
    }
  }
  return out;
}();

}  // namespace

// The voxels in bricks of 4^3: an open-addressing table (linear probing, at most half full) from
// a brick's key to the brick, each brick the indices of its voxels (-1: none). A tile of voxels
// is then read brick by brick, and one probe finds a voxel's 63 brick neighbours too.
struct RegistrationTarget::Voxels {
  struct Voxel {
    Eigen::Vector3d sum{Eigen::Vector3d::Zero()};
    int count{0};
    bool dirty{false};       // points added since the last Prepare
    bool affected{false};    // Prepare: its normal is to be recomputed
    bool has_normal{false};  // its neighbourhood is a plane (max_surface_variation)
    Eigen::Vector3d normal{Eigen::Vector3d::Zero()};
    Eigen::Vector3d mean{Eigen::Vector3d::Zero()};  // sum / count, set by Prepare
    const Eigen::Vector3d& Mean() const { return mean; }
  };
  static constexpr int kBrickBits = 2;
  static constexpr std::int64_t kBrickSide = std::int64_t{1} << kBrickBits;
  using Brick = std::array<std::int32_t, kBrickSide * kBrickSide * kBrickSide>;
  static constexpr std::int64_t kEmpty = -1;  // keys are non-negative
  struct Slot {
    std::int64_t key{kEmpty};
    std::int32_t brick{-1};
  };

  explicit Voxels(const RegistrationOptions& options)
      : normal_offsets(BlockOffsets(NormalReach(options))) {
    // The offsets whose voxel can hold a mean within normal_radius_m of a mean in the centre
    // voxel: the two boxes are at least voxel * sqrt(sum of (|d| - 1)^2 over |d| > 1) apart.
    const int reach = NormalReach(options);
    const double r = options.normal_radius_m / options.voxel_m;
    std::size_t i = 0;
    for (int dx = -reach; dx <= reach; ++dx) {
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dz = -reach; dz <= reach; ++dz, ++i) {
          double gap2 = 0.0;
          for (const int d : {dx, dy, dz}) {
            const double beyond = std::max(0, std::abs(d) - 1);
            gap2 += beyond * beyond;
          }
          if (gap2 <= r * r * (1.0 + 1e-9)) within_radius.push_back(i);
        }
      }
    }
  }

  // The key of a brick from its coordinates (voxel fields >> kBrickBits), and of a voxel's brick.
  static std::int64_t BrickKey(std::int64_t bx, std::int64_t by, std::int64_t bz) {
    return (bx << 42) | (by << 21) | bz;
  }
  static std::int64_t BrickOf(std::int64_t key) {
    return BrickKey((key >> 42) >> kBrickBits, ((key >> 21) & kFieldMask) >> kBrickBits,
                    (key & kFieldMask) >> kBrickBits);
  }
  // A voxel's place in its brick.
  static std::size_t InBrick(std::int64_t x, std::int64_t y, std::int64_t z) {
    const std::int64_t m = kBrickSide - 1;
    return static_cast<std::size_t>((((x & m) << kBrickBits) | (y & m)) << kBrickBits | (z & m));
  }
  static std::size_t InBrick(std::int64_t key) {
    return InBrick(key >> 42, (key >> 21) & kFieldMask, key & kFieldMask);
  }

  std::size_t Home(std::int64_t brick_key) const {
    const std::uint64_t h = static_cast<std::uint64_t>(brick_key) * 0x9E3779B97F4A7C15ull;
    return static_cast<std::size_t>(h ^ (h >> 29)) & (slots.size() - 1);
  }
  const Brick* FindBrick(std::int64_t brick_key) const {
    for (std::size_t i = Home(brick_key);; i = (i + 1) & (slots.size() - 1)) {
      const Slot& s = slots[i];
      if (s.key == brick_key) return &bricks[static_cast<std::size_t>(s.brick)];
      if (s.key == kEmpty) return nullptr;
    }
  }
  Voxel* At(const Brick& brick, std::size_t in) {
    const std::int32_t k = brick[in];
    return k < 0 ? nullptr : &voxels[static_cast<std::size_t>(k)];
  }
  Voxel* Find(std::int64_t key) {
    const Brick* brick = FindBrick(BrickOf(key));
    return brick == nullptr ? nullptr : At(*brick, InBrick(key));
  }
  const Voxel* Find(std::int64_t key) const { return const_cast<Voxels*>(this)->Find(key); }
  // The voxel of `key`, added empty when new.
  Voxel& Insert(std::int64_t key) {
    std::int32_t& k = bricks[InsertBrick(BrickOf(key))][InBrick(key)];
    if (k < 0) {
      k = static_cast<std::int32_t>(voxels.size());
      voxels.emplace_back();
    }
    return voxels[static_cast<std::size_t>(k)];
  }
  std::size_t InsertBrick(std::int64_t brick_key) {
    if (2 * (bricks.size() + 1) > slots.size()) Grow();
    for (std::size_t i = Home(brick_key);; i = (i + 1) & (slots.size() - 1)) {
      Slot& s = slots[i];
      if (s.key == brick_key) return static_cast<std::size_t>(s.brick);
      if (s.key == kEmpty) {
        s = {brick_key, static_cast<std::int32_t>(bricks.size())};
        bricks.emplace_back().fill(-1);
        return bricks.size() - 1;
      }
    }
  }
  void Grow() {
    std::vector<Slot> old(2 * slots.size());
    old.swap(slots);
    for (const Slot& s : old) {
      if (s.key == kEmpty) continue;
      std::size_t i = Home(s.key);
      while (slots[i].key != kEmpty) i = (i + 1) & (slots.size() - 1);
      slots[i] = s;
    }
  }

  std::vector<Slot> slots = std::vector<Slot>(256);  // a power of two
  std::vector<Brick> bricks;
  std::vector<Voxel> voxels;                 // in the order they were added
  std::vector<std::int64_t> dirty;           // keys with points added since the last Prepare
  bool prepared{true};                       // no Add since the last Prepare
  std::vector<std::int64_t> normal_offsets;  // the block a normal's disc can reach
  std::vector<std::size_t> within_radius;    // the indices of those a disc can reach
  std::vector<std::vector<std::array<std::int64_t, 3>>> rings;  // BrickRings(reach) by reach
  std::vector<Eigen::Vector3d> scratch;                         // a normal's neighbours
};

RegistrationTarget::RegistrationTarget(const RegistrationOptions& options) : options_(options) {
  options_.Validate();
  voxels_ = std::make_unique<Voxels>(options_);
}
RegistrationTarget::~RegistrationTarget() = default;
RegistrationTarget::RegistrationTarget(const RegistrationTarget& other)
    : options_(other.options_),
      voxels_(other.voxels_ ? std::make_unique<Voxels>(*other.voxels_) : nullptr),
      skipped_(other.skipped_) {}
RegistrationTarget& RegistrationTarget::operator=(const RegistrationTarget& other) {
  if (this != &other) *this = RegistrationTarget(other);
  return *this;
}
RegistrationTarget::RegistrationTarget(RegistrationTarget&&) noexcept = default;
RegistrationTarget& RegistrationTarget::operator=(RegistrationTarget&&) noexcept = default;

std::size_t RegistrationTarget::size() const {
  return voxels_ ? voxels_->voxels.size() : 0;
}

void RegistrationTarget::Add(const std::vector<Eigen::Vector3d>& points_W) {
  Voxels& voxels = *voxels_;
  for (const Eigen::Vector3d& p : points_W) {
    Eigen::Vector3d c;
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e4 || !VoxelIndex(p, options_.voxel_m, &c)) {
      ++skipped_;
      continue;
    }
    const std::int64_t key = KeyOf(c);
    Voxels::Voxel& v = voxels.Insert(key);
    if (!v.dirty) voxels.dirty.push_back(key);
    v.sum += p;
    ++v.count;
    v.dirty = true;
  }
  if (!voxels.dirty.empty()) {
    voxels.prepared = false;
  }
}

namespace {

// The normal of the PCA of `means` when they form a plane (max_surface_variation), else none.
std::optional<Eigen::Vector3d> PlaneNormal(const std::vector<Eigen::Vector3d>& means,
                                           double max_surface_variation) {
  if (means.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& m : means) mean += m;
  mean /= static_cast<double>(means.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& m : means) scatter += (m - mean) * (m - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d l = eig.eigenvalues();
  if (!(l(1) > 1e-9 * std::max(l(2), 1e-12))) return std::nullopt;  // collinear, one spot
  if (l(0) > max_surface_variation * l.sum()) return std::nullopt;  // an edge, a corner, a streak
  return Eigen::Vector3d(eig.eigenvectors().col(0));
}

}  // namespace

namespace {

// Voxels are visited in tiles of kTile^3: a tile's voxels and `reach` around them are read from
// the table once into a dense block, where the blocks of neighbouring voxels overlap heavily.
constexpr int kTileBits = 4;
constexpr std::int64_t kTile = std::int64_t{1} << kTileBits;

std::int64_t TileOf(std::int64_t key) {
  return (((key >> 42) >> kTileBits) << 42) | ((((key >> 21) & kFieldMask) >> kTileBits) << 21) |
         ((key & kFieldMask) >> kTileBits);
}

}  // namespace

// The voxels of one tile and `reach` voxels around it, looked up once.
class RegistrationTarget::TileBlock {
 public:
  using Voxel = Voxels::Voxel;
  // The block of BlockOffsets(reach), in its order.
  explicit TileBlock(int reach) : reach_(reach), side_(kTile + 2 * reach) {
    cells_.resize(static_cast<std::size_t>(side_ * side_ * side_));
    for (int dx = -reach; dx <= reach; ++dx) {
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dz = -reach; dz <= reach; ++dz) steps_.push_back((dx * side_ + dy) * side_ + dz);
      }
    }
  }
  // Reads the tile `tile` (TileOf) and its margin from the table, brick by brick.
  void Load(Voxels& voxels, std::int64_t tile) {
    x0_ = ((tile >> 42) << kTileBits) - reach_;
    y0_ = (((tile >> 21) & kFieldMask) << kTileBits) - reach_;
    z0_ = ((tile & kFieldMask) << kTileBits) - reach_;
    std::fill(cells_.begin(), cells_.end(), nullptr);
    const int b = Voxels::kBrickBits;
    for (std::int64_t bx = x0_ >> b; bx <= (x0_ + side_ - 1) >> b; ++bx) {
      for (std::int64_t by = y0_ >> b; by <= (y0_ + side_ - 1) >> b; ++by) {
        for (std::int64_t bz = z0_ >> b; bz <= (z0_ + side_ - 1) >> b; ++bz) {
          const Voxels::Brick* brick = voxels.FindBrick(Voxels::BrickKey(bx, by, bz));
          if (brick != nullptr) LoadBrick(voxels, *brick, bx << b, by << b, bz << b);
        }
      }
    }
  }
  // The cells of `brick` (its first voxel at x, y, z) that lie in the block.
  void LoadBrick(Voxels& voxels, const Voxels::Brick& brick, std::int64_t x, std::int64_t y,
                 std::int64_t z) {
    const std::int64_t side = Voxels::kBrickSide;
    for (std::int64_t i = std::max(x, x0_); i < std::min(x + side, x0_ + side_); ++i) {
      for (std::int64_t j = std::max(y, y0_); j < std::min(y + side, y0_ + side_); ++j) {
        for (std::int64_t k = std::max(z, z0_); k < std::min(z + side, z0_ + side_); ++k) {
          cells_[static_cast<std::size_t>(((i - x0_) * side_ + (j - y0_)) * side_ + (k - z0_))] =
              voxels.At(brick, Voxels::InBrick(i, j, k));
        }
      }
    }
  }
  // The cell of `key` (a voxel of the loaded tile).
  std::int64_t Cell(std::int64_t key) const {
    return (((key >> 42) - x0_) * side_ + (((key >> 21) & kFieldMask) - y0_)) * side_ +
           ((key & kFieldMask) - z0_);
  }
  // The voxel `offsets[i]` away from the cell `cell`, or null.
  Voxel* At(std::int64_t cell, std::size_t i) const {
    return cells_[static_cast<std::size_t>(cell + steps_[i])];
  }
  // Cells a load reads: a tile is worth loading for more than side^3 / offsets lookups.
  std::size_t cells() const { return cells_.size(); }

 private:
  std::int64_t reach_, side_;
  std::int64_t x0_{0}, y0_{0}, z0_{0};
  std::vector<Voxel*> cells_;
  std::vector<std::int64_t> steps_;  // the offsets as steps in cells_
};

void RegistrationTarget::Prepare() const {
  Voxels& voxels = *voxels_;
  TileBlock block(NormalReach(options_));
  // Calls visit(key, neighbour(i)) for every voxel of `keys`, neighbour(i) being its voxel
  // normal_offsets[i] away (or null): through a loaded tile where a tile holds enough of them.
  const auto for_each_block = [&](std::vector<std::int64_t> keys, const auto& visit) {
    std::sort(keys.begin(), keys.end(),
              [](std::int64_t a, std::int64_t b) { return TileOf(a) < TileOf(b); });
    for (std::size_t first = 0; first < keys.size();) {
      const std::int64_t tile = TileOf(keys[first]);
      std::size_t last = first;
      while (last < keys.size() && TileOf(keys[last]) == tile) ++last;
      const bool load = (last - first) * voxels.normal_offsets.size() > block.cells();
      if (load) block.Load(voxels, tile);
      for (std::size_t k = first; k < last; ++k) {
        const std::int64_t key = keys[k], cell = load ? block.Cell(key) : 0;
        visit(key, [&](std::size_t i) {
          return load ? block.At(cell, i) : voxels.Find(key + voxels.normal_offsets[i]);
        });
      }
      first = last;
    }
  };
  // 1. The means of the voxels changed since the last Prepare, and the voxels whose disc can
  //    reach one of them.
  for (const std::int64_t key : voxels.dirty) {
    Voxels::Voxel& v = *voxels.Find(key);
    v.mean = v.sum / v.count;
  }
  std::vector<std::int64_t> affected;
  for_each_block(voxels.dirty, [&](std::int64_t key, const auto& neighbour) {
    for (const std::size_t i : voxels.within_radius) {
      Voxels::Voxel* v = neighbour(i);
      if (v == nullptr || v->affected) continue;
      v->affected = true;
      affected.push_back(key + voxels.normal_offsets[i]);
    }
  });
  // 2. Their normals: the PCA of the voxel means within normal_radius_m of each one's mean.
  const double r2 = options_.normal_radius_m * options_.normal_radius_m;
  for_each_block(affected, [&](std::int64_t key, const auto& neighbour) {
    Voxels::Voxel& v = *voxels.Find(key);
    const Eigen::Vector3d centre = v.Mean();
    voxels.scratch.clear();
    for (const std::size_t i : voxels.within_radius) {
      const Voxels::Voxel* x = neighbour(i);
      if (x == nullptr) continue;
      const Eigen::Vector3d m = x->Mean();
      if ((m - centre).squaredNorm() <= r2) voxels.scratch.push_back(m);
    }
    const std::optional<Eigen::Vector3d> normal =
        PlaneNormal(voxels.scratch, options_.max_surface_variation);
    v.has_normal = normal.has_value();
    v.normal = normal.value_or(Eigen::Vector3d::Zero());
    v.affected = false;
  });
  for (const std::int64_t key : voxels.dirty) voxels.Find(key)->dirty = false;
  voxels.dirty.clear();
  voxels.prepared = true;
}

bool RegistrationTarget::Nearest(const Eigen::Vector3d& p_W, double max_distance_m,
                                 Eigen::Vector3d* q_W, Eigen::Vector3d* n_W) const {
  const Voxels& voxels = *voxels_;
  if (!voxels.prepared) Prepare();
  Eigen::Vector3d c;
  if (!(max_distance_m > 0.0)) return false;
  if (!VoxelIndex(p_W, options_.voxel_m, &c)) return false;  // no voxel is there (Add)
  // The 27 voxels around p decide when what they hold is nearer than the block's boundary: every
  // point outside them is at least `guard` from p.
  const double v = options_.voxel_m;
  const Eigen::Array3d in = p_W.array() - c.array() * v;  // p's place within its voxel, [0, v)
  const double guard = v + std::max(0.0, in.min(v - in).minCoeff()) - 1e-9;  // 1 nm: rounding
  const std::int64_t key = KeyOf(c);
  const Voxels::Voxel* best = nullptr;
  double best_d2 = max_distance_m * max_distance_m;
  // Per axis, the squared distance from p to the neighbouring voxel below and above.
  const Eigen::Array3d below = in.square(), above = (v - in).square();
  for (const NearVoxel& near : kNearVoxels) {
    double gap2 = 0.0;  // from p to the nearest point of that voxel
    for (int a = 0; a < 3; ++a) gap2 += near.d[a] < 0 ? below[a] : near.d[a] > 0 ? above[a] : 0.0;
    if (gap2 >= best_d2) continue;
    const Voxels::Voxel* x = voxels.Find(key + near.offset);
    if (x == nullptr || !x->has_normal) continue;
    const double d2 = (x->Mean() - p_W).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = x;
    }
  }
  if (best != nullptr && best_d2 <= guard * guard) {
    *q_W = best->Mean();
    *n_W = best->normal;
    return true;
  }
  if (best == nullptr && max_distance_m <= guard) return false;
  return NearestInBricks(p_W, max_distance_m, q_W, n_W);
}

std::vector<RegistrationTarget::Plane> RegistrationTarget::Planes() const {
  if (!voxels_->prepared) Prepare();
  std::vector<Plane> out;
  for (const Voxels::Voxel& v : voxels_->voxels) {
    if (v.has_normal) out.push_back({v.Mean(), v.normal});
  }
  return out;
}

namespace {

// The bricks around one within `reach` bricks each way, nearest (in rings) first.
std::vector<std::array<std::int64_t, 3>> BrickRings(int reach) {
  std::vector<std::array<std::int64_t, 3>> out;
  for (int ring = 0; ring <= reach; ++ring) {
    for (int dx = -ring; dx <= ring; ++dx) {
      for (int dy = -ring; dy <= ring; ++dy) {
        for (int dz = -ring; dz <= ring; ++dz) {
          if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) == ring)
            out.push_back({dx, dy, dz});
        }
      }
    }
  }
  return out;
}

}  // namespace

bool RegistrationTarget::NearestInBricks(const Eigen::Vector3d& p_W, double max_distance_m,
                                         Eigen::Vector3d* q_W, Eigen::Vector3d* n_W) const {
  Voxels& voxels = *voxels_;
  const double v = options_.voxel_m, brick_m = v * Voxels::kBrickSide;
  const double reach_bricks = std::ceil(max_distance_m / brick_m), span = 2.0 * reach_bricks + 1.0;
  // p's brick, in key fields (p is within the key range: Nearest checked it).
  const Eigen::Vector3d c = (p_W / v).array().floor();
  const std::int64_t kb = Voxels::kBrickBits;
  const std::array<std::int64_t, 3> home = {(static_cast<std::int64_t>(c.x()) + kKeyOffset) >> kb,
                                            (static_cast<std::int64_t>(c.y()) + kKeyOffset) >> kb,
                                            (static_cast<std::int64_t>(c.z()) + kKeyOffset) >> kb};
  const Voxels::Voxel* best = nullptr;
  double best_d2 = max_distance_m * max_distance_m;
  // The means of the brick at b (key fields), unless its box is farther than the best so far.
  const auto consider = [&](const std::array<std::int64_t, 3>& b, const Voxels::Brick* brick) {
    double gap2 = 0.0;  // from p to the brick's box
    for (int a = 0; a < 3; ++a) {
      if (b[a] < 0 || b[a] > (kFieldMask >> kb)) return;  // beyond the key range: no voxels
      const double lo = static_cast<double>((b[a] << kb) - kKeyOffset) * v;
      const double gap = std::max({0.0, lo - p_W[a], p_W[a] - (lo + brick_m)});
      gap2 += gap * gap;
    }
    if (gap2 >= best_d2) return;
    if (brick == nullptr) brick = voxels.FindBrick(Voxels::BrickKey(b[0], b[1], b[2]));
    if (brick == nullptr) return;
    for (const std::int32_t k : *brick) {
      if (k < 0) continue;
      const Voxels::Voxel& x = voxels.voxels[static_cast<std::size_t>(k)];
      if (!x.has_normal) continue;
      const double d2 = (x.Mean() - p_W).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = &x;
      }
    }
  };
  if (span * span * span <= static_cast<double>(voxels.bricks.size())) {
    const int reach = static_cast<int>(reach_bricks);  // below the cube root of the bricks
    // The bricks the sphere reaches, in rings around p's (the nearest first prune the rest).
    if (voxels.rings.size() <= static_cast<std::size_t>(reach)) {
      voxels.rings.resize(static_cast<std::size_t>(reach) + 1);
    }
    auto& ring = voxels.rings[static_cast<std::size_t>(reach)];
    if (ring.empty()) ring = BrickRings(reach);
    for (const auto& d : ring) consider({home[0] + d[0], home[1] + d[1], home[2] + d[2]}, nullptr);
  } else {
    // A sphere wider than the map: every brick.
    for (const Voxels::Slot& slot : voxels.slots) {
      if (slot.key == Voxels::kEmpty) continue;
      consider({slot.key >> 42, (slot.key >> 21) & kFieldMask, slot.key & kFieldMask},
               &voxels.bricks[static_cast<std::size_t>(slot.brick)]);
    }
  }
  if (best == nullptr) return false;
  *q_W = best->Mean();
  *n_W = best->normal;
  return true;
}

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
// scale_m), and the inliers (|r| below the kernel) with their squared residuals.
struct NormalEquations {
  Matrix6d H{Matrix6d::Zero()};
  Vector6d g{Vector6d::Zero()};
  int inliers{0};
  double squared{0.0};
};

NormalEquations Linearise(const RegistrationTarget& target,
                          const std::vector<Eigen::Vector3d>& source, const Eigen::Matrix3d& R,
                          const Eigen::Vector3d& t, double kernel, const Vector6d& scale,
                          double max_distance) {
  NormalEquations out;
  for (const Eigen::Vector3d& p_C : source) {
    const Eigen::Vector3d p = R * p_C + t;
    Eigen::Vector3d q, n;
    if (!target.Nearest(p, max_distance, &q, &n)) continue;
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
// the information H / sigma^2 with eigenvalue at least min_information. In scaled units.
Vector6d ConstrainedStep(const NormalEquations& eq, const RegistrationOptions& options) {
  const double weight = 1.0 / (options.residual_sigma_m * options.residual_sigma_m);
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

// Iterates ConstrainedStep from (R, t), the kernel halving from max_correspondence_m to
// tukey_floor_m each time the step converges at the current width (coarse to fine: a wide
// kernel first lets far-off surfaces pull, a narrow one last keeps outliers out).
void Iterate(const RegistrationTarget& target, const std::vector<Eigen::Vector3d>& source,
             const RegistrationOptions& options, const Vector6d& scale, Eigen::Matrix3d* R,
             Eigen::Vector3d* t, RegistrationResult* out) {
  double kernel = options.max_correspondence_m;
  int at_width = 0;
  while (out->iterations < options.max_iterations) {
    const NormalEquations eq =
        Linearise(target, source, *R, *t, kernel, scale, options.max_correspondence_m);
    const Vector6d step = scale.cwiseProduct(ConstrainedStep(eq, options));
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
void Judge(const RegistrationTarget& target, const std::vector<Eigen::Vector3d>& source,
           const RegistrationOptions& options, const Vector6d& scale,
           const Eigen::Isometry3d& initial, const Eigen::Isometry3d& X, RegistrationResult* out) {
  const NormalEquations eq = Linearise(target, source, X.linear(), X.translation(),
                                       options.tukey_floor_m, scale, options.max_correspondence_m);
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
  Eigen::Matrix3d R = X_W_C_initial.linear();
  Eigen::Vector3d t = X_W_C_initial.translation();
  Iterate(target, source, options, scale, &R, &t, &out);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = t;
  Judge(target, source, options, scale, X_W_C_initial, X, &out);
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
