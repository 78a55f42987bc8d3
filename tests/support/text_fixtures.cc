#include "text_fixtures.h"

#include <cmath>
#include <cstring>

#include "synthetic.h"

namespace gapfill::testing {

std::vector<std::uint8_t> Bytes(const std::string& text) { return {text.begin(), text.end()}; }
std::string Text(const std::vector<std::uint8_t>& bytes) { return {bytes.begin(), bytes.end()}; }

Trial AwkwardTrial() {
  Trial t = RigidClusterTrial(40, 5, 120.0, 7);
  t.file_labels = {"LASI", "RASI", "LASI", "Sub ject:LKNE", "R.Heel"};
  t.labels = UniqueLabels(t.file_labels);
  for (std::size_t m = 0; m < t.markers(); ++m) t.source.points[m].label = t.file_labels[m];
  t.first_frame = 17;
  RemoveSamples(t, 0, 0, 4);    // a gap at the start
  RemoveSamples(t, 1, 10, 12);  // in the middle
  RemoveSamples(t, 2, 35, 39);  // at the end
  RemoveSamples(t, 4, 0, 39);   // missing throughout
  t.at(5, 3)[0] = -0.0;
  t.at(6, 3)[1] = 1e-300;
  t.at(7, 3)[2] = 123456789.123456789;
  t.at(8, 3)[0] = 0.1 + 0.2;
  t.at(9, 3)[1] = -4.9e-324;  // the smallest denormal
  return t;
}

void ExpectSameSamples(const Trial& e, const Trial& actual, double tolerance, LabelMatch labels) {
  Trial a = actual;
  ConvertUnits(a, e.units);
  ASSERT_EQ(e.markers(), a.markers());
  ASSERT_EQ(e.frames, a.frames);
  auto strip = [&](const std::string& l) {
    const auto colon = l.rfind(':');
    return labels == LabelMatch::kSameWithoutSubject && colon != std::string::npos ? l.substr(colon + 1) : l;
  };
  if (labels != LabelMatch::kNotCompared)
    for (std::size_t m = 0; m < e.markers(); ++m) EXPECT_EQ(strip(e.file_labels[m]), strip(a.file_labels[m]));
  double worst = 0.0;
  std::size_t state_mismatches = 0;
  for (std::size_t f = 0; f < e.frames; ++f)
    for (std::size_t m = 0; m < e.markers(); ++m) {
      if (e.present(f, m) != a.present(f, m)) {
        if (++state_mismatches <= 5)
          ADD_FAILURE() << "frame " << f << " marker " << e.labels[m] << ": present " << e.present(f, m) << " vs "
                        << a.present(f, m);
        continue;
      }
      if (!e.present(f, m)) continue;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(e.at(f, m)[k] - a.at(f, m)[k]));
    }
  EXPECT_EQ(state_mismatches, 0u);
  EXPECT_LE(worst, tolerance) << "largest coordinate difference";
}

void ExpectError(const std::function<void()>& f, ErrorKind kind, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no error; expected: " << message;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    EXPECT_EQ(std::string(e.what()), message);
  }
}

}  // namespace gapfill::testing
