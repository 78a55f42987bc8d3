// The page's pure functions, in Node (no browser): runs of sample states for the gap overview, the up-axis
// guess, the zip of several results, and the hints under error messages.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { unzipSync } from 'fflate';
import { computeRuns } from '../../web/timeline.js';
import { zipFiles } from '../../web/download.js';
import { describeError } from '../../web/messages.js';
import { guessUpAxis } from '../../web/viewer.js';
import { syntheticLoaded } from './helpers.mjs';

test('computeRuns lists missing and filled runs per marker, including runs that touch either end', () => {
  // 2 markers × 8 frames, states[f * 2 + m]: marker 0 = 1 1 0 2 2 0 0 1, marker 1 = 0 0 0 0 0 0 0 0
  const m0 = [1, 1, 0, 2, 2, 0, 0, 1];
  const states = new Uint8Array(16);
  m0.forEach((s, f) => { states[f * 2] = s; });
  const rows = computeRuns(states, 8, 2);
  assert.deepEqual(rows[0].missing, [[0, 1], [7, 7]]);
  assert.deepEqual(rows[0].filled, [[3, 4]]);
  assert.equal(rows[0].missingSamples, 3);
  assert.equal(rows[0].filledSamples, 2);
  assert.deepEqual(rows[1], { missing: [], filled: [], missingSamples: 0, filledSamples: 0 });
});

test('computeRuns finds exactly the gaps of a generated trial', () => {
  const r = syntheticLoaded({ markers: 25, frames: 700, gapsPerMarker: 3 });
  const rows = computeRuns(r.states, 700, 25);
  const found = rows.flatMap((row, m) => row.missing.map(([first, last]) => ({ marker: m, first, last })));
  const key = (g) => `${g.marker}:${g.first}-${g.last}`;
  assert.deepEqual(found.map(key).sort(), r.gaps.map(key).sort());
});

test('the up axis is guessed as the axis of the body\'s height, Z up or Y up, despite gaps', () => {
  for (const up of ['z', 'y']) {
    const r = syntheticLoaded({ markers: 30, frames: 400, up, gapsPerMarker: 2 });
    assert.equal(guessUpAxis(r.points, 400, 30), up);
    const inMetres = r.points.map((v) => v / 1000);
    assert.equal(guessUpAxis(inMetres, 400, 30, 1000), up);
  }
});

test('the up axis of a body lying on the floor comes from the floor, not from its spread', () => {
  // 20 markers lying along Y (1.7 m long, 0.3 m high above the floor), Z up; the lab origin is mid-volume.
  const frames = 100, markers = 20, p = new Float32Array(frames * markers * 3);
  for (let f = 0; f < frames; f++) for (let m = 0; m < markers; m++) {
    const i = (f * markers + m) * 3;
    p[i] = -900 + 3 * f + (m % 3) * 100; p[i + 1] = -2000 + m * 85; p[i + 2] = 20 + (m % 4) * 100 + (f % 7) * 20;
  }
  assert.equal(guessUpAxis(p, frames, markers), 'z');
  // The same body with Y up (Z = -Y of before).
  const q = new Float32Array(p.length);
  for (let i = 0; i < p.length; i += 3) { q[i] = p[i]; q[i + 1] = p[i + 2]; q[i + 2] = -p[i + 1]; }
  assert.equal(guessUpAxis(q, frames, markers), 'y');
});

test('zipFiles stores every result under a unique name, bytes unchanged', () => {
  const a = new Uint8Array([1, 2, 3]), b = new Uint8Array([9, 8]);
  const zip = zipFiles([{ name: 'x.filled.c3d', bytes: a }, { name: 'x.filled.c3d', bytes: b }, { name: 'y.filled.trc', bytes: b }]);
  const files = unzipSync(zip);
  assert.deepEqual(Object.keys(files).sort(), ['x.filled-2.c3d', 'x.filled.c3d', 'y.filled.trc']);
  assert.deepEqual([...files['x.filled.c3d']], [1, 2, 3]);
  assert.deepEqual([...files['x.filled-2.c3d']], [9, 8]);
});

test('an error while writing gets a hint about formats, not the hint for a file that cannot be read', () => {
  const error = { kind: 'unsupported', message: 'TRC cannot hold marker labels with tabs' };
  const written = describeError('Could not write TRC for', 'walk.c3d', error, { writing: true });
  assert.equal(written.what, 'Could not write TRC for walk.c3d');
  assert.equal(written.detail, 'TRC cannot hold marker labels with tabs.');
  assert.doesNotMatch(written.hint, /not supported yet|capture software/);
  assert.match(written.hint, /choose another format/);
  // Reading keeps its own hint.
  assert.match(describeError('Could not read', 'walk.c3d', error).hint, /not supported yet/);
});
