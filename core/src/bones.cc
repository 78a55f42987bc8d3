#include "gapfill/bones.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fill/running_stats.h"

namespace gapfill {
namespace {

// Up to `most` frame indices spread evenly over [0, frames).
std::vector<std::size_t> SpreadFrames(std::size_t frames, std::size_t most) {
  std::vector<std::size_t> out;
  const std::size_t n = std::min(frames, most);
  for (std::size_t k = 0; k < n; ++k) out.push_back(k * frames / n);
  return out;
}

bool Measured(const Trial& t, std::size_t f, std::size_t m) { return t.state_at(f, m) == SampleState::kMeasured; }

double Distance(const Trial& t, std::size_t f, std::size_t a, std::size_t b) {
  const double* p = t.at(f, a);
  const double* q = t.at(f, b);
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

// The q-quantile (0..1) of `v` (reordered); 0 for an empty list.
double Quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct DisjointSets {
  std::vector<std::size_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t Root(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  bool Join(std::size_t a, std::size_t b) {
    a = Root(a), b = Root(b);
    if (a == b) return false;
    parent[a] = b;
    return true;
  }
};

struct Pair {
  std::size_t a, b;
  double variation, sd, mean, weight;
};

// Per axis the 1st and 99th percentiles of the measured coordinates at `frames`.
void CaptureVolume(const Trial& trial, const std::vector<std::size_t>& frames, std::array<double, 3>& low,
                   std::array<double, 3>& high) {
  std::array<std::vector<double>, 3> coords;
  for (std::size_t f : frames)
    for (std::size_t m = 0; m < trial.markers(); ++m)
      if (Measured(trial, f, m))
        for (int a = 0; a < 3; ++a) coords[a].push_back(trial.at(f, m)[a]);
  for (int a = 0; a < 3; ++a) low[a] = Quantile(coords[a], 0.01), high[a] = Quantile(coords[a], 0.99);
}

}  // namespace

int GuessUpAxis(const Trial& trial) {
  const std::vector<std::size_t> frames = SpreadFrames(trial.frames, 2000);
  std::array<double, 3> low{}, high{};
  CaptureVolume(trial, frames, low, high);
  const double mm = MillimetresPerUnit(trial.units);
  int floors = 0, floor_axis = 2;
  for (int a = 0; a < 3; ++a)
    if (low[a] * mm > -60 && low[a] * mm < 150 && high[a] * mm > 300) ++floors, floor_axis = a;
  if (floors == 1) return floor_axis;

  std::array<std::vector<double>, 3> lowest, extent;
  for (std::size_t f : frames) {
    std::array<double, 3> lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    std::size_t n = 0;
    for (std::size_t m = 0; m < trial.markers(); ++m) {
      if (!Measured(trial, f, m)) continue;
      ++n;
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], trial.at(f, m)[a]), hi[a] = std::max(hi[a], trial.at(f, m)[a]);
    }
    if (n < 3) continue;
    for (int a = 0; a < 3; ++a) lowest[a].push_back(lo[a]), extent[a].push_back(hi[a] - lo[a]);
  }
  if (lowest[0].empty()) return 2;
  int best = 2;
  double best_score = -HUGE_VAL;
  for (int a = 2; a >= 0; --a) {  // z first: on a tie the more common convention wins
    const double score = Quantile(extent[a], 0.5) - (Quantile(lowest[a], 0.75) - Quantile(lowest[a], 0.25));
    if (score > best_score) best_score = score, best = a;
  }
  return best;
}

Body FindBody(const Trial& trial, const BoneOptions& options) {
  Body body;
  const std::size_t n = trial.markers();
  const std::vector<std::size_t> frames = SpreadFrames(trial.frames, std::max<std::size_t>(1, options.max_frames));
  const double mm = MillimetresPerUnit(trial.units);

  // Pass 1: mean and SD of every pair's distance over the frames read.
  std::vector<Pair> pairs;
  {
    const std::size_t count = n * (n > 0 ? n - 1 : 0) / 2;
    std::vector<RunningStats> stats(count);
    std::vector<std::size_t> present;
    for (std::size_t f : frames) {
      present.clear();
      for (std::size_t m = 0; m < n; ++m)
        if (Measured(trial, f, m)) present.push_back(m);
      for (std::size_t x = 0; x < present.size(); ++x)
        for (std::size_t y = x + 1; y < present.size(); ++y) {
          const std::size_t a = present[x], b = present[y];
          const std::size_t k = a * n - a * (a + 1) / 2 + (b - a - 1);
          const double d = Distance(trial, f, a, b);
          stats[k].Add(d);
        }
    }
    const double need = std::max(3.0, options.min_shared * static_cast<double>(frames.size()));
    for (std::size_t a = 0, k = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b, ++k) {
        if (stats[k].count() < need) continue;
        const double mean = stats[k].mean(), sd = stats[k].sd();
        if (!(mean > 0)) continue;
        const double variation = sd / mean;
        if (variation <= options.max_variation) pairs.push_back({a, b, variation, sd, mean, sd + options.length_weight * mean});
      }
  }
  // Steadiest and nearest first (BoneOptions::length_weight).
  std::sort(pairs.begin(), pairs.end(), [](const Pair& p, const Pair& q) {
    return p.weight < q.weight || (p.weight == q.weight && (p.a < q.a || (p.a == q.a && p.b < q.b)));
  });

  // The spanning tree (Kruskal), then the extra links under the degree cap.
  std::vector<Pair> chosen;
  std::vector<std::size_t> degree(n, 0);
  std::vector<bool> in_tree(pairs.size(), false);
  DisjointSets sets(n);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (sets.Join(pairs[k].a, pairs[k].b)) {
      in_tree[k] = true;
      chosen.push_back(pairs[k]);
      ++degree[pairs[k].a], ++degree[pairs[k].b];
    }
  std::vector<double> reach(n, 0.0);  // each marker's longest tree link (mean distance)
  for (const Pair& p : chosen) reach[p.a] = std::max(reach[p.a], p.mean), reach[p.b] = std::max(reach[p.b], p.mean);
  std::vector<std::size_t> extras(n, 0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Pair& p = pairs[k];
    if (in_tree[k] || p.variation > options.extra_max_variation) continue;
    if (p.mean > options.extra_max_reach * std::max(reach[p.a], reach[p.b])) continue;
    if (degree[p.a] >= options.max_degree || degree[p.b] >= options.max_degree) continue;
    if (extras[p.a] >= options.extra_links && extras[p.b] >= options.extra_links) continue;
    chosen.push_back(p);
    ++degree[p.a], ++degree[p.b], ++extras[p.a], ++extras[p.b];
  }
  std::sort(chosen.begin(), chosen.end(), [](const Pair& p, const Pair& q) { return p.a < q.a || (p.a == q.a && p.b < q.b); });

  // Pass 2: each link's usual length (median) and tolerance.
  std::vector<double> d;
  for (const Pair& p : chosen) {
    d.clear();
    for (std::size_t f : frames)
      if (Measured(trial, f, p.a) && Measured(trial, f, p.b)) d.push_back(Distance(trial, f, p.a, p.b));
    Bone bone;
    bone.a = p.a, bone.b = p.b;
    bone.length = Quantile(d, 0.5);
    bone.tolerance = std::max(options.tolerance_sd * p.sd, options.tolerance_floor_mm / mm);
    bone.variation = p.variation;
    body.bones.push_back(bone);
  }
  std::vector<bool> root_seen(n, false);
  for (std::size_t m = 0; m < n; ++m) {
    if (degree[m] == 0) {
      body.unlinked.push_back(m);
    } else if (!root_seen[sets.Root(m)]) {
      root_seen[sets.Root(m)] = true;
      ++body.components;
    }
  }

  body.up_axis = GuessUpAxis(trial);
  CaptureVolume(trial, frames, body.low, body.high);
  return body;
}

}  // namespace gapfill
