// The `explain` request (wasm/README.md, "Explaining a fill") answered by the worker with the real module: the
// reply has every field of the protocol, its estimate is what a fill writes, toggled principles re-solve as the
// subsets say, a knocked-out sample comes with its truth and error, and bad requests get clear errors.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';

import { ErrorKind, Reply, Request } from '../../wasm/protocol.js';
import { loadCore, nativeCli, runRequest, tempDir } from './support.mjs';

const core = await loadCore();

const run = (request) => runRequest(core, request).final;

// Seven markers on a rigid body (offsets up to ~100 mm) that translates and turns: the case gomes2021 is made for.
// Plain CSV (docs/formats.md), in mm at 100 Hz; `missing(f, m)` leaves a sample empty.
const MARKERS = 7, FRAMES = 240;
const offsets = Array.from({ length: MARKERS }, (_, m) => [
  80 * Math.cos(1.3 * m + 0.2), 60 * Math.sin(1.7 * m + 0.5), 40 * Math.cos(2.3 * m + 1.1)]);
function rigidPoint(f, m) {
  const t = f / 100, a = 0.8 * Math.sin(1.1 * t) + 0.3 * t, b = 0.4 * Math.sin(0.7 * t);
  const [x, y, z] = offsets[m];
  const x1 = Math.cos(a) * x - Math.sin(a) * y, y1 = Math.sin(a) * x + Math.cos(a) * y;  // about z
  const y2 = Math.cos(b) * y1 - Math.sin(b) * z, z2 = Math.sin(b) * y1 + Math.cos(b) * z;  // about x
  return [x1 + 500 * t + 30 * Math.sin(2 * t), y2 + 200 * Math.sin(0.9 * t), z2 + 1000 + 20 * Math.cos(1.5 * t)];
}
function rigidCsv(missing) {
  const labels = Array.from({ length: MARKERS }, (_, m) => `M${m + 1}`);
  const lines = ['# rate=100, units=mm', ['Frame', ...labels.flatMap((l) => [`${l}_X`, `${l}_Y`, `${l}_Z`])].join(',')];
  for (let f = 0; f < FRAMES; f++) {
    const cells = [String(f + 1)];
    for (let m = 0; m < MARKERS; m++) cells.push(...(missing(f, m) ? ['', '', ''] : rigidPoint(f, m).map((v) => v.toFixed(6))));
    lines.push(cells.join(','));
  }
  return new TextEncoder().encode(lines.join('\n') + '\n');
}
const inGap = (f, m) => m === 2 && f >= 80 && f <= 130;

function loadRigid(id, missing = inGap) {
  const loaded = run({ type: Request.LOAD, id, name: 'rigid.csv', bytes: rigidCsv(missing), float64: true });
  assert.equal(loaded.type, Reply.LOADED, loaded.message);
  return loaded;
}

const isPoint = (p) => Array.isArray(p) && p.length === 3 && p.every(Number.isFinite);
const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

function checkDirection(d, marker) {
  assert.ok(Array.isArray(d.reconstruction) && d.reconstruction.length > 0);
  for (const r of d.reconstruction) {
    assert.notEqual(r.marker, marker);
    assert.equal(r.label, `M${r.marker + 1}`);
    for (const p of [r.position, r.projection]) assert.ok(isPoint(p));
    for (const v of [r.mean, r.sd, r.distance, r.residualP1, r.residualP3]) assert.ok(Number.isFinite(v));
    assert.ok(r.sd > 0 && r.mean > 0);
    assert.ok(Math.abs(distance(d.estimate, r.position) - r.distance) < 1e-9);
    assert.ok(Math.abs(distance(r.projection, r.position) - r.mean) < 1e-9, 'the projection lies on the sphere of radius mean');
  }
  assert.ok(d.donor, 'a moving rigid body gives principle 2 a donor');
  assert.ok(isPoint(d.donor.velocity) && isPoint(d.donor.predicted) && isPoint(d.donor.residualP2));
  assert.ok(d.donor.scale > 0 && Number.isFinite(d.donor.ratioMean) && Number.isFinite(d.donor.ratioSd));
  assert.ok(isPoint(d.ukf) && isPoint(d.estimate));
  assert.deepEqual(d.iterates[0], d.ukf);
  assert.deepEqual(d.iterates.at(-1), d.estimate);
  assert.ok(d.cost.final <= d.cost.initial);
  assert.deepEqual(Object.keys(d.subsets).sort(), ['1', '12', '123', '13', '2', '23', '3']);
  assert.deepEqual(d.subsets['123'], d.estimate, 'all principles on re-solves to the pass estimate');
  assert.ok(Array.isArray(d.joint));
}

test('explain answers explained with every field of the protocol, and its estimate is what fill writes', () => {
  loadRigid(1);
  const final = run({ type: Request.EXPLAIN, id: 2, marker: 2, frame: 100, options: { method: 'gomes2021' } });
  assert.equal(final.type, Reply.EXPLAINED, final.message);
  assert.equal(final.marker, 2);
  assert.equal(final.label, 'M3');
  assert.equal(final.frame, 100);
  assert.deepEqual(final.gap, { first: 80, last: 130 });
  assert.equal(final.truth, null);
  assert.equal(final.errorMm, null);
  assert.equal(final.auxiliary.length, 6);
  for (let k = 1; k < final.auxiliary.length; k++) assert.ok(final.auxiliary[k - 1].sd <= final.auxiliary[k].sd);
  checkDirection(final.forward, 2);
  checkDirection(final.backward, 2);
  const { fusion } = final;
  assert.equal(fusion.frames.length, 51);
  assert.equal(fusion.frames[0], 80);
  assert.equal(fusion.weightBackward[0], 0);
  assert.equal(fusion.weightBackward[50], 1);
  assert.deepEqual(fusion.forward[20], final.forward.estimate);
  assert.deepEqual(fusion.backward[20], final.backward.estimate);
  assert.deepEqual(fusion.fused[20], final.estimate);

  const filled = run({ type: Request.FILL, id: 3, options: { method: 'gomes2021' }, float64: true });
  assert.equal(filled.type, Reply.FILLED);
  for (let k = 0; k < fusion.frames.length; k++) {
    const s = (fusion.frames[k] * MARKERS + 2) * 3;
    assert.deepEqual(fusion.fused[k], [...filled.points64.slice(s, s + 3)], `frame ${fusion.frames[k]}`);
  }
  // The truth of this generated body: the fill is within a millimetre.
  assert.ok(distance(final.estimate, rigidPoint(100, 2)) < 1);
});

test('explain explains the trial as loaded even after a fill (the sample stays the loaded trial\'s gap)', () => {
  loadRigid(4);
  run({ type: Request.FILL, id: 5, options: { method: 'linear' } });
  const final = run({ type: Request.EXPLAIN, id: 6, marker: 2, frame: 81, options: {} });
  assert.equal(final.type, Reply.EXPLAINED, final.message);
  assert.equal(final.frame, 81);
});

test('toggled principles re-solve at the frame as the subsets say', () => {
  loadRigid(7);
  const all = run({ type: Request.EXPLAIN, id: 8, marker: 2, frame: 110, options: { method: 'gomes2021' } });
  assert.deepEqual(all.forward.resolved, all.forward.estimate);
  const onlyMotion = run({ type: Request.EXPLAIN, id: 9, marker: 2, frame: 110, options: { method: 'gomes2021' },
                          principles: { p1: false, p2: true, p3: false } });
  assert.deepEqual(onlyMotion.forward.resolved, all.forward.subsets['2']);
  assert.deepEqual(onlyMotion.backward.resolved, all.backward.subsets['2']);
  assert.ok(distance(onlyMotion.forward.resolved, onlyMotion.forward.donor.predicted) < 1e-6,
            'principle 2 alone puts the marker at pp_i');
  const noMotion = run({ type: Request.EXPLAIN, id: 10, marker: 2, frame: 110, options: {},
                        principles: { p2: false } });
  assert.deepEqual(noMotion.forward.resolved, all.forward.subsets['13']);
  for (const key of ['1', '2', '3', '12', '13', '23'])
    assert.ok(distance(all.forward.subsets[key], all.forward.estimate) > 1e-9, `principles ${key} change the estimate`);
  // The fill itself does not change with the toggles.
  assert.deepEqual(noMotion.estimate, all.estimate);
});

test('after a knockout, explain gives the removed sample as truth and the error in mm that metrics counts', () => {
  loadRigid(11, () => false);
  const knocked = run({ type: Request.KNOCKOUT, id: 12, spec: { length: 30, markers: 1, seed: 3 } });
  assert.equal(knocked.type, Reply.KNOCKED_OUT, knocked.message);
  const [gap] = knocked.gaps;
  const frame = gap.first + 10;
  const final = run({ type: Request.EXPLAIN, id: 13, marker: gap.marker, frame, options: { method: 'gomes2021' } });
  assert.equal(final.type, Reply.EXPLAINED, final.message);
  const truth = rigidPoint(frame, gap.marker);
  assert.ok(distance(final.truth, truth) < 1e-5, 'the truth is the loaded sample (CSV text, 6 decimals)');
  assert.ok(Math.abs(final.errorMm - distance(final.estimate, final.truth)) < 1e-9);
  const filled = run({ type: Request.FILL, id: 14, options: { method: 'gomes2021' }, float64: true });
  const s = (frame * MARKERS + gap.marker) * 3;
  assert.deepEqual(final.estimate, [...filled.points64.slice(s, s + 3)]);
  const metrics = run({ type: Request.METRICS, id: 15 });
  assert.equal(metrics.type, Reply.MEASURED);
  assert.ok(final.errorMm <= metrics.maxErrorMm + 1e-12);
});

test('explain refuses what it cannot explain with clear messages', () => {
  loadRigid(16);
  const cases = [
    [{ marker: 2, frame: 10 }, 'marker 2 (M3) at frame 10 is not missing: nothing to explain'],
    [{ marker: 9, frame: 100 }, 'marker 9 is out of range: the trial has 7 markers'],
    [{ marker: 2, frame: 999 }, 'frame 999 is out of range: the trial has 240 frames'],
    [{ marker: 2, frame: 100, options: { method: 'linear' } },
      "explain: method 'linear' cannot be explained; only gomes2021 (the paper's method) can"],
    [{ marker: 2, frame: 100, principles: { p1: false, p2: false, p3: false } },
      'principles: at least one of p1, p2, p3 must be on'],
    [{ marker: 2, frame: 100, principles: { p1: 'yes' } }, 'principles.p1 = yes: must be true or false'],
    [{ frame: 100 }, 'explain: marker is required'],
    [{ marker: -1, frame: 100 }, 'marker = -1: must be a non-negative integer'],
  ];
  for (const [i, [fields, message]] of cases.entries()) {
    const final = run({ type: Request.EXPLAIN, id: 100 + i, options: {}, ...fields });
    assert.deepEqual(final, { type: Reply.ERROR, id: 100 + i, request: 'explain', kind: ErrorKind.INVALID_OPTIONS, message });
  }
});

// The page's demo trial, made as tools/lib/build-web.mjs makes it (gapfill-synth --gaps), when the native tools are
// built: every gap explained at its first, middle and last frame gives what the fill writes.
test('on the demo walker every gap is explained as it is filled, the one at frame 0 by the backward pass alone', (t) => {
  const synth = path.join(path.dirname(nativeCli), 'gapfill-synth');
  if (!fs.existsSync(synth)) {
    t.skip(`SKIPPED: ${synth} is not built (the native stage builds it)`);
    return;
  }
  const file = path.join(tempDir(), 'demo.c3d');
  execFileSync(synth, ['--gaps', '-o', file]);
  const loaded = run({ type: Request.LOAD, id: 200, name: 'demo.c3d', bytes: new Uint8Array(fs.readFileSync(file)) });
  assert.equal(loaded.type, Reply.LOADED, loaded.message);
  const markers = loaded.summary.markers.length;
  const explained = [];
  for (const gap of loaded.gaps)
    for (const frame of new Set([gap.first, (gap.first + gap.last) >> 1, gap.last])) {
      const e = run({ type: Request.EXPLAIN, id: 201, marker: gap.marker, frame, options: { method: 'gomes2021' } });
      assert.equal(e.type, Reply.EXPLAINED, e.message);
      assert.equal(e.label, gap.label);
      explained.push(e);
    }
  const filled = run({ type: Request.FILL, id: 202, options: { method: 'gomes2021' }, float64: true });
  for (const e of explained) {
    const s = (e.frame * markers + e.marker) * 3;
    assert.deepEqual(e.estimate, [...filled.points64.slice(s, s + 3)], `${e.label} at frame ${e.frame}`);
    for (const d of [e.forward, e.backward].filter(Boolean)) {
      assert.deepEqual(d.subsets['123'], d.estimate);
      assert.deepEqual(d.iterates.at(-1), d.estimate);
    }
  }
  const atStart = explained.find((e) => e.gap.first === 0);
  assert.ok(atStart, 'the demo has a gap at frame 0');
  assert.equal(atStart.forward, null);
  assert.ok(atStart.fusion.weightBackward.every((w) => w === 1));
  assert.deepEqual(atStart.estimate, atStart.backward.estimate);
});
