// The page with the real engine (wasm/worker.js and the WebAssembly module in build/web): drop a C3D, see its
// markers and gaps, fill without blocking the page, cancel, undo, validate, download a C3D that the native reader
// re-reads with no fillable gap left, a corrupt file, a batch. Skips, saying why, when the site was built
// without the engine or the core cannot read C3D yet.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { unzipSync } from 'fflate';
import { root, site, sharedData, openPage, dropFiles, idle, shot, foreignRequests, engineBuilt, siteAndBrowser } from './helpers.mjs';

const gapfillCli = process.env.GAPFILL_CLI || path.join(root, 'build/native/bin/gapfill');

// `gapfill info --json FILE` of the native reader, or null (saying why in the test's diagnostics) when the CLI is
// not built or its core cannot read the format yet. Any other failure is a test failure.
function nativeInfo(t, file) {
  if (!fs.existsSync(gapfillCli)) { t.diagnostic(`${gapfillCli} is missing: not re-read natively`); return null; }
  try {
    return JSON.parse(execFileSync(gapfillCli, ['info', '--json', file], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] }));
  } catch (e) {
    if (/not built yet/.test(String(e.stderr))) { t.diagnostic(`native reader: ${String(e.stderr).trim()}`); return null; }
    throw new Error(`gapfill info ${file} failed: ${e.stderr || e.message}`);
  }
}
const built = engineBuilt();
const noEngine = built ? false : 'build/web has no engine (wasm/worker.js + build/wasm/dist): build the wasm preset, then tools/build-web';

// The trial to drop: a small real C3D with gaps from ../shared/data, else the project's own demo trial.
function trialFile() {
  const candidates = [path.join(sharedData, 'formats/c3dorg_s01_Eb015pi_intel_int.c3d'), path.join(site, 'demo.c3d')];
  const p = candidates.find((c) => fs.existsSync(c));
  return p ? { name: path.basename(p) === 'demo.c3d' ? 'demo-walker.c3d' : path.basename(p), path: p, bytes: fs.readFileSync(p) } : null;
}

const env = siteAndBrowser(built);

// Opens the page, drops the trial and waits until it is shown. Returns null (and marks the test skipped) when
// the core cannot read it yet.
async function pageWithTrial(t) {
  const file = trialFile();
  if (!file) { t.skip('no C3D to drop: ../shared/data is absent and the demo trial is not built'); return null; }
  const opened = await openPage(env.browser, `${env.server.url}index.html`);
  const { page } = opened;
  assert.equal(await page.evaluate(() => window.gapfill.state.engine), 'ready');
  await dropFiles(page, [file]);
  await page.waitForFunction(() => window.gapfill.state.summary || window.gapfill.state.files.some((f) => f.status === 'error'), null, { timeout: 60000 });
  const st = await page.evaluate(() => ({ files: window.gapfill.state.files.map(({ name, status, error }) => ({ name, status, error })) }));
  if (st.files[0].status === 'error') {
    await opened.context.close();
    if (/not built yet/.test(st.files[0].error)) { t.skip(`the core cannot read ${file.name} yet: ${st.files[0].error}`); return null; }
    assert.fail(`loading ${file.name} failed: ${st.files[0].error}`);
  }
  return { ...opened, file };
}

test('the engine starts and offers its methods and options with their defaults', { skip: noEngine }, async () => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  const ready = await page.evaluate(() => window.gapfill.state.ready);
  assert.ok(ready.methods.length >= 1);
  const methods = await page.$$eval('#method option', (o) => o.map((x) => x.value));
  assert.deepEqual(methods, ready.methods.map((m) => m.name));
  const shown = await page.$$eval('#options [data-option]', (inputs) => inputs.map((i) => i.dataset.option));
  const method = await page.inputValue('#method');
  const expected = ready.options.filter((o) => o.name !== 'method' && String(o.methods).split(/[,\s]+/).some((m) => m === 'all' || m === method)).map((o) => o.name);
  assert.deepEqual(shown, expected);
  assert.deepEqual(errors, []);
  await context.close();
});

test('a corrupt file gets a clear message naming it, and the page keeps working', { skip: noEngine }, async () => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  // A C3D header (parameter block 2, key 0x50) cut off after 300 bytes.
  const broken = Buffer.alloc(300, 0);
  broken[0] = 2; broken[1] = 0x50;
  await dropFiles(page, [{ name: 'broken-trial.c3d', bytes: broken }]);
  await idle(page);
  const msgs = await page.evaluate(() => window.gapfill.state.messages.filter((m) => m.level === 'error').map((m) => m.text));
  assert.equal(msgs.length, 1, msgs.join(' | '));
  assert.match(msgs[0], /^Could not read broken-trial\.c3d: .{10,}/);
  assert.equal(await page.locator('#messages .message.error').count(), 1);
  await shot(page, 'corrupt-file');
  // Still working: a second bad file is answered the same way, by the same engine.
  await dropFiles(page, [{ name: 'notes.txt', bytes: Buffer.from('this is not motion capture\n') }]);
  await idle(page);
  const after = await page.evaluate(() => ({ engine: window.gapfill.state.engine, errors: window.gapfill.state.messages.filter((m) => m.level === 'error').length, files: window.gapfill.state.files.length }));
  assert.deepEqual(after, { engine: 'ready', errors: 2, files: 2 });
  assert.deepEqual(errors, []);
  await context.close();
});

test('drop a C3D, see markers and gaps, fill without blocking the page, download a C3D with no fillable gap left', { skip: noEngine }, async (t) => {
  const opened = await pageWithTrial(t);
  if (!opened) return;
  const { page, context, file, requests, errors } = opened;
  const native = nativeInfo(t, file.path);
  const loaded = await page.evaluate(() => ({ markers: window.gapfill.state.markers, gaps: window.gapfill.state.gaps.length, rows: window.gapfill.views.timeline.rows.reduce((n, r) => n + r.missing.length, 0) }));
  if (native) {
    assert.equal(loaded.markers, native.markers.length);
    assert.equal(loaded.gaps, native.gaps.length);
  }
  assert.ok(loaded.gaps > 0, 'the trial should have gaps');
  assert.equal(loaded.rows, loaded.gaps);
  await shot(page, 'engine-loaded');

  const t0 = await page.evaluate(() => performance.now());
  await page.click('#fill-button');
  await page.waitForFunction(() => window.gapfill.state.busy === 'fill', null, { timeout: 5000 }).catch(() => {});
  await idle(page, 300000);
  const t1 = await page.evaluate(() => performance.now());
  const res = await page.evaluate(() => ({ filled: window.gapfill.state.filled, report: window.gapfill.state.report, left: window.gapfill.state.gaps, labels: window.gapfill.state.labels, longTasks: window.gapfill.state.longTasks }));
  assert.equal(res.filled, true, 'the fill should finish');
  assert.equal(res.report.gaps.length, loaded.gaps);
  const during = res.longTasks.filter((lt) => lt.start >= t0 && lt.start <= t1);
  assert.ok(during.every((lt) => lt.duration <= 200), `main thread blocked: ${JSON.stringify(during)}`);
  await shot(page, 'engine-filled');

  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-c3d')]);
  assert.equal(download.suggestedFilename(), file.name.replace(/\.c3d$/i, '-filled.c3d'));  // the engine's name
  const saved = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'gapfill-web-')), download.suggestedFilename());
  await download.saveAs(saved);
  const back = nativeInfo(t, saved);
  if (!back) { await context.close(); return; }
  assert.equal(back.markers.length, loaded.markers);
  // What is still missing is exactly what the report says could not be filled (and why).
  const notFilled = res.report.gaps.filter((g) => g.status !== 'filled');
  const leftNative = back.gaps.map((g) => `${g.marker_index}:${g.first}-${g.last}`).sort();
  const leftPage = res.left.map((g) => `${g.marker}:${g.first}-${g.last}`).sort();
  assert.deepEqual(leftNative, leftPage);
  for (const g of back.gaps) assert.ok(notFilled.some((r) => r.marker === g.marker_index && r.first <= g.first && g.last <= r.last && r.reason), `gap ${JSON.stringify(g)} left without a reason`);
  assert.deepEqual(foreignRequests(requests, env.server.url), []);
  assert.deepEqual(errors, []);
  await context.close();
});

test('cancel stops a running fill and leaves the trial as loaded; undo returns to the loaded data', { skip: noEngine }, async (t) => {
  const opened = await pageWithTrial(t);
  if (!opened) return;
  const { page, context } = opened;
  const before = await page.evaluate(() => window.gapfill.state.gaps.map((g) => `${g.marker}:${g.first}-${g.last}`));
  // Start a fill and cancel it in the same task, so that even a fast fill is still running when cancelled.
  const during = await page.evaluate(() => {
    document.getElementById('fill-button').click();
    const seen = { busy: window.gapfill.state.busy, cancelEnabled: !document.getElementById('cancel-button').disabled, progressShown: !document.getElementById('progress').hidden };
    document.getElementById('cancel-button').click();
    return seen;
  });
  assert.deepEqual(during, { busy: 'fill', cancelEnabled: true, progressShown: true });
  await idle(page);
  await page.waitForFunction(() => window.gapfill.bridge.lastLoad && !window.gapfill.bridge.busy, null, { timeout: 30000 });
  const c = await page.evaluate(() => ({ filled: window.gapfill.state.filled, restarts: window.gapfill.bridge.restarts, gaps: window.gapfill.state.gaps.map((g) => `${g.marker}:${g.first}-${g.last}`), msgs: window.gapfill.state.messages.map((m) => m.text) }));
  assert.equal(c.filled, false);
  assert.equal(c.restarts, 1);
  assert.deepEqual(c.gaps, before);
  assert.ok(c.msgs.some((m) => /Fill cancelled/.test(m)));
  // The restarted engine fills, and undo brings the gaps back.
  // The click may land while the restarted worker is still reloading the trial; wait for the fill's outcome
  // (filled, or a message saying why not) rather than for the first idle moment.
  const shown = await page.evaluate(() => window.gapfill.state.messages.length);
  await page.click('#fill-button');
  await page.waitForFunction((n) => window.gapfill.state.filled || (window.gapfill.state.messages.length > n && !window.gapfill.state.busy), shown, { timeout: 300000 });
  await idle(page, 300000);
  const after = await page.evaluate(() => ({ filled: window.gapfill.state.filled, msgs: window.gapfill.state.messages.map((m) => m.text) }));
  assert.equal(after.filled, true, `the restarted engine did not fill: ${JSON.stringify(after.msgs)}`);
  await page.click('#undo-button');
  await idle(page);
  const u = await page.evaluate(() => ({ filled: window.gapfill.state.filled, gaps: window.gapfill.state.gaps.map((g) => `${g.marker}:${g.first}-${g.last}`), filledSamples: window.gapfill.states.reduce((n, s) => n + (s === 2), 0) }));
  assert.deepEqual(u, { filled: false, gaps: before, filledSamples: 0 });
  await context.close();
});

test('validate on this trial gives the RMSE table per method', { skip: noEngine }, async (t) => {
  const opened = await pageWithTrial(t);
  if (!opened) return;
  const { page, context } = opened;
  if (!(await page.evaluate(() => window.gapfill.state.ready.hasEvaluation))) { await context.close(); t.skip('the engine was built without knockout/metrics'); return; }
  await page.click('#validate-section > summary');
  await page.fill('#eval-lengths', '20');
  await page.fill('#eval-markers', '1');
  await page.fill('#eval-combos', '1');
  await page.click('#evaluate-button');
  await idle(page, 300000);
  const ev = await page.evaluate(() => window.gapfill.state.evaluation);
  assert.ok(ev, 'evaluation should finish');
  assert.deepEqual(ev.summary.map((s) => s.method).sort(), [...ev.spec.methods].sort());
  for (const s of ev.summary) assert.ok(Number.isFinite(s.mean) && s.mean >= 0, JSON.stringify(s));
  assert.equal(await page.locator('#evaluation table td.num').count(), 6 * ev.summary.length);
  await shot(page, 'validate');
  await context.close();
});

test('several files: a list to pick from, a batch fill, and one zip of all results', { skip: noEngine }, async (t) => {
  const names = ['formats/c3dorg_s01_Eb015pi_intel_int.c3d', 'formats/c3dorg_s01_Eb015pr_intel_real.c3d'].map((n) => path.join(sharedData, n));
  if (!names.every((n) => fs.existsSync(n))) { t.skip('../shared/data is absent'); return; }
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  await dropFiles(page, names.map((n) => ({ name: path.basename(n), bytes: fs.readFileSync(n) })));
  await idle(page);
  const first = await page.evaluate(() => window.gapfill.state.files.map((f) => f.status));
  if (first[0] === 'error') {
    const why = await page.evaluate(() => window.gapfill.state.files[0].error);
    await context.close();
    if (/not built yet/.test(why)) { t.skip(`the core cannot read C3D yet: ${why}`); return; }
    assert.fail(why);
  }
  assert.equal(await page.locator('#file-list li').count(), 2);
  await page.click('#file-list li:nth-child(2)');
  await idle(page);
  assert.equal(await page.evaluate(() => window.gapfill.state.summary.name), path.basename(names[1]));
  await page.click('#batch-fill');
  await page.waitForFunction(() => window.gapfill.state.busy === 'batch', null, { timeout: 5000 }).catch(() => {});
  await idle(page, 600000);
  assert.deepEqual(await page.evaluate(() => window.gapfill.state.files.map((f) => f.status)), ['filled', 'filled']);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-zip')]);
  assert.equal(download.suggestedFilename(), 'gapfill-results.zip');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gapfill-zip-'));
  const zipPath = path.join(dir, 'r.zip');
  await download.saveAs(zipPath);
  const entries = unzipSync(fs.readFileSync(zipPath));
  assert.deepEqual(Object.keys(entries).sort(), names.map((n) => path.basename(n).replace(/\.c3d$/, '-filled.c3d')).sort());
  for (const [name, bytes] of Object.entries(entries)) {
    fs.writeFileSync(path.join(dir, name), bytes);
    const info = nativeInfo(t, path.join(dir, name));
    if (info) assert.equal(info.markers.length, 26, name);
  }
  await shot(page, 'batch');
  assert.deepEqual(errors, []);
  await context.close();
});

test('"Try a demo" loads the synthetic walker with gaps that the build made with gapfill-synth', { skip: noEngine }, async (t) => {
  if (!fs.existsSync(path.join(site, 'demo.c3d'))) { t.skip('the demo trial is not built (build/native/bin/gapfill-synth missing when tools/build-web ran)'); return; }
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  await page.click('#demo-button');
  await page.waitForFunction(() => window.gapfill.state.files.length && window.gapfill.state.files[0].status !== 'not loaded', null, { timeout: 60000 });
  await idle(page);
  const st = await page.evaluate(() => ({ file: window.gapfill.state.files[0], name: window.gapfill.state.summary?.name, gaps: window.gapfill.state.gaps.length, markers: window.gapfill.state.markers }));
  if (st.file.status === 'error' && /not built yet/.test(st.file.error)) { await context.close(); t.skip(`the core cannot read C3D yet: ${st.file.error}`); return; }
  assert.equal(st.file.status, 'loaded', st.file.error);
  assert.equal(st.name, 'demo-walker.c3d');
  assert.ok(st.markers > 10 && st.gaps > 0, JSON.stringify(st));
  await shot(page, 'demo');
  assert.deepEqual(errors, []);
  await context.close();
});
