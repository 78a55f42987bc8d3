// The gap overview: one row per marker, its gaps as bars over the whole trial (as in QTM's gap view), with the
// number of gaps still missing and the missing fraction; a filled gap whose error the method estimated is coloured
// by that estimate (ERROR_BINS), the others in the filled colour. Drawn on one canvas (never one DOM node per gap), so
// 200 markers × 10,000 frames stay fast. Clicking a bar selects the marker and jumps to the gap.
import { prepareCanvas, niceStep } from './canvas.js';

const ROW = 16;            // px per marker row
const LABEL_W = 190;       // px for label, gap count and percentage
const HEAD = 18;           // px for the frame ruler

// Colours of a filled gap by its estimated error in mm (the legend shows them): the last bin takes the rest.
export const ERROR_BINS = [
  { upToMm: 2, colour: '#1a9850' }, { upToMm: 5, colour: '#91cf60' }, { upToMm: 10, colour: '#fdae61' },
  { upToMm: 20, colour: '#f46d43' }, { upToMm: Infinity, colour: '#a50026' },
];
export function errorColour(mm) { return ERROR_BINS.find((b) => mm <= b.upToMm).colour; }

// Runs of each state per marker from states[f * markers + m] (0 measured, 1 missing, 2 filled).
// Returns per marker {missing: [[first,last],...], filled: [[first,last],...], missingSamples, filledSamples}.
export function computeRuns(states, frames, markers) {
  const rows = [];
  for (let m = 0; m < markers; m++) rows.push({ missing: [], filled: [], missingSamples: 0, filledSamples: 0 });
  const runStart = new Int32Array(markers).fill(-1);
  const runState = new Uint8Array(markers);
  for (let f = 0; f <= frames; f++) {
    const base = f * markers;
    for (let m = 0; m < markers; m++) {
      const s = f < frames ? states[base + m] : 0;
      if (runStart[m] >= 0 && s !== runState[m]) {
        const r = rows[m], first = runStart[m], last = f - 1;
        if (runState[m] === 1) { r.missing.push([first, last]); r.missingSamples += last - first + 1; }
        else { r.filled.push([first, last]); r.filledSamples += last - first + 1; }
        runStart[m] = -1;
      }
      if (s !== 0 && runStart[m] < 0) { runStart[m] = f; runState[m] = s; }
    }
  }
  return rows;
}

export function createTimeline(container, colours) {
  const inner = document.createElement('div');
  inner.className = 'timeline-inner';
  const canvas = document.createElement('canvas');
  const playhead = document.createElement('div');
  playhead.className = 'playhead';
  playhead.hidden = true;
  inner.append(canvas, playhead);
  container.replaceChildren(inner);
  const ctx = canvas.getContext('2d');

  let data = null;   // {labels, frames, markers, rows (runs), gapsLoaded: counts per marker at load}
  let errors = new Map();   // marker → [{first, last, errorMm}] of the last fill's gaps with an estimate
  let order = [];
  let sortKey = 'file';
  let selected = -1, frame = 0;
  const stats = { lastDrawMs: 0, draws: 0 };

  let cachedWidth = 200;   // measured once per draw: reading layout per bar would force a layout each time
  function width() { return cachedWidth; }
  function measure() { cachedWidth = Math.max(200, container.clientWidth); return cachedWidth; }
  function xOf(f) { const w = width() - LABEL_W - 8; return LABEL_W + (data.frames > 1 ? (f / data.frames) * w : 0); }

  function sort() {
    if (!data) { order = []; return; }
    const idx = [...Array(data.markers).keys()];
    const r = data.rows;
    const byName = (a, b) => data.labels[a].localeCompare(data.labels[b], undefined, { numeric: true });
    if (sortKey === 'name') idx.sort(byName);
    else if (sortKey === 'gaps') idx.sort((a, b) => r[b].missing.length - r[a].missing.length || r[b].filled.length - r[a].filled.length || a - b);
    else if (sortKey === 'missing') idx.sort((a, b) => r[b].missingSamples - r[a].missingSamples || r[b].filledSamples - r[a].filledSamples || a - b);
    order = idx;
  }

  function draw() {
    const t0 = performance.now();
    const w = measure();
    const h = data ? HEAD + data.markers * ROW + 4 : 40;
    prepareCanvas(canvas, w, h);
    if (!data) {
      ctx.fillStyle = '#66727f';
      ctx.font = '12px system-ui, sans-serif';
      ctx.fillText('Open or drop a trial to see its gaps: one row per marker, gaps as bars over time.', 12, 20);
      return;
    }
    ctx.font = '11px system-ui, sans-serif';
    ctx.textBaseline = 'middle';
    // Ruler.
    ctx.fillStyle = '#66727f';
    const span = data.frames;
    const step = niceStep(span / 8);
    for (let f = 0; f < span; f += step) {
      const x = xOf(f);
      ctx.fillRect(x, HEAD - 5, 1, 5);
      ctx.fillText(String(f + data.firstFrame), x + 2, 7);
    }
    ctx.fillText('marker', 4, 7);
    ctx.fillText('gaps', LABEL_W - 74, 7);
    ctx.fillText('missing', LABEL_W - 44, 7);
    const barW = width() - LABEL_W - 8;
    for (let row = 0; row < order.length; row++) {
      const m = order[row];
      const y = HEAD + row * ROW;
      const r = data.rows[m];
      ctx.fillStyle = m === selected ? '#fff3bf' : row % 2 ? '#f6f7f9' : '#ffffff';
      ctx.fillRect(0, y, w, ROW);
      ctx.fillStyle = '#e4e8ee';
      ctx.fillRect(LABEL_W, y + 3, barW, ROW - 6);
      const estimated = errors.get(m) || [];
      for (const [a, b] of r.filled) {
        const e = estimated.find((g) => g.first <= a && a <= g.last);
        ctx.fillStyle = e ? errorColour(e.errorMm) : colours.filled;
        ctx.fillRect(xOf(a), y + 2, Math.max(1.5, xOf(b + 1) - xOf(a)), ROW - 4);
      }
      ctx.fillStyle = colours.missing;
      for (const [a, b] of r.missing) ctx.fillRect(xOf(a), y + 2, Math.max(1.5, xOf(b + 1) - xOf(a)), ROW - 4);
      ctx.fillStyle = '#1f2933';
      ctx.fillText(clip(data.labels[m], LABEL_W - 84), 4, y + ROW / 2);
      ctx.fillStyle = r.missing.length ? '#b42323' : '#66727f';
      ctx.fillText(String(r.missing.length), LABEL_W - 70, y + ROW / 2);
      const frac = data.frames ? r.missingSamples / data.frames : 0;
      ctx.fillText(`${(100 * frac).toFixed(frac > 0 && frac < 0.001 ? 2 : 1)} %`, LABEL_W - 44, y + ROW / 2);
    }
    placePlayhead();
    stats.lastDrawMs = performance.now() - t0;
    stats.draws++;
  }

  function clip(text, px) {
    if (ctx.measureText(text).width <= px) return text;
    let s = text;
    while (s.length > 1 && ctx.measureText(`${s}…`).width > px) s = s.slice(0, -1);
    return `${s}…`;
  }

  function placePlayhead() {
    if (!data) { playhead.hidden = true; return; }
    playhead.hidden = false;
    playhead.style.transform = `translateX(${xOf(frame + 0.5)}px)`;
  }

  // Click: the row's marker, and the gap (missing or filled run) under the pointer or the nearest one in the row.
  canvas.addEventListener('click', (e) => {
    if (!data || !api.onPick) return;
    const r = canvas.getBoundingClientRect();
    const x = e.clientX - r.left, y = e.clientY - r.top;
    const row = Math.floor((y - HEAD) / ROW);
    if (row < 0 || row >= order.length) return;
    const m = order[row];
    const f = Math.max(0, Math.min(data.frames - 1, Math.floor(((x - LABEL_W) / (width() - LABEL_W - 8)) * data.frames)));
    const runs = [...data.rows[m].missing, ...data.rows[m].filled];
    let best = null, bestD = Infinity;
    for (const [a, b] of runs) {
      const d = f < a ? a - f : f > b ? f - b : 0;
      if (d < bestD) { bestD = d; best = [a, b]; }
    }
    // Jump to the gap's first frame when the click is on (or near, within 2 % of the trial) a gap; else to the click.
    const near = best && bestD <= Math.max(2, data.frames * 0.02);
    api.onPick(m, near ? best[0] : (x < LABEL_W ? (best ? best[0] : 0) : f), near || x < LABEL_W ? best : null);
  });

  new ResizeObserver(() => { if (data) draw(); }).observe(container);

  const api = {
    stats,
    onPick: null,
    setData({ labels, frames, markers, states, firstFrame = 0 }) {
      data = { labels, frames, markers, firstFrame, rows: computeRuns(states, frames, markers) };
      sort();
      draw();
    },
    clear() { data = null; order = []; draw(); },
    // [{marker, first, last, errorMm}]: the gaps of the last fill with an estimated error (empty: none).
    setErrors(list) {
      errors = new Map();
      for (const g of list || []) (errors.get(g.marker) || errors.set(g.marker, []).get(g.marker)).push(g);
      if (data) draw();
    },
    // The colour each filled run is drawn in: [{marker, first, last, colour}] (for tests).
    filledColours() {
      if (!data) return [];
      return data.rows.flatMap((r, m) => r.filled.map(([a, b]) => {
        const e = (errors.get(m) || []).find((g) => g.first <= a && a <= g.last);
        return { marker: m, first: a, last: b, colour: e ? errorColour(e.errorMm) : colours.filled };
      }));
    },
    setSort(key) { sortKey = key; sort(); draw(); },
    setSelected(m) { selected = m; if (data) draw(); },
    setFrame(f) { frame = f; placePlayhead(); },
    // Scrolls so the marker's row is visible.
    reveal(m) {
      const row = order.indexOf(m);
      if (row < 0) return;
      const y = HEAD + row * ROW;
      if (y < container.scrollTop || y + ROW > container.scrollTop + container.clientHeight) container.scrollTop = y - container.clientHeight / 2;
    },
    get order() { return order.slice(); },
    get rows() { return data ? data.rows : []; },
    rowOf(m) { return order.indexOf(m); },
    geometry: { ROW, LABEL_W, HEAD },
    redraw: draw,
  };
  return api;
}

