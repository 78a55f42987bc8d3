// The selected marker's X, Y and Z over time: measured samples as a line in one colour, filled samples in the
// filled colour, the gap regions shaded (red while missing, orange once filled), and around each filled sample
// whose method estimated its error a band of ±2σ (σ: the 1-σ distance from the truth in mm, the report's
// sigmaMm, drawn on each axis as it is: a conservative band, since one axis's share of a distance is smaller). A
// band reaching farther beyond the samples than the marker's largest motion on any axis is cut at the panel's
// edge, which says so. Canvas only; the visible range can be the whole trial or a window around a gap.
import { prepareCanvas, niceStep } from './canvas.js';

const AXES = ['X', 'Y', 'Z'];
const LEFT = 52, RIGHT = 10, TOP = 6, BOTTOM = 18, GAP = 6;

export function createPlot(container, colours) {
  const canvas = document.createElement('canvas');
  const playhead = document.createElement('div');
  playhead.className = 'playhead';
  playhead.hidden = true;
  container.replaceChildren(canvas, playhead);
  const ctx = canvas.getContext('2d');

  let data = null;         // {points, states, frames, markers, rate, firstFrame, units}
  let marker = -1;
  let range = null;        // [first, last] frame indices shown; null = whole trial
  let frame = 0;
  let uncertainty = [], unitsPerMm = 1;   // [{marker, first, sigmaMm}] of the last fill; trial units per mm
  let sigma = null;                       // the selected marker's σ per frame (trial units), NaN where unknown
  // bandClipped: frames shown whose band runs past a panel's edge; axisRanges: the values at each panel's top and
  // bottom margins, [low, high] per axis.
  const stats = { lastDrawMs: 0, draws: 0, bandSamples: 0, bandClipped: 0, axisRanges: [null, null, null] };

  function sigmaOf(m) {
    if (!data || m < 0 || !uncertainty.some((g) => g.marker === m)) return null;
    const out = new Float32Array(data.frames).fill(NaN);
    for (const g of uncertainty)
      if (g.marker === m) for (let k = 0; k < g.sigmaMm.length && g.first + k < data.frames; k++) out[g.first + k] = g.sigmaMm[k] * unitsPerMm;
    return out;
  }

  let width = 100;          // canvas width in CSS px, measured once per draw (reading layout per point is slow)
  function view() { return range || [0, data ? Math.max(1, data.frames - 1) : 1]; }
  function size() { return [Math.max(100, container.clientWidth), Math.max(80, container.clientHeight)]; }
  function xOf(f) { const [a, b] = view(); return LEFT + ((f - a) / Math.max(1, b - a)) * (width - LEFT - RIGHT); }

  function draw() {
    const t0 = performance.now();
    const [w, h] = size();
    width = w;
    prepareCanvas(canvas, w, h);
    ctx.font = '11px system-ui, sans-serif';
    if (!data || marker < 0) {
      ctx.fillStyle = '#66727f';
      ctx.textAlign = 'center';
      ctx.fillText(data ? 'Select a marker in the gap overview or the 3D view.' : 'No trial loaded.', w / 2, h / 2);
      ctx.textAlign = 'left';
      placePlayhead();
      return;
    }
    const { points, states, markers } = data;
    const [a, b] = view();
    const lo = Math.max(0, Math.floor(a)), hi = Math.min(data.frames - 1, Math.ceil(b));
    const panelH = (h - TOP - BOTTOM - 2 * GAP) / 3;
    // Sample stride: at most about 2 samples per pixel (min/max preserved by drawing every sample when dense is cheap).
    const step = Math.max(1, Math.floor((hi - lo) / ((w - LEFT) * 2)));
    // The samples set each panel's range; the band widens it by at most the marker's largest motion on any axis
    // on each side, so a σ far larger than the motion (a fill nothing holds) cannot flatten the curves. Beyond
    // that the band is cut at the panel's edge and the panel says so.
    // Per axis: the samples' extent and the extent of the samples with their bands, [smin, smax, bmin, bmax].
    const extents = [0, 1, 2].map((axis) => {
      let smin = Infinity, smax = -Infinity, bmin = Infinity, bmax = -Infinity;
      for (let f = lo; f <= hi; f++) {
        const v = points[(f * markers + marker) * 3 + axis];
        if (Number.isNaN(v)) continue;
        const e = sigma && states[f * markers + marker] === 2 && Number.isFinite(sigma[f]) ? 2 * sigma[f] : 0;
        smin = Math.min(smin, v); smax = Math.max(smax, v);
        bmin = Math.min(bmin, v - e); bmax = Math.max(bmax, v + e);
      }
      return [smin, smax, bmin, bmax];
    });
    const reach = Math.max(...extents.map(([smin, smax]) => (Number.isFinite(smin) ? smax - smin : 0)));
    const ranges = extents.map(([smin, smax, bmin, bmax]) => {  // [low, high] shown per axis, before padding
      let vmin = smin, vmax = smax;
      if (!Number.isFinite(vmin)) { vmin = 0; vmax = 1; } else {
        vmin = Math.max(bmin, vmin - reach);
        vmax = Math.min(bmax, vmax + reach);
      }
      if (vmax - vmin < 1e-9) { vmin -= 1; vmax += 1; }
      return [vmin, vmax];
    });
    let band = 0;
    const clipped = new Uint8Array(sigma ? hi - lo + 1 : 0);  // frames whose band is cut at a panel's edge
    for (let axis = 0; axis < 3; axis++) {
      const y0 = TOP + axis * (panelH + GAP);
      let [vmin, vmax] = ranges[axis];
      const pad = (vmax - vmin) * 0.06;
      vmin -= pad; vmax += pad;
      const yOf = (v) => y0 + panelH - ((v - vmin) / (vmax - vmin)) * panelH;
      ctx.fillStyle = '#fafbfc';
      ctx.fillRect(LEFT, y0, w - LEFT - RIGHT, panelH);
      // Gap regions.
      let runStart = -1, runState = 0;
      for (let f = lo; f <= hi + 1; f++) {
        const s = f <= hi ? states[f * markers + marker] : 0;
        if (runStart >= 0 && s !== runState) {
          ctx.fillStyle = runState === 1 ? 'rgba(217,58,58,0.16)' : 'rgba(232,119,14,0.16)';
          ctx.fillRect(xOf(runStart - 0.5), y0, Math.max(1, xOf(f - 0.5) - xOf(runStart - 0.5)), panelH);
          runStart = -1;
        }
        if (s !== 0 && runStart < 0) { runStart = f; runState = s; }
      }
      ctx.strokeStyle = '#d9dde3';
      ctx.strokeRect(LEFT + 0.5, y0 + 0.5, w - LEFT - RIGHT - 1, panelH - 1);
      if (sigma) {
        ctx.save();
        ctx.beginPath();
        ctx.rect(LEFT, y0, w - LEFT - RIGHT, panelH);
        ctx.clip();
        const drawn = drawBand(axis, lo, hi, step, yOf, vmin, vmax, clipped);
        ctx.restore();
        band += drawn.samples;
        if (drawn.clipped) {
          ctx.fillStyle = '#b35c00';
          ctx.textAlign = 'right';
          ctx.fillText('±2σ beyond the plot', w - RIGHT - 6, y0 + 12);
          ctx.textAlign = 'left';
        }
      }
      stats.axisRanges[axis] = [vmin + pad, vmax - pad];
      // Lines: measured, then filled (each segment takes the colour of its later sample's state, so a filled run
      // is drawn joined to the measured samples on both sides).
      for (const want of [0, 2]) {
        ctx.strokeStyle = want === 0 ? colours.measured : colours.filled;
        ctx.lineWidth = want === 0 ? 1.2 : 1.8;
        ctx.beginPath();
        let pen = false;
        for (let f = lo; f <= hi; f += step) {
          const i = f * markers + marker;
          const v = points[i * 3 + axis];
          const s = states[i];
          const prev = f - step >= lo ? states[(f - step) * markers + marker] : s;
          const draws = !Number.isNaN(v) && s !== 1 && (want === 0 ? s === 0 && prev === 0 : s === 2 || prev === 2);
          if (!draws) {
            pen = false;
            // Start the next filled segment at this measured sample so the join is visible.
            if (want === 2 && !Number.isNaN(v) && s === 0) { ctx.moveTo(xOf(f), yOf(v)); pen = true; }
            continue;
          }
          if (pen) ctx.lineTo(xOf(f), yOf(v)); else ctx.moveTo(xOf(f), yOf(v));
          pen = true;
        }
        ctx.stroke();
      }
      ctx.fillStyle = '#1f2933';
      ctx.fillText(AXES[axis], 6, y0 + 12);
      ctx.fillStyle = '#66727f';
      ctx.fillText(fmt(vmax - pad), 6, y0 + 26);
      ctx.fillText(fmt(vmin + pad), 6, y0 + panelH - 4);
    }
    // Time axis in frames of the file.
    ctx.fillStyle = '#66727f';
    const stepF = niceStep((hi - lo) / 6);
    for (let f = Math.ceil(lo / stepF) * stepF; f <= hi; f += stepF) ctx.fillText(String(f + data.firstFrame), xOf(f) - 8, h - 5);
    ctx.fillText(data.units, 6, h - 5);
    stats.bandSamples = band / 3;
    stats.bandClipped = clipped.reduce((n, c) => n + c, 0);
    placePlayhead();
    stats.lastDrawMs = performance.now() - t0;
    stats.draws++;
  }

  // The ±2σ band of each run of filled samples with a σ, as one filled polygon per run (the caller clips it to the
  // panel). Returns the samples drawn and whether some band ran past [low, high], marking those frames in
  // `clipped` (index f − lo).
  function drawBand(axis, lo, hi, step, yOf, low, high, clipped) {
    const { points, states, markers } = data;
    const has = (f) => states[f * markers + marker] === 2 && Number.isFinite(sigma[f]) && !Number.isNaN(points[(f * markers + marker) * 3]);
    let drawn = 0, any = false;
    ctx.fillStyle = 'rgba(232,119,14,0.28)';
    for (let f = lo; f <= hi;) {
      if (!has(f)) { f++; continue; }
      const run = [];
      for (; f <= hi && has(f); f += step) run.push(f);
      const v = (g) => points[(g * markers + marker) * 3 + axis];
      ctx.beginPath();
      run.forEach((g, k) => (k ? ctx.lineTo(xOf(g), yOf(v(g) + 2 * sigma[g])) : ctx.moveTo(xOf(g), yOf(v(g) + 2 * sigma[g]))));
      for (let k = run.length - 1; k >= 0; k--) ctx.lineTo(xOf(run[k]), yOf(v(run[k]) - 2 * sigma[run[k]]));
      ctx.closePath();
      ctx.fill();
      drawn += run.length;
      for (const g of run)
        if (v(g) + 2 * sigma[g] > high || v(g) - 2 * sigma[g] < low) { clipped[g - lo] = 1; any = true; }
    }
    return { samples: drawn, clipped: any };
  }

  function placePlayhead() {
    if (!data || marker < 0) { playhead.hidden = true; return; }
    const [a, b] = view();
    playhead.hidden = frame < a || frame > b;
    playhead.style.transform = `translateX(${xOf(frame)}px)`;
  }

  new ResizeObserver(() => draw()).observe(container);

  return {
    stats,
    setData(d) { data = d; if (range && d && range[1] >= d.frames) range = null; sigma = sigmaOf(marker); draw(); },
    setMarker(m) { marker = m; sigma = sigmaOf(m); draw(); },
    // The last fill's per-frame estimates [{marker, first, sigmaMm: Float32Array}] (empty: none) and the trial's
    // mm per unit.
    setUncertainty(list, mmPerUnit = 1) { uncertainty = list || []; unitsPerMm = 1 / mmPerUnit; sigma = sigmaOf(marker); draw(); },
    // Shows [first, last] with some context either side; null: the whole trial.
    setRange(r) {
      if (!r || !data) { range = null; draw(); return; }
      const len = r[1] - r[0] + 1;
      const pad = Math.max(len * 1.5, data.rate ? data.rate : 50);
      range = [Math.max(0, r[0] - pad), Math.min(data.frames - 1, r[1] + pad)];
      draw();
    },
    get range() { return view(); },
    setFrame(f) { frame = f; placePlayhead(); },
    redraw: draw,
  };
}

function fmt(v) { return Math.abs(v) >= 100 ? v.toFixed(0) : Math.abs(v) >= 1 ? v.toFixed(1) : v.toFixed(3); }
