// ParallelFill (tools/parallel): gomes2021's split run as jobs on threads gives Fill()'s result bit for bit, on a
// generated trial with any number of threads and on a real recording; auto's candidate fills run as jobs on the
// threads and give Fill()'s result too; other methods, cancellation and invalid options behave as Fill(). SplitJobs
// covers each part of each needed pass exactly once, heaviest job first; RunJobsOnThreads runs every job once,
// heaviest first, serialises progress and stops on it.
#include <algorithm>
#include <atomic>
#include <cstring>
#include <mutex>
#include <set>
#include <string>

#include "body_trial.h"
#include "gapfill/error.h"
#include "gapfill/fill.h"
#include "gapfill/formats.h"
#include "gapfill/split_fill.h"
#include "parallel_fill.h"
#include "same_fill.h"
#include "synthetic.h"
#include "test_data.h"
#include "gtest/gtest.h"

namespace gapfill {
namespace {

using testing::ExpectSameFill;

// Gaps in several parts (markers far apart on the body), at the start and the end too.
Trial GappedBody() {
  Trial t = testing::BodyTrial(480);
  testing::RemoveSamples(t, 3, 100, 219);
  testing::RemoveSamples(t, 4, 150, 260);
  testing::RemoveSamples(t, 12, 0, 59);
  testing::RemoveSamples(t, 20, 300, 301);
  testing::RemoveSamples(t, 30, 200, 200);
  testing::RemoveSamples(t, 38, 440, 479);
  return t;
}

TEST(ParallelFill, EqualsFillBitForBitOnAnyNumberOfThreads) {
  const Trial t = GappedBody();
  const FillResult whole = Fill(t, FillOptions{});
  ASSERT_GT(SplitJobs(SplitFill(t, FillOptions{}), 8).size(), 2u);  // the threads really share jobs out
  for (unsigned threads : {2u, 3u, 8u}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    ExpectSameFill(ParallelFill(t, FillOptions{}, threads), whole);
  }
}

TEST(ParallelFill, EqualsFillBitForBitOnARealRecording) {
  GAPFILL_REQUIRE_SHARED_FILE(path, "fullbody/hdm05_mm_01-02_03.c3d");
  Trial t = ReadTrial(testing::ReadFileBytes(path));
  for (std::size_t m = 0; m < 14; ++m) testing::RemoveSamples(t, 1 + 3 * m, 500 + 7 * m, 1099 + 7 * m);
  ExpectSameFill(ParallelFill(t, FillOptions{}, 2), Fill(t, FillOptions{}));
}

TEST(ParallelFill, OtherMethodsAreFillItself) {
  const Trial t = GappedBody();
  FillOptions o;
  o.method = "spline";
  ExpectSameFill(ParallelFill(t, o, 2), Fill(t, o));
}

// auto's candidate fills run as jobs on the threads; the merged result is Fill()'s.
TEST(ParallelFill, AutoEqualsFillBitForBit) {
  const Trial t = GappedBody();
  FillOptions o;
  o.method = "auto";
  const FillResult whole = Fill(t, o);
  for (unsigned threads : {2u, 3u}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    ExpectSameFill(ParallelFill(t, o, threads), whole);
  }
}

TEST(ParallelFill, AutoEqualsFillBitForBitOnARecordingWithNaturalGaps) {
  GAPFILL_REQUIRE_SHARED_FILE(path, "formats/c3dorg_s26_qualisys_Capture0002.c3d");
  const Trial t = ReadTrial(testing::ReadFileBytes(path));
  FillOptions o;
  o.method = "auto";
  ExpectSameFill(ParallelFill(t, o, 2), Fill(t, o));
}

TEST(RunJobsOnThreads, RunsEachJobOnceHeaviestFirstAndRethrowsAJobsException) {
  const std::vector<double> weights = {1.0, 5.0, 2.0, 5.0, 0.0, 3.0};
  std::vector<std::atomic<int>> runs(weights.size());
  std::mutex lock;
  std::vector<std::size_t> started;
  EXPECT_TRUE(RunJobsOnThreads(3, weights, [&](std::size_t k, const ProgressFn& progress) {
    {
      std::lock_guard<std::mutex> guard(lock);
      started.push_back(k);
    }
    ++runs[k];
    progress(1.0, "done");
  }, {}));
  for (std::size_t k = 0; k < weights.size(); ++k) EXPECT_EQ(runs[k].load(), 1) << "job " << k;
  EXPECT_EQ(started.size(), weights.size());
  // Heaviest first (ties: the lower index); on one thread exactly in that order.
  started.clear();
  RunJobsOnThreads(1, weights, [&](std::size_t k, const ProgressFn&) { started.push_back(k); }, {});
  EXPECT_EQ(started, (std::vector<std::size_t>{1, 3, 5, 2, 0, 4}));
  try {
    RunJobsOnThreads(2, weights, [](std::size_t k, const ProgressFn&) {
      if (k == 2) throw Error(ErrorKind::kInvalidOptions, "job 2 failed");
    }, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "job 2 failed");
  }
}

TEST(RunJobsOnThreads, ProgressIsSerialisedRisesToTheEndAndItsFalseStopsTheJobs) {
  const std::vector<double> weights(40, 1.0);
  std::atomic<int> inside{0}, ran{0};
  bool overlapped = false, rising = true;
  double last = -1.0;
  auto job = [&](std::size_t, const ProgressFn& progress) {
    ++ran;
    for (int i = 1; i <= 4; ++i)
      if (!progress(0.25 * i, "step")) return;
  };
  EXPECT_TRUE(RunJobsOnThreads(4, weights, job, [&](double f, std::string_view) {
    overlapped = overlapped || ++inside > 1;
    rising = rising && f >= last - 1e-12;
    last = f;
    --inside;
    return true;
  }));
  EXPECT_FALSE(overlapped);
  EXPECT_TRUE(rising);
  EXPECT_DOUBLE_EQ(last, 1.0);
  EXPECT_EQ(ran.load(), 40);
  ran = 0;
  EXPECT_FALSE(RunJobsOnThreads(4, weights, job, [&](double f, std::string_view) { return f < 0.1; }));
  EXPECT_LT(ran.load(), 40);  // the jobs not yet started when it said stop never start
}

TEST(ParallelFill, CancellingReturnsTheInputUnchanged) {
  const Trial t = GappedBody();
  for (const char* method : {"gomes2021", "auto"}) {
    SCOPED_TRACE(method);
    FillOptions o;
    o.method = method;
    const FillResult r = ParallelFill(t, o, 2, [](double, std::string_view) { return false; });
    EXPECT_TRUE(r.report.cancelled);
    EXPECT_EQ(std::memcmp(r.trial.xyz.data(), t.xyz.data(), t.xyz.size() * sizeof(double)), 0);
    EXPECT_TRUE(r.trial.state == t.state);
  }
}

TEST(ParallelFill, ProgressRisesToTheEnd) {
  const Trial t = GappedBody();
  double last = -1.0;
  bool rising = true;
  ParallelFill(t, FillOptions{}, 2, [&](double f, std::string_view) {
    rising = rising && f >= last - 1e-12;  // serialised: never seen going back
    last = f;
    return true;
  });
  EXPECT_TRUE(rising);
  EXPECT_DOUBLE_EQ(last, 1.0);
}

TEST(ParallelFill, InvalidOptionsThrowWhatFillThrows) {
  const Trial t = GappedBody();
  FillOptions o;
  o.max_auxiliary_markers = 0;
  try {
    ParallelFill(t, o, 2);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidOptions);
    EXPECT_NE(std::string(e.what()).find("max_auxiliary_markers = 0: must be at least 1"), std::string::npos)
        << e.what();
  }
}

TEST(SplitJobs, CoverEveryPartOfEveryNeededPassOnceHeaviestFirst) {
  const Trial t = GappedBody();
  const SplitFill split(t, FillOptions{});
  const std::size_t parts = split.parts().size();
  ASSERT_GE(parts, 4u);
  for (std::size_t per_pass : {1u, 2u, 100u}) {
    const std::vector<SplitJob> jobs = SplitJobs(split, per_pass);
    std::multiset<std::pair<int, std::size_t>> seen;
    std::size_t forward_jobs = 0;
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (j > 0) EXPECT_GE(jobs[j - 1].weight, jobs[j].weight);
      EXPECT_TRUE(std::is_sorted(jobs[j].parts.begin(), jobs[j].parts.end()));
      forward_jobs += jobs[j].direction == PassDirection::kForward;
      for (std::size_t k : jobs[j].parts) seen.insert({static_cast<int>(jobs[j].direction), k});
    }
    EXPECT_EQ(forward_jobs, std::min(per_pass, parts));
    EXPECT_EQ(jobs.size(), 2 * std::min(per_pass, parts));
    for (int d = 0; d < 2; ++d)
      for (std::size_t k = 0; k < parts; ++k) EXPECT_EQ(seen.count({d, k}), 1u) << "pass " << d << " part " << k;
  }
}

}  // namespace
}  // namespace gapfill
