// "Validate on this trial" in the page and `gapfill bench` are one experiment (core's RunProtocol, the §4 protocol
// of Gomes et al. 2021): for the same trial (under the same file name, which seeds the knockouts), the same grid,
// seed and methods, the same knock-outs are filled and scored (WASM in the page, native in the CLI: the same RMSE
// within the 1e-6 mm that native and WASM fills agree to, tests/wasm/native_parity.test.mjs), and the page's table
// (mean, median, SD, IQR, min, max of the RMSE per marker, mm to 0.1) is bench's Table 4 (cm to 0.01). Skips,
// saying why, without the engine in build/web, the native CLI or a trial to run on.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { root, site, sharedData, openPage, dropFiles, idle, engineBuilt, siteAndBrowser } from './helpers.mjs';

const gapfillCli = process.env.GAPFILL_CLI || path.join(root, 'build/native/bin/gapfill');
const built = engineBuilt();
const skip = !built ? 'build/web has no engine (wasm/worker.js + build/wasm/dist): build the wasm preset, then tools/build-web'
  : !fs.existsSync(gapfillCli) ? `${gapfillCli} is missing: build the native preset` : false;

// The settings both sides get: the page's form fields and bench's options of the same meaning.
const SETTINGS = { lengths: '30,60', markers: '1,2', where: 'middle', combos: '2', seed: '7' };
const STATS = ['Mean', 'Median', 'SD', 'IQR', 'Min', 'Max'];
const SUMMARY_KEYS = { Mean: 'mean', Median: 'median', SD: 'sd', IQR: 'iqr', Min: 'min', Max: 'max' };

// The project's demo trial, and a small real recording from ../shared/data when it is there.
function trials() {
  return [path.join(site, 'demo.c3d'), path.join(sharedData, 'formats/c3dorg_s01_Eb015pi_intel_int.c3d')]
    .filter((p) => fs.existsSync(p));
}

const env = siteAndBrowser(!skip);

// bench's Table 4 from its standard output: {method: {Mean: cm, ...}}.
function benchTable4(stdout) {
  const lines = stdout.split('\n');
  const at = lines.findIndex((l) => l.startsWith('Table 4.'));
  assert.ok(at >= 0, `no Table 4 in bench's output:\n${stdout}`);
  const methods = lines[at + 1].trim().split(/\s+/).slice(1);
  const table = Object.fromEntries(methods.map((m) => [m, {}]));
  for (const line of lines.slice(at + 3, at + 3 + STATS.length)) {
    const [stat, ...cells] = line.trim().split(/\s+/);
    methods.forEach((m, i) => { table[m][stat] = cells[i] === '-' ? null : Number(cells[i]); });
  }
  return table;
}

// The page's table as shown: {method: {Mean: mm, ...}}.
async function pageTable(page) {
  return page.evaluate((stats) => {
    const table = document.querySelector('#evaluation table');
    const methods = [...table.querySelectorAll('thead th')].slice(1).map((th) => th.textContent);
    const out = Object.fromEntries(methods.map((m) => [m, {}]));
    [...table.querySelectorAll('tbody tr')].forEach((tr, k) => {
      [...tr.querySelectorAll('td.num')].forEach((td, i) => { out[methods[i]][stats[k]] = td.textContent === '–' ? null : Number(td.textContent); });
    });
    return out;
  }, STATS);
}

const key = (method, length, markers, combo) => `${method} l=${length} n=${markers} #${combo}`;
const TOLERANCE_MM = 1e-6;  // native and WASM fills agree to this (tests/wasm/native_parity.test.mjs)

// |a − b| in mm, 0 when both are NaN (a fill scored as nothing, null in bench's JSON).
function difference(a, b) {
  const x = a ?? NaN, y = b ?? NaN;
  return Number.isNaN(x) && Number.isNaN(y) ? 0 : Math.abs(x - y);
}

for (const file of trials()) {
  const name = path.basename(file);
  test(`Validate in the page and gapfill bench give the same runs and table on ${name}`, { skip }, async (t) => {
    const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
    await dropFiles(page, [{ name, bytes: fs.readFileSync(file) }]);
    await page.waitForFunction(() => window.gapfill.state.summary || window.gapfill.state.files.some((f) => f.status === 'error'), null, { timeout: 60000 });
    const loadError = await page.evaluate(() => window.gapfill.state.files.find((f) => f.status === 'error')?.error);
    assert.equal(loadError, undefined, `the page could not read ${name}`);

    await page.click('#validate-section > summary');
    await page.fill('#eval-lengths', SETTINGS.lengths);
    await page.fill('#eval-markers', SETTINGS.markers);
    await page.selectOption('#eval-where', SETTINGS.where);
    await page.fill('#eval-combos', SETTINGS.combos);
    await page.fill('#eval-seed', SETTINGS.seed);
    const methods = await page.evaluate(() => [...document.querySelectorAll('#eval-methods input:checked')].map((c) => c.value));
    assert.ok(methods.length >= 2, `the page offers methods to validate: ${methods}`);
    await page.click('#evaluate-button');
    await idle(page, 600000);
    const ev = await page.evaluate(() => window.gapfill.state.evaluation);
    assert.ok(ev, `Validate finished: ${JSON.stringify(await page.evaluate(() => window.gapfill.state.messages.map((m) => m.text)))}`);
    const shown = await pageTable(page);
    assert.deepEqual(errors, []);
    await context.close();

    const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'gapfill-validate-bench-'));
    t.after(() => fs.rmSync(dir, { recursive: true, force: true }));
    const json = path.join(dir, 'bench.json');
    const stdout = execFileSync(gapfillCli, ['bench', file, '--lengths', SETTINGS.lengths, '--markers', SETTINGS.markers,
      '--where', SETTINGS.where, '--combos', SETTINGS.combos, '--seed', SETTINGS.seed, '--methods', methods.join(','),
      '--json', json], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
    const bench = JSON.parse(fs.readFileSync(json, 'utf8'));

    // The same fills: one run per (method, length, markers, combination), the same RMSE and unfilled samples.
    const pageRuns = new Map(ev.rows.map((r) => [key(r.method, r.length, r.markers, r.combo), r]));
    const benchRuns = new Map(bench.runs.map((r) => [key(r.method, r.length, r.markers, r.combination), r]));
    assert.ok(benchRuns.size > 0, `bench ran nothing on ${name}: ${JSON.stringify(bench.notes)}`);
    assert.deepEqual([...pageRuns.keys()].sort(), [...benchRuns.keys()].sort());
    assert.deepEqual(ev.notes, bench.notes);
    let largest = 0;
    for (const [k, b] of benchRuns) {
      const p = pageRuns.get(k);
      const d = Math.max(difference(p.rmseMarkerMm, b.rmse_marker_mm), difference(p.rmsePoseMm, b.rmse_pose_mm));
      assert.ok(d <= TOLERANCE_MM, `${k}: RMSE page ${p.rmseMarkerMm} / ${p.rmsePoseMm} mm, bench ${b.rmse_marker_mm} / ${b.rmse_pose_mm} mm`);
      assert.equal(p.unfilled, b.unfilled_samples, `${k}: unfilled samples`);
      largest = Math.max(largest, d);
    }

    // The same table: the page's statistics (exact) within bench's rounding to 0.01 cm, and the shown cells
    // (0.1 mm) within both roundings of bench's cells.
    const table4 = benchTable4(stdout);
    assert.deepEqual(Object.keys(shown), Object.keys(table4));
    for (const s of ev.summary)
      for (const stat of STATS) {
        const cm = table4[s.method][stat], mm = s[SUMMARY_KEYS[stat]];
        if (cm === null) { assert.ok(!Number.isFinite(mm), `${s.method} ${stat}: bench has none, the page ${mm}`); continue; }
        assert.ok(Math.abs(mm / 10 - cm) <= 0.005 + 1e-9, `${s.method} ${stat}: page ${mm} mm, bench ${cm} cm`);
        assert.ok(Math.abs(shown[s.method][stat] - 10 * cm) <= 0.1 + 1e-9, `${s.method} ${stat}: shown ${shown[s.method][stat]} mm, bench ${cm} cm`);
      }
    t.diagnostic(`${name}: ${benchRuns.size} runs (${methods.join(', ')}) agree, largest RMSE difference ${largest.toExponential(2)} mm; Table 4 means (cm): ` +
      Object.entries(table4).map(([m, v]) => `${m} ${v.Mean}`).join(', '));
  });
}

if (!trials().length) test('Validate and gapfill bench agree', { skip: 'no trial: the demo trial is not built and ../shared/data is absent' }, () => {});
