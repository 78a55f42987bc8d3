// Split fills over several engines (workers): gomes2021's two passes, and the parts of each pass (core
// split_fill.h), run at the same time in different workers and fused in the first one, which gives exactly what
// one 'fill' gives, bit for bit. Plain ES module, no Node or DOM API: the page's engine (web/engine.js) and Node
// (wasm/node_worker.mjs, the benchmark) use it alike.
//
//   const filled = await splitFill([engineA, engineB], { method: 'gomes2021' }, { float64: true, onProgress });
//
// An engine is anything with request(message, {onProgress, transfer}) → Promise<reply> that speaks protocol.js to
// a worker holding the trial (node_worker.mjs's client, the page's EngineWorker); all must hold the same trial
// (the fusion refuses passes of another one). An error reply is returned as it is; a rejected request (a worker
// killed or cancelled) rejects, once every engine has finished the job it was running.
//
// The jobs are (direction, part) pairs of the passPlan, heaviest first (by gap samples); each engine takes the next
// job as soon as it has finished its last, so the parts balance the two passes' unequal work (the forward pass of a
// trial may need half as many solver iterations again as the backward one). Each engine plans the fill once (the
// auxiliary markers) and reuses the plan for all its jobs. Fewer than two jobs: one 'fill' in the first engine.
import { Reply, Request, transferablesOf } from './protocol.js';

/**
 * The jobs of a passPlan reply: [{direction, parts: [k, …], weight}], heaviest first, forward before backward.
 * Each pass needed gives one job per part, or, with more parts than `perPass`, its parts packed into `perPass`
 * jobs of about equal weight (largest part first into the lightest job): every job copies the trial once, which
 * matters on a big trial with many parts.
 */
export function splitJobs(plan, perPass = 8) {
  const jobs = [];
  for (const direction of ['forward', 'backward']) {
    if (!plan[direction]) continue;
    const order = plan.parts.map((part, k) => ({ k, weight: Math.max(1, part.samples) }))
      .sort((a, b) => b.weight - a.weight || a.k - b.k);
    const bins = [];
    for (const { k, weight } of order) {
      if (bins.length < perPass) { bins.push({ direction, parts: [k], weight }); continue; }
      const lightest = bins.reduce((a, b) => (b.weight < a.weight ? b : a));
      lightest.parts.push(k);
      lightest.weight += weight;
    }
    for (const bin of bins) bin.parts.sort((a, b) => a - b);
    jobs.push(...bins);
  }
  return jobs.sort((a, b) => b.weight - a.weight || (a.direction === b.direction ? a.parts[0] - b.parts[0] : a.direction === 'forward' ? -1 : 1));
}

/**
 * Fills with gomes2021 in all `engines` at once. Options: float64 (as for 'fill'), onProgress(fraction, stage),
 * stillWanted() (called before each job and before the fusion; throw from it to stop), plan (a passPlan reply the
 * caller already has from engines[0]; else every engine is asked for one at once). Resolves with engines[0]'s
 * 'filled' reply, to which `split` is added: {jobs, engines: [{jobs, seconds, iterations}]} (seconds: the jobs'
 * own clocks), or null when the fill ran in one engine; or with the first error reply.
 */
export async function splitFill(engines, options, { float64 = false, onProgress = null, stillWanted = () => {}, plan = null } = {}) {
  if (!plan) {
    const plans = await Promise.all(engines.map((e) => e.request({ type: Request.PASSES_NEEDED, options })));
    plan = plans[0];
    const failed = plans.find((p) => p.type !== Reply.PASS_PLAN);
    if (failed) return failed;
  } else if (plan.type !== Reply.PASS_PLAN) {
    return plan;
  }
  stillWanted();
  const jobs = splitJobs(plan, 4 * engines.length);
  if (jobs.length < 2 || engines.length < 2) {
    const whole = await engines[0].request({ type: Request.FILL, options, float64 }, { onProgress });
    if (whole.type === Reply.FILLED) whole.split = null;
    return whole;
  }

  const total = jobs.reduce((a, j) => a + j.weight, 0);
  const label = engines.length === 2 ? 'forward and backward passes (two workers)' : `passes (${engines.length} workers)`;
  let finished = 0;  // weight of the jobs done
  const running = new Map();  // job → its fraction done
  const report = () => {
    if (!onProgress) return;
    let done = finished;
    for (const [job, fraction] of running) done += job.weight * fraction;
    onProgress(0.95 * done / total, label);
  };

  const queue = jobs.slice();
  const passes = [];
  let stop = null;  // the first error reply or thrown error: no engine starts another job after it
  const stats = engines.map(() => ({ jobs: 0, seconds: 0, iterations: 0 }));
  await Promise.all(engines.map(async (engine, e) => {
    while (!stop && queue.length) {
      try {
        stillWanted();
      } catch (err) {
        stop = stop ?? { thrown: err };
        return;
      }
      const job = queue.shift();
      running.set(job, 0);
      let reply;
      try {
        reply = await engine.request({ type: Request.FILL_PASS, options, direction: job.direction, parts: job.parts }, {
          onProgress: (fraction) => { running.set(job, fraction); report(); },
        });
      } catch (err) {
        stop = stop ?? { thrown: err };
        return;
      } finally {
        running.delete(job);
      }
      if (reply.type !== Reply.PASSED) { stop = stop ?? { reply }; return; }
      finished += job.weight;
      report();
      passes.push(reply);
      stats[e].jobs++;
      stats[e].seconds += reply.seconds;
      stats[e].iterations += reply.iterations;
    }
  }));
  if (stop) {
    if (stop.reply) return stop.reply;
    throw stop.thrown;
  }
  stillWanted();
  const fused = await engines[0].request({ type: Request.FUSE, options, passes, float64 }, {
    transfer: passes.flatMap(transferablesOf),
    onProgress: onProgress ? (fraction, stage) => onProgress(0.95 + 0.05 * fraction, stage) : null,
  });
  if (fused.type === Reply.FILLED) fused.split = { jobs: jobs.length, engines: stats };
  return fused;
}
