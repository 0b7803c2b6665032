// Runs the core's experiments off the main thread: a Web Worker with its own instance of the
// core (www/exp-worker.js when the page is served; in dist/hillsim.html, a blob: worker made
// from the bundle's own copy of the wasm glue, since file:// allows no worker file). Where no
// worker starts (a CSP without it, no Worker), the experiment runs on the main thread after the
// next paint, so "computing…" shows first. Latest wins: a request made while one runs replaces
// the one waiting, so only the newest is run next. No imports: the worker loads this file too.

/** The worker's side; self-contained, as the blob: worker gets it as text. */
export function serve(scope, init, core) {
  let ready = null;
  scope.onmessage = async ({ data }) => {
    if (!data.id) {
      ready = init({ module_or_path: data.wasm });
      ready.catch((e) => scope.postMessage({ fatal: String(e?.message ?? e) }));
      return;
    }
    await ready;
    const t0 = performance.now();
    try {
      const result = core.experiment(data.name, data.scenario);
      // hand the columns over instead of copying them (only arrays that own their buffer)
      const buffers = new Set();
      const walk = (v) => {
        if (ArrayBuffer.isView(v)) { if (v.byteLength === v.buffer.byteLength) buffers.add(v.buffer); } else if (v && typeof v === 'object') Object.values(v).forEach(walk);
      };
      walk(result);
      scope.postMessage({ id: data.id, result, ms: performance.now() - t0 }, [...buffers]);
    } catch (e) {
      const { message, kind, field, value, unit, allowed } = e;
      scope.postMessage({ id: data.id, error: { message, kind, field, value, unit, allowed } });
    }
  };
}

/** A worker for the core, or null. `wasm`: what the page's core was loaded from (mount's option). */
function startWorker(wasm) {
  if (typeof Worker !== 'function') return null;
  const marker = '// ---- www/pkg/hillsim.js\n';
  const bundle = [...document.scripts].find((sc) => !sc.src && sc.text.includes(marker));
  let worker;
  if (bundle) {
    // the single-file build: its modules are blocks "// ---- www/<path>\nconst __mN = …". The glue's
    // run in a classic worker (file:// refuses module workers from blob:), which has no import.meta
    const glue = bundle.text.split(/\n(?=\/\/ ---- www\/)/).filter((part) => part.startsWith('// ---- www/pkg/')).join('\n');
    const id = new RegExp(`${marker}const (\\w+)`).exec(glue)?.[1];
    if (!id) return null;
    const text = `${glue.replace(/import\.meta\.url/g, 'self.location.href')}\n(${serve})(self, ${id}.default, ${id});`;
    worker = new Worker(URL.createObjectURL(new Blob([text], { type: 'text/javascript' })));
  } else {
    worker = new Worker(new URL('./exp-worker.js', import.meta.url), { type: 'module' });
  }
  const source = typeof wasm === 'string' || wasm instanceof URL ? new URL(wasm, location.href).href : wasm;
  worker.postMessage({ wasm: source });
  return worker;
}

export class ExperimentRunner {
  /** `done({ name, scenario, at, result | error, ms, where })` gets the newest finished run. */
  constructor(core, wasm, done) {
    this.core = core;
    this.done = done;
    this.running = null;
    this.waiting = null;
    this.ids = 0;
    try {
      this.worker = startWorker(wasm);
    } catch {
      this.worker = null;
    }
    if (this.worker) {
      this.worker.onmessage = ({ data }) => (data.fatal ? this.fallBack() : this.finish(data));
      this.worker.onerror = (e) => { e.preventDefault?.(); this.fallBack(); };
    }
  }

  get where() {
    return this.worker ? 'worker' : 'main thread';
  }

  request(name, scenario) {
    this.ids += 1;
    this.waiting = { id: this.ids, name, scenario, at: performance.now() };
    this.next();
  }

  next() {
    if (this.running || !this.waiting) return;
    const job = this.running = this.waiting;
    this.waiting = null;
    if (this.worker) {
      try {
        this.worker.postMessage({ id: job.id, name: job.name, scenario: job.scenario });
        return;
      } catch {
        this.fallBack();
        return;
      }
    }
    // after the next paint, so the busy state is on screen while the main thread is held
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
      }, 0);
    });
  }

  finish(out) {
    const job = this.running;
    if (!job || out.id !== job.id) return;
    this.running = null;
    this.next();
    // a run of an experiment no longer chosen is dropped; one of older settings is still newer than the one shown
    if (this.waiting && this.waiting.name !== job.name) return;
    const error = out.error && !(out.error instanceof Error) ? Object.assign(new Error(out.error.message), out.error) : out.error;
    this.done({ ...job, result: out.result, error, ms: out.ms, where: this.where });
  }

  /** The worker failed to start: run here, beginning with the job it had. */
  fallBack() {
    if (!this.worker) return;
    this.worker.terminate();
    this.worker = null;
    if (this.running && !this.waiting) this.waiting = this.running;
    this.running = null;
    this.next();
  }

  destroy() {
    this.worker?.terminate();
    this.worker = null;
    cancelAnimationFrame(this.frame);
    clearTimeout(this.timer);
    this.running = this.waiting = null;
    this.done = () => {};
  }
}
