// Runs the experiments in a Web Worker with its own core: exp-worker.js when served; in
// dist/hillsim.html a blob: worker from the bundle's own wasm glue. A family the core splits
// (experimentParts: independent runs, e.g. the work loop's phases) runs in two workers on a
// machine with two cores or more, half each, and the halves are concatenated as the core's
// experimentPart says (the same numbers as experiment()). Without a worker, on the main
// thread after the next paint. Latest wins: a new request replaces the one waiting.
// serve is self-contained: dist's blob: workers get it as text (worker-start.js).

import { startWorker } from './worker-start.js';

/** The worker's side; self-contained (the blob: worker gets it as text). */
export function serve(scope, init, core) {
  let ready;
  scope.onmessage = async ({ data }) => {
    if (!data.id) {
      ready = init({ module_or_path: data.wasm });
      ready.then(() => scope.postMessage({ ready: true }), (e) => scope.postMessage({ fatal: String(e) }));
      return;
    }
    await ready;
    const t0 = performance.now();
    try {
      // a part: the runs from..to of a family the core splits
      const result = data.to != null ? core.experimentPart(data.name, data.scenario, data.from, data.to) : core.experiment(data.name, data.scenario);
      const buffers = new Set(); // moved, not copied
      const walk = (v) => (ArrayBuffer.isView(v) ? v.byteLength === v.buffer.byteLength && buffers.add(v.buffer) : v && typeof v === 'object' && Object.values(v).forEach(walk));
      walk(result);
      scope.postMessage({ id: data.id, part: data.part, result, ms: performance.now() - t0 }, [...buffers]);
    } catch (e) {
      const { message, kind, field, value, unit, allowed } = e;
      scope.postMessage({ id: data.id, part: data.part, error: { message, kind, field, value, unit, allowed } });
    }
  };
}

const startExpWorker = (wasm) => startWorker(new URL('./exp-worker.js', import.meta.url), serve, wasm);

/** The parts of a split family, in order, as one result: the table's columns, the summaries and the traces concatenated. */
export function mergeParts(parts) {
  const [first] = parts;
  const table = {};
  for (const name of Object.keys(first.table)) {
    const columns = parts.map((p) => p.table[name]);
    const joined = new Float64Array(columns.reduce((n, c) => n + c.length, 0));
    columns.reduce((at, c) => (joined.set(c, at), at + c.length), 0);
    table[name] = joined;
  }
  return { ...first, table, summaries: parts.flatMap((p) => p.summaries), traces: parts.flatMap((p) => p.traces) };
}

export class ExperimentRunner {
  /** `done({ name, scenario, at, result | error, ms, where })` gets each newest finished run. */
  constructor(core, wasm, done) {
    this.core = core;
    this.done = done;
    this.idle = () => {}; // called when the last request has finished
    this.ids = 0;
    try {
      this.worker = startExpWorker(wasm);
    } catch {
      this.worker = null;
    }
    if (this.worker) {
      this.worker.onmessage = ({ data }) => (data.fatal ? this.fallBack() : data.ready ? null : this.finish(data));
      this.worker.onerror = (e) => { e.preventDefault(); this.fallBack(); };
    }
    this.wasm = wasm;
    // a second worker for the families the core splits, on two cores or more (started with the first such family)
    this.splits = this.worker && (globalThis.navigator?.hardwareConcurrency ?? 1) >= 2 && typeof core.experimentParts === 'function';
    this.helper = null;
    this.helperReady = false;
  }

  /** How many runs `name` splits into (0: it does not), or 0 without a second worker. */
  partsOf(name) {
    if (!this.splits) return 0;
    let count = 0;
    try {
      count = this.core.experimentParts(name);
    } catch {
      return 0;
    }
    if (count >= 2 && !this.helper) this.startHelper();
    return this.helperReady ? count : 0;
  }

  startHelper() {
    try {
      this.helper = startExpWorker(this.wasm);
    } catch {
      this.helper = null;
    }
    if (!this.helper) {
      this.splits = false;
      return;
    }
    this.helper.onmessage = ({ data }) => (data.fatal ? this.dropHelper() : data.ready ? (this.helperReady = true) : this.finish(data));
    this.helper.onerror = (e) => { e.preventDefault(); this.dropHelper(); };
  }

  /** The second worker failed: no more splitting; a split run in progress runs again whole. */
  dropHelper() {
    this.helper?.terminate();
    this.helper = null;
    this.helperReady = false;
    this.splits = false;
    if (this.running?.parts) {
      this.waiting ??= { ...this.running, id: ++this.ids, parts: null };
      this.running = null;
      this.next();
    }
  }

  get busy() {
    return Boolean(this.running || this.waiting);
  }

  /** `at`: when it was asked for (performance.now()). */
  request(name, scenario, at = performance.now()) {
    this.waiting = { id: ++this.ids, name, scenario, at };
    this.next();
  }

  next() {
    if (this.running || !this.waiting) return;
    const job = this.running = this.waiting;
    this.waiting = null;
    if (this.worker) {
      const { id, name, scenario } = job;
      const count = this.partsOf(name);
      try {
        if (count >= 2) {
          // half each (the first worker takes the odd one)
          const cut = Math.ceil(count / 2);
          job.parts = [null, null];
          this.worker.postMessage({ id, name, scenario, part: 0, from: 0, to: cut });
          this.helper.postMessage({ id, name, scenario, part: 1, from: cut, to: count });
        } else {
          this.worker.postMessage({ id, name, scenario });
        }
      } catch {
        this.fallBack();
      }
      return;
    }
    this.frame = requestAnimationFrame(() => {
      this.timer = setTimeout(() => {
        const t0 = performance.now();
        const out = { id: job.id };
        try {
          out.result = this.core.experiment(job.name, job.scenario);
        } catch (e) {
          out.error = e;
        }
        out.ms = performance.now() - t0;
        this.finish(out);
      });
    });
  }

  finish({ id, part, result, error, ms }) {
    const job = this.running;
    if (job?.id !== id) return;
    if (job.parts) {
      // a half: wait for the other; the time is the slower worker's; an error is the first
      // half's if it has one (as the whole family would stop there)
      job.parts[part] = { result, error };
      job.ms = Math.max(job.ms ?? 0, ms ?? 0);
      if (job.parts.some((p) => !p)) return;
      error = job.parts.find((p) => p.error)?.error;
      result = error ? undefined : mergeParts(job.parts.map((p) => p.result));
      ms = job.ms;
      if (result && !result.traces.length && this.worker) {
        // no run of the family could start: the whole gives the core's own error for that
        job.parts = null;
        this.worker.postMessage({ id, name: job.name, scenario: job.scenario });
        return;
      }
    }
    this.running = null;
    this.next();
    // a run of an experiment no longer chosen is dropped; one of older settings still beats the one shown
    if (!(this.waiting && this.waiting.name !== job.name)) {
      if (error && !(error instanceof Error)) error = Object.assign(new Error(error.message), error);
      this.done({ ...job, result, error, ms, where: job.parts ? '2 workers' : this.worker ? 'worker' : 'main thread' });
    }
    if (!this.busy) this.idle();
  }

  /** No worker after all: run here, from the job it had. */
  fallBack() {
    if (!this.worker) return;
    this.worker.terminate();
    this.worker = null;
    this.helper?.terminate();
    this.helper = null;
    this.splits = false;
    this.waiting ??= this.running && { ...this.running, id: ++this.ids, parts: null };
    this.running = null;
    this.next();
  }

  destroy() {
    this.worker?.terminate();
    this.helper?.terminate();
    this.worker = this.helper = this.running = this.waiting = null;
    cancelAnimationFrame(this.frame);
    clearTimeout(this.timer);
    this.done = this.idle = () => {};
  }
}
