// Side-panel content: the fill options form (from the engine's option table), the fill report and the
// validation results (the RMSE table of Table 4 in Gomes et al. 2021, and a per-method chart).
import { prepareCanvas } from './canvas.js';

const el = (tag, props = {}, ...kids) => {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...kids.filter((k) => k !== null && k !== undefined));
  return e;
};

function appliesTo(option, method) {
  const m = String(option.methods || 'all').split(/[,\s]+/);
  return option.name !== 'method' && (m.includes('all') || m.includes(method));
}

function asBool(v) { return v === true || v === 'true' || v === '1' || v === 1; }

// One input per option read by `method`, filled with the engine's default.
export function renderOptions(container, options, method) {
  container.replaceChildren();
  const shown = options.filter((o) => appliesTo(o, method));
  if (!shown.length) { container.append(el('p', { className: 'muted small-text', textContent: 'This method has no options.' })); return; }
  for (const o of shown) {
    const id = `opt-${o.name}`;
    let input;
    if (o.type === 'bool') input = el('input', { type: 'checkbox', id, checked: asBool(o.default) });
    else if (o.type === 'int' || o.type === 'unsigned' || o.type === 'double') {
      input = el('input', { type: 'number', id, value: String(o.default ?? ''), step: o.type === 'double' ? 'any' : '1' });
      if (o.type === 'unsigned') input.min = '0';
    } else input = el('input', { type: 'text', id, value: String(o.default ?? '') });
    input.dataset.option = o.name;
    container.append(el('div', { className: 'option' },
      el('label', { htmlFor: id, textContent: o.name.replace(/_/g, ' ') }), input,
      el('div', { className: 'desc', textContent: o.description || '' })));
  }
}

// The options as FillOptions fields by name, typed as the table says. Values equal to the default are sent too:
// the engine validates them and names the field in its message when one is wrong.
export function readOptions(container, options, method) {
  const out = {};
  for (const o of options.filter((x) => appliesTo(x, method))) {
    const input = container.querySelector(`[data-option="${o.name}"]`);
    if (!input) continue;
    if (o.type === 'bool') out[o.name] = input.checked;
    else if (o.type === 'int' || o.type === 'unsigned' || o.type === 'double') out[o.name] = input.value.trim() === '' ? NaN : Number(input.value);
    else out[o.name] = input.value;
  }
  return out;
}

// The samples a fill left missing, by reason (from each gap's `left` stretches): [{reason, samples, gaps}], the most
// samples first. What the one-line message and the report's summary say.
export function leftByReason(report) {
  const by = new Map();
  for (const g of (report && report.gaps) || []) {
    const inGap = new Map();
    for (const s of g.left || []) inGap.set(s.reason, (inGap.get(s.reason) || 0) + s.last - s.first + 1);
    for (const [reason, samples] of inGap) {
      const r = by.get(reason) || { reason, samples: 0, gaps: 0 };
      r.samples += samples;
      r.gaps += 1;
      by.set(reason, r);
    }
  }
  return [...by.values()].sort((a, b) => b.samples - a.samples);
}

// A gap's estimated error in mm: the method's own figure (auto's expected RMSE), else the root mean square of the
// per-frame 1-σ estimates over the frames that have one; NaN when there is neither.
export function gapErrorMm(g) {
  if (Number.isFinite(g.estimatedErrorMm)) return g.estimatedErrorMm;
  let sum = 0, n = 0;
  for (const v of g.sigmaMm || []) if (Number.isFinite(v)) { sum += v * v; n++; }
  return n ? Math.sqrt(sum / n) : NaN;
}

// The fill report: totals, then one row per gap (marker, frames, status, why not filled).
export function renderReport(container, report, labels = [], summary = null) {
  container.replaceChildren();
  if (!report) return;
  const first = summary ? summary.firstFrame || 0 : 0;
  const gaps = report.gaps || [];
  const notFilled = gaps.filter((g) => g.status !== 'filled');
  container.append(el('p', {},
    el('b', { textContent: `${report.samplesFilled} of ${report.samplesMissing} missing samples filled` }),
    ` with ${report.method} in ${Number(report.seconds).toFixed(2)} s; ${gaps.length - notFilled.length} of ${gaps.length} gaps filled completely.`));
  const left = leftByReason(report);
  if (left.length)
    container.append(el('p', { className: 'status-not' },
      `Left missing: ${left.map((l) => `${l.samples} sample${l.samples === 1 ? '' : 's'} in ${l.gaps} gap${l.gaps === 1 ? '' : 's'}: ${l.reason}`).join('; ')}`));
  for (const n of report.notes || []) container.append(el('p', { className: 'muted', textContent: n }));
  // One line per gap: its status, and the frames the engine left missing with the reason for each.
  const stretches = (g) => (g.left || []).map((s) => `${s.first + first}–${s.last + first}: ${s.reason}`).join('; ');
  const rows = gaps.map((g) => el('tr', { title: g.reason || '' },
    el('td', { textContent: labels[g.marker] ?? String(g.marker) }),
    el('td', { className: 'num', textContent: `${g.first + first}–${g.last + first}` }),
    el('td', { className: 'num', textContent: String(g.last - g.first + 1) }),
    el('td', { className: g.status === 'filled' ? 'status-filled' : g.status === 'not filled' ? 'status-not' : 'status-partly',
      textContent: g.status }),
    el('td', { className: 'num error', textContent: Number.isFinite(gapErrorMm(g)) ? `±${gapErrorMm(g).toFixed(1)}` : '–' }),
    el('td', { className: 'left', textContent: stretches(g) })));
  container.append(el('div', { className: 'scroll' }, el('table', {},
    el('thead', {}, el('tr', {}, ...['marker', 'frames', 'length', 'status', 'error (mm)', 'left missing'].map((h, i) => el('th', {
      className: i === 1 || i === 2 || i === 4 ? 'num' : '', textContent: h,
      title: i === 4 ? 'The estimated error of the fill: the method\'s expected RMSE, or the RMS of its per-frame 1-σ estimate' : '' })))),
    el('tbody', {}, ...rows))));
}

// The summary table (mean, median, SD, IQR, min, max of the per-gap RMSE, in mm) and a chart of the mean RMSE
// per method and gap length.
export function renderEvaluation(container, evaluation) {
  container.replaceChildren();
  if (!evaluation) return;
  const { summary = [], rows = [] } = evaluation;
  const stats = ['mean', 'median', 'sd', 'iqr', 'min', 'max'];
  const fmt = (v) => (Number.isFinite(v) ? v.toFixed(1) : '–');
  container.append(el('p', {}, el('b', { textContent: 'RMSE per method (mm)' }), ` over ${rows.length} knock-out fills.`));
  container.append(el('table', { className: 'evaluation-table' },
    el('thead', {}, el('tr', {}, el('th', { textContent: '' }), ...summary.map((s) => el('th', { className: 'num', textContent: s.method })))),
    el('tbody', {}, ...stats.map((k) => el('tr', {}, el('td', { textContent: k === 'sd' ? 'SD' : k === 'iqr' ? 'IQR' : k[0].toUpperCase() + k.slice(1) }),
      ...summary.map((s) => el('td', { className: 'num', textContent: fmt(s[k]) })))))));
  for (const n of evaluation.notes || []) container.append(el('p', { className: 'muted', textContent: n }));
  const unfilled = rows.filter((r) => r.unfilled > 0);
  if (unfilled.length) container.append(el('p', { className: 'muted', textContent: `${unfilled.length} fills left samples missing (counted at the penalty the engine applies).` }));
  const canvas = el('canvas');
  container.append(canvas);
  requestAnimationFrame(() => {
    drawEvaluationChart(canvas, rows, summary.map((s) => s.method));
    container.scrollIntoView({ block: 'nearest' });
  });
}

const PALETTE = ['#1f6feb', '#e8770e', '#1a7f37', '#8250df', '#d93a3a', '#6e7781', '#bf8700'];

function drawEvaluationChart(canvas, rows, methods) {
  const w = canvas.clientWidth || 300, h = canvas.clientHeight || 170;
  const ctx = prepareCanvas(canvas, w, h);
  ctx.font = '10px system-ui, sans-serif';
  const lengths = [...new Set(rows.map((r) => r.length))].sort((a, b) => a - b);
  const mean = (m, l) => { const v = rows.filter((r) => r.method === m && r.length === l && Number.isFinite(r.rmseMarkerMm)).map((r) => r.rmseMarkerMm); return v.length ? v.reduce((a, b) => a + b, 0) / v.length : NaN; };
  const values = methods.map((m) => lengths.map((l) => mean(m, l)));
  const vmax = Math.max(1e-9, ...values.flat().filter(Number.isFinite));
  const L = 34, B = 28, T = 6;
  const groupW = (w - L - 4) / Math.max(1, lengths.length);
  const barW = Math.max(2, (groupW - 8) / Math.max(1, methods.length));
  // A log scale would hide the differences that matter for the methods that work; clip very large bars instead.
  const cap = Math.min(vmax, 5 * median(values.flat().filter(Number.isFinite)) || vmax);
  const yOf = (v) => T + (h - T - B) * (1 - Math.min(v, cap) / cap);
  ctx.strokeStyle = '#d9dde3';
  ctx.fillStyle = '#66727f';
  for (let k = 0; k <= 4; k++) {
    const v = (cap * k) / 4, y = yOf(v);
    ctx.beginPath(); ctx.moveTo(L, y); ctx.lineTo(w, y); ctx.stroke();
    ctx.fillText(v.toFixed(0), 2, y + 3);
  }
  lengths.forEach((l, gi) => {
    const x0 = L + gi * groupW + 4;
    methods.forEach((m, mi) => {
      const v = values[mi][gi];
      if (!Number.isFinite(v)) return;
      ctx.fillStyle = PALETTE[mi % PALETTE.length];
      ctx.fillRect(x0 + mi * barW, yOf(v), barW - 1, h - B - yOf(v));
      if (v > cap) { ctx.fillStyle = '#1f2933'; ctx.fillText('↑', x0 + mi * barW, T + 8); }
    });
    ctx.fillStyle = '#1f2933';
    ctx.fillText(`${l} fr`, x0 + groupW / 2 - 12, h - B + 11);
  });
  let lx = L;
  methods.forEach((m, mi) => {
    ctx.fillStyle = PALETTE[mi % PALETTE.length];
    ctx.fillRect(lx, h - 10, 8, 8);
    ctx.fillStyle = '#1f2933';
    ctx.fillText(m, lx + 10, h - 3);
    lx += ctx.measureText(m).width + 22;
  });
}

function median(v) { if (!v.length) return 0; const s = [...v].sort((a, b) => a - b); return s[s.length >> 1]; }
