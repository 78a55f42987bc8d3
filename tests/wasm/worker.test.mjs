// The worker's request functions (wasm/worker.js) with the real core passed in: every request type of
// wasm/protocol.js gets one of the replies the protocol lists for it; the dispatcher keeps order and transfers
// arrays; the offline single-file worker answers the same way.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import vm from 'node:vm';

import { ErrorKind, Reply, Request, transferablesOf } from '../../wasm/protocol.js';
import { handle, serve } from '../../wasm/worker.js';
import { dist, loadCore, notBuiltYet, runRequest, skipWithoutShared, sharedFile, straightLinePoint, straightLinesCsv } from './support.mjs';

const core = await loadCore();

const run = (request) => runRequest(core, request);

const bytesOf = (text) => new TextEncoder().encode(text).buffer;

test('init answers ready with version, methods, options and the export formats', () => {
  const { final } = run({ type: Request.INIT, id: 1 });
  assert.equal(final.type, Reply.READY);
  assert.equal(final.version, core.version());
  assert.deepEqual(final.methods, core.methods());
  assert.deepEqual(final.options, core.options());
  assert.deepEqual(final.exportFormats, ['c3d', 'csv', 'tsv', 'trc']);
  assert.deepEqual(final.formats, [{ name: 'c3d', extension: 'c3d', label: 'C3D' }, { name: 'csv', extension: 'csv', label: 'CSV' },
                                   { name: 'tsv', extension: 'tsv', label: 'TSV (Qualisys)' }, { name: 'trc', extension: 'trc', label: 'TRC (OpenSim)' }]);
  assert.equal(typeof final.hasEvaluation, 'boolean');
});

test('load of an empty file answers an error with the CLI text', () => {
  const { final } = run({ type: Request.LOAD, id: 2, name: 'empty.c3d', bytes: new ArrayBuffer(0) });
  assert.deepEqual(final, { type: Reply.ERROR, id: 2, request: 'load', kind: ErrorKind.INVALID_INPUT,
                            message: 'the file is empty' });
});

test('load accepts a Uint8Array view as well as an ArrayBuffer, and rejects anything else', () => {
  const whole = new Uint8Array(bytesOf('xxhello'));
  const { final } = run({ type: Request.LOAD, id: 3, name: 'a', bytes: whole.subarray(2) });
  assert.match(final.message, /^not a C3D, Vicon Nexus CSV/);
  const bad = run({ type: Request.LOAD, id: 4, name: 'a', bytes: 'hello' }).final;
  assert.equal(bad.kind, ErrorKind.INTERNAL);
  assert.equal(bad.message, 'load: bytes must be an ArrayBuffer or a Uint8Array');
});

test('fill, undo, export and metrics before any load answer errors, never throw', () => {
  for (const [i, request] of [
    { type: Request.FILL, options: { method: 'linear' } },
    { type: Request.UNDO },
    { type: Request.EXPORT, format: 'csv' },
    { type: Request.KNOCKOUT, spec: { length: 10 } },
    { type: Request.METRICS },
  ].entries()) {
    const { final } = run({ ...request, id: 10 + i });
    assert.equal(final.type, Reply.ERROR);
    assert.ok(typeof final.kind === 'string' && final.message.length > 0);
  }
});

test('fill posts progress starting at 0 before its final reply', () => {
  const { final, progress } = run({ type: Request.FILL, id: 20, options: { method: 'linear' } });
  assert.equal(final.type, Reply.ERROR);  // nothing loaded in this instance yet
  assert.deepEqual(progress[0], { type: Reply.PROGRESS, id: 20, fraction: 0, stage: 'starting' });
});

test('fill rejects an unknown "from" and bad options as invalid options', () => {
  assert.equal(run({ type: Request.FILL, id: 21, from: 'elsewhere' }).final.message,
               "from = elsewhere: must be 'loaded' or 'current'");
  assert.deepEqual(run({ type: Request.FILL, id: 22, options: { rigid_donors: 'x' } }).final,
                   { type: Reply.ERROR, id: 22, request: 'fill', kind: ErrorKind.INVALID_OPTIONS,
                     message: "option rigid_donors: 'x' is not an integer" });
});

test('export names the formats it knows when asked for another', () => {
  assert.equal(run({ type: Request.EXPORT, id: 23, format: 'xlsx' }).final.message,
               "unknown output format 'xlsx' (use c3d, csv, tsv or trc)");
});

test('evaluate answers evaluated, or says that evaluation is not built yet', () => {
  const { final } = run({ type: Request.EVALUATE, id: 24, spec: { lengths: [10], methods: ['linear'] } });
  if (core.hasEvaluation) assert.ok(final.type === Reply.ERROR && /no trial is loaded/.test(final.message));
  else assert.deepEqual([final.kind, final.message], [ErrorKind.UNSUPPORTED, 'knock-out evaluation is not built yet']);
});

test('explain without a sample answers an error (tests/wasm/explain.test.mjs has the rest); unknown request types are internal errors', () => {
  const explained = run({ type: Request.EXPLAIN, id: 25 }).final;
  assert.equal(explained.type, Reply.ERROR);
  assert.ok([ErrorKind.INVALID_INPUT, ErrorKind.INVALID_OPTIONS].includes(explained.kind), explained.message);
  const r = handle(core, { type: 'frobnicate', id: 26 });
  assert.deepEqual(r, { type: Reply.ERROR, id: 26, request: 'frobnicate', kind: ErrorKind.INTERNAL,
                        message: "unknown request type 'frobnicate'" });
});

test('serve answers in order, waits for the core, and transfers typed arrays', async () => {
  const posted = [];
  const scope = { postMessage: (m, transfer) => posted.push({ m, transfer }) };
  let release;
  const coreReady = new Promise((resolve) => { release = () => resolve(core); });
  serve(scope, () => coreReady);
  scope.onmessage({ data: { type: Request.INIT, id: 1 } });
  scope.onmessage({ data: { type: Request.LOAD, id: 2, name: 'e', bytes: new ArrayBuffer(0) } });
  scope.onmessage({ data: { type: Request.EXPLAIN, id: 3 } });
  await new Promise((r) => setTimeout(r, 20));
  assert.equal(posted.length, 0, 'nothing is answered before the core is ready');
  release();
  await new Promise((r) => setTimeout(r, 20));
  assert.deepEqual(posted.map(({ m }) => [m.id, m.type]), [[1, 'ready'], [2, 'error'], [3, 'error']]);
  const withArrays = { type: 'x', a: new Float32Array(3), b: new Uint8Array(2), c: 'text' };
  assert.deepEqual(transferablesOf(withArrays), [withArrays.a.buffer, withArrays.b.buffer]);
});

test('serve reports a core that fails to start as an internal error', async () => {
  const posted = [];
  const scope = { postMessage: (m) => posted.push(m) };
  serve(scope, () => Promise.reject(new Error('no wasm here')));
  scope.onmessage({ data: { type: Request.INIT, id: 7 } });
  await new Promise((r) => setTimeout(r, 20));
  assert.deepEqual(posted, [{ type: Reply.ERROR, id: 7, request: 'init', kind: ErrorKind.INTERNAL,
                              message: 'the WASM core did not start: no wasm here' }]);
});

test('the offline single-file worker script answers init and load in a worker-like scope', async () => {
  const source = fs.readFileSync(path.join(dist, 'gapfill_worker_single.js'), 'utf8');
  assert.doesNotMatch(source, /^\s*(import|export)\s/m, 'a classic script: no module syntax');
  const posted = [];
  const scope = {
    postMessage: (m, transfer) => posted.push({ m, transfer }),
    importScripts: () => {},  // marks the scope as a worker for Emscripten's environment check
    console, atob, setTimeout, clearTimeout, TextDecoder, TextEncoder, performance,  // the page's globals
  };
  scope.self = scope;
  scope.location = { href: 'blob:null/0f8c-worker' };  // a Blob worker's own URL
  vm.createContext(scope);
  vm.runInContext(source, scope, { filename: 'gapfill_worker_single.js' });
  assert.equal(typeof scope.onmessage, 'function');
  scope.onmessage({ data: { type: 'init', id: 1 } });
  scope.onmessage({ data: { type: 'load', id: 2, name: 'e', bytes: new ArrayBuffer(0) } });
  for (let i = 0; i < 100 && posted.length < 2; i++) await new Promise((r) => setTimeout(r, 20));
  assert.equal(posted[0].m.type, 'ready', posted[0].m.message);
  assert.equal(posted[0].m.version, core.version());
  assert.deepEqual(JSON.parse(JSON.stringify(posted[1].m)), { type: 'error', id: 2, request: 'load', kind: 'invalid input', message: 'the file is empty' });
});

// ---- with a trial (needs core's readers; skips while they are placeholders) -----------------------------------

test('load, fill (linear), undo and export of a generated plain CSV give the exact straight lines', (t) => {
  const frames = 40, markers = 3;
  const gap = (f, m) => m === 1 && f >= 10 && f <= 19;  // marker M2 misses frames 10..19
  const csv = straightLinesCsv(frames, markers, gap);
  const loaded = run({ type: Request.LOAD, id: 30, name: 'lines.csv', bytes: csv.buffer, float64: true }).final;
  if (notBuiltYet({ error: loaded })) return t.skip(`SKIPPED: the plain CSV reader is not built yet (${loaded.message})`);
  assert.equal(loaded.type, Reply.LOADED, loaded.message);
  assert.deepEqual(loaded.summary.markers, ['M1', 'M2', 'M3']);
  assert.equal(loaded.summary.frames, frames);
  assert.equal(loaded.summary.format, 'csv');
  assert.ok(loaded.points instanceof Float32Array && loaded.points.length === frames * markers * 3);
  assert.ok(loaded.states instanceof Uint8Array && loaded.states.length === frames * markers);
  assert.deepEqual(loaded.gaps, [{ marker: 1, label: 'M2', first: 10, last: 19 }]);
  assert.equal(loaded.states[15 * markers + 1], 1);
  assert.ok(Number.isNaN(loaded.points[(15 * markers + 1) * 3]), 'missing samples are NaN');
  assert.equal(loaded.summary.missingFraction, 10 / (frames * markers));

  const { final: filled, progress } = run({ type: Request.FILL, id: 31, options: { method: 'linear' }, float64: true });
  assert.equal(filled.type, Reply.FILLED, filled.message);
  assert.ok(progress.length >= 2 && progress.at(-1).fraction === 1, 'progress ends at 1');
  assert.deepEqual(filled.gaps, []);
  assert.equal(filled.report.samplesMissing, 10);
  assert.equal(filled.report.samplesFilled, 10);
  assert.deepEqual(filled.report.gaps.map((g) => [g.marker, g.first, g.last, g.status, g.filledSamples]),
                   [[1, 10, 19, 'filled', 10]]);
  // linear's self-check: the same interpolation over M2's measured stretches of 10 frames, exact on straight lines.
  const sigma = filled.report.gaps[0].sigmaMm;
  assert.ok(sigma instanceof Float32Array && sigma.length === 10, 'one σ per frame of the gap');
  assert.ok([...sigma].every((v) => v >= 0 && v < 1e-6), `σ of a straight line: ${[...sigma]}`);
  assert.equal(filled.report.gaps[0].estimatedErrorMm, null);
  for (let f = 0; f < frames; f++)
    for (let m = 0; m < markers; m++) {
      const s = f * markers + m;
      assert.equal(filled.states[s], gap(f, m) ? 2 : 0);
      const want = straightLinePoint(f, m);
      for (let a = 0; a < 3; a++) assert.ok(Math.abs(filled.points64[s * 3 + a] - want[a]) < 1e-9, `f${f} m${m}`);
    }

  const exported = run({ type: Request.EXPORT, id: 32, format: 'csv' }).final;
  assert.equal(exported.type, Reply.EXPORTED, exported.message);
  assert.equal(exported.suggestedName, 'lines-filled.csv');
  assert.ok(exported.bytes instanceof Uint8Array && exported.bytes.length > 0);

  const undone = run({ type: Request.UNDO, id: 33 }).final;
  assert.equal(undone.type, Reply.LOADED);
  assert.deepEqual(undone.gaps, loaded.gaps);
  assert.deepEqual(undone.states, loaded.states);
});

test('a real trial loads with its summary, NaN at missing samples and gaps matching the states', (t) => {
  const file = 'text/mac_cortex_res16bits.trc';
  if (skipWithoutShared(t, file)) return;
  const loaded = run({ type: Request.LOAD, id: 40, name: path.basename(file),
                       bytes: new Uint8Array(fs.readFileSync(sharedFile(file))).buffer }).final;
  if (notBuiltYet({ error: loaded })) return t.skip(`SKIPPED: the TRC reader is not built yet (${loaded.message})`);
  assert.equal(loaded.type, Reply.LOADED, loaded.message);
  const { frames, markers } = { frames: loaded.summary.frames, markers: loaded.summary.markers.length };
  assert.equal(frames, 100);   // SOURCES.md: 44 markers, 100 frames @ 100 Hz
  assert.equal(markers, 44);
  assert.equal(loaded.summary.rate, 100);
  let missing = 0;
  for (let s = 0; s < frames * markers; s++) {
    if (loaded.states[s] === 1) {
      missing++;
      assert.ok(Number.isNaN(loaded.points[s * 3]));
    } else {
      assert.ok(Number.isFinite(loaded.points[s * 3]));
    }
  }
  assert.equal(missing, loaded.gaps.reduce((n, g) => n + g.last - g.first + 1, 0));
  assert.ok(missing > 0, 'SOURCES.md: LACR and LMAI have small gaps');
  // SOURCES.md names them as the companion C3D does (LACR, LMAI); the TRC has the full names.
  assert.ok(loaded.gaps.some((g) => g.label === 'L.Acr') && loaded.gaps.some((g) => g.label === 'L.MAINInt'));
  // The body core found (bones.h): links as marker index pairs with a length and a tolerance each, one connected
  // graph over all 44 markers (tests/core/bones_test.cc has the rules), Z up, the capture volume.
  const { body } = loaded;
  assert.ok(body.bones instanceof Uint32Array && body.bones.length % 2 === 0 && body.bones.length > 0);
  assert.ok(body.lengths instanceof Float32Array && body.lengths.length === body.bones.length / 2);
  assert.ok(body.tolerances instanceof Float32Array && body.tolerances.length === body.bones.length / 2);
  assert.ok(body.bones.every((m) => m < markers));
  assert.ok(body.lengths.every((l) => l > 0) && body.tolerances.every((tol) => tol >= 10));
  assert.deepEqual([body.unlinked, body.components, body.upAxis], [[], 1, 'z']);
  for (let a = 0; a < 3; a++) assert.ok(body.low[a] < body.high[a]);
});

test('knockout, fill and metrics on a generated trial: linear recovers straight lines exactly', (t) => {
  if (!core.hasEvaluation) return t.skip("SKIPPED: core's Knockout/Evaluate are not built yet");
  const frames = 200, markers = 4;
  const loaded = run({ type: Request.LOAD, id: 50, name: 'lines.csv', bytes: straightLinesCsv(frames, markers, () => false).buffer }).final;
  if (notBuiltYet({ error: loaded })) return t.skip(`SKIPPED: the plain CSV reader is not built yet (${loaded.message})`);
  assert.equal(loaded.type, Reply.LOADED, loaded.message);

  const knocked = run({ type: Request.KNOCKOUT, id: 51, spec: { length: 20, markers: 2, where: 'middle', seed: 7 } }).final;
  assert.equal(knocked.type, Reply.KNOCKED_OUT, knocked.message);
  assert.equal(knocked.mask.length, frames * markers);
  const removed = knocked.mask.reduce((n, x) => n + x, 0);
  assert.ok(removed >= 20 * 2, `${removed} samples removed`);
  for (let s = 0; s < frames * markers; s++) assert.equal(knocked.states[s], knocked.mask[s] ? 1 : 0);
  assert.equal(knocked.markers.length, 2);

  const before = run({ type: Request.METRICS, id: 52 }).final;
  assert.deepEqual([before.samples, before.unfilledSamples], [removed, removed]);
  const filled = run({ type: Request.FILL, id: 53, options: { method: 'linear' } }).final;
  assert.equal(filled.type, Reply.FILLED, filled.message);
  const after = run({ type: Request.METRICS, id: 54 }).final;
  assert.equal(after.type, Reply.MEASURED);
  assert.deepEqual([after.samples, after.unfilledSamples], [removed, 0]);
  assert.ok(after.rmseMarkerMm < 1e-9 && after.rmsePoseMm < 1e-9, `RMSE ${after.rmseMarkerMm} mm`);

  const { final: evaluated, progress } = run({ type: Request.EVALUATE, id: 55, spec:
    { lengths: [10, 20], markers: [1], where: 'middle', combos: 2, seed: 3, methods: ['linear'] } });
  assert.equal(evaluated.type, Reply.EVALUATED, evaluated.message);
  assert.ok(progress.length >= 1);
  assert.deepEqual(evaluated.rows.map((r) => [r.method, r.length, r.markers, r.combo]),
                   [['linear', 10, 1, 0], ['linear', 10, 1, 1], ['linear', 20, 1, 0], ['linear', 20, 1, 1]]);
  for (const r of evaluated.rows) assert.ok(r.rmseMarkerMm < 1e-9 && r.unfilled === 0);
  assert.deepEqual([evaluated.summary.length, evaluated.summary[0].method, evaluated.summary[0].n], [1, 'linear', 4]);
  assert.ok(evaluated.summary[0].max < 1e-9);

  const edge = run({ type: Request.EVALUATE, id: 56, spec: { lengths: [10], where: 'edge', methods: ['linear'] } }).final;
  assert.equal(edge.type, Reply.EVALUATED, edge.message);
  assert.ok(edge.rows[0].unfilled > 0, 'linear cannot fill a gap at an end of the trial');
  assert.equal(run({ type: Request.UNDO, id: 57 }).final.gaps.length, 0, 'undo drops the knock-out');
});
