// WASM and native agree: the same bad file gets the same message from the worker as from the native CLI (after
// "gapfill: FILE: "), and a real trial is filled the same, sample for sample, coordinates within 1e-6 mm.
// Needs build/native/bin/gapfill (GAPFILL_NATIVE_CLI); the fill comparison also needs core's readers, the CLI's
// `fill` command and ../shared/data, and skips, saying which is missing, until they exist.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';

import { Reply, Request } from '../../wasm/protocol.js';
import { handle } from '../../wasm/worker.js';
import { cliErrorMessage, loadCore, nativeCli, notBuiltYet, runCli, sharedFile, tempDir } from './support.mjs';

const core = await loadCore();
const dir = tempDir();
const noCli = `SKIPPED: the native CLI is not built (${nativeCli}); run cmake --build --preset native`;

function workerLoad(instance, name, bytes, float64 = false) {
  return handle(instance, { type: Request.LOAD, id: 1, name, bytes: new Uint8Array(bytes).buffer, float64 });
}

// Corrupt inputs, generated here or cut from shared recordings (never stored in the repository).
function corruptFiles() {
  const files = [
    ['empty.c3d', new Uint8Array(0)],
    ['garbage.bin', new TextEncoder().encode('\x00\x01\x02 not motion capture at all')],
    ['c3d_header_only.c3d', Uint8Array.from([2, 0x50, 3, 0, 10, 0, 1, 0])],
    ['c3d_absurd_parameter_block.c3d', (() => { const b = new Uint8Array(512); b[0] = 200; b[1] = 0x50; return b; })()],
    ['csv_bad_number.csv', new TextEncoder().encode('Frame,A_X,A_Y,A_Z\n1,abc,2,3\n')],
    ['csv_short_row.csv', new TextEncoder().encode('Frame,A_X,A_Y,A_Z\n1,1,2,3\n2,1,2\n')],
    ['trc_header_only.trc', new TextEncoder().encode('PathFileType\t4\t(X/Y/Z)\tx.trc\n')],
    ['tsv_bad_frames.tsv', new TextEncoder().encode('NO_OF_FRAMES\tmany\nNO_OF_MARKERS\t1\n')],
    ['nexus_no_rows.csv', new TextEncoder().encode('Trajectories\n100\n,,A\nFrame,Sub Frame,X,Y,Z\n')],
  ];
  for (const [relative, cut] of [['formats/c3dorg_s01_Eb015pr_intel_real.c3d', 700],
                                 ['formats/c3dorg_s01_Eb015vi_dec_int.c3d', 3000],
                                 ['text/mac_cortex_res16bits.trc', 200]]) {
    const p = sharedFile(relative);
    if (p) files.push([`cut${cut}_${path.basename(relative)}`, fs.readFileSync(p).subarray(0, cut)]);
  }
  return files;
}

test('a corrupt file gets the same message from the worker as from the native CLI', (t) => {
  if (!fs.existsSync(nativeCli)) return t.skip(noCli);
  let compared = 0;
  for (const [name, bytes] of corruptFiles()) {
    const file = path.join(dir, name);
    fs.writeFileSync(file, bytes);
    const wasm = workerLoad(core, name, bytes);
    const cli = cliErrorMessage(file);
    if (wasm.type !== Reply.ERROR) {
      // Some cut files are still readable (a reader keeps the complete frames): then both must read them.
      assert.equal(cli.status, 0, `${name}: WASM read it, the CLI said: ${cli.stderr}`);
      continue;
    }
    assert.notEqual(cli.status, 0, `${name}: the CLI read it, WASM said: ${wasm.message}`);
    assert.ok(cli.message !== null, `${name}: the CLI prints "gapfill: FILE: ...": ${cli.stderr}`);
    assert.equal(wasm.message, cli.message, name);
    compared++;
  }
  assert.ok(compared >= 5, `compared ${compared} messages`);
});

// ---- the same fill -----------------------------------------------------------------------------------------------

function cliFills() {
  const r = runCli(['fill', '--help']);
  return r && !/unknown command/.test(r.stderr);
}

// Fills `relative` with `method` in WASM and natively (`gapfill fill IN -o OUT.csv --set method=M`). Both results
// go through the same CSV writer (numbers that read back to the same double) and are read back by a second WASM
// instance, so units and labels take the same path; then they are compared sample by sample.
// Returns false when it had to skip.
function compareFill(t, relative, method) {
  const input = sharedFile(relative);
  const bytes = fs.readFileSync(input);
  const wasm = workerLoad(core, path.basename(input), bytes);
  if (wasm.type === Reply.ERROR && notBuiltYet({ error: wasm })) {
    t.skip(`SKIPPED: the reader for ${relative} is not built yet (${wasm.message})`);
    return false;
  }
  assert.equal(wasm.type, Reply.LOADED, wasm.message);
  const filled = handle(core, { type: Request.FILL, id: 2, options: { method } });
  assert.equal(filled.type, Reply.FILLED, filled.message);
  const exported = handle(core, { type: Request.EXPORT, id: 3, format: 'csv' });
  assert.equal(exported.type, Reply.EXPORTED, exported.message);
  const a = workerLoad(readerCore, 'wasm.csv', exported.bytes, true);
  assert.equal(a.type, Reply.LOADED, a.message);

  const out = path.join(dir, `${path.basename(input)}.${method}.csv`);
  const cli = runCli(['fill', input, '-o', out, '--set', `method=${method}`]);
  assert.equal(cli.status, 0, cli.stderr);
  const b = workerLoad(readerCore, 'native.csv', fs.readFileSync(out), true);
  assert.equal(b.type, Reply.LOADED, b.message);

  assert.deepEqual(b.summary.markers, a.summary.markers);
  assert.equal(b.summary.frames, a.summary.frames);
  assert.equal(b.summary.units, a.summary.units);
  const markers = a.summary.markers.length, frames = a.summary.frames;
  const mm = { mm: 1, cm: 10, m: 1000 }[a.summary.units];
  let worst = 0, present = 0;
  for (let s = 0; s < frames * markers; s++) {
    const inA = a.states[s] !== 1, inB = b.states[s] !== 1;
    assert.equal(inA, inB, `frame ${Math.floor(s / markers)}, marker ${a.summary.markers[s % markers]}: ` +
                 `present after the WASM fill ${inA}, after the native fill ${inB}`);
    if (!inA) continue;
    present++;
    for (let k = 0; k < 3; k++) worst = Math.max(worst, Math.abs(a.points64[s * 3 + k] - b.points64[s * 3 + k]) * mm);
  }
  const measured = wasm.states.reduce((n, x) => n + (x === 0 ? 1 : 0), 0);
  assert.equal(present, measured + filled.report.samplesFilled, 'present = measured + filled');
  assert.ok(worst <= 1e-6, `${relative} ${method}: largest difference ${worst} mm`);
  t.diagnostic(`${relative} ${method}: ${filled.report.samplesFilled} samples filled; largest difference ${worst} mm`);
  return true;
}

const readerCore = await loadCore();  // a second instance, so reading the CLI's output keeps the first's trial

for (const relative of ['formats/c3dorg_s01_Eb015pr_intel_real.c3d', 'text/mac_cortex_res16bits.trc']) {
  test(`${relative}: every method fills exactly what the native CLI fills, within 1e-6 mm`, (t) => {
    if (!sharedFile(relative)) return t.skip(`SKIPPED: ../shared/data not found (bare clone); needs ${relative}`);
    if (!fs.existsSync(nativeCli)) return t.skip(noCli);
    if (!cliFills()) return t.skip('SKIPPED: the native CLI has no `fill` command yet');
    for (const { name } of core.methods()) if (!compareFill(t, relative, name)) break;
  });
}

// A recording with natural gaps: 2305 frames × 68 markers, 215 gaps, markers hidden for seconds. The comparators fill
// it in the page as the CLI does. gomes2021 and gomes2021_rigid (and auto, whose candidate gomes2021_rigid is) are
// not compared here: where their principles saturate, their passes amplify the last bits of the arithmetic, which
// differ between the builds (docs/algorithm.md, "The loop").
const ROLLING = 'formats/numediart_qualisys_rolling_real_gaps.c3d';
test(`${ROLLING}: linear, spline, pattern, rigid and pca fill exactly what the native CLI fills, within 1e-6 mm`, (t) => {
  if (!sharedFile(ROLLING)) return t.skip(`SKIPPED: ../shared/data not found (bare clone); needs ${ROLLING}`);
  if (!fs.existsSync(nativeCli)) return t.skip(noCli);
  if (!cliFills()) return t.skip('SKIPPED: the native CLI has no `fill` command yet');
  for (const name of ['linear', 'spline', 'pattern', 'rigid', 'pca']) if (!compareFill(t, ROLLING, name)) break;
});
