// The page's one bridge to the fill engine (wasm/worker.js, protocol in wasm/protocol.js).
//
// Requests are queued and sent one at a time (the worker fills synchronously, so it could not interleave them
// anyway). Each reply carries the id of its request. Cancelling terminates the worker and starts a new one, as
// Squoosh's worker bridge does: a fill cannot be interrupted from outside any other way. A worker that dies
// (uncaught error, WebAssembly trap), answers with an internal error, or goes silent during a request that promises
// progress (a fill: at least every 100 ms; the bridge waits `silenceLimitMs`) is restarted too. After a restart the
// bridge reloads the last trial it loaded, so the new worker holds the trial as loaded (a fill is lost); the
// request that was running rejects with an EngineError whose `restarted` is true, so the page can offer a retry.
//
// Two workers (when the machine has the cores): a second, helper worker holds the same trial, and a gomes2021 fill
// that needs both passes runs the forward pass here and the backward pass there at the same time; this worker then
// fuses them (protocol 'passesNeeded', 'fillPass', 'fuse'), which gives exactly what one 'fill' gives; the passes'
// parts are shared out between the two (wasm/split_fill.js). Other fills, and everything else, go to this worker
// alone. Cancel stops both.

import { splitFill, splitJobs } from './split_fill.js';  // wasm/split_fill.js, copied beside this file by tools/build-web

export class CancelledError extends Error {
  constructor() { super('cancelled'); this.name = 'CancelledError'; this.kind = 'cancelled'; }
}

// An error reply of the worker as an Error: kind is 'invalid input' | 'invalid options' | 'unsupported' | 'internal'.
// `restarted`: the worker died or was found broken and was restarted with the trial as loaded (retrying may work).
export class EngineError extends Error {
  constructor(kind, message, { restarted = false } = {}) {
    super(message); this.name = 'EngineError'; this.kind = kind; this.restarted = restarted;
  }
}

// Requests during which the worker posts progress at least every PROGRESS_INTERVAL_MS (protocol.js): silence means
// it is dead or hung.
const TALKATIVE = new Set(['fill', 'fillPass', 'fuse', 'evaluate']);

// Whether to use a helper worker: two or more logical cores (one worker per pass).
function haveTwoCores() {
  return typeof navigator !== 'undefined' && Number(navigator.hardwareConcurrency) >= 2;
}

export class WorkerBridge {
  // createWorker(): a new Worker running the engine. hooks.onRestart(readyReply, loadedReplyOrNull) is called after
  // every restart (a cancel, a crash, an internal error); hooks.onRestartFailed(error) when the new worker does not
  // start.
  // options.parallel: start a helper worker for two-worker fills (default: when the machine has two cores).
  constructor(createWorker, hooks = {}, { parallel = haveTwoCores() } = {}) {
    this.createWorker = createWorker;
    this.hooks = hooks;
    this.parallel = parallel;     // two-worker fills allowed (a test may turn it off to compare)
    this.helper = null;           // the helper worker's own bridge (parallel: false), or null
    this.helperLoaded = Promise.resolve(false);  // resolves true once the helper holds the last loaded trial
    this.loads = 0;               // successful loads so far
    this.knockedOut = null;       // the spec of the knockout this worker holds (null: the trial as loaded)
    this.cancels = 0;             // cancel() calls so far: a fill started before one must not run after it
    this.splitFills = 0;          // fills that ran in two workers (for tests and the curious)
    this.silenceLimitMs = 30000;  // a talkative request with no message for this long: the worker is dead
    this.lastHeard = 0;
    this.watchdog = null;
    this.worker = null;
    this.nextId = 1;
    this.current = null;          // {id, type, resolve, reject, onProgress}
    this.queue = [];              // requests waiting for the current one
    this.ready = null;            // the 'ready' reply
    this.readyPromise = null;
    this.lastLoad = null;         // {name, bytes: ArrayBuffer} of the last successful load, kept for restarts
    this.restarting = false;      // true from a restart's terminate until its reload is queued first
    this.restarts = 0;
  }

  // Starts the worker (and the helper, when parallel) and sends init; resolves with this worker's 'ready' reply.
  start() {
    if (this.parallel && !this.helper) this.startHelper();
    return this.startWorker();
  }

  // A helper that fails to start or to restart is dropped: fills then run in this worker alone.
  startHelper() {
    const helper = new WorkerBridge(this.createWorker, {
      onRestartFailed: () => { if (this.helper === helper) this.helper = null; },
      // The restarted helper reloaded the trial as loaded: it must repeat this worker's knockout, if any.
      onRestart: (ready, loaded) => {
        if (this.helper !== helper) return;
        if (!loaded) this.helperLoaded = Promise.resolve(false);
        else if (this.knockedOut) this.syncHelper();
      },
    }, { parallel: false });
    this.helper = helper;
    helper.start().catch(() => { if (this.helper === helper) this.helper = null; });
  }

  startWorker() {
    try {
      this.worker = this.createWorker();
    } catch (e) {
      this.worker = null;
      return Promise.reject(new EngineError('internal', e && e.message ? e.message : String(e)));
    }
    this.worker.onmessage = (e) => this.onMessage(e.data);
    this.worker.onerror = (e) => { e.preventDefault?.(); this.onCrash(e.message || ''); };
    this.worker.onmessageerror = () => this.onCrash('a message from the engine could not be read');
    const id = this.nextId++;
    this.readyPromise = new Promise((resolve, reject) => {
      this.current = { id, type: 'init', resolve, reject, onProgress: null };
    }).then((ready) => { this.ready = ready; return ready; });
    this.worker.postMessage({ type: 'init', id });
    return this.readyPromise;
  }

  get busy() { return this.current !== null && this.current.type !== 'init'; }

  // Sends one request after those queued before it. Resolves with the reply, rejects with EngineError or
  // CancelledError. `transfer` lists buffers to transfer; `onProgress(fraction, stage)` gets progress replies.
  request(message, { transfer = [], onProgress = null } = {}) {
    const reply = new Promise((resolve, reject) => {
      this.queue.push({ message, transfer, onProgress, resolve, reject });
      this.pump();
    });
    // The helper follows once this worker has accepted the change; helperLoaded is replaced now, so a two-worker
    // fill asked for before that reply waits for the helper to follow too.
    if (this.helper && (message.type === 'knockout' || message.type === 'undo')) {
      const accepted = reply.then(() => { this.knockedOut = message.type === 'knockout' ? message.spec : null; return true; },
        () => false);
      this.syncHelper(accepted);
    }
    return reply;
  }

  // A helper's pass fits this worker's fill only if both hold the same trial (the fuse refuses passes of another
  // trial by their fingerprint). A knockout starts from the trial as loaded and is deterministic by its seed, so
  // the helper repeats this worker's last accepted knockout (or undoes one) after every change: a knockout, an
  // undo, a restart of either worker. helperLoaded resolves true once the helper holds the same trial.
  // `after` (optional): a promise of whether this worker accepted a change; nothing changed when it did not.
  syncHelper(after = Promise.resolve(true)) {
    const helper = this.helper;
    if (!helper) return;
    this.helperLoaded = Promise.all([this.helperLoaded, after]).then(([holds, changed]) => {
      if (!holds || this.helper !== helper) return false;
      if (!changed) return true;
      const step = this.knockedOut ? { type: 'knockout', spec: this.knockedOut } : { type: 'undo' };
      return helper.request(step).then(() => this.helper === helper, () => false);
    });
  }

  // Loads a file; the bridge keeps a copy of the bytes so it can reload the trial into a restarted worker. The
  // helper loads the same bytes after this worker has accepted them (a refused file changes neither).
  async load(name, bytes) {
    const keep = bytes.slice(0);
    const reply = await this.request({ type: 'load', name, bytes }, { transfer: [bytes] });
    this.lastLoad = { name, bytes: keep };
    this.loads++;
    this.knockedOut = null;
    this.helperLoaded = this.helper ? this.helper.load(name, keep.slice(0)).then(() => true, () => false) : Promise.resolve(false);
    return reply;
  }

  // Fills the trial as loaded. A gomes2021 fill that needs both passes runs them in two workers when it can.
  fill(options, onProgress) {
    if (!this.parallel || !this.helper || (options && options.method) !== 'gomes2021') {
      return this.request({ type: 'fill', options }, { onProgress });
    }
    return this.fillInTwo(options, onProgress, this.cancels, this.loads);
  }

  async fillInTwo(options, onProgress, cancels, loads) {
    const stillWanted = () => { if (this.cancels !== cancels) throw new CancelledError(); };
    const plan = this.request({ type: 'passesNeeded', options });  // queued now, in order with what follows
    plan.catch(() => {});  // awaited below; a cancel may reject it before then
    const helper = this.helper;
    const helperReady = helper && (await this.helperLoaded) && this.loads === loads && this.helper === helper;
    const needs = await plan;
    stillWanted();
    if (!helperReady) return this.request({ type: 'fill', options }, { onProgress });
    // The passes and their parts, shared out between the two workers (wasm/split_fill.js); one 'fill' when there
    // are fewer than two jobs.
    if (splitJobs(needs, 8).length >= 2) this.splitFills++;  // as splitFill shares it out between two
    const self = { request: (message, opts) => this.request(message, opts) };
    return splitFill([self, helper], options, { onProgress, stillWanted, plan: needs });
  }

  undo() { return this.request({ type: 'undo' }); }
  exportAs(format) { return this.request({ type: 'export', format }); }
  evaluate(spec, onProgress) { return this.request({ type: 'evaluate', spec }, { onProgress }); }

  pump() {
    // While restarting, nothing goes out before the reload of the last trial is at the front of the queue: a
    // request queued meanwhile (a click on Fill during the restart) must act on the reloaded trial.
    if (this.restarting || this.current || this.queue.length === 0 || !this.worker) return;
    const next = this.queue.shift();
    const id = this.nextId++;
    this.current = { id, type: next.message.type, resolve: next.resolve, reject: next.reject, onProgress: next.onProgress };
    this.worker.postMessage({ ...next.message, id }, next.transfer);
    if (TALKATIVE.has(this.current.type)) this.watch();
  }

  // While a talkative request runs, checks that the worker still speaks; a silent one is treated as dead (killed
  // by the browser for its memory, or hung) and restarted.
  watch() {
    this.lastHeard = Date.now();
    if (this.watchdog) return;
    this.watchdog = setInterval(() => {
      const cur = this.current;
      if (!cur || !TALKATIVE.has(cur.type)) { this.unwatch(); return; }
      const silent = Date.now() - this.lastHeard;
      if (silent > this.silenceLimitMs) {
        this.unwatch();
        this.onCrash(`it sent nothing for ${(silent / 1000).toFixed(1)} s`);
      }
    }, Math.max(50, Math.min(1000, this.silenceLimitMs / 4)));
  }

  unwatch() {
    if (this.watchdog) clearInterval(this.watchdog);
    this.watchdog = null;
  }

  onMessage(reply) {
    const cur = this.current;
    if (!reply || typeof reply !== 'object') return;
    this.lastHeard = Date.now();
    // 'ready' answers init (the sketch gives it no id); every other reply names its request.
    if (reply.type === 'ready') {
      if (cur && cur.type === 'init') { this.current = null; cur.resolve(reply); this.pump(); }
      return;
    }
    if (!cur || (reply.id !== undefined && reply.id !== cur.id)) return;   // a reply to a cancelled request
    if (reply.type === 'progress') {
      if (cur.onProgress) cur.onProgress(reply.fraction, reply.stage);
      return;
    }
    this.current = null;
    if (reply.type === 'error') {
      const internal = (reply.kind || 'internal') === 'internal' && cur.type !== 'init';
      const err = new EngineError(reply.kind || 'internal', reply.message || 'unknown error', { restarted: internal });
      cur.reject(err);
      // An internal error may leave the module in a bad state: start afresh (the queue waits for the restart).
      if (err.kind === 'internal' && cur.type !== 'init') {
        this.restart().catch((e) => { if (this.hooks.onRestartFailed) this.hooks.onRestartFailed(e); });
        return;
      }
    } else {
      cur.resolve(reply);
    }
    this.pump();
  }

  onCrash(what) {
    const cur = this.current;
    this.current = null;
    // A worker that cannot even start (script missing, WebAssembly refused) is not restarted in a loop.
    if (cur && cur.type === 'init') {
      const why = what || 'its script (worker.js) did not load or did not start';
      cur.reject(new EngineError('internal', `${why}.`));
      if (this.worker) this.worker.terminate();
      this.worker = null;
      for (const q of this.queue.splice(0)) q.reject(new EngineError('internal', `The fill engine could not start: ${why}.`));
      return;
    }
    if (cur) {
      cur.reject(new EngineError('internal', `The fill engine stopped unexpectedly${what ? ` (${what})` : ''}; it was restarted with the trial as loaded`,
        { restarted: true }));
    }
    this.restart().catch((e) => { if (this.hooks.onRestartFailed) this.hooks.onRestartFailed(e); });
  }

  // Stops whatever runs now and everything queued (in the helper too); the promises reject with CancelledError.
  cancel() {
    this.cancels++;
    if (this.helper && (this.helper.current || this.helper.queue.length)) this.helper.cancel();
    const cur = this.current;
    const queued = this.queue.splice(0);
    this.current = null;
    if (cur) cur.reject(new CancelledError());
    for (const q of queued) q.reject(new CancelledError());
    return this.restart().catch((e) => { if (this.hooks.onRestartFailed) this.hooks.onRestartFailed(e); return null; });
  }

  // Terminates the worker, starts a new one and reloads the last trial. Resolves when the new worker holds it.
  async restart() {
    this.restarts++;
    this.unwatch();
    if (this.worker) this.worker.terminate();
    this.worker = null;
    this.restarting = true;
    let ready;
    try {
      ready = await this.startWorker();
    } finally {
      this.restarting = false;
    }
    let loaded = null;
    if (this.lastLoad) {
      const { name, bytes } = this.lastLoad;
      const copy = bytes.slice(0);
      // Goes to the front of the queue: requests made while restarting act on the reloaded trial.
      loaded = await new Promise((resolve, reject) => {
        this.queue.unshift({ message: { type: 'load', name, bytes: copy }, transfer: [copy], onProgress: null, resolve, reject });
        this.pump();
      }).catch(() => null);
    }
    this.pump();
    if (this.knockedOut) { this.knockedOut = null; this.syncHelper(); }  // this worker holds the trial as loaded
    if (this.hooks.onRestart) this.hooks.onRestart(ready, loaded);
    return loaded;
  }

  terminate() {
    this.unwatch();
    if (this.worker) this.worker.terminate();
    this.worker = null;
    if (this.helper) this.helper.terminate();
  }

  // Test hook: kills a worker ('main' or 'helper') the way the browser kills one that ran out of memory, without
  // telling the bridge; the bridge must find out by itself (its watchdog), as it would in real life.
  killWorkerForTest(which = 'main') {
    const bridge = which === 'helper' ? this.helper : this;
    if (bridge && bridge.worker) bridge.worker.terminate();
  }
}
