// The text beside each step of the lesson: plain language, with the section and equation numbers of Gomes,
// Guimarães & Silva (2021). Each function gets the facts of the sample (names and numbers already formatted) and
// returns {title, refs, paragraphs}.

export const STEP_TITLES = [
  'Auxiliary markers',
  'Principle 1: keep the distances',
  'Principle 2: move like a partner',
  'Principle 3: the spheres',
  'The answer',
  'Both directions',
];

// For the step buttons.
export const STEP_SHORT = ['Auxiliaries', 'Distances', 'Partner', 'Spheres', 'Answer', 'Directions'];

export function stepText(step, f) {
  switch (step) {
    case 1: return {
      title: 'Auxiliary markers', refs: '§3.1.1, §3.2.1',
      paragraphs: [
        `${f.label} is missing at frame ${f.frame}. Before filling anything, the filler looks for markers whose distance to ${f.label} hardly changes over the trial: markers on the same body segment, or moving as if they were.`,
        `For every other marker j it measures the distance d_ij in each frame where both are seen, and keeps at most a_thr = ${f.aThr} whose distance varies least (standard deviation below d_thr = ${f.dThr}). These are the auxiliary markers A_i; here ${f.auxCount}: ${f.auxNames}.`,
        'Thicker lines mean steadier distances. The chart shows each distance minus its mean: a flat line is a steady distance. In the shaded gap the distance is unknown (dashed: the distance to where the filler put the marker).',
        `In each frame the filler uses the auxiliaries it can see (R_i(f), §3.2.1). At this frame: ${f.reconNames}.`,
      ],
    };
    case 2: return {
      title: 'Principle 1: keep the distances', refs: 'Eq. 5',
      paragraphs: [
        `For each marker j of R_i(f), the distances d_ij over the frames this pass has been through (before this one going forwards, after it going backwards) have a mean μ and a standard deviation σ. The filler wants the new distance to be as typical as possible.`,
        'It minimises the probability P(−z ≤ Z ≤ z) with z = (d_ij − μ)/σ (Eq. 5): the shaded area under each normal curve. The area is zero when the distance equals its mean, and grows as the estimate moves away.',
        `The translucent shells around each marker lie at μ − σ and μ + σ (drawn where they pass the estimate): the estimate should sit between them for every j at once. σ is often a millimetre or less, so the close-up shows the pairs apart. Shown for the ${f.direction} pass, whose estimate is the orange point.`,
      ],
    };
    case 3: return {
      title: 'Principle 2: move like a partner', refs: 'Eqs. 6–8',
      paragraphs: f.hasDonor ? [
        `Among R_i(f), the donor h is the marker whose speed is the steadiest multiple of ${f.label}'s speed (the lowest σ of the ratio ‖v_i‖/‖v_h‖ over the frames this pass has been through). Here h = ${f.donor}; the ratio is ${f.ratio}.`,
        `The donor's velocity (yellow arrow) times the mean ratio gives ${f.label}'s velocity (Eq. 6, violet arrow). One frame of that motion from where the pass had the marker one frame before gives the predicted point pp_i (Eq. 7, violet point).`,
        `The filler pulls the estimate towards pp_i, less firmly when the ratio varies a lot: Eq. 8 divides the distance d_ipp by ‖v_h‖ · σ · dt. ${f.close ? 'In this close-up the arrows are one frame of motion, both drawn from where the marker was.' : 'Arrows are drawn as the distance covered in 0.1 s; the close-up shows one frame of it.'}`,
      ] : [
        `At this frame the ${f.direction} pass has no donor for ${f.label} (no marker of R_i(f) with a usable velocity ratio), so principle 2 adds no term here; the other two principles decide.`,
      ],
    };
    case 4: return {
      title: 'Principle 3: the spheres', refs: 'Eq. 9',
      paragraphs: [
        `Each marker j of R_i(f) defines a sphere around it whose radius is the distance ${f.label} usually keeps from it (μ); the view shows the part of each sphere near the estimate.`,
        'The point of each sphere nearest to the estimate is its projection p_sij (small points). The filler minimises the distance d_ips from the estimate to each projection, divided by the sphere\'s radius (Eq. 9), so larger spheres pull less hard.',
        'The estimate ends up where the spheres (nearly) meet. The chart gives each projection\'s distance from the estimate.',
      ],
    };
    case 5: return {
      title: 'The answer', refs: '§3.1.2 (Eqs. 1–4), §3.2.2',
      paragraphs: [
        `The unscented Kalman filter (Eqs. 1–4) predicts where ${f.label} goes from its own recent motion: that is the starting guess (cyan). The least-squares solver (Levenberg–Marquardt as Ceres's TinySolver runs it, with the soft-L1 loss the paper used) moves it step by step (white path) to where the terms of Eqs. 5, 8 and 9 are smallest together: the ${f.direction} pass's estimate.`,
        f.truthKnown ? `The true position (green) was measured and removed for this lesson, so the error is known: ${f.error} for the final estimate, which fuses both passes (step 6).` : 'This sample was never measured, so its true position is unknown: the lesson shows where the filler puts it and why, but no error.',
        'Switch principles off to see what each contributes: the worker solves this frame again with only the principles left on, from the same starting guess (magenta point).',
      ],
    };
    case 6: return {
      title: 'Both directions', refs: '§3.3, §4.3',
      paragraphs: f.only ? [
        `The filler normally runs through the trial twice, forwards and backwards, and blends the two estimates across a gap with sigmoid weights. ${f.edge ? `This gap touches the ${f.edge} frame, so only the ${f.only} pass reaches it (§3.3: a pass starts from complete frames on the other side).` : `Here only the ${f.only} pass fills this gap (the option bidirectional is off, or the other pass could not reach it).`}`,
        `Its estimate is written as it is: the ${f.only} weight is 1 in every frame of the gap, and the orange fused path is the ${f.only} pass itself.`,
      ] : [
        'The filler runs through the trial twice: forwards (blue) from the frames before the gap, and backwards (red) from the frames after it. Each pass is surest where it enters the gap and less sure the further in it gets.',
        'The two estimates are blended with sigmoid weights: near the start of the gap the forward estimate counts most, near the end the backward one. The orange path is the blend that is written into the trial.',
        `At frame ${f.frame} the backward estimate has weight ${f.weight}, the forward one ${f.weightForward}.${f.truthKnown ? ' The translucent green path is the truth.' : ''}`,
      ],
    };
    default: return { title: '', refs: '', paragraphs: [] };
  }
}
