// The page's two workers and its survival of a dead worker, with the real engine in headless Chromium:
//  - with two cores a gomes2021 fill runs its passes in two workers, shows progress, and gives exactly (the CSV
//    export, every digit) what the one-worker fill gives; cancel stops both workers;
//  - a worker killed mid-fill (terminated behind the bridge's back, as the browser does to one out of memory; the
//    bridge notices by itself) makes the page say so, keep the loaded trial as it was, and offer a Retry that fills.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { root, site, sharedData, openPage, dropFiles, idle, engineBuilt, siteAndBrowser } from './helpers.mjs';

const gapfillCli = process.env.GAPFILL_CLI || path.join(root, 'build/native/bin/gapfill');
const built = engineBuilt();
const noEngine = built ? false : 'build/web has no engine (wasm/worker.js + build/wasm/dist): build the wasm preset, then tools/build-web';

// A trial whose gomes2021 fill needs both passes (whatever `bidirectional` the page sends: it has a gap at the
// start) and takes long enough to be caught mid-fill: the full-body HDM05 trial with the paper's heaviest knock-out
// (14 markers, two 600-frame gaps) plus 4 markers missing over the first 240 frames, made by the native CLI; else
// the site's demo walker (gaps of its own).
function heavyTrial() {
  const hdm = path.join(sharedData, 'fullbody/hdm05_mm_01-02_03.c3d');
  if (fs.existsSync(hdm) && fs.existsSync(gapfillCli)) {
    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gapfill-parallel-'));
    const middle = path.join(dir, 'middle.c3d'), out = path.join(dir, 'hdm05-knocked-out.c3d');
    const knockout = (from, to, length, markers, where, seed) => execFileSync(gapfillCli, ['knockout', from, '-o', to,
      '--length', length, '--markers', markers, '--where', where, '--seed', seed, '--mask', `${to}.json`], { stdio: 'ignore' });
    knockout(hdm, middle, '600', '14', 'middle', '3');
    knockout(middle, out, '240', '4', 'edge', '2');  // seed 2 puts the edge gap at the start
    return { name: path.basename(out), bytes: fs.readFileSync(out) };
  }
  const demo = path.join(site, 'demo.c3d');
  return fs.existsSync(demo) ? { name: 'demo-walker.c3d', bytes: fs.readFileSync(demo) } : null;
}

let trial;
before(() => { if (built) trial = heavyTrial(); });
const env = siteAndBrowser(built);

async function pageWithTrial(t) {
  if (!trial) { t.skip('no trial: ../shared/data (or the native CLI) and the demo trial are absent'); return null; }
  const opened = await openPage(env.browser, `${env.server.url}index.html`);
  const { page } = opened;
  assert.equal(await page.evaluate(() => window.gapfill.state.engine), 'ready');
  await dropFiles(page, [trial]);
  await page.waitForFunction(() => window.gapfill.state.summary || window.gapfill.state.files.some((f) => f.status === 'error'), null, { timeout: 60000 });
  await idle(page);
  const status = await page.evaluate(() => window.gapfill.state.files[0]);
  assert.equal(status.status, 'loaded', status.error);
  const cores = await page.evaluate(() => navigator.hardwareConcurrency);
  const helper = await page.evaluate(() => Boolean(window.gapfill.bridge.helper));
  assert.equal(helper, cores >= 2, `hardwareConcurrency ${cores}: a helper worker exactly when there are two cores`);
  if (!helper) { await opened.context.close(); t.skip(`this browser reports ${cores} core(s): the page uses one worker`); return null; }
  return opened;
}

// Records every progress stage the page shows (the text of #progress-stage) from now on.
function recordStages(page) {
  return page.evaluate(() => {
    window.__stages = [];
    const el = document.getElementById('progress-stage');
    new MutationObserver(() => window.__stages.push(el.textContent)).observe(el, { childList: true, characterData: true, subtree: true });
  });
}

async function fillAndExportCsv(page) {
  await page.click('#fill-button');
  await page.waitForFunction(() => window.gapfill.state.busy === 'fill', null, { timeout: 5000 }).catch(() => {});
  await idle(page, 300000);
  const filled = await page.evaluate(() => ({ filled: window.gapfill.state.filled, report: window.gapfill.state.report, msgs: window.gapfill.state.messages.map((m) => m.text) }));
  assert.equal(filled.filled, true, JSON.stringify(filled.msgs));
  // The CSV holds every coordinate in the shortest text that reads back to the same double: equal digests of
  // equal-length files mean equal bits.
  const csv = await page.evaluate(async () => {
    const r = await window.gapfill.bridge.exportAs('csv');
    const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', r.bytes));
    return { length: r.bytes.length, sha256: Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('') };
  });
  return { report: filled.report, csv };
}

test('with two cores a gomes2021 fill runs in two workers and equals the one-worker fill to the last digit', { skip: noEngine }, async (t) => {
  const opened = await pageWithTrial(t);
  if (!opened) return;
  const { page, context, errors } = opened;
  await recordStages(page);
  const two = await fillAndExportCsv(page);
  const stages = await page.evaluate(() => window.__stages);
  assert.equal(await page.evaluate(() => window.gapfill.bridge.splitFills), 1);
  assert.ok(stages.some((s) => /two workers/.test(s)), `progress of the two passes shown: ${JSON.stringify(stages.slice(0, 5))}`);
  assert.ok(two.report.samplesFilled > 0);

  await page.click('#undo-button');  // back to the trial as loaded (Fill is off while nothing is left to fill)
  await idle(page);
  await page.evaluate(() => { window.gapfill.bridge.parallel = false; });
  const one = await fillAndExportCsv(page);
  assert.equal(await page.evaluate(() => window.gapfill.bridge.splitFills), 1, 'the second fill ran in one worker');
  const strip = ({ seconds, ...r }) => r;
  assert.deepEqual(strip(two.report), strip(one.report));
  assert.ok(two.csv.length > 1000);
  assert.deepEqual(two.csv, one.csv, 'the exported CSV of the two-worker fill differs from the one-worker fill');
  assert.deepEqual(errors, []);
  await context.close();
});

test('a knockout is followed by the helper worker: a two-worker fill asked for at once fills the knocked-out trial, as one worker does', { skip: noEngine }, async (t) => {
  const opened = await pageWithTrial(t);
  if (!opened) return;
  const { page, context, errors } = opened;
  const run = (parallel) => page.evaluate(async (parallel) => {
    const b = window.gapfill.bridge;
    b.parallel = parallel;
    const before = b.splitFills;
    // Not awaited before the fill: the fill must still run on the knocked-out trial in both workers.
    const knocked = b.request({ type: 'knockout', spec: { length: 120, markers: 3, where: 'middle', seed: 5 } });
    const filled = b.fill({ method: 'gomes2021' });
    const k = await knocked;
    const f = await filled;
    const measured = await b.request({ type: 'metrics' });
    return { split: b.splitFills - before, removed: k.mask.reduce((a, v) => a + v, 0), filled: f.report.samplesFilled,
      rmse: measured.rmseMarkerMm, unfilled: measured.unfilledSamples, points: Array.from(f.points.slice(0, 3000)) };
  }, parallel);
  const two = await run(true);
  assert.equal(two.split, 1, 'the fill ran in two workers');
  assert.equal(two.removed, 2 * 120 * 3);
  assert.equal(two.unfilled, 0);
  const one = await run(false);
  assert.equal(one.split, 0);
  assert.equal(two.filled, one.filled);
  assert.equal(two.rmse, one.rmse);
  assert.deepEqual(two.points, one.points);
  assert.deepEqual(errors, []);
  await context.close();
});

test('cancel during a two-worker fill stops both workers; the next fill runs in two workers again', { skip: noEngine }, async (t) => {
  const opened = await pageWithTrial(t);
  if (!opened) return;
  const { page, context } = opened;
  // Cancel from the page itself at the first progress of the two passes, so that even a fast fill is caught.
  const cancelledDuring = await page.evaluate(() => new Promise((resolve) => {
    const el = document.getElementById('progress-stage');
    const seen = new MutationObserver(() => {
      if (!/two workers/.test(el.textContent)) return;
      seen.disconnect();
      const b = window.gapfill.bridge;
      const running = [b.current && b.current.type, b.helper.current && b.helper.current.type];
      document.getElementById('cancel-button').click();
      resolve(running);
    });
    seen.observe(el, { childList: true, characterData: true, subtree: true });
    document.getElementById('fill-button').click();
  }));
  assert.deepEqual(cancelledDuring, ['fillPass', 'fillPass'], 'cancelled while both passes ran');
  await idle(page);
  await page.waitForFunction(() => !window.gapfill.bridge.busy && !window.gapfill.bridge.helper.busy && !window.gapfill.bridge.restarting, null, { timeout: 60000 });
  const c = await page.evaluate(() => ({ filled: window.gapfill.state.filled, restarts: window.gapfill.bridge.restarts, helperRestarts: window.gapfill.bridge.helper.restarts, msgs: window.gapfill.state.messages.map((m) => m.text) }));
  assert.equal(c.filled, false);
  assert.deepEqual([c.restarts, c.helperRestarts], [1, 1], 'both workers were stopped and restarted');
  assert.ok(c.msgs.some((m) => /Fill cancelled/.test(m)));
  await page.click('#fill-button');
  await page.waitForFunction(() => window.gapfill.state.filled || window.gapfill.state.messages.some((m) => m.level === 'error'), null, { timeout: 300000 });
  await idle(page, 300000);
  assert.equal(await page.evaluate(() => window.gapfill.state.filled), true);
  assert.equal(await page.evaluate(() => window.gapfill.bridge.splitFills), 2);
  await context.close();
});

// What the page shows of the loaded trial: a digest of its points and states, its gaps and the file's status.
function loadedView(page) {
  return page.evaluate(() => {
    const { points, states, state } = window.gapfill;
    let h = 0;
    const words = new Uint32Array(points.buffer, points.byteOffset, points.length);
    for (let i = 0; i < words.length; i++) h = (Math.imul(h, 31) + words[i]) | 0;
    for (let i = 0; i < states.length; i++) h = (Math.imul(h, 31) + states[i]) | 0;
    return { h, n: points.length, gaps: state.gaps.map((g) => `${g.marker}:${g.first}-${g.last}`), filled: state.filled, file: state.files[0].status };
  });
}

for (const which of ['main', 'helper']) {
  test(`a worker (${which}) killed mid-fill: the page says so, keeps the loaded trial, and Retry fills`, { skip: noEngine }, async (t) => {
    const opened = await pageWithTrial(t);
    if (!opened) return;
    const { page, context, errors } = opened;
    const before = await loadedView(page);
    // The bridge decides a worker is dead after this much silence during a fill (30 s by default).
    await page.evaluate(() => { window.gapfill.bridge.silenceLimitMs = 1500; window.gapfill.bridge.helper.silenceLimitMs = 1500; });
    // Kill at the first progress of the two passes (from the page itself, so that even a fast fill is caught).
    const killedDuring = await page.evaluate((w) => new Promise((resolve) => {
      const el = document.getElementById('progress-stage');
      const seen = new MutationObserver(() => {
        if (!/two workers/.test(el.textContent)) return;
        seen.disconnect();
        const b = w === 'helper' ? window.gapfill.bridge.helper : window.gapfill.bridge;
        const running = b.current && b.current.type;
        window.gapfill.bridge.killWorkerForTest(w);
        resolve(running);
      });
      seen.observe(el, { childList: true, characterData: true, subtree: true });
      document.getElementById('fill-button').click();
    }), which);
    assert.equal(killedDuring, 'fillPass', 'killed while its pass ran');
    await page.waitForFunction(() => window.gapfill.state.messages.some((m) => m.level === 'error'), null, { timeout: 30000 });
    await idle(page);
    const msgs = await page.evaluate(() => window.gapfill.state.messages.filter((m) => m.level === 'error').map((m) => m.text));
    assert.equal(msgs.length, 1, msgs.join(' | '));
    assert.match(msgs[0], new RegExp(`^Could not fill ${trial.name.replace(/\./g, '\\.')}: The fill engine stopped unexpectedly \\(it sent nothing for \\d+\\.\\d s\\); it was restarted with the trial as loaded\\. `));
    assert.equal(await page.locator('#messages .message.error button.retry').count(), 1, 'a Retry button');
    await page.waitForFunction(() => !window.gapfill.bridge.restarting, null, { timeout: 60000 });
    assert.deepEqual(await loadedView(page), before, 'the loaded trial is shown as it was');
    const restarts = await page.evaluate((w) => (w === 'helper' ? window.gapfill.bridge.helper : window.gapfill.bridge).restarts, which);
    assert.equal(restarts, 1);

    await page.click('#messages .message.error button.retry');
    await page.waitForFunction(() => window.gapfill.state.filled || window.gapfill.state.messages.filter((m) => m.level === 'error').length > 1, null, { timeout: 300000 });
    await idle(page, 300000);
    const after = await page.evaluate(() => ({ filled: window.gapfill.state.filled, report: window.gapfill.state.report, errors: window.gapfill.state.messages.filter((m) => m.level === 'error').map((m) => m.text) }));
    assert.equal(after.filled, true, JSON.stringify(after.errors));
    assert.ok(after.report.samplesFilled > 0);
    assert.equal(await page.locator('#messages .message.error').count(), 0, 'the message with the Retry button is gone');
    assert.deepEqual(errors, []);
    await context.close();
  });
}
