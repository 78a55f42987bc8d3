// auto: for each gap, the candidate method (options.auto_methods) with the
// lowest error measured inside the same trial on gaps of the same shape. A gap
// is tested together with the gaps that overlap it in time (its cluster: the
// markers missing with it, as they are missing with it), because how many
// markers are missing at once is what decides most methods' error
// (docs/results.md, Table 6). options.auto_trials times, the whole cluster is
// copied to another stretch of the trial where all its markers are present
// (same markers, same lengths, same offsets from each other; touching the start
// or end of the trial, as the cluster does, by cropping the trial there),
// knocked out there, and every candidate fills the copy; the RMSE over a gap's
// copies is the candidate's expected error for that gap, reported as
// estimated_error_mm.
//
// Copies of different clusters share one test trial where they fit apart from
// each other (fewer fills); a copy avoids, where it can, the time spans of the
// trial's own clusters, so that its frames are missing no more markers than the
// gap's. A cluster with no place for a copy is tested gap by gap (each gap's
// marker alone). The test trials of all rounds hold at most max(frames,
// auto_trials × min(frames, 1000)) frames (a deterministic budget, so that a
// recording with hundreds of gaps costs a few fills); clusters take their turns in a seeded
// order, and a gap left untested is ranked by the tested gaps of about its
// length.
//
// Every candidate then fills every gap once, what it wrote passes Fill()'s
// guard on its own, and each sample of a gap comes from the best-ranked
// candidate that filled it: a candidate that fills a gap only partly, or whose
// stretch the guard rejects, gives way to the next for those samples only.
//
// Knock-out positions and the clusters' order come from the project's one
// generator (SplitMix64, knockout.h) seeded with (auto_seed, round): integer
// draws only, so native and WASM builds pick the same positions.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "gapfill/knockout.h"
#include "fill/comparators/comparator_util.h"
#include "methods.h"
#include "plausibility.h"

namespace gapfill {
namespace {

constexpr double kUntested = std::numeric_limits<double>::infinity();
constexpr std::size_t kTestFrames = 1000;  // per round, the test trials' frames at most (see the budget below)

struct Candidate {
  const MethodInfo* method;
  FillOptions options;  // the caller's options with `method` set to this candidate
};

std::vector<Candidate> Candidates(const FillOptions& options) {
  std::vector<Candidate> out;
  std::stringstream list(options.auto_methods);
  std::string name;
  while (std::getline(list, name, ',')) {
    Candidate c{FindMethod(name), options};  // ValidateOptions has checked every name
    c.options.method = name;
    out.push_back(std::move(c));
  }
  return out;
}

// Frames [first, last] of `trial`: the marker samples only (what methods read),
// no source file.
Trial Crop(const Trial& trial, std::size_t first, std::size_t last) {
  Trial out;
  out.labels = trial.labels;
  out.file_labels = trial.file_labels;
  out.rate = trial.rate;
  out.units = trial.units;
  out.first_frame = trial.first_frame + static_cast<std::int64_t>(first);
  out.frames = last - first + 1;
  const std::size_t n = trial.markers();
  out.xyz.assign(trial.xyz.begin() + static_cast<std::ptrdiff_t>(first * n * 3),
                 trial.xyz.begin() + static_cast<std::ptrdiff_t>((last + 1) * n * 3));
  out.state.assign(trial.state.begin() + static_cast<std::ptrdiff_t>(first * n),
                   trial.state.begin() + static_cast<std::ptrdiff_t>((last + 1) * n));
  return out;
}

// Runs one candidate on `trial` for `gaps` only. Returns false when the caller
// asked to stop.
bool RunCandidate(const Candidate& c, Trial& trial, const std::vector<Gap>& gaps, const Trial* calibration,
                  Progress& progress, std::vector<std::string>* reasons_out = nullptr,
                  std::vector<std::vector<double>>* sigmas_out = nullptr) {
  std::vector<std::string> reasons(gaps.size()), chosen(gaps.size()), notes;
  std::vector<std::vector<LeftStretch>> stretches(gaps.size());
  std::vector<double> estimates(gaps.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<std::vector<double>> sigmas(gaps.size());
  MethodContext ctx{c.options, calibration, gaps, reasons, stretches, chosen, estimates, sigmas, notes, progress};
  c.method->run(trial, ctx);
  if (reasons_out) *reasons_out = std::move(reasons);
  if (sigmas_out) *sigmas_out = std::move(sigmas);
  return !progress.cancelled();
}

// Which of the candidates that filled sample (f, m) writes it (offered: those candidates, best-ranked first;
// vouched: whether something vouches for a lone candidate's estimate, see below). Two
// estimates agree when they lie within kAgreement times the larger of their expected errors (rank, mm; at least
// kAgreementFloorMm) and no more than kDisagreementMm apart. A sample is written only where the data corroborate
// it:
//  - one candidate filled it: it writes the sample when something vouches for it (its own σ, three measured
//    partners with narrow distance ranges, or, between measured samples, the marker's own samples within
//    partnerless_horizon_s); otherwise nothing corroborates the estimate and it is left (kUncorroborated);
//  - the best-ranked agrees with another: it writes the sample;
//  - three or more filled it, the best-ranked agrees with none and two others agree with each other: the
//    best-ranked of those that agree with another writes it (a candidate alone against two that concur has most
//    likely carried the marker off with the wrong donors, which no distance check can see: a limb turned about
//    its one measured partner, a pelvis marker mirrored through its neighbours);
//  - no two agree: the best-ranked writes it when another lies within kDisagreementMm of it, and otherwise neither
//    does (kDisagree). Which is right the data do not say, and the sample is left rather than guessed.
// The 100 mm: the estimates of the samples this catches on the real occlusions lie hundreds of millimetres apart;
// leaving every disagreement instead (no such bound) left 2.6 (middle) to 4.8 (edge) times as many samples of the
// paper's knock-outs and raised auto's mean there from 1.89 to 2.19 cm. Capping agreement at it (a candidate
// expected to be 60 mm off "agreed" with anything within 240 mm) and leaving what nothing corroborates took auto
// from 780 to 99 implausible samples on the real occlusions, at 1.9 points of coverage (docs/results.md).
// In a gap that runs to the trial's start or end, the caller does not offer a sample to a candidate whose own σ
// for it puts 2σ beyond 10 % of the measured volume's diagonal (the guard's rule 6 bound), whatever the partners
// measured there: that candidate says it may be as far off as a sample outside the volume, the marker's own
// samples anchor the fill on one side only (the guard's speed rule checks a gap in the middle against both), and
// a second candidate's agreement does not make it less so (the candidates read the same donors and fail
// together). Such a candidate still dissents: one more than kDisagreementMm from a lone offered candidate leaves
// that one with nothing to vouch for it. The guard itself applies the bound only where fewer than three partners
// are measured: applying it everywhere cost gomes2021 1.0 cm in the middle and 0.65 cm at the ends of the paper's
// knock-outs, and applying it in auto's middle gaps cost auto 0.08 cm there (docs/results.md). A sample no
// candidate may write is left (kUnsure).
// Returns kNone when offered is empty.
constexpr double kAgreement = 4.0;
constexpr double kAgreementFloorMm = 5.0;
constexpr double kDisagreementMm = 100.0;
constexpr std::size_t kNone = static_cast<std::size_t>(-1), kDisagree = static_cast<std::size_t>(-2),
                      kUncorroborated = static_cast<std::size_t>(-3), kUnsure = static_cast<std::size_t>(-4);
std::size_t Consensus(const std::vector<Trial>& filled, const std::vector<std::size_t>& offered, bool vouched,
                      const std::vector<double>& rank, std::size_t f, std::size_t m, double mm_per_unit) {
  if (offered.empty()) return kNone;
  if (offered.size() == 1) return vouched ? offered.front() : kUncorroborated;
  auto apart_mm = [&](std::size_t a, std::size_t b) {
    return mm_per_unit * (comparators::Position(filled[a], f, m) - comparators::Position(filled[b], f, m)).norm();
  };
  auto agree = [&](std::size_t a, std::size_t b) {
    const double ea = std::isfinite(rank[a]) ? rank[a] : 0.0, eb = std::isfinite(rank[b]) ? rank[b] : 0.0;
    return apart_mm(a, b) <= std::min(kAgreement * std::max({ea, eb, kAgreementFloorMm}), kDisagreementMm);
  };
  std::vector<std::uint8_t> agrees(offered.size(), 0);
  bool any = false;
  for (std::size_t a = 0; a < offered.size(); ++a)
    for (std::size_t b = a + 1; b < offered.size(); ++b)
      if (agree(offered[a], offered[b])) agrees[a] = agrees[b] = 1, any = true;
  if (any) {
    for (std::size_t a = 0; a < offered.size(); ++a)
      if (agrees[a]) return offered[a];
  }
  for (std::size_t a = 1; a < offered.size(); ++a)
    if (apart_mm(offered.front(), offered[a]) <= kDisagreementMm) return offered.front();
  return kDisagree;
}

// How long a switch between two candidates inside a gap is blended over (step 6 of FillAuto).
constexpr double kBlendSeconds = 0.2;

// "a", "a and b", "a, b and c".
std::string ListOf(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k)
    out += (k == 0 ? "" : k + 1 == names.size() ? " and " : ", ") + names[k];
  return out;
}

// Why auto leaves a frame that Consensus (or the σ bound of one-sided gaps) gave no candidate: `pick` is
// kDisagree, kUncorroborated or kUnsure; `names` the candidates it concerns, best-ranked first (for kUnsure those
// too unsure to write, else those offered the sample); `dissenting` the unsure ones more than kDisagreementMm from
// a lone offered candidate; `g` the gap, in a trial of `frames` frames.
std::string LeftReason(std::size_t pick, const std::vector<std::string>& names,
                       const std::vector<std::string>& dissenting, const char* horizon_text, const Gap& g,
                       std::size_t frames) {
  if (pick == kUncorroborated && !dissenting.empty())
    return names.front() + " and " + ListOf(dissenting) + " filled it more than 100 mm apart, and neither can write " +
           "it: " + ListOf(dissenting) + (dissenting.size() == 1 ? "'s" : "'") + " own σ there puts 2σ beyond 10 % " +
           "of the measured volume's diagonal, and nothing else corroborates " + names.front();
  if (pick == kUncorroborated)
    return "only " + names.front() + " filled it and nothing corroborates that: no other candidate reached it, " +
           names.front() + " estimates no error of its own there or one that puts 2σ beyond 100 mm (or beyond 10 % " +
           "of the measured volume's diagonal), fewer than three of the marker's steadiest partners with a distance " +
           "range narrower than 5 % of that diagonal are measured there, and " +
           (RunsToAnEnd(g, frames)
                ? std::string("the gap runs to the trial's ") + (g.first == 0 ? "start" : "end") +
                      ", where the marker's own samples lie on one side only and vouch for no estimate"
                : std::string("the marker's own samples are more than ") + horizon_text +
                      " s away (partnerless_horizon_s)");
  if (pick == kUnsure)
    return (names.size() == 1 ? "only " + names.front() + " filled it, and its own σ there puts"
                              : ListOf(names) + " filled it, and each one's own σ there puts") +
           " 2σ beyond 10 % of the measured volume's diagonal";
  return ListOf(names) + ", the only candidates that filled it, disagree by more than their expected errors allow";
}

bool FullyFilled(const Trial& trial, const Gap& g) {
  for (std::size_t f = g.first; f <= g.last; ++f) {
    if (trial.state_at(f, g.marker) != SampleState::kFilled) return false;
    const double* p = trial.at(f, g.marker);
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) return false;
  }
  return true;
}

// Gaps that overlap in time, transitively (indices into the gap list), in order
// of their first gap.
struct Cluster {
  std::vector<std::size_t> gaps;
  std::size_t first = 0, last = 0;  // the frames the cluster spans
  bool at_start = false, at_end = false;
};

std::vector<Cluster> Clusters(const std::vector<Gap>& gaps, const std::vector<bool>& skip, std::size_t frames) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < gaps.size(); ++i)
    if (!skip[i]) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return gaps[a].first < gaps[b].first; });
  std::vector<Cluster> out;
  for (std::size_t i : order) {
    if (out.empty() || gaps[i].first > out.back().last) {
      out.push_back({{i}, gaps[i].first, gaps[i].last});
    } else {
      out.back().gaps.push_back(i);
      out.back().last = std::max(out.back().last, gaps[i].last);
    }
  }
  for (Cluster& c : out) {
    c.at_start = c.first == 0;
    c.at_end = c.last + 1 == frames;
  }
  return out;
}

// One copy of a cluster in a test trial: its gaps moved by `shift` frames (copy
// frame = gap frame + shift), in the input's frame numbers; the test trial is
// the input's frames [lo, hi].
struct Copy {
  std::size_t cluster = 0;
  std::ptrdiff_t shift = 0;
  std::size_t lo = 0, hi = 0;
};

// Every shift that puts a copy of `c` where each of its markers is present on
// its copied gap and on the frame either side (but for the side a start or end
// cluster touches, where the test trial is cropped), leaving frames after
// (before) a start (end) copy and off the trial's ends otherwise. A cluster
// touching both ends has none.
std::vector<std::ptrdiff_t> Shifts(const Trial& trial, const std::vector<Gap>& gaps, const Cluster& c) {
  std::vector<std::ptrdiff_t> out;
  if (c.at_start && c.at_end) return out;
  const std::ptrdiff_t frames = static_cast<std::ptrdiff_t>(trial.frames);
  const std::ptrdiff_t span = static_cast<std::ptrdiff_t>(c.last - c.first);
  // run[m][f]: frames present from f onwards; computed per marker of the
  // cluster.
  std::vector<std::pair<std::size_t, std::vector<std::size_t>>> runs;
  auto run_of = [&](std::size_t marker) -> const std::vector<std::size_t>& {
    for (const auto& r : runs)
      if (r.first == marker) return r.second;
    std::vector<std::size_t> run(trial.frames + 1, 0);
    for (std::size_t f = trial.frames; f-- > 0;) run[f] = trial.present(f, marker) ? run[f + 1] + 1 : 0;
    runs.emplace_back(marker, std::move(run));
    return runs.back().second;
  };
  for (std::ptrdiff_t first = 0; first + span < frames; ++first) {
    const std::ptrdiff_t shift = first - static_cast<std::ptrdiff_t>(c.first);
    if (shift == 0) continue;
    if (c.at_start ? first + span + 1 >= frames : first < 1) continue;
    if (c.at_end ? first < 1 : first + span + 1 >= frames) continue;
    bool ok = true;
    for (std::size_t i : c.gaps) {
      const Gap& g = gaps[i];
      const bool open_before = c.at_start && g.first == 0, open_after = c.at_end && g.last + 1 == trial.frames;
      const std::ptrdiff_t from = static_cast<std::ptrdiff_t>(g.first) + shift - (open_before ? 0 : 1);
      const std::ptrdiff_t to = static_cast<std::ptrdiff_t>(g.last) + shift + (open_after ? 0 : 1);
      if (from < 0 || to >= frames ||
          run_of(g.marker)[static_cast<std::size_t>(from)] < static_cast<std::size_t>(to - from + 1)) {
        ok = false;
        break;
      }
    }
    if (ok) out.push_back(shift);
  }
  return out;
}

struct TestTrial {
  std::vector<Copy> copies;
  bool cropped = false;  // holds one start or end copy, cropped to it: nothing else fits
};

void FillAuto(Trial& trial, MethodContext& ctx) {
  const std::vector<Candidate> candidates = Candidates(ctx.options);
  const std::size_t nc = candidates.size(), ng = ctx.gaps.size();
  const double mm = MillimetresPerUnit(trial.units);
  std::vector<bool> skip(ng, false);
  for (std::size_t i = 0; i < ng; ++i) {
    const Gap& g = ctx.gaps[i];
    if (g.length() == trial.frames) {
      ctx.reasons[i] = "the marker has no valid sample at all";
      skip[i] = true;
    } else if (ctx.options.max_gap_frames > 0 && g.length() > static_cast<std::size_t>(ctx.options.max_gap_frames)) {
      skip[i] = true;  // Fill() leaves it missing and says why
    }
  }

  // 1. The clusters, and where each can be copied; a cluster that fits nowhere
  // is tested gap by gap.
  std::vector<Cluster> clusters;
  std::vector<std::vector<std::ptrdiff_t>> shifts;
  for (Cluster& c : Clusters(ctx.gaps, skip, trial.frames)) {
    auto s = Shifts(trial, ctx.gaps, c);
    if (!s.empty() || c.gaps.size() == 1) {
      clusters.push_back(std::move(c));
      shifts.push_back(std::move(s));
      continue;
    }
    for (std::size_t i : c.gaps) {
      Cluster single{
          {i}, ctx.gaps[i].first, ctx.gaps[i].last, ctx.gaps[i].first == 0, ctx.gaps[i].last + 1 == trial.frames};
      shifts.push_back(Shifts(trial, ctx.gaps, single));
      clusters.push_back(std::move(single));
    }
  }
  for (std::size_t k = 0; k < clusters.size(); ++k)
    if (shifts[k].empty())
      for (std::size_t i : clusters[k].gaps)
        ctx.notes.push_back("auto: " + trial.labels[ctx.gaps[i].marker] + " frames " +
                            std::to_string(ctx.gaps[i].first) + "-" + std::to_string(ctx.gaps[i].last) +
                            ": no stretch of the trial with the gap's shape to "
                            "test the candidates on; candidates "
                            "tried in the listed order");

  // 2. The test trials of every round: copies placed greedily, preferring
  // frames away from the trial's own
  //    clusters and from the other copies of the same test trial (one frame
  //    apart at least).
  std::vector<TestTrial> tests;
  auto overlaps = [](std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1) { return a0 <= b1 && b0 <= a1; };
  // The work budget: the test trials of all rounds together hold at most max(frames, auto_trials × min(frames,
  // kTestFrames)) frames (one full-length test trial at least), so that a long recording with hundreds of gaps (one copy each, a test trial for every few) costs a few
  // fills, not a hundred. A cluster that does not fit in a round's budget is not tested in that round; the
  // clusters take their turns in a seeded order that differs from round to round.
  const std::size_t budget = std::max(
      trial.frames, static_cast<std::size_t>(ctx.options.auto_trials) * std::min<std::size_t>(trial.frames, kTestFrames));
  std::size_t spent = 0;
  auto length_of = [](const TestTrial& t) { return t.copies.front().hi - t.copies.front().lo + 1; };
  for (int round = 0; round < ctx.options.auto_trials; ++round) {
    SplitMix64 rng((static_cast<std::uint64_t>(static_cast<std::uint32_t>(ctx.options.auto_seed)) << 32) |
                   static_cast<std::uint32_t>(round));
    const std::size_t first_test = tests.size();
    std::vector<std::size_t> turn(clusters.size());
    for (std::size_t k = 0; k < turn.size(); ++k) turn[k] = k;
    if (round > 0)  // round 0 keeps the time order; later rounds shuffle (Fisher–Yates)
      for (std::size_t k = turn.size(); k > 1; --k) std::swap(turn[k - 1], turn[rng.Below(k)]);
    for (const std::size_t k : turn) {
      const Cluster& c = clusters[k];
      if (shifts[k].empty()) continue;
      auto copy_span = [&](std::ptrdiff_t shift) {
        return std::make_pair(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c.first) + shift),
                              static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c.last) + shift));
      };
      auto clear_of_own = [&](std::ptrdiff_t shift) {
        const auto [a, b] = copy_span(shift);
        for (const Cluster& o : clusters)
          if (overlaps(a, b, o.first, o.last)) return false;
        return true;
      };
      // Among the places it may go, a copy goes near the cluster itself (one of the 4·auto_trials nearest, at
      // random), where the movement is most like the gap's own.
      auto pick = [&](std::vector<std::ptrdiff_t> from) {
        std::stable_sort(from.begin(), from.end(),
                         [](std::ptrdiff_t a, std::ptrdiff_t b) { return std::abs(a) < std::abs(b); });
        const std::size_t near =
            std::min<std::size_t>(from.size(), 4 * static_cast<std::size_t>(ctx.options.auto_trials));
        return from[rng.Below(near)];
      };
      if (c.at_start || c.at_end) {  // a test trial of its own, cropped at the copy
        std::vector<std::ptrdiff_t> clear;
        for (std::ptrdiff_t s : shifts[k])
          if (clear_of_own(s)) clear.push_back(s);
        const std::ptrdiff_t s = pick(clear.empty() ? shifts[k] : clear);
        const auto [a, b] = copy_span(s);
        const TestTrial cropped{{{k, s, c.at_start ? a : 0, c.at_end ? b : trial.frames - 1}}, true};
        if (spent + length_of(cropped) > budget) continue;
        spent += length_of(cropped);
        tests.push_back(cropped);
        continue;
      }
      bool placed = false;
      for (int strict = 1; strict >= 0 && !placed; --strict)
        for (std::size_t t = first_test; t < tests.size() && !placed; ++t) {
          if (tests[t].cropped) continue;
          std::vector<std::ptrdiff_t> fits;
          for (std::ptrdiff_t s : shifts[k]) {
            const auto [a, b] = copy_span(s);
            bool ok = !strict || clear_of_own(s);
            for (const Copy& o : tests[t].copies) {  // at least one frame between two copies
              const std::size_t oa =
                  static_cast<std::size_t>(static_cast<std::ptrdiff_t>(clusters[o.cluster].first) + o.shift);
              const std::size_t ob =
                  static_cast<std::size_t>(static_cast<std::ptrdiff_t>(clusters[o.cluster].last) + o.shift);
              ok = ok && !overlaps(a, b + 1, oa, ob + 1);
            }
            if (ok) fits.push_back(s);
          }
          if (fits.empty()) continue;
          tests[t].copies.push_back({k, pick(fits), 0, trial.frames - 1});
          placed = true;
        }
      if (!placed && spent + trial.frames <= budget) {
        std::vector<std::ptrdiff_t> clear;
        for (std::ptrdiff_t s : shifts[k])
          if (clear_of_own(s)) clear.push_back(s);
        tests.push_back({{{k, pick(clear.empty() ? shifts[k] : clear), 0, trial.frames - 1}}, false});
        spent += trial.frames;
      }
    }
  }

  // 3. Every candidate fills every test trial (squared errors are summed per gap and candidate), and, for step 4,
  //    every gap of the input once. These fills are independent jobs (ctx.jobs may run them at once); each keeps
  //    what it found in its own slot, and the slots are merged in the order of the jobs' indices, so that the sums,
  //    and so the ranking, are the same bits however the jobs ran. A test job makes its own knocked-out copy and
  //    drops it when done, so that run in order the jobs hold no more trials at once than one fill after another.
  struct TestPlan {
    std::size_t lo, hi;               // the test trial: frames [lo, hi] of the input
    std::vector<Gap> copied;          // the gaps of its copies, in its frames
    std::vector<std::size_t> of_gap;  // the input's gap each copy is of
  };
  std::vector<TestPlan> plans(tests.size());
  for (std::size_t t = 0; t < tests.size(); ++t) {
    TestPlan& plan = plans[t];
    plan.lo = tests[t].copies.front().lo;
    plan.hi = tests[t].copies.front().hi;
    for (const Copy& copy : tests[t].copies)
      for (std::size_t i : clusters[copy.cluster].gaps) {
        const Gap& g = ctx.gaps[i];
        plan.copied.push_back(
            {g.marker, static_cast<std::size_t>(static_cast<std::ptrdiff_t>(g.first) + copy.shift) - plan.lo,
             static_cast<std::size_t>(static_cast<std::ptrdiff_t>(g.last) + copy.shift) - plan.lo});
        plan.of_gap.push_back(i);
      }
  }
  // What candidate c's fill of a test trial found, per copy: whether it filled the copy whole, and if so the squared
  // distance to the truth of each of its samples (trial units²).
  struct TestFound {
    std::vector<std::uint8_t> whole;
    std::vector<std::vector<double>> squared;
  };
  auto runs_on = [&](std::size_t t, std::size_t c) { return !tests[t].cropped || candidates[c].method->fills_edges; };
  const Trial input = Crop(trial, 0, trial.frames - 1);  // without the source file, which methods never read
  std::vector<std::size_t> fill_gaps;
  std::vector<Gap> mine;
  std::size_t mine_samples = 0;
  for (std::size_t i = 0; i < ng; ++i)
    if (!skip[i]) {
      fill_gaps.push_back(i);
      mine.push_back(ctx.gaps[i]);
      mine_samples += ctx.gaps[i].length();
    }
  std::vector<Trial> filled(nc);
  std::vector<std::vector<std::string>> reasons(nc);
  std::vector<std::vector<std::vector<double>>> sigmas(nc);  // each candidate's σ per gap of `mine`
  // The jobs: the test fills, test by test, then each candidate's fill of the input (the heaviest).
  struct JobOf {
    std::size_t test, candidate;  // test == tests.size(): the fill of the input
  };
  std::vector<JobOf> jobs;
  std::vector<double> weights;  // the missing samples a job fills
  for (std::size_t t = 0; t < tests.size(); ++t)
    for (std::size_t c = 0; c < nc; ++c)
      if (runs_on(t, c)) {
        jobs.push_back({t, c});
        std::size_t n = 0;
        for (const Gap& g : plans[t].copied) n += g.length();
        weights.push_back(static_cast<double>(n));
      }
  for (std::size_t c = 0; c < nc && !mine.empty(); ++c) {
    jobs.push_back({tests.size(), c});
    weights.push_back(static_cast<double>(mine_samples));
  }
  std::vector<TestFound> found(jobs.size());
  const bool done = ctx.jobs(
      weights,
      [&](std::size_t k, const ProgressFn& job_progress) {
        const auto [t, c] = jobs[k];
        const bool testing = t < tests.size();
        Progress progress([&](double f, std::string_view) {
          return job_progress(f, testing ? "auto: testing candidates" : "auto: filling");
        });
        if (!testing) {
          filled[c] = input;
          if (!RunCandidate(candidates[c], filled[c], mine, ctx.calibration, progress, &reasons[c], &sigmas[c]))
            return;
          // What it wrote passes Fill()'s guard on its own (step 4 says why).
          std::vector<LeftCode> codes(input.state.size(), LeftCode::kNone);
          KeepPlausible(input, candidates[c].options, mine, sigmas[c], filled[c], codes,
                        /*sigma_where_partners_loose=*/false);
          return;
        }
        const TestPlan& plan = plans[t];
        Trial test = Crop(trial, plan.lo, plan.hi);  // the truth, until its copies are knocked out
        for (const Gap& g : plan.copied)
          for (std::size_t f = g.first; f <= g.last; ++f) {
            double* p = test.at(f, g.marker);
            p[0] = p[1] = p[2] = 0.0;
            test.state[test.sample(f, g.marker)] = SampleState::kMissing;
          }
        if (!RunCandidate(candidates[c], test, plan.copied, ctx.calibration, progress)) return;
        TestFound& out = found[k];
        out.whole.assign(plan.copied.size(), 0);
        out.squared.resize(plan.copied.size());
        for (std::size_t j = 0; j < plan.copied.size(); ++j) {
          const Gap& g = plan.copied[j];
          if (!FullyFilled(test, g)) continue;
          out.whole[j] = 1;
          for (std::size_t f = g.first; f <= g.last; ++f)
            out.squared[j].push_back(
                (comparators::Position(test, f, g.marker) - comparators::Position(trial, plan.lo + f, g.marker))
                    .squaredNorm());
        }
      },
      [&](double f, std::string_view stage) { return ctx.progress.Update(f, stage); });
  if (!done || ctx.progress.cancelled()) return;
  std::vector<std::vector<double>> squared(ng, std::vector<double>(nc, 0.0));
  std::vector<std::vector<std::size_t>> samples(ng, std::vector<std::size_t>(nc, 0));
  std::vector<std::vector<bool>> failed(ng, std::vector<bool>(nc, false));
  for (std::size_t k = 0, t = 0; t < tests.size(); ++t)
    for (std::size_t c = 0; c < nc; ++c) {
      const TestPlan& plan = plans[t];
      if (!runs_on(t, c)) {
        for (std::size_t i : plan.of_gap) failed[i][c] = true;
        continue;
      }
      while (jobs[k].test != t || jobs[k].candidate != c) ++k;
      for (std::size_t j = 0; j < plan.copied.size(); ++j) {
        const std::size_t i = plan.of_gap[j];
        if (failed[i][c]) continue;
        if (!found[k].whole[j]) {
          failed[i][c] = true;
          continue;
        }
        for (double e2 : found[k].squared[j]) {
          squared[i][c] += e2 * mm * mm;
          ++samples[i][c];
        }
      }
    }
  std::vector<std::vector<double>> score(ng, std::vector<double>(nc, kUntested));  // RMSE in mm per candidate
  for (std::size_t i = 0; i < ng; ++i)
    for (std::size_t c = 0; c < nc; ++c)
      if (!failed[i][c] && samples[i][c]) score[i][c] = std::sqrt(squared[i][c] / static_cast<double>(samples[i][c]));
  // A gap whose cluster was never tested (no place for a copy, or not within the budget) is ranked by what the
  // tested gaps of about its length showed (lengths within a factor of 2), pooled over their samples; without
  // such gaps, by all tested gaps. Its estimate stays unknown.
  std::vector<bool> tested(ng, false);
  for (std::size_t i = 0; i < ng; ++i)
    for (std::size_t c = 0; c < nc; ++c) tested[i] = tested[i] || samples[i][c] > 0 || failed[i][c];
  auto pooled = [&](std::size_t i, bool similar_only) {
    std::vector<double> sq(nc, 0.0);
    std::vector<std::size_t> count(nc, 0);
    const double len = static_cast<double>(ctx.gaps[i].length());
    for (std::size_t j = 0; j < ng; ++j) {
      if (!tested[j]) continue;
      const double lj = static_cast<double>(ctx.gaps[j].length());
      if (similar_only && (lj > 2.0 * len || len > 2.0 * lj)) continue;
      for (std::size_t c = 0; c < nc; ++c) {
        sq[c] += squared[j][c];
        count[c] += samples[j][c];
      }
    }
    std::vector<double> out(nc, kUntested);
    for (std::size_t c = 0; c < nc; ++c)
      if (count[c]) out[c] = std::sqrt(sq[c] / static_cast<double>(count[c]));
    return out;
  };
  std::vector<std::vector<double>> rank = score;
  for (std::size_t i = 0; i < ng; ++i) {
    if (tested[i] || skip[i]) continue;
    rank[i] = pooled(i, true);
    bool any = false;
    for (double v : rank[i]) any = any || std::isfinite(v);
    if (!any) rank[i] = pooled(i, false);
  }

  // 4. Every candidate has filled every gap once (step 3's jobs), from the input, and what it wrote has passed
  //    Fill()'s guard on its own (so that an implausible stretch of the best candidate goes to the next), but for
  //    σ's bound where only loose partners are measured, which the guard applies to what auto writes
  //    (KeepPlausible: a candidate's sample there still disagrees with the others). Each gap then takes, sample by
  //    sample, the best-ranked candidate that filled the sample (ties: the listed order).
  std::vector<std::vector<std::size_t>> order(ng);
  for (std::size_t i = 0; i < ng; ++i) {
    for (std::size_t c = 0; c < nc; ++c) order[i].push_back(c);
    std::stable_sort(order[i].begin(), order[i].end(),
                     [&](std::size_t a, std::size_t b) { return rank[i][a] < rank[i][b]; });
  }
  const double mm_per_unit = MillimetresPerUnit(trial.units);
  const std::size_t horizon = FramesIn(ctx.options.partnerless_horizon_s, trial.rate);
  // A lone candidate vouches for itself only as far as a second would have to agree with it: 2σ within
  // kDisagreementMm, and within the guard's rule 6 bound on a small volume.
  const double sigma_limit_mm = SigmaLimitMm(input);
  const double vouch_sigma_mm = std::min(sigma_limit_mm, kDisagreementMm / 2.0);
  const std::vector<std::uint8_t> pinned = PinnedByPartners(input);
  const std::size_t blend_side = FramesIn(kBlendSeconds / 2.0, trial.rate);
  char horizon_text[32];
  std::snprintf(horizon_text, sizeof horizon_text, "%g", ctx.options.partnerless_horizon_s);
  for (std::size_t j = 0; j < fill_gaps.size(); ++j) {
    const std::size_t i = fill_gaps[j];
    const Gap& g = ctx.gaps[i];
    std::size_t written = 0;
    const std::size_t len = g.length();
    auto own = [&](std::size_t c, std::size_t k) {  // candidate c's own σ at frame g.first + k, NaN where none
      const std::vector<double>& v = sigmas[c][j];
      return v.size() == len ? v[k] : std::numeric_limits<double>::quiet_NaN();
    };
    auto own_sigma = [&](std::size_t c, std::size_t k) {  // its own σ there, else its ranked RMSE
      return std::isfinite(own(c, k)) ? own(c, k) : rank[i][c];
    };
    const bool one_sided = RunsToAnEnd(g, trial.frames);  // the marker's samples on one side only
    std::vector<std::size_t> offered;              // the candidates that filled the sample, best-ranked first
    std::vector<std::size_t> unsure;               // those that filled it but whose own σ there is too large
    std::vector<std::size_t> dissent;              // of those, the ones far from a lone offered candidate
    std::vector<std::size_t> picks(len, kNone);    // the candidate that writes each frame of the gap
    for (std::size_t f = g.first; f <= g.last; ++f) {
      offered.clear();
      // In a one-sided gap, a candidate whose own σ there puts 2σ beyond the margin of the measured volume says
      // it may be as far off as a sample outside it: it offers nothing, however many partners are measured and
      // whoever agrees with it.
      unsure.clear();
      for (std::size_t c : order[i]) {
        if (filled[c].state_at(f, g.marker) != SampleState::kFilled) continue;
        (one_sided && own(c, f - g.first) > sigma_limit_mm ? unsure : offered).push_back(c);
      }
      // Something vouches for a lone candidate's sample: its own σ, where that keeps 2σ within what a second
      // candidate's agreement would allow (vouch_sigma_mm); three measured partners whose distance ranges are at
      // most 5 % of the measured volume's diagonal wide (PinnedByPartners), against which the guard has checked
      // it as closely as its rule 6 bounds σ; or, in a gap between measured samples, the marker's own samples
      // within partnerless_horizon_s (as the guard's rule 4 lets them tie a sample with no partner measured, and
      // its speed rule holds the fill to both sides). In a gap that runs to the trial's start or end they lie on
      // one side only and hold nothing: a fill may leave them as fast as its donors turn (on the real occlusions
      // rigid put a knee 454 mm off seven frames from its last sample, its own σ 183 mm), so there only the
      // candidate's own σ and the partners vouch.
      // A candidate too unsure to write still dissents: one more than kDisagreementMm from a lone candidate leaves
      // it with nothing to vouch for it, as a second candidate that far off would (on the rolling trial pca was
      // otherwise written alone 700-980 mm from gomes2021_rigid's estimate).
      dissent.clear();
      if (offered.size() == 1)
        for (std::size_t c : unsure) {
          const double apart = mm_per_unit * (comparators::Position(filled[c], f, g.marker) -
                                              comparators::Position(filled[offered.front()], f, g.marker))
                                                 .norm();
          if (apart > kDisagreementMm) dissent.push_back(c);
        }
      const bool vouched = offered.size() == 1 && dissent.empty() &&
                           (own(offered.front(), f - g.first) <= vouch_sigma_mm || pinned[input.sample(f, g.marker)] ||
                            (!one_sided && FramesToOwnSamples(g, f, trial.frames) <= horizon));
      std::size_t pick = Consensus(filled, offered, vouched, rank[i], f, g.marker, mm_per_unit);
      if (pick == kNone && !unsure.empty()) pick = kUnsure;
      const bool leaves = pick == kDisagree || pick == kUncorroborated || pick == kUnsure;
      if (leaves) {
        std::vector<std::string> names, dissenting;
        for (std::size_t c : pick == kUnsure ? unsure : offered) names.push_back(candidates[c].options.method);
        for (std::size_t c : dissent) dissenting.push_back(candidates[c].options.method);
        ExtendLeft(ctx.stretches[i], f, LeftReason(pick, names, dissenting, horizon_text, g, trial.frames));
      }
      if (pick == kNone || leaves) continue;
      picks[f - g.first] = pick;
      if (ctx.chosen[i].empty()) {  // the gap is named after the best-ranked candidate that wrote any of it
        ctx.chosen[i] = candidates[pick].options.method;
        if (std::isfinite(score[i][pick])) ctx.estimated_error_mm[i] = score[i][pick];
      }
      ++written;
    }
    // 6. Where the pick changes between consecutive frames (candidate a up to frame k − 1, b from k), the two are
    //    cross-faded over the frames around k where both filled the sample, at most kBlendSeconds / 2 on each
    //    side and half of each pick's run (so that the blends of neighbouring switches never overlap): the
    //    candidates may lie up to 100 mm apart, and a step would put a spike in every velocity computed from the
    //    fill. p = (1 − α)·a + α·b, α rising linearly from a's side to b's; where no frame has both, the step is
    //    spread over the same reach. Each sample's σ is the candidate's own σ for it where the candidate has one,
    //    else the RMSE that ranked it (docs/algorithm.md, "Uncertainty"); the larger of the two in a blend.
    std::vector<Eigen::Vector3d> at(len);
    std::vector<double> sigma(len, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t k = 0; k < len; ++k)
      if (picks[k] != kNone) {
        at[k] = comparators::Position(filled[picks[k]], g.first + k, g.marker);
        sigma[k] = own_sigma(picks[k], k);
      }
    auto run_length = [&](std::size_t k, int step) {  // frames of picks[k]'s run from k in direction step
      std::size_t n = 0;
      for (std::size_t x = k; x < len && picks[x] == picks[k]; x = step < 0 ? x - 1 : x + 1) {
        ++n;
        if (x == 0 && step < 0) break;
      }
      return n;
    };
    for (std::size_t k = 1; k < len; ++k) {
      const std::size_t a = picks[k - 1], b = picks[k];
      if (a == kNone || b == kNone || a == b) continue;
      const std::size_t reach_a = std::min(blend_side, run_length(k - 1, -1) / 2);
      const std::size_t reach_b = std::min(blend_side, run_length(k, +1) / 2);
      auto both = [&](std::size_t x) {
        return filled[a].state_at(g.first + x, g.marker) == SampleState::kFilled &&
               filled[b].state_at(g.first + x, g.marker) == SampleState::kFilled;
      };
      std::size_t lo = k, hi = k;  // the blend: frames [lo, hi) of the gap
      while (k - lo < reach_a && both(lo - 1)) --lo;
      while (hi - k < reach_b && both(hi)) ++hi;
      for (std::size_t x = lo; x < hi; ++x) {
        const double alpha = static_cast<double>(x - lo + 1) / static_cast<double>(hi - lo + 1);
        at[x] = (1.0 - alpha) * comparators::Position(filled[a], g.first + x, g.marker) +
                alpha * comparators::Position(filled[b], g.first + x, g.marker);
        sigma[x] = std::max(own_sigma(a, x), own_sigma(b, x));
      }
      if (hi > lo || reach_a + reach_b == 0) continue;
      // No frame where both filled (a stops where b starts): the step d between them is spread instead, each
      // side moved towards the other by its share of d, fading to nothing at the end of its reach.
      const Eigen::Vector3d d = at[k] - at[k - 1];
      const double share_a = static_cast<double>(reach_a) / static_cast<double>(reach_a + reach_b);
      for (std::size_t j = 1; j <= reach_a; ++j) {
        at[k - j] += d * (share_a * static_cast<double>(reach_a - j + 1) / static_cast<double>(reach_a + 1));
        sigma[k - j] = std::max(own_sigma(a, k - j), rank[i][b]);
      }
      for (std::size_t j = 0; j < reach_b; ++j) {
        at[k + j] -= d * ((1.0 - share_a) * static_cast<double>(reach_b - j) / static_cast<double>(reach_b + 1));
        sigma[k + j] = std::max(rank[i][a], own_sigma(b, k + j));
      }
    }
    for (std::size_t k = 0; k < len; ++k) {
      if (picks[k] == kNone) continue;
      comparators::WriteFilled(trial, g.first + k, g.marker, at[k]);
      if (std::isfinite(sigma[k])) {
        if (ctx.sigma_mm[i].empty()) ctx.sigma_mm[i].assign(len, std::numeric_limits<double>::quiet_NaN());
        ctx.sigma_mm[i][k] = sigma[k];
      }
    }
    if (written == 0) {
      std::string why;
      for (std::size_t c : order[i]) {
        const std::string& r = reasons[c][j];
        why += (why.empty() ? "" : "; ") + candidates[c].options.method + ": " + (r.empty() ? "left it missing" : r);
      }
      ctx.reasons[i] = "no candidate method could fill it (" + why + ")";
    } else if (written < g.length()) {
      ctx.reasons[i] = "no candidate method could fill these frames plausibly";
    }
  }
}

}  // namespace

MethodInfo AutoMethod() {
  return {"auto",
          "per gap, the candidate (auto_methods) with the lowest error on "
          "knock-outs of the same shape in this trial",
          FillAuto, true, true};
}

}  // namespace gapfill
