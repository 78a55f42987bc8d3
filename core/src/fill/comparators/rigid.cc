// rigid: Vicon Nexus's "Rigid Body Fill". The target is assumed to move rigidly with options.rigid_donors donor
// markers. On each side of the gap the nearest frame where the target and every donor are present (the anchor)
// gives the target's place in the donors' configuration; on every gap frame the donors' least-squares rigid motion
// from the anchor (Kabsch) carries the target along, and the two reconstructions are blended linearly across the
// gap:
//
//   p(f) = (1 − s)·(R_a(f)·p(a) + t_a(f)) + s·(R_b(f)·p(b) + t_b(f)),   s = (f − a) / (b − a),
//
// where (R_x(f), t_x(f)) minimises Σ_donors |R·d(x) + t − d(f)|². The blend spreads whatever non-rigidity there is
// evenly across the gap, so the fill meets both ends exactly.
//
// Donors: the markers present throughout the gap whose distance to the target has the smallest standard deviation
// over the trial (the steadiest, i.e. the most rigidly linked). A gap touching the first or last frame is filled
// from the one anchor that exists: the rigid model needs no second end, only the blend does.
//
// Uncertainty (MethodContext::sigma_mm; docs/algorithm.md, "rigid", step 4): the rigid model is checked on the data
// twice, and σ(f) = √(σ_lag² + σ_fit²), each term blended across the gap like the estimates:
//  - σ_lag, how far the model drifts over time: the target carried from the anchor x by the donors' motion to the
//    frames at lag 1, 2, … on the side of x away from the gap, where the target is measured, misses it by some
//    error; σ_lag(f) is the root mean square of those errors over the lags in [L/2, L], L = |f − x|. Beyond the
//    last lag checked it grows in proportion to L (a limb turning about its donors drifts with time). A marker
//    that swung away from its donors and back while measured may swing away and stay there in the gap: that it
//    was back by some lag says nothing of the gap's frames at that lag. So σ_lag(L) is at least 1/√3 of the
//    largest σ_lag at a lag up to L, the RMS of a miss equally likely anywhere between none and that one. Where the
//    donors' turn since the anchor swings the target about them farther at f than on any frame checked (by
//    S(f) = |(R(f) − I)·(p(x) − c(x))|, c the donors' centroid, against at most S_max), the model was never
//    checked that far, and σ_lag grows by S(f) / S_max (S_max at least ε): a measured side where the body kept
//    still says nothing of the model once it turns. (A translation of the whole body tests no rigid link, so it
//    does not count.) Where no lag could be checked at all (the marker and its donors are never measured together
//    on that side), σ is σ_fit alone.
//  - σ_fit, how well the donors still form the anchor's shape at f: the root mean square of their residuals
//    after the fit, times 1 + (the target's distance from the donors' centroid) / (the donors' spread), the lever
//    through which a rotation error reaches the target.
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "comparator_util.h"
#include "fill/methods.h"

namespace gapfill {
namespace {

constexpr double kMinDonorSpreadMm = 1.0;  // donors closer than this to a common line leave a rotation undetermined
// σ_lag's floor, as a share of the largest σ_lag at a shorter lag: the RMS of a miss equally likely anywhere between
// none and that one, 1/√3 (the header's σ_lag).
constexpr double kReturnedShare = 0.57735026918962576;

// The nearest frame in the direction `step` (−1 or +1) from `start` (exclusive) where `target` and every donor are
// present, or nullopt.
std::optional<std::size_t> Anchor(const Trial& trial, std::size_t target, const std::vector<std::size_t>& donors,
                                  std::size_t start, int step) {
  for (std::size_t f = start; step < 0 ? f > 0 : f + 1 < trial.frames;) {
    f = step < 0 ? f - 1 : f + 1;
    bool all = trial.present(f, target);
    for (std::size_t k = 0; k < donors.size() && all; ++k) all = trial.present(f, donors[k]);
    if (all) return f;
  }
  return std::nullopt;
}

Eigen::MatrixX3d DonorPositions(const Trial& trial, const std::vector<std::size_t>& donors, std::size_t frame) {
  Eigen::MatrixX3d points(donors.size(), 3);
  for (std::size_t k = 0; k < donors.size(); ++k) points.row(k) = comparators::Position(trial, frame, donors[k]);
  return points;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The target's rigid link to its donors at an anchor frame x (`at_x`: the donors' positions there): it carries
// the target to any frame where the donors are present, and says how far that may be off (the header's σ_lag and
// σ_fit, in mm).
class Carrier {
 public:
  Carrier(const Trial& trial, std::size_t target, const std::vector<std::size_t>& donors, std::size_t x,
          const Eigen::MatrixX3d& at_x)
      : trial_(trial), donors_(donors), at_x_(at_x),
        target_at_x_(comparators::Position(trial, x, target)), mm_(MillimetresPerUnit(trial.units)) {
    const Eigen::RowVector3d c = at_x_.colwise().mean();
    arm_ = target_at_x_ - c.transpose();
    const double spread = std::sqrt((at_x_.rowwise() - c).rowwise().squaredNorm().mean());
    lever_ = 1.0 + arm_.norm() / spread;  // spread > 0: the donors are not on a line
  }

  // The carried position; σ_fit; and how far the donors' turn since the anchor swings the target about them,
  // |(R − I)·(target − donors' centroid at the anchor)| (mm): the motion a rigid link has to hold through, which
  // a translation of the whole body does not test.
  struct Estimate {
    Eigen::Vector3d position;
    double fit_sigma_mm;
    double swing_mm;
  };
  Estimate Carry(const Eigen::MatrixX3d& donors_now) const {
    const comparators::RigidMotion motion = comparators::FitRigidMotion(at_x_, donors_now);
    double sq = 0.0;
    for (Eigen::Index k = 0; k < at_x_.rows(); ++k)
      sq += (motion.Apply(at_x_.row(k).transpose()) - donors_now.row(k).transpose()).squaredNorm();
    return {motion.Apply(target_at_x_), std::sqrt(sq / static_cast<double>(at_x_.rows())) * lever_ * mm_,
            (motion.rotation * arm_ - arm_).norm() * mm_};
  }

  // σ_lag for lags 0..max_lag (index = lag; [0] unused), checked on the frames x + outward·lag (outward −1 or +1,
  // away from the gap), NaN everywhere when no lag could be checked; and the farthest the donors' turn swung the
  // target about them on any frame checked (S_max, mm; 0 when none was).
  struct LagCheck {
    std::vector<double> sigma_mm;
    double farthest_mm = 0.0;
  };
  LagCheck LagSigma(std::size_t target, std::size_t x, int outward, std::size_t max_lag) const {
    LagCheck out{std::vector<double>(max_lag + 1, kNaN)};
    std::vector<double> sq(max_lag + 1, 0.0), n(max_lag + 1, 0.0);  // prefix sums over the lags
    for (std::size_t lag = 1; lag <= max_lag; ++lag) {
      sq[lag] = sq[lag - 1];
      n[lag] = n[lag - 1];
      const long y = static_cast<long>(x) + outward * static_cast<long>(lag);
      if (y < 0 || y >= static_cast<long>(trial_.frames)) continue;
      const std::size_t fy = static_cast<std::size_t>(y);
      bool all = trial_.present(fy, target);
      for (std::size_t k = 0; k < donors_.size() && all; ++k) all = trial_.present(fy, donors_[k]);
      if (!all) continue;
      const Estimate carried = Carry(DonorPositions(trial_, donors_, fy));
      const Eigen::Vector3d miss = carried.position - comparators::Position(trial_, fy, target);
      sq[lag] += miss.squaredNorm() * mm_ * mm_;
      n[lag] += 1.0;
      out.farthest_mm = std::max(out.farthest_mm, carried.swing_mm);
    }
    std::size_t last = 0;  // the longest lag checked so far
    for (std::size_t lag = 1; lag <= max_lag; ++lag) {
      const std::size_t from = (lag + 1) / 2;
      const double count = n[lag] - n[from - 1];
      if (count > 0) {
        out.sigma_mm[lag] = std::sqrt((sq[lag] - sq[from - 1]) / count);
        last = lag;
      } else if (last) {
        out.sigma_mm[lag] = out.sigma_mm[last] * static_cast<double>(lag) / static_cast<double>(last);
      }
    }
    // At least 1/√3 of the largest σ_lag at any shorter lag (the header's reason).
    double most = 0.0;
    for (std::size_t lag = 1; lag <= max_lag; ++lag) {
      if (!std::isfinite(out.sigma_mm[lag])) continue;  // no lag checked yet
      most = std::max(most, out.sigma_mm[lag]);
      out.sigma_mm[lag] = std::max(out.sigma_mm[lag], most * kReturnedShare);
    }
    return out;
  }

 private:
  const Trial& trial_;
  const std::vector<std::size_t>& donors_;
  Eigen::MatrixX3d at_x_;
  Eigen::Vector3d target_at_x_;
  Eigen::Vector3d arm_;  // the target from the donors' centroid at the anchor
  double mm_;
  double lever_ = 1.0;
};

void FillRigid(Trial& trial, MethodContext& ctx) {
  const std::size_t wanted = static_cast<std::size_t>(ctx.options.rigid_donors);
  const double min_spread = kMinDonorSpreadMm / MillimetresPerUnit(trial.units);
  comparators::PendingFills fills;
  comparators::DonorDistances distances;
  for (std::size_t i = 0; i < ctx.gaps.size(); ++i) {
    const Gap& g = ctx.gaps[i];
    const auto action = comparators::BeginGap(trial, ctx, i, "rigid-body fill", nullptr);  // edges: one anchor
    if (action == comparators::GapAction::kStop) return;
    if (action == comparators::GapAction::kSkip) continue;
    auto donors = comparators::RankDonors(trial, g.marker, distances.For(trial, g.marker), [&](std::size_t m) {
      return comparators::PresentThroughout(trial, m, g.first, g.last);
    });
    if (donors.size() < wanted) {
      ctx.reasons[i] = "rigid-body fill needs " + std::to_string(wanted) +
                       " donor markers present throughout the gap; found " + std::to_string(donors.size());
      continue;
    }
    donors.resize(wanted);
    const auto before = Anchor(trial, g.marker, donors, g.first, -1);
    const auto after = Anchor(trial, g.marker, donors, g.last, +1);
    if (!before && !after) {
      ctx.reasons[i] = "no frame where the marker and its " + std::to_string(wanted) + " donors are all present";
      continue;
    }
    const Eigen::MatrixX3d donors_before = before ? DonorPositions(trial, donors, *before) : Eigen::MatrixX3d();
    const Eigen::MatrixX3d donors_after = after ? DonorPositions(trial, donors, *after) : Eigen::MatrixX3d();
    if ((before && comparators::SpreadAcrossLine(donors_before) < min_spread) ||
        (after && comparators::SpreadAcrossLine(donors_after) < min_spread)) {
      ctx.reasons[i] = "the donor markers lie on a line, which leaves the rotation about it undetermined";
      continue;
    }
    const std::optional<Carrier> from_before =
        before ? std::optional<Carrier>(std::in_place, trial, g.marker, donors, *before, donors_before) : std::nullopt;
    const std::optional<Carrier> from_after =
        after ? std::optional<Carrier>(std::in_place, trial, g.marker, donors, *after, donors_after) : std::nullopt;
    // The longest lag from an anchor to a frame of the gap (an anchor need not be next to the gap: a donor may be
    // missing there).
    const std::size_t reach = before && after ? *after - *before : before ? g.last - *before : *after - g.first;
    const Carrier::LagCheck lag_before = before ? from_before->LagSigma(g.marker, *before, -1, reach)
                                                : Carrier::LagCheck();
    const Carrier::LagCheck lag_after = after ? from_after->LagSigma(g.marker, *after, +1, reach)
                                              : Carrier::LagCheck();
    // σ_lag at a lag, grown by how much farther the donors' turn swings the target at f than on any frame checked
    // (the header's S(f) / S_max).
    auto lag_sigma = [&](const Carrier::LagCheck& check, std::size_t lag, const Carrier::Estimate& e) {
      const double seen = std::max(check.farthest_mm, ctx.options.measurement_error_mm);
      return check.sigma_mm[lag] * std::max(1.0, e.swing_mm / seen);
    };
    std::vector<double>& sigma = ctx.sigma_mm[i];
    sigma.assign(g.length(), kNaN);
    for (std::size_t f = g.first; f <= g.last; ++f) {
      const Eigen::MatrixX3d now = DonorPositions(trial, donors, f);
      double& sigma_f = sigma[f - g.first];
      if (before && after) {
        const double s = static_cast<double>(f - *before) / static_cast<double>(*after - *before);
        const Carrier::Estimate a = from_before->Carry(now), b = from_after->Carry(now);
        fills.Add(f, g.marker, (1.0 - s) * a.position + s * b.position);
        const double la = lag_sigma(lag_before, f - *before, a), lb = lag_sigma(lag_after, *after - f, b);
        const double lag = std::isfinite(la) && std::isfinite(lb) ? (1.0 - s) * la + s * lb
                                                                  : std::isfinite(la) ? la : lb;
        sigma_f = std::hypot(std::isfinite(lag) ? lag : 0.0, (1.0 - s) * a.fit_sigma_mm + s * b.fit_sigma_mm);
      } else {
        const Carrier::Estimate e = (before ? from_before : from_after)->Carry(now);
        fills.Add(f, g.marker, e.position);
        const double lag = before ? lag_sigma(lag_before, f - *before, e) : lag_sigma(lag_after, *after - f, e);
        sigma_f = std::hypot(std::isfinite(lag) ? lag : 0.0, e.fit_sigma_mm);
      }
    }
  }
  fills.WriteTo(trial);
}

}  // namespace

MethodInfo RigidMethod() {
  return {"rigid",
          "rigid motion (Kabsch) of the rigid_donors steadiest-distance markers from the nearest complete frame on "
          "each side, blended across the gap (Nexus Rigid Body Fill; start/end gaps from one side)",
          FillRigid, true, true};
}

}  // namespace gapfill
