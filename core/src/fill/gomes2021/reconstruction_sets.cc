#include "reconstruction_sets.h"

#include <algorithm>
#include <numeric>

namespace gapfill::gomes {

ReconstructionSet SelectReconstructionMarkers(std::size_t marker, const std::vector<std::size_t>& auxiliary,
                                              const std::vector<MarkerAt>& at) {
  ReconstructionSet set;
  set.marker = marker;
  std::size_t known = 0;
  for (std::size_t j : auxiliary) known += at[j] == MarkerAt::kKnown;
  set.may_include_missing = known <= 4;  // condition 1 needs "more than four non-missing markers"
  for (std::size_t j : auxiliary) {
    if (at[j] == MarkerAt::kKnown || (set.may_include_missing && at[j] == MarkerAt::kToEstimate))
      set.markers.push_back(j);
  }
  return set;
}

std::vector<std::vector<std::size_t>> JointProblems(const std::vector<ReconstructionSet>& sets) {
  std::vector<std::vector<std::size_t>> groups;
  std::vector<const ReconstructionSet*> joint;
  for (const auto& s : sets) {
    if (s.may_include_missing) joint.push_back(&s);
    else groups.push_back({s.marker});
  }
  std::sort(groups.begin(), groups.end());
  std::sort(joint.begin(), joint.end(),
            [](const ReconstructionSet* a, const ReconstructionSet* b) { return a->marker < b->marker; });
  // Union-find over the condition-2 markers; an edge wherever two sets name each other.
  std::vector<std::size_t> parent(joint.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  auto index_of = [&](std::size_t marker) -> std::size_t {
    for (std::size_t k = 0; k < joint.size(); ++k)
      if (joint[k]->marker == marker) return k;
    return joint.size();
  };
  for (std::size_t a = 0; a < joint.size(); ++a) {
    for (std::size_t j : joint[a]->markers) {
      const std::size_t b = index_of(j);
      if (b == joint.size()) continue;
      const auto& back = joint[b]->markers;
      if (std::find(back.begin(), back.end(), joint[a]->marker) == back.end()) continue;
      const std::size_t ra = root(a), rb = root(b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  std::vector<std::vector<std::size_t>> linked(joint.size());
  for (std::size_t a = 0; a < joint.size(); ++a) linked[root(a)].push_back(joint[a]->marker);
  for (auto& g : linked)
    if (!g.empty()) groups.push_back(std::move(g));  // roots ascend with their smallest member; members ascend
  return groups;
}

}  // namespace gapfill::gomes
