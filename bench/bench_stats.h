#pragma once
// Statistics the benchmark programs add to their repetitions.
#include <algorithm>
#include <vector>

namespace foothold::bench {

// Repetitions report their minimum too: on a shared machine the least disturbed run is the
// closest to the cost of the code.
inline double Min(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

}  // namespace foothold::bench
