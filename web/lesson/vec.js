// Small vector helpers of the lesson's drawings: points are [x, y, z] in the trial's units.
export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const norm = (a) => Math.hypot(a[0], a[1], a[2]);
export const dist = (a, b) => norm(sub(a, b));
export const mix = (a, b, w) => [a[0] * (1 - w) + b[0] * w, a[1] * (1 - w) + b[1] * w, a[2] * (1 - w) + b[2] * w];
// The point `length` from a towards b.
export const towards = (a, b, length) => { const v = sub(b, a), n = norm(v) || 1; return a.map((x, k) => x + (v[k] / n) * length); };
