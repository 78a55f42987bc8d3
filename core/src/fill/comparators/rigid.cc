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
#include <optional>
#include <string>

#include "comparator_util.h"
#include "fill/methods.h"

namespace gapfill {
namespace {

constexpr double kMinDonorSpreadMm = 1.0;  // donors closer than this to a common line leave a rotation undetermined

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
    // The target carried from an anchor x to frame f by the donors' rigid motion between them.
    auto carried = [&](const Eigen::MatrixX3d& donors_at_x, std::size_t x, const Eigen::MatrixX3d& donors_now) {
      return comparators::FitRigidMotion(donors_at_x, donors_now).Apply(comparators::Position(trial, x, g.marker));
    };
    for (std::size_t f = g.first; f <= g.last; ++f) {
      const Eigen::MatrixX3d now = DonorPositions(trial, donors, f);
      if (before && after) {
        const double s = static_cast<double>(f - *before) / static_cast<double>(*after - *before);
        fills.Add(f, g.marker,
                  (1.0 - s) * carried(donors_before, *before, now) + s * carried(donors_after, *after, now));
      } else {
        fills.Add(f, g.marker, before ? carried(donors_before, *before, now) : carried(donors_after, *after, now));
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
          FillRigid, true};
}

}  // namespace gapfill
