#include "foothold/perception/pca.h"

#include <cmath>

#include "foothold/base/error.h"

namespace foothold {

std::string_view PcaStatusName(PcaStatus status) {
  const std::optional<std::string_view> name = EnumName(kPcaStatusNames, status);
  FOOTHOLD_CHECK(name, "unknown PcaStatus " << static_cast<int>(status));
  return *name;
}

namespace internal {

PcaResult InvalidPca(std::uint32_t points, PcaStatus status) {
  PcaResult r;
  r.valid = false;
  r.status = status;
  r.points = points;
  return r;
}

PcaResult FinishPca(std::uint32_t points, double l1, double l2, double l3,
                    const Eigen::Vector3d& v1, double trace, double frobenius) {
  if (points < kPcaMinPoints) return InvalidPca(points, PcaStatus::kTooFewPoints);
  // docs/FEATURES.md, "Validity": a non-degenerate covariance needs l2 > 0; "0" up to rounding,
  // relative to the total spread or below 0.1 mm (docs/FEATURES.md). `!(x > y)` also catches NaN.
  const double floor =
      kPcaDegenerateRelative * trace + points * (kPcaDegenerateSpread_m * kPcaDegenerateSpread_m);
  if (!(l2 > floor) || !(frobenius > 0.0)) return InvalidPca(points, PcaStatus::kDegenerate);
  FOOTHOLD_CHECK(l1 <= l2 && l2 <= l3, "eigenvalues out of order " << l1 << " " << l2 << " " << l3);
  PcaResult r;
  r.valid = true;
  r.status = PcaStatus::kValid;
  r.points = points;
  Eigen::Vector3d n = v1;
  // Eq. 17 with docs/FEATURES.md, "PCA": orient n_z >= 0. On a vertical surface rounding decides
  // the sign of n_z, so there the horizontal part decides (+x, then +y), the same in both paths.
  constexpr double kTol = kPcaHorizontalNormal;
  bool flip = n.z() < 0.0;
  if (std::abs(n.z()) <= kTol) flip = std::abs(n.x()) > kTol ? n.x() < 0.0 : n.y() < 0.0;
  if (flip) n = -n;
  r.normal = n;
  // Eq. 18; sqrt(l1^2 + l2^2 + l3^2) is the Frobenius norm of the symmetric matrix, which is
  // exact where two eigenvalues from a closed form may carry rounding. A PSD matrix has l1 >= 0,
  // so a negative l1 can only be rounding.
  r.curvature = std::max(l1, 0.0) / frobenius;
  return r;
}

}  // namespace internal
}  // namespace foothold
