// The page's engine: one EngineWorker (engine_worker.js), and a helper beside it when the machine has the cores,
// and the choice of when a fill is split between the two.
//
// The helper holds the same trial, and a gomes2021 fill runs its passes, and the parts of each pass, in both
// workers at once (protocol 'passesNeeded', 'fillPass', 'fuse'; wasm/split_fill.js shares out the jobs); the main
// worker fuses them, which gives exactly what one 'fill' gives. Other fills, and everything else, go to the main
// worker alone. Cancel stops both.
import { Request } from './protocol.js';
import { splitFill, splitJobs } from './split_fill.js';  // wasm/split_fill.js, copied beside this file by tools/build-web
import { CancelledError, EngineError, EngineWorker } from './engine_worker.js';

export { CancelledError, EngineError };

// Whether to use a helper worker: two or more logical cores (one worker per pass).
function haveTwoCores() {
  return typeof navigator !== 'undefined' && Number(navigator.hardwareConcurrency) >= 2;
}

export class Engine {
  // createWorker(): a new Worker running the engine. hooks.onRestart(readyReply, loadedReplyOrNull) after every
  // restart of the main worker; hooks.onRestartFailed(error) when it does not start again.
  // options.parallel: start a helper worker for two-worker fills (default: when the machine has two cores).
  constructor(createWorker, hooks = {}, { parallel = haveTwoCores() } = {}) {
    this.createWorker = createWorker;
    this.parallel = parallel;     // two-worker fills allowed (a test may turn it off to compare)
    this.helper = null;           // the helper EngineWorker, or null
    this.helperLoaded = Promise.resolve(false);  // resolves true once the helper holds the last loaded trial
    this.loads = 0;               // successful loads so far
    this.knockedOut = null;       // the spec of the knockout the main worker holds (null: the trial as loaded)
    this.cancels = 0;             // cancel() calls so far: a fill started before one must not run after it
    this.splitFills = 0;          // fills that ran in two workers (for tests and the curious)
    this.main = new EngineWorker(createWorker, {
      onRestart: (ready, loaded) => {
        if (this.knockedOut) { this.knockedOut = null; this.syncHelper(); }  // the main worker holds the trial as loaded
        if (hooks.onRestart) hooks.onRestart(ready, loaded);
      },
      onRestartFailed: (e) => { if (hooks.onRestartFailed) hooks.onRestartFailed(e); },
    });
  }

  // The main worker's state, for the page and the tests.
  get ready() { return this.main.ready; }
  get busy() { return this.main.busy; }
  get current() { return this.main.current; }   // the request running in the main worker, or null
  get restarting() { return this.main.restarting; }
  get restarts() { return this.main.restarts; }
  get lastLoad() { return this.main.lastLoad; }
  get worker() { return this.main.worker; }
  get silenceLimitMs() { return this.main.silenceLimitMs; }
  set silenceLimitMs(ms) { this.main.silenceLimitMs = ms; }

  // Starts the main worker (and the helper, when parallel); resolves with the main worker's 'ready' reply.
  start() {
    if (this.parallel && !this.helper) this.startHelper();
    return this.main.start();
  }

  // A helper that fails to start or to restart is dropped: fills then run in the main worker alone.
  startHelper() {
    const helper = new EngineWorker(this.createWorker, {
      onRestartFailed: () => { if (this.helper === helper) this.helper = null; },
      // The restarted helper reloaded the trial as loaded: it must repeat the main worker's knockout, if any.
      onRestart: (ready, loaded) => {
        if (this.helper !== helper) return;
        if (!loaded) this.helperLoaded = Promise.resolve(false);
        else if (this.knockedOut) this.syncHelper();
      },
    });
    this.helper = helper;
    helper.start().catch(() => { if (this.helper === helper) this.helper = null; });
  }

  // Any request to the main worker. A knockout or an undo is repeated by the helper once the main worker has
  // accepted it; helperLoaded is replaced now, so a two-worker fill asked for before that reply waits for it too.
  request(message, opts) {
    const reply = this.main.request(message, opts);
    if (this.helper && (message.type === Request.KNOCKOUT || message.type === Request.UNDO)) {
      const accepted = reply.then(() => { this.knockedOut = message.type === Request.KNOCKOUT ? message.spec : null; return true; },
        () => false);
      this.syncHelper(accepted);
    }
    return reply;
  }

  // A helper's pass fits the main worker's fill only if both hold the same trial (the fuse refuses passes of
  // another trial by their fingerprint). A knockout starts from the trial as loaded and is deterministic by its
  // seed, so the helper repeats the main worker's last accepted knockout (or undoes one) after every change: a
  // knockout, an undo, a restart of either worker. `after` (optional): a promise of whether the main worker
  // accepted a change; nothing changed when it did not.
  syncHelper(after = Promise.resolve(true)) {
    const helper = this.helper;
    if (!helper) return;
    this.helperLoaded = Promise.all([this.helperLoaded, after]).then(([holds, changed]) => {
      if (!holds || this.helper !== helper) return false;
      if (!changed) return true;
      const step = this.knockedOut ? { type: Request.KNOCKOUT, spec: this.knockedOut } : { type: Request.UNDO };
      return helper.request(step).then(() => this.helper === helper, () => false);
    });
  }

  // Loads a file into the main worker, then the same bytes into the helper (a refused file changes neither).
  async load(name, bytes) {
    const reply = await this.main.load(name, bytes);
    this.loads++;
    this.knockedOut = null;
    const copy = this.main.lastLoad.bytes.slice(0);
    this.helperLoaded = this.helper ? this.helper.load(name, copy).then(() => true, () => false) : Promise.resolve(false);
    return reply;
  }

  // Fills the trial as loaded. A gomes2021 fill runs in two workers when the helper holds the same trial and the
  // fill has at least two jobs (passes or parts of passes).
  fill(options, onProgress) {
    if (!this.parallel || !this.helper || (options && options.method) !== 'gomes2021') {
      return this.request({ type: Request.FILL, options }, { onProgress });
    }
    return this.fillInTwo(options, onProgress, this.cancels, this.loads);
  }

  async fillInTwo(options, onProgress, cancels, loads) {
    const stillWanted = () => { if (this.cancels !== cancels) throw new CancelledError(); };
    const plan = this.request({ type: Request.PASSES_NEEDED, options });  // queued now, in order with what follows
    plan.catch(() => {});  // awaited below; a cancel may reject it before then
    const helper = this.helper;
    const helperReady = helper && (await this.helperLoaded) && this.loads === loads && this.helper === helper;
    const needs = await plan;
    stillWanted();
    if (!helperReady) return this.request({ type: Request.FILL, options }, { onProgress });
    if (splitJobs(needs, 8).length >= 2) this.splitFills++;  // as splitFill shares it out between two
    const self = { request: (message, opts) => this.request(message, opts) };
    return splitFill([self, helper], options, { onProgress, stillWanted, plan: needs });
  }

  undo() { return this.request({ type: Request.UNDO }); }
  exportAs(format) { return this.request({ type: Request.EXPORT, format }); }
  evaluate(spec, onProgress) { return this.request({ type: Request.EVALUATE, spec }, { onProgress }); }

  // Stops whatever runs now and everything queued, in both workers; the promises reject with CancelledError.
  cancel() {
    this.cancels++;
    if (this.helper && (this.helper.current || this.helper.queue.length)) this.helper.cancel();
    return this.main.cancel();
  }

  terminate() {
    this.main.terminate();
    if (this.helper) this.helper.terminate();
  }

  // Test hook: kills a worker ('main' or 'helper') the way the browser kills one that ran out of memory, without
  // telling this side; the watchdog must find out by itself, as it would in real life.
  killWorkerForTest(which = 'main') {
    const w = which === 'helper' ? this.helper : this.main;
    if (w && w.worker) w.worker.terminate();
  }
}
