// Runs the experiments in a Web Worker with its own core: exp-worker.js when served; in
// dist/hillsim.html a blob: worker from the bundle's own wasm glue. Without a worker, on the
// main thread after the next paint. Latest wins: a new request replaces the one waiting.
// No imports: the worker loads this file too.

/** The worker's side; self-contained (the blob: worker gets it as text). */
export function serve(scope, init, core) {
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
      const result = core.experiment(data.name, data.scenario);
      const buffers = new Set(); // moved, not copied
      const walk = (v) => (ArrayBuffer.isView(v) ? v.byteLength === v.buffer.byteLength && buffers.add(v.buffer) : v && typeof v === 'object' && Object.values(v).forEach(walk));
      walk(result);
      scope.postMessage({ id: data.id, result, ms: performance.now() - t0 }, [...buffers]);
    } catch (e) {
      const { message, kind, field, value, unit, allowed } = e;
      scope.postMessage({ id: data.id, error: { message, kind, field, value, unit, allowed } });
    }
  };
}

function startWorker(wasm) {
  const marker = '// ---- www/pkg/hillsim.js\n';
  const bundle = [...document.scripts].find((sc) => !sc.src && sc.text.includes(marker));
  let worker;
  if (bundle) {
    // the bundle's blocks are "// ---- www/<path>\nconst __mN = …"; a classic worker, as file://
    // refuses blob: module workers
    const glue = bundle.text.split(/\n(?=\/\/ ---- www\/)/).filter((part) => part.startsWith('// ---- www/pkg/')).join('\n');
    const id = new RegExp(`${marker}const (\\w+)`).exec(glue)?.[1];
    if (!id) return null;
    const text = `${glue.replace(/import\.meta\.url/g, 'self.location.href')}\n(${serve})(self, ${id}.default, ${id});`;
    worker = new Worker(URL.createObjectURL(new Blob([text], { type: 'text/javascript' })));
  } else {
    worker = new Worker(new URL('./exp-worker.js', import.meta.url), { type: 'module' });
  }
  worker.postMessage({ wasm: typeof wasm === 'string' || wasm instanceof URL ? new URL(wasm, location.href).href : wasm });
  return worker;
}

export class ExperimentRunner {
  /** `done({ name, scenario, at, result | error, ms, where })` gets each newest finished run. */
  constructor(core, wasm, done) {
    this.core = core;
    this.done = done;
    this.idle = () => {}; // called when the last request has finished
    this.ids = 0;
    try {
      this.worker = startWorker(wasm);
    } catch {
      this.worker = null;
    }
    if (this.worker) {
      this.worker.onmessage = ({ data }) => (data.fatal ? this.fallBack() : this.finish(data));
      this.worker.onerror = (e) => { e.preventDefault(); this.fallBack(); };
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
      try {
        this.worker.postMessage(job);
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

  finish({ id, result, error, ms }) {
    const job = this.running;
    if (job?.id !== id) return;
    this.running = null;
    this.next();
    // a run of an experiment no longer chosen is dropped; one of older settings still beats the one shown
    if (!(this.waiting && this.waiting.name !== job.name)) {
      if (error && !(error instanceof Error)) error = Object.assign(new Error(error.message), error);
      this.done({ ...job, result, error, ms, where: this.worker ? 'worker' : 'main thread' });
    }
    if (!this.busy) this.idle();
  }

  /** No worker after all: run here, from the job it had. */
  fallBack() {
    if (!this.worker) return;
    this.worker.terminate();
    this.worker = null;
    this.waiting ??= this.running;
    this.running = null;
    this.next();
  }

  destroy() {
    this.worker?.terminate();
    this.worker = this.running = this.waiting = null;
    cancelAnimationFrame(this.frame);
    clearTimeout(this.timer);
    this.done = this.idle = () => {};
  }
}
