// The messages between a page and a gapfill worker, in one place: every request, and the replies it can get.
// wasm/README.md explains the fields in prose. Plain data only: no functions or class instances cross, and bulk
// arrays cross as transferables.
//
// Rules that hold for every request:
//  - A request is {type, id, ...}; every reply carries the `id` of its request (`init` may omit it).
//  - Requests are answered one at a time, in the order they were posted.
//  - One worker holds one trial at a time: the one from the last successful `load` (a failed load keeps the
//    previous one).
//  - A failure ends its request with one {type:'error', id, request, kind, message} (progress replies may come
//    before it); `message` is exactly what the CLI prints after "gapfill: FILE: ".
//  - Cancel: terminate the worker and start a new one (then `load` again); there is no in-worker cancel.
//
// Layouts (as core's trial.h): points are frames × markers × 3 in the trial's units, index
// ((f * markers) + m) * 3 + axis, NaN where a sample is missing; states are frames × markers,
// 0 measured, 1 missing, 2 filled. Gaps are {marker (index), label, first, last} with 0-based inclusive
// frame indices, ordered by marker then first frame.

/** Request types. */
export const Request = Object.freeze({
  /** {type:'init'[, id]} → Reply.READY */
  INIT: 'init',
  /** {type:'load', id, name, bytes: ArrayBuffer|Uint8Array[, float64: bool]} → Reply.LOADED */
  LOAD: 'load',
  /**
   * {type:'fill', id, options:{method, ...any FillOptions field by name}[, from:'loaded'|'current',
   *  float64]} → zero or more Reply.PROGRESS, then Reply.FILLED. `from` (default 'loaded'): fill the trial as
   * loaded (or as knocked out), or fill again what the last fill left missing. The worker then holds the result.
   */
  FILL: 'fill',
  /** {type:'undo', id[, float64]} → Reply.LOADED for the trial as loaded (fills and knock-outs dropped). */
  UNDO: 'undo',
  /** {type:'export', id, format: a name of ready.formats} → Reply.EXPORTED, of the latest result. */
  EXPORT: 'export',
  /**
   * {type:'evaluate', id, spec:{lengths:[frames], markers:[count], where:'middle'|'edge', combos, seed,
   *  methods:[names]}} → zero or more Reply.PROGRESS, then Reply.EVALUATED: core's §4 experiment (RunProtocol) on
   * the trial as loaded under its name, as `gapfill bench FILE` runs it; the held trial is unchanged.
   */
  EVALUATE: 'evaluate',
  /** {type:'knockout', id, spec:{length, markers, where, seed}[, float64]} → Reply.KNOCKED_OUT. */
  KNOCKOUT: 'knockout',
  /** {type:'metrics', id} → Reply.MEASURED: the latest fill against the trial as loaded, after a knockout. */
  METRICS: 'metrics',
  /**
   * {type:'explain', id, marker, frame, options:{method:'gomes2021', ...FillOptions fields},
   *  principles:{p1, p2, p3} (default all)} → Reply.EXPLAINED: the gomes2021 fill of the trial as loaded (or as
   * knocked out, then with the truth) looked into at one missing sample (fields: wasm/README.md); an error 'invalid options' when the sample is not missing or not filled.
   */
  EXPLAIN: 'explain',
  /**
   * (split fills) {type:'passesNeeded', id, options} → Reply.PASS_PLAN: which gomes2021 passes a fill of the
   * trial as loaded (or knocked out) with these options runs, and the parts each pass can be run in. Plans the
   * split fill (the auxiliary markers), which the worker keeps for its fillPass requests with the same options.
   */
  PASSES_NEEDED: 'passesNeeded',
  /**
   * (split fills) {type:'fillPass', id, options, direction:'forward'|'backward'[, parts: [part index, …]]}
   * → zero or more Reply.PROGRESS, then Reply.PASSED. Runs one pass of gomes2021 on the trial as loaded over the
   * parts listed (of the passPlan; absent or null: all of them, the whole pass); the held trial is unchanged.
   * Workers that hold the same trial run different passes, or different parts of a pass, at the same time.
   */
  FILL_PASS: 'fillPass',
  /**
   * (split fills) {type:'fuse', id, options, passes: [<a 'passed' reply>, …][, float64]}, or with
   * forward: <a whole pass>|null, backward: ...|null in place of passes → zero or more Reply.PROGRESS, then
   * Reply.FILLED, exactly what `fill` with these options answers (bit for bit). Each marker a needed pass serves
   * must be covered by exactly one pass of that direction; a pass not needed may be left out. The worker then holds
   * the result, as after `fill`. Passes of another trial, other options, the wrong direction, a cancelled pass, a
   * marker missing or covered twice are refused with an 'invalid options' error naming the pass.
   */
  FUSE: 'fuse',
});

/** Reply types. */
export const Reply = Object.freeze({
  /**
   * {type:'ready', id, version, methods:[{name, description, fillsEdges}],
   *  options:[{name, type:'int'|'double'|'bool'|'string'|'unsigned', methods, description, default (typed),
   *            defaultText}], formats:[{name, extension, label}] (core's export formats, formats.h: the page's
   *  download buttons), exportFormats:[name] (the same names), hasEvaluation}
   */
  READY: 'ready',
  /**
   * {type:'loaded', id, summary:{name, format, variant, markers:[labels], fileLabels, otherPoints:[{label, kind}],
   *  frames, declaredFrames, firstFrame, rate, units, analogChannels, analogRate, missingFraction, notes,
   *  writeBack (the export format name that writes the file back in its own format)},
   *  points: Float32Array, states: Uint8Array, gaps[, points64: Float64Array (when asked)],
   *  body:{bones: Uint32Array (two marker indices per link), lengths, tolerances: Float32Array (trial units),
   *        unlinked:[marker], components, upAxis:'x'|'y'|'z', low:[x,y,z], high:[x,y,z] (the capture volume)}}
   *  (core's bones.h, of the trial as loaded)
   */
  LOADED: 'loaded',
  /** {type:'progress', id, fraction: 0..1, stage}; during a fill at least every 100 ms (core's methods permitting). */
  PROGRESS: 'progress',
  /**
   * {type:'filled', id, points, states, gaps (what is still missing)[, points64], report:{method,
   *  gaps:[{marker, label, first, last, method, status:'filled'|'partly filled'|'not filled', filledSamples, reason,
   *  left:[{first, last, reason}] (the stretches left missing),
   *  estimatedErrorMm (null when the method gives none), sigmaMm: Float32Array (one 1-σ figure in mm per frame
   *  of the gap, NaN where unknown or left) or null (the method estimates nothing)}], samplesMissing,
   *  samplesFilled, cancelled, seconds, notes}}
   */
  FILLED: 'filled',
  /**
   * {type:'exported', id, format (as asked), bytes: Uint8Array, suggestedName (core's: "walk-filled.csv"),
   *  writtenFormat (core's name of what was written, e.g. 'nexus-csv' for a Nexus CSV asked for as 'csv')}
   */
  EXPORTED: 'exported',
  /**
   * {type:'evaluated', id, rows:[{method, length, markers, combo, rmseMarkerMm, rmsePoseMm, maxErrorMm,
   *  unfilled, seconds}], summary:[{method, n, mean, median, sd, iqr, min, max}] (of rmseMarkerMm), notes}
   */
  EVALUATED: 'evaluated',
  /** {type:'knockedOut', id, points, states, gaps, mask: Uint8Array (frames × markers, 1 = removed), markers} */
  KNOCKED_OUT: 'knockedOut',
  /** {type:'measured', id, rmsePoseMm, rmseMarkerMm, maxErrorMm, samples, unfilledSamples} */
  MEASURED: 'measured',
  /**
   * {type:'explained', id, marker, label, frame, gap:{first, last}, truth, auxiliary:[{marker,
   *  label, mean, sd}], forward: Direction|null, backward: Direction|null, fusion:{frames, weightBackward, forward,
   *  backward, fused}, estimate, errorMm}; Direction = {reconstruction:[{marker, label, position, joint,
   *  mean, sd, distance, projection, residualP1, residualP3}], reconstructionSet, condition2,
   *  donor:{marker, label, velocity, ratioMean, ratioSd, predicted, scale, residualP2}|null, ukf, iterates,
   *  estimate, joint:[{marker, label}], cost:{initial, final}, kalmanOnly, secondStart (
   *  null|'tried'|'won'), subsets:{'123', '12', '13', '23', '1', '2', '3'}, resolved}. Points are [x, y, z].
   */
  EXPLAINED: 'explained',
  /**
   * {type:'passPlan', id, forward: bool, backward: bool, parts: [{markers: [marker index, …], samples}]}:
   * the parts of each pass (markers whose estimates depend only on each other; samples: their gap samples).
   */
  PASS_PLAN: 'passPlan',
  /**
   * {type:'passed', id, direction, frames, markers, fingerprint (16 hex digits, of the trial and options),
   *  covers: Uint32Array (the markers whose estimates these are: the parts run), samples: Uint32Array (sample indices f * markers + m, ascending: only samples inside gaps), xyz: Float64Array, variance: Float64Array (the solver's variance per sample, NaN where the filter's prediction stood; fused into each gap's sigmaMm)
   *  (3 per sample, the pass's own estimate in the trial's units), cancelled, seconds, problems, iterations (frame
   *  problems solved, solver iterations)}. Send it as it is to `fuse`.
   */
  PASSED: 'passed',
  /** {type:'error', id, request (the request type), kind: ErrorKind, message} */
  ERROR: 'error',
});

/** Error kinds: core's three (error.h ErrorKindName) and 'internal' for a bug or exhausted memory. */
export const ErrorKind = Object.freeze({
  INVALID_INPUT: 'invalid input',
  INVALID_OPTIONS: 'invalid options',
  UNSUPPORTED: 'unsupported',
  INTERNAL: 'internal',
});

/** The replies each request can get (the last one ends the request). */
export const REPLIES = Object.freeze({
  [Request.INIT]: [Reply.READY, Reply.ERROR],
  [Request.LOAD]: [Reply.LOADED, Reply.ERROR],
  [Request.FILL]: [Reply.PROGRESS, Reply.FILLED, Reply.ERROR],
  [Request.UNDO]: [Reply.LOADED, Reply.ERROR],
  [Request.EXPORT]: [Reply.EXPORTED, Reply.ERROR],
  [Request.EVALUATE]: [Reply.PROGRESS, Reply.EVALUATED, Reply.ERROR],
  [Request.KNOCKOUT]: [Reply.KNOCKED_OUT, Reply.ERROR],
  [Request.METRICS]: [Reply.MEASURED, Reply.ERROR],
  [Request.EXPLAIN]: [Reply.EXPLAINED, Reply.ERROR],
  [Request.PASSES_NEEDED]: [Reply.PASS_PLAN, Reply.ERROR],
  [Request.FILL_PASS]: [Reply.PROGRESS, Reply.PASSED, Reply.ERROR],
  [Request.FUSE]: [Reply.PROGRESS, Reply.FILLED, Reply.ERROR],
});

/** The longest a fill or evaluation may go without a progress reply, in ms. */
export const PROGRESS_INTERVAL_MS = 100;

/** The ArrayBuffers of a reply's typed arrays, for postMessage's transfer list (each is transferred once). */
export function transferablesOf(reply) {
  const buffers = new Set();
  for (const value of Object.values(reply)) {
    if (ArrayBuffer.isView(value)) buffers.add(value.buffer);
  }
  return [...buffers];
}

/** True when `reply` is the last reply to its request. */
export function isFinal(reply) {
  return reply.type !== Reply.PROGRESS;
}
