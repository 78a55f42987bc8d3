#include "parallel_fill.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

namespace gapfill {

std::vector<SplitJob> SplitJobs(const SplitFill& split, std::size_t per_pass) {
  per_pass = std::max<std::size_t>(per_pass, 1);
  const auto& parts = split.parts();
  std::vector<std::size_t> order(parts.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  auto weight = [&](std::size_t k) { return std::max<std::size_t>(1, parts[k].gap_samples); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weight(a) > weight(b); });
  std::vector<SplitJob> jobs;
  const SplitPasses needed = split.passes();
  for (const PassDirection direction : {PassDirection::kForward, PassDirection::kBackward}) {
    if (!(direction == PassDirection::kForward ? needed.forward : needed.backward)) continue;
    std::vector<SplitJob> bins;
    for (std::size_t k : order) {
      if (bins.size() < per_pass) {
        bins.push_back({direction, {k}, weight(k)});
        continue;
      }
      auto lightest = std::min_element(bins.begin(), bins.end(),
                                       [](const SplitJob& a, const SplitJob& b) { return a.weight < b.weight; });
      lightest->parts.push_back(k);
      lightest->weight += weight(k);
    }
    for (SplitJob& bin : bins) std::sort(bin.parts.begin(), bin.parts.end());
    jobs.insert(jobs.end(), bins.begin(), bins.end());
  }
  std::stable_sort(jobs.begin(), jobs.end(), [](const SplitJob& a, const SplitJob& b) {
    if (a.weight != b.weight) return a.weight > b.weight;
    if (a.direction != b.direction) return a.direction == PassDirection::kForward;
    return a.parts.front() < b.parts.front();
  });
  return jobs;
}

unsigned ThreadCount(unsigned threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

bool RunJobsOnThreads(unsigned threads, const std::vector<double>& weights, const Job& job,
                      const ProgressFn& progress) {
  threads = ThreadCount(threads);
  const std::size_t n = weights.size();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weights[a] > weights[b]; });
  double total = 0.0, done = 0.0;  // done: Σ weight · fraction over the jobs (under `lock`)
  for (double w : weights) total += w;
  std::vector<double> fraction(n, 0.0);  // of each job (under `lock`)
  std::mutex lock;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  auto report = [&](std::size_t k, double f, std::string_view stage) {
    if (stop) return false;
    if (!progress) return true;
    std::lock_guard<std::mutex> guard(lock);
    f = std::clamp(f, 0.0, 1.0);
    done += (f - fraction[k]) * weights[k];
    fraction[k] = f;
    if (!progress(total > 0.0 ? done / total : 0.0, stage)) stop = true;
    return !stop;
  };
  auto work = [&] {
    for (std::size_t i; !stop && (i = next++) < n;) {
      const std::size_t k = order[i];
      try {
        job(k, [&, k](double f, std::string_view stage) { return report(k, f, stage); });
      } catch (...) {
        std::lock_guard<std::mutex> guard(lock);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t spawned = std::min<std::size_t>(threads, std::max<std::size_t>(n, 1)) - 1;
  for (std::size_t t = 0; t < spawned; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return !stop;
}

JobRunner ThreadedJobRunner(unsigned threads) {
  return [threads](const std::vector<double>& weights, const Job& job, const ProgressFn& progress) {
    return RunJobsOnThreads(threads, weights, job, progress);
  };
}

FillResult ParallelFill(const Trial& trial, const FillOptions& options, unsigned threads,
                        const ProgressFn& progress, const Trial* calibration) {
  threads = ThreadCount(threads);
  if (threads < 2) return Fill(trial, options, progress, calibration);
  if (options.method != "gomes2021") return Fill(trial, options, progress, calibration, ThreadedJobRunner(threads));
  const auto start = std::chrono::steady_clock::now();
  // SplitFill validates as Fill() does; an invalid request throws here with Fill()'s message.
  const SplitFill split(trial, options, calibration);
  const std::vector<SplitJob> jobs = SplitJobs(split, 4 * static_cast<std::size_t>(threads));
  if (jobs.size() < 2) return Fill(trial, options, progress, calibration);

  std::vector<double> weights;
  for (const SplitJob& j : jobs) weights.push_back(static_cast<double>(j.weight));
  std::vector<PassEstimates> passes(jobs.size());
  // The passes are 95 % of the work, the fusion the rest (as in split_fill.js).
  const bool done = RunJobsOnThreads(
      threads, weights,
      [&](std::size_t k, const ProgressFn& job_progress) {
        passes[k] = split.Run(jobs[k].direction, jobs[k].parts, job_progress);
      },
      progress ? ProgressFn([&](double f, std::string_view stage) { return progress(0.95 * f, stage); })
               : ProgressFn());
  if (!done) return Fill(trial, options, [](double, std::string_view) { return false; }, calibration);

  std::vector<const PassEstimates*> given;
  for (const PassEstimates& p : passes) given.push_back(&p);
  FillResult result = FuseFillPasses(trial, options, given,
                                     progress ? ProgressFn([&](double f, std::string_view stage) {
                                       return progress(0.95 + 0.05 * f, stage);
                                     })
                                              : ProgressFn(),
                                     calibration);
  result.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace gapfill
