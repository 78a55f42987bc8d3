// The lesson view of issue 7: why the filler puts a missing marker where it does, in six steps, for one missing
// sample of a trial. It runs its own engine worker (so the main view's trial and fill are never touched), loads
// the trial into it and asks the worker's `explain` request (/work/explain-protocol.md, wasm/protocol.js) for
// everything the filler used at that sample; toggling principles asks again with `principles` (re-solved live in
// the worker). On the demo trial it first knocks out a stretch of one marker (`knockout`), fills (`fill`) and
// measures (`metrics`), so the truth and the error are known.
//
// window.gapfillLesson.state() gives the lesson's state as plain data (step, what each step shows and how many,
// the estimate, the error shown) for tests and the curious.
import { WorkerBridge } from '../bridge.js';
import { guessUpAxis, UNIT_TO_M } from '../viewer.js';
import { createLessonScene } from './scene.js';
import { lineChart, normalCurves, barChart, principle1 } from './charts.js';
import { STEP_TITLES, STEP_SHORT, stepText } from './steps.js';

const PALETTE = ['#4cc9f0', '#f72585', '#b5e48c', '#ffd166', '#c77dff', '#06d6a0', '#ff8c42', '#8ecae6', '#e9c46a', '#a8dadc'];
const C = { estimate: '#ff8c1a', truth: '#2ecc71', ukf: '#22d3ee', path: '#f5f7fa', resolved: '#ff4fd8', donor: '#ffd23f',
  predicted: '#b388ff', forward: '#4e9cff', backward: '#ff5a5a', markers: '#8796a8' };
// The knock-out of the guided lesson: one marker loses two stretches of 60 frames (0.5 s at 120 Hz, the paper's
// shortest gap, §4.2); the lesson explains the middle of the first one.
export const DEMO_KNOCKOUT = { length: 60, markers: 1, where: 'middle', seed: 7 };
const SUBSETS = ['123', '12', '13', '23', '1', '2', '3'];

const el = (tag, props = {}, ...kids) => {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...kids.filter((k) => k !== null && k !== undefined && k !== false));
  return e;
};
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const norm = (a) => Math.hypot(a[0], a[1], a[2]);
const dist = (a, b) => norm(sub(a, b));
const mix = (a, b, w) => [a[0] * (1 - w) + b[0] * w, a[1] * (1 - w) + b[1] * w, a[2] * (1 - w) + b[2] * w];
// A fresh ArrayBuffer copy of bytes (the bridge transfers what it sends).
const bufferOf = (b) => (b instanceof ArrayBuffer ? b.slice(0) : b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength));
// The point `length` from a towards b.
const towards = (a, b, length) => { const v = sub(b, a), n = norm(v) || 1; return a.map((x, k) => x + (v[k] / n) * length); };
const principlesKey = (p) => `${p.p1 ? '1' : ''}${p.p2 ? '2' : ''}${p.p3 ? '3' : ''}`;

// The sample to explain for marker `m` near `frame`: that frame when the marker is missing or filled there
// (states: 0 measured, 1 missing, 2 filled), else the middle of its nearest gap, else null.
export function sampleToExplain(states, frames, markers, m, frame) {
  if (!states || m < 0 || m >= markers) return null;
  const off = (f) => states[f * markers + m] !== 0;
  if (frame >= 0 && frame < frames && off(frame)) return { marker: m, frame };
  let best = null;
  for (let f = 0; f < frames; f++) {
    if (!off(f)) continue;
    let g = f;
    while (g + 1 < frames && off(g + 1)) g++;
    const mid = Math.floor((f + g) / 2);
    if (!best || Math.abs(mid - frame) < Math.abs(best - frame)) best = mid;
    f = g;
  }
  return best === null ? null : { marker: m, frame: best };
}

export function createLesson({ createWorker, demo, host = document.body, standalone = false, onClose = null }) {
  // --- DOM ------------------------------------------------------------------------------------------------------
  const root = el('div', { className: `lesson${standalone ? ' standalone' : ''}`, hidden: true });
  root.setAttribute('role', standalone ? 'main' : 'dialog');
  root.setAttribute('aria-label', 'Lesson: how the gap filler decides');
  const title = el('div', { className: 'lesson-title', textContent: 'How the gap filler decides' });
  const sampleLine = el('div', { className: 'lesson-sample muted' });
  const direction = el('select', { className: 'lesson-direction', title: 'Which pass to show in steps 2 to 5' },
    el('option', { value: 'forward', textContent: 'forward pass' }), el('option', { value: 'backward', textContent: 'backward pass' }));
  const frameInput = el('input', { type: 'range', className: 'lesson-frame', min: '0', max: '0', step: '1', title: 'Frame inside the gap' });
  const frameText = el('span', { className: 'lesson-frame-text' });
  const demoButton = el('button', { type: 'button', textContent: 'Demo trial', title: 'Start the lesson on the demo trial (a stretch knocked out, so the truth is known)' });
  const closeButton = el('button', { type: 'button', className: 'lesson-close', textContent: standalone ? 'Open the full tool' : 'Close lesson' });
  const top = el('header', { className: 'lesson-top' }, title, sampleLine,
    el('label', {}, 'Frame ', frameInput, frameText), direction, standalone ? null : demoButton, closeButton);
  const viewBox = el('div', { className: 'lesson-view' });
  const viewButton = el('button', { type: 'button', className: 'small lesson-zoom' });
  const closeUp = {};        // step → true/false when the user chose; else the step's default
  const legend = el('div', { className: 'lesson-legend' });
  const status = el('div', { className: 'lesson-status', role: 'status' });
  const stepNav = el('nav', { className: 'lesson-steps' });
  const stepButtons = STEP_TITLES.map((t, k) => {
    const b = el('button', { type: 'button', textContent: `${k + 1}. ${STEP_SHORT[k]}`, title: t });
    b.dataset.step = String(k + 1);
    b.addEventListener('click', () => go(k + 1));
    stepNav.append(b);
    return b;
  });
  const textBox = el('div', { className: 'lesson-text' });
  const facts = el('dl', { className: 'lesson-facts' });
  const controls = el('div', { className: 'lesson-controls' });
  const toggles = {};
  for (const [p, name] of [['p1', 'Principle 1 (distances, Eq. 5)'], ['p2', 'Principle 2 (donor, Eq. 8)'], ['p3', 'Principle 3 (spheres, Eq. 9)']]) {
    const c = el('input', { type: 'checkbox', checked: true });
    c.dataset.principle = p;
    c.addEventListener('change', () => setPrinciple(p, c.checked));
    toggles[p] = c;
    controls.append(el('label', {}, c, ` ${name}`));
  }
  const chartBox = el('div', { className: 'lesson-charts' });
  const back = el('button', { type: 'button', textContent: '◀ Back' });
  const next = el('button', { type: 'button', className: 'primary', textContent: 'Next ▶' });
  back.addEventListener('click', () => go(state.step - 1));
  next.addEventListener('click', () => go(state.step + 1));
  const side = el('aside', { className: 'lesson-side' }, stepNav, textBox, facts, controls, chartBox,
    el('div', { className: 'lesson-nav' }, back, el('span', { className: 'spacer' }), next));
  root.append(top, el('div', { className: 'lesson-body' }, el('section', { className: 'lesson-stage' }, viewBox, viewButton, legend, status), side));
  host.append(root);

  let scene = null;
  const ensureScene = () => {
    if (!scene) {
      scene = createLessonScene(viewBox);
      if (!scene.ok) viewBox.append(el('div', { className: 'placeholder', textContent: '3D view unavailable (no WebGL); the steps and charts still work.' }));
    }
    return scene;
  };

  // --- state ----------------------------------------------------------------------------------------------------
  const state = {
    open: false, mode: null,            // 'demo' | 'trial'
    status: 'idle',                     // 'idle' | 'loading' | 'ready' | 'error'
    busy: false, error: null, message: '',
    step: 1, direction: 'forward', view: 'body',   // view: 'body' | 'close-up' (millimetres around the estimate)
    marker: -1, label: '', frame: -1, gap: null,
    principles: { p1: true, p2: true, p3: true },
    estimate: null, truth: null, errorMm: null, errorText: '',
    gapRmseMm: null, gapRmseText: '',   // the demo's metrics over everything knocked out
    resolved: null,                     // {key, forward, backward, combined, errorMm, errorText}
    elements: {},                       // what the current step shows: kind → count
    charts: {},                         // what the current step's charts drew
    text: { title: '', refs: '' },
    requests: 0,                        // explain requests answered
  };
  let bridge = null;
  let trial = null;          // {summary, points, states, frames, markers, labels, rate, units, upAxis, truthPoints}
  let reply = null;          // the last explain reply
  let options = { method: 'gomes2021' };
  let generation = 0;        // increments when a new sample or trial is opened; stale replies are dropped
  let newSample = true;      // the next reply is for another sample: show the pass with more weight there

  function setStatus(s, message = '') {
    state.status = s;
    state.message = message;
    status.textContent = message;
    status.className = `lesson-status ${s}`;
    status.hidden = !message;
  }

  async function engine() {
    if (bridge) return bridge;
    bridge = new WorkerBridge(createWorker);
    await bridge.start();
    return bridge;
  }

  function show() {
    root.hidden = false;
    state.open = true;
    ensureScene();
  }

  function close() {
    if (standalone) { location.href = 'index.html'; return; }
    root.hidden = true;
    state.open = false;
    generation++;
    if (bridge) { bridge.terminate(); bridge = null; }
    if (onClose) onClose();
  }
  closeButton.addEventListener('click', close);
  viewButton.addEventListener('click', () => { closeUp[state.step] = state.view !== 'close-up'; render(); });
  demoButton.addEventListener('click', () => openDemo());
  // While the lesson is open its keys are its own (captured before the main view's shortcuts see them): ←/→ step
  // through the lesson, Esc closes it; keys typed into its controls act there.
  window.addEventListener('keydown', (e) => {
    if (!state.open) return;
    e.stopPropagation();
    if (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT' || e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.key === 'ArrowRight') { e.preventDefault(); go(state.step + 1); }
    else if (e.key === 'ArrowLeft') { e.preventDefault(); go(state.step - 1); }
    else if (e.key === 'Escape' && !standalone) close();
  }, true);

  function takeTrial(loadedOrKnocked, summary, truthPoints) {
    const s = summary;
    const frames = s.frames, markers = s.markers.length;
    trial = {
      summary: s, points: loadedOrKnocked.points, states: loadedOrKnocked.states, frames, markers, labels: s.markers,
      rate: s.rate || 100, units: s.units, truthPoints,
      upAxis: guessUpAxis(truthPoints || loadedOrKnocked.points, frames, markers, 1000 * (UNIT_TO_M[s.units] ?? 0.001)),
    };
  }

  async function run(mode, work) {
    const gen = ++generation;
    show();
    state.mode = mode;
    state.busy = true;
    state.error = null;
    reply = null;
    state.estimate = state.truth = state.errorMm = state.resolved = null;
    state.errorText = state.gapRmseText = '';
    state.gapRmseMm = null;
    newSample = true;
    try {
      await work(gen);
    } catch (e) {
      if (gen !== generation) return;
      state.error = e.message || String(e);
      setStatus('error', `The lesson could not start: ${state.error}`);
    } finally {
      if (gen === generation) state.busy = false;
    }
  }

  // The guided lesson on the demo trial: knock out a stretch of one marker (the truth is then known), fill, measure,
  // explain the middle of the first knocked-out stretch.
  function openDemo({ step = 1 } = {}) {
    return run('demo', async (gen) => {
      setStatus('loading', 'Starting the engine and the demo trial…');
      const file = demo ? await demo() : null;
      if (!file) throw new Error('the demo trial is not built in this copy of the page (tools/build-web makes it with gapfill-synth)');
      const b = await engine();
      const loaded = await b.load(file.name, bufferOf(file.bytes));
      const knocked = await b.request({ type: 'knockout', spec: DEMO_KNOCKOUT });
      if (gen !== generation) return;
      takeTrial(knocked, loaded.summary, loaded.points);
      const m = knocked.markers[0];
      let first = -1, last = -1;
      for (let f = 0; f < trial.frames; f++) {
        if (knocked.mask[f * trial.markers + m]) { if (first < 0) first = f; last = f; } else if (first >= 0) break;
      }
      options = { method: 'gomes2021' };
      setStatus('loading', `Filling the demo trial (${trial.labels[m]} was removed in frames ${first}–${last})…`);
      await b.fill(options, () => {});
      const metrics = await b.request({ type: 'metrics' });
      if (gen !== generation) return;
      state.gapRmseMm = metrics.rmseMarkerMm;
      state.gapRmseText = `${metrics.rmseMarkerMm.toFixed(2)} mm`;
      state.step = step;
      await explainAt(m, Math.floor((first + last) / 2), gen);
    });
  }

  // "Explain this fill" from the main view: the trial as the user loaded it (bytes), a missing sample of it.
  function openTrial({ name, bytes, marker, frame, options: fillOptions = {} }) {
    return run('trial', async (gen) => {
      setStatus('loading', `Loading ${name} into the lesson's engine…`);
      const b = await engine();
      const loaded = await b.load(name, bufferOf(bytes));
      if (gen !== generation) return;
      takeTrial(loaded, loaded.summary, null);
      options = { ...fillOptions, method: 'gomes2021' };
      state.step = 1;
      await explainAt(marker, frame, gen);
    });
  }

  // Asks the worker about (marker, frame) with the current principles; the reply drives every step.
  async function explainAt(marker, frame, gen = generation) {
    state.busy = true;
    setStatus('loading', `Explaining ${trial.labels[marker]} at frame ${frame}…`);
    const r = await bridge.request({ type: 'explain', marker, frame, options, principles: { ...state.principles } });
    if (gen !== generation) return;
    state.requests++;
    reply = r;
    state.marker = r.marker;
    state.label = r.label;
    state.frame = r.frame;
    state.gap = r.gap;
    state.estimate = r.estimate;
    state.truth = r.truth;
    state.errorMm = r.errorMm;
    state.errorText = r.errorMm === null || r.errorMm === undefined ? '' : `${r.errorMm.toFixed(2)} mm`;
    if (!r[state.direction] || newSample) state.direction = preferredDirection(r);
    newSample = false;
    state.resolved = resolvedOf(r);
    frameInput.min = String(r.gap.first);
    frameInput.max = String(r.gap.last);
    frameInput.value = String(r.frame);
    frameText.textContent = ` ${r.frame} (gap ${r.gap.first}–${r.gap.last})`;
    direction.value = state.direction;
    direction.options[0].disabled = !r.forward;
    direction.options[1].disabled = !r.backward;
    sampleLine.textContent = `${trial.summary.name} · ${r.label} at frame ${r.frame} · ${state.mode === 'demo' ? 'knocked out: truth known' : 'missing in the file: truth unknown'}`;
    setStatus('ready', '');
    state.busy = false;
    render();
  }

  // Where pass `dir` had the marker one frame before this one in its own direction: its estimate there inside the
  // gap, the measured sample just outside it; null when neither exists.
  function previousOf(r, dir) {
    const f = r.frame + (dir === 'forward' ? -1 : 1);
    const k = f - r.gap.first;
    const track = dir === 'forward' ? r.fusion.forward : r.fusion.backward;
    if (k >= 0 && k < track.length) return track[k];
    return f >= 0 && f < trial.frames ? pos(r.marker, f) : null;
  }

  // The pass with more weight at this frame (forward in the first half of the gap).
  function preferredDirection(r) {
    if (!r.forward) return 'backward';
    if (!r.backward) return 'forward';
    const k = r.fusion.frames.indexOf(r.frame);
    return k >= 0 && r.fusion.weightBackward[k] > 0.5 ? 'backward' : 'forward';
  }

  function weightAt(r) {
    const k = r.fusion.frames.indexOf(r.frame);
    return k >= 0 ? r.fusion.weightBackward[k] : (r.backward && !r.forward ? 1 : 0);
  }

  // The estimate re-solved with the chosen principles, per pass as the worker gives it, and blended with this
  // frame's fusion weight (step 6) when both passes have one.
  function resolvedOf(r) {
    const key = principlesKey(state.principles);
    const f = r.forward ? r.forward.resolved : null, b = r.backward ? r.backward.resolved : null;
    const w = weightAt(r);
    const combined = f && b ? mix(f, b, w) : f || b;
    const errorMm = combined && r.truth ? dist(combined, r.truth) * mmPerUnit() : null;
    return { key, forward: f, backward: b, weightBackward: w, combined, errorMm, errorText: errorMm === null ? '' : `${errorMm.toFixed(2)} mm` };
  }

  const mmPerUnit = () => 1000 * (UNIT_TO_M[trial.units] ?? 0.001);

  async function setPrinciple(p, on) {
    if (!on && Object.entries(state.principles).every(([k, v]) => k === p || !v)) {
      toggles[p].checked = true;   // the worker solves with at least one principle
      setStatus('ready', 'At least one principle must stay on.');
      return;
    }
    state.principles[p] = on;
    toggles[p].checked = on;
    if (!reply) return;
    try {
      await explainAt(state.marker, state.frame);
    } catch (e) {
      setStatus('error', `Could not solve again: ${e.message}`);
      state.busy = false;
    }
  }

  async function setFrame(f) {
    if (!reply) return;
    const frame = Math.max(reply.gap.first, Math.min(reply.gap.last, Math.round(f)));
    newSample = true;
    try {
      await explainAt(state.marker, frame);
    } catch (e) {
      setStatus('error', `Could not explain frame ${frame}: ${e.message}`);
      state.busy = false;
    }
  }
  frameInput.addEventListener('change', () => setFrame(Number(frameInput.value)));
  frameInput.addEventListener('input', () => { frameText.textContent = ` ${frameInput.value} (gap ${reply?.gap.first}–${reply?.gap.last})`; });
  direction.addEventListener('change', () => setDirection(direction.value));

  function setDirection(d) {
    if (!reply || !reply[d]) return;
    state.direction = d;
    direction.value = d;
    render();
  }

  function go(step) {
    state.step = Math.max(1, Math.min(6, step));
    if (reply) render();
  }

  // --- drawing --------------------------------------------------------------------------------------------------
  // Where marker m is at frame f in the trial the filler saw (null when missing there).
  function pos(m, f, points = trial.points) {
    const i = (f * trial.markers + m) * 3;
    const x = points[i];
    return Number.isNaN(x) ? null : [x, points[i + 1], points[i + 2]];
  }

  function colourOf(m) {
    const k = reply.auxiliary.findIndex((a) => a.marker === m);
    return PALETTE[(k >= 0 ? k : reply.auxiliary.length + (m % 4)) % PALETTE.length];
  }

  const fmtMm = (v) => `${(v * mmPerUnit()).toFixed(1)} mm`;
  const u = () => trial.units;

  function render() {
    const r = reply, step = state.step;
    const d = r[state.direction];
    const sc = scene && scene.ok ? scene : null;
    const elements = {};
    const count = (k, n = 1) => { elements[k] = (elements[k] || 0) + n; };
    if (sc) sc.clear();
    const shownEstimate = step === 1 || step === 6 || !d ? r.estimate : d.estimate;
    // The view is framed on the estimate, wide enough for what this step is about.
    // Close-up (steps 2 and 4 can switch; 4 and 5 start close): millimetres around the estimate, where the
    // shells, the projections and the solver's steps can be told apart; else the body.
    const close = step === 5 || ((step >= 2 && step <= 6) && (closeUp[step] ?? step === 4));
    state.view = close ? 'close-up' : 'body';
    viewButton.hidden = step === 1 || step === 5 || (step !== 6 && !d);
    viewButton.textContent = close ? 'Show the whole body' : 'Close-up on the estimate';
    const interest = [];
    if (step === 1) for (const a of r.auxiliary) interest.push(pos(a.marker, r.frame));
    if ((step === 2 || step === 4) && d && !close) for (const j of d.reconstruction) interest.push(j.position);
    if (step === 2 && d && close) for (const j of d.reconstruction) interest.push(d.estimate.map((v) => v + 4 * Math.max(j.sd, Math.abs(j.distance - j.mean))));
    if (step === 4 && d && close) for (const j of d.reconstruction) interest.push(d.estimate.map((v, k) => v + 4 * (j.projection[k] - v)));
    if (step === 3 && d && d.donor && !close) {
      const hp = (d.reconstruction.find((j) => j.marker === d.donor.marker) || {}).position || pos(d.donor.marker, r.frame);
      interest.push(hp, d.donor.predicted, hp && hp.map((v, k) => v + d.donor.velocity[k] * 0.1));
    }
    if (step === 3 && d && d.donor && close) interest.push(d.donor.predicted, previousOf(r, state.direction));
    if (step === 5 && d) interest.push(d.ukf, ...d.iterates, r.truth, state.resolved && state.resolved[state.direction]);
    if (step === 6 && !close) interest.push(...r.fusion.forward, ...r.fusion.backward, ...r.fusion.fused);
    if (step === 6 && close) interest.push(r.forward && r.forward.estimate, r.backward && r.backward.estimate, r.truth);
    const minRadius = (close ? 8 : step === 6 ? 40 : 150) / mmPerUnit();
    const radius = Math.max(minRadius, 1.2 * Math.max(0, ...interest.filter(Boolean).map((p) => dist(p, shownEstimate))));
    sc?.scaleTo(radius);
    const legendItems = [];
    const addLegend = (colour, text) => legendItems.push([colour, text]);

    // Every marker the filler saw at this frame (the explained one is missing there).
    const present = [];
    for (let m = 0; m < trial.markers; m++) { const p = pos(m, r.frame); if (p && m !== r.marker) present.push(p); }
    sc?.markers('markers', present, C.markers);
    count('markers', present.length);
    addLegend(C.markers, 'markers seen at this frame');
    sc?.point('estimate', shownEstimate, C.estimate, 11);
    sc?.label(step === 1 || step === 6 || !d ? `${r.label} (filled)` : `${r.label} (${state.direction} estimate)`, shownEstimate, C.estimate, step === 5 ? -22 : 0);
    count('estimate');
    addLegend(C.estimate, step === 1 || step === 6 ? `${r.label} where the filler put it` : `${r.label}: the ${state.direction} pass's estimate`);

    chartBox.replaceChildren();
    const charts = {};
    const canvas = (cls = '') => { const c = el('canvas'); chartBox.append(el('div', { className: `lesson-chart ${cls}` }, c)); return c; };
    controls.hidden = step !== 5;
    const F = {}; // facts shown in the side panel

    if (step === 1) {
      const sds = r.auxiliary.map((a) => a.sd).filter((s) => s > 0);
      const minSd = sds.length ? Math.min(...sds) : 1;
      const series = [];
      const pad = Math.max(r.gap.last - r.gap.first + 1, Math.round(trial.rate / 2));
      const lo = Math.max(0, r.gap.first - pad), hi = Math.min(trial.frames - 1, r.gap.last + pad);
      const fusedAt = (f) => { const k = f - r.gap.first; return k >= 0 && k < r.fusion.fused.length ? r.fusion.fused[k] : null; };
      for (const a of r.auxiliary) {
        const colour = colourOf(a.marker);
        const p = pos(a.marker, r.frame);
        if (p) {
          const steadiness = a.sd > 0 ? Math.min(1, minSd / a.sd) : 1;
          sc?.rod('auxLine', r.estimate, p, colour, 1 + 5 * steadiness);
          sc?.point('auxMarker', p, colour, 9);
          sc?.label(a.label, p, colour);
          count('auxLine');
        }
        const measured = [], filled = [];
        for (let f = lo; f <= hi; f++) {
          const pj = pos(a.marker, f), pi = pos(r.marker, f), pe = fusedAt(f);
          measured.push(pj && pi ? dist(pi, pj) - a.mean : NaN);
          filled.push(pj && !pi && pe ? dist(pe, pj) - a.mean : NaN);
        }
        series.push({ name: `${a.label} (σ ${fmtMm(a.sd)})`, colour, values: measured, width: 1 + 2.5 * (a.sd > 0 ? Math.min(1, minSd / a.sd) : 1) });
        series.push({ colour, values: filled, dash: [5, 4], width: 1.5 });
      }
      addLegend(PALETTE[0], 'lines: to the auxiliary markers (thicker = steadier distance)');
      charts.distances = lineChart(canvas('tall'), { x0: lo, series, shade: [{ from: r.gap.first, to: r.gap.last, colour: 'rgba(217,58,58,0.12)' }], mark: r.frame, yLabel: `d_ij − μ (${u()})` }).series;
      count('distanceSeries', charts.distances);
      F['Mean distances μ'] = r.auxiliary.map((a) => `${a.label} ${fmtMm(a.mean)}`).join(', ') || 'no auxiliary markers';
    }

    if (step >= 2 && step <= 5 && !d) {
      F.Note = `The ${state.direction} pass does not reach this frame.`;
    }
    if (step === 2 && d) {
      const items = [];
      for (const [ji, j] of d.reconstruction.entries()) {
        const colour = colourOf(j.marker);
        const near = { towards: d.estimate, cap: close ? 0.6 * radius : 0.3 * radius };
        sc?.shell('shell', j.position, Math.max(0, j.mean - j.sd), colour, { opacity: 0.16, ...near });
        sc?.shell('shell', j.position, j.mean + j.sd, colour, { opacity: 0.10, ...near });
        count('shell', 2);
        sc?.point('reconstruction', j.position, colour, 9);
        sc?.rod('distance', d.estimate, j.position, colour, 1);
        sc?.label(j.label, close ? towards(d.estimate, j.position, (0.45 + 0.1 * (ji % 4)) * radius) : j.position, colour);   // staggered: rods may point alike
        items.push({ name: j.label, colour, mean: j.mean, sd: j.sd, distance: j.distance });
      }
      addLegend(PALETTE[1], 'shells: μ − σ and μ + σ of each distance');
      charts.normal = normalCurves(canvas('curves'), items, u()).curves;
      count('normalCurve', charts.normal);
      const ps = items.map((it) => principle1(it.distance, it.mean, it.sd).probability);
      F['R_i(f)'] = `${d.reconstruction.map((j) => j.label).join(', ')}${d.condition2 ? ' (condition 2: may include missing markers, §3.2.1)' : ''}`;
      F['Largest P (Eq. 5)'] = ps.length ? Math.max(...ps).toFixed(3) : '–';
    }
    if (step === 3 && d) {
      const h = d.donor;
      if (h) {
        const hp = (d.reconstruction.find((j) => j.marker === h.marker) || {}).position || pos(h.marker, r.frame);
        // Arrows: the distance covered in 0.1 s (body view) or in one frame, dt (close-up, where the marker's
        // arrow from where it was one frame before ends at pp_i).
        const vScale = close ? 1 / trial.rate : 0.1;
        const vi = h.velocity.map((v) => v * h.ratioMean);
        const prev = previousOf(r, state.direction);
        if (hp) {
          sc?.point('donor', hp, C.donor, 11);
          sc?.label(`donor ${h.label}`, hp, C.donor);
          count('donor');
        }
        const donorAt = close ? prev : hp;   // in the close-up, the donor's velocity is drawn where the marker was
        if (donorAt) {
          sc?.arrow('donorArrow', donorAt, h.velocity.map((v) => v * vScale), C.donor, close ? 2.6 : 2.2);   // wider than the marker's, which may lie on it
          count('donorArrow');
        }
        if (prev) {
          sc?.point('previous', prev, C.predicted, 6, { opacity: 0.6 });
          if (close) sc?.label('one frame before', prev, C.predicted, -16);
          sc?.arrow('markerArrow', prev, vi.map((v) => v * vScale), C.predicted, close ? 1.3 : 2.2);
          count('markerArrow');
        }
        sc?.point('predicted', h.predicted, C.predicted, 9);
        sc?.label('pp_i', h.predicted, C.predicted, 18);
        sc?.rod('dipp', d.estimate, h.predicted, C.predicted, 0.8);
        count('predicted');
        addLegend(C.donor, "donor's velocity");
        addLegend(C.predicted, 'the marker\'s velocity (Eq. 6) and pp_i (Eq. 7)');
        // The ratio ‖v_i‖/‖v_h‖ over the frames before the gap (both measured), with μ ± σ.
        const lo = Math.max(1, r.gap.first - Math.round(1.5 * trial.rate)), hi = Math.min(trial.frames - 1, r.gap.last + Math.round(1.5 * trial.rate));
        const ratio = [], band = [[], []];
        for (let f = lo; f <= hi; f++) {
          const a0 = pos(r.marker, f - 1), a1 = pos(r.marker, f), b0 = pos(h.marker, f - 1), b1 = pos(h.marker, f);
          const vh = a0 && a1 && b0 && b1 ? norm(sub(b1, b0)) : 0;
          ratio.push(vh > 1e-9 ? norm(sub(a1, a0)) / vh : NaN);
          band[0].push(h.ratioMean - h.ratioSd); band[1].push(h.ratioMean + h.ratioSd);
        }
        charts.ratio = lineChart(canvas('tall'), {
          x0: lo, mark: r.frame, yLabel: '‖v_i‖ / ‖v_h‖', yRange: [Math.max(0, h.ratioMean - 4 * h.ratioSd - 0.2), h.ratioMean + 4 * h.ratioSd + 0.2],
          shade: [{ from: r.gap.first, to: r.gap.last, colour: 'rgba(217,58,58,0.12)' }],
          series: [{ name: `${r.label} / ${h.label}`, colour: '#7a5cff', values: ratio, width: 1.2 },
            { name: 'μ ± σ', colour: '#1f2933', values: band[0], dash: [4, 3] }, { colour: '#1f2933', values: band[1], dash: [4, 3] }],
        }).series;
        count('ratioSeries', charts.ratio);
        F['Donor h'] = h.label;
        F['Ratio ‖v_i‖/‖v_h‖'] = `${h.ratioMean.toFixed(3)} ± ${h.ratioSd.toFixed(3)}`;
        F["Donor's speed"] = `${(norm(h.velocity) * mmPerUnit()).toFixed(0)} mm/s`;
        F['d_ipp at the estimate'] = fmtMm(dist(d.estimate, h.predicted));
      } else {
        F['Donor h'] = 'none at this frame';
      }
    }
    if (step === 4 && d) {
      const bars = [];
      for (const [ji, j] of d.reconstruction.entries()) {
        const colour = colourOf(j.marker);
        sc?.shell('sphere', j.position, j.mean, colour, { opacity: close ? 0.16 : 0.10, wire: !close, towards: d.estimate, cap: close ? 0.6 * radius : 0.3 * radius });
        sc?.point('reconstruction', j.position, colour, 9);
        sc?.point('projection', j.projection, colour, 6);
        sc?.rod('projectionLine', d.estimate, j.projection, colour, 0.8);
        if (close) sc?.rod('direction', d.estimate, j.position, colour, 0.5, { opacity: 0.5 });
        sc?.label(j.label, close ? towards(d.estimate, j.position, (0.45 + 0.1 * (ji % 4)) * radius) : j.position, colour);   // staggered: rods may point alike
        count('sphere'); count('projection');
        bars.push({ name: j.label, colour, value: dist(d.estimate, j.projection) * mmPerUnit() });
      }
      addLegend(PALETTE[0], 'spheres of radius μ around each marker; small points: the projections p_sij');
      charts.projections = barChart(canvas(), bars, { unit: ' mm', title: 'distance from the estimate to each projection (d_ips)' }).bars;
      count('projectionBar', charts.projections);
    }
    if (step === 5 && d) {
      sc?.point('ukf', d.ukf, C.ukf, 9);
      sc?.label('UKF guess', d.ukf, C.ukf, 16);
      count('ukf');
      const path = d.iterates.length ? [...d.iterates, d.estimate] : [d.ukf, d.estimate];
      sc?.polyline('iterates', path, C.path, { radiusMm: 1.2 });
      for (const p of d.iterates) sc?.point('iterate', p, C.path, 3);
      count('iterates', d.iterates.length);
      if (r.truth) {
        sc?.point('truth', r.truth, C.truth, 9);
        sc?.label('truth', r.truth, C.truth, 34);
        count('truth');
      }
      const key = state.resolved.key;
      const mine = state.resolved[state.direction];
      if (key !== '123' && mine) {
        sc?.point('resolved', mine, C.resolved, 9);
        sc?.label(`principles ${key.split('').join('+')}`, mine, C.resolved, -44);
        count('resolved');
      }
      for (const p of ['p1', 'p2', 'p3']) toggles[p].checked = state.principles[p];
      addLegend(C.ukf, 'UKF guess');
      addLegend(C.path, 'solver path');
      if (r.truth) addLegend(C.truth, 'truth');
      if (key !== '123') addLegend(C.resolved, 're-solved with the chosen principles');
      // Each subset's estimate: its error when the truth is known, else its distance from the full estimate.
      const ref = r.truth || d.estimate;
      const bars = SUBSETS.map((s) => ({ name: `principles ${s.split('').join('+')}`, colour: s === key ? C.resolved : '#9aa6b4',
        value: d.subsets[s] ? dist(d.subsets[s], ref) * mmPerUnit() : NaN }));
      charts.subsets = barChart(canvas(), bars, { unit: ' mm', title: r.truth ? `error of this pass's estimate with each set of principles` : 'distance from the estimate with all principles' }).bars;
      count('subsetBar', charts.subsets);
      F['Solver iterations'] = String(Math.max(0, d.iterates.length - 1));
      if (d.kalmanOnly) F.Note = 'no principle had a term here: the UKF prediction stands (§3.2.2)';
      if (d.secondStart) F['Second start'] = d.secondStart === 'won' ? 'tried, and it won (docs/algorithm.md)' : 'tried, the first start stayed';
      F['Cost (½ Σ ρ)'] = `${d.cost.initial.toPrecision(3)} → ${d.cost.final.toPrecision(3)}`;
      F['UKF guess to estimate'] = fmtMm(dist(d.ukf, d.estimate));
      if (d.joint && d.joint.length) F['Solved together with'] = d.joint.map((j) => j.label).join(', ');
      F['Final estimate (both passes)'] = r.estimate.map((v) => v.toFixed(1)).join(', ') + ` ${u()}`;
      if (r.truth) F['Error of the final estimate'] = state.errorText;
      if (key !== '123') F[`With principles ${key.split('').join('+') || '(none)'}`] = state.resolved.errorText ? `error ${state.resolved.errorText} (both passes blended)` : fmtMm(dist(state.resolved.combined, r.estimate)) + ' from the estimate';
      if (state.gapRmseText) F['RMSE over all removed samples (metrics)'] = state.gapRmseText;
    }
    if (step === 6) {
      const fwd = r.fusion.forward.filter(Boolean), bwd = r.fusion.backward.filter(Boolean);
      if (fwd.length) { sc?.polyline('forwardPath', fwd, C.forward, { radiusMm: 1.2 }); count('forwardPath', fwd.length); addLegend(C.forward, 'forward pass'); }
      if (bwd.length) { sc?.polyline('backwardPath', bwd, C.backward, { radiusMm: 1.2 }); count('backwardPath', bwd.length); addLegend(C.backward, 'backward pass'); }
      const fused = r.fusion.fused.filter(Boolean);   // null where neither pass estimated the frame
      sc?.polyline('fusedPath', fused, C.estimate, { radiusMm: 2.4, opacity: 0.85 });
      count('fusedPath', fused.length);
      addLegend(C.estimate, 'fused (written into the trial)');
      const truthPath = trial.truthPoints ? r.fusion.frames.map((f) => pos(r.marker, f, trial.truthPoints)).filter(Boolean) : [];
      if (truthPath.length) { sc?.polyline('truthPath', truthPath, C.truth, { opacity: 0.55, radiusMm: 3 }); count('truthPath', truthPath.length); addLegend(C.truth, 'truth (translucent)'); }
      const k = r.fusion.frames.indexOf(r.frame);
      if (r.forward) { sc?.point('forwardEstimate', r.forward.estimate, C.forward, 8); sc?.label('forward', r.forward.estimate, C.forward, -20); }
      if (r.backward) { sc?.point('backwardEstimate', r.backward.estimate, C.backward, 8); sc?.label('backward', r.backward.estimate, C.backward, 20); }
      const w = r.fusion.weightBackward;
      charts.weights = lineChart(canvas(), { x0: r.fusion.frames[0], mark: r.frame, yLabel: 'weight', yRange: [0, 1],
        series: [{ name: 'backward w', colour: C.backward, values: w, width: 2 }, { name: 'forward 1 − w', colour: C.forward, values: w.map((x) => 1 - x), width: 2 }] }).series;
      count('weightSeries', charts.weights);
      if (trial.truthPoints) {
        const err = (track) => r.fusion.frames.map((f, i) => { const t = pos(r.marker, f, trial.truthPoints); return t && track[i] ? dist(track[i], t) * mmPerUnit() : NaN; });
        charts.errors = lineChart(canvas(), { x0: r.fusion.frames[0], mark: r.frame, yLabel: 'error (mm)',
          series: [{ name: 'forward', colour: C.forward, values: err(r.fusion.forward) }, { name: 'backward', colour: C.backward, values: err(r.fusion.backward) },
            { name: 'fused', colour: C.estimate, values: err(r.fusion.fused), width: 2.2 }] }).series;
        count('errorSeries', charts.errors);
      }
      F['Weight of the backward estimate here'] = k >= 0 ? w[k].toFixed(3) : '–';
      if (r.truth) F['Error of the fused estimate'] = state.errorText;
      if (state.gapRmseText) F['RMSE over all removed samples (metrics)'] = state.gapRmseText;
    }

    // Text, facts, navigation.
    const wk = weightAt(r);
    const t = stepText(step, {
      label: r.label, frame: r.frame, direction: state.direction, aThr: options.max_auxiliary_markers ?? 6,
      dThr: `${((options.auxiliary_distance_sd_mm ?? 30) / 10).toFixed(0)} cm`, auxCount: r.auxiliary.length,
      auxNames: r.auxiliary.map((a) => a.label).join(', ') || 'none',
      reconNames: d ? d.reconstruction.map((j) => j.label).join(', ') : 'none',
      hasDonor: Boolean(d && d.donor), donor: d && d.donor ? d.donor.label : '',
      ratio: d && d.donor ? `${d.donor.ratioMean.toFixed(2)} ± ${d.donor.ratioSd.toFixed(2)}` : '',
      truthKnown: Boolean(r.truth), close, only: r.forward && r.backward ? null : r.forward ? 'forward' : 'backward',
      edge: r.gap.first === 0 ? 'first' : r.gap.last === trial.frames - 1 ? 'last' : null, error: state.errorText, weight: wk.toFixed(2), weightForward: (1 - wk).toFixed(2),
    });
    state.text = { title: t.title, refs: t.refs };
    textBox.replaceChildren(el('h2', {}, `${step}. ${t.title} `, el('span', { className: 'refs', textContent: t.refs })), ...t.paragraphs.map((p) => el('p', { textContent: p })));
    facts.replaceChildren(...Object.entries(F).flatMap(([k, v]) => [el('dt', { textContent: k }), el('dd', { textContent: v })]));
    legendItems.push([null, `view about ${Math.round(2.4 * radius * mmPerUnit())} mm across · drag: orbit · wheel: zoom`]);
    legend.replaceChildren(...legendItems.map(([c, txt]) => {
      if (!c) return el('span', { className: 'muted' }, txt);
      const dot = el('i');
      dot.style.background = c;   // through CSSOM: the policy allows no inline style attributes
      return el('span', {}, dot, txt);
    }));
    stepButtons.forEach((b, k) => b.classList.toggle('current', k + 1 === step));
    back.disabled = step === 1;
    next.disabled = step === 6;
    state.elements = elements;
    state.charts = charts;
    state.facts = F;
    if (sc) { sc.frame({ units: trial.units, upAxis: trial.upAxis }, shownEstimate, radius); }
  }

  const api = {
    state: () => JSON.parse(JSON.stringify(state)),
    reply: () => reply,
    get bridge() { return bridge; },
    openDemo, openTrial, close, go, next: () => go(state.step + 1), back: () => go(state.step - 1),
    setPrinciple, setFrame, setDirection,
    renderNow: () => scene?.ok && scene.renderNow(),
  };
  window.gapfillLesson = api;
  return api;
}
