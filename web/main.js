// Wiring of the page: the views, the engine (engine.js), playback (playback.js), the file list and batch
// (files.js), fill / undo / validate and downloads, each a few lines that connect a control to a module.
// All state a test or a person may want to inspect is in window.gapfill.state (plain data, no DOM).
import { Engine, CancelledError } from './engine.js';
import { Messages } from './messages.js';
import { createViewer, UNIT_TO_M } from './viewer.js';
import { createTimeline, ERROR_BINS } from './timeline.js';
import { createPlot } from './plot.js';
import { installFileInput } from './drop.js';
import { saveBytes, zipFiles } from './download.js';
import { renderFileList, fillAll, batchSummary } from './files.js';
import { createPlayback } from './playback.js';
import { renderReport, gapErrorMm, leftByReason, renderEvaluation, renderOptions, readOptions } from './panels.js';
import { createLesson, sampleToExplain } from './lesson/lesson.js';

const $ = (id) => document.getElementById(id);
const css = getComputedStyle(document.documentElement);
const colours = Object.fromEntries(['measured', 'filled', 'missing', 'selected', 'bone', 'warning'].map((k) => [k, css.getPropertyValue(`--${k}`).trim()]));
const config = readConfig();

const state = {
  engine: 'starting',        // 'starting' | 'ready' | 'unavailable'
  ready: null,               // the engine's 'ready' reply (methods, options, version)
  webgl: false,
  files: [],                 // [{name, size, status, error, result: {name, format, bytes}}]
  current: -1,               // index into files of the trial shown
  source: null,              // 'engine' | 'test hook'
  summary: null, frames: 0, markers: 0, labels: [],
  gaps: [],                  // still-missing gaps [{marker, first, last}] as the engine reported them
  loadedGapCount: 0,
  filled: false,
  report: null,
  evaluation: null,
  body: null,                // what core found of the body: {bones (the number of links), components, unlinked, upAxis}
  frame: 0, playing: false, speed: 1, upAxis: 'z', selected: -1, trail: false, bones: true,
  busy: null,                // null | 'load' | 'fill' | 'evaluate' | 'export' | 'batch'
  progress: { fraction: 0, stage: '' },
  downloads: [],             // [{name, size, format}]
  messages: null,            // = messages.log
  longTasks: [],             // [{start, duration}] from the PerformanceObserver
  playback: { frames: 0, totalMs: 0, maxMs: 0 },
  restarts: 0,
};
let points = null, states = null;   // Float32Array(frames*markers*3), Uint8Array(frames*markers)
let trialBody = null;               // the 'loaded' reply's body (bones.h): links, up axis, capture volume

const messages = new Messages($('messages'));
state.messages = messages.log;

if ('PerformanceObserver' in window) {
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) state.longTasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  } catch { /* long-task timing not supported: nothing to record */ }
}

// --- views ---------------------------------------------------------------------------------------------------
const viewer = createViewer($('viewer'), colours);
state.webgl = viewer.ok;
if (!viewer.ok) {
  $('viewer').replaceChildren(Object.assign(document.createElement('div'), { className: 'placeholder', textContent: '3D view unavailable (no WebGL).' }));
  messages.warning('The 3D view is not available:', 'this browser could not start WebGL.',
    'Everything else works: the gap overview, the plot, filling and downloads. Enable hardware acceleration or try another browser for the 3D view.');
} else {
  viewer.onPick = (m) => selectMarker(m, { reveal: true });
}
const timeline = createTimeline($('timeline'), colours);
timeline.onPick = (m, f, gap) => {
  selectMarker(m);
  setFrame(f);
  plot.setRange(gap);
};
const plot = createPlot($('plot'), colours);

// --- playback (playback.js) -----------------------------------------------------------------------------------
const playback = createPlayback({
  state,
  elements: { play: $('play'), back: $('step-back'), forward: $('step-forward'), scrub: $('scrub'), speed: $('speed'), readout: $('frame-readout') },
  onFrame(frame) {
    if (viewer.ok) viewer.setFrame(frame);
    timeline.setFrame(frame);
    plot.setFrame(frame);
  },
});
const { setFrame, play, stop } = playback;

// --- engine ----------------------------------------------------------------------------------------------------
const bridge = new Engine(createEngineWorker, {
  onRestart(ready, loaded) {
    state.restarts = bridge.restarts;
    if (loaded && state.source === 'engine') applyLoaded(loaded, { keepView: true });
  },
  onRestartFailed(e) {
    state.engine = 'unavailable';
    messages.error('The fill engine could not be restarted:', e.message || String(e), 'Reload the page to start it again; your files are not changed.');
    refreshButtons();
  },
});

function createEngineWorker() {
  const embedded = document.getElementById('gapfill-worker');
  if (embedded) {
    // Offline single file: the engine's self-contained classic worker script (WebAssembly inlined) travels inside
    // the page, base64-encoded, and starts from a Blob URL (file:// allows no other way).
    const src = new TextDecoder().decode(base64ToBytes(embedded.textContent));
    return new Worker(URL.createObjectURL(new Blob([src], { type: 'text/javascript' })), { name: 'gapfill engine' });
  }
  if (config.offline) throw new Error('this offline file was built without the fill engine (build the wasm preset, then tools/build-web)');
  // Served site: worker.js lies beside this page (tools/build-web copies wasm/worker.js and the module there).
  return new Worker(new URL('./worker.js', document.baseURI), { type: 'module', name: 'gapfill engine' });
}

bridge.start().then((ready) => {
  state.engine = 'ready';
  state.ready = ready;
  setupMethods(ready);
  setupDownloads(ready);
  $('version-line').textContent = `gapfill ${ready.version || ''} · method of Gomes, Guimarães & Silva (2021)`;
  refreshButtons();
}).catch((e) => {
  state.engine = 'unavailable';
  messages.error('The fill engine could not start:', e.message || String(e),
    'The page was built without its WebAssembly module, or this browser blocks it. Run tools/build-web after building the wasm preset.');
  refreshButtons();
});

// --- files -----------------------------------------------------------------------------------------------------
installFileInput({ overlay: $('drop-overlay'), input: $('file-input'), onFiles: addFiles });

async function addFiles(fileList) {
  const start = state.files.length;
  for (const f of fileList) state.files.push({ name: f.name, size: f.size, file: f, status: 'not loaded', error: null, result: null });
  renderFiles();
  await openFile(start);
}

async function openFile(index) {
  const entry = state.files[index];
  if (!entry || state.busy) return;
  if (state.engine !== 'ready') {
    messages.error(`Cannot open ${entry.name}:`, 'the fill engine is not running.', 'Reload the page; if it persists, rebuild the site with tools/build-web.');
    return;
  }
  stop();
  state.busy = 'load';
  refreshButtons();
  try {
    const bytes = await entry.file.arrayBuffer();
    const reply = await bridge.load(entry.name, bytes);
    entry.status = entry.result ? 'filled' : 'loaded';
    entry.error = null;
    state.current = index;
    state.source = 'engine';
    applyLoaded(reply);
    for (const n of reply.summary.notes || []) messages.info(`${entry.name}:`, n);
  } catch (e) {
    entry.status = 'error';
    entry.error = e.message || String(e);
    if (!(e instanceof CancelledError)) messages.fromError('Could not read', entry.name, e);
  } finally {
    state.busy = null;
    renderFiles();
    refreshButtons();
  }
}

function renderFiles() {
  renderFileList($('file-list'), state.files, state.current, (i) => { if (i !== state.current) openFile(i); });
}

// Shows a 'loaded' (or 'filled') reply: the arrays, the summary, the gap overview.
function applyLoaded(reply, { keepView = false } = {}) {
  const s = reply.summary;
  points = reply.points;
  states = reply.states;
  state.summary = s;
  state.frames = s.frames;
  state.markers = s.markers.length;
  state.labels = s.markers;
  state.gaps = reply.gaps || [];
  state.loadedGapCount = state.gaps.length;
  state.filled = false;
  state.report = null;
  renderReport($('report'), null);
  showUncertainty(null);
  if (!keepView || state.frame >= s.frames) state.frame = 0;
  $('scrub').max = String(Math.max(0, s.frames - 1));
  const body = reply.body || null;
  if (!keepView || body) {
    trialBody = body;
    state.body = body && { bones: body.bones.length / 2, components: body.components, unlinked: body.unlinked, upAxis: body.upAxis };
  }
  if (!keepView) {
    state.upAxis = body ? body.upAxis : 'z';
    $('up-axis').value = state.upAxis;
    state.selected = pickFirstGapMarker();
  }
  timeline.setData({ labels: s.markers, frames: s.frames, markers: state.markers, states, firstFrame: s.firstFrame || 0 });
  plot.setData({ points, states, frames: s.frames, markers: state.markers, rate: s.rate, firstFrame: s.firstFrame || 0, units: s.units });
  if (viewer.ok) {
    if (keepView) viewer.setData(points, states);
    else { viewer.setUpAxis(state.upAxis); viewer.setTrial({ points, states, frames: s.frames, markers: state.markers, units: s.units, body }); }
  }
  selectMarker(state.selected, { reveal: true });
  setFrame(state.frame);
  renderSummary();
  refreshButtons();
}

function applyFilled(reply) {
  points = reply.points;
  states = reply.states;
  state.gaps = reply.gaps || [];
  state.filled = true;
  state.report = reply.report;
  timeline.setData({ labels: state.labels, frames: state.frames, markers: state.markers, states, firstFrame: state.summary.firstFrame || 0 });
  plot.setData({ points, states, frames: state.frames, markers: state.markers, rate: state.summary.rate, firstFrame: state.summary.firstFrame || 0, units: state.summary.units });
  if (viewer.ok) viewer.setData(points, states);
  timeline.setSelected(state.selected);
  showUncertainty(reply.report);
  renderReport($('report'), reply.report, state.labels, state.summary);
  renderSummary();
  refreshButtons();
}

// Each filled gap's estimated error: a ±2σ band in the plot (per frame, when the method gives σ), the gap's colour
// in the overview (gapErrorMm) with its legend.
function showUncertainty(report) {
  const gaps = (report && report.gaps) || [];
  plot.setUncertainty(gaps.filter((g) => g.sigmaMm).map((g) => ({ marker: g.marker, first: g.first, sigmaMm: g.sigmaMm })),
    1000 * (UNIT_TO_M[state.summary ? state.summary.units : 'mm'] ?? 0.001));
  const errors = gaps.map((g) => ({ marker: g.marker, first: g.first, last: g.last, errorMm: gapErrorMm(g) })).filter((g) => Number.isFinite(g.errorMm));
  timeline.setErrors(errors);
  const legend = $('error-legend');
  legend.hidden = !errors.length;
  legend.replaceChildren('estimated error:', ...ERROR_BINS.map((b, k) => {
    const bin = Object.assign(document.createElement('span'), { className: 'bin', textContent: k < ERROR_BINS.length - 1 ? `≤ ${b.upToMm} mm` : `> ${ERROR_BINS[k - 1].upToMm} mm` });
    bin.style.setProperty('--bin', b.colour);
    return bin;
  }));
}

function pickFirstGapMarker() {
  if (!state.gaps.length) return state.markers ? 0 : -1;
  const count = new Map();
  for (const g of state.gaps) count.set(g.marker, (count.get(g.marker) || 0) + (g.last - g.first + 1));
  return [...count.entries()].sort((a, b) => b[1] - a[1] || a[0] - b[0])[0][0];
}

function renderSummary() {
  const s = state.summary;
  if (!s) return;
  const missing = state.gaps.reduce((n, g) => n + g.last - g.first + 1, 0);
  const pct = (100 * missing) / Math.max(1, s.frames * state.markers);
  const fmt = [s.format, s.variant].filter(Boolean).join(', ');
  $('trial-summary').textContent = `${s.name} · ${fmt} · ${state.markers} markers · ${s.frames} frames @ ${s.rate} Hz · ${s.units} · `
    + `${state.gaps.length} gaps (${pct.toFixed(pct > 0 && pct < 0.1 ? 2 : 1)} % missing)${state.filled ? ' after fill' : ''}`;
  $('gap-summary').textContent = `${state.gaps.length} gaps in ${new Set(state.gaps.map((g) => g.marker)).size} of ${state.markers} markers`;
}

function selectMarker(m, { reveal = false } = {}) {
  state.selected = m;
  timeline.setSelected(m);
  if (reveal) timeline.reveal(m);
  plot.setMarker(m);
  if (viewer.ok) viewer.setSelected(m);
  $('plot-title').textContent = m >= 0 && state.labels[m] ? `Trajectory of ${state.labels[m]}` : 'Trajectory';
}

$('up-axis').addEventListener('change', (e) => { state.upAxis = e.target.value; if (viewer.ok) viewer.setUpAxis(state.upAxis); });
$('follow-toggle').addEventListener('change', (e) => { if (viewer.ok) viewer.setFollow(e.target.checked); });
$('trail-toggle').addEventListener('change', (e) => { state.trail = e.target.checked; if (viewer.ok) viewer.setTrail(state.trail); });
$('bones-toggle').addEventListener('change', (e) => { state.bones = e.target.checked; if (viewer.ok) viewer.setBones(state.bones); });
$('reset-view').addEventListener('click', () => { if (viewer.ok) viewer.resetView(); });
$('gap-sort').addEventListener('change', (e) => timeline.setSort(e.target.value));
$('plot-whole').addEventListener('click', () => plot.setRange(null));

// --- fill ------------------------------------------------------------------------------------------------------
function setupMethods(ready) {
  const sel = $('method');
  sel.replaceChildren(...(ready.methods || []).map((m) => Object.assign(document.createElement('option'), { value: m.name, textContent: m.name })));
  const def = (ready.options || []).find((o) => o.name === 'method');
  const names = (ready.methods || []).map((m) => m.name);
  if (def && names.includes(def.default)) sel.value = def.default;
  else if (names.includes('gomes2021')) sel.value = 'gomes2021';
  const update = () => {
    const m = (ready.methods || []).find((x) => x.name === sel.value);
    const d = m ? String(m.description || '').replace(/\s+$/, '') : '';
    $('method-description').textContent = m ? `${d}${/[.!?]$/.test(d) || !d ? '' : '.'}${m.fillsEdges ? '' : ' Leaves gaps at the start or end of the trial.'}` : '';
    renderOptions($('options'), ready.options || [], sel.value);
  };
  sel.addEventListener('change', update);
  update();
  const checks = $('eval-methods');
  // Every method can be validated; 'auto' (which itself tries several) is off by default because it is slow.
  checks.replaceChildren(...(ready.methods || []).map((m) => {
    const l = document.createElement('label');
    const c = Object.assign(document.createElement('input'), { type: 'checkbox', value: m.name, checked: m.name !== 'auto' });
    l.append(c, ` ${m.name}`);
    return l;
  }));
}

function fillOptions() {
  return { method: $('method').value, ...readOptions($('options'), state.ready ? state.ready.options || [] : [], $('method').value) };
}

function showProgress(on) {
  $('progress').hidden = !on;
  if (on) setProgress(0, 'starting');
}
function setProgress(fraction, stage) {
  state.progress = { fraction, stage };
  $('progress-fill').style.width = `${Math.round(100 * Math.max(0, Math.min(1, fraction)))}%`;
  $('progress-stage').textContent = `${stage || ''} ${Math.round(100 * fraction)} %`;
}

async function runFill() {
  if (state.busy || state.source !== 'engine') return;
  stop();
  state.busy = 'fill';
  refreshButtons();
  showProgress(true);
  const name = state.summary.name;
  try {
    const reply = await bridge.fill(fillOptions(), setProgress);
    applyFilled(reply);
    const entry = state.files[state.current];
    const r = reply.report;
    if (entry) entry.status = r.samplesFilled === r.samplesMissing ? 'filled' : 'partly filled';
    const left = leftByReason(r);
    const why = left.length ? ` ${r.samplesMissing - r.samplesFilled} left missing, most because ${left[0].reason}.` : '';
    messages.info(`Filled ${name}:`, `${r.samplesFilled} of ${r.samplesMissing} missing samples in ${r.seconds.toFixed(2)} s.${why}`);
  } catch (e) {
    if (e instanceof CancelledError) messages.info('Fill cancelled.', 'The trial is as it was loaded.');
    else offerRetry(messages.fromError('Could not fill', name, e), e);
  } finally {
    state.busy = null;
    showProgress(false);
    renderFiles();
    refreshButtons();
  }
}

// After the engine died and was restarted (the trial as loaded is kept), the message gets a Retry button.
function offerRetry(messageId, error) {
  if (!error || !error.restarted) return;
  const text = $('messages').querySelector(`[data-id="${messageId}"] .text`);
  if (!text) return;
  const retry = Object.assign(document.createElement('button'), { type: 'button', className: 'retry', textContent: 'Retry the fill' });
  retry.addEventListener('click', () => { text.closest('.message').remove(); runFill(); });
  text.append(retry);
}

async function runUndo() {
  if (state.busy || !state.filled) return;
  state.busy = 'undo';
  try {
    applyLoaded(await bridge.undo(), { keepView: true });
  } catch (e) {
    messages.fromError('Could not undo the fill of', state.summary.name, e);
  } finally {
    state.busy = null;
    refreshButtons();
  }
}

$('fill-button').addEventListener('click', runFill);
$('undo-button').addEventListener('click', runUndo);
$('cancel-button').addEventListener('click', () => { bridge.cancel(); });

// --- downloads -------------------------------------------------------------------------------------------------
// One button per export format of the engine (core's formats.h), so a format added there appears here as is.
function setupDownloads(ready) {
  $('download-buttons').replaceChildren(...(ready.formats || []).map((f) => {
    const b = Object.assign(document.createElement('button'), { type: 'button', id: `download-${f.name}`, textContent: f.label, disabled: true });
    b.addEventListener('click', () => download(f.name));
    return b;
  }));
}

async function exportCurrent(format) {
  const reply = await bridge.exportAs(format);
  return { name: reply.suggestedName, bytes: reply.bytes, format, writtenFormat: reply.writtenFormat };
}

async function download(format) {
  if (state.busy || state.source !== 'engine') return;
  state.busy = 'export';
  refreshButtons();
  try {
    const out = await exportCurrent(format);
    saveBytes(out.bytes, out.name);
    state.downloads.push({ name: out.name, size: out.bytes.byteLength, format, writtenFormat: out.writtenFormat });
  } catch (e) {
    messages.fromError(`Could not write ${format.toUpperCase()} for`, state.summary.name, e, { writing: true });
  } finally {
    state.busy = null;
    refreshButtons();
  }
}

// Batch (files.js): the file on screen goes last, so the engine still holds its fill afterwards and the views show
// it filled, as the file list says.
async function batchFill() {
  if (state.busy || state.engine !== 'ready' || !state.files.length) return;
  stop();
  state.busy = 'batch';
  refreshButtons();
  showProgress(true);
  const shown = state.current;
  let outcome = null;
  try {
    outcome = await fillAll({
      engine: bridge, files: state.files, shown, options: fillOptions(), messages,
      onProgress: setProgress, onFile: renderFiles,
    });
    messages.info('Batch finished:', batchSummary(outcome));
  } catch (e) {
    if (!(e instanceof CancelledError)) throw e;
    messages.info('Batch cancelled.', `${e.done ?? 0} files were filled before.`);
  } finally {
    state.busy = null;
    showProgress(false);
    renderFiles();
    refreshButtons();
    if (outcome && outcome.shown) {
      applyLoaded(outcome.shown.loaded, { keepView: true });
      applyFilled(outcome.shown.filled);
    } else if (shown >= 0) {
      // The engine holds another file: load the one on screen again.
      state.current = -1;
      await openFile(shown);
    }
  }
}
$('batch-fill').addEventListener('click', batchFill);
$('download-zip').addEventListener('click', () => {
  const entries = state.files.filter((f) => f.result).map((f) => f.result);
  if (!entries.length) return;
  const zip = zipFiles(entries);
  saveBytes(zip, 'gapfill-results.zip', 'application/zip');
  state.downloads.push({ name: 'gapfill-results.zip', size: zip.byteLength, format: 'zip' });
});

// --- validate --------------------------------------------------------------------------------------------------
function evaluationSpec() {
  const list = (id) => $(id).value.split(/[\s,;]+/).filter(Boolean).map(Number).filter((n) => Number.isFinite(n) && n > 0);
  return {
    lengths: list('eval-lengths'),
    markers: list('eval-markers'),
    where: $('eval-where').value,
    combos: Number($('eval-combos').value) || 1,
    seed: Number($('eval-seed').value) || 0,
    methods: [...$('eval-methods').querySelectorAll('input:checked')].map((c) => c.value),
  };
}

async function runEvaluate() {
  if (state.busy || state.source !== 'engine') return;
  const spec = evaluationSpec();
  if (!spec.lengths.length || !spec.markers.length || !spec.methods.length) {
    messages.error('Cannot validate:', 'give at least one gap length, one number of missing markers and one method.', '');
    return;
  }
  stop();
  state.busy = 'evaluate';
  refreshButtons();
  showProgress(true);
  try {
    const reply = await bridge.evaluate(spec, setProgress);
    state.evaluation = { spec, rows: reply.rows, summary: reply.summary, notes: reply.notes || [] };
    renderEvaluation($('evaluation'), state.evaluation);
  } catch (e) {
    if (e instanceof CancelledError) messages.info('Validation cancelled.');
    else messages.fromError('Could not validate on', state.summary.name, e);
  } finally {
    state.busy = null;
    showProgress(false);
    refreshButtons();
  }
}
$('evaluate-button').addEventListener('click', runEvaluate);

// --- demo ------------------------------------------------------------------------------------------------------
// The demo trial's bytes: inlined in the offline file, fetched beside the served page; null when not built.
async function demoFile() {
  const embedded = document.getElementById('gapfill-demo');
  if (embedded) return { name: config.demoName || 'demo-walker.c3d', bytes: base64ToBytes(embedded.textContent) };
  if (!config.demo) return null;
  try {
    const r = await fetch(config.demo);
    return r.ok ? { name: config.demoName || 'demo-walker.c3d', bytes: new Uint8Array(await r.arrayBuffer()) } : null;
  } catch { return null; }
}
$('demo-button').addEventListener('click', async () => {
  const demo = await demoFile();
  if (!demo) {
    messages.warning('The demo trial is not built.', 'tools/build-web makes it with gapfill-synth when that tool is built.', '');
    return;
  }
  addFiles([new File([demo.bytes], demo.name)]);
});
if (!config.demo && !document.getElementById('gapfill-demo')) $('demo-button').title = 'The demo trial is not built in this copy of the page.';

// --- lesson (web/lesson/): why the filler put a sample where it did, with its own engine worker -------------
const lesson = createLesson({ createWorker: createEngineWorker, demo: demoFile });
$('lesson-button').addEventListener('click', () => { stop(); lesson.openDemo(); });
$('explain-button').addEventListener('click', () => {
  const sample = sampleToExplain(states, state.frames, state.markers, state.selected, state.frame);
  if (!sample || !bridge.lastLoad) {
    messages.info('Nothing to explain here:', 'select a marker with a gap (in the gap overview or the 3D view) first.');
    return;
  }
  stop();
  lesson.openTrial({ name: state.summary.name, bytes: bridge.lastLoad.bytes, ...sample, options: fillOptions() });
});
if (location.hash === '#lesson') lesson.openDemo();

// --- buttons ---------------------------------------------------------------------------------------------------
function refreshButtons() {
  const engine = state.engine === 'ready' && state.source === 'engine';
  const idle = !state.busy;
  $('fill-button').disabled = !(engine && idle && state.gaps.length);
  $('undo-button').disabled = !(engine && idle && state.filled);
  for (const b of $('download-buttons').querySelectorAll('button')) b.disabled = !(engine && idle);
  const canEvaluate = !state.ready || state.ready.hasEvaluation !== false;
  $('evaluate-button').disabled = !(engine && idle && canEvaluate);
  $('evaluate-button').title = canEvaluate ? '' : 'This build of the engine has no knock-out evaluation yet.';
  $('batch-fill').disabled = !(state.engine === 'ready' && idle && state.files.length > 0);
  $('download-zip').disabled = !(idle && state.files.some((f) => f.result));
  $('cancel-button').disabled = !['fill', 'evaluate', 'batch'].includes(state.busy);
  $('explain-button').disabled = !(engine && idle && state.loadedGapCount > 0);
}
refreshButtons();

// --- helpers ---------------------------------------------------------------------------------------------------
function readConfig() {
  const el = document.getElementById('gapfill-config');
  try { return el ? JSON.parse(el.textContent) : {}; } catch { return {}; }
}

function base64ToBytes(b64) {
  const bin = atob(b64.replace(/\s+/g, ''));
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

// Served over http(s), a cache-first service worker keeps the site usable offline (not possible from file://).
if (config.serviceWorker && 'serviceWorker' in navigator && /^https?:$/.test(location.protocol)) {
  navigator.serviceWorker.register(config.serviceWorker).catch((e) => {
    messages.warning('Offline use is not available:', `the service worker could not be installed (${e.message}).`, 'The page still works while the server runs.');
  });
}

// The page's public surface for tests and the curious: state is plain data; showLoaded displays a 'loaded' reply
// and showFilled a 'filled' reply after it without the engine (the views only: fill, export and validate need the
// engine and stay disabled); body is the trial's links as core sent them.
window.gapfill = {
  state,
  bridge,
  views: { viewer, timeline, plot },
  get points() { return points; },
  get states() { return states; },
  get body() { return trialBody; },
  showLoaded(reply) { stop(); state.source = 'test hook'; applyLoaded(reply); },
  showFilled(reply) { stop(); applyFilled(reply); },
  selectMarker, setFrame, play, stop,
  fillOptions,
  fill: runFill, undo: runUndo, download, evaluate: runEvaluate, cancel: () => bridge.cancel(),
};
