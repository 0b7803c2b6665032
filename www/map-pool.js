// Maps computed in a pool of Web Workers, one core (wasm instance) each: map-worker.js when
// served; in dist/hillsim.html blob: workers made from the bundle's own wasm glue (as
// exp-runner.js). A map is split by rows of y; each row goes to the next idle worker, and a new
// request drops the rows not yet sent (the rows in flight finish and are ignored), so a slider
// can move as often as it likes. Without workers, the rows run on the main thread, one per task.
// serveMaps is self-contained: dist's blob: workers get it as text (worker-start.js).

import { startWorker } from './worker-start.js';

/** The worker's side; self-contained (the blob: worker gets it as text). */
export function serveMaps(scope, init, core) {
  let ready;
  scope.onmessage = async ({ data }) => {
    if (!data.id) {
      ready = init({ module_or_path: data.wasm });
      ready.catch((e) => scope.postMessage({ fatal: String(e) }));
      return;
    }
    await ready;
    const t0 = performance.now();
    try {
      const result = core.map(data.scenario, data.axes);
      const buffers = Object.values(result.figures).map((f) => f.buffer);
      scope.postMessage({ id: data.id, result, ms: performance.now() - t0 }, buffers);
    } catch (e) {
      const { message, kind, field, value, unit, allowed } = e;
      scope.postMessage({ id: data.id, error: { message, kind, field, value, unit, allowed } });
    }
  };
}

const startMapWorker = (wasm) => startWorker(new URL('./map-worker.js', import.meta.url), serveMaps, wasm);

/** Rows per job: small enough that a new request waits little for the rows in flight. */
const ROWS_PER_JOB = 1;

export class MapPool {
  /** `size`: workers (default: navigator.hardwareConcurrency, at least 2); 0 = main thread. */
  constructor(core, wasm, size = Math.max(2, navigator.hardwareConcurrency || 2)) {
    this.core = core;
    // `hold()` true: no new rows go out (the rows in flight finish); call pump() when it turns false
    this.hold = () => false;
    this.ids = 0;
    this.queue = [];
    this.workers = [];
    for (let i = 0; i < size; i += 1) {
      let worker = null;
      try {
        worker = startMapWorker(wasm);
      } catch {
        worker = null;
      }
      if (!worker) break;
      const slot = { worker, job: null };
      worker.onmessage = ({ data }) => (data.fatal ? this.drop(slot) : this.finish(slot, data));
      worker.onerror = (e) => { e.preventDefault(); this.drop(slot); };
      this.workers.push(slot);
    }
  }

  get size() {
    return this.workers.length;
  }

  /**
   * Compute the map of `scenario` over `x` and `y` ({ key, values }). `part(j0, rows, result)`
   * gets each finished block of rows (result as the core's map); `done(ms)` when all are in.
   * A new run (or cancel) drops this one.
   */
  run(scenario, x, y, part, done, fail) {
    this.cancel();
    const gen = this.gen = (this.gen ?? 0) + 1;
    const t0 = performance.now();
    let left = Math.ceil(y.values.length / ROWS_PER_JOB);
    const finished = (job, data) => {
      if (job.gen !== this.gen) return;
      if (data.error) {
        this.cancel();
        fail?.(Object.assign(new Error(data.error.message), data.error));
        return;
      }
      part(job.j0, job.rows, data.result);
      left -= 1;
      if (!left) done?.(performance.now() - t0);
    };
    for (let j0 = 0; j0 < y.values.length; j0 += ROWS_PER_JOB) {
      const values = y.values.slice(j0, j0 + ROWS_PER_JOB);
      this.queue.push({ id: ++this.ids, gen, j0, rows: values.length, scenario, axes: { x, y: { key: y.key, values } }, finished });
    }
    this.pump();
  }

  cancel() {
    this.gen = (this.gen ?? 0) + 1;
    this.queue = [];
    clearTimeout(this.timer);
    this.timer = 0;
  }

  pump() {
    if (this.hold()) return;
    if (!this.workers.length) {
      // main thread: one job a task, so input and paint come between them
      if (this.timer || !this.queue.length) return;
      this.timer = setTimeout(() => {
        this.timer = 0;
        if (this.hold()) return;
        const job = this.queue.shift();
        if (!job) return;
        let data;
        try {
          data = { result: this.core.map(job.scenario, job.axes) };
        } catch (e) {
          data = { error: e };
        }
        job.finished(job, data);
        this.pump();
      });
      return;
    }
    for (const slot of this.workers) {
      if (slot.job || !this.queue.length) continue;
      const job = this.queue.shift();
      slot.job = job;
      try {
        slot.worker.postMessage({ id: job.id, scenario: job.scenario, axes: job.axes });
      } catch {
        this.drop(slot);
      }
    }
  }

  finish(slot, data) {
    const job = slot.job;
    if (!job || job.id !== data.id) return;
    slot.job = null;
    if (data.error && !(data.error instanceof Error)) data.error = Object.assign(new Error(data.error.message), data.error);
    job.finished(job, data);
    this.pump();
  }

  /** A worker that failed: its job goes back to the queue; with none left, the main thread. */
  drop(slot) {
    slot.worker.terminate();
    this.workers = this.workers.filter((s) => s !== slot);
    if (slot.job) this.queue.unshift(slot.job);
    slot.job = null;
    this.pump();
  }

  destroy() {
    this.cancel();
    for (const slot of this.workers) slot.worker.terminate();
    this.workers = [];
  }
}
