// The body in the 3D view and the fill's uncertainty where people look. With the real engine: the links core finds
// (bones.h) are drawn for the demo and for full-body trials of three marker sets (CMU's 41, Plug-in Gait, an
// OpenSim TRC), every marker linked, one connected graph, no link whose distance varies more than the threshold
// (checked against the samples the page holds); the up axis of files whose up axis is known; the camera framing
// the body at load and after playback; the floor grid the size of the capture volume; the Bones toggle. With the
// test hooks: a filled link off its usual length is drawn in the warning colour, and a fill whose gaps carry σ gets
// its ±2σ band in the plot, its colour in the gap overview and its figure in the report. A real gomes2021 fill
// checks the band too when the engine reports σ for some gap (else that one assertion is skipped, saying so).
// Screenshots go to $GAPFILL_SCREENS when it is set, else to tests/web/screenshots.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { sharedData, shots, openPage, openDemo, dropFiles, idle, engineBuilt, siteAndBrowser } from './helpers.mjs';

const built = engineBuilt();
const noEngine = built ? false : 'build/web has no engine (wasm/worker.js + build/wasm/dist): build the wasm preset, then tools/build-web';
const env = siteAndBrowser(true);

// bones.h's BoneOptions::max_variation: no link may join markers whose distance varies more (SD / mean).
const MAX_VARIATION = 0.1;
// The stated framing: the body's projected box spans at least this share of the view (its larger side, as a
// share of the view's width or height), and every marker shown is inside the view.
const MIN_SHARE_AT_LOAD = 0.5, MIN_SHARE_AFTER_PLAYBACK = 0.4;

const screens = process.env.GAPFILL_SCREENS || shots;
fs.mkdirSync(screens, { recursive: true });
const screenshot = (page, name) => page.screenshot({ path: path.join(screens, `${name}.png`) });

// Trials with a known up axis and a full-body marker set.
const TRIALS = [
  { file: 'fullbody/cmu_85_02_jumptwist.c3d', up: 'z', set: 'CMU 41' },
  { file: 'fullbody/vicon_nexus26_pig_movement.c3d', up: 'z', set: 'Plug-in Gait' },
  { file: 'fullbody/opensim_gait2392_subject01_walk1.trc', up: 'y', set: 'OpenSim TRC' },
];

// What the page holds about the body, checked in the page (the samples stay there): the links, whether every
// marker is linked and the graph connected, each link's variation over the frames both ends are measured, and how
// many links the viewer draws against how many have both ends shown at the current frame.
function bodyFacts() {
  const g = window.gapfill;
  const { bones } = g.body;
  const n = g.state.markers, frames = g.state.frames, p = g.points, s = g.states;
  const parent = Array.from({ length: n }, (_, i) => i);
  const root = (i) => { while (parent[i] !== i) i = parent[i] = parent[parent[i]]; return i; };
  const linked = new Set();
  const variations = [];
  for (let k = 0; k < bones.length; k += 2) {
    const a = bones[k], b = bones[k + 1];
    linked.add(a); linked.add(b);
    parent[root(a)] = root(b);
    let sum = 0, sum2 = 0, c = 0;
    for (let f = 0; f < frames; f++) {
      if (s[f * n + a] !== 0 || s[f * n + b] !== 0) continue;
      const i = (f * n + a) * 3, j = (f * n + b) * 3;
      const d = Math.hypot(p[i] - p[j], p[i + 1] - p[j + 1], p[i + 2] - p[j + 2]);
      sum += d; sum2 += d * d; c++;
    }
    const mean = sum / c;
    variations.push(Math.sqrt(Math.max(0, sum2 / c - mean * mean)) / mean);
  }
  const roots = new Set([...linked].map(root));
  const f = g.state.frame;
  let shown = 0;
  for (let k = 0; k < bones.length; k += 2) if (s[f * n + bones[k]] !== 1 && s[f * n + bones[k + 1]] !== 1) shown++;
  return {
    markers: n, links: bones.length / 2, linked: linked.size, components: roots.size, maxVariation: Math.max(...variations),
    shown, drawn: g.views.viewer.info().bones, upAxis: g.state.upAxis, select: document.getElementById('up-axis').value,
    framing: g.views.viewer.framing(), grid: g.views.viewer.grid, low: g.body.low, high: g.body.high, units: g.state.summary.units,
  };
}

function assertOneBody(facts, what) {
  assert.equal(facts.linked, facts.markers, `${what}: every marker is linked`);
  assert.equal(facts.components, 1, `${what}: the links make one connected graph`);
  assert.ok(facts.links >= facts.markers - 1 && facts.links <= 2 * facts.markers, `${what}: ${facts.links} links for ${facts.markers} markers (sparse)`);
  assert.ok(facts.maxVariation <= MAX_VARIATION + 1e-3, `${what}: a link varies by ${facts.maxVariation}`);
  assert.equal(facts.drawn, facts.shown, `${what}: every link with both ends shown is drawn`);
}

function assertFramed(framing, minShare, what) {
  assert.equal(framing.inside, framing.markers, `${what}: ${framing.markers - framing.inside} markers outside the view`);
  assert.ok(framing.share >= minShare && framing.share <= 1, `${what}: the body spans ${framing.share.toFixed(2)} of the view (want ≥ ${minShare})`);
}

// The grid covers the capture volume's floor (plus a margin) and not much more.
function assertGridFitsVolume(facts, what) {
  const scale = { mm: 0.001, cm: 0.01, m: 1 }[facts.units];
  const span = Math.max(...[0, 1, 2].map((a) => (facts.high[a] - facts.low[a]) * scale));
  assert.ok(facts.grid.size >= 2 && facts.grid.size <= span + 3, `${what}: grid ${facts.grid.size} m for a volume of ${span.toFixed(1)} m`);
}

async function loadFile(page, file) {
  await dropFiles(page, [{ name: path.basename(file), bytes: fs.readFileSync(file) }]);
  await page.waitForFunction((name) => window.gapfill.state.summary?.name === name && !window.gapfill.state.busy, path.basename(file), { timeout: 60000 });
}

test('the demo walker is drawn as one linked body, framed at load and after playback, on a grid of its capture volume', { skip: noEngine }, async (t) => {
  const opened = await openDemo(t, env.browser, `${env.server.url}index.html`);
  if (!opened) return;
  const { page, context, errors } = opened;
  await page.waitForTimeout(200);
  const atLoad = await page.evaluate(bodyFacts);
  assertOneBody(atLoad, 'demo');
  assert.equal(atLoad.upAxis, 'z');
  assertFramed(atLoad.framing, MIN_SHARE_AT_LOAD, 'demo at load');
  assertGridFitsVolume(atLoad, 'demo');
  t.diagnostic(`demo: ${atLoad.links} links, framing ${atLoad.framing.share.toFixed(2)} at load, grid ${atLoad.grid.size} m`);
  await screenshot(page, 'demo-bones');

  // Two seconds of playback: the walker moves on, the camera follows it.
  const before = await page.evaluate(() => window.gapfill.views.viewer.camera.target);
  await page.evaluate(() => window.gapfill.play());
  await page.waitForTimeout(2000);
  await page.evaluate(() => window.gapfill.stop());
  await page.waitForTimeout(200);
  const after = await page.evaluate(bodyFacts);
  const moved = await page.evaluate(() => window.gapfill.views.viewer.camera.target);
  assert.ok(after.framing && (await page.evaluate(() => window.gapfill.state.frame)) > 30, 'playback moved on');
  assert.ok(Math.hypot(moved[0] - before[0], moved[2] - before[2]) > 0.05, 'the camera followed the body');
  assertFramed(after.framing, MIN_SHARE_AFTER_PLAYBACK, 'demo after playback');
  t.diagnostic(`demo: framing ${after.framing.share.toFixed(2)} after playback to frame ${await page.evaluate(() => window.gapfill.state.frame)}`);

  // The toggle hides the links, and shows them again.
  await page.uncheck('#bones-toggle');
  assert.equal(await page.evaluate(() => window.gapfill.views.viewer.info().bones), 0);
  await page.check('#bones-toggle');
  assert.equal(await page.evaluate(() => window.gapfill.views.viewer.info().bones), after.shown);
  assert.deepEqual(errors, []);
  await context.close();
});

for (const trial of TRIALS) {
  test(`${trial.set} (${path.basename(trial.file)}): one linked body, up axis ${trial.up.toUpperCase()}, framed`, { skip: noEngine }, async (t) => {
    const file = path.join(sharedData, trial.file);
    if (!fs.existsSync(file)) { t.skip(`../shared/data is absent (${sharedData}): needs ${trial.file}`); return; }
    const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
    await loadFile(page, file);
    await page.waitForTimeout(200);
    const facts = await page.evaluate(bodyFacts);
    assertOneBody(facts, trial.file);
    assert.equal(facts.upAxis, trial.up);
    assert.equal(facts.select, trial.up, 'the selector shows the guess');
    assertFramed(facts.framing, MIN_SHARE_AT_LOAD, `${trial.file} at load`);
    assertGridFitsVolume(facts, trial.file);
    t.diagnostic(`${trial.file}: ${facts.links} links for ${facts.markers} markers, max variation ${facts.maxVariation.toFixed(3)}, framing ${facts.framing.share.toFixed(2)}`);
    await screenshot(page, `bones-${path.basename(trial.file).replace(/\.[^.]+$/, '')}`);
    // The selector overrides the guess.
    const other = trial.up === 'z' ? 'y' : 'z';
    await page.selectOption('#up-axis', other);
    assert.equal(await page.evaluate(() => window.gapfill.views.viewer.upAxis), other);
    assert.deepEqual(errors, []);
    await context.close();
  });
}

// A generated trial, shown through the test hook, with links from its own samples: marker pairs of one rigid
// "segment" (markers 3k, 3k+1, 3k+2 move together).
function rigidTrialWithLinks() {
  const frames = 200, markers = 9;
  const points = new Float32Array(frames * markers * 3), states = new Uint8Array(frames * markers);
  for (let f = 0; f < frames; f++) for (let m = 0; m < markers; m++) {
    const seg = Math.floor(m / 3), i = (f * markers + m) * 3;
    points[i] = 5 * f + 100 * (m % 3); points[i + 1] = 300 * seg; points[i + 2] = 900 + 50 * (m % 3) + 30 * Math.sin(f / 10 + seg);
  }
  const pairs = [], lengths = [], tolerances = [];
  for (let seg = 0; seg < 3; seg++) for (const [a, b] of [[0, 1], [1, 2]]) {
    const i = (3 * seg + a) * 3, j = (3 * seg + b) * 3;
    pairs.push(3 * seg + a, 3 * seg + b);
    lengths.push(Math.hypot(points[i] - points[j], points[i + 1] - points[j + 1], points[i + 2] - points[j + 2]));
    tolerances.push(10);
  }
  pairs.push(2, 3, 5, 6); lengths.push(300, 300); tolerances.push(10, 10);
  const labels = Array.from({ length: markers }, (_, m) => `S${Math.floor(m / 3)}M${m % 3}`);
  return {
    type: 'loaded', points, states, gaps: [],
    summary: { name: 'links.c3d', format: 'c3d', variant: 'generated in the test', markers: labels, fileLabels: labels, otherPoints: [],
      frames, firstFrame: 1, rate: 100, units: 'mm', analogChannels: 0, analogRate: 0, missingFraction: 0, notes: [] },
    body: { bones: new Uint32Array(pairs), lengths: new Float32Array(lengths), tolerances: new Float32Array(tolerances), unlinked: [], components: 1,
      upAxis: 'z', low: [0, 0, 850], high: [1200, 600, 1050] },
  };
}

test('a link with a filled end drawn off its usual length takes the warning colour; one within its tolerance does not', async () => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  const warnings = await page.evaluate(`(() => {
    const r = (${rigidTrialWithLinks.toString()})();
    const n = 9, s = r.states, p = r.points;
    // Frame 50: marker 4 filled where it belongs; frame 60: marker 4 filled 40 mm off (its links 3–4 and 4–5 are off).
    s[50 * n + 4] = 2;
    s[60 * n + 4] = 2; p[(60 * n + 4) * 3 + 2] += 40;
    // Frame 70: marker 1 measured but off: no warning, a measured sample is what it is.
    p[(70 * n + 1) * 3 + 2] += 40;
    window.gapfill.showLoaded(r);
    const at = (f) => { window.gapfill.setFrame(f); const i = window.gapfill.views.viewer.info(); return [i.bones, i.warnings, window.gapfill.views.viewer.stats.warned.slice()]; };
    return { 50: at(50), 60: at(60), 70: at(70) };
  })()`);
  assert.deepEqual(warnings[50], [8, 0, []]);
  assert.deepEqual(warnings[60], [8, 2, [2, 3]]);
  assert.deepEqual(warnings[70], [8, 0, []]);
  await page.evaluate(() => window.gapfill.setFrame(60));
  await page.waitForTimeout(200);
  await screenshot(page, 'bones-warning');
  assert.deepEqual(errors, []);
  await context.close();
});

// `r` (rigidTrialWithLinks()) with marker 4 missing in frames 80–119, and the 'filled' reply of a linear fill of
// it whose gap carries σ (1 mm at the ends growing to 6 mm in the middle).
function filledWithSigma(r) {
  const n = 9, first = 80, last = 119;
  const truth = r.points.slice();
  for (let f = first; f <= last; f++) { r.states[f * n + 4] = 1; for (let a = 0; a < 3; a++) r.points[(f * n + 4) * 3 + a] = NaN; }
  r.gaps = [{ marker: 4, label: 'S1M1', first, last }];
  const points = truth, states = r.states.slice();
  const sigmaMm = new Float32Array(last - first + 1);
  for (let f = first; f <= last; f++) {
    states[f * n + 4] = 2;
    const u = (f - first + 1) / (last - first + 2);
    for (let a = 0; a < 3; a++) points[(f * n + 4) * 3 + a] = truth[((first - 1) * n + 4) * 3 + a] * (1 - u) + truth[((last + 1) * n + 4) * 3 + a] * u;
    sigmaMm[f - first] = 1 + 20 * u * (1 - u);
  }
  const filled = { type: 'filled', points, states, gaps: [],
    report: { method: 'linear', gaps: [{ marker: 4, label: 'S1M1', first, last, method: 'linear', status: 'filled', filledSamples: last - first + 1, reason: '',
      left: [], estimatedErrorMm: null, sigmaMm }], samplesMissing: 40, samplesFilled: 40, cancelled: false, seconds: 0.01, notes: [] } };
  return { loaded: r, filled };
}

test('a fill whose gaps carry σ: a ±2σ band in the plot, the gap coloured by its error with a legend, the figure in the report', async () => {
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  const st = await page.evaluate(`(() => {
    const { loaded, filled } = (${filledWithSigma.toString()})((${rigidTrialWithLinks.toString()})());
    window.gapfill.showLoaded(loaded);
    window.gapfill.showFilled(filled);
    window.gapfill.selectMarker(4);
    window.gapfill.setFrame(100);
    const v = window.gapfill.views;
    return { band: v.plot.stats.bandSamples, clipped: v.plot.stats.bandClipped, colours: v.timeline.filledColours(), legend: !document.getElementById('error-legend').hidden,
      legendText: document.getElementById('error-legend').textContent,
      cells: [...document.querySelectorAll('#report tbody td')].map((td) => td.textContent) };
  })()`);
  assert.equal(st.band, 40, 'every filled sample of the gap has its band');
  assert.equal(st.clipped, 0, 'a band narrower than the motion is drawn whole');
  // RMS of σ = 1 + 20 u (1 − u) over the gap: 4.6 mm, in the 2–5 mm bin.
  assert.deepEqual(st.colours, [{ marker: 4, first: 80, last: 119, colour: '#91cf60' }]);
  assert.ok(st.legend, 'the legend is shown');
  assert.match(st.legendText, /^estimated error:≤ 2 mm≤ 5 mm≤ 10 mm≤ 20 mm> 20 mm$/);
  assert.equal(st.cells[4], '±4.6');
  await page.waitForTimeout(200);
  await screenshot(page, 'filled-band');
  // Undo-like: a trial loaded again has no band and no colours.
  await page.evaluate(`window.gapfill.showLoaded((${rigidTrialWithLinks.toString()})())`);
  assert.equal(await page.evaluate(() => window.gapfill.views.plot.stats.bandSamples), 0);
  assert.equal(await page.evaluate(() => document.getElementById('error-legend').hidden), true);
  assert.deepEqual(errors, []);
  await context.close();
});

test('a band far wider than the motion is cut at the panel edge: the curves keep their scale', async () => {
  // The rolling trial's natural gaps give gomes2021 samples a σ of 17.9 m over a motion of a few hundred mm; a
  // range stretched to ±2σ would draw every curve as a flat line.
  const { page, context, errors } = await openPage(env.browser, `${env.server.url}index.html`);
  const st = await page.evaluate(`(() => {
    const { loaded, filled } = (${filledWithSigma.toString()})((${rigidTrialWithLinks.toString()})());
    const sigma = filled.report.gaps[0].sigmaMm;
    for (let k = 15; k < 25; k++) sigma[k] = 1.79e4;
    window.gapfill.showLoaded(loaded);
    window.gapfill.showFilled(filled);
    window.gapfill.selectMarker(4);
    window.gapfill.setFrame(100);
    const n = 9, points = filled.points, spans = [];
    for (let a = 0; a < 3; a++) {
      let lo = Infinity, hi = -Infinity;
      for (let f = 0; f < points.length / (3 * n); f++) { const v = points[(f * n + 4) * 3 + a]; if (v < lo) lo = v; if (v > hi) hi = v; }
      spans.push([lo, hi]);
    }
    const v = window.gapfill.views;
    return { band: v.plot.stats.bandSamples, clipped: v.plot.stats.bandClipped, ranges: v.plot.stats.axisRanges, spans };
  })()`);
  // The marker's largest motion on any axis: how far beyond its samples a panel may reach for the band.
  const reach = Math.max(...st.spans.map(([lo, hi]) => hi - lo));
  assert.ok(reach > 10, `the marker moves (${reach})`);
  for (let a = 0; a < 3; a++) {
    const [lo, hi] = st.spans[a];
    assert.ok(st.ranges[a][0] >= lo - reach - 1e-6 && st.ranges[a][1] <= hi + reach + 1e-6,
      `axis ${a}: the panel shows ${st.ranges[a]}, within ${reach} of the samples' ${lo}..${hi}`);
    assert.ok(st.ranges[a][0] <= lo && st.ranges[a][1] >= hi, `axis ${a}: every sample is inside the panel`);
  }
  assert.equal(st.band, 40, 'every filled sample of the gap still has its band');
  assert.equal(st.clipped, 10, 'the ten frames whose 2σ exceeds the panel are the ones cut');
  await page.waitForTimeout(200);
  await screenshot(page, 'filled-band-clipped');
  assert.deepEqual(errors, []);
  await context.close();
});

test('a real gomes2021 fill of the demo draws the ±2σ band where the engine reports σ', { skip: noEngine }, async (t) => {
  const opened = await openDemo(t, env.browser, `${env.server.url}index.html`);
  if (!opened) return;
  const { page, context, errors } = opened;
  await page.click('#fill-button');
  await page.waitForFunction(() => window.gapfill.state.filled, null, { timeout: 300000 });
  await idle(page);
  const withSigma = await page.evaluate(() => {
    const g = window.gapfill.state.report.gaps.find((x) => x.sigmaMm && [...x.sigmaMm].some(Number.isFinite));
    if (!g) return null;
    window.gapfill.selectMarker(g.marker);
    window.gapfill.views.plot.setRange([g.first, g.last]);
    window.gapfill.setFrame(Math.floor((g.first + g.last) / 2));
    return { marker: g.marker, finite: [...g.sigmaMm].filter(Number.isFinite).length, band: window.gapfill.views.plot.stats.bandSamples };
  });
  await page.waitForTimeout(200);
  await screenshot(page, 'demo-filled');
  if (!withSigma) {
    t.skip('no gap of this gomes2021 fill carries σ (the engine does not report it yet): band assertion skipped');
  } else {
    assert.ok(withSigma.band >= withSigma.finite, `band over ${withSigma.band} samples, σ given for ${withSigma.finite}`);
    await screenshot(page, 'demo-filled-band');
  }
  assert.deepEqual(errors, []);
  await context.close();
});
