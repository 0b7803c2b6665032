// The parameter map in the page (issue 17), headless Chromium, served with the CSP header:
// - the first 40×40 course map, from the page's first request to the refined map drawn (this
//   includes starting the workers and compiling their wasm);
// - a setting changed every 400 ms (τ stepped by the keyboard, each a new map): the coarse
//   (10×10) and refined (40×40) maps, from the change to the map drawn, median and p95;
// - the same while a drag steps τ every 20 ms: the refined map after the last step;
// - the Millard suspended map (preset tolerance), first map;
// - long tasks (> 50 ms) on the main thread, and the map's own main-thread blocks.
//   node tools/bench-map-page.mjs [--out target/bench/map-page.json] [--quick]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../tests/e2e/server.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const arg = (name) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : null; };
const quick = process.argv.includes('--quick');
const server = await startServer(root, { csp: true });
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu'] });
const pct = (v, q) => [...v].sort((a, b) => a - b)[Math.min(v.length - 1, Math.floor(q * v.length))];
const stats = (v) => ({ n: v.length, median: pct(v, 0.5), p95: pct(v, 0.95), max: Math.max(...v) });
const out = { date: new Date().toISOString(), chromium: browser.version() };

async function open(query = '') {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  await ctx.addInitScript(() => {
    window.__long = [];
    new PerformanceObserver((l) => l.getEntries().forEach((e) => window.__long.push(e.duration))).observe({ type: 'longtask', buffered: true });
  });
  const p = await ctx.newPage();
  await p.goto(`${server.url}/index.html${query}`);
  return p;
}
const shown = (p) => p.$eval('[data-panel=map]', (el) => Number(el.dataset.shown || 0));
const waitMap = (p, n) => p.waitForFunction((k) => { const el = document.querySelector('[data-panel=map]'); return el?.dataset.state === 'done' && Number(el.dataset.shown || 0) > k; }, n, { timeout: 120000 });
const measures = (p, name) => p.evaluate((n) => performance.getEntriesByName(n).map((e) => e.duration), name);
const clear = (p) => p.evaluate(() => { window.__long = []; for (const n of ['hillsim:map-coarse', 'hillsim:map-refined', 'hillsim:map-main']) performance.clearMeasures(n); });

const p = await open('?preset=assignment-part2'); // (the K_SE × mass map of the targets; the default preset is part 1)
await waitMap(p, 0);
out.first_course_map_ms = (await measures(p, 'hillsim:map-refined'))[0];
out.workers = Number(await p.$eval('[data-panel=map]', (el) => el.dataset.workers));
// settings one at a time
await clear(p);
await p.focus('[data-param=tau] input[type=range]');
for (let i = 0; i < (quick ? 5 : 20); i += 1) {
  const n = await shown(p);
  await p.keyboard.press(i % 2 ? 'ArrowLeft' : 'ArrowRight');
  await waitMap(p, n);
  await p.waitForTimeout(150);
}
out.change = { coarse_ms: stats(await measures(p, 'hillsim:map-coarse')), refined_ms: stats(await measures(p, 'hillsim:map-refined')), long_tasks_ms: await p.evaluate(() => window.__long), map_main_thread_ms: stats(await measures(p, 'hillsim:map-main')) };
// a drag
await clear(p);
const drags = [];
for (let r = 0; r < (quick ? 2 : 6); r += 1) {
  const n = await shown(p);
  for (let i = 0; i < 15; i += 1) {
    await p.keyboard.press(r % 2 ? 'ArrowLeft' : 'ArrowRight');
    await p.waitForTimeout(20);
  }
  const t0 = Date.now();
  await waitMap(p, n);
  drags.push(Date.now() - t0);
  await p.waitForTimeout(300);
}
out.drag = { refined_after_last_step_ms: stats(drags), coarse_ms: stats(await measures(p, 'hillsim:map-coarse')), long_tasks_ms: await p.evaluate(() => window.__long) };
// Millard suspended
const n = await shown(p);
await clear(p);
await p.selectOption('.hs-scenario select >> nth=0', 'millard-suspended');
await waitMap(p, n);
out.millard_first_map_ms = (await measures(p, 'hillsim:map-refined')).at(-1);
console.log(JSON.stringify(out, null, 2));
if (arg('--out')) fs.writeFileSync(arg('--out'), JSON.stringify(out, null, 2));
await browser.close();
await server.close();
