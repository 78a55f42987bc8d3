// Split fills across engines: the forward pass in one module instance (or worker thread), the backward pass in
// another, or the parts of each pass shared out between them, fused: bit-identical to one fill (coordinates,
// states, report). Passes that do not belong together, parts missing or given twice are refused; a pass the trial
// does not need comes back empty and may be left out.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { test, after } from 'node:test';

import { ErrorKind, REPLIES, Reply, Request, transferablesOf } from '../../wasm/protocol.js';
import { handle } from '../../wasm/worker.js';
import { splitFill, startNodeWorker } from '../../wasm/node_worker.mjs';
import { splitJobs } from '../../wasm/split_fill.js';
import { dist, loadCore, sharedFile, skipWithoutShared, straightLinesCsv } from './support.mjs';

const [coreA, coreB, coreC] = await Promise.all([loadCore(), loadCore(), loadCore()]);

// A request through worker.js's functions, checking that each reply is one the protocol allows for it.
let nextId = 1;
function run(core, request) {
  const message = { id: nextId++, ...request };
  const progress = [];
  const final = handle(core, message, (m) => progress.push(m));
  for (const m of [...progress, final]) assert.ok(REPLIES[message.type].includes(m.type), `${message.type} may answer ${m.type}`);
  return final;
}

// A generated trial with gaps in the middle, at the start and at the end (bare clone: no shared data needed).
function generatedCsv() {
  return straightLinesCsv(300, 6, (f, m) => (m === 1 && f >= 100 && f < 160) || (m === 2 && f >= 130 && f < 200) ||
                                            (m === 4 && f < 40) || (m === 5 && f >= 270));
}

function loadAll(cores, name, bytes) {
  for (const core of cores) assert.equal(run(core, { type: Request.LOAD, name, bytes: bytes.slice() }).type, Reply.LOADED);
}

// The fill of `core` (alone) and the split fill of a and b must agree bit for bit.
function assertSameFill(split, whole) {
  assert.equal(split.type, Reply.FILLED, split.message);
  assert.equal(whole.type, Reply.FILLED, whole.message);
  assert.equal(Buffer.compare(Buffer.from(split.points64.buffer), Buffer.from(whole.points64.buffer)), 0, 'coordinates differ');
  assert.deepEqual(split.states, whole.states);
  const { seconds: s1, ...a } = split.report;
  const { seconds: s2, ...b } = whole.report;
  assert.deepEqual(a, b);
  assert.deepEqual(split.gaps, whole.gaps);
}

function splitInModules(a, b, options) {
  const plan = run(a, { type: Request.PASSES_NEEDED, options });
  assert.equal(plan.type, Reply.PASS_PLAN, plan.message);
  const forward = plan.forward ? run(a, { type: Request.FILL_PASS, options, direction: 'forward' }) : null;
  const backward = plan.backward ? run(b, { type: Request.FILL_PASS, options, direction: 'backward' }) : null;
  for (const p of [forward, backward]) if (p) assert.equal(p.type, Reply.PASSED, p.message);
  return { plan, forward, backward, filled: run(a, { type: Request.FUSE, options, forward, backward, float64: true }) };
}

test('two module instances, one pass each, fused: the same bits as one fill (generated trial, ends included)', () => {
  loadAll([coreA, coreB, coreC], 'lines.csv', generatedCsv());
  for (const options of [{ method: 'gomes2021' }, { method: 'gomes2021', bidirectional: false }]) {
    const { plan, forward, backward, filled } = splitInModules(coreA, coreB, options);
    assert.deepEqual({ forward: plan.forward, backward: plan.backward }, { forward: true, backward: true });
    // Compact: only samples inside gaps cross, never a frames × markers × 3 copy.
    const missing = 60 + 70 + 40 + 30;
    assert.ok(forward.samples.length <= missing && backward.samples.length <= missing);
    assert.ok(forward.samples instanceof Uint32Array && forward.xyz instanceof Float64Array);
    assert.equal(forward.xyz.length, 3 * forward.samples.length);
    assert.ok(forward.problems > 0 && Number.isInteger(forward.iterations), 'the pass says how much it solved');
    assert.equal(forward.variance.length, forward.samples.length, 'the solver variance of each sample crosses too');
    assert.deepEqual(transferablesOf(forward).length, 4);  // covers, samples, xyz, variance
    const whole = run(coreC, { type: Request.FILL, options, float64: true });
    assert.ok(whole.report.gaps.some((g) => g.sigmaMm && g.sigmaMm.some(Number.isFinite)), 'gomes2021 reports σ');
    assertSameFill(filled, whole);  // σ included: the split fill reports the σ of the whole one
  }
});

test('a trial that needs one pass only: the other is left out of the fuse', () => {
  const bytes = straightLinesCsv(200, 5, (f, m) => m === 2 && f >= 50 && f < 90);
  loadAll([coreA, coreB, coreC], 'one-pass.csv', bytes);
  const options = { method: 'gomes2021', bidirectional: false };
  const { plan, backward, filled } = splitInModules(coreA, coreB, options);
  assert.deepEqual({ forward: plan.forward, backward: plan.backward }, { forward: true, backward: false });
  assert.equal(backward, null);
  assertSameFill(filled, run(coreC, { type: Request.FILL, options, float64: true }));
  const unneeded = run(coreB, { type: Request.FILL_PASS, options, direction: 'backward' });
  assert.equal(unneeded.samples.length, 0);
});

test('two module instances agree with one fill on a real trial with its own gaps', (t) => {
  if (skipWithoutShared(t, 'formats/c3dorg_s01_Eb015pi_intel_int.c3d')) return;
  loadAll([coreA, coreB, coreC], 'real.c3d', fs.readFileSync(sharedFile('formats/c3dorg_s01_Eb015pi_intel_int.c3d')));
  const options = { method: 'gomes2021' };
  assertSameFill(splitInModules(coreA, coreB, options).filled, run(coreC, { type: Request.FILL, options, float64: true }));
});

test('fuse refuses passes of another trial, the wrong direction, bad arrays, and a method without passes', () => {
  loadAll([coreA, coreC], 'lines.csv', generatedCsv());
  loadAll([coreB], 'one-pass.csv', straightLinesCsv(200, 5, (f, m) => m === 2 && f >= 50 && f < 90));
  const options = { method: 'gomes2021' };
  const forward = run(coreA, { type: Request.FILL_PASS, options, direction: 'forward' });
  const otherBackward = run(coreB, { type: Request.FILL_PASS, options, direction: 'backward' });
  const refused = (request) => {
    const r = run(coreA, { type: Request.FUSE, options, ...request });
    assert.equal(r.type, Reply.ERROR);
    assert.equal(r.kind, ErrorKind.INVALID_OPTIONS);
    return r.message;
  };
  assert.equal(refused({ forward, backward: otherBackward }),
               'backward pass: it ran on a trial of 200 frames × 5 markers; this one has 300 × 6');
  assert.equal(refused({ forward, backward: forward }), 'backward pass: the estimates given are of the forward pass');
  assert.equal(refused({ forward: null, backward: null }), 'forward pass: needed (a gap has a valid sample before it) but not given');
  assert.equal(refused({ forward: { ...forward, samples: Array.from(forward.samples) }, backward: null }),
               'fuse: forward.samples must be a Uint32Array');
  assert.equal(refused({ forward: { ...forward, fingerprint: 'xyz' }, backward: null }),
               'fuse: forward.fingerprint = xyz: must be 16 hexadecimal digits');
  const direction = run(coreA, { type: Request.FILL_PASS, options, direction: 'sideways' });
  assert.equal(direction.message, "direction = sideways: must be 'forward' or 'backward'");
  const linear = run(coreA, { type: Request.FILL_PASS, options: { method: 'linear' }, direction: 'forward' });
  assert.equal(linear.message, "split fills run gomes2021's passes; method = linear has none");
});

// Markers that all move alike: every distance is constant, so A_i is the six markers of lowest index, and markers
// 7, 9 and 11 (each with a gap) are parts of their own.
function threePartsCsv() {
  return straightLinesCsv(300, 12, (f, m) => (m === 7 && f >= 40 && f < 90) || (m === 9 && f >= 60 && f < 130) ||
                                             (m === 11 && f < 30));
}

test('the parts of each pass, run alternately in two instances and fused: the same bits as one fill', () => {
  loadAll([coreA, coreB, coreC], 'parts.csv', threePartsCsv());
  const options = { method: 'gomes2021' };
  const plan = run(coreA, { type: Request.PASSES_NEEDED, options });
  assert.equal(plan.type, Reply.PASS_PLAN, plan.message);
  assert.deepEqual(plan.parts, [{ markers: [7], samples: 50 }, { markers: [9], samples: 70 }, { markers: [11], samples: 30 }]);
  const passes = [];
  let k = 0;
  for (const direction of ['forward', 'backward']) {
    for (let part = 0; part < plan.parts.length; part++) {
      const pass = run(k++ % 2 ? coreB : coreA, { type: Request.FILL_PASS, options, direction, parts: [part] });
      assert.equal(pass.type, Reply.PASSED, pass.message);
      assert.deepEqual(Array.from(pass.covers), plan.parts[part].markers);
      for (const s of pass.samples) assert.equal(s % 12, plan.parts[part].markers[0]);
      passes.push(pass);
    }
  }
  // Marker 11's gap is at the start: only the backward pass serves it.
  assert.equal(passes[2].samples.length, 0);
  assert.equal(passes[5].samples.length, 30);
  const whole = run(coreC, { type: Request.FILL, options, float64: true });
  assertSameFill(run(coreA, { type: Request.FUSE, options, passes: passes.slice().reverse(), float64: true }), whole);

  const refused = (request) => {
    const r = run(coreA, { type: Request.FUSE, options, ...request });
    assert.equal(r.type, Reply.ERROR);
    assert.equal(r.kind, ErrorKind.INVALID_OPTIONS);
    return r.message;
  };
  assert.equal(refused({ passes: passes.filter((_, i) => i !== 1) }),
               'forward pass: needed for marker M10 (a gap has a valid sample before it) but no pass covers it');
  assert.equal(refused({ passes: [...passes, passes[4]] }), 'backward pass: marker M10 is covered twice');
  assert.equal(refused({ passes: [passes[0], { ...passes[1], covers: Array.from(passes[1].covers) }] }),
               'fuse: passes[1].covers must be a Uint32Array');
  const pass = (parts) => run(coreA, { type: Request.FILL_PASS, options, direction: 'forward', parts });
  assert.equal(pass([3]).message, 'parts: 3 is not a part (this fill has 3, numbered from 0)');
  assert.equal(pass([1, 1]).message, 'parts: part 1 is listed twice');
  assert.equal(pass(['x']).message, 'parts[0] = x: must be a part index (0, 1, …)');
  assert.equal(pass(2).message, 'parts must be an array of part indices or null');
  assert.deepEqual(Array.from(pass(null).covers), [7, 9, 11], 'null: every part, the whole pass');
});

test('splitJobs: one job per part and pass, heaviest first; many parts packed into a few jobs of about equal weight', () => {
  const parts = [{ markers: [7], samples: 50 }, { markers: [9], samples: 70 }, { markers: [11], samples: 30 }];
  assert.deepEqual(splitJobs({ forward: true, backward: true, parts }).map((j) => `${j.direction[0]}${j.parts}:${j.weight}`),
                   ['f1:70', 'b1:70', 'f0:50', 'b0:50', 'f2:30', 'b2:30']);
  assert.deepEqual(splitJobs({ forward: false, backward: true, parts }).map((j) => j.direction), ['backward', 'backward', 'backward']);
  const many = Array.from({ length: 30 }, (_, k) => ({ markers: [k], samples: 10 + ((k * 37) % 90) }));
  const jobs = splitJobs({ forward: true, backward: true, parts: many }, 8);
  assert.equal(jobs.length, 16);
  for (const direction of ['forward', 'backward']) {
    const mine = jobs.filter((j) => j.direction === direction);
    assert.deepEqual(mine.flatMap((j) => j.parts).sort((a, b) => a - b), many.map((_, k) => k), 'each part once');
    for (const j of mine) assert.equal(j.weight, j.parts.reduce((a, k) => a + many[k].samples, 0));
    const w = mine.map((j) => j.weight);
    assert.ok(Math.max(...w) - Math.min(...w) <= 99, `weights ${w}`);
  }
  for (let i = 1; i < jobs.length; i++) assert.ok(jobs[i - 1].weight >= jobs[i].weight);
});

test('splitFill over engines that hold different trials returns the fusion\'s refusal, and one fill when there is one job', async () => {
  loadAll([coreA], 'parts.csv', threePartsCsv());
  loadAll([coreB], 'other.csv', straightLinesCsv(300, 12, (f, m) => (m === 7 && f >= 40 && f < 95) || (m === 9 && f >= 60 && f < 130) ||
                                                                    (m === 11 && f < 30)));  // marker 7's gap longer
  const engine = (core) => ({ request: async (message) => run(core, message) });
  const options = { method: 'gomes2021' };
  const refused = await splitFill([engine(coreA), engine(coreB)], options);
  assert.equal(refused.type, Reply.ERROR);
  assert.match(refused.message, /pass: it ran on other samples, another calibration or other gomes2021 options than this fill's/);
  loadAll([coreA, coreB, coreC], 'one-pass.csv', straightLinesCsv(200, 5, (f, m) => m === 2 && f >= 50 && f < 90));
  const single = await splitFill([engine(coreA), engine(coreB)], { method: 'gomes2021', bidirectional: false }, { float64: true });
  assert.equal(single.split, null, 'one part, one pass: one fill');
  assertSameFill(single, run(coreC, { type: Request.FILL, options: { method: 'gomes2021', bidirectional: false }, float64: true }));
});

// Two real threads (worker_threads), each with its own module instance, as two Web Workers in the page.
const threads = [];
after(() => Promise.all(threads.map((w) => w.terminate())));

test('two worker threads fill the knocked-out full-body trial exactly as one fill does', async (t) => {
  if (skipWithoutShared(t, 'fullbody/hdm05_mm_01-02_03.c3d')) return;
  const bytes = fs.readFileSync(sharedFile('fullbody/hdm05_mm_01-02_03.c3d'));
  const [a, b] = await Promise.all([startNodeWorker(dist), startNodeWorker(dist)]);
  threads.push(a, b);
  const spec = { length: 240, markers: 6, where: 'middle', seed: 3 };
  for (const w of [a, b]) {
    assert.equal((await w.request({ type: Request.LOAD, name: 'hdm05.c3d', bytes: bytes.slice() })).type, Reply.LOADED);
    assert.equal((await w.request({ type: Request.KNOCKOUT, spec })).type, Reply.KNOCKED_OUT);
  }
  const options = { method: 'gomes2021' };
  const progress = [];
  const split = await splitFill([a, b], options, { float64: true, onProgress: (f) => progress.push(f) });
  const whole = await b.request({ type: Request.FILL, options, float64: true });
  assertSameFill(split, whole);
  assert.equal(split.report.samplesFilled, 2 * 240 * 6);
  // The six markers knocked out fall in more than one part, so more than two jobs were shared out, and both
  // threads ran some; progress rose to the fusion without going back.
  assert.ok(split.split.jobs > 2, `${split.split.jobs} jobs`);
  assert.ok(split.split.engines.every((e) => e.jobs > 0), JSON.stringify(split.split.engines));
  assert.equal(split.split.engines.reduce((n, e) => n + e.jobs, 0), split.split.jobs);
  const back = progress.findIndex((f, i) => f > 1 || (i > 0 && f < progress[i - 1]));
  assert.ok(progress.length > 0 && back < 0, `progress went back at ${back}: ${progress.slice(Math.max(0, back - 3), back + 2)}`);
});
