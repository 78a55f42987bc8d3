#include "auxiliary_markers.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "fill/running_stats.h"

namespace gapfill::gomes {

std::vector<std::vector<std::size_t>> FindAuxiliaryMarkers(const Trial& source, std::size_t max_markers,
                                                           double max_distance_sd) {
  const std::size_t n = source.markers();
  // The statistics of d_ij per unordered pair (i < j), row-major over i.
  std::vector<RunningStats> stats(n * n);
  for (std::size_t f = 0; f < source.frames; ++f) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!source.present(f, i)) continue;
      const double* a = source.at(f, i);
      for (std::size_t j = i + 1; j < n; ++j) {
        if (!source.present(f, j)) continue;
        const double* b = source.at(f, j);
        const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
        const double d = std::sqrt(dx * dx + dy * dy + dz * dz);  // d_ij(f)
        stats[i * n + j].Add(d);
      }
    }
  }
  std::vector<std::vector<std::size_t>> aux(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::pair<double, std::size_t>> candidates;  // (SD of d_ij, j)
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const RunningStats& pair = stats[std::min(i, j) * n + std::max(i, j)];
      if (pair.count() < 2.0) continue;
      const double sd = pair.sd();
      if (sd < max_distance_sd) candidates.emplace_back(sd, j);
    }
    std::sort(candidates.begin(), candidates.end());  // by SD, then by index: a total order, so deterministic
    for (std::size_t c = 0; c < candidates.size() && c < max_markers; ++c) aux[i].push_back(candidates[c].second);
  }
  return aux;
}

}  // namespace gapfill::gomes
