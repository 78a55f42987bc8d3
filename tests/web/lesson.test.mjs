// The lesson view (web/lesson/) with the real engine worker: the guided page on the demo trial (a
// stretch of one marker knocked out, so the truth is known), "Explain this fill" on a trial loaded in the main
// view, the offline single file. Each step is checked through window.gapfillLesson.state() (what the step shows
// and how many), never through pixels; the screenshots (tests/web/screenshots/lesson-step*.png) are for people.
// Skips, saying why, when the site was built without the engine, without the demo trial, or with an engine that
// does not answer `explain` yet.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { root, site, sharedData, openPage, dropFiles, idle, shot, foreignRequests, engineBuilt, siteAndBrowser } from './helpers.mjs';

const gapfillCli = process.env.GAPFILL_CLI || path.join(root, 'build/native/bin/gapfill');
const demoPath = path.join(site, 'demo.c3d');
const built = engineBuilt();
const skipAll = !built ? 'build/web has no engine (build the wasm preset, then tools/build-web)'
  : !fs.existsSync(demoPath) ? 'the demo trial is not built (build/native/bin/gapfill-synth missing when tools/build-web ran)' : false;

const env = siteAndBrowser(!skipAll);

const lessonState = (page) => page.evaluate(() => window.gapfillLesson.state());

// Waits until the lesson has answered (ready) or failed; returns its state. Marks the test skipped when the
// engine does not answer `explain` (an engine built without it).
async function lessonReady(page, t, timeout = 240000) {
  await page.waitForFunction(() => window.gapfillLesson && !window.gapfillLesson.state().busy
    && ['ready', 'error'].includes(window.gapfillLesson.state().status), null, { timeout });
  const st = await lessonState(page);
  if (st.status === 'error' && /explain is reserved|not built yet/.test(st.error)) { t.skip(`the engine does not answer explain: ${st.error}`); return null; }
  assert.equal(st.status, 'ready', st.error || st.message);
  return st;
}

// Opens a page that is not the main view (lesson.html) and records its errors and requests.
async function openPlain(url) {
  const context = await env.browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  const errors = [], requests = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  context.on('request', (r) => requests.push(r.url()));
  await page.goto(url);
  return { context, page, errors, requests };
}

// What step `step` must show, from the explain reply the lesson holds (the pass it shows in steps 2-5).
function checkStep(step, st, r) {
  const e = st.elements;
  const d = r[st.direction];
  assert.equal(st.step, step);
  assert.ok(e.markers > 0 && e.estimate === 1, `step ${step}: markers and the estimate are shown (${JSON.stringify(e)})`);
  assert.ok(st.text.title.length > 0 && st.text.refs.length > 0, `step ${step} has its text and references`);
  if (step === 1) {
    assert.ok(r.auxiliary.length > 0, 'the marker has auxiliary markers');
    assert.ok(e.auxLine > 0 && e.auxLine <= r.auxiliary.length, `one line per auxiliary marker seen (${e.auxLine} of ${r.auxiliary.length})`);
    assert.ok(e.distanceSeries >= r.auxiliary.length, `a distance-over-time series per auxiliary marker (${e.distanceSeries})`);
    for (let k = 1; k < r.auxiliary.length; k++) assert.ok(r.auxiliary[k - 1].sd <= r.auxiliary[k].sd, 'steadiest first');
  }
  if (step === 2) {
    assert.ok(d.reconstruction.length > 0);
    assert.equal(e.shell, 2 * d.reconstruction.length, 'two shells (μ − σ, μ + σ) per reconstruction marker');
    assert.equal(e.normalCurve, d.reconstruction.length, 'one normal curve per reconstruction marker');
  }
  if (step === 3) {
    if (d.donor) {
      assert.equal(e.donorArrow, 1, "the donor's velocity arrow");
      assert.equal(e.predicted, 1, 'pp_i');
      assert.ok(e.ratioSeries >= 1, 'the ratio chart');
      assert.match(st.facts['Ratio ‖v_i‖/‖v_h‖'], /^\d+\.\d{3} ± \d+\.\d{3}$/);
    } else {
      assert.equal(st.facts['Donor h'], 'none at this frame');
    }
  }
  if (step === 4) {
    assert.equal(e.sphere, d.reconstruction.length, 'one sphere per reconstruction marker');
    assert.equal(e.projection, d.reconstruction.length, 'one projection per sphere');
    assert.equal(e.projectionBar, d.reconstruction.length);
  }
  if (step === 5) {
    assert.equal(e.ukf, 1, 'the UKF guess');
    assert.equal(e.iterates, d.iterates.length, 'every solver iterate');
    assert.ok(d.iterates.length >= 1);
    assert.equal(e.truth || 0, r.truth ? 1 : 0, 'the truth exactly when it is known');
    assert.equal(e.subsetBar, 7, 'one bar per subset of principles');
  }
  if (step === 6) {
    assert.equal(r.fusion.frames.length, r.gap.last - r.gap.first + 1, 'the fusion covers the whole gap');
    assert.equal(e.fusedPath, r.fusion.fused.filter(Boolean).length, 'the fused estimate over the whole gap');
    assert.ok(e.fusedPath > 0);
    assert.equal((e.forwardPath || 0) + (e.backwardPath || 0), r.fusion.forward.filter(Boolean).length + r.fusion.backward.filter(Boolean).length);
    assert.equal(e.weightSeries, 2, 'the sigmoid weights w and 1 − w');
    if (r.truth) assert.equal(e.errorSeries, 3, 'the error of forward, backward and fused');
  }
}

// Steps 1 to 6 with the Next button, checking each and saving its screenshot as `${prefix}${step}.png`.
async function stepThrough(page, prefix) {
  const r = await page.evaluate(() => window.gapfillLesson.reply());
  await page.click('.lesson-steps button[data-step="1"]');
  for (let step = 1; step <= 6; step++) {
    if (step > 1) await page.click('.lesson-nav button.primary');
    const st = await lessonState(page);
    checkStep(step, st, r);
    assert.equal(await page.textContent('.lesson-text h2'), `${step}. ${st.text.title} ${st.text.refs}`);
    await page.waitForTimeout(150);
    if (prefix) await shot(page, `${prefix}${step}`);
  }
  return r;
}

test('the guided lesson page starts on the demo trial with no file at hand and shows every element of all six steps', { skip: skipAll }, async (t) => {
  const { page, context, errors, requests } = await openPlain(`${env.server.url}lesson.html`);
  const st = await lessonReady(page, t);
  if (!st) { await context.close(); return; }
  assert.equal(st.mode, 'demo');
  assert.ok(st.truth, 'the knocked-out sample has a known truth');
  const r = await stepThrough(page, 'lesson-step');
  assert.equal(st.marker, r.marker);
  assert.ok(r.gap.first <= st.frame && st.frame <= r.gap.last);
  // The error shown is the reply's, to the precision shown, and it is on the page.
  assert.equal(st.errorText, `${r.errorMm.toFixed(2)} mm`);
  await page.click('.lesson-steps button[data-step="5"]');
  assert.match(await page.textContent('.lesson-facts'), new RegExp(`Error of the final estimate${st.errorText.replace('.', '\\.')}`));
  assert.deepEqual(foreignRequests(requests, env.server.url), []);
  assert.deepEqual(errors, []);
  await context.close();
});

test('switching a principle off re-solves in the worker and shows exactly the estimate its explain reply gives', { skip: skipAll }, async (t) => {
  const { page, context, errors } = await openPlain(`${env.server.url}lesson.html`);
  if (!(await lessonReady(page, t))) { await context.close(); return; }
  await page.click('.lesson-steps button[data-step="5"]');
  const base = await page.evaluate(() => window.gapfillLesson.reply());
  const keyOf = (p) => `${p.p1 ? '1' : ''}${p.p2 ? '2' : ''}${p.p3 ? '3' : ''}`;
  let changed = 0;
  for (const off of ['p1', 'p2', 'p3']) {
    const before = (await lessonState(page)).requests;
    await page.uncheck(`.lesson-controls input[data-principle="${off}"]`);
    await page.waitForFunction((n) => window.gapfillLesson.state().requests > n && !window.gapfillLesson.state().busy, before, { timeout: 120000 });
    const st = await lessonState(page);
    const principles = { p1: off !== 'p1', p2: off !== 'p2', p3: off !== 'p3' };
    assert.deepEqual(st.principles, principles);
    assert.equal(st.resolved.key, keyOf(principles));
    // The test asks the lesson's worker itself, with the same request.
    const own = await page.evaluate(async (p) => {
      const L = window.gapfillLesson, s = L.state();
      return L.bridge.request({ type: 'explain', marker: s.marker, frame: s.frame, options: { method: 'gomes2021' }, principles: p });
    }, principles);
    for (const dir of ['forward', 'backward']) {
      if (!own[dir]) { assert.equal(st.resolved[dir], null); continue; }
      assert.deepEqual(st.resolved[dir], own[dir].resolved, `${dir} re-solved as the worker says`);
      assert.deepEqual(own[dir].resolved, base[dir].subsets[st.resolved.key], `${dir}: the re-solve is the subset the first reply listed`);
      if (JSON.stringify(own[dir].resolved) !== JSON.stringify(base[dir].estimate)) changed++;
    }
    // The fused estimate with all principles does not move: only this frame is re-solved.
    assert.deepEqual(st.estimate, base.estimate);
    assert.equal(st.elements.resolved, 1, 'the re-solved point is shown');
    if (st.truth) assert.match(st.resolved.errorText, /^\d+\.\d\d mm$/);
    await shot(page, `lesson-step5-without-${off}`);
    await page.check(`.lesson-controls input[data-principle="${off}"]`);
    await page.waitForFunction(() => window.gapfillLesson.state().resolved.key === '123' && !window.gapfillLesson.state().busy, null, { timeout: 120000 });
  }
  assert.ok(changed > 0, 'switching some principle off moves the estimate');
  assert.equal((await lessonState(page)).elements.resolved, undefined, 'with all principles on there is nothing re-solved to show');
  assert.deepEqual(errors, []);
  await context.close();
});

test('the error shown matches gapfill eval for that sample, and the RMSE shown matches the metrics request', { skip: skipAll }, async (t) => {
  const { page, context } = await openPlain(`${env.server.url}lesson.html`);
  const st = await lessonReady(page, t);
  if (!st) { await context.close(); return; }
  const measured = await page.evaluate(() => window.gapfillLesson.bridge.request({ type: 'metrics' }));
  assert.equal(st.gapRmseText, `${measured.rmseMarkerMm.toFixed(2)} mm`);
  // The fill the lesson's worker holds, written as C3D, against the demo trial over this one sample.
  const b64 = await page.evaluate(async () => {
    const r = await window.gapfillLesson.bridge.request({ type: 'export', format: 'c3d' });
    let s = '';
    for (let i = 0; i < r.bytes.length; i += 0x8000) s += String.fromCharCode(...r.bytes.subarray(i, i + 0x8000));
    return btoa(s);
  });
  await context.close();
  if (!fs.existsSync(gapfillCli)) { t.diagnostic(`${gapfillCli} is missing: the per-sample error is not re-measured natively`); return; }
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gapfill-lesson-'));
  const filled = path.join(dir, 'filled.c3d'), mask = path.join(dir, 'mask.json');
  fs.writeFileSync(filled, Buffer.from(b64, 'base64'));
  const info = JSON.parse(execFileSync(gapfillCli, ['info', '--json', demoPath], { encoding: 'utf8' }));
  fs.writeFileSync(mask, JSON.stringify({ format: 'gapfill-knockout-mask', version: 1, frames: info.frames, markers: info.markers.length,
    removed: [{ marker: st.marker, first: st.frame, last: st.frame }] }));
  const ev = JSON.parse(execFileSync(gapfillCli, ['eval', '--truth', demoPath, '--filled', filled, '--mask', mask, '--json'], { encoding: 'utf8' }));
  assert.equal(ev.samples, 1);
  t.diagnostic(`lesson: ${st.errorText} at ${st.label} frame ${st.frame}; gapfill eval: ${ev.rmse_marker_mm} mm; metrics over the knock-out: ${measured.rmseMarkerMm} mm`);
  assert.equal(st.errorText, `${ev.rmse_marker_mm.toFixed(2)} mm`, `lesson ${st.errorText}, gapfill eval ${ev.rmse_marker_mm} mm`);
});

test('"Explain this fill" in the main view explains the selected gap of a loaded trial, step by step, and closes back to it', { skip: skipAll }, async (t) => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  await dropFiles(page, [{ name: 'walker.c3d', bytes: fs.readFileSync(demoPath) }]);
  await idle(page);
  const main = await page.evaluate(() => ({ gaps: window.gapfill.state.gaps, summary: window.gapfill.state.summary.name }));
  assert.ok(main.gaps.length > 0);
  const gap = main.gaps.reduce((a, g) => (g.last - g.first > a.last - a.first ? g : a));
  const frame = Math.floor((gap.first + gap.last) / 2);
  await page.evaluate(([m, f]) => { window.gapfill.selectMarker(m); window.gapfill.setFrame(f); }, [gap.marker, frame]);
  assert.equal(await page.isDisabled('#explain-button'), false);
  await page.click('#explain-button');
  const st = await lessonReady(page, t);
  if (!st) { await context.close(); return; }
  assert.deepEqual([st.mode, st.marker, st.frame, st.gap], ['trial', gap.marker, frame, { first: gap.first, last: gap.last }]);
  assert.equal(st.truth, null, 'a sample missing in the file has no known truth');
  assert.equal(st.errorText, '');
  const r = await stepThrough(page, null);
  assert.equal(r.errorMm, null);
  // While the lesson is open, ← and → step through it and leave the main view's frame alone.
  await page.click('.lesson-text');
  await page.keyboard.press('ArrowLeft');
  assert.equal((await lessonState(page)).step, 5);
  assert.equal(await page.evaluate(() => window.gapfill.state.frame), frame);
  await page.click('.lesson-steps button[data-step="5"]');
  await shot(page, 'lesson-step5-loaded-trial');
  // Another frame of the gap, through the lesson's own control.
  await page.evaluate((f) => window.gapfillLesson.setFrame(f), gap.first);
  await page.waitForFunction((f) => window.gapfillLesson.state().frame === f && !window.gapfillLesson.state().busy, gap.first, { timeout: 120000 });
  checkStep(5, await lessonState(page), await page.evaluate(() => window.gapfillLesson.reply()));
  await page.click('.lesson-close');
  assert.equal(await page.isVisible('.lesson'), false);
  const after = await page.evaluate(() => ({ summary: window.gapfill.state.summary.name, gaps: window.gapfill.state.gaps.length, engine: window.gapfill.state.engine }));
  assert.deepEqual(after, { summary: main.summary, gaps: main.gaps.length, engine: 'ready' });
  assert.deepEqual(errors, []);
  await context.close();
});

// A recording with natural gaps whose gomes2021 fill the guard leaves in places where the method did estimate
// (a partner-less stretch, σ too large with too few partners, a step too fast): explain has an estimate there.
const guardedRecording = path.join(sharedData, 'formats/c3dorg_s26_qualisys_Capture0002.c3d');
const GUARD_REASON = /^(implausible estimate|fewer than three of the marker's steadiest partners|none of the marker's steadiest partners|a stretch of at most 0\.1 s between frames)/;

test('the lesson says when the fill leaves the sample it explains missing, and why, and not where the fill writes it', {
  skip: skipAll || (!fs.existsSync(guardedRecording) && `skipped: ${guardedRecording} is not there (the shared recordings are needed)`),
}, async (t) => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  await dropFiles(page, [{ name: path.basename(guardedRecording), bytes: fs.readFileSync(guardedRecording) }]);
  await idle(page);
  await page.selectOption('#method', 'gomes2021');
  await page.click('#fill-button');
  await idle(page);
  const report = await page.evaluate(() => window.gapfill.state.report);
  const gap = report.gaps.find((g) => (g.left || []).some((s) => GUARD_REASON.test(s.reason)));
  assert.ok(gap, `the fill leaves some estimate to the guard (this test needs one): ${JSON.stringify(report.gaps.map((g) => g.left))}`);
  const stretch = gap.left.find((s) => GUARD_REASON.test(s.reason));
  const frame = Math.floor((stretch.first + stretch.last) / 2);
  await page.evaluate(([m, f]) => { window.gapfill.selectMarker(m); window.gapfill.setFrame(f); }, [gap.marker, frame]);
  await page.click('#explain-button');
  const st = await lessonReady(page, t);
  if (!st) { await context.close(); return; }
  assert.deepEqual([st.marker, st.frame, st.left], [gap.marker, frame, stretch.reason]);
  assert.ok(st.estimate, 'the method\'s estimate is still explained');
  assert.equal(await page.isVisible('.lesson-left'), true);
  assert.equal(await page.textContent('.lesson-left'),
    `The fill leaves this sample missing: ${stretch.reason}. The steps show the estimate the method reached, which is not written.`);
  await shot(page, 'lesson-left-by-the-fill');
  // A frame of the same gap that the fill wrote: nothing to say.
  const written = [...Array(gap.last - gap.first + 1).keys()].map((k) => gap.first + k)
    .find((f) => !(gap.left || []).some((s) => s.first <= f && f <= s.last));
  assert.ok(written !== undefined, 'the gap was partly filled');
  await page.evaluate((f) => window.gapfillLesson.setFrame(f), written);
  await page.waitForFunction((f) => window.gapfillLesson.state().frame === f && !window.gapfillLesson.state().busy, written, { timeout: 120000 });
  assert.equal((await lessonState(page)).left, null);
  assert.equal(await page.isVisible('.lesson-left'), false);
  assert.deepEqual(errors, []);
  await context.close();
});

test('the offline single file opened from file:// runs the lesson on its inlined demo trial with no request beyond the file', { skip: skipAll }, async (t) => {
  const offline = path.join(site, 'gapfill-offline.html');
  const url = pathToFileURL(offline).href;
  const { page, context, errors, requests } = await openPage(env.browser, url);
  await page.click('#lesson-button');
  const st = await lessonReady(page, t);
  if (!st) { await context.close(); return; }
  assert.equal(st.mode, 'demo');
  await stepThrough(page, null);
  assert.deepEqual(foreignRequests(requests, url), []);
  assert.deepEqual(errors, []);
  await context.close();
});
