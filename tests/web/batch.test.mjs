// "Fill all files" with one file of each format the page reads (../shared/data: a Vicon Nexus CSV, a Qualisys
// TSV, a TRC and a C3D) and one file that is no trial: every trial comes back in its own format under the
// engine's suggested name, the unreadable file is reported once, the trial on screen shows its fill afterwards,
// and the download buttons are the engine's formats. Skips, saying why, without the engine or ../shared/data.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { unzipSync } from 'fflate';
import { sharedData, openPage, dropFiles, idle, engineBuilt, siteAndBrowser } from './helpers.mjs';

const built = engineBuilt();
const env = siteAndBrowser(built);

// Each file, what the engine should name its result (linear fills inside gaps only: the Nexus and QTM files have
// none, so their names keep no "-filled"), and how the result's first bytes show its format.
const FILES = [
  { file: 'formats/c3dorg_s01_Eb015pi_intel_int.c3d', result: 'c3dorg_s01_Eb015pi_intel_int-filled.c3d', written: 'c3d',
    looks: (b) => b[1] === 0x50 },
  { file: 'text/vicon_nexus18_trajectories_static.csv', result: 'vicon_nexus18_trajectories_static.csv', written: 'nexus-csv',
    looks: (b) => /^(Title|Trajectories)/i.test(text(b)) },
  { file: 'text/qualisys_tsv_measurement1.tsv', result: 'qualisys_tsv_measurement1.tsv', written: 'qualisys-tsv',
    looks: (b) => /^(NO_OF_FRAMES|FILE_VERSION)\t/.test(text(b)) },
  { file: 'text/mac_gait_gaps.trc', result: 'mac_gait_gaps-filled.trc', written: 'trc', looks: (b) => /^PathFileType/.test(text(b)) },
];
const text = (bytes) => new TextDecoder().decode(bytes.slice(0, 64));

test('a batch writes every file back in its own format under the engine\'s name', { skip: built ? false : 'build/web has no engine (build the wasm preset, then tools/build-web)' }, async (t) => {
  const paths = FILES.map((f) => path.join(sharedData, f.file));
  if (!paths.every((p) => fs.existsSync(p))) { t.skip(`../shared/data is absent (${sharedData}): the batch needs one real file of each format`); return; }
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  const ready = await page.evaluate(() => window.gapfill.state.ready.formats.map((f) => f.name));
  assert.deepEqual(await page.locator('#download-buttons button').evaluateAll((bs) => bs.map((b) => b.id)), ready.map((n) => `download-${n}`));

  const drops = [...paths.map((p) => ({ name: path.basename(p), bytes: fs.readFileSync(p) })),
    { name: 'broken.c3d', bytes: Buffer.from('this is no motion capture file\n') }];
  await dropFiles(page, drops);
  await idle(page);
  // The unreadable file, opened once by hand: its message; the batch must not add another.
  await page.click('#file-list li:nth-child(5)');
  await idle(page);
  assert.equal(await page.evaluate(() => window.gapfill.state.summary.name), drops[0].name, 'the C3D stays on screen');
  await page.selectOption('#method', 'linear');
  await page.click('#batch-fill');
  await page.waitForFunction(() => window.gapfill.state.busy === 'batch', null, { timeout: 5000 }).catch(() => {});
  await idle(page, 600000);

  const st = await page.evaluate(() => ({
    files: window.gapfill.state.files.map((f) => ({ status: f.status, result: f.result && { name: f.result.name, writtenFormat: f.result.writtenFormat } })),
    messages: window.gapfill.state.messages.map((m) => m.text),
    shown: window.gapfill.state.summary.name, filled: window.gapfill.state.filled,
    filledSamples: window.gapfill.states.reduce((n, s) => n + (s === 2), 0),
  }));
  assert.deepEqual(st.files.slice(0, 4), FILES.map((f) => ({ status: 'filled', result: { name: f.result, writtenFormat: f.written } })));
  assert.equal(st.files[4].status, 'error');
  assert.equal(st.messages.filter((m) => m.includes('broken.c3d')).length, 1, JSON.stringify(st.messages));
  assert.ok(st.messages.some((m) => /^Batch finished: 4 written \(\d+ of \d+ missing samples filled\), 1 could not be read\./.test(m)), JSON.stringify(st.messages));
  // The trial on screen is the C3D, and it shows its fill, as the file list says.
  assert.equal(st.shown, drops[0].name);
  assert.equal(st.filled, true);
  assert.ok(st.filledSamples > 0);

  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-zip')]);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gapfill-batch-'));
  await download.saveAs(path.join(dir, 'r.zip'));
  const entries = unzipSync(fs.readFileSync(path.join(dir, 'r.zip')));
  assert.deepEqual(Object.keys(entries).sort(), FILES.map((f) => f.result).sort());
  for (const f of FILES) assert.ok(f.looks(entries[f.result]), `${f.result} is not ${f.written}: ${JSON.stringify(text(entries[f.result]))}`);
  fs.rmSync(dir, { recursive: true, force: true });
  assert.deepEqual(errors, []);
  await context.close();
});

// One file is enough to see it: after "Fill all files" the trial on screen is the filled one (its samples filled,
// Undo available), not the file as loaded again.
test('after a batch the trial on screen shows its filled state', { skip: built ? false : 'build/web has no engine (build the wasm preset, then tools/build-web)' }, async (t) => {
  const file = path.join(sharedData, FILES[0].file);
  if (!fs.existsSync(file)) { t.skip(`../shared/data is absent (${sharedData}): needs ${FILES[0].file}`); return; }
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  await dropFiles(page, [{ name: path.basename(file), bytes: fs.readFileSync(file) }]);
  await idle(page);
  const missing = await page.evaluate(() => window.gapfill.states.reduce((n, s) => n + (s === 1), 0));
  assert.ok(missing > 0, 'the trial has gaps to fill');
  await page.selectOption('#method', 'linear');
  await page.click('#batch-fill');
  await page.waitForFunction(() => window.gapfill.state.busy === 'batch', null, { timeout: 5000 }).catch(() => {});
  await idle(page, 600000);
  const st = await page.evaluate(() => ({
    filled: window.gapfill.state.filled, undo: !document.getElementById('undo-button').disabled,
    filledSamples: window.gapfill.states.reduce((n, s) => n + (s === 2), 0),
  }));
  assert.deepEqual(st, { filled: true, undo: true, filledSamples: st.filledSamples });
  assert.ok(st.filledSamples > 0, 'the views hold the filled samples');
  assert.deepEqual(errors, []);
  await context.close();
});
