// build/web/gapfill-offline.html opened from file://: one self-contained file (page, three.js, the engine's worker
// with its WebAssembly inlined), no request beyond the file itself, a policy that allows no connection at all.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { site, sharedData, launch, openPage, showGenerated, dropFiles, idle, shot, foreignRequests, engineBuilt } from './helpers.mjs';

const offline = path.join(site, 'gapfill-offline.html');
const url = pathToFileURL(offline).href;
let browser;

before(async () => {
  assert.ok(fs.existsSync(offline), 'build/web/gapfill-offline.html is missing: run tools/build-web first');
  browser = await launch();
});
after(async () => { await browser?.close(); });

test('the offline file is self-contained: no script, style or module loaded from elsewhere', () => {
  const html = fs.readFileSync(offline, 'utf8');
  assert.doesNotMatch(html, /<script[^>]+src=/i);
  assert.doesNotMatch(html, /<link[^>]+stylesheet/i);
  assert.doesNotMatch(html, /type="importmap"/);
  const csp = html.match(/http-equiv="Content-Security-Policy" content="([^"]+)"/)[1];
  assert.match(csp, /connect-src 'none'/);
  assert.match(csp, /default-src 'none'/);
  assert.doesNotMatch(csp, /'unsafe-inline'/);
  // 'unsafe-eval' only while the engine's worker needs it (Embind without -sDYNAMIC_EXECUTION=0).
  const worker = html.match(/<script type="text\/plain" id="gapfill-worker">([^<]*)</);
  const evals = worker !== null && /new Function\(/.test(Buffer.from(worker[1], 'base64').toString('utf8'));
  assert.equal(/'unsafe-eval'/.test(csp), evals);
});

test('opened from file:// it starts with no request beyond the file and shows a trial', async () => {
  const { page, context, requests, errors } = await openPage(browser, url);
  const engine = await page.evaluate(() => window.gapfill.state.engine);
  assert.equal(engine, engineBuilt() ? 'ready' : 'unavailable');
  const { gaps } = await showGenerated(page, { markers: 30, frames: 500, gapsPerMarker: 2 });
  assert.equal(await page.evaluate(() => window.gapfill.views.timeline.rows.reduce((n, r) => n + r.missing.length, 0)), gaps.length);
  assert.equal(await page.evaluate(() => window.gapfill.state.webgl), true);
  assert.deepEqual(foreignRequests(requests, url), []);
  assert.deepEqual(errors, []);
  await shot(page, 'offline-file');
  await context.close();
});

test('opened from file:// the engine reads, fills and exports a dropped trial', { skip: engineBuilt() ? false : 'built without the engine' }, async (t) => {
  const candidates = [path.join(sharedData, 'formats/c3dorg_s01_Eb015pi_intel_int.c3d'), path.join(site, 'demo.c3d')];
  const file = candidates.find((c) => fs.existsSync(c));
  if (!file) { t.skip('no C3D to drop'); return; }
  const { page, context, requests, errors } = await openPage(browser, url);
  await dropFiles(page, [{ name: 'trial.c3d', bytes: fs.readFileSync(file) }]);
  await idle(page);
  const st = await page.evaluate(() => window.gapfill.state.files[0]);
  if (st.status === 'error' && /not built yet/.test(st.error)) { await context.close(); t.skip(`the core cannot read C3D yet: ${st.error}`); return; }
  assert.equal(st.status, 'loaded', st.error);
  await page.click('#fill-button');
  await idle(page, 300000);
  assert.equal(await page.evaluate(() => window.gapfill.state.filled), true);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-c3d')]);
  assert.equal(download.suggestedFilename(), 'trial-filled.c3d');
  assert.deepEqual(foreignRequests(requests, url), []);
  assert.deepEqual(errors, []);
  await context.close();
});
