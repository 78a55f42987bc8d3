#include "plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include <Eigen/Dense>

#include "running_stats.h"

namespace gapfill {
namespace {

// How many partners a marker is checked against, and how many frames their distance statistics read at most
// (evenly spread over the trial, so that a very long trial costs no more than this).
constexpr std::size_t kPartners = 6;
constexpr std::size_t kStatisticsFrames = 4000;
// The measured volume's margin, as a share of its diagonal. A sample whose own σ puts 2σ beyond it (σ above half
// the margin) may be as far off as a sample outside the volume, by the method's own account; where too few
// partners are measured to check it (kPinningPartners), that account decides.
constexpr double kVolumeMargin = 0.1;
constexpr double kSigmaShare = kVolumeMargin / 2.0;
// A fill jumps where two consecutive samples lie farther apart than this many times the speed rule's bound per
// frame: a step no measured movement of the trial comes near, where a solver's frame-to-frame jitter does not
// reach (docs/algorithm.md, "What the data support", rule 7: what 1 would cost).
constexpr double kJumpFactor = 2.0;
// A stretch of a fill at most this long, with samples the guard judged implausible or unsupported on both sides
// of it inside the gap, is left too: the method reached it from the same state that failed on either side.
constexpr double kIslandSeconds = 0.1;
// Partners measured in a sample's frame that pin it down, up to a mirror image; with fewer the σ rule applies.
constexpr std::size_t kPinningPartners = 3;
// A partner's distance range is widened by the larger of kSpreadTolerance of its standard deviations and
// kRelativeTolerance of its mean (docs/algorithm.md, "What the data support": how these were chosen).
constexpr double kSpreadTolerance = 4.0;
constexpr double kRelativeTolerance = 0.2;
// One partner alone condemns a sample when its distance leaves the measured range by more than this many
// tolerances: no joint bends that far beyond what the trial showed, and a majority of looser partners cannot
// outvote it.
constexpr double kGrossTolerances = 3.0;
// Where a method whose σ is checked on the trial's data (MethodInfo::sigma_checked) puts 2σ beyond the volume's
// margin, one measured partner whose distance leaves the measured range by more than this many tolerances
// condemns the sample: the method says it may be that far off, and a partner says it is (rule 6).
constexpr double kWitnessTolerances = 2.0;
// A marker's orientation against three of its partners: the signed volume of the tetrahedron they span over the
// product of its three edges from the marker, in [−1, 1] (0 in the partners' plane, ±1 with the edges at right
// angles). Three partners oriented one way in every frame the trial measured them with the marker, by more than
// this margin, are oriented; a sample beyond the margin on the other side is their mirror image, which no motion
// of a body produces. It is left where it lies farther from each such triple's plane than kMirrorShare of the
// measured volume's diagonal, so that it and its reflection (the truth, if the estimate is that mirror image) are
// more than twice that apart: half the volume's margin, the bound rule 6 puts on σ. Nearer its partners' plane a
// mirror image is a smaller error than the guard is built to catch (docs/algorithm.md, "What the data support",
// rule 8: how both were chosen).
constexpr double kOrientationMargin = 0.05;
constexpr double kMirrorShare = kVolumeMargin / 4.0;

Eigen::Vector3d At(const Trial& t, std::size_t f, std::size_t m) {
  const double* p = t.at(f, m);
  return {p[0], p[1], p[2]};
}

struct Partner {
  std::size_t marker;
  double lo, hi;  // the allowed distance range, tolerance included
  double tol;     // that tolerance
};

// Whether a partner checks a sample closely: its allowed range is at most kSigmaShare of the measured volume's
// `diagonal` wide (in the trial's units, as the range), the bound rule 6 puts on σ. Rule 6 lets σ decide where no
// measured partner does; PinnedByPartners needs three that do.
bool ChecksClosely(const Partner& q, double diagonal) { return q.hi - q.lo <= kSigmaShare * diagonal; }

// How many of the frames read a statistic of a marker with others needs: at least 10, or 2 % of them.
double EnoughFrames(const std::vector<std::size_t>& frames) {
  return std::max(10.0, 0.02 * static_cast<double>(frames.size()));
}

// The steadiest partners of marker i: among the markers measured together with it on enough frames, the kPartners
// whose distance to it varies least.
std::vector<Partner> SteadiestPartners(const Trial& t, std::size_t i, const std::vector<std::size_t>& frames) {
  struct Stats {
    RunningStats d;
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
  };
  const std::size_t n = t.markers();
  std::vector<Stats> s(n);
  for (std::size_t f : frames) {
    if (!t.present(f, i)) continue;
    const Eigen::Vector3d pi = At(t, f, i);
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || !t.present(f, j)) continue;
      const double d = (pi - At(t, f, j)).norm();
      Stats& x = s[j];
      x.d.Add(d);
      x.lo = std::min(x.lo, d);
      x.hi = std::max(x.hi, d);
    }
  }
  const double enough = EnoughFrames(frames);
  std::vector<std::pair<double, std::size_t>> order;  // (σ, j)
  for (std::size_t j = 0; j < n; ++j)
    if (j != i && s[j].d.count() >= enough) order.emplace_back(s[j].d.sd(), j);
  std::sort(order.begin(), order.end());
  std::vector<Partner> out;
  for (std::size_t k = 0; k < order.size() && k < kPartners; ++k) {
    const Stats& x = s[order[k].second];
    const double tol = std::max(kSpreadTolerance * order[k].first, kRelativeTolerance * x.d.mean());
    out.push_back({order[k].second, std::max(0.0, x.lo - tol), x.hi + tol, tol});
  }
  return out;
}

bool Present(const Trial& t, std::size_t f, std::size_t m) { return t.state_at(f, m) != SampleState::kMissing; }

double Orientation(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   const Eigen::Vector3d& c) {
  const Eigen::Vector3d u = a - p, v = b - p, w = c - p;
  const double edges = u.norm() * v.norm() * w.norm();
  return edges > 0.0 ? u.dot(v.cross(w)) / edges : 0.0;
}

// The distance from p to the plane through a, b and c (0 when they are collinear).
double PlaneDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double length = n.norm();
  return length > 0.0 ? std::abs((p - a).dot(n)) / length : 0.0;
}

// Three partners of a marker that the trial always measured on one side of it: `side` is +1 or −1, the sign of
// Orientation(marker, a, b, c) in every frame read where all four are measured.
struct Triple {
  std::size_t a, b, c;
  double side;
};

// The oriented triples among `partners` of marker i, over `frames` (EnoughFrames with all four measured, as
// SteadiestPartners asks of a partner).
std::vector<Triple> OrientedTriples(const Trial& t, std::size_t i, const std::vector<Partner>& partners,
                                    const std::vector<std::size_t>& frames) {
  const double enough = EnoughFrames(frames);
  std::vector<Triple> out;
  for (std::size_t x = 0; x < partners.size(); ++x)
    for (std::size_t y = x + 1; y < partners.size(); ++y)
      for (std::size_t z = y + 1; z < partners.size(); ++z) {
        const std::size_t a = partners[x].marker, b = partners[y].marker, c = partners[z].marker;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        std::size_t count = 0;
        for (std::size_t f : frames) {
          if (!t.present(f, i) || !t.present(f, a) || !t.present(f, b) || !t.present(f, c)) continue;
          const double o = Orientation(At(t, f, i), At(t, f, a), At(t, f, b), At(t, f, c));
          lo = std::min(lo, o);
          hi = std::max(hi, o);
          ++count;
        }
        if (static_cast<double>(count) < enough) continue;
        if (lo > kOrientationMargin) out.push_back({a, b, c, 1.0});
        if (hi < -kOrientationMargin) out.push_back({a, b, c, -1.0});
      }
  return out;
}

// The box of every measured sample of the trial (lo > hi, infinite, when nothing is measured).
void MeasuredBox(const Trial& t, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (std::size_t f = 0; f < t.frames; ++f)
    for (std::size_t m = 0; m < t.markers(); ++m)
      if (Present(t, f, m)) {
        lo = lo.cwiseMin(At(t, f, m));
        hi = hi.cwiseMax(At(t, f, m));
      }
}

double SigmaLimit(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Trial& t) {
  return kSigmaShare * (hi - lo).norm() * MillimetresPerUnit(t.units);
}

void Remove(Trial& out, std::size_t f, std::size_t m, LeftCode code, std::vector<LeftCode>& codes) {
  const std::size_t s = out.sample(f, m);
  out.state[s] = SampleState::kMissing;
  double* p = out.at(f, m);
  p[0] = p[1] = p[2] = 0.0;
  codes[s] = code;
}

// p(t) on [0, 1] from p0 (t = 0) to p1 (t = 1) with end tangents m0, m1 (per unit t).
Eigen::Vector3d Hermite(const Eigen::Vector3d& p0, const Eigen::Vector3d& m0, const Eigen::Vector3d& p1,
                        const Eigen::Vector3d& m1, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * m1;
}

// The frames the partners' statistics read: every one, or at most kStatisticsFrames evenly spread.
std::vector<std::size_t> StatisticsFrames(std::size_t frames) {
  std::vector<std::size_t> out;
  const std::size_t stride = std::max<std::size_t>(1, (frames + kStatisticsFrames - 1) / kStatisticsFrames);
  for (std::size_t f = 0; f < frames; f += stride) out.push_back(f);
  return out;
}

// The whole-body drop-outs, [first, last] each: runs of frames where no marker is measured.
std::vector<std::pair<std::size_t, std::size_t>> Dropouts(const Trial& t) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  auto any = [&](std::size_t f) {
    for (std::size_t m = 0; m < t.markers(); ++m)
      if (Present(t, f, m)) return true;
    return false;
  };
  for (std::size_t a = 0; a < t.frames;) {
    if (any(a)) {
      ++a;
      continue;
    }
    std::size_t b = a;
    while (b + 1 < t.frames && !any(b + 1)) ++b;
    out.emplace_back(a, b);
    a = b + 1;
  }
  return out;
}

// Why rule 1 removes the frames of a drop-out [a, b]. A brief one inside the trial is kDropoutOneSided: step 4
// then interpolates it wherever the marker has samples on both sides, so only that code leaves room for a sample.
LeftCode DropoutCode(std::size_t a, std::size_t b, std::size_t frames, std::size_t brief) {
  return a == 0 || b + 1 == frames ? LeftCode::kDropoutAtEnd
         : b - a + 1 > brief       ? LeftCode::kDropoutLong
                                   : LeftCode::kDropoutOneSided;
}

// Each marker's steadiest partners in `t`, found on first use over StatisticsFrames: the guard's entry points
// walk the gaps, and a marker with several gaps needs them once.
class PartnerTable {
 public:
  explicit PartnerTable(const Trial& t) : t_(t), frames_(StatisticsFrames(t.frames)), of_(t.markers()),
                                          found_(t.markers(), 0) {}
  const std::vector<Partner>& Of(std::size_t m) {
    if (!found_[m]) {
      of_[m] = SteadiestPartners(t_, m, frames_);
      found_[m] = 1;
    }
    return of_[m];
  }
  const std::vector<std::size_t>& frames() const { return frames_; }

 private:
  const Trial& t_;
  std::vector<std::size_t> frames_;
  std::vector<std::vector<Partner>> of_;
  std::vector<std::uint8_t> found_;
};

// Rule 4: whether a sample at frame f of gap g is tied to the body, by a partner measured in its frame or by the
// marker's own samples within `alone` frames.
bool TiedToBody(const Trial& input, const std::vector<Partner>& partners, const Gap& g, std::size_t f,
                std::size_t alone) {
  if (FramesToOwnSamples(g, f, input.frames) <= alone) return true;
  for (const Partner& q : partners)
    if (Present(input, f, q.marker)) return true;
  return false;
}

}  // namespace

double SigmaLimitMm(const Trial& input) {
  Eigen::Vector3d lo, hi;
  MeasuredBox(input, lo, hi);
  return std::isfinite(lo[0]) ? SigmaLimit(lo, hi, input) : std::numeric_limits<double>::infinity();
}

double VolumeMarginMm(const Trial& input) { return SigmaLimitMm(input) * (kVolumeMargin / kSigmaShare); }

std::size_t FramesIn(double seconds, double rate) {
  return static_cast<std::size_t>(std::floor(seconds * rate + 1e-9));
}

std::size_t FramesToOwnSamples(const Gap& g, std::size_t f, std::size_t frames) {
  return std::min(g.first > 0 ? f - g.first + 1 : frames, g.last + 1 < frames ? g.last + 1 - f : frames);
}

void ExtendLeft(std::vector<LeftStretch>& left, std::size_t frame, std::string reason) {
  if (!left.empty() && left.back().last + 1 == frame && left.back().reason == reason)
    left.back().last = frame;
  else
    left.push_back({frame, frame, std::move(reason)});
}

std::string LeftCodeText(LeftCode code, const FillOptions& o) {
  char buf[64];
  switch (code) {
    case LeftCode::kNone:
    case LeftCode::kMethod: return "";
    case LeftCode::kNonFinite: return "the estimate was not finite";
    case LeftCode::kDropoutAtEnd:
      return "no marker at all is measured in these frames, at the trial's start or end (the subject is out of the "
             "capture volume or hidden from every camera); nothing is extrapolated into them";
    case LeftCode::kDropoutLong:
      std::snprintf(buf, sizeof buf, "%g", o.dropout_interpolation_s);
      return std::string("no marker at all is measured in these frames, a drop-out longer than ") + buf +
             " s (dropout_interpolation_s): nothing constrains an estimate there";
    case LeftCode::kDropoutOneSided:
      return "no marker at all is measured in these frames, and the marker has no sample on one side of the drop-out "
             "to interpolate from";
    case LeftCode::kOutsideVolume:
      return "implausible estimate: outside the volume of the trial's measured samples by more than 10 % of its "
             "diagonal";
    case LeftCode::kSigma:
      return "fewer than three of the marker's steadiest partners are measured there to check the estimate, and the "
             "method's own error estimate is too large: 2σ exceeds 10 % of the diagonal of the trial's measured "
             "volume, as far off as a sample outside it";
    case LeftCode::kSigmaLoose:
      return "none of the marker's steadiest partners measured there has a distance range narrower than 5 % of the "
             "diagonal of the trial's measured volume to check the estimate closely, and the method's own error "
             "estimate is too large: 2σ exceeds 10 % of that diagonal, as far off as a sample outside it";
    case LeftCode::kPartnerDistance:
      return "implausible estimate: its distances to the marker's steadiest partners leave the range the trial "
             "measured";
    case LeftCode::kSigmaAndPartner:
      return "implausible estimate: the method's own error estimate is too large (2σ exceeds 10 % of the diagonal "
             "of the trial's measured volume) and its distance to one of the marker's steadiest partners leaves the "
             "range the trial measured by more than twice the tolerance";
    case LeftCode::kMirrored:
      return "implausible estimate: it lies on the other side of the marker's steadiest partners from every frame "
             "the trial measured them together, a mirror image no movement produces";
    case LeftCode::kNoPartner:
      std::snprintf(buf, sizeof buf, "%g", o.partnerless_horizon_s);
      return std::string("none of the marker's steadiest partners is measured there and its own samples are more "
                         "than ") +
             buf + " s away (partnerless_horizon_s): nothing ties an estimate to the body";
    case LeftCode::kNoPartnerKnown:
      std::snprintf(buf, sizeof buf, "%g", o.partnerless_horizon_s);
      return std::string("the marker is measured together with other markers on too few frames to know where it "
                         "belongs, and its own samples are more than ") +
             buf + " s away (partnerless_horizon_s)";
    case LeftCode::kSpeed:
      std::snprintf(buf, sizeof buf, "%g", o.plausibility_speed_factor);
      return std::string("implausible estimate: it moves faster than ") + buf +
             " times the marker's fastest measured speed (plausibility_speed_factor)";
    case LeftCode::kJump:
      std::snprintf(buf, sizeof buf, "%g", 2.0 * o.plausibility_speed_factor);
      return std::string("implausible estimate: the fill jumps between two frames farther than the marker could "
                         "travel at ") +
             buf + " times its fastest measured speed (twice plausibility_speed_factor), so these frames around "
                   "the jump are left";
    case LeftCode::kIsland:
      return "a stretch of at most 0.1 s between frames where the estimate failed the guard's checks: the method "
             "reached it from the same state, and nothing continuous vouches for it";
    case LeftCode::kMaxGapFrames: return "";  // Fill() words it with the gap's length
  }
  return "";
}

void KeepPlausible(const Trial& input, const FillOptions& options, const std::vector<Gap>& gaps,
                   const std::vector<std::vector<double>>& sigma_mm, Trial& out, std::vector<LeftCode>& codes,
                   bool sigma_where_partners_loose) {
  const std::size_t frames = input.frames, n = input.markers();
  // Nothing non-finite is ever written, whatever else holds.
  for (std::size_t s = 0; s < out.state.size(); ++s) {
    const double* p = &out.xyz[3 * s];
    if (input.state[s] == SampleState::kMissing && out.state[s] == SampleState::kFilled &&
        !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
      Remove(out, s / n, s % n, LeftCode::kNonFinite, codes);
  }
  if (frames == 0 || n == 0) return;
  const double eps = options.measurement_error_mm / MillimetresPerUnit(input.units);

  // What the measured samples say: the volume, each marker's fastest speed.
  Eigen::Vector3d lo, hi;
  MeasuredBox(input, lo, hi);
  std::vector<double> max_step(n, 0.0);  // the largest displacement between consecutive measured samples
  std::vector<std::uint8_t> has_step(n, 0);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t m = 0; m < n; ++m) {
      if (!Present(input, f, m)) continue;
      const Eigen::Vector3d p = At(input, f, m);
      if (f > 0 && Present(input, f - 1, m)) {
        max_step[m] = std::max(max_step[m], (p - At(input, f - 1, m)).norm());
        has_step[m] = 1;
      }
    }
  if (!std::isfinite(lo[0])) return;  // nothing measured: no method fills anything
  const double diagonal = (hi - lo).norm();  // of the measured volume, in the trial's units
  const double margin = kVolumeMargin * diagonal;
  const double mirror_reach = kMirrorShare * diagonal;
  const double sigma_limit_mm = SigmaLimit(lo, hi, input);
  const MethodInfo* method = FindMethod(options.method);
  const bool sigma_checked = method && method->sigma_checked;
  // A marker's own fastest step can miss the fastest moments of the trial when its gaps cover them, so the bound
  // is at least the median over the markers of their fastest steps.
  std::vector<double> steps;
  for (std::size_t m = 0; m < n; ++m)
    if (has_step[m]) steps.push_back(max_step[m]);
  double typical_step = 0.0;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
    typical_step = steps[steps.size() / 2];
  }

  // The whole-body drop-outs: whatever a method wrote in them goes (a brief one is interpolated in 4).
  const std::vector<std::pair<std::size_t, std::size_t>> dropouts = Dropouts(input);
  const std::size_t brief = FramesIn(options.dropout_interpolation_s, input.rate);
  for (const auto& [a, b] : dropouts) {
    const LeftCode code = DropoutCode(a, b, frames, brief);
    for (std::size_t f = a; f <= b; ++f)
      for (std::size_t m = 0; m < n; ++m) Remove(out, f, m, code, codes);
  }

  // The method's σ of each gap, found by (marker, first frame): `gaps` may be any subset of the input's gaps.
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, const std::vector<double>*>> sigma_of;
  for (std::size_t i = 0; i < gaps.size() && i < sigma_mm.size(); ++i)
    if (sigma_mm[i].size() == gaps[i].length()) sigma_of.push_back({{gaps[i].marker, gaps[i].first}, &sigma_mm[i]});
  std::sort(sigma_of.begin(), sigma_of.end());
  auto sigmas_of = [&](const Gap& g) -> const std::vector<double>* {
    const std::pair<std::size_t, std::size_t> key{g.marker, g.first};
    const auto it = std::lower_bound(sigma_of.begin(), sigma_of.end(), key,
                                     [](const auto& e, const auto& k) { return e.first < k; });
    return it != sigma_of.end() && it->first == key ? it->second : nullptr;
  };

  // Islands (rule 9): a stretch of at most kIslandSeconds of a fill that the guard left samples of on both sides.
  const std::size_t island = FramesIn(kIslandSeconds, input.rate);
  auto judged = [&](std::size_t f, std::size_t m) {  // left by a rule that read the estimate (not a drop-out)
    switch (codes[out.sample(f, m)]) {
      case LeftCode::kNonFinite: case LeftCode::kOutsideVolume: case LeftCode::kSigma: case LeftCode::kSigmaLoose:
      case LeftCode::kPartnerDistance: case LeftCode::kSigmaAndPartner: case LeftCode::kMirrored:
      case LeftCode::kNoPartner:
      case LeftCode::kNoPartnerKnown: case LeftCode::kSpeed: case LeftCode::kJump:
        return true;
      default:
        return false;
    }
  };
  const std::size_t alone = FramesIn(options.partnerless_horizon_s, input.rate);
  PartnerTable partners_of(input);
  std::vector<std::vector<Triple>> triples_of(n);
  std::vector<std::uint8_t> has_triples(n, 0);
  for (const Gap& g : FindGaps(input)) {
    const std::size_t m = g.marker;
    bool any_filled = false;
    for (std::size_t f = g.first; f <= g.last && !any_filled; ++f)
      any_filled = out.state_at(f, m) == SampleState::kFilled;
    if (!any_filled) continue;

    // 1. The volume, the partners and their orientation (found once per marker, whichever of its gaps needs them
    // first).
    const std::vector<Partner>& partners = partners_of.Of(m);
    if (!has_triples[m]) {
      triples_of[m] = OrientedTriples(input, m, partners, partners_of.frames());
      has_triples[m] = 1;
    }
    const std::vector<double>* sigmas = sigmas_of(g);
    for (std::size_t f = g.first; f <= g.last; ++f) {
      if (out.state_at(f, m) != SampleState::kFilled) continue;
      const Eigen::Vector3d p = At(out, f, m);
      if ((p - p.cwiseMax(lo).cwiseMin(hi)).norm() > margin) {  // its distance from the box
        Remove(out, f, m, LeftCode::kOutsideVolume, codes);
        continue;
      }
      std::size_t checked = 0, outside = 0, close = 0;
      bool gross = false, witness = false;
      for (const Partner& q : partners) {
        if (!Present(input, f, q.marker)) continue;
        ++checked;
        close += ChecksClosely(q, diagonal);
        const double d = (p - At(input, f, q.marker)).norm();
        // Whether d leaves the measured range by more than `tolerances` tolerances ([lo, hi] holds one).
        auto leaves = [&](double tolerances) {
          const double extra = (tolerances - 1.0) * q.tol;
          return d < q.lo - extra || d > q.hi + extra;
        };
        outside += leaves(1.0);
        gross = gross || leaves(kGrossTolerances);
        witness = witness || leaves(kWitnessTolerances);
      }
      // Fewer than kPinningPartners measured leave a sphere or a circle of positions that passes their distances;
      // partners whose allowed ranges are all wider than the σ bound confine it to within that bound in no
      // direction. There the method's own σ must vouch for the sample. NaN (no estimate) passes; an infinite σ
      // does not.
      const double sigma = sigmas ? (*sigmas)[f - g.first] : std::numeric_limits<double>::quiet_NaN();
      if ((checked < kPinningPartners || (close == 0 && sigma_where_partners_loose)) && sigma > sigma_limit_mm) {
        Remove(out, f, m, checked < kPinningPartners ? LeftCode::kSigma : LeftCode::kSigmaLoose, codes);
        continue;
      }
      if (sigma_checked && witness && sigma > sigma_limit_mm) {
        Remove(out, f, m, LeftCode::kSigmaAndPartner, codes);
        continue;
      }
      // The oriented triples measured in its frame: more than half of them on their other side is a mirror image,
      // left where the sample lies farther than the mirror reach from each of their planes.
      auto far_mirror_image = [&] {
        std::size_t judged = 0, mirrored = 0;
        double nearest_plane = std::numeric_limits<double>::infinity();
        for (const Triple& q : triples_of[m]) {
          if (!Present(input, f, q.a) || !Present(input, f, q.b) || !Present(input, f, q.c)) continue;
          ++judged;
          const Eigen::Vector3d a = At(input, f, q.a), b = At(input, f, q.b), c = At(input, f, q.c);
          if (q.side * Orientation(p, a, b, c) >= -kOrientationMargin) continue;
          ++mirrored;
          nearest_plane = std::min(nearest_plane, PlaneDistance(p, a, b, c));
        }
        return 2 * mirrored > judged && nearest_plane > mirror_reach;
      };
      if (!TiedToBody(input, partners, g, f, alone))
        Remove(out, f, m, partners.empty() ? LeftCode::kNoPartnerKnown : LeftCode::kNoPartner, codes);
      else if (checked > 0 && (gross || 2 * outside > checked)) Remove(out, f, m, LeftCode::kPartnerDistance, codes);
      else if (far_mirror_image()) Remove(out, f, m, LeftCode::kMirrored, codes);
    }

    // 2. Speed: the marker cannot have travelled from where it was last measured before the gap (and to where it
    // is next measured after it) faster than factor × its largest measured step per frame (or the markers' median
    // largest step, if that is larger), plus the slack of the step onto the gap (3ε). Measured against those
    // anchors, not frame to frame: a fill that jitters stays, a fill that runs away goes.
    const double step = options.plausibility_speed_factor * std::max(max_step[m], typical_step);
    const double slack = 3.0 * eps;
    const bool before = g.first > 0, after = g.last + 1 < frames;
    const Eigen::Vector3d p_before = before ? At(input, g.first - 1, m) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d p_after = after ? At(input, g.last + 1, m) : Eigen::Vector3d::Zero();
    for (std::size_t f = g.first; f <= g.last; ++f) {
      if (out.state_at(f, m) != SampleState::kFilled) continue;
      const Eigen::Vector3d p = At(out, f, m);
      const bool too_fast =
          (before && (p - p_before).norm() > step * static_cast<double>(f - g.first + 1) + slack) ||
          (after && (p - p_after).norm() > step * static_cast<double>(g.last + 1 - f) + slack);
      if (too_fast) Remove(out, f, m, LeftCode::kSpeed, codes);
    }

    // 3. Continuity: no two consecutive samples of the fill lie farther apart than kJumpFactor times that bound.
    // Whatever jumps, one side of the jump is wrong, and which one the data do not say: a hole is cut around the
    // jump, a frame on each side at a time, until what is kept on either side could be joined at the bound (or
    // the hole reaches the gap's end on one side).
    auto joinable = [&](std::ptrdiff_t a, std::ptrdiff_t b) {  // a < b, both present (filled or measured)
      return (At(out, static_cast<std::size_t>(b), m) - At(out, static_cast<std::size_t>(a), m)).norm() <=
             kJumpFactor * step * static_cast<double>(b - a) + slack;
    };
    const std::ptrdiff_t first = static_cast<std::ptrdiff_t>(g.first), last = static_cast<std::ptrdiff_t>(g.last);
    for (std::ptrdiff_t f = first + 1; f <= last; ++f) {
      if (out.state_at(static_cast<std::size_t>(f - 1), m) != SampleState::kFilled ||
          out.state_at(static_cast<std::size_t>(f), m) != SampleState::kFilled || joinable(f - 1, f))
        continue;
      std::ptrdiff_t lo = f - 1, hi = f;  // the samples either side of the hole
      while (lo >= first && hi <= last && !joinable(lo, hi)) {
        Remove(out, static_cast<std::size_t>(lo), m, LeftCode::kJump, codes);
        Remove(out, static_cast<std::size_t>(hi), m, LeftCode::kJump, codes);
        do --lo; while (lo >= first && !Present(out, static_cast<std::size_t>(lo), m));
        do ++hi; while (hi <= last && !Present(out, static_cast<std::size_t>(hi), m));
      }
      f = hi;
    }

    // Then islands: a stretch of at most `island` frames, with samples the rules above left on both sides of it
    // inside the gap, goes too.
    for (std::size_t f = g.first + 1; f < g.last; ++f) {
      if (out.state_at(f, m) != SampleState::kFilled || !judged(f - 1, m)) continue;
      std::size_t end = f;  // one past the stretch
      while (end <= g.last && out.state_at(end, m) == SampleState::kFilled) ++end;
      if (end <= g.last && end - f <= island && judged(end, m))
        for (std::size_t k = f; k < end; ++k) Remove(out, k, m, LeftCode::kIsland, codes);
      f = end;
    }
  }

  // 4. Whole-body drop-outs: brief ones with the marker's own samples on both sides are interpolated; the rest of
  // each drop-out stays missing.
  for (const auto& [a, b] : dropouts) {
    const bool inside = a > 0 && b + 1 < frames && b - a + 1 <= brief;
    for (std::size_t m = 0; m < n && inside; ++m) {
      if (!Present(out, a - 1, m) || !Present(out, b + 1, m)) continue;
      const double span = static_cast<double>(b - a + 2);  // frames from a − 1 to b + 1
      const Eigen::Vector3d p0 = At(out, a - 1, m), p1 = At(out, b + 1, m);
      const Eigen::Vector3d m0 = a >= 2 && Present(out, a - 2, m) ? Eigen::Vector3d((p0 - At(out, a - 2, m)) * span)
                                                                  : Eigen::Vector3d(p1 - p0);
      const Eigen::Vector3d m1 = b + 2 < frames && Present(out, b + 2, m)
                                     ? Eigen::Vector3d((At(out, b + 2, m) - p1) * span)
                                     : Eigen::Vector3d(p1 - p0);
      for (std::size_t f = a; f <= b; ++f) {
        const Eigen::Vector3d p = Hermite(p0, m0, p1, m1, static_cast<double>(f - a + 1) / span);
        double* q = out.at(f, m);
        for (int k = 0; k < 3; ++k) q[k] = p[k];
        out.state[out.sample(f, m)] = SampleState::kFilled;
        codes[out.sample(f, m)] = LeftCode::kNone;
      }
    }
  }
}

std::vector<std::uint8_t> BeyondTheData(const Trial& input, const FillOptions& options) {
  const std::size_t frames = input.frames, n = input.markers();
  std::vector<std::uint8_t> out(frames * n, 0);
  std::vector<std::uint8_t> brief_dropout(frames, 0);  // step 4 may interpolate there, whatever rule 4 says
  const std::size_t brief = FramesIn(options.dropout_interpolation_s, input.rate);
  for (const auto& [a, b] : Dropouts(input)) {
    const bool interpolated = DropoutCode(a, b, frames, brief) == LeftCode::kDropoutOneSided;
    for (std::size_t f = a; f <= b; ++f) {
      brief_dropout[f] = interpolated;
      for (std::size_t m = 0; m < n && !interpolated; ++m) out[f * n + m] = 1;
    }
  }
  const std::size_t alone = FramesIn(options.partnerless_horizon_s, input.rate);
  PartnerTable partners_of(input);
  for (const Gap& g : FindGaps(input))
    for (std::size_t f = g.first; f <= g.last; ++f)
      if (!brief_dropout[f] && !TiedToBody(input, partners_of.Of(g.marker), g, f, alone)) out[f * n + g.marker] = 1;
  return out;
}

std::vector<std::uint8_t> PinnedByPartners(const Trial& input) {
  const std::size_t frames = input.frames, n = input.markers();
  std::vector<std::uint8_t> out(frames * n, 0);
  Eigen::Vector3d lo, hi;
  MeasuredBox(input, lo, hi);
  if (!std::isfinite(lo[0])) return out;
  const double diagonal = (hi - lo).norm();
  PartnerTable partners_of(input);
  std::vector<std::size_t> narrow;  // the gap's marker's partners with a narrow range
  for (const Gap& g : FindGaps(input)) {
    const std::size_t m = g.marker;
    narrow.clear();
    for (const Partner& q : partners_of.Of(m))
      if (ChecksClosely(q, diagonal)) narrow.push_back(q.marker);
    if (narrow.size() < kPinningPartners) continue;
    for (std::size_t f = g.first; f <= g.last; ++f) {
      std::size_t measured = 0;
      for (std::size_t q : narrow) measured += Present(input, f, q);
      out[f * n + m] = measured >= kPinningPartners;
    }
  }
  return out;
}

}  // namespace gapfill
