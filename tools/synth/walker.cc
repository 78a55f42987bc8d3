// The synthetic walker: foot trajectories over the gait cycle, legs by inverse kinematics, upper body by periodic
// joint motions.
// Conventions: world X forward (direction of progression), Y left, Z up, mm; the right side is −Y.
#include "walker.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <utility>

#include <Eigen/Geometry>

#include "gapfill/error.h"
#include "gapfill/knockout.h"

namespace gapfill::synth {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double Frac(double x) { return x - std::floor(x); }
double Ease(double u) { return 0.5 - 0.5 * std::cos(kPi * std::clamp(u, 0.0, 1.0)); }  // 0→1, zero slope at ends
double MinJerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

struct Body {
  double thigh, shank, hip_half_width, ankle_height, heel, toe;
  double lumbar, shoulder_half_width, upper_arm, forearm, hand;
  double period;  // s per gait cycle (stride)
  double stride;  // mm per gait cycle
  double phase;   // gait phase of the right leg at t = 0
};

enum Label {
  LFHD, RFHD, LBHD, RBHD, C7, T10, CLAV, STRN, RBAC,
  LSHO, LUPA, LELB, LFRM, LWRA, LWRB, LFIN,
  RSHO, RUPA, RELB, RFRM, RWRA, RWRB, RFIN,
  LFWT, RFWT, LBWT, RBWT,
  LTHI, LKNE, LSHN, LANK, LHEE, LTOE, LMT5,
  RTHI, RKNE, RSHN, RANK, RHEE, RTOE, RMT5,
  kLabels
};

// The gait cycle of one foot, p in [0, 1) from heel strike: heel rocker (pivot on the heel while the foot comes
// down from 18° toes-up), foot flat, heel rise and toe rocker (pivot on the toe to 30° toes-down) until toe-off at
// 62 %, then swing to the next heel strike one stride ahead (minimum-jerk forward motion, 55 mm toe clearance).
constexpr double kHeelRockerEnd = 0.08, kHeelRise = 0.45, kToeOff = 0.62;
constexpr double kStrikePitch = 18.0 * kDeg, kToeOffPitch = -30.0 * kDeg;

struct Foot2d {
  Eigen::Vector2d ankle;  // (forward, up) in the world's sagittal plane, mm
  double pitch;           // foot angle from horizontal, + toes up
};

// Foot pose in cycle `cycle` at phase p; the heel sole lands at x = cycle · stride + x0.
Foot2d FootAt(const Body& b, double cycle, double p, double x0) {
  auto ankle_from_heel = [&](Eigen::Vector2d heel_sole, double pitch) {
    const Eigen::Vector2d f(std::cos(pitch), std::sin(pitch)), u(-f.y(), f.x());
    return Eigen::Vector2d(heel_sole + b.heel * f + b.ankle_height * u);
  };
  auto ankle_from_toe = [&](Eigen::Vector2d toe_sole, double pitch) {
    const Eigen::Vector2d f(std::cos(pitch), std::sin(pitch)), u(-f.y(), f.x());
    return Eigen::Vector2d(toe_sole - b.toe * f + b.ankle_height * u);
  };
  const double heel_x = cycle * b.stride + x0;
  const Eigen::Vector2d heel(heel_x, 0.0), toe(heel_x + b.heel + b.toe, 0.0);
  if (p < kHeelRockerEnd) {
    const double pitch = kStrikePitch * (1.0 - Ease(p / kHeelRockerEnd));
    return {ankle_from_heel(heel, pitch), pitch};
  }
  if (p < kHeelRise) return {ankle_from_heel(heel, 0.0), 0.0};
  if (p < kToeOff) {
    const double pitch = kToeOffPitch * Ease((p - kHeelRise) / (kToeOff - kHeelRise));
    return {ankle_from_toe(toe, pitch), pitch};
  }
  const double u = (p - kToeOff) / (1.0 - kToeOff);
  const Eigen::Vector2d from = ankle_from_toe(toe, kToeOffPitch);
  const Eigen::Vector2d to = ankle_from_heel(Eigen::Vector2d(heel_x + b.stride, 0.0), kStrikePitch);
  const double pitch = kToeOffPitch + (kStrikePitch - kToeOffPitch) * Ease(u);
  Eigen::Vector2d a = from + (to - from) * MinJerk(u);
  a.y() += 55.0 * std::sin(kPi * u) * std::sin(kPi * u);
  return {a, pitch};
}

// Smooth minimum (scale k mm), so the pelvis height has no kink where the limiting leg changes.
double SoftMin(double a, double b, double k) {
  const double m = std::min(a, b);
  return m - k * std::log(std::exp(-(a - m) / k) + std::exp(-(b - m) / k));
}

// Smooth soft-tissue motion of one marker: two slow sinusoids per axis.
struct Wobble {
  std::array<std::array<double, 6>, 3> c;  // per axis: amplitude, frequency (Hz), phase, ×2
  Vector3d At(double t) const {
    Vector3d v;
    for (int k = 0; k < 3; ++k)
      v[k] = c[k][0] * std::sin(2 * kPi * c[k][1] * t + c[k][2]) + c[k][3] * std::sin(2 * kPi * c[k][4] * t + c[k][5]);
    return v;
  }
};

double Gaussian(SplitMix64& rng) {  // Box-Muller
  const double u1 = 1.0 - rng.Uniform(), u2 = rng.Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

Vector3d RotZ(double angle, const Vector3d& v) { return Eigen::AngleAxisd(angle, Vector3d::UnitZ()) * v; }

}  // namespace

const std::vector<std::string>& WalkerLabels() {
  static const std::vector<std::string> labels = {
      "LFHD", "RFHD", "LBHD", "RBHD", "C7",   "T10",  "CLAV", "STRN", "RBAC", "LSHO", "LUPA",
      "LELB", "LFRM", "LWRA", "LWRB", "LFIN", "RSHO", "RUPA", "RELB", "RFRM", "RWRA", "RWRB",
      "RFIN", "LFWT", "RFWT", "LBWT", "RBWT", "LTHI", "LKNE", "LSHN", "LANK", "LHEE", "LTOE",
      "LMT5", "RTHI", "RKNE", "RSHN", "RANK", "RHEE", "RTOE", "RMT5"};
  return labels;
}

Trial MakeWalker(const WalkerOptions& o) {
  if (o.frames < 1 || o.frames > 1000000)
    throw Error(ErrorKind::kInvalidOptions, "walker: frames = " + std::to_string(o.frames) + ": must be in [1, 1000000]");
  if (!(o.rate > 0.0 && o.rate <= 10000.0))
    throw Error(ErrorKind::kInvalidOptions, "walker: rate = " + std::to_string(o.rate) + ": must be in (0, 10000] Hz");

  SplitMix64 rng(o.seed);
  auto around = [&](double v, double spread) { return v * (1.0 + spread * (2.0 * rng.Uniform() - 1.0)); };
  const double scale = around(1.0, 0.06);  // stature
  Body b;
  b.thigh = scale * around(430.0, 0.02);
  b.shank = scale * around(420.0, 0.02);
  b.hip_half_width = scale * 88.0;
  b.ankle_height = scale * 75.0;
  b.heel = scale * 50.0;
  b.toe = scale * 170.0;
  b.lumbar = scale * 100.0;
  b.shoulder_half_width = scale * around(185.0, 0.03);
  b.upper_arm = scale * around(300.0, 0.02);
  b.forearm = scale * around(260.0, 0.02);
  b.hand = scale * 90.0;
  b.period = around(1.1, 0.06) * std::sqrt(scale);
  b.stride = scale * around(1250.0, 0.05);
  b.phase = rng.Uniform();

  std::vector<Wobble> wobble(kLabels);
  for (auto& w : wobble)
    for (auto& axis : w.c)
      axis = {1.2 * rng.Uniform(), 0.2 + 1.5 * rng.Uniform(), 2 * kPi * rng.Uniform(),
              0.6 * rng.Uniform(), 1.5 + 2.5 * rng.Uniform(), 2 * kPi * rng.Uniform()};

  // The right foot's heel lands at cycle · stride + x0, so that the pelvis is over the stance ankle at 30 % of the
  // cycle; the left foot is half a cycle behind.
  const double dt = 1.0 / o.rate, reach = 0.985 * (b.thigh + b.shank);
  const double x0 = 0.3 * b.stride - b.heel;
  Trial trial = MakeEmptyTrial(WalkerLabels(), o.frames, o.rate, Units::kMillimetres);
  for (std::size_t f = 0; f < o.frames; ++f) {
    const double t = static_cast<double>(f) * dt;
    const double cycles = b.phase + t / b.period;  // the right leg's gait phase, unwrapped
    const double pr = Frac(cycles);
    const double pelvis_yaw = 5.0 * kDeg * std::cos(2.0 * kPi * pr);  // the leading leg's hip comes forward
    std::array<Foot2d, 2> foot;  // 0 right, 1 left
    std::array<Vector3d, 2> hip;
    // Pelvis height: as high as both legs reach (hip-ankle distance at most 98.5 % of the leg, 96 % in
    // mid-stance), with a smooth
    // minimum between the two limits. This gives the vertical bob of walking, highest in mid-stance.
    double limit[2];
    const double pelvis_x = b.stride * cycles + 8.0 * std::sin(4.0 * kPi * pr);
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? -1.0 : 1.0;  // +Y is left: lateral is s·Y
      const double cs = cycles + 0.5 * side;
      foot[side] = FootAt(b, std::floor(cs), Frac(cs), x0 - 0.5 * side * b.stride);
      hip[side] = RotZ(pelvis_yaw, Vector3d(0, s * b.hip_half_width, 0));
      const double dx = foot[side].ankle.x() - (pelvis_x + hip[side].x());
      // The stance knee flexes a little in mid-stance (less bob); the swing leg may straighten fully.
      const double stance = Frac(cs) < kToeOff ? std::sin(kPi * Frac(cs) / kToeOff) : 0.0;
      const double r = reach * (1.0 - 0.025 * stance * stance);
      limit[side] = foot[side].ankle.y() + std::sqrt(std::max(0.0, r * r - dx * dx));
    }
    const Vector3d pelvis(pelvis_x, -22.0 * std::sin(2.0 * kPi * pr),  // sway over the stance foot
                          SoftMin(limit[0], limit[1], 6.0) - 6.0);
    std::array<Vector3d, kLabels> m;

    // Pelvis: anterior (ASIS, "FWT") and posterior (PSIS, "BWT") superior iliac spines.
    auto on_pelvis = [&](double x, double y, double z) -> Vector3d {
      return pelvis + RotZ(pelvis_yaw, scale * Vector3d(x, y, z));
    };
    m[LFWT] = on_pelvis(60, 125, 55);
    m[RFWT] = on_pelvis(60, -125, 55);
    m[LBWT] = on_pelvis(-115, 70, 75);
    m[RBWT] = on_pelvis(-115, -70, 75);

    // Legs: two-link inverse kinematics from the hip to the ankle in the sagittal plane (knee forward); the feet
    // track lines at |Y| = hip half-width − 10 mm, so the leg leans in as the pelvis sways (hip adduction).
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? -1.0 : 1.0;
      const Vector3d h = pelvis + hip[side];
      const Eigen::Vector2d ankle = foot[side].ankle - Eigen::Vector2d(h.x(), h.z());  // relative to the hip
      const double d = std::min(ankle.norm(), 0.999 * (b.thigh + b.shank));
      const Eigen::Vector2d u = ankle.normalized();
      const double alpha =
          std::acos(std::clamp((b.thigh * b.thigh + d * d - b.shank * b.shank) / (2.0 * b.thigh * d), -1.0, 1.0));
      const Eigen::Vector2d dt2(u.x() * std::cos(alpha) - u.y() * std::sin(alpha),
                                u.x() * std::sin(alpha) + u.y() * std::cos(alpha));  // thigh, knee forward
      const Eigen::Vector2d knee = b.thigh * dt2, ds = (ankle - knee).normalized(), ds_front(-ds.y(), ds.x());
      const Eigen::Vector2d ff(std::cos(foot[side].pitch), std::sin(foot[side].pitch)), fu(-ff.y(), ff.x());
      const double track_y = s * (b.hip_half_width - 10.0);
      auto world = [&](const Eigen::Vector2d& q, double lateral) {
        const double depth = std::clamp(-q.y() / (b.thigh + b.shank), 0.0, 1.2);
        return Vector3d(h.x() + q.x(), h.y() + (track_y - h.y()) * depth + s * lateral, h.z() + q.y());
      };
      const int base = side == 0 ? RTHI : LTHI;
      m[base + 0] = world(0.6 * b.thigh * dt2, 65.0);                                  // THI
      m[base + 1] = world(knee, 55.0);                                                 // KNE
      m[base + 2] = world(knee + 0.45 * b.shank * ds + 30.0 * ds_front, 35.0);         // SHN
      m[base + 3] = world(ankle, 42.0);                                                // ANK
      m[base + 4] = world(ankle - 55.0 * scale * ff - 35.0 * scale * fu, 0.0);         // HEE
      m[base + 5] = world(ankle + 150.0 * scale * ff - 50.0 * scale * fu, -10.0);      // TOE
      m[base + 6] = world(ankle + 105.0 * scale * ff - 55.0 * scale * fu, 40.0);       // MT5
    }

    // Trunk: leans 6° forward and counter-rotates against the pelvis; head follows the trunk, looking ahead.
    const double trunk_yaw = -4.0 * kDeg * std::cos(2.0 * kPi * pr);
    const Eigen::Matrix3d trunk_r =
        (Eigen::AngleAxisd(trunk_yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(6.0 * kDeg, Vector3d::UnitY())).toRotationMatrix();
    const Vector3d lumbar = pelvis + RotZ(pelvis_yaw, Vector3d(-20.0 * scale, 0, b.lumbar));
    auto on_trunk = [&](double x, double y, double z) { return Vector3d(lumbar + trunk_r * (scale * Vector3d(x, y, z))); };
    m[C7] = on_trunk(-70, 0, 480);
    m[T10] = on_trunk(-110, 0, 230);
    m[CLAV] = on_trunk(60, 0, 430);
    m[STRN] = on_trunk(100, 0, 280);
    m[RBAC] = on_trunk(-105, -75, 340);
    const Eigen::Matrix3d head_r =
        (Eigen::AngleAxisd(0.5 * trunk_yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(-4.0 * kDeg, Vector3d::UnitY())).toRotationMatrix();
    const Vector3d head = on_trunk(25, 0, 590);
    auto on_head = [&](double x, double y, double z) { return Vector3d(head + head_r * (scale * Vector3d(x, y, z))); };
    m[LFHD] = on_head(85, 55, 25);
    m[RFHD] = on_head(85, -55, 25);
    m[LBHD] = on_head(-90, 60, 35);
    m[RBHD] = on_head(-90, -60, 35);

    // Arms swing opposite to the leg of the same side; the elbow flexes more as the arm comes forward.
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? -1.0 : 1.0;
      const double swing = (side == 0 ? -1.0 : 1.0) * std::cos(2.0 * kPi * pr);  // +1: arm forward
      const double shoulder = (4.0 + 18.0 * swing) * kDeg, elbow = (24.0 + 10.0 * swing) * kDeg;
      const double abd = 8.0 * kDeg, fore = shoulder + elbow;
      const Vector3d joint = on_trunk(-20, s * b.shoulder_half_width / scale, 420);
      const Vector3d du = (trunk_r * Vector3d(std::sin(shoulder), s * std::sin(abd), -std::cos(shoulder))).normalized();
      const Vector3d df = (trunk_r * Vector3d(std::sin(fore), s * std::sin(0.5 * abd), -std::cos(fore))).normalized();
      const Vector3d lat = trunk_r * Vector3d(0, s, 0), front = trunk_r * Vector3d(std::cos(fore), 0, std::sin(fore));
      const Vector3d elbow_c = joint + b.upper_arm * du, wrist = elbow_c + b.forearm * df;
      const int base = side == 0 ? RSHO : LSHO;
      m[base + 0] = joint + scale * (15.0 * lat + trunk_r * Vector3d(0, 0, 45));  // SHO (acromion)
      m[base + 1] = joint + 0.55 * b.upper_arm * du + 45.0 * scale * lat;          // UPA
      m[base + 2] = elbow_c + 35.0 * scale * lat;                                  // ELB
      m[base + 3] = elbow_c + 0.5 * b.forearm * df + 35.0 * scale * lat;           // FRM
      m[base + 4] = wrist + 28.0 * scale * front;                                  // WRA (thumb side)
      m[base + 5] = wrist - 28.0 * scale * front + 5.0 * scale * lat;              // WRB (little-finger side)
      m[base + 6] = wrist + b.hand * df + 5.0 * scale * lat;                       // FIN
    }

    for (int i = 0; i < kLabels; ++i) {
      Vector3d q = m[i] + wobble[i].At(t);
      for (int k = 0; k < 3; ++k) q[k] += 0.2 * Gaussian(rng);
      double* out = trial.at(f, static_cast<std::size_t>(i));
      out[0] = q.x();
      out[1] = q.y();
      out[2] = q.z();
      trial.state[trial.sample(f, static_cast<std::size_t>(i))] = SampleState::kMeasured;
    }
  }
  return trial;
}

std::vector<Gap> AddOcclusionGaps(Trial& trial, std::uint64_t seed) {
  if (trial.frames < 20)
    throw Error(ErrorKind::kInvalidOptions,
                "walker gaps: the trial has " + std::to_string(trial.frames) + " frames; gaps need at least 20");
  auto index = [&](const char* label) {
    const auto m = FindMarker(trial, label);
    if (!m) throw Error(ErrorKind::kInvalidOptions, std::string("walker gaps: the trial has no marker ") + label);
    return *m;
  };
  // Markers an arm swinging past the body, the other leg or the trunk itself tends to hide from cameras.
  static const char* const kProne[] = {"LWRA", "LWRB", "LFIN", "RWRA", "RWRB", "RFIN", "LFWT", "RFWT",
                                       "LHEE", "RHEE", "LTOE", "RTOE", "RBAC", "LELB", "RELB", "LMT5",
                                       "RMT5", "LSHN", "RSHN", "STRN"};
  constexpr std::size_t kProneCount = sizeof kProne / sizeof kProne[0];
  SplitMix64 rng(seed ^ 0x6a09e667f3bcc909ULL);
  const std::size_t frames = trial.frames;
  const double max_len = std::min(240.0, frames / 5.0);
  auto length = [&] {  // log-uniform in [3, max_len]
    return static_cast<std::size_t>(std::lround(3.0 * std::pow(max_len / 3.0, rng.Uniform())));
  };
  std::vector<Gap> gaps;
  auto add = [&](std::size_t marker, std::size_t first, std::size_t len) {
    len = std::max<std::size_t>(1, std::min(len, frames - first));
    gaps.push_back({marker, first, first + len - 1});
  };
  add(index(kProne[rng.Below(kProneCount)]), 0, length());  // touches the start
  const bool right = rng.Below(2) == 1;
  const std::size_t len_a = length(), first_a = 1 + rng.Below(frames - len_a - 1);
  add(index(right ? "RWRA" : "LWRA"), first_a, len_a);
  add(index(right ? "RWRB" : "LWRB"), first_a + rng.Below(len_a), length());  // starts inside the first
  const std::size_t count = std::max<std::size_t>(3, frames / 150);
  while (gaps.size() < count) {
    const std::size_t len = length();
    add(index(kProne[rng.Below(kProneCount)]), rng.Below(frames - len + 1), len);
  }
  for (const Gap& g : gaps)
    for (std::size_t f = g.first; f <= g.last; ++f) {
      double* p = trial.at(f, g.marker);
      p[0] = p[1] = p[2] = 0.0;
      trial.state[trial.sample(f, g.marker)] = SampleState::kMissing;
    }
  return gaps;
}

void AddClusterMarkers(Trial& trial, std::size_t markers, std::uint64_t seed) {
  const std::size_t have = trial.markers();
  if (markers < have || markers > 1000)
    throw Error(ErrorKind::kInvalidOptions, "walker clusters: " + std::to_string(markers) + " markers: must be in [" +
                                                std::to_string(have) + ", 1000]");
  struct Segment {
    const char* name;
    const char* a;
    const char* b;
    const char* c;
  };
  static const Segment kSegments[] = {
      // Segments with three markers that move together (the thigh has only two of its own: none there).
      {"PELVIS", "LFWT", "RFWT", "LBWT"}, {"TRUNK", "C7", "CLAV", "T10"},      {"HEAD", "LFHD", "RFHD", "LBHD"},
      {"LSHANK", "LSHN", "LKNE", "LANK"}, {"RSHANK", "RSHN", "RKNE", "RANK"},  {"LFOOT", "LHEE", "LTOE", "LMT5"},
      {"RFOOT", "RHEE", "RTOE", "RMT5"},  {"LFARM", "LFRM", "LWRA", "LELB"},   {"RFARM", "RFRM", "RWRA", "RELB"},
      {"LUARM", "LUPA", "LELB", "LSHO"},  {"RUARM", "RUPA", "RELB", "RSHO"}};
  constexpr std::size_t kSegmentCount = sizeof kSegments / sizeof kSegments[0];
  auto index = [&](const char* label) {
    const auto m = FindMarker(trial, label);
    if (!m) throw Error(ErrorKind::kInvalidOptions, std::string("walker clusters: the trial has no marker ") + label);
    return *m;
  };
  struct Extra {
    std::size_t a, b, c;
    Vector3d offset;  // in the segment's frame
  };
  SplitMix64 rng(seed ^ 0xbb67ae8584caa73bULL);
  std::vector<Extra> extra;
  std::vector<std::string> labels = trial.labels;
  std::vector<std::size_t> per_segment(kSegmentCount, 0);
  for (std::size_t k = 0; have + k < markers; ++k) {
    const std::size_t s = k % kSegmentCount;
    const Segment& g = kSegments[s];
    // One draw per statement, z first: the arguments of one call are evaluated in an unspecified order (GCC right
    // to left, Clang left to right), and the native and WASM builds must make the same walker from one seed.
    const double dz = 2.0 * rng.Uniform() - 1.0;
    const double dy = 2.0 * rng.Uniform() - 1.0;
    const double dx = 2.0 * rng.Uniform() - 1.0;
    Vector3d dir(dx, dy, dz);
    if (dir.norm() < 1e-3) dir = Vector3d::UnitX();
    extra.push_back({index(g.a), index(g.b), index(g.c), (40.0 + 50.0 * rng.Uniform()) * dir.normalized()});
    labels.push_back(std::string(g.name) + std::to_string(++per_segment[s]));
  }
  Trial out = MakeEmptyTrial(labels, trial.frames, trial.rate, trial.units);
  out.first_frame = trial.first_frame;
  for (std::size_t f = 0; f < trial.frames; ++f) {
    for (std::size_t m = 0; m < have; ++m) {
      std::copy(trial.at(f, m), trial.at(f, m) + 3, out.at(f, m));
      out.state[out.sample(f, m)] = trial.state_at(f, m);
    }
    for (std::size_t k = 0; k < extra.size(); ++k) {
      const Extra& e = extra[k];
      if (!trial.present(f, e.a) || !trial.present(f, e.b) || !trial.present(f, e.c)) continue;
      const Vector3d pa(trial.at(f, e.a)), pb(trial.at(f, e.b)), pc(trial.at(f, e.c));
      const Vector3d centre = (pa + pb + pc) / 3.0;
      const Vector3d x = (pb - pa).normalized();
      const Vector3d y = ((pc - pa) - (pc - pa).dot(x) * x).normalized();
      const Vector3d q = centre + e.offset.x() * x + e.offset.y() * y + e.offset.z() * x.cross(y);
      double* p = out.at(f, have + k);
      for (int i = 0; i < 3; ++i) p[i] = q[i] + 0.2 * Gaussian(rng);
      out.state[out.sample(f, have + k)] = SampleState::kMeasured;
    }
  }
  trial = std::move(out);
}

}  // namespace gapfill::synth
