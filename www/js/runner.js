// A pool of simulation workers. A new job supersedes the one in flight: workers
// still busy with it are terminated (that is the cancellation) and replaced.

/** The main runs' worker script (explorer.js names the explorer's). */
const WORKER = new URL('./worker.js', import.meta.url);

export class Runner {
  /** `module` is the compiled WebAssembly.Module every worker instantiates, in
   *  `script` (a module worker's URL); `init` joins the workers' init message
   *  ({ nlink: true } when `module` is the n-link module, for the worker to load its
   *  glue). */
  constructor(module, size, script = WORKER, init = {}) {
    this.module = module;
    this.script = script;
    this.init = init;
    this.size = Math.max(1, size);
    this.workers = [];
    this.job = 0;
    for (let i = 0; i < this.size; i++) this.workers.push(this.spawn());
  }

  spawn() {
    const worker = new Worker(this.script, { type: 'module' });
    worker.postMessage({ ...this.init, type: 'init', module: this.module });
    const slot = { worker, busy: false };
    worker.onmessage = ({ data }) => this.onMessage(slot, data);
    worker.onerror = (e) => this.onMessage(slot, { type: 'failed', id: slot.job, scheme: slot.scheme, message: `worker error: ${e.message ?? 'unknown'}` });
    return slot;
  }

  /** Stops the job in flight, if any. */
  cancel() {
    this.job += 1;
    this.queue = [];
    this.workers = this.workers.map((slot) => {
      if (!slot.busy) return slot;
      slot.worker.terminate();
      return this.spawn();
    });
    if (this.pending) {
      this.pending.resolve({ cancelled: true });
      this.pending = null;
    }
  }

  /**
   * Runs `tasks` on `scenario`: scheme names, or objects whose fields join the
   * message (an ensemble member's { scheme, k }, a map cell's { c }).
   * `onProgress(scheme, fraction)`,
   * `onChunk(scheme, from, columns)` (new trace rows) and `onResult(scheme, message)`
   * report as the job goes; the promise resolves when
   * every scheme is done, or with { cancelled: true } when a newer job took over.
   * `job` is the message a worker gets per scheme besides its id, scheme and
   * scenario: { type: 'run' }, or { type: 'rates', from, to } for a rate study.
   */
  run(scenario, tasks, { onProgress, onChunk, onResult }, job = { type: 'run' }) {
    this.cancel();
    const id = this.job;
    this.message = job;
    this.queue = [...tasks];
    this.callbacks = { onProgress, onChunk, onResult };
    this.remaining = tasks.length;
    return new Promise((resolve) => {
      this.pending = { resolve };
      if (this.remaining === 0) {
        this.pending = null;
        resolve({ cancelled: false });
        return;
      }
      this.scenario = scenario;
      for (const slot of this.workers) this.feed(slot, id);
    });
  }

  feed(slot, id) {
    if (slot.busy || id !== this.job || this.queue.length === 0) return;
    const task = this.queue.shift();
    const fields = typeof task === 'string' ? { scheme: task } : task;
    Object.assign(slot, { busy: true, job: id, scheme: fields.scheme });
    slot.worker.postMessage({ ...this.message, ...fields, id, scenario: this.scenario });
  }

  onMessage(slot, data) {
    if (data.type === 'progress') {
      if (data.id === this.job) this.callbacks.onProgress(data.scheme, data.fraction);
      return;
    }
    if (data.type === 'chunk') {
      if (data.id === this.job) this.callbacks.onChunk?.(data.scheme, data.from, data.columns);
      return;
    }
    if (data.id === -1) {
      this.callbacks?.onResult(null, data);
      return;
    }
    slot.busy = false;
    if (data.id !== this.job) return;
    this.callbacks.onResult(data.scheme, data);
    this.remaining -= 1;
    if (this.remaining === 0 && this.pending) {
      this.pending.resolve({ cancelled: false });
      this.pending = null;
    } else {
      this.feed(slot, data.id);
    }
  }
}

/**
 * Two pools by plant: `first` for the plants its module simulates, and for the
 * others (the n-link arm) a pool on the n-link module, made when such a plant is
 * first run. Runs as a Runner does: a new job supersedes the one in flight,
 * whichever pool it is on.
 */
export class RunnersByPlant {
  /** `first` is the usual pool; `makeOther()` resolves to the n-link module's pool;
   *  `needsOther(scenario)` says whether a scenario's plant needs it. */
  constructor(first, makeOther, needsOther) {
    Object.assign(this, { first, makeOther, needsOther });
    this.size = first.size;
    this.asked = 0;
  }

  async run(scenario, tasks, callbacks, job) {
    this.asked += 1;
    // A job without a scenario (the claims' runs name their own presets) runs on `first`.
    if (!scenario || !this.needsOther(scenario)) {
      this.other?.cancel();
      return this.first.run(scenario, tasks, callbacks, job);
    }
    this.first.cancel();
    const ticket = this.asked;
    this.making ??= this.makeOther();
    const other = await this.making;
    this.other = other;
    // A newer job (or a cancel) came while the explorer's module loaded.
    if (ticket !== this.asked) return { cancelled: true };
    return other.run(scenario, tasks, callbacks, job);
  }

  cancel() {
    this.asked += 1;
    this.first.cancel();
    this.other?.cancel();
  }
}
