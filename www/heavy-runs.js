// Heavy runs never freeze the page (issue 19). Before a flush runs its cases, the core
// estimates their cost (estimateCost: native seconds, scaled here by PAGE_FACTOR for wasm):
// - cheap (≤ INTERACTIVE_MS in all): the main thread, as before;
// - heavier: a Web Worker (case-worker.js; in dist a blob: worker from the bundle's glue) runs
//   them in slices of ~5 ms (RunInSlices), posting the simulated time every 50 ms: a progress bar and
//   Cancel (read between slices; the worker is then terminated and replaced). The last finished runs stay on screen; a newer request supersedes the one running
//   (its worker is terminated and replaced, and the new request starts from its cases);
// - over BUDGET_MS: not started. A message says why with the numbers, and offers to run it
//   anyway in the background or to copy the CLI command that runs it natively.
// No imports in serveCases: the worker loads this file too, and dist inlines it as text (with
// decimate.js's drawnColumns, also self-contained, as its argument).

import { drawnColumns } from './decimate.js';
import { bundleWorkerUrl, startWorker } from './worker-start.js';

/** Estimated page work [ms] a flush may do on the main thread (slider p95 ≤ 16 ms). */
export const INTERACTIVE_MS = 4;
/** Estimated page work [ms] above which nothing starts without the user's choice. */
export const BUDGET_MS = 3000;
/** The page's wasm against the native figures the core's estimate is calibrated on (measured 1.5–2.3 in node). */
export const PAGE_FACTOR = 2;
/** Progress messages at most this often [ms]. */
const PROGRESS_MS = 50;

/** The worker's side; self-contained (the blob: worker gets it as text). The cases run in
 * slices of about 5 ms (RunInSlices), with a turn of the event loop between them, so that a
 * Cancel is read within a slice (a busy worker cannot read it, and Chromium takes 2 s to
 * terminate one). */
export function serveCases(scope, init, core, drawnColumns) {
  const SLICE_MS = 5;
  let ready;
  let current = 0;
  // a zero-delay turn of the event loop (setTimeout would clamp to 4 ms)
  const channel = new MessageChannel();
  const turn = () => new Promise((resolve) => { channel.port1.onmessage = () => resolve(); channel.port2.postMessage(0); });
  scope.onmessage = async ({ data }) => {
    if (data.cancel) {
      if (current === data.cancel) current = 0;
      else scope.postMessage({ id: data.cancel, cancelled: true });
      return;
    }
    if (!data.id) {
      ready = init({ module_or_path: data.wasm });
      ready.catch((e) => scope.postMessage({ fatal: String(e) }));
      return;
    }
    await ready;
    current = data.id;
    const t0 = performance.now();
    let last = -Infinity;
    let steps = 200;
    const cancelled = () => current !== data.id;
    /** One case in slices; null when cancelled. */
    const runCase = async (scenario, i) => {
      const run = new core.RunInSlices(scenario);
      try {
        for (;;) {
          const s0 = performance.now();
          const ended = run.advance(steps);
          const took = performance.now() - s0;
          // the next slice's steps for SLICE_MS (grown at most ×2 a slice)
          steps = Math.max(1, Math.min(1e6, Math.round(steps * Math.min(2, SLICE_MS / Math.max(took, 0.05)))));
          if (ended) break;
          if (s0 - last >= 50) {
            last = s0;
            scope.postMessage({ id: data.id, progress: { caseIndex: i, t: run.time, t_end: scenario.t_end } });
          }
          await turn();
          if (cancelled()) return null;
        }
        return run.finish();
      } finally {
        run.free();
      }
    };
    const results = [];
    let index = 0;
    try {
      for (; index < data.cases.length; index += 1) {
        const job = data.cases[index];
        let result = await runCase(job.scenario, index);
        if (!result) break;
        let unstable = null;
        // as App.simulateStable: a fixed step the core flags as unstable runs again adaptively
        const flag = result.summary.warnings.find((w) => w.code === 'unstable');
        if (job.adaptive && (result.summary.stop_reason === 'unstable' || flag)) {
          unstable = result.summary;
          result = await runCase(job.adaptive, index);
          if (!result) break;
        }
        results.push({ result, unstable });
      }
      if (cancelled()) {
        scope.postMessage({ id: data.id, cancelled: true });
        return;
      }
      current = 0;
      // the rows the charts draw, made here rather than on the page's thread
      const moved = results.map((r) => r.result.data.buffer);
      for (const { result } of results) {
        result.drawn = drawnColumns(result.columns);
        if (result.drawn) for (const c of Object.values(result.drawn)) if (ArrayBuffer.isView(c) && c.buffer !== result.data.buffer) moved.push(c.buffer);
      }
      scope.postMessage({ id: data.id, results, ms: performance.now() - t0 }, moved);
    } catch (e) {
      current = 0;
      const { message, kind, field, value, unit, allowed } = e;
      scope.postMessage({ id: data.id, error: { message, kind, field, value, unit, allowed, caseIndex: index } });
    }
  };
}

const startCaseWorker = (wasm) => startWorker(new URL('./case-worker.js', import.meta.url), serveCases, wasm, [drawnColumns]);

const fmtMs = (ms) => (ms >= 1000 ? `${(ms / 1000).toPrecision(2)} s` : `${Math.max(1, Math.round(ms))} ms`);
const fmtCount = (n) => (n >= 1e6 ? `${(n / 1e6).toPrecision(3)} million` : n >= 1e3 ? `${Math.round(n / 1e3)} thousand` : `${Math.round(n)}`);
const LETTERS = ['A', 'B', 'C', 'D'];

/** The shell command that runs `scenario` natively (the CLI reads a scenario from stdin with "-"). */
export function cliCommand(scenario, i = 0) {
  const json = JSON.stringify(scenario).replace(/'/g, `'\\''`);
  return `printf '%s' '${json}' | hillsim run - --format csv > case-${LETTERS[i].toLowerCase()}.csv`;
}

export class HeavyRuns {
  /** `app`: the App (its core, runs, accept/showError, its root for the bar and the message). */
  constructor(app, el, wasm) {
    this.app = app;
    this.core = app.core;
    this.wasm = wasm;
    this.ids = 0;
    this.job = null;
    this.worker = null;
    this.bar = h('div', 'hs-heavy', { role: 'status', 'data-heavy': 'progress' });
    this.barText = h('span', 'hs-heavy-text');
    this.progress = h('progress', 'hs-heavy-bar', { max: '1', value: '0' });
    this.cancelButton = h('button', 'hs-btn hs-heavy-cancel', { type: 'button' }, 'Cancel');
    this.cancelButton.addEventListener('click', () => this.cancel());
    this.bar.append(this.barText, this.progress, this.cancelButton);
    this.bar.hidden = true;
    this.budget = h('div', 'hs-heavy-budget', { role: 'alert', 'data-heavy': 'budget' });
    this.budget.hidden = true;
    el.after(this.bar, this.budget);
    // dist's worker script, made while the page is idle rather than on the first heavy run
    this.idle = (window.requestIdleCallback ?? setTimeout)(() => bundleWorkerUrl(serveCases, [drawnColumns]));
  }

  /** Estimated page work of `cases` [ms], per case. */
  costs(cases) {
    return cases.map((s) => {
      try {
        const e = this.core.estimateCost(s);
        return { ms: e.seconds * 1000 * PAGE_FACTOR, estimate: e };
      } catch {
        return { ms: 0, estimate: null }; // the run itself will say what is wrong
      }
    });
  }

  /** Whether a scenario is too heavy to run on the main thread (e.g. for the sweep's points). */
  isHeavy(s) {
    return this.costs([s])[0].ms > INTERACTIVE_MS;
  }

  /**
   * The in-flight request, superseded by a newer one: its worker is terminated and replaced,
   * and its cases and changes (for their callbacks) are handed back to build on.
   */
  supersede() {
    const job = this.job;
    if (!job) return null;
    this.stop();
    return job;
  }

  /**
   * Take `cases` off the main thread if they are heavy: true if this module runs them (or
   * holds them for the user's choice), false for the caller to run them now. `anyway`: the
   * user chose to run an over-budget request.
   */
  take(cases, changes, anyway = false) {
    const costs = this.costs(cases);
    const total = costs.reduce((a, c) => a + c.ms, 0);
    this.budget.hidden = true;
    if (total <= INTERACTIVE_MS) return false;
    if (total > BUDGET_MS && !anyway) {
      this.holdForChoice(cases, changes, costs, total);
      return true;
    }
    this.start(cases, changes, total);
    return true;
  }

  start(cases, changes, total) {
    if (!this.worker) {
      try {
        this.worker = startCaseWorker(this.wasm);
      } catch {
        this.worker = null;
      }
    }
    if (!this.worker) {
      // no workers here: the main thread, after the bar has been painted
      this.app.runNow(cases, changes);
      return;
    }
    const job = this.job = { id: ++this.ids, cases, changes, started: performance.now(), estimated: total };
    this.worker.onmessage = ({ data }) => this.message(data);
    this.worker.onerror = (e) => { e.preventDefault(); this.failed(job, new Error('The background run failed to start.')); };
    const schema = this.app.schema;
    const adaptive = (s) => (s.integrator.method !== 'dopri45' && schema.variants.integrator.has('dopri45') ? this.app.adaptiveOf(s) : null);
    this.worker.postMessage({ id: job.id, cases: cases.map((s) => ({ scenario: s, adaptive: adaptive(s) })) });
    this.showProgress({ caseIndex: 0, t: 0, t_end: cases[0].t_end });
    this.app.emit('heavy', { state: 'running', estimatedMs: total });
  }

  message(data) {
    const job = this.job;
    if (data.fatal) return this.failed(job, new Error(`The background run could not load the core: ${data.fatal}`));
    if (!job || data.id !== job.id) return;
    if (data.progress) return this.showProgress(data.progress);
    this.job = null;
    this.bar.hidden = true;
    if (data.error) {
      const error = Object.assign(new Error(data.error.message), data.error);
      this.app.showError(error, job.changes, job.cases);
      return;
    }
    // (measured as the page's other updates are: the main thread's part, taking the runs in and drawing)
    performance.mark('hillsim:update-start');
    const runs = data.results.map(({ result, unstable }, i) => this.app.runFromWorker(job.cases[i], result, unstable, i));
    this.app.accept(job.changes, runs);
    performance.mark('hillsim:update-end');
    performance.measure('hillsim:update', 'hillsim:update-start', 'hillsim:update-end');
    this.app.emit('heavy', { state: 'done', ms: performance.now() - job.started, estimatedMs: job.estimated });
  }

  failed(job, error) {
    this.stop();
    if (job) this.app.showError(error, job.changes, job.cases);
  }

  showProgress({ caseIndex, t, t_end }) {
    const n = this.job?.cases.length ?? 1;
    this.bar.hidden = false;
    this.progress.max = n;
    this.progress.value = caseIndex + Math.min(1, t / t_end);
    this.bar.dataset.t = String(t);
    this.barText.textContent = `Running ${n > 1 ? `case ${LETTERS[caseIndex]} of ${n}` : 'the case'} in the background: t = ${t.toPrecision(4)} s of ${t_end} s. The last finished run stays on screen.`;
  }

  /** Cancel the running request: the worker is terminated (it stops at once) and replaced. */
  cancel() {
    const job = this.job;
    if (!job) return;
    this.stop();
    this.app.cancelled(job.changes);
    this.app.emit('heavy', { state: 'cancelled' });
  }

  stop() {
    const job = this.job;
    this.job = null;
    this.bar.hidden = true;
    const old = this.worker;
    this.worker = null;
    if (old && job) {
      // told to stop, it ends its slice and says so (within ~10 ms); then it is terminated,
      // idle (a busy worker takes Chromium 2 s to kill); a silent one goes after 250 ms anyway
      // the fresh worker is started after that, not beside it: compiling its core would take the
      // CPU the stopping one needs to read the Cancel (a request meanwhile starts one itself)
      const asked = performance.now();
      const kill = () => {
        clearTimeout(timer);
        old.terminate();
        this.bar.dataset.stoppedMs = (performance.now() - asked).toFixed(1);
        this.warmUp();
      };
      const timer = setTimeout(kill, 250);
      old.onmessage = ({ data }) => { if (data.cancelled || data.results || data.error) kill(); };
      old.postMessage({ cancel: job.id });
    } else {
      old?.terminate();
      this.warmUp();
    }
  }

  /** A fresh worker, loading its core while nothing waits for it. */
  warmUp() {
    if (this.worker) return;
    try {
      this.worker = startCaseWorker(this.wasm);
    } catch {
      this.worker = null;
    }
  }

  /** Over budget: say why, with the numbers; run it only if the user says so. */
  holdForChoice(cases, changes, costs, total) {
    const worst = costs.reduce((w, c, i) => (c.ms > costs[w].ms ? i : w), 0);
    const e = costs[worst].estimate;
    const what = cases.length > 1 ? `Case ${LETTERS[worst]}` : 'This case';
    const text = `Not run: ${what} (t_end = ${cases[worst].t_end} s) is estimated at ${fmtMs(costs[worst].ms)} of work here `
      + `(${fmtCount(e.steps)} steps, ${fmtCount(e.rhs_evaluations)} evaluations, ${fmtCount(e.rows)} rows)`
      + `${cases.length > 1 ? `, ${fmtMs(total)} for all ${cases.length} cases` : ''}; the page runs up to ${fmtMs(BUDGET_MS)} without asking.`;
    const anyway = h('button', 'hs-btn', { type: 'button', 'data-heavy': 'run-anyway' }, 'Run anyway in the background');
    const copy = h('button', 'hs-btn', { type: 'button', 'data-heavy': 'copy-cli' }, 'Copy the CLI command');
    const command = h('textarea', 'hs-heavy-cli', { readonly: '', rows: '2', 'aria-label': 'CLI command' });
    command.value = cases.map((s, i) => cliCommand(s, i)).join('\n');
    command.hidden = true;
    const status = h('span', 'hs-heavy-status', { 'aria-live': 'polite' });
    anyway.addEventListener('click', () => {
      this.budget.hidden = true;
      this.app.runAnyway(cases, changes);
    });
    copy.addEventListener('click', async () => {
      command.hidden = false;
      command.select();
      try {
        await navigator.clipboard.writeText(command.value);
        status.textContent = 'Copied. It runs the case natively with the hillsim CLI.';
      } catch {
        status.textContent = 'Copy the command above by hand (no clipboard here).';
      }
    });
    this.budget.replaceChildren(h('p', 'hs-heavy-why', {}, text), anyway, copy, command, status);
    this.budget.hidden = false;
    this.app.overBudget(changes, text);
    this.app.emit('heavy', { state: 'over-budget', estimatedMs: total });
  }

  destroy() {
    this.job = null;
    this.worker?.terminate();
    this.worker = null;
    this.bar.remove();
    this.budget.remove();
  }
}

/** A small element maker (this file stays import-free for the worker). */
function h(tag, cls, attrs = {}, text = '') {
  const el = document.createElement(tag);
  el.className = cls;
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  if (text) el.textContent = text;
  return el;
}
