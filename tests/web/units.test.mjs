// The page's pure functions, in Node (no browser): runs of sample states for the gap overview, the estimated
// error colours, the zip of several results, and the hints under error messages.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { unzipSync } from 'fflate';
import { computeRuns } from '../../web/timeline.js';
import { zipFiles } from '../../web/download.js';
import { describeError } from '../../web/messages.js';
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
