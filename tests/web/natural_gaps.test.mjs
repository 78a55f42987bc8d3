// Real recordings with natural gaps in the page (../shared/data): subjects walking into and out of the capture
// volume (Motion Analysis gait trials, C3D and TRC), and an OptiTrack session that loses every marker at its end.
// The default fill writes only plausible samples (none outside the box of the measured ones by more than 10 % of
// its diagonal), the report, the table and the one-line message say what was left and why, and the downloaded
// file in the trial's own format holds exactly the samples the report counts (re-read by the native CLI). Before
// the guard the page said "7306 of 7306 missing samples filled" for mac_gait_gaps.trc with samples 110 m away.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { root, sharedData, openPage, dropFiles, idle, engineBuilt, siteAndBrowser, shot } from './helpers.mjs';

const built = engineBuilt();
const env = siteAndBrowser(built);
const gapfillCli = path.join(root, 'build/native/bin/gapfill');
const FILES = ['text/mac_gait_gaps.c3d', 'text/mac_gait_gaps.trc', 'formats/c3dorg_s06_mac_newwalk.c3d',
  'formats/c3dorg_s06_mac_MACsample.c3d', 'formats/btk_optitrack_mocap36.c3d'];

for (const file of FILES) {
  test(`${file}: only plausible samples are written, and what is left is reported`, { skip: built ? false : 'build/web has no engine' }, async (t) => {
    const full = path.join(sharedData, file);
    if (!fs.existsSync(full)) { t.skip(`../shared/data is absent (${sharedData})`); return; }
    const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
    await dropFiles(page, [{ name: path.basename(full), bytes: fs.readFileSync(full) }]);
    await page.waitForFunction(() => window.gapfill.state.summary, null, { timeout: 60000 });
    await idle(page);
    await page.click('#fill-button');
    await page.waitForFunction(() => window.gapfill.state.busy === 'fill', null, { timeout: 5000 }).catch(() => {});
    await idle(page, 300000);
    const st = await page.evaluate(() => {
      const { points, states } = window.gapfill;
      const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
      for (let s = 0; s < states.length; ++s) if (states[s] === 0) for (let k = 0; k < 3; ++k) {
        lo[k] = Math.min(lo[k], points[3 * s + k]); hi[k] = Math.max(hi[k], points[3 * s + k]);
      }
      const diagonal = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
      let filled = 0, outside = 0;
      for (let s = 0; s < states.length; ++s) {
        if (states[s] !== 2) continue;
        ++filled;
        let d2 = 0;
        for (let k = 0; k < 3; ++k) { const v = points[3 * s + k]; const d = Math.max(0, lo[k] - v, v - hi[k]); d2 += d * d; }
        if (!(Math.sqrt(d2) <= 0.1 * diagonal)) ++outside;
      }
      return { report: window.gapfill.state.report, filled, outside,
        messages: window.gapfill.state.messages.map((m) => m.text), table: document.getElementById('report').textContent };
    });
    const r = st.report;
    assert.equal(st.outside, 0, 'a filled sample lies outside the measured volume');
    assert.equal(st.filled, r.samplesFilled, 'the report counts what the page shows filled');
    const leftInReport = r.gaps.reduce((n, g) => n + (g.left || []).reduce((k, s) => k + s.last - s.first + 1, 0), 0);
    assert.equal(r.samplesFilled + leftInReport, r.samplesMissing, 'every missing sample is filled or left with a reason');
    assert.ok(r.samplesFilled < r.samplesMissing, 'these recordings have frames no marker is measured in');
    assert.ok(r.gaps.some((g) => (g.left || []).some((s) => /^no marker at all is measured in these frames/.test(s.reason))));
    assert.ok(st.messages.some((m) => m.includes(`${r.samplesFilled} of ${r.samplesMissing} missing samples`) && m.includes('left missing')), JSON.stringify(st.messages));
    assert.match(st.table, /Left missing: \d+ samples? in \d+ gaps?: /);
    await shot(page, `natural-${path.basename(file).replace(/\W+/g, '-')}`);

    const ext = path.extname(file).slice(1);
    const [download] = await Promise.all([page.waitForEvent('download'), page.click(`#download-${ext}`)]);
    const saved = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'gapfill-natural-')), download.suggestedFilename());
    await download.saveAs(saved);
    if (fs.existsSync(gapfillCli)) {
      const before = JSON.parse(execFileSync(gapfillCli, ['info', '--json', full], { encoding: 'utf8' }));
      const after = JSON.parse(execFileSync(gapfillCli, ['info', '--json', saved], { encoding: 'utf8' }));
      const missing = (info) => info.gaps.reduce((n, g) => n + g.last - g.first + 1, 0);
      assert.equal(missing(before) - missing(after), r.samplesFilled, 'the written file holds exactly the samples reported');
    } else {
      t.diagnostic(`${gapfillCli} is missing: the download was not re-read natively`);
    }
    fs.rmSync(path.dirname(saved), { recursive: true, force: true });
    assert.deepEqual(errors, []);
    await context.close();
  });
}
