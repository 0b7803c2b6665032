// Issue 19, heavy runs never freeze the page: the budget message for a link's heavy case, the
// background run (progress, no long task, Cancel within 100 ms), a typed few-hundred-ms case in
// the worker with the sliders responsive, and the same from file:// (dist/hillsim.html).
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { pathToFileURL } from 'node:url';

export async function heavyChecks(t) {
  const { check, assert, assertTime, browser, closePage, readResults, expectMatches, cliRun, cli, HOME, ROOT } = t;
  const heavyScenario = JSON.parse(cli(['scenario', 'millard-suspended', '--set', 't_end=10000', '--set', 'tolerance=1e-13', '--set', 'output_dt=10']));
  const link = (base, cases) => `${base}#s=${encodeURIComponent(JSON.stringify({ v: 1, cases }))}`;

  /** A page that records its long tasks from the start (PerformanceObserver 'longtask'). */
  async function open(url) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await context.newPage();
    page.errors = [];
    page.on('pageerror', (e) => page.errors.push(`pageerror: ${e.message}`));
    page.on('console', (m) => { if (m.type() === 'error') page.errors.push(`console: ${m.text()}`); });
    await page.addInitScript(() => {
      window.__long = [];
      window.__csp = [];
      document.addEventListener('securitypolicyviolation', (e) => window.__csp.push(`${e.violatedDirective} ${e.blockedURI}`));
      new PerformanceObserver((l) => { for (const e of l.getEntries()) window.__long.push({ start: e.startTime, duration: e.duration }); }).observe({ type: 'longtask', buffered: true });
    });
    await page.goto(url);
    await page.waitForFunction(() => performance.getEntriesByName('hillsim:ready').length > 0, null, { timeout: 15000 });
    return page;
  }
  const caseWorkers = (p) => p.workers().filter((w) => /case-worker|^blob:/.test(w.url()));
  const longSince = (p, since) => p.evaluate((s) => window.__long.filter((e) => e.start >= s).map((e) => e.duration), since);
  /** Waits until the page's own start (the defaults' runs, sweep and map) has let the main thread be:
   * no long task for `quietMs` (at most 20 s), so that what is measured next is the step under test. */
  const settle = (p, quietMs = 600) => p.waitForFunction((q) => {
    const last = window.__long.reduce((m, e) => Math.max(m, e.start + e.duration), 0);
    return performance.now() - last > q;
  }, quietMs, { timeout: 20000, polling: 100 });

  /** The budget message, Run anyway, progress, long tasks, Cancel: on the page at `base`. */
  async function budgetRunCancel(base, where) {
    const p = await open(link(base, [heavyScenario]));
    const budget = p.locator('[data-heavy=budget]');
    await budget.waitFor({ state: 'visible', timeout: 5000 });
    const why = await budget.textContent();
    assert(/estimated at [\d.]+ s of work/.test(why) && /t_end = 10000 s/.test(why) && /million steps/.test(why), `budget message: ${why}`);
    // nothing runs until asked: no case worker, the defaults (case A is assignment-part1) on screen;
    // (the page's own start — the defaults' sweep, the map — is let finish before measuring)
    await settle(p);
    const before = await readResults(p);
    assert(!(await p.isVisible('[data-heavy=progress]')), 'progress shown before Run anyway');
    const workersBefore = caseWorkers(p).length;
    assert(workersBefore === 0 || where === 'file', `${workersBefore} case workers before Run anyway`);
    const clicked = await p.evaluate(() => performance.now());
    await p.click('[data-heavy=run-anyway]');
    await p.locator('[data-heavy=progress]').waitFor({ state: 'visible', timeout: 5000 });
    await p.waitForFunction(() => Number(document.querySelector('[data-heavy=progress]').dataset.t) > 0, null, { timeout: 10000 });
    const t1 = Number(await p.$eval('[data-heavy=progress]', (el) => el.dataset.t));
    await p.waitForTimeout(1500);
    const t2 = Number(await p.$eval('[data-heavy=progress]', (el) => el.dataset.t));
    assert(t2 > t1, `the progress did not advance (${t1} → ${t2} s)`);
    const value = await p.$eval('[data-heavy=progress] progress', (el) => el.value);
    assert(value > 0 && value < 1, `progress value ${value}`);
    const long = await longSince(p, clicked);
    const worst = Math.max(0, ...long);
    assertTime(worst <= 50, `long tasks while running: ${long.map((d) => d.toFixed(0)).join(', ')} ms`);
    // Cancel: the worker is terminated at once (and a fresh one started), the previous run stays
    const running = caseWorkers(p);
    const gone = Promise.race(running.map((w) => new Promise((r) => w.once('close', () => r(Date.now())))));
    const cancelAt = Date.now();
    await p.click('[data-heavy=progress] button');
    // (a terminated worker leaves the page's list of workers when it has stopped)
    const closedAt = await Promise.race([gone, (async () => {
      while (running.some((w) => p.workers().includes(w)) && Date.now() - cancelAt < 2000) await new Promise((r) => setTimeout(r, 5));
      return Date.now();
    })()]);
    const latency = closedAt - cancelAt;
    // the run stops within 100 ms (the worker says so, between two slices, and is terminated
    // idle); the browser then reports it gone (a busy worker would take Chromium 2 s)
    await p.waitForFunction(() => document.querySelector('[data-heavy=progress]').dataset.stoppedMs, null, { timeout: 2000 });
    const stopped = Number(await p.$eval('[data-heavy=progress]', (el) => el.dataset.stoppedMs));
    assertTime(stopped <= 100, `the run stopped ${stopped} ms after Cancel`);
    assertTime(latency <= 1000, `the worker closed ${latency} ms after Cancel`);
    assert(!(await p.isVisible('[data-heavy=progress]')), 'progress still shown after Cancel');
    const after = await readResults(p);
    assert(JSON.stringify(after) === JSON.stringify(before), 'the run on screen changed after Cancel');
    assert(!p.errors.length, p.errors.join(' | '));
    assert(!(await p.evaluate(() => window.__csp)).length, 'CSP violations');
    console.log(`     ${where}: progress ${t1.toFixed(0)} → ${t2.toFixed(0)} s in 1.5 s; longest task while running ${worst.toFixed(0)} ms (${long.length} over 50 ms); run stopped ${stopped} ms after Cancel, the browser reported the worker gone after ${latency} ms`);
    await closePage(p);
  }

  await check('heavy: a link holding the 10,000 s Millard case shows the budget message and runs nothing; Run anyway → progress, no long task over 50 ms; Cancel within 100 ms keeps the previous run', async () => {
    await budgetRunCancel(HOME, 'served');
  });

  await check('heavy: a long run is drawn from its buckets\' ends and extremes (every column\'s peaks and end points kept, a bounded row count)', async () => {
    const { drawnColumns } = await import(pathToFileURL(path.join(ROOT, 'www', 'decimate.js')).href);
    assert(drawnColumns({ time: Float64Array.from({ length: 8000 }, (_, i) => i) }) === null, 'a run of 8000 rows is drawn whole');
    const n = 600001;
    const time = Float64Array.from({ length: n }, (_, i) => i * 5e-4);
    // a fast oscillation (period 7 rows) with one spike, a ramp, and a column of another length
    const force = time.map((t, i) => Math.sin((2 * Math.PI * i) / 7) * (1 + t / 300) + (i === 123457 ? 50 : 0));
    const ramp = time.map((t) => -2 * t);
    const drawn = drawnColumns({ time, force, ramp, curve: [1, 2, 3] });
    const rows = drawn.time.length;
    assert(rows <= 4 * 2000 && rows >= 2000, `${rows} rows drawn`);
    assert(drawn.curve.length === 3, 'a column of another length is kept as it is');
    const extremes = (c) => [c.reduce((a, b) => Math.min(a, b)), c.reduce((a, b) => Math.max(a, b)), c[0], c[c.length - 1]];
    for (const [name, c] of [['time', time], ['force', force], ['ramp', ramp]]) {
      assert(JSON.stringify(extremes(drawn[name])) === JSON.stringify(extremes(c)), `${name}: drawn ${extremes(drawn[name])} against ${extremes(c)}`);
    }
    // the rows are the run's own rows, in order: each drawn row is one of the run's (t ↔ force)
    for (let j = 1; j < rows; j += 1) assert(drawn.time[j] > drawn.time[j - 1], 'rows out of order');
    const k = Math.round(drawn.time[777] / 5e-4);
    assert(drawn.force[777] === force[k] && drawn.ramp[777] === ramp[k], 'a drawn row mixes rows');
  });

  await check('heavy: a case of a few hundred ms typed into a box runs in the worker with progress, sliders stay responsive, results equal the CLI', async () => {
    const p = await open(`${HOME}?preset=millard-suspended`);
    await settle(p); // the page's own start (the sweep, the map) first
    await p.evaluate(() => { window.__heavy = []; });
    const frames = p.evaluate(() => new Promise((resolve) => {
      // frame gaps for 1.5 s from now: the main thread stays free while the worker runs
      const gaps = [];
      let last = performance.now();
      const start = last;
      const bar = () => !document.querySelector('[data-heavy=progress]')?.hidden;
      const tick = (now) => { if (bar()) gaps.push(now - last); last = now; if (now - start < 1500) requestAnimationFrame(tick); else resolve(gaps); };
      requestAnimationFrame(tick);
    }));
    const box = p.locator('[data-param=t_end] input.hs-number');
    await box.fill('300');
    await box.press('Enter');
    await p.locator('[data-heavy=progress]').waitFor({ state: 'visible', timeout: 5000 });
    // a slider moved while it runs: handled at once (the run is superseded and restarted with it)
    const slider = p.locator('[data-param=mass] input[type=range]');
    // the key's input delay, in the page: from the event's time stamp to its handler
    await slider.evaluate((el) => el.addEventListener('input', (e) => { window.__inputDelay = performance.now() - e.timeStamp; }, { once: true }));
    await slider.focus();
    await p.keyboard.press('ArrowRight');
    await p.waitForFunction(() => window.__inputDelay != null, null, { timeout: 5000 });
    const handled = await p.evaluate(() => window.__inputDelay);
    const gaps = await frames;
    const worstGap = Math.max(...gaps);
    const sorted = [...gaps].sort((a, b) => a - b);
    const p95 = sorted[Math.floor(sorted.length * 0.95)] ?? 0;
    // (one scheduling hiccup of a loaded host is not the page's: the p95, and a cap on the worst)
    assertTime(gaps.length >= 5 && p95 < 50 && worstGap < 150, `${gaps.length} frames while the worker ran: p95 gap ${p95.toFixed(0)} ms, worst ${worstGap.toFixed(0)} ms`);
    assertTime(handled < 100, `the slider key took ${handled.toFixed(0)} ms`);
    const doneAt = await p.evaluate(() => performance.now());
    await p.locator('[data-heavy=progress]').waitFor({ state: 'hidden', timeout: 30000 });
    await p.waitForTimeout(300);
    // taking in two runs of 600 k rows: drawn from the worker's 2000 buckets, not from every row
    // (3.3 s of main thread before, ~0.2 s after, on an idle 2-core host)
    const afterLong = Math.max(0, ...(await longSince(p, doneAt)));
    assertTime(afterLong < 1000, `the finished runs took the main thread ${afterLong.toFixed(0)} ms`);
    const hash = await p.evaluate(() => location.hash);
    const cases = JSON.parse(decodeURIComponent(hash.slice(3))).cases;
    assert(cases[0].t_end === 300, `t_end ${cases[0].t_end}`);
    const shown = await readResults(p);
    // the CLI's summary (batch: summary-only, the same bits as a full run; 600 k rows would not fit a pipe)
    const summary = JSON.parse(execFileSync(t.HILLSIM, ['batch'], { input: `${JSON.stringify(cases[0])}\n`, encoding: 'utf8' }));
    expectMatches(shown, 'A', summary);
    assert(!p.errors.length, p.errors.join(' | '));
    console.log(`     t_end 300 s ran in the worker; ${gaps.length} frames, p95 gap ${p95.toFixed(0)} ms, longest ${worstGap.toFixed(0)} ms; slider key handled in ${handled.toFixed(0)} ms; longest task taking the results in ${afterLong.toFixed(0)} ms`);
    await closePage(p);
  });

  await check('heavy: embed.html with the heavy link shows the budget message; mount()\'s setScenario of it is refused (over_budget) without running, the host page never blocked over 50 ms', async () => {
    const e = await open(link(`${t.origin}/embed.html`, [heavyScenario]));
    await e.locator('[data-heavy=budget]').waitFor({ state: 'visible', timeout: 5000 });
    assert(/estimated at [\d.]+ s of work/.test(await e.textContent('[data-heavy=budget]')), 'no budget message in the embed');
    await closePage(e);
    const p = await open(`${t.origin}/tests/e2e/two-instances.html`).catch(() => null) ?? null;
    const page = p;
    assert(page, 'the host page did not open');
    await settle(page); // the two instances' own start (sweeps) first
    const since = await page.evaluate(() => performance.now());
    const outcome = await page.evaluate(async (s) => {
      const [first] = await window.hillsimInstances;
      try {
        await first.setScenario(0, s);
        return 'resolved';
      } catch (err) {
        return err.kind ?? err.message;
      }
    }, heavyScenario);
    assert(outcome === 'over_budget', `setScenario: ${outcome}`);
    await page.waitForSelector('[data-heavy=budget]:not([hidden])', { timeout: 5000 });
    const long = await longSince(page, since);
    assertTime(!long.some((d) => d > 50), `host long tasks: ${long.join(', ')} ms`);
    await closePage(page);
  });

  await check('heavy: dist/hillsim.html from file:// shows the budget message; Run anyway runs in a blob: worker; Cancel within 100 ms', async () => {
    const file = path.join(ROOT, 'dist', 'hillsim.html');
    try { execFileSync(process.execPath, [path.join(ROOT, 'tools', 'build-dist.mjs')], { cwd: ROOT, stdio: 'ignore' }); } catch { /* over budget: still written */ }
    assert(fs.existsSync(file), 'dist/hillsim.html was not written');
    await budgetRunCancel(pathToFileURL(file).href, 'file');
  });
}
