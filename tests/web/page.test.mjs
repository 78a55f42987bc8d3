// The page's views, playback, keyboard, privacy and offline service worker, in headless Chromium, on trials
// generated in the test and shown through the page's test hook (window.gapfill.showLoaded takes a 'loaded'
// reply). These tests need no engine; tests/web/engine.test.mjs drives the real worker.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { site, serve, launch, openPage, showGenerated, shot, foreignRequests, siteAndBrowser } from './helpers.mjs';

before(() => {
  assert.ok(fs.existsSync(path.join(site, 'index.html')), 'build/web/index.html is missing: run tools/build-web first');
});
const env = siteAndBrowser();

test('served page loads without errors, forbids connections beyond its origin and says files stay local', async () => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  const csp = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', 'content');
  assert.match(csp, /default-src 'none'/);
  assert.match(csp, /connect-src 'self'(;|$)/);
  assert.doesNotMatch(csp, /'unsafe-inline'|'unsafe-eval'/);
  assert.match(await page.textContent('header'), /never leave this computer/);
  assert.deepEqual(errors, []);
  await context.close();
});

test('a loaded trial shows every marker as a row and every gap as a bar, with counts', async () => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  const { gaps } = await showGenerated(page, { markers: 40, frames: 600, gapsPerMarker: 2 });
  const seen = await page.evaluate(() => {
    const g = window.gapfill;
    return { markers: g.state.markers, frames: g.state.frames, rows: g.views.timeline.rows.map((r) => r.missing), summary: document.getElementById('trial-summary').textContent };
  });
  assert.equal(seen.markers, 40);
  assert.equal(seen.frames, 600);
  const expected = Array.from({ length: 40 }, () => []);
  for (const g of gaps) expected[g.marker].push([g.first, g.last]);
  assert.deepEqual(seen.rows, expected);
  assert.match(seen.summary, new RegExp(`${gaps.length} gaps`));
  await shot(page, 'overview-generated');
  assert.deepEqual(errors, []);
  await context.close();
});

test('clicking a gap bar selects its marker, jumps to its first frame and zooms the plot onto it', async () => {
  const { page, context } = await openPage(env.browser, `${env.server.url}index.html`);
  const { gaps } = await showGenerated(page, { markers: 30, frames: 800, gapsPerMarker: 1 });
  const gap = gaps[3];
  const xy = await page.evaluate((gp) => {
    const { timeline } = window.gapfill.views;
    timeline.reveal(gp.marker);
    const canvas = document.querySelector('#timeline canvas');
    const r = canvas.getBoundingClientRect();
    const { ROW, LABEL_W, HEAD } = timeline.geometry;
    const barW = r.width - LABEL_W - 8;
    return { x: r.left + LABEL_W + ((gp.first + gp.last + 1) / 2 / window.gapfill.state.frames) * barW, y: r.top + HEAD + timeline.rowOf(gp.marker) * ROW + ROW / 2 };
  }, gap);
  await page.mouse.click(xy.x, xy.y);
  const after = await page.evaluate(() => ({ selected: window.gapfill.state.selected, frame: window.gapfill.state.frame, range: window.gapfill.views.plot.range, title: document.getElementById('plot-title').textContent }));
  assert.equal(after.selected, gap.marker);
  assert.equal(after.frame, gap.first);
  assert.ok(after.range[0] <= gap.first && after.range[1] >= gap.last && after.range[1] - after.range[0] < 800, `plot range ${after.range}`);
  assert.equal(after.title, `Trajectory of M${String(gap.marker).padStart(3, '0')}`);
  await shot(page, 'gap-selected');
  await context.close();
});

test('sorting the overview by gap count and by missing fraction puts the worst markers first', async () => {
  const { page, context } = await openPage(env.browser, `${env.server.url}index.html`);
  const { gaps } = await showGenerated(page, { markers: 12, frames: 400, gapsPerMarker: 1 });
  await page.selectOption('#gap-sort', 'missing');
  const order = await page.evaluate(() => window.gapfill.views.timeline.order);
  const missing = Array(12).fill(0);
  for (const g of gaps) missing[g.marker] += g.last - g.first + 1;
  for (let i = 1; i < order.length; i++) assert.ok(missing[order[i - 1]] >= missing[order[i]], `order ${order}`);
  await page.selectOption('#gap-sort', 'gaps');
  const byGaps = await page.evaluate(() => window.gapfill.views.timeline.order);
  assert.ok(byGaps.slice(0, 4).every((m) => m % 3 === 0), `markers with gaps first: ${byGaps}`);
  await page.selectOption('#gap-sort', 'name');
  assert.deepEqual(await page.evaluate(() => window.gapfill.views.timeline.order), [...Array(12).keys()]);
  await context.close();
});

test('keyboard: space plays and pauses, arrows step a frame (Shift: ten), Home and End jump to the ends', async () => {
  const { page, context } = await openPage(env.browser, `${env.server.url}index.html`);
  await showGenerated(page, { markers: 10, frames: 500 });
  const frame = () => page.evaluate(() => window.gapfill.state.frame);
  await page.click('#trial-summary');
  await page.keyboard.press('ArrowRight');
  assert.equal(await frame(), 1);
  await page.keyboard.press('Shift+ArrowRight');
  assert.equal(await frame(), 11);
  await page.keyboard.press('ArrowLeft');
  assert.equal(await frame(), 10);
  assert.match(await page.textContent('#frame-readout'), /frame 11 \(11\/500\) · 0\.100 s/);
  await page.keyboard.press('End');
  assert.equal(await frame(), 499);
  await page.keyboard.press('Home');
  assert.equal(await frame(), 0);
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.gapfill.state.playing), true);
  await page.waitForFunction(() => window.gapfill.state.frame > 5, null, { timeout: 5000 });
  await page.keyboard.press('Space');
  const stopped = await frame();
  assert.equal(await page.evaluate(() => window.gapfill.state.playing), false);
  await page.waitForTimeout(200);
  assert.equal(await frame(), stopped);
  // Space on the focused play button activates it once (no double toggle).
  await page.click('#play');
  assert.equal(await page.evaluate(() => window.gapfill.state.playing), true);
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.gapfill.state.playing), false);
  // The scrub bar moves with the frame and sets it.
  await page.fill('#scrub', '123');
  assert.equal(await frame(), 123);
  await context.close();
});

test('the 3D view shows the markers measured at the current frame and hides the missing ones', async () => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  const { gaps } = await showGenerated(page, { markers: 30, frames: 600, gapsPerMarker: 1 });
  assert.equal(await page.evaluate(() => window.gapfill.state.webgl), true, 'WebGL should work under SwiftShader');
  const g = gaps[2];
  const f = Math.floor((g.first + g.last) / 2);
  await page.evaluate((fr) => window.gapfill.setFrame(fr), f);
  const missingNow = gaps.filter((x) => x.first <= f && f <= x.last).length;
  const info = await page.evaluate(() => window.gapfill.views.viewer.info());
  assert.equal(info.visible, 30 - missingNow);
  assert.match(info.renderer, /SwiftShader|ANGLE/);
  await page.check('#trail-toggle');
  await page.evaluate((m) => window.gapfill.selectMarker(m + 1), g.marker);
  await page.waitForTimeout(300);
  await shot(page, 'viewer-trail');
  assert.deepEqual(errors, []);
  await context.close();
});

test('the view takes the up axis core guessed (Z up and Y up) and the selector switches it', async () => {
  const { page, context } = await openPage(env.browser, `${env.server.url}index.html`);
  await showGenerated(page, { markers: 20, frames: 300, up: 'z' });
  assert.equal(await page.evaluate(() => window.gapfill.state.upAxis), 'z');
  await showGenerated(page, { markers: 20, frames: 300, up: 'y' });
  assert.equal(await page.evaluate(() => window.gapfill.state.upAxis), 'y');
  assert.equal(await page.inputValue('#up-axis'), 'y');
  await page.selectOption('#up-axis', 'z');
  assert.equal(await page.evaluate(() => window.gapfill.views.viewer.upAxis), 'z');
  await context.close();
});

test('200 markers × 10,000 frames are shown whole: every row, every gap, playback running', async () => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  const { gaps } = await showGenerated(page, { markers: 200, frames: 10000, gapsPerMarker: 5 });
  const seen = await page.evaluate(() => ({ rows: window.gapfill.views.timeline.rows.length, runs: window.gapfill.views.timeline.rows.reduce((n, r) => n + r.missing.length, 0) }));
  assert.equal(seen.rows, 200);
  assert.equal(seen.runs, gaps.length);
  await page.evaluate(() => window.gapfill.play());
  await page.waitForFunction(() => window.gapfill.state.frame > 50, null, { timeout: 10000 });
  await page.evaluate(() => window.gapfill.stop());
  await shot(page, 'overview-200x10000');
  assert.deepEqual(errors, []);
  await context.close();
});

test('without WebGL the page says so in the message area and the other views keep working', async () => {
  const noGl = await launch(['--disable-webgl', '--disable-3d-apis']);
  try {
    const { page, errors } = await openPage(noGl, `${env.server.url}index.html`);
    assert.equal(await page.evaluate(() => window.gapfill.state.webgl), false);
    const texts = await page.evaluate(() => window.gapfill.state.messages.map((m) => m.text));
    assert.ok(texts.some((t) => /3D view is not available/.test(t)), texts.join(' | '));
    const { gaps } = await showGenerated(page, { markers: 15, frames: 300 });
    assert.equal(await page.evaluate(() => window.gapfill.views.timeline.rows.reduce((n, r) => n + r.missing.length, 0)), gaps.length);
    await page.click('#trial-summary');
    await page.keyboard.press('ArrowRight');
    assert.equal(await page.evaluate(() => window.gapfill.state.frame), 1);
    await shot(page, 'no-webgl');
    assert.deepEqual(errors, []);
  } finally {
    await noGl.close();
  }
});

test('no request leaves the page\'s origin, and the policy blocks a fetch to another origin', async () => {
  const other = await serve();   // another origin on this machine (another port): must never be reached
  try {
    const { page, context, requests } = await openPage(env.browser, `${env.server.url}index.html`);
    await showGenerated(page, { markers: 10, frames: 200 });
    const outcome = await page.evaluate(async (url) => {
      const violations = [];
      document.addEventListener('securitypolicyviolation', (e) => violations.push(e.violatedDirective));
      let failed = false;
      try { await fetch(url); } catch { failed = true; }
      await new Promise((r) => setTimeout(r, 100));
      return { failed, violations };
    }, `${other.url}probe`);
    assert.equal(outcome.failed, true);
    assert.ok(outcome.violations.includes('connect-src'), JSON.stringify(outcome.violations));
    assert.deepEqual(other.hits, []);
    assert.deepEqual(foreignRequests(requests, env.server.url), []);
    await context.close();
  } finally {
    await other.close();
  }
});

test('with the service worker installed, the site still opens after the server stops', async () => {
  const own = await serve();
  const { page, context } = await openPage(env.browser, `${own.url}index.html`);
  await page.waitForFunction(async () => { const r = await navigator.serviceWorker.ready; return !!r.active; }, null, { timeout: 20000 });
  await page.reload();
  await page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 20000 });
  await own.close();
  await page.reload();
  await page.waitForFunction(() => window.gapfill && window.gapfill.state.engine !== 'starting', null, { timeout: 20000 });
  const { gaps } = await showGenerated(page, { markers: 10, frames: 200 });
  assert.equal(await page.evaluate(() => window.gapfill.views.timeline.rows.reduce((n, r) => n + r.missing.length, 0)), gaps.length);
  await context.close();
});

test('"Try a demo" says so when the demo trial was not built', async (t) => {
  if (fs.existsSync(path.join(site, 'demo.c3d'))) { t.skip('the demo is built: tests/web/engine.test.mjs loads it'); return; }
  const { page, context } = await openPage(env.browser, `${env.server.url}index.html`);
  await page.click('#demo-button');
  await page.waitForFunction(() => window.gapfill.state.messages.length > 0);
  const texts = await page.evaluate(() => window.gapfill.state.messages.map((m) => m.text));
  assert.ok(texts.some((x) => /demo trial is not built/.test(x)), texts.join(' | '));
  await context.close();
});
