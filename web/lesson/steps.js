// The steps of the lesson, in order: what each says (plain language, with the section and equation numbers of
// Gomes, Guimarães & Silva 2021), what the view must hold, and what it draws. Adding a step is one entry here.
//
// Each step: title, short (its button), refs, and
//  - view: 'body' or 'close' (fixed), or false / true (the body or the close-up, millimetres around the estimate,
//    first; the user may switch); bodyRadiusMm: the least the body view shows around the estimate;
//  - usesPass: steps 2–5 show one pass (forward or backward, chosen at the top) and need its explanation `d`;
//  - principles: the principle toggles are shown;
//  - text(f): the paragraphs, from the sample's facts (names and numbers already formatted: lesson.js, render);
//  - focus(c): the points the view must hold besides the estimate; draw(c): draws into the scene, the charts
//    and the facts. `c` is the drawing context lesson.js's render builds (the reply r, the pass d, the scene sc,
//    counters for state.elements, …).
import { lineChart, normalCurves, barChart } from './charts.js';
import { sub, norm, dist, towards } from './vec.js';

export const PALETTE = ['#4cc9f0', '#f72585', '#b5e48c', '#ffd166', '#c77dff', '#06d6a0', '#ff8c42', '#8ecae6', '#e9c46a', '#a8dadc'];
export const C = { estimate: '#ff8c1a', truth: '#2ecc71', ukf: '#22d3ee', path: '#f5f7fa', resolved: '#ff4fd8', donor: '#ffd23f',
  predicted: '#b388ff', forward: '#4e9cff', backward: '#ff5a5a', markers: '#8796a8', bone: '#5d6b7a' };
const SUBSETS = ['123', '12', '13', '23', '1', '2', '3'];

export const STEPS = [
  {
    title: 'Auxiliary markers', short: 'Auxiliaries', refs: '§3.1.1, §3.2.1',
    view: 'body', bodyRadiusMm: 150, usesPass: false, principles: false,
    text: (f) => ([
        `${f.label} is missing at frame ${f.frame}. Before filling anything, the filler looks for markers whose distance to ${f.label} hardly changes over the trial: markers on the same body segment, or moving as if they were.`,
        `For every other marker j it measures the distance d_ij in each frame where both are seen, and keeps at most a_thr = ${f.aThr} whose distance varies least (standard deviation below d_thr = ${f.dThr}). These are the auxiliary markers A_i; here ${f.auxCount}: ${f.auxNames}.`,
        'Thicker lines mean steadier distances. The chart shows each distance minus its mean: a flat line is a steady distance. In the shaded gap the distance is unknown (dashed: the distance to where the filler put the marker).',
        `In each frame the filler uses the auxiliaries it can see (R_i(f), §3.2.1). At this frame: ${f.reconNames}.`,
      ]),
    focus: ({ r, pos }) => r.auxiliary.map((a) => pos(a.marker, r.frame)),
    draw(c) {
      const { r, sc, trial, count, addLegend, canvas, charts, F, pos, colourOf, fmtMm, u } = c;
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
    },
  },
  {
    title: 'Principle 1: keep the distances', short: 'Distances', refs: 'Eq. 5',
    view: false, bodyRadiusMm: 150, usesPass: true, principles: false,
    text: (f) => ([
        `For each marker j of R_i(f), the distances d_ij over the frames this pass has been through (before this one going forwards, after it going backwards) have a mean μ and a standard deviation σ. The filler wants the new distance to be as typical as possible.`,
        'It minimises the probability P(−z ≤ Z ≤ z) with z = (d_ij − μ)/σ (Eq. 5): the shaded area under each normal curve. The area is zero when the distance equals its mean, and grows as the estimate moves away.',
        `The translucent shells around each marker lie at μ − σ and μ + σ (drawn where they pass the estimate): the estimate should sit between them for every j at once. σ is often a millimetre or less, so the close-up shows the pairs apart. Shown for the ${f.direction} pass, whose estimate is the orange point.`,
      ]),
    focus: ({ d, close }) => (close ? d.reconstruction.map((j) => d.estimate.map((v) => v + 4 * Math.max(j.sd, Math.abs(j.distance - j.mean))))
      : d.reconstruction.map((j) => j.position)),
    draw(c) {
      const { d, sc, close, radius, count, addLegend, canvas, charts, F, colourOf, u } = c;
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
        items.push({ name: j.label, colour, mean: j.mean, sd: j.sd, distance: j.distance, probability: Math.abs(j.residualP1) });  // Eq. 5, the engine's
      }
      addLegend(PALETTE[1], 'shells: μ − σ and μ + σ of each distance');
      charts.normal = normalCurves(canvas('curves'), items, u()).curves;
      count('normalCurve', charts.normal);
      const ps = items.map((it) => it.probability);
      F['R_i(f)'] = `${d.reconstruction.map((j) => j.label).join(', ')}${d.condition2 ? ' (condition 2: may include missing markers, §3.2.1)' : ''}`;
      F['Largest P (Eq. 5)'] = ps.length ? Math.max(...ps).toFixed(3) : '–';
    },
  },
  {
    title: 'Principle 2: move like a partner', short: 'Partner', refs: 'Eqs. 6–8',
    view: false, bodyRadiusMm: 150, usesPass: true, principles: false,
    text: (f) => (f.hasDonor ? [
        `Among R_i(f), the donor h is the marker whose speed is the steadiest multiple of ${f.label}'s speed (the lowest σ of the ratio ‖v_i‖/‖v_h‖ over the frames this pass has been through). Here h = ${f.donor}; the ratio is ${f.ratio}.`,
        `The donor's velocity (yellow arrow) times the mean ratio gives ${f.label}'s velocity (Eq. 6, violet arrow). One frame of that motion from where the pass had the marker one frame before gives the predicted point pp_i (Eq. 7, violet point).`,
        `The filler pulls the estimate towards pp_i, less firmly when the ratio varies a lot: Eq. 8 divides the distance d_ipp by ‖v_h‖ · σ · dt. ${f.close ? 'In this close-up the arrows are one frame of motion, both drawn from where the marker was.' : 'Arrows are drawn as the distance covered in 0.1 s; the close-up shows one frame of it.'}`,
      ] : [
        `At this frame the ${f.direction} pass has no donor for ${f.label} (no marker of R_i(f) with a usable velocity ratio), so principle 2 adds no term here; the other two principles decide.`,
      ]),
    focus: ({ r, d, close, pos, previousOf, state }) => {
      if (!d.donor) return [];
      if (close) return [d.donor.predicted, previousOf(r, state.direction)];
      const hp = (d.reconstruction.find((j) => j.marker === d.donor.marker) || {}).position || pos(d.donor.marker, r.frame);
      return [hp, d.donor.predicted, hp && hp.map((v, k) => v + d.donor.velocity[k] * 0.1)];
    },
    draw(c) {
      const { r, d, sc, close, trial, state, count, addLegend, canvas, charts, F, pos, fmtMm, mmPerUnit, previousOf } = c;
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
    },
  },
  {
    title: 'Principle 3: the spheres', short: 'Spheres', refs: 'Eq. 9',
    view: true, bodyRadiusMm: 150, usesPass: true, principles: false,
    text: (f) => ([
        `Each marker j of R_i(f) defines a sphere around it whose radius is the distance ${f.label} usually keeps from it (μ); the view shows the part of each sphere near the estimate.`,
        'The point of each sphere nearest to the estimate is its projection p_sij (small points). The filler minimises the distance d_ips from the estimate to each projection, divided by the sphere\'s radius (Eq. 9), so larger spheres pull less hard.',
        'The estimate ends up where the spheres (nearly) meet. The chart gives each projection\'s distance from the estimate.',
      ]),
    focus: ({ d, close }) => (close ? d.reconstruction.map((j) => d.estimate.map((v, k) => v + 4 * (j.projection[k] - v)))
      : d.reconstruction.map((j) => j.position)),
    draw(c) {
      const { d, sc, close, radius, count, addLegend, canvas, charts, colourOf, mmPerUnit } = c;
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
    },
  },
  {
    title: 'The answer', short: 'Answer', refs: '§3.1.2 (Eqs. 1–4), §3.2.2',
    view: 'close', bodyRadiusMm: 150, usesPass: true, principles: true,
    text: (f) => ([
        `The unscented Kalman filter (Eqs. 1–4) predicts where ${f.label} goes from its own recent motion: that is the starting guess (cyan). The least-squares solver (Levenberg–Marquardt as Ceres's TinySolver runs it, with the soft-L1 loss the paper used) moves it step by step (white path) to where the terms of Eqs. 5, 8 and 9 are smallest together: the ${f.direction} pass's estimate.`,
        f.truthKnown ? `The true position (green) was measured and removed for this lesson, so the error is known: ${f.error} for the final estimate, which fuses both passes (step 6).` : 'This sample was never measured, so its true position is unknown: the lesson shows where the filler puts it and why, but no error.',
        'Switch principles off to see what each contributes: the worker solves this frame again with only the principles left on, from the same starting guess (magenta point).',
      ]),
    focus: ({ r, d, state }) => [d.ukf, ...d.iterates, r.truth, state.resolved && state.resolved[state.direction]],
    draw(c) {
      const { r, d, sc, state, count, addLegend, canvas, charts, F, fmtMm, u, mmPerUnit, toggles } = c;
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
    },
  },
  {
    title: 'Both directions', short: 'Directions', refs: '§3.3, §4.3',
    view: false, bodyRadiusMm: 40, usesPass: false, principles: false,
    text: (f) => (f.only ? [
        `The filler normally runs through the trial twice, forwards and backwards, and blends the two estimates across a gap with sigmoid weights. ${f.edge ? `This gap touches the ${f.edge} frame, so only the ${f.only} pass reaches it (§3.3: a pass starts from complete frames on the other side).` : `Here only the ${f.only} pass fills this gap (the option bidirectional is off, or the other pass could not reach it).`}`,
        `Its estimate is written as it is: the ${f.only} weight is 1 in every frame of the gap, and the orange fused path is the ${f.only} pass itself.`,
      ] : [
        'The filler runs through the trial twice: forwards (blue) from the frames before the gap, and backwards (red) from the frames after it. Each pass is surest where it enters the gap and less sure the further in it gets.',
        'The two estimates are blended with sigmoid weights: near the start of the gap the forward estimate counts most, near the end the backward one. The orange path is the blend that is written into the trial.',
        `At frame ${f.frame} the backward estimate has weight ${f.weight}, the forward one ${f.weightForward}.${f.truthKnown ? ' The translucent green path is the truth.' : ''}`,
      ]),
    focus: ({ r, close }) => (close ? [r.forward && r.forward.estimate, r.backward && r.backward.estimate, r.truth]
      : [...r.fusion.forward, ...r.fusion.backward, ...r.fusion.fused]),
    draw(c) {
      const { r, sc, trial, state, count, addLegend, canvas, charts, F, pos, mmPerUnit } = c;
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
    },
  },
];
