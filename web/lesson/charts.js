// The lesson's 2D charts on a canvas: a line chart over frames (distances, ratios, weights, errors), the normal
// curves of principle 1 with the probability Eq. 5 minimises shaded, and a bar chart. Each draw function sizes the
// canvas to its box and returns what it drew (series and bar counts) for the state the tests read.
import { prepareCanvas, niceStep } from '../canvas.js';

const INK = '#1f2933', MUTED = '#66727f', GRID = '#e3e7ec';
const FONT = '12px system-ui, sans-serif';

function box(canvas) {
  const r = canvas.parentElement.getBoundingClientRect();
  return [Math.max(160, Math.floor(r.width)), Math.max(120, Math.floor(r.height))];
}

function fmt(v) {
  const a = Math.abs(v);
  return a >= 100 ? v.toFixed(0) : a >= 10 ? v.toFixed(1) : a >= 1 ? v.toFixed(2) : v.toFixed(3);
}

// series: [{name, colour, values: number[] (NaN = no value), width, dash}], x from x0 (frame of values[0]).
// shade: [{from, to, colour, label}] frame ranges; mark: a frame to draw a vertical line at; yLabel; legend.
export function lineChart(canvas, { x0 = 0, series, shade = [], mark = null, yLabel = '', xLabel = 'frame', yRange = null, legend = true }) {
  const [w, h] = box(canvas);
  const ctx = prepareCanvas(canvas, w, h);
  ctx.font = FONT;
  const L = 64, R = 10, B = 30;
  // The legend wraps onto as many lines as it needs.
  const legendLines = [];
  if (legend) {
    let line = [], x = L;
    for (const s of series.filter((q) => q.name)) {
      const wd = 26 + ctx.measureText(s.name).width;
      if (line.length && x + wd > w - R) { legendLines.push(line); line = []; x = L; }
      line.push([s, x]);
      x += wd;
    }
    if (line.length) legendLines.push(line);
  }
  const T = 8 + 15 * legendLines.length;
  const n = Math.max(1, ...series.map((s) => s.values.length));
  let lo = Infinity, hi = -Infinity;
  for (const s of series) for (const v of s.values) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (yRange) [lo, hi] = yRange;
  if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
  if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
  const pad = (hi - lo) * 0.08;
  lo -= pad; hi += pad;
  const xOf = (i) => L + (i / Math.max(1, n - 1)) * (w - L - R);
  const yOf = (v) => T + (1 - (Math.min(hi, Math.max(lo, v)) - lo) / (hi - lo)) * (h - T - B);
  for (const s of shade) {
    ctx.fillStyle = s.colour;
    ctx.fillRect(xOf(s.from - x0 - 0.5), T, Math.max(2, xOf(s.to - x0 + 0.5) - xOf(s.from - x0 - 0.5)), h - T - B);
  }
  // Axes and ticks.
  ctx.strokeStyle = GRID;
  ctx.fillStyle = MUTED;
  const yStep = niceStepReal((hi - lo) / 4);
  const decimals = Math.max(0, -Math.floor(Math.log10(yStep) + 1e-9));
  ctx.textAlign = 'right';
  for (let v = Math.ceil(lo / yStep) * yStep; v <= hi; v += yStep) {
    ctx.beginPath(); ctx.moveTo(L, yOf(v)); ctx.lineTo(w - R, yOf(v)); ctx.stroke();
    ctx.fillText((Math.abs(v) < yStep / 1e6 ? 0 : v).toFixed(decimals), L - 5, yOf(v) + 4);
  }
  ctx.textAlign = 'left';
  const xStep = niceStep(n / 6);
  for (let i = Math.ceil(x0 / xStep) * xStep - x0; i < n; i += xStep) ctx.fillText(String(i + x0), xOf(i) - 10, h - B + 14);
  ctx.fillText(xLabel, w - R - ctx.measureText(xLabel).width, h - 3);
  ctx.save(); ctx.translate(11, T + (h - T - B) / 2); ctx.rotate(-Math.PI / 2); ctx.textAlign = 'center';
  ctx.fillText(yLabel, 0, 0); ctx.restore();
  ctx.strokeStyle = '#c3cad3';
  ctx.strokeRect(L + 0.5, T + 0.5, w - L - R - 1, h - T - B - 1);
  let drawn = 0;
  for (const s of series) {
    ctx.strokeStyle = s.colour;
    ctx.lineWidth = s.width || 1.6;
    ctx.setLineDash(s.dash || []);
    ctx.beginPath();
    let pen = false, any = false;
    s.values.forEach((v, i) => {
      if (!Number.isFinite(v)) { pen = false; return; }
      if (pen) ctx.lineTo(xOf(i), yOf(v)); else ctx.moveTo(xOf(i), yOf(v));
      pen = true; any = true;
    });
    ctx.stroke();
    if (any) drawn++;
  }
  ctx.setLineDash([]);
  ctx.lineWidth = 1;
  if (mark !== null) {
    ctx.strokeStyle = INK;
    ctx.beginPath(); ctx.moveTo(xOf(mark - x0), T); ctx.lineTo(xOf(mark - x0), h - B); ctx.stroke();
  }
  legendLines.forEach((line, k) => {
    for (const [s, x] of line) {
      ctx.fillStyle = s.colour;
      ctx.fillRect(x, 7 + 15 * k, 14, 4);
      ctx.fillStyle = INK;
      ctx.fillText(s.name, x + 18, 13 + 15 * k);
    }
  });
  return { series: drawn };
}

function niceStepReal(raw) {
  const p = 10 ** Math.floor(Math.log10(raw));
  for (const k of [1, 2, 5, 10]) if (raw <= k * p) return k * p;
  return 10 * p;
}

// items: [{name, colour, mean, sd, distance, probability}]: one panel per item, N(μ, σ) with the engine's
// P(−|z| ≤ Z ≤ |z|) of Eq. 5 (z = (d − μ)/σ) shaded.
export function normalCurves(canvas, items, units = 'mm') {
  const [w, h] = box(canvas);
  const ctx = prepareCanvas(canvas, w, h);
  ctx.font = FONT;
  const cols = Math.min(2, Math.max(1, items.length)), rows = Math.max(1, Math.ceil(items.length / cols));
  const pw = w / cols, ph = h / rows;
  items.forEach((it, k) => {
    const ox = (k % cols) * pw, oy = Math.floor(k / cols) * ph;
    const z = it.sd > 0 ? (it.distance - it.mean) / it.sd : 0, { probability } = it;
    const zMax = Math.max(3.2, Math.min(8, Math.abs(z) + 0.6));
    const L = ox + 8, R = ox + pw - 8, T = oy + 34, B = oy + ph - 20;
    const xOf = (zz) => L + ((zz + zMax) / (2 * zMax)) * (R - L);
    const pdf = (zz) => Math.exp(-zz * zz / 2);
    const yOf = (p) => B - p * (B - T);
    // Shaded: P(−|z| ≤ Z ≤ |z|).
    const za = Math.min(Math.abs(z), zMax);
    ctx.fillStyle = it.colour + '55';
    ctx.beginPath();
    ctx.moveTo(xOf(-za), B);
    for (let s = -za; s <= za; s += za / 40 || 1) ctx.lineTo(xOf(s), yOf(pdf(s)));
    ctx.lineTo(xOf(za), yOf(pdf(za)));
    ctx.lineTo(xOf(za), B);
    ctx.closePath();
    ctx.fill();
    ctx.strokeStyle = INK;
    ctx.lineWidth = 1.4;
    ctx.beginPath();
    for (let s = -zMax; s <= zMax; s += zMax / 60) { const x = xOf(s), y = yOf(pdf(s)); if (s === -zMax) ctx.moveTo(x, y); else ctx.lineTo(x, y); }
    ctx.stroke();
    ctx.strokeStyle = '#c3cad3';
    ctx.beginPath(); ctx.moveTo(L, B); ctx.lineTo(R, B); ctx.stroke();
    // μ − σ, μ, μ + σ and the estimate's distance.
    ctx.fillStyle = MUTED;
    for (const [zz, t] of [[-1, '−σ'], [0, 'μ'], [1, '+σ']]) {
      ctx.beginPath(); ctx.moveTo(xOf(zz), B); ctx.lineTo(xOf(zz), B + 4); ctx.stroke();
      ctx.fillText(t, xOf(zz) - 6, B + 15);
    }
    ctx.strokeStyle = it.colour;
    ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(xOf(Math.max(-zMax, Math.min(zMax, z))), T - 4); ctx.lineTo(xOf(Math.max(-zMax, Math.min(zMax, z))), B); ctx.stroke();
    ctx.lineWidth = 1;
    ctx.fillStyle = INK;
    ctx.font = `600 ${FONT}`;
    ctx.fillText(it.name, L, oy + 14);
    ctx.font = FONT;
    ctx.fillText(`  μ ${fmt(it.mean)} ± ${fmt(it.sd)} ${units}`, L + ctx.measureText(it.name).width, oy + 14);
    ctx.fillStyle = MUTED;
    ctx.fillText(`d ${fmt(it.distance)} · z ${z.toFixed(2)} · P ${probability.toFixed(3)}`, L, oy + 28);
  });
  return { curves: items.length };
}

// bars: [{name, colour, value}] horizontal bars with their values; unit after the numbers.
export function barChart(canvas, bars, { unit = '', title = '' } = {}) {
  const [w, h] = box(canvas);
  const ctx = prepareCanvas(canvas, w, h);
  ctx.font = FONT;
  const T = title ? 22 : 6, rowH = Math.min(26, (h - T - 4) / Math.max(1, bars.length));
  const labelW = Math.min(150, Math.max(60, ...bars.map((b) => ctx.measureText(b.name).width + 10)));
  const max = Math.max(1e-12, ...bars.map((b) => (Number.isFinite(b.value) ? Math.abs(b.value) : 0)));
  if (title) { ctx.fillStyle = INK; ctx.fillText(title, 4, 14); }
  bars.forEach((b, k) => {
    const y = T + k * rowH;
    ctx.fillStyle = INK;
    ctx.fillText(b.name, 4, y + rowH / 2 + 4);
    const bw = Number.isFinite(b.value) ? (Math.abs(b.value) / max) * (w - labelW - 90) : 0;
    ctx.fillStyle = b.colour;
    ctx.fillRect(labelW, y + 4, Math.max(1, bw), rowH - 8);
    ctx.fillStyle = MUTED;
    ctx.fillText(Number.isFinite(b.value) ? `${fmt(b.value)}${unit}` : 'none', labelW + bw + 6, y + rowH / 2 + 4);
  });
  return { bars: bars.length };
}
