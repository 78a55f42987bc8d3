// The lesson view: why the filler puts a missing marker where it does, in six steps, for one missing
// sample of a trial. It runs its own engine worker (so the main view's trial and fill are never touched), loads
// the trial into it and asks the worker's `explain` request (wasm/protocol.js, wasm/README.md) for
// everything the filler used at that sample; toggling principles asks again with `principles` (re-solved live in
// the worker). On the demo trial it first knocks out a stretch of one marker (`knockout`), fills (`fill`) and
// measures (`metrics`), so the truth and the error are known; on a loaded trial it fills too. `explain` gives what
// the method estimates, which Fill()'s guard may still leave missing: the fill's report says where, and the lesson
// says so beside the steps.
//
// window.gapfillLesson.state() gives the lesson's state as plain data (step, what each step shows and how many,
// the estimate, the error shown) for tests and the curious.
import { EngineWorker } from '../engine_worker.js';
import { Request } from '../protocol.js';
import { UNIT_TO_M } from '../viewer.js';
import { createLessonScene } from './scene.js';
import { STEPS, PALETTE, C } from './steps.js';
import { dist, mix } from './vec.js';

// The knock-out of the guided lesson: one marker loses two stretches of 60 frames (0.5 s at 120 Hz, the paper's
// shortest gap, §4.2); the lesson explains the middle of the first one.
export const DEMO_KNOCKOUT = { length: 60, markers: 1, where: 'middle', seed: 7 };

const el = (tag, props = {}, ...kids) => {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...kids.filter((k) => k !== null && k !== undefined && k !== false));
  return e;
};
// A fresh ArrayBuffer copy of bytes (the bridge transfers what it sends).
const bufferOf = (b) => (b instanceof ArrayBuffer ? b.slice(0) : b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength));
const principlesKey = (p) => `${p.p1 ? '1' : ''}${p.p2 ? '2' : ''}${p.p3 ? '3' : ''}`;

// Why the fill of `report` (a fill reply's report) left marker `m` missing at `frame`: the reason of the left
// stretch holding it, or null where the fill wrote it (or there is no report).
export function leftReasonAt(report, m, frame) {
  for (const g of (report && report.gaps) || []) {
    if (g.marker !== m || frame < g.first || frame > g.last) continue;
    const s = (g.left || []).find((x) => x.first <= frame && frame <= x.last);
    return s ? s.reason : null;
  }
  return null;
}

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
  const stepButtons = STEPS.map((S, k) => {
    const b = el('button', { type: 'button', textContent: `${k + 1}. ${S.short}`, title: S.title });
    b.dataset.step = String(k + 1);
    b.addEventListener('click', () => go(k + 1));
    stepNav.append(b);
    return b;
  });
  const leftNote = el('p', { className: 'lesson-left', hidden: true });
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
  const side = el('aside', { className: 'lesson-side' }, stepNav, leftNote, textBox, facts, controls, chartBox,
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
    left: null,                         // why the fill leaves this sample missing (its report), null where written
  };
  let bridge = null;
  let trial = null;          // {summary, points, states, frames, markers, labels, rate, units, upAxis, truthPoints}
  let reply = null;          // the last explain reply
  let options = { method: 'gomes2021' };
  let fillReport = null;     // the report of the lesson's own fill of the trial with `options`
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
    bridge = new EngineWorker(createWorker);  // one worker: the lesson's fills are small and need no helper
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

  // `loaded`: the load reply, whose body (core's links and up axis) the lesson draws.
  function takeTrial(loadedOrKnocked, loaded, truthPoints) {
    const s = loaded.summary;
    const frames = s.frames, markers = s.markers.length;
    trial = {
      summary: s, points: loadedOrKnocked.points, states: loadedOrKnocked.states, frames, markers, labels: s.markers,
      rate: s.rate || 100, units: s.units, truthPoints, bones: loaded.body ? loaded.body.bones : new Uint32Array(0),
      upAxis: loaded.body ? loaded.body.upAxis : 'z',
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
    state.left = null;
    fillReport = null;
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
      const knocked = await b.request({ type: Request.KNOCKOUT, spec: DEMO_KNOCKOUT });
      if (gen !== generation) return;
      takeTrial(knocked, loaded, loaded.points);
      const m = knocked.markers[0];
      let first = -1, last = -1;
      for (let f = 0; f < trial.frames; f++) {
        if (knocked.mask[f * trial.markers + m]) { if (first < 0) first = f; last = f; } else if (first >= 0) break;
      }
      options = { method: 'gomes2021' };
      setStatus('loading', `Filling the demo trial (${trial.labels[m]} was removed in frames ${first}–${last})…`);
      fillReport = (await b.request({ type: Request.FILL, options })).report;
      const metrics = await b.request({ type: Request.METRICS });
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
      takeTrial(loaded, loaded, null);
      options = { ...fillOptions, method: 'gomes2021' };
      setStatus('loading', `Filling ${name} with gomes2021, to see which samples the fill writes…`);
      fillReport = (await b.request({ type: Request.FILL, options })).report;
      if (gen !== generation) return;
      state.step = 1;
      await explainAt(marker, frame, gen);
    });
  }

  // Asks the worker about (marker, frame) with the current principles; the reply drives every step.
  async function explainAt(marker, frame, gen = generation) {
    state.busy = true;
    setStatus('loading', `Explaining ${trial.labels[marker]} at frame ${frame}…`);
    const r = await bridge.request({ type: Request.EXPLAIN, marker, frame, options, principles: { ...state.principles } });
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
    state.left = leftReasonAt(fillReport, r.marker, r.frame);
    leftNote.hidden = !state.left;
    leftNote.textContent = state.left ? `The fill leaves this sample missing: ${state.left}. The steps show the estimate the method reached, which is not written.` : '';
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
    state.step = Math.max(1, Math.min(STEPS.length, step));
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
    const r = reply, step = state.step, S = STEPS[step - 1];
    const d = r[state.direction];
    const pass = S.usesPass && d ? d : null;   // the one pass this step shows
    const sc = scene && scene.ok ? scene : null;
    const elements = {};
    const count = (k, n = 1) => { elements[k] = (elements[k] || 0) + n; };
    if (sc) sc.clear();
    const shownEstimate = pass ? pass.estimate : r.estimate;
    // The view is framed on the estimate, wide enough for what this step is about: the body, or a close-up
    // (millimetres around the estimate, where the shells, the projections and the solver's steps can be told apart).
    const switchable = typeof S.view === 'boolean' && (!S.usesPass || pass);
    const close = S.view === 'close' || (switchable && (closeUp[step] ?? S.view));
    state.view = close ? 'close-up' : 'body';
    viewButton.hidden = !switchable;
    viewButton.textContent = close ? 'Show the whole body' : 'Close-up on the estimate';
    const ctx = { r, d: pass, close, trial, state, pos, colourOf, previousOf };
    const interest = S.usesPass && !pass ? [] : S.focus(ctx);
    const minRadius = (close ? 8 : S.bodyRadiusMm) / mmPerUnit();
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
    // The body's links at this frame, the explained marker's at the estimate shown.
    const at = (m) => (m === r.marker ? shownEstimate : pos(m, r.frame));
    const links = [];
    for (let k = 0; k < trial.bones.length; k += 2) {
      const a = at(trial.bones[k]), b = at(trial.bones[k + 1]);
      if (a && b) links.push([a, b]);
    }
    if (links.length) {
      sc?.segments('bone', links, C.bone);
      count('bone', links.length);
      addLegend(C.bone, 'links between markers that keep their distance');
    }
    sc?.point('estimate', shownEstimate, C.estimate, 11);
    sc?.label(pass ? `${r.label} (${state.direction} estimate)` : `${r.label} (${state.left ? 'estimated, left missing' : 'filled'})`, shownEstimate, C.estimate, step === 5 ? -22 : 0);
    count('estimate');
    addLegend(C.estimate, S.usesPass ? `${r.label}: the ${state.direction} pass's estimate` : state.left ? `${r.label} where the method estimated it (not written)` : `${r.label} where the filler put it`);

    chartBox.replaceChildren();
    const charts = {};
    const canvas = (cls = '') => { const c = el('canvas'); chartBox.append(el('div', { className: `lesson-chart ${cls}` }, c)); return c; };
    controls.hidden = !S.principles;
    const F = {}; // facts shown in the side panel
    if (S.usesPass && !pass) F.Note = `The ${state.direction} pass does not reach this frame.`;
    else S.draw({ ...ctx, sc, radius, count, addLegend, canvas, charts, F, fmtMm, u, mmPerUnit, toggles });

    // Text, facts, navigation.
    const wk = weightAt(r);
    const paragraphs = S.text({
      label: r.label, frame: r.frame, direction: state.direction, aThr: optionValue('max_auxiliary_markers'),
      dThr: `${(optionValue('auxiliary_distance_sd_mm') / 10).toFixed(0)} cm`, auxCount: r.auxiliary.length,
      auxNames: r.auxiliary.map((a) => a.label).join(', ') || 'none',
      reconNames: d ? d.reconstruction.map((j) => j.label).join(', ') : 'none',
      hasDonor: Boolean(d && d.donor), donor: d && d.donor ? d.donor.label : '',
      ratio: d && d.donor ? `${d.donor.ratioMean.toFixed(2)} ± ${d.donor.ratioSd.toFixed(2)}` : '',
      truthKnown: Boolean(r.truth), close, only: r.forward && r.backward ? null : r.forward ? 'forward' : 'backward',
      edge: r.gap.first === 0 ? 'first' : r.gap.last === trial.frames - 1 ? 'last' : null, error: state.errorText, weight: wk.toFixed(2), weightForward: (1 - wk).toFixed(2),
    });
    state.text = { title: S.title, refs: S.refs };
    textBox.replaceChildren(el('h2', {}, `${step}. ${S.title} `, el('span', { className: 'refs', textContent: S.refs })), ...paragraphs.map((p) => el('p', { textContent: p })));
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
    next.disabled = step === STEPS.length;
    state.elements = elements;
    state.charts = charts;
    state.facts = F;
    if (sc) { sc.frame({ units: trial.units, upAxis: trial.upAxis }, shownEstimate, radius); }
  }

  // An option's value for this lesson's fills: the one given, else the engine's default (its 'ready' reply).
  function optionValue(name) {
    if (options[name] !== undefined) return options[name];
    const o = (bridge?.ready?.options || []).find((x) => x.name === name);
    return o ? o.default : NaN;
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
