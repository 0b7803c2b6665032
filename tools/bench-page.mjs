// Page latency in headless Chromium (issue 5, part 4).
//
//   node tools/bench-page.mjs [--out target/bench/page.json] [--quick] [--only ready|pages|experiments]
//
// - time to the `hillsim:ready` mark when `dist/hillsim.html` is opened from file:// (fresh
//   browser context each time; the mark's startTime is from navigation start);
// - p50/p95 of the `performance.measure` entries named `hillsim:update` while a slider that
//   applies to every case (the mass, else the first shared slider) is dragged end to end with the
//   mouse: each entry covers re-simulating all cases and redrawing every chart;
// - `sweep()` of the wasm core for 100 log-spaced K_SE values on assignment-part2, timed inside
//   the page (index.html served over a local HTTP server, so the page's own module instance is
//   imported and reused).
// - the Experiments view: per experiment and model, the re-run latency (request → result drawn)
//   for single slider steps and during a drag, and the main thread's share (drawing the result).
// Anything that is not there yet (dist/hillsim.html, index.html, the marks, a slider) is skipped
// with a note in the output instead of failing the whole benchmark.

import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const outIndex = args.indexOf('--out');
const outPath = path.resolve(root, outIndex >= 0 ? args[outIndex + 1] : 'target/bench/page.json');
const quick = args.includes('--quick');
// `--only experiments` (or another part: ready, pages): run that part alone
const onlyIndex = args.indexOf('--only');
const only = onlyIndex >= 0 ? args[onlyIndex + 1] : null;
const part = (name) => !only || only === name;
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const CHROME_ARGS = ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run'];
// the page's stiffness range, from the page itself (www/sweep.js runs in node: no DOM at import)
const { SWEEP_RANGE } = await import(pathToFileURL(path.join(root, 'www', 'sweep.js')).href);

const result = { notes: [] };
const note = (text) => { result.notes.push(text); console.log(`note: ${text}`); };
const save = () => {
  fs.mkdirSync(path.dirname(outPath), { recursive: true });
  fs.writeFileSync(outPath, JSON.stringify(result, null, 1));
  console.log(`wrote ${path.relative(root, outPath)}`);
};
const quantile = (values, q) => {
  const v = [...values].sort((a, b) => a - b);
  if (!v.length) return null;
  const pos = (v.length - 1) * q;
  const lo = Math.floor(pos), hi = Math.ceil(pos);
  return v[lo] + (v[hi] - v[lo]) * (pos - lo);
};

let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  note(`playwright-core is not installed (${e.message}); page benchmarks skipped`);
  save();
  process.exit(0);
}
if (!fs.existsSync(CHROMIUM)) {
  note(`${CHROMIUM} not found; page benchmarks skipped`);
  save();
  process.exit(0);
}

// a static server for the repository (index.html needs http: for its ES modules and wasm)
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css', '.wasm': 'application/wasm', '.svg': 'image/svg+xml', '.json': 'application/json' };
const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  const file = path.join(root, decodeURIComponent(url.pathname));
  if (!file.startsWith(root) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
    res.writeHead(404).end();
    return;
  }
  res.writeHead(200, { 'content-type': TYPES[path.extname(file)] || 'application/octet-stream', 'cache-control': 'no-store' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const origin = `http://127.0.0.1:${server.address().port}`;

const browser = await chromium.launch({ executablePath: CHROMIUM, args: CHROME_ARGS, headless: true });
result.chromium = browser.version();
const errorsOf = (page) => {
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  return errors;
};

async function readyTime(page, timeout = 15000) {
  await page.waitForFunction(() => performance.getEntriesByName('hillsim:ready').length > 0, null, { timeout });
  return page.evaluate(() => performance.getEntriesByName('hillsim:ready')[0].startTime);
}

try {
  // ---- time to ready, dist/hillsim.html from file:// -------------------------------------
  const distFile = path.join(root, 'dist', 'hillsim.html');
  if (!part('ready')) {
    // skipped by --only
  } else if (!fs.existsSync(distFile)) {
    note('dist/hillsim.html does not exist (run `make dist`); time-to-ready skipped');
  } else {
    const times = [];
    const runs = quick ? 3 : 7;
    for (let i = 0; i < runs; i++) {
      const context = await browser.newContext();
      const page = await context.newPage();
      const errors = errorsOf(page);
      try {
        await page.goto(pathToFileURL(distFile).href);
        times.push(await readyTime(page));
      } catch (e) {
        note(`dist/hillsim.html: no hillsim:ready mark (${e.message.split('\n')[0]})${errors.length ? '; page errors: ' + errors.slice(0, 3).join(' | ') : ''}`);
        await context.close();
        break;
      }
      await context.close();
    }
    if (times.length) {
      result.ready_file = { runs: times, first_ms: times[0], p50_ms: quantile(times, 0.5), max_ms: Math.max(...times), bytes: fs.statSync(distFile).size };
      console.log(`dist/hillsim.html (file://) to hillsim:ready: first ${times[0].toFixed(0)} ms, median ${result.ready_file.p50_ms.toFixed(0)} ms, max ${result.ready_file.max_ms.toFixed(0)} ms`);
    }
  }

  // ---- slider drag and sweep on a page ------------------------------------------------------
  // prefer the shipped single file; fall back to index.html over http
  const targets = [];
  if (!part('pages')) {
    // skipped by --only
  } else if (fs.existsSync(distFile)) targets.push({ name: 'dist/hillsim.html (file://)', url: pathToFileURL(distFile).href });
  if (part('pages') && fs.existsSync(path.join(root, 'index.html'))) targets.push({ name: 'index.html (http)', url: `${origin}/index.html` });
  if (part('pages') && !targets.length) note('neither dist/hillsim.html nor index.html exists; slider and sweep timings skipped');

  for (const target of targets) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await context.newPage();
    const errors = errorsOf(page);
    try {
      await page.goto(target.url);
      await readyTime(page);
    } catch (e) {
      note(`${target.name}: no hillsim:ready mark (${e.message.split('\n')[0]}); skipped`);
      await context.close();
      continue;
    }
    const entry = { page: target.name };
    // collect every update measure (the app trims its own list)
    await page.evaluate(() => {
      window.__hsUpdates = [];
      new PerformanceObserver((list) => {
        for (const e of list.getEntries()) if (e.name === 'hillsim:update') window.__hsUpdates.push(e.duration);
      }).observe({ type: 'measure' });
    });
    const sliderSelectors = ['.hs-control[data-param="mass"] input[type=range]', '.hs-control[data-param="tau"] input[type=range]', '.hs-control input[type=range].hs-range'];
    let slider = null, sliderName = null;
    for (const sel of sliderSelectors) {
      const handle = page.locator(sel).first();
      if ((await handle.count()) && (await handle.isVisible())) { slider = handle; sliderName = sel; break; }
    }
    const cases = await page.evaluate(() => document.querySelectorAll('[data-case]').length || null).catch(() => null);
    if (!slider) {
      note(`${target.name}: no visible slider found; drag skipped`);
    } else {
      await slider.scrollIntoViewIfNeeded();
      const box = await slider.boundingBox();
      const y = box.y + box.height / 2;
      const passes = quick ? 1 : 2;
      const steps = 60;
      for (let pass = 0; pass < passes; pass++) {
        const [from, to] = pass % 2 ? [box.x + box.width - 3, box.x + 3] : [box.x + 3, box.x + box.width - 3];
        await page.mouse.move(from, y);
        await page.mouse.down();
        for (let i = 1; i <= steps; i++) {
          await page.mouse.move(from + ((to - from) * i) / steps, y);
          await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
        }
        await page.mouse.up();
        await page.waitForTimeout(300);
      }
      const d = await page.evaluate(() => window.__hsUpdates);
      if (!d.length) {
        note(`${target.name}: dragging ${sliderName} produced no hillsim:update measures`);
      } else {
        entry.drag = { slider: sliderName, updates: d.length, p50_ms: quantile(d, 0.5), p95_ms: quantile(d, 0.95), max_ms: Math.max(...d), all_ms: d };
        console.log(`${target.name}: drag ${sliderName}: ${d.length} updates, p50 ${entry.drag.p50_ms.toFixed(1)} ms, p95 ${entry.drag.p95_ms.toFixed(1)} ms, max ${entry.drag.max_ms.toFixed(1)} ms`);
      }
    }
    entry.case_elements = cases;
    // the wasm sweep inside the page: needs the page's module (an http page only)
    if (target.url.startsWith('http')) {
      const sweep = await page.evaluate(async ([lo, hi, reps]) => {
        const m = await import('/www/pkg/hillsim.js');
        await m.default(); // a no-op when the app has initialised this module already
        const s = m.presetScenario('assignment-part2');
        const n = 100;
        const values = Float64Array.from({ length: n }, (_, i) => lo * (hi / lo) ** (i / (n - 1)));
        m.sweep(s, 'k_se', values); // warm-up
        const times = [];
        for (let r = 0; r < reps; r++) {
          const t0 = performance.now();
          m.sweep(s, 'k_se', values);
          times.push(performance.now() - t0);
        }
        const one = [];
        for (let r = 0; r < reps; r++) {
          const t0 = performance.now();
          m.simulate(s);
          one.push(performance.now() - t0);
        }
        return { times, simulate_ms: one };
      }, [SWEEP_RANGE[0], SWEEP_RANGE[1], quick ? 5 : 11]).catch((e) => ({ error: e.message }));
      if (sweep.error) note(`${target.name}: sweep timing failed: ${sweep.error}`);
      else {
        entry.sweep100 = { range: SWEEP_RANGE, runs_ms: sweep.times, p50_ms: quantile(sweep.times, 0.5), min_ms: Math.min(...sweep.times), max_ms: Math.max(...sweep.times) };
        entry.simulate_part2 = { runs_ms: sweep.simulate_ms, p50_ms: quantile(sweep.simulate_ms, 0.5) };
        console.log(`${target.name}: sweep() of 100 K_SE values (${SWEEP_RANGE.join('..')} N/m) on assignment-part2: median ${entry.sweep100.p50_ms.toFixed(1)} ms (min ${entry.sweep100.min_ms.toFixed(1)}, max ${entry.sweep100.max_ms.toFixed(1)})`);
      }
      try {
        const reloadTimes = [];
        for (let i = 0; i < (quick ? 2 : 5); i++) {
          const p = await context.newPage();
          await p.goto(target.url);
          reloadTimes.push(await readyTime(p));
          await p.close();
        }
        entry.ready_http = { runs: reloadTimes, p50_ms: quantile(reloadTimes, 0.5) };
      } catch (e) {
        note(`${target.name}: ready timing failed: ${e.message.split('\n')[0]}`);
      }
    }
    if (errors.length) entry.page_errors = errors.slice(0, 10);
    (result.pages ??= []).push(entry);
    await context.close();
  }

  // ---- the Experiments view: re-run latency per experiment, both models ----------------------
  // index.html over http (the experiments run in its worker). For each experiment: (a) single
  // steps of a model slider (a key press, then wait until the newest result is drawn): request →
  // drawn; (b) a mouse drag of the same slider: request → drawn of each result shown (latest wins:
  // includes waiting for the run in progress), the main thread's drawing per result, and the
  // page's own update (re-simulating the cases) meanwhile. "compute": experiment() alone.
  // A second pass with no Worker (the page then runs them on the main thread) for comparison.
  // `--worker-only`: the worker pass alone
  for (const noWorker of part('experiments') && fs.existsSync(path.join(root, 'www', 'experiments.js')) ? (args.includes('--worker-only') ? [false] : [false, true]) : []) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await context.newPage();
    if (noWorker) await page.addInitScript(() => { delete window.Worker; });
    const errors = errorsOf(page);
    const EXP = '[data-panel=experiments]';
    const shown = () => page.$eval(EXP, (el) => Number(el.dataset.shown || 0));
    const waitShown = (n, name) => page.waitForFunction(([sel, k, nm]) => {
      const el = document.querySelector(sel);
      return el.dataset.state === 'done' && el.dataset.experiment === nm && Number(el.dataset.shown || 0) > k;
    }, [EXP, n, name], { timeout: 30000 });
    const measures = (name) => page.evaluate((nm) => performance.getEntriesByName(nm).map((e) => e.duration), name);
    const stats = (d) => ({ n: d.length, p50_ms: quantile(d, 0.5), p95_ms: quantile(d, 0.95), max_ms: d.length ? Math.max(...d) : null, all_ms: d });
    const models = [['course (assignment-part2)', 'assignment-part2', 'tau'], ['Millard (millard-isometric)', 'millard-isometric', 'tau_act']];
    try {
      await page.goto(`${origin}/index.html`);
      await readyTime(page);
      const names = await page.$$eval(`${EXP} select option`, (os) => os.map((o) => o.value));
      const pass = { where: null, runs: [] };
      (result.experiments ??= []).push(pass);
      for (const [label, preset, param] of models) {
        await page.selectOption('.hs-scenario select >> nth=0', preset);
        await page.waitForTimeout(500);
        const slider = page.locator(`[data-param=${param}] input[type=range]`);
        for (const name of names) {
          let n = await shown();
          await page.selectOption(`${EXP} select`, name);
          await waitShown(n, name);
          pass.where = (await page.textContent(`${EXP} .hs-status`)).match(/\(([^)]+)\)/)?.[1] ?? null;
          const clear = () => page.evaluate(() => ['hillsim:experiment', 'hillsim:experiment-draw', 'hillsim:experiment-compute', 'hillsim:update'].forEach((m) => performance.clearMeasures(m)));
          await clear();
          // (a) one step at a time
          const steps = quick ? 5 : 12;
          for (let i = 0; i < steps; i++) {
            n = await shown();
            await slider.focus();
            await page.keyboard.press(i % 2 ? 'ArrowLeft' : 'ArrowRight');
            await waitShown(n, name);
          }
          const single = await measures('hillsim:experiment');
          const singleDraw = await measures('hillsim:experiment-draw');
          const singleCompute = await measures('hillsim:experiment-compute');
          // (b) a drag
          await clear();
          await slider.scrollIntoViewIfNeeded();
          const box = await slider.boundingBox();
          const y = box.y + box.height / 2;
          n = await shown();
          await page.mouse.move(box.x + box.width * 0.2, y);
          await page.mouse.down();
          const moves = quick ? 20 : 40;
          for (let i = 1; i <= moves; i++) {
            await page.mouse.move(box.x + box.width * (0.2 + (0.5 * i) / moves), y);
            await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
          }
          await page.mouse.up();
          await waitShown(n, name);
          await page.waitForFunction((sel) => document.querySelector(sel).dataset.state === 'done', EXP);
          const drag = await measures('hillsim:experiment');
          const entry = {
            model: label, experiment: name,
            step: stats(single), step_draw: stats(singleDraw), step_compute: stats(singleCompute),
            drag: stats(drag), drag_draw: stats(await measures('hillsim:experiment-draw')), drag_update: stats(await measures('hillsim:update')),
          };
          pass.runs.push(entry);
          const f = (x) => (x == null ? '—' : x.toFixed(1));
          console.log(`experiments ${label} ${name}: step p50 ${f(entry.step.p50_ms)} / p95 ${f(entry.step.p95_ms)} ms (compute p50 ${f(entry.step_compute.p50_ms)} ms, ${pass.where}); drag ${entry.drag.n} shown, p50 ${f(entry.drag.p50_ms)} / p95 ${f(entry.drag.p95_ms)} ms; main-thread draw p95 ${f(entry.drag_draw.p95_ms)} ms; page update p95 ${f(entry.drag_update.p95_ms)} ms`);
        }
      }
    } catch (e) {
      note(`experiments: ${e.message.split('\n')[0]}`);
    }
    if (errors.length) result.experiments_errors = errors.slice(0, 10);
    await context.close();
  }
} finally {
  await browser.close();
  server.close();
}
save();
