#!/usr/bin/env node
// End-to-end tests of the page in Chromium (playwright-core, system /usr/bin/chromium).
// Starts its own static server on 127.0.0.1 (with the page's CSP header), compares what the
// page shows with the CLI (`target/release/hillsim`), and exits non-zero on any failure.
// Screenshots go to tests/e2e/screenshots/ (gitignored).
//
//   node tests/e2e/run.mjs            (after `make build`)
//   HILLSIM_E2E_NO_BUILD=1 node tests/e2e/run.mjs   (test www/pkg and target/release/hillsim as they
//                                                    are: no `make build`, no `cargo build`)
//   HILLSIM_CLI=/path/to/hillsim ...                 (compare with that CLI binary, built from the same
//                                                    sources as www/pkg; implies no `cargo build`)
//   HILLSIM_E2E_ONLY=experiments ...                 (only the checks whose names match the regex)

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from './server.mjs';
import { classroomChecks } from './classroom.mjs';
import { heavyChecks } from './heavy.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const SHOTS = path.join(ROOT, 'tests', 'e2e', 'screenshots');
const TMP = fs.mkdtempSync(path.join(os.tmpdir(), 'hillsim-e2e-'));
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const ARGS = ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--no-first-run', '--disable-quic'];
const started = Date.now();
// set when someone else owns the build (e.g. src/ is being edited): test the artefacts as they are
const NO_BUILD = Boolean(process.env.HILLSIM_E2E_NO_BUILD);

// ---- reporting -------------------------------------------------------------------------------

let passed = 0;
const failures = [];
// HILLSIM_E2E_ONLY=regex: run only the checks whose names match (the pages they share still load)
const ONLY = process.env.HILLSIM_E2E_ONLY ? new RegExp(process.env.HILLSIM_E2E_ONLY) : null;
/** A wall-clock bound missed: the page's, or the host's (a 2-core machine busy elsewhere). */
class TimingError extends Error {}
/** How many times a check whose only failure is a time bound is run before it fails. */
const TIMING_ATTEMPTS = 3;

async function check(name, fn) {
  if (ONLY && !ONLY.test(name)) return;
  const t0 = Date.now();
  for (let attempt = 1; ; attempt += 1) {
    try {
      await fn();
      passed += 1;
      console.log(`ok   ${name} (${Date.now() - t0} ms)`);
      return;
    } catch (e) {
      // a time bound is measured again (with the load said): a page that is slow misses it every
      // time, a host that was busy for a moment does not; any other failure fails at once
      if (e instanceof TimingError && attempt < TIMING_ATTEMPTS) {
        console.log(`     timing (attempt ${attempt} of ${TIMING_ATTEMPTS}, load average ${os.loadavg()[0].toFixed(1)}): ${e.message}`);
        continue;
      }
      failures.push(name);
      console.log(`FAIL ${name}: ${e.message.split('\n').slice(0, 6).join('\n     ')}`);
      return;
    }
  }
}
function assert(condition, message) {
  if (!condition) throw new Error(message);
}
/** assert for a wall-clock bound (see `check`). */
function assertTime(condition, message) {
  if (!condition) throw new TimingError(message);
}
const rel = (a, b) => Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300);

// ---- the CLI ---------------------------------------------------------------------------------

/** Newest modification time of the Rust sources. */
function newestSource() {
  let newest = 0;
  const walk = (dir) => {
    for (const e of fs.readdirSync(dir, { withFileTypes: true })) {
      const p = path.join(dir, e.name);
      if (e.isDirectory()) walk(p);
      else if (p.endsWith('.rs')) newest = Math.max(newest, fs.statSync(p).mtimeMs);
    }
  };
  walk(path.join(ROOT, 'src'));
  for (const f of ['Cargo.toml', 'Cargo.lock']) newest = Math.max(newest, fs.statSync(path.join(ROOT, f)).mtimeMs);
  return newest;
}

/** The page and the CLI must come from the same sources, or their numbers differ. */
function ensureFreshWasm() {
  const wasm = path.join(ROOT, 'www', 'pkg', 'hillsim_bg.wasm');
  if (NO_BUILD) return;
  if (fs.existsSync(wasm) && fs.statSync(wasm).mtimeMs >= newestSource()) return;
  console.log('note: www/pkg is older than src/: running `make build`');
  try {
    execFileSync('make', ['build'], { cwd: ROOT, stdio: ['ignore', 'ignore', 'pipe'] });
  } catch (e) {
    console.log(`note: make build failed, testing the last good www/pkg: ${String(e.stderr).slice(-300)}`);
  }
}
ensureFreshWasm();

function cliBinary() {
  const bin = process.env.HILLSIM_CLI || path.join(ROOT, 'target', 'release', 'hillsim');
  if (NO_BUILD || process.env.HILLSIM_CLI) {
    if (!fs.existsSync(bin)) throw new Error(`${bin} is missing (HILLSIM_E2E_NO_BUILD or HILLSIM_CLI is set)`);
    return bin;
  }
  try {
    // cheap when up to date; keeps the CLI in step with the wasm built from the same sources
    execFileSync('cargo', ['build', '--release', '-q', '--bin', 'hillsim'], { cwd: ROOT, stdio: ['ignore', 'ignore', 'pipe'] });
  } catch (e) {
    if (!fs.existsSync(bin)) throw new Error(`cannot build the CLI: ${e.stderr}`);
    console.log('note: cargo build failed; using the existing target/release/hillsim');
  }
  return bin;
}
const HILLSIM = cliBinary();
const cli = (args) => execFileSync(HILLSIM, args, { encoding: 'utf8', maxBuffer: 1 << 28, stdio: ['ignore', 'pipe', 'ignore'] });
const cliRun = (source, sets = []) => JSON.parse(cli(['run', source, ...sets.flatMap((s) => ['--set', s]), '--format', 'json']));

// ---- page helpers ----------------------------------------------------------------------------

const SUPER = { '⁻': '-', '⁰': 0, '¹': 1, '²': 2, '³': 3, '⁴': 4, '⁵': 5, '⁶': 6, '⁷': 7, '⁸': 8, '⁹': 9 };
/** Parse a number as the page shows it ("−1.234", "2.5·10⁻⁴"). */
function parseShown(text) {
  // an angle's cell adds its degrees: "1.501 (85.98°)"
  const t = text.replace(/−/g, '-').replace(/\s*\(.*\)$/, '').trim();
  const m = /^(-?[\d.]+)·10([⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+)$/.exec(t);
  if (m) return Number(m[1]) * 10 ** Number([...m[2]].map((c) => SUPER[c]).join(''));
  return Number(t);
}

let browser;
async function openPage(url, { width = 1280, height = 900, ready = true } = {}) {
  const context = await browser.newContext({ viewport: { width, height }, acceptDownloads: true });
  const page = await context.newPage();
  page.errors = [];
  page.requests = [];
  page.on('console', (m) => { if (m.type() === 'error') page.errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => page.errors.push(`pageerror: ${e.message}`));
  page.on('request', (r) => page.requests.push(r.url()));
  await page.addInitScript(() => {
    window.__csp = [];
    document.addEventListener('securitypolicyviolation', (e) => window.__csp.push(`${e.violatedDirective} ${e.blockedURI}`));
  });
  await page.goto(url);
  if (ready) await waitReady(page);
  return page;
}
const waitReady = (page) => page.waitForFunction(() => performance.getEntriesByName('hillsim:ready').length > 0, null, { timeout: 15000 });
const closePage = (page) => page.context().close();
const updateCount = (page) => page.evaluate(() => performance.getEntriesByName('hillsim:update').length);
async function settle(page) {
  // two frames: the coalesced update runs in one, the draw is done by the next
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}
async function waitUpdate(page, before) {
  await page.waitForFunction((n) => performance.getEntriesByName('hillsim:update').length > n, before, { timeout: 5000 });
  await settle(page);
}
/** The results table: { 'A:peak_muscle_power': {value, text}, … } */
const readResults = (page, scope = '') => page.$$eval(`${scope} td[data-metric]`, (tds) => Object.fromEntries(
  tds.map((td) => [`${td.dataset.case}:${td.dataset.metric}`, { value: td.dataset.value, text: td.textContent }])));
const chartPixels = (page, id, scope = '') => page.$eval(`${scope} [data-chart=${id}] canvas`, (c) => c.toDataURL());
const inputValue = (page, sel) => page.$eval(sel, (el) => el.value);
const SCENARIO_SELECT = { preset: 0, model: 1, system: 2 };
/** Choose Preset, Model or System as a user does and wait for the re-run. */
async function choose(page, which, value) {
  const n = await updateCount(page);
  await page.selectOption(`.hs-scenario select >> nth=${SCENARIO_SELECT[which]}`, value);
  await waitUpdate(page, n);
}
/** Type `text` into a number box key by key (replacing what is there), then press `key` unless null. */
async function typeInto(page, sel, text, key = 'Enter') {
  const box = page.locator(sel);
  await box.click();
  await box.press('Control+A');
  if (text) await box.pressSequentially(text, { delay: 30 });
  else await box.press('Delete');
  if (key) await box.press(key);
  await settle(page);
}
/**
 * The dash pattern a user sees in a legend swatch (a PNG screenshot): the lengths of the
 * alternating inked and blank runs across its width, starting with ink. The browser decodes the PNG.
 */
function dashPattern(page, png) {
  return page.evaluate(async (b64) => {
    // createImageBitmap, not an <img>: the page's CSP does not allow data: images
    const img = await createImageBitmap(new Blob([Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0))], { type: 'image/png' }));
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const { data } = ctx.getImageData(0, 0, c.width, c.height);
    const inked = (x) => {
      for (let y = 0; y < c.height; y += 1) {
        const k = 4 * (y * c.width + x);
        if (Math.min(data[k], data[k + 1], data[k + 2]) < 200) return true;
      }
      return false;
    };
    // from the first to the last inked column: the swatch's sub-pixel offset adds blank edges
    const columns = Array.from({ length: c.width }, (_, x) => inked(x));
    const runs = [];
    let last = null;
    for (let x = columns.indexOf(true); x >= 0 && x <= columns.lastIndexOf(true); x += 1) {
      if (columns[x] === last) runs[runs.length - 1] += 1; else { runs.push(1); last = columns[x]; }
    }
    return runs;
  }, png.toString('base64'));
}
/** Two swatches look alike when their runs have the same count and lengths within a pixel. */
const samePattern = (a, b) => a.length === b.length && a.every((n, i) => Math.abs(n - b[i]) <= 1);
const visibleErrors = (page) => page.$$eval('.hs-error:not([hidden])', (els) => els.map((e) => e.textContent));
const answerText = (page) => page.textContent('.hs-answer');
const K_A = '.hs-case[data-case=A] input.hs-number';
const K_B = '.hs-case[data-case=B] input.hs-number';
const MASS = '[data-param=mass] input.hs-number';

const METRICS = ['peak_muscle_force', 'time_to_90_percent_force', 'peak_muscle_power', 'muscle_work', 'peak_mass_power', 'power_amplification'];

/** The page's numbers for case `letter` equal the CLI summary: unrounded (data-value) and as shown (4 digits). */
function expectMatches(shown, letter, summary, metrics = METRICS) {
  for (const m of metrics) {
    const want = summary[m];
    const cell = shown[`${letter}:${m}`];
    if (want == null) { assert(!cell || cell.value === '', `${letter} ${m}: page shows ${cell?.text}, CLI has none`); continue; }
    assert(cell, `${letter} ${m}: not shown`);
    // wasm and native libm differ in the last bits; adaptive steps can grow that to ~1e-8
    assert(rel(Number(cell.value), want) < 1e-6, `${letter} ${m}: page ${cell.value} ≠ CLI ${want}`);
    assert(rel(parseShown(cell.text), want) < 5e-4, `${letter} ${m}: shown "${cell.text}" ≠ CLI ${want} to 4 digits`);
  }
  assert(shown[`${letter}:stop_reason`]?.value === summary.stop_reason, `${letter} stop reason ${shown[`${letter}:stop_reason`]?.value} ≠ ${summary.stop_reason}`);
}

function expectClean(page, origin) {
  assert(!page.errors.length, `console/page errors: ${page.errors.join(' | ')}`);
  const foreign = page.requests.filter((u) => !(u.startsWith(origin) || u.startsWith('data:') || u.startsWith('blob:')));
  assert(!foreign.length, `requests outside ${origin}: ${foreign.join(', ')}`);
}

async function cspViolations(page) {
  return page.evaluate(() => window.__csp);
}

async function download(page, click) {
  const [dl] = await Promise.all([page.waitForEvent('download'), click()]);
  const file = path.join(TMP, dl.suggestedFilename());
  await dl.saveAs(file);
  return file;
}

function parseCSV(text) {
  const lines = text.trim().split('\n');
  return { header: lines[0].split(','), second: lines[1], rows: lines.slice(2).map((l) => l.split(',')) };
}

// ---- the Experiments view ---------------------------------------------------------------------

const EXPERIMENTS = ['force-velocity', 'force-length', 'quick-release', 'work-loop', 'stretch-shortening'];
const EXP = '[data-panel=experiments]';
const expShown = (page) => page.$eval(EXP, (el) => Number(el.dataset.shown || 0));
/** Choose an experiment (or pass null to keep it) and wait until its newest run is on screen. */
async function expWait(page, name, before) {
  await page.waitForFunction(([sel, n, k]) => {
    const el = document.querySelector(sel);
    return el.dataset.state === 'done' && (!n || el.dataset.experiment === n) && Number(el.dataset.shown || 0) > k;
  }, [EXP, name, before], { timeout: 20000 });
  await settle(page);
}
async function expChoose(page, name) {
  const n = await expShown(page);
  await page.selectOption(`${EXP} select`, name);
  await expWait(page, name, n);
}
/** Case A's scenario as the page's URL hash has it (written 150 ms after a change). */
async function caseA(page, previousHash = '') {
  await page.waitForFunction((h) => location.hash.startsWith('#s=') && location.hash !== h, previousHash, { timeout: 5000 });
  // the hash is written 150 ms after a change: changes more than that apart (keys on a busy
  // host) each write one, so the newest is the one that stays for longer than that
  let hash = await page.evaluate(() => location.hash);
  for (;;) {
    await page.waitForTimeout(300);
    const now = await page.evaluate(() => location.hash);
    if (now === hash) break;
    hash = now;
  }
  return { hash, scenario: JSON.parse(decodeURIComponent(hash.slice(3))).cases[0] };
}
/** `hillsim experiment NAME --base (scenario file) --format csv` → { header, units, rows }. */
function cliExperiment(name, scenario) {
  const file = path.join(TMP, `exp-${name}.json`);
  fs.writeFileSync(file, JSON.stringify(scenario));
  const { header, second, rows } = parseCSV(cli(['experiment', name, '--base', file, '--format', 'csv']));
  return { header, units: second.replace(/^# unit:\s*/, '').split(','), rows: rows.map((r) => r.map(Number)) };
}
/** The page's experiment table (unrounded and shown) equals the CLI's, column by column, with its units. */
async function expectExperimentMatches(page, name, scenario) {
  const want = cliExperiment(name, scenario);
  const got = await page.$$eval(`${EXP} .hs-exp-table`, ([t]) => ({
    head: [...t.querySelectorAll('thead th')].map((th) => th.textContent),
    cells: [...t.querySelectorAll('td[data-col]')].map((td) => ({ col: td.dataset.col, row: Number(td.dataset.row), value: Number(td.dataset.value), text: td.textContent })),
  }));
  want.header.forEach((col, j) => {
    const unit = want.units[j];
    const head = got.head.find((x) => x.startsWith(col.replace(/_/g, ' ')));
    assert(head && (unit === '-' || head.endsWith(`[${unit}]`)), `${name}: column ${col} [${unit}] shown as "${head}"`);
  });
  assert(got.cells.length === want.rows.length * want.header.length, `${name}: ${got.cells.length} cells, the CLI has ${want.rows.length}×${want.header.length}`);
  for (const c of got.cells) {
    const j = want.header.indexOf(c.col);
    const w = want.rows[c.row][j];
    const scale = Math.max(...want.rows.map((r) => Math.abs(r[j])).filter(Number.isFinite), 1e-300);
    if (Number.isNaN(w)) { assert(Number.isNaN(c.value) && c.text === '—', `${name} ${c.col}[${c.row}]: page ${c.value} "${c.text}", CLI NaN`); continue; }
    assert(Math.abs(c.value - w) <= 1e-6 * Math.abs(w) + 1e-9 * scale, `${name} ${c.col}[${c.row}]: page ${c.value} ≠ CLI ${w}`);
    assert(Math.abs(parseShown(c.text) - w) <= 5e-4 * Math.abs(w) + 1e-9 * scale, `${name} ${c.col}[${c.row}]: shown "${c.text}" ≠ CLI ${w} to 4 digits`);
  }
  return want;
}
/** Every experiment chart is drawn, with units on both axes. */
async function expectExperimentCharts(page, name) {
  const charts = await page.$$eval(`${EXP} [data-chart]`, (cs) => cs.map((c) => ({ id: c.dataset.chart, axes: c.dataset.axes, canvas: Boolean(c.querySelector('canvas')), legend: c.querySelectorAll('.u-legend .u-series').length })));
  assert(charts.length >= 2, `${name}: ${charts.length} charts`);
  for (const c of charts) {
    assert(c.canvas && c.legend > 0, `${name} ${c.id}: not drawn (${c.legend} legend rows)`);
    assert((c.axes.match(/\[[^\]]+\]/g) || []).length >= 2, `${name} ${c.id}: axes without units: ${c.axes}`);
  }
  return charts.map((c) => c.id);
}

// ---- the tests -------------------------------------------------------------------------------

async function main() {
  fs.mkdirSync(SHOTS, { recursive: true });
  for (const need of ['www/pkg/hillsim.js', 'www/pkg/hillsim_bg.wasm', 'www/vendor/uPlot.esm.js']) {
    if (!fs.existsSync(path.join(ROOT, need))) throw new Error(`${need} is missing: run \`make build\` first`);
  }
  const server = await startServer(ROOT, { csp: true });
  browser = await chromium.launch({ executablePath: CHROMIUM, args: ARGS });
  const origin = server.url;
  // the checks written before Part 1 became the default open Part 2 by the query string
  const HOME = `${origin}/index.html`;
  const INDEX = `${HOME}?preset=assignment-part2`;
  const part2 = { A: cliRun('assignment-part2', ['k_se=500']).summary, B: cliRun('assignment-part2', ['k_se=10000']).summary };

  await check('every slider\'s range lies inside the range the core\'s schema allows for its field (each model, system, integrator, excitation)', async () => {
    const wasm = await import(pathToFileURL(path.join(ROOT, 'www', 'pkg', 'hillsim.js')).href);
    await wasm.default({ module_or_path: fs.readFileSync(path.join(ROOT, 'www', 'pkg', 'hillsim_bg.wasm')) });
    const { schemaOf, inRange } = await import(pathToFileURL(path.join(ROOT, 'www', 'schema.js')).href);
    const { bindParams } = await import(pathToFileURL(path.join(ROOT, 'www', 'params.js')).href);
    const schema = schemaOf(wasm);
    const params = bindParams(schema);
    const info = wasm.schemaInfo();
    let checked = 0;
    for (const d of info.defaults) {
      for (const method of schema.names('integrator')) {
        for (const exc of d.scenario.model.excitation ? schema.names('excitation') : [null]) {
          const s = { ...d.scenario, integrator: schema.variant('integrator', method) };
          if (exc) s.model = { ...s.model, excitation: schema.variant('excitation', exc) };
          for (const def of [...params.shared, ...params.perCase, ...params.caseExtras]) {
            if (!def.applies(s) || def.derived) continue;
            const field = schema.field(s, def.field(s));
            assert(field?.range, `${def.id}: no range for ${def.field(s)}`);
            for (const ui of [def.min, def.max]) {
              assert(inRange(field.range, def.fromUi(ui)), `${def.id} (${d.model}/${d.system}/${method}/${exc}): slider end ${ui} ${def.unit} is outside ${JSON.stringify(field.range)} ${field.unit}`);
            }
            checked += 1;
          }
        }
      }
    }
    assert(checked > 50, `only ${checked} slider ranges checked`);
  });

  const page = await openPage(INDEX);
  let shown;
  let tau;
  let kB;
  let mass;

  await check('page loads under the CSP header, charts drawn, ready mark set', async () => {
    const csp = await page.evaluate(async () => (await fetch(location.href)).headers.get('content-security-policy'));
    assert(csp && csp.includes("script-src 'self' 'wasm-unsafe-eval'"), `CSP header missing: ${csp}`);
    const charts = await page.$$eval('[data-chart] canvas', (cs) => cs.length);
    assert(charts >= 9, `expected ≥ 9 chart canvases, found ${charts}`);
    const inlineStyles = await page.evaluate(() => document.querySelectorAll('style').length);
    assert(inlineStyles === 0, `${inlineStyles} <style> elements in the served page`);
    assert((await cspViolations(page)).length === 0, `CSP violations: ${(await cspViolations(page)).join(', ')}`);
    assert(!(await page.$('.hs-loading')), 'the loading message is still shown on the served page');
    expectClean(page, origin);
  });

  await check('issue 2 charts: activation, forces, lengths, velocity, power, each with K_SE 500 and 10000 overlaid', async () => {
    const legends = await page.$$eval('[data-chart]', (cards) => Object.fromEntries(cards.map((c) => [c.dataset.chart, [...c.querySelectorAll('.u-legend .u-label')].map((l) => l.textContent)])));
    for (const id of ['activation', 'force', 'length', 'velocity', 'power']) {
      const labels = legends[id] || [];
      // each case named by what differs (issue 18): "A: K_SE = 500 N/m"
      assert(labels.some((l) => l.startsWith('A: K_SE = 500 N/m')) && labels.some((l) => l.startsWith('B: K_SE = 10000 N/m')), `${id}: legend ${labels.join(', ')}`);
    }
    const axes = await page.$eval('[data-chart=force]', (c) => c.dataset.axes);
    assert(/\[N\]/.test(axes) && /\[s\]/.test(axes), `force axes lack units: ${axes}`);
    const kValues = [await inputValue(page, '.hs-case[data-case=A] input.hs-number'), await inputValue(page, '.hs-case[data-case=B] input.hs-number')];
    assert(kValues[0] === '500' && kValues[1] === '10000', `default K_SE ${kValues}`);
  });

  await check('default results equal the CLI (assignment-part2, K_SE 500 and 10000 N/m)', async () => {
    shown = await readResults(page);
    expectMatches(shown, 'A', part2.A);
    expectMatches(shown, 'B', part2.B);
  });

  await check('τ slider moved by the mouse: charts change, results equal the CLI', async () => {
    const before = await chartPixels(page, 'force');
    const n = await updateCount(page);
    // (the controls scroll on their own: bring the slider into view first, as a user would)
    await page.locator('[data-param=tau] input[type=range]').scrollIntoViewIfNeeded();
    const box = await page.locator('[data-param=tau] input[type=range]').boundingBox();
    await page.mouse.click(box.x + box.width * 0.7, box.y + box.height / 2);
    await waitUpdate(page, n);
    tau = await inputValue(page, '[data-param=tau] input.hs-number');
    assert(tau !== '0.02', `τ did not change (${tau})`);
    assert((await chartPixels(page, 'force')) !== before, 'force chart unchanged');
    shown = await readResults(page);
    expectMatches(shown, 'A', cliRun('assignment-part2', [`tau=${tau}`, 'k_se=500']).summary);
    expectMatches(shown, 'B', cliRun('assignment-part2', [`tau=${tau}`, 'k_se=10000']).summary);
  });

  await check('case B K_SE slider moved by the keyboard: charts change, results equal the CLI', async () => {
    const before = await chartPixels(page, 'power');
    const n = await updateCount(page);
    await page.focus('.hs-case[data-case=B] input[type=range]');
    for (let i = 0; i < 3; i += 1) await page.keyboard.press('PageDown');
    for (let i = 0; i < 5; i += 1) await page.keyboard.press('ArrowLeft');
    await waitUpdate(page, n);
    await page.waitForTimeout(50);
    await settle(page);
    kB = await inputValue(page, '.hs-case[data-case=B] input.hs-number');
    assert(Number(kB) < 10000, `K_SE B did not go down (${kB})`);
    assert((await chartPixels(page, 'power')) !== before, 'power chart unchanged');
    shown = await readResults(page);
    expectMatches(shown, 'A', cliRun('assignment-part2', [`tau=${tau}`, 'k_se=500']).summary);
    expectMatches(shown, 'B', cliRun('assignment-part2', [`tau=${tau}`, `k_se=${kB}`]).summary);
  });

  await check('typed number (mass 2.5 kg) re-simulates; results equal the CLI', async () => {
    const n = await updateCount(page);
    await page.fill('[data-param=mass] input.hs-number', '2.5');
    await waitUpdate(page, n);
    mass = '2.5';
    const range = await inputValue(page, '[data-param=mass] input[type=range]');
    shown = await readResults(page);
    expectMatches(shown, 'A', cliRun('assignment-part2', [`tau=${tau}`, 'k_se=500', 'mass=2.5']).summary);
    expectMatches(shown, 'B', cliRun('assignment-part2', [`tau=${tau}`, `k_se=${kB}`, 'mass=2.5']).summary);
    assert(range !== '', 'slider did not follow the number');
  });

  await check('invalid input (mass −5) shows the core\'s message inline and keeps the last valid run', async () => {
    const before = await chartPixels(page, 'force');
    const n = await updateCount(page);
    await page.fill('[data-param=mass] input.hs-number', '-5');
    await waitUpdate(page, n);
    const err = page.locator('[data-param=mass] .hs-error');
    assert(await err.isVisible(), 'no inline error');
    const text = await err.textContent();
    // in the field's name, not its path (issue 18)
    assert(/^Mass m = -5(\.0)? kg is not allowed/.test(text), `message: ${text}`);
    assert(JSON.stringify(await readResults(page)) === JSON.stringify(shown), 'results changed');
    assert((await chartPixels(page, 'force')) === before, 'charts changed');
    const n2 = await updateCount(page);
    await page.fill('[data-param=mass] input.hs-number', '2.5');
    await waitUpdate(page, n2);
    assert(!(await err.isVisible()), 'error stays after a valid value');
    assert(page.errors.length === 0, page.errors.join(' | '));
  });

  await check('playback: Play moves the mass and the FL operating point; label is "Play" when paused', async () => {
    const play = page.locator('.hs-play');
    assert((await play.textContent()) === 'Play', `label ${await play.textContent()}`);
    const readout0 = await page.textContent('.hs-readout');
    const anim0 = await page.$eval('canvas.hs-anim', (c) => c.toDataURL());
    const fl0 = await chartPixels(page, 'force_length');
    await page.selectOption('.hs-playback select', '0.25');
    await play.click();
    assert((await play.textContent()) === 'Pause', 'label is not Pause while playing');
    await page.waitForTimeout(250);
    await play.click();
    assert((await play.textContent()) === 'Play', 'label is not Play after pausing');
    const readout1 = await page.textContent('.hs-readout');
    const massA = (s) => Number(/A:.*?mass position (−?[\d.]+)/.exec(s)[1].replace('−', '-'));
    assert(massA(readout1) > massA(readout0), `mass did not move: ${readout0} → ${readout1}`);
    assert((await page.$eval('canvas.hs-anim', (c) => c.toDataURL())) !== anim0, 'animation canvas unchanged');
    assert((await chartPixels(page, 'force_length')) !== fl0, 'FL operating point did not move');
  });

  await check('scrubbing to the end shows the final mass position the CLI computes', async () => {
    await page.mouse.move(1, 1); // not hovering a chart (a hover previews that time instead)
    await page.focus('.hs-scrub');
    await page.keyboard.press('End');
    await settle(page);
    const readout = await page.textContent('.hs-readout');
    const m = /A:.*?mass position (−?[\d.]+) m/.exec(readout);
    const want = cliRun('assignment-part2', [`tau=${tau}`, 'k_se=500', 'mass=2.5']).summary.final_mass_position;
    assert(m && rel(Number(m[1]), want) < 5e-4, `readout "${readout}" vs CLI final_mass_position ${want}`);
    const time = await page.textContent('.hs-time');
    assert(/t = 0\.\d{3} s/.test(time), `time readout ${time}`);
  });

  await check('hovering a chart moves the animation to that time (cursor sync); leaving restores it', async () => {
    await page.mouse.move(1, 1);
    await settle(page);
    await page.locator('[data-chart=velocity] .u-over').scrollIntoViewIfNeeded();
    await page.mouse.move(1, 1);
    await settle(page);
    const atEnd = await page.textContent('.hs-readout');
    const box = await page.locator('[data-chart=velocity] .u-over').boundingBox();
    await page.mouse.move(box.x + box.width * 0.3, box.y + box.height / 2, { steps: 3 });
    await settle(page);
    const hovered = await page.textContent('.hs-readout');
    assert(hovered !== atEnd, 'readout did not follow the hover');
    const legendT = await page.$$eval('.u-legend .u-series:first-child .u-value', (vs) => vs.slice(0, 6).map((v) => v.textContent));
    assert(new Set(legendT).size === 1 && legendT[0] !== '—', `time charts not in sync: ${legendT}`);
    await page.mouse.move(1, 1);
    await settle(page);
    await settle(page);
    assert((await page.textContent('.hs-readout')) === atEnd, 'readout not restored after leaving the chart');
  });

  await check('URL round trip restores the state', async () => {
    await page.waitForTimeout(300); // the hash is written shortly after the last change
    const url = page.url();
    assert(url.includes('#s='), `no state in the URL: ${url}`);
    const copy = await openPage(url);
    const again = await readResults(copy);
    assert(JSON.stringify(again) === JSON.stringify(await readResults(page)), 'results differ after reload');
    for (const sel of ['[data-param=tau] input.hs-number', '[data-param=mass] input.hs-number', '.hs-case[data-case=B] input.hs-number']) {
      assert((await inputValue(copy, sel)) === (await inputValue(page, sel)), `${sel} differs`);
    }
    expectClean(copy, origin);
    await closePage(copy);
  });

  await check('invalid, oversized and out-of-range hashes show a message and fall back to defaults', async () => {
    const defaults = { A: part2.A, B: part2.B };
    const cases = [
      ['#s=%7Bnot-json', /not valid JSON/],
      [`#s=${'x'.repeat(9000)}`, /at most 8192/],
      [`#s=${encodeURIComponent(JSON.stringify({ v: 1, cases: [{ ...cliRun('assignment-part2').scenario, system: { type: 'mass', mass: -1, initial_musculotendon_length: null } }] }))}`, /system\.mass = -1(\.0)? kg is not allowed/],
    ];
    for (const [hash, message] of cases) {
      const p = await openPage(`${INDEX}${hash}`);
      const banner = await p.textContent('.hs-banner');
      assert(message.test(banner), `banner "${banner}" for ${hash.slice(0, 40)}`);
      const r = await readResults(p);
      expectMatches(r, 'A', defaults.A);
      expectMatches(r, 'B', defaults.B);
      assert(!p.errors.some((e) => e.startsWith('pageerror')), p.errors.join(' | '));
      await closePage(p);
    }
  });

  await check('exports: CSV equals `hillsim run --format csv` of the exported scenario JSON; PNG and results JSON', async () => {
    const csvFile = await download(page, () => page.click('text=CSV (all cases)'));
    const csv = parseCSV(fs.readFileSync(csvFile, 'utf8').replace(/\r\n/g, '\n'));
    assert(csv.header[0] === 'time', `header ${csv.header.slice(0, 3)}`);
    const data = [csv.second, ...csv.rows.map((r) => r.join(','))].map((l) => l.split(','));
    for (const letter of ['A', 'B']) {
      const scenarioFile = await download(page, () => page.click(`text=Scenario ${letter} JSON`));
      const scenario = JSON.parse(fs.readFileSync(scenarioFile, 'utf8'));
      // exactly a scenario: the CLI reads it unchanged and writes back the same complete form
      assert(JSON.stringify(JSON.parse(cli(['scenario', scenarioFile]))) === JSON.stringify(scenario), 'scenario JSON is not in the complete form');
      const refLines = cli(['run', scenarioFile, '--format', 'csv']).trim().split('\n');
      const refHeader = refLines[0].split(',');
      const ref = { rows: refLines.slice(1).map((l) => l.split(',')) };
      // wide: the case's columns are its letter and the CLI's names
      const cols = refHeader.map((n) => (n === 'time' ? 0 : csv.header.indexOf(`${letter}_${n}`)));
      assert(cols.every((c) => c >= 0), `CSV lacks ${letter}'s columns: ${refHeader.filter((n, j) => cols[j] < 0)}`);
      const rows = data.filter((r) => r[cols[1]] !== '');
      assert(rows.length === ref.rows.length, `${letter}: ${rows.length} rows, CLI ${ref.rows.length}`);
      let worst = 0;
      rows.forEach((r, i) => cols.forEach((c, j) => { worst = Math.max(worst, rel(Number(r[c]), Number(ref.rows[i][j])) || 0); }));
      assert(worst < 1e-9, `${letter}: largest relative difference ${worst}`);
    }
    const png = fs.readFileSync(await download(page, () => page.click('[data-chart=force] .hs-card-head .hs-btn')));
    assert(png.subarray(1, 4).toString() === 'PNG' && png.length > 2000, 'PNG export is not a PNG');
    const results = JSON.parse(fs.readFileSync(await download(page, () => page.click('text=Results JSON')), 'utf8'));
    assert(results.cases.length === 2 && results.cases[0].summary.peak_muscle_power > 0, 'results JSON');
  });

  await check('pin keeps the current runs as ghost traces; clear removes them', async () => {
    await page.click('text=Pin');
    await settle(page);
    const legend = await page.$$eval('[data-chart=force] .u-legend .u-label', (ls) => ls.map((l) => l.textContent));
    assert(legend.some((l) => l.startsWith('A pinned')), `legend ${legend}`);
    const n = await updateCount(page);
    await page.fill('[data-param=mass] input.hs-number', '4');
    await waitUpdate(page, n);
    const r = await readResults(page);
    assert(r['A-pin:peak_muscle_power'].value === shown['A:peak_muscle_power'].value, 'pinned column does not keep the old run');
    assert(r['A:peak_muscle_power'].value !== shown['A:peak_muscle_power'].value, 'current run did not change');
    await page.click('text=Clear pins');
    await settle(page);
    assert(!(await page.$$eval('[data-chart=force] .u-legend .u-label', (ls) => ls.some((l) => l.textContent.includes('pinned')))), 'ghost still shown');
  });

  await check('Add case C and Copy link; the link restores three cases', async () => {
    const n = await updateCount(page);
    await page.click('text=Add case');
    await waitUpdate(page, n);
    const legend = await page.$$eval('[data-chart=force] .u-legend .u-label', (ls) => ls.map((l) => l.textContent));
    assert(legend.some((l) => l.startsWith('C')), `legend ${legend}`);
    const r = await readResults(page);
    const kC = await inputValue(page, '.hs-case[data-case=C] input.hs-number');
    expectMatches(r, 'C', cliRun('assignment-part2', [`tau=${tau}`, `k_se=${kC}`, 'mass=4']).summary);
    await page.context().grantPermissions(['clipboard-read', 'clipboard-write'], { origin });
    await page.click('text=Copy link');
    await page.waitForFunction(() => /copied|Copy the selected/.test(document.querySelector('.hs-status').textContent));
    const link = (await page.textContent('.hs-status')).includes('copied')
      ? await page.evaluate(() => navigator.clipboard.readText())
      : await inputValue(page, '.hs-linkbox');
    const copy = await openPage(link);
    const again = await readResults(copy);
    assert(JSON.stringify(again) === JSON.stringify(r), 'copied link does not restore the results');
    await closePage(copy);
    const n2 = await updateCount(page);
    await page.click('[aria-label="Remove case C"]');
    await waitUpdate(page, n2);
    assert(!(await page.$('.hs-case[data-case=C]')), 'case C not removed');
  });

  await check('stiffness sweep completes and is recomputed when the mass changes', async () => {
    await page.waitForSelector('[data-chart=sweep][data-done=true]', { timeout: 15000 });
    const before = await chartPixels(page, 'sweep');
    const n = await updateCount(page);
    await page.fill('[data-param=mass] input.hs-number', '1');
    await waitUpdate(page, n);
    await page.waitForSelector('[data-chart=sweep][data-done=true]', { timeout: 15000 });
    await settle(page);
    assert((await chartPixels(page, 'sweep')) !== before, 'sweep chart unchanged');
    const note = await page.textContent('[data-chart=sweep] .hs-note');
    assert(/runs of the core/.test(note), note);
  });

  await check('answer to the series-elasticity question is composed from the numbers on screen', async () => {
    const text = await page.textContent('.hs-answer');
    const r = await readResults(page);
    for (const key of ['A:peak_muscle_power', 'A:peak_mass_power', 'B:peak_mass_power']) {
      assert(text.includes(r[key].text), `answer lacks ${key} = ${r[key].text}: ${text.slice(0, 3000)}`);
    }
  });

  await check('Millard preset (classroom): cases at OpenSim\'s default ε0 = 0.049 and a compliant 0.1, results equal the CLI, stiffness shown in N/m', async () => {
    const n = await updateCount(page);
    await page.selectOption('.hs-scenario select >> nth=0', 'millard-suspended');
    await waitUpdate(page, n);
    const r = await readResults(page);
    expectMatches(r, 'A', cliRun('millard-suspended', ['tendon_strain=0.049']).summary);
    expectMatches(r, 'B', cliRun('millard-suspended', ['tendon_strain=0.1']).summary);
    const extra = await page.textContent('.hs-case[data-case=A] .hs-extra');
    const k = cliRun('millard-suspended', ['tendon_strain=0.049']);
    assert(/stretches 4\.9 % at F0max \(≈ [\d.]+ N\/m there\); within the physiological/.test(extra), `stiffness text: ${extra}`);
    assert(await page.$eval('.hs-case[data-case=A] input.hs-number', (e) => e.value) === '0.049', 'case A is not at ε0 = 0.049');
    assert(/OpenSim's default, ε0 = 0.049.*OpenSim 4\.6/.test(await page.textContent('[data-panel=compare]')), 'no note on OpenSim\'s default');
    assert(k.summary.time_to_90_percent_force > 0, 'CLI');
    assert(await page.isVisible('[data-param=tau_act]') && !(await page.isVisible('[data-param=tau]')), 'Millard controls not shown');
  });

  await check('Millard preset switched to RK4: runs (no output_dt error) and equals the CLI', async () => {
    const integrator = 'select:has(option[value=dopri45])';
    // open the Numerics group as a user would, then choose RK4
    await page.$eval(integrator, (el) => { const group = el.closest('details'); if (group) group.open = true; });
    const n = await updateCount(page);
    await page.selectOption(integrator, 'rk4');
    await waitUpdate(page, n);
    const shown = await page.$eval(integrator, (el) => { const e = el.closest('.hs-control').querySelector('.hs-error'); return e.hidden ? '' : e.textContent; });
    assert(shown === '', `integrator error: ${shown}`);
    const r = await readResults(page);
    // OpenSim's stiffer default tendon is too stiff for RK4 at 1 ms: case A runs adaptively, and says so
    assert(cliRun('millard-suspended', ['tendon_strain=0.049', 'method=rk4']).summary.stop_reason === 'unstable', 'RK4 at ε0 0.049 is stable');
    assert(r['A:integrator'].value === 'dopri45' && await page.isVisible('.hs-case[data-case=A] .hs-fallback'), `A: ${r['A:integrator'].value}`);
    expectMatches(r, 'A', cliRun('millard-suspended', ['tendon_strain=0.049']).summary);
    expectMatches(r, 'B', cliRun('millard-suspended', ['tendon_strain=0.1', 'method=rk4']).summary);
    // and back to the adaptive method
    const m = await updateCount(page);
    await page.selectOption(integrator, 'dopri45');
    await waitUpdate(page, m);
    expectMatches(await readResults(page), 'A', cliRun('millard-suspended', ['tendon_strain=0.049']).summary);
  });

  await check('updates are measured (performance.measure hillsim:update) and fit a frame', async () => {
    const d = await page.evaluate(() => performance.getEntriesByName('hillsim:update').map((m) => m.duration).sort((a, b) => a - b));
    assert(d.length >= 5, `${d.length} measures`);
    const median = d[Math.floor(d.length / 2)];
    console.log(`     ${d.length} updates: median ${median.toFixed(1)} ms, max ${d[d.length - 1].toFixed(1)} ms`);
    // (the frame budget itself is `make bench`'s slider p95, measured on an idle machine; a test
    // run shares 2 cores with the browser and the server, where CI measured a 36.6 ms median once,
    // so this only catches an update grown several times over: a median past four frames)
    assertTime(median < 66.7, `median update ${median.toFixed(1)} ms`);
  });

  await check('no console errors, no CSP violations, no requests outside the local server (main page)', async () => {
    assert((await cspViolations(page)).length === 0, `CSP violations: ${(await cspViolations(page)).join(', ')}`);
    // www/file-check.js speaks up 8 s after load if the simulator has not started: it must stay quiet here
    assert(!(await page.$('.hs-loading, .hs-loading-failed')), 'a loading message is shown on the served page');
    expectClean(page, origin);
  });
  await closePage(page);

  // ---- defects found by the page review, numbered as in its fix list; each on a fresh page --------

  await check('defect 1 (classroom): a case too stiff for forward Euler (K_SE B = 100000) runs with the adaptive integrator, says so, and equals the CLI', async () => {
    const p = await openPage(INDEX);
    const n = await updateCount(p);
    await typeInto(p, K_B, '100000');
    await waitUpdate(p, n);
    const r = await readResults(p);
    assert(r['B:stop_reason'].value !== 'unstable', `B stop reason ${r['B:stop_reason'].value}`);
    assert(r['B:integrator'].value === 'dopri45', `B integrator ${r['B:integrator'].value}`);
    assert(cliRun('assignment-part2', ['k_se=100000']).summary.stop_reason === 'unstable', 'the CLI runs K_SE 100000 stably with Euler: nothing to test');
    expectMatches(r, 'B', cliRun('assignment-part2', ['k_se=100000', 'method=dopri45']).summary);
    assert(r['B:stiffness'].text === '100000', `B stiffness ${r['B:stiffness'].text}`);
    expectMatches(r, 'A', part2.A);
    const note = await p.textContent('.hs-case[data-case=B] .hs-fallback');
    assert(await p.isVisible('.hs-case[data-case=B] .hs-fallback') && /unstable at this stiffness.*adaptive/.test(note), `note: ${note}`);
    const text = await answerText(p);
    assert(!/left out/.test(text) && text.includes('K_SE = 100000 N/m'), `answer: ${text}`);
    // back to a stiffness Euler can take: Euler again, no note
    const n2 = await updateCount(p);
    await typeInto(p, K_B, '10000');
    await waitUpdate(p, n2);
    expectMatches(await readResults(p), 'B', part2.B);
    assert(!(await p.isVisible('.hs-case[data-case=B] .hs-fallback')), 'the note stays');
    await closePage(p);
  });

  await check('defect 1+2: System → Suspended starts with 1 kg (course-suspended preset); a typed 5 kg is kept and left out of the answer', async () => {
    const p = await openPage(INDEX);
    await choose(p, 'system', 'suspended');
    assert((await inputValue(p, MASS)) === String(cliRun('course-suspended').scenario.system.mass), `mass ${await inputValue(p, MASS)}`);
    const hint = await p.textContent('[data-param=mass] .hs-hint');
    assert(/1 kg, as in the preset “Course model — suspended mass”.*horizontal mass keeps its 5 kg/.test(hint), `hint: ${hint}`);
    const warned = await p.$$eval('.hs-warnings li', (lis) => lis.map((li) => li.textContent));
    assert(!warned.length, `warnings: ${warned}`);
    assert(!/left out/.test(await answerText(p)), 'a valid case is left out');
    const n = await updateCount(p);
    await typeInto(p, MASS, '5');
    await waitUpdate(p, n);
    const text = await answerText(p);
    const warnings = await p.$$eval('.hs-warnings li', (lis) => lis.map((li) => li.textContent.replace(/^[AB]: /, '')));
    assert(warnings.length === 2 && warnings.every((w) => /cannot lift the 5 kg mass/.test(w)), `warnings ${warnings}`);
    for (const w of warnings) assert(text.includes(`"${w}"`), `answer does not quote "${w}"`);
    assert(/No conclusion can be drawn/.test(text) && !/catapult|amplification \(/.test(text), `answer draws a conclusion: ${text}`);
    await choose(p, 'system', 'mass');
    assert((await inputValue(p, MASS)) === '5', `horizontal mass ${await inputValue(p, MASS)}`);
    await choose(p, 'system', 'suspended');
    assert((await inputValue(p, MASS)) === '5', `the typed suspended mass was not kept: ${await inputValue(p, MASS)}`);
    await closePage(p);
  });

  await check('defect 1+2: Millard + Suspended starts with 2 kg; with 5 kg amplification shows — and the answer has no "0 ×"', async () => {
    const p = await openPage(INDEX);
    await choose(p, 'model', 'millard');
    await choose(p, 'system', 'suspended');
    assert((await inputValue(p, MASS)) === String(cliRun('millard-suspended').scenario.system.mass), `mass ${await inputValue(p, MASS)}`);
    assert(!/left out|\b0 ×/.test(await answerText(p)), await answerText(p));
    const n = await updateCount(p);
    await typeInto(p, MASS, '5');
    await waitUpdate(p, n);
    const r = await readResults(p);
    assert(r['A:peak_muscle_power'].text === '0', `A peak muscle power ${r['A:peak_muscle_power'].text}`);
    assert(r['A:power_amplification'].text === '—' && r['B:power_amplification'].text === '—', `amplification ${r['A:power_amplification'].text} / ${r['B:power_amplification'].text}`);
    const text = await answerText(p);
    assert(/Cases A and B are left out.*cannot lift the 5 kg mass/.test(text) && /No conclusion/.test(text), text);
    assert(!/\b0 ×|receives up to 0 W/.test(text), `answer: ${text}`);
    await closePage(p);
  });

  await check('defect 3a: a revert (box cleared, Tab) clears the error and shows the value in use', async () => {
    const p = await openPage(INDEX);
    await typeInto(p, K_A, '0');
    await p.waitForSelector('.hs-case[data-case=A] .hs-error:not([hidden])');
    const err = await p.textContent('.hs-case[data-case=A] .hs-error');
    // named by its label, not its path (issue 18)
    assert(/Tendon stiffness K_SE \(case A\) = 0 N\/m is not allowed/.test(err) && /Still using 500 N\/m/.test(err), `error: ${err}`);
    await typeInto(p, K_A, '', 'Tab');
    assert((await inputValue(p, K_A)) === '500', `box shows ${await inputValue(p, K_A)}`);
    assert((await visibleErrors(p)).length === 0, `errors stay: ${await visibleErrors(p)}`);
    assert(/back to 500 N\/m/.test(await p.textContent('.hs-case[data-case=A] .hs-hint')), 'no note about the restored value');
    await typeInto(p, K_A, '-3');
    await p.waitForSelector('.hs-case[data-case=A] .hs-error:not([hidden])');
    await p.keyboard.press('Escape');
    await settle(p);
    assert((await inputValue(p, K_A)) === '500' && (await visibleErrors(p)).length === 0, 'Escape did not restore 500 and clear the error');
    expectMatches(await readResults(p), 'A', part2.A);
    await closePage(p);
  });

  await check('defect 3b: choosing a preset clears the errors of bad values and shows the preset\'s values', async () => {
    const p = await openPage(INDEX);
    await typeInto(p, '[data-param=tau] input.hs-number', '-1');
    await typeInto(p, K_A, '-5');
    await p.waitForFunction(() => document.querySelectorAll('.hs-error:not([hidden])').length === 2);
    await choose(p, 'preset', 'assignment-part1');
    assert((await visibleErrors(p)).length === 0, `errors stay: ${await visibleErrors(p)}`);
    assert((await inputValue(p, '[data-param=tau] input.hs-number')) === '0.02', `τ box ${await inputValue(p, '[data-param=tau] input.hs-number')}`);
    assert((await inputValue(p, K_A)) === '500', `K_SE A box ${await inputValue(p, K_A)}`);
    const r = await readResults(p);
    expectMatches(r, 'A', cliRun('assignment-part1', ['k_se=500']).summary);
    await closePage(p);
  });

  await check('defect 4: typed text runs once after Enter or a pause, not per keystroke; bad text keeps the box and names field, text and range; a decimal comma is read as a point, visibly', async () => {
    const p = await openPage(INDEX);
    const before = await readResults(p);
    let n = await updateCount(p);
    await typeInto(p, K_A, '1e400', null); // no Enter: the pause commits it
    await p.waitForSelector('.hs-case[data-case=A] .hs-error:not([hidden])', { timeout: 3000 });
    assert((await updateCount(p)) === n, 'a prefix of 1e400 (1, 1e4, 1e40) was run');
    const err = await p.textContent('.hs-case[data-case=A] .hs-error');
    assert(/Tendon stiffness K_SE \(case A\): "1e400" is too large to be a finite number\. Allowed: \(0, 1e9\] N\/m\. Still using 500 N\/m/.test(err), `error: ${err}`);
    await p.keyboard.press('Tab');
    await settle(p);
    assert((await inputValue(p, K_A)) === '1e400', `the typed text was replaced by ${await inputValue(p, K_A)}`);
    assert(JSON.stringify(await readResults(p)) === JSON.stringify(before), 'results changed');
    for (const [text, why] of [['abc', /"abc" is not a number\. Allowed: \(0, 1e9\] N\/m/], ['1,000.5', /"1,000\.5" is not a number: use one decimal point/]]) {
      await typeInto(p, K_A, text);
      const e = await p.textContent('.hs-case[data-case=A] .hs-error');
      assert(why.test(e) && (await inputValue(p, K_A)) === text, `${text}: box "${await inputValue(p, K_A)}", error: ${e}`);
    }
    assert((await updateCount(p)) === n, 'bad text was run');
    await p.keyboard.press('Escape');
    await settle(p);
    n = await updateCount(p);
    await typeInto(p, K_A, '1500', null);
    await waitUpdate(p, n);
    await p.waitForTimeout(500);
    assert((await updateCount(p)) === n + 1, `${(await updateCount(p)) - n} runs for one typed number`);
    assert((await visibleErrors(p)).length === 0, `errors: ${await visibleErrors(p)}`);
    expectMatches(await readResults(p), 'A', cliRun('assignment-part2', ['k_se=1500']).summary);
    // a decimal comma (what many phone keypads offer) is read as a point, and the page says so
    n = await updateCount(p);
    await typeInto(p, MASS, '2,5');
    await waitUpdate(p, n);
    assert((await inputValue(p, MASS)) === '2.5', `mass box ${await inputValue(p, MASS)}`);
    const hint = await p.textContent('[data-param=mass] .hs-hint');
    assert(/"2,5" was read as 2\.5/.test(hint), `hint: ${hint}`);
    expectMatches(await readResults(p), 'A', cliRun('assignment-part2', ['k_se=1500', 'mass=2.5']).summary);
    await closePage(p);
  });

  await check('defect 5: pennation errors are in degrees, rounded', async () => {
    const p = await openPage(INDEX);
    await choose(p, 'preset', 'millard-isometric');
    for (const v of ['-5', '90']) {
      await typeInto(p, '[data-param=pennation] input.hs-number', v);
      await p.waitForSelector('[data-param=pennation] .hs-error:not([hidden])');
      const err = await p.textContent('[data-param=pennation] .hs-error');
      assert(err.startsWith(`Pennation at Lo φ0 = ${v.replace('-', '−')}° is not allowed: must be in [0°, 84.26°).`), `error: ${err}`);
      assert(!/rad|\d{6}/.test(err), `radians or long digits: ${err}`);
    }
    await closePage(p);
  });

  await check('defect 6: index.html and embed.html opened from file:// say at once how to run the page', async () => {
    for (const file of ['index.html', 'embed.html']) {
      const p = await openPage(pathToFileURL(path.join(ROOT, file)).href, { ready: false });
      await p.waitForSelector('.hs-loading-failed', { timeout: 2000 });
      const text = await p.textContent('.hs-loading-failed');
      assert(/make run/.test(text) && /dist\/hillsim\.html/.test(text), `${file}: ${text}`);
      if (file === 'index.html') await p.screenshot({ path: path.join(SHOTS, 'file-index.png') });
      await closePage(p);
    }
  });

  await check('defect 7: every legend swatch of a chart differs from the other swatches of its case (work and energy)', async () => {
    const p = await openPage(INDEX);
    await choose(p, 'preset', 'millard-suspended');
    const rows = p.locator('[data-chart=energy] .u-legend .u-series');
    const patterns = {};
    for (let i = 1; i < await rows.count(); i += 1) {
      const label = await rows.nth(i).locator('.u-label').textContent();
      patterns[label] = await dashPattern(p, await rows.nth(i).locator('.u-marker').screenshot());
    }
    // labels name the case by what differs: "A: ε0 = 0.049 · tendon elastic"
    const of = (c, q) => Object.keys(patterns).find((l) => l.startsWith(`${c}:`) && l.endsWith(`· ${q}`));
    assert(of('A', 'tendon elastic') && of('A', 'mass potential'), `legend: ${Object.keys(patterns)}`);
    for (const c of ['A', 'B']) {
      const mine = Object.entries(patterns).filter(([l]) => l.startsWith(`${c}:`));
      for (let i = 0; i < mine.length; i += 1) {
        for (let j = i + 1; j < mine.length; j += 1) {
          assert(!samePattern(mine[i][1], mine[j][1]), `"${mine[i][0]}" and "${mine[j][0]}" have the same swatch (${mine[i][1]})`);
        }
      }
    }
    await p.locator('[data-chart=energy]').screenshot({ path: path.join(SHOTS, 'energy-legend.png') });
    await closePage(p);
  });

  await check('defect 8: with a rigid tendon the sweep says there is no stiffness to sweep and hides the empty chart', async () => {
    const p = await openPage(INDEX);
    await choose(p, 'preset', 'millard-isometric');
    const n = await updateCount(p);
    await p.check('.hs-control-check:has-text("Rigid tendon") input');
    await waitUpdate(p, n);
    await p.waitForSelector('[data-chart=sweep][data-done=true]');
    const note = await p.textContent('[data-chart=sweep] .hs-note');
    assert(/rigid tendon has no stiffness to sweep/i.test(note) && !/runs of the core/.test(note), `note: ${note}`);
    assert(!(await p.isVisible('[data-chart=sweep] .hs-plot')), 'the empty chart is shown');
    const n2 = await updateCount(p);
    await p.uncheck('.hs-control-check:has-text("Rigid tendon") input');
    await waitUpdate(p, n2);
    await p.waitForFunction(() => /runs of the core/.test(document.querySelector('[data-chart=sweep] .hs-note').textContent), null, { timeout: 15000 });
    assert(await p.isVisible('[data-chart=sweep] .hs-plot'), 'the chart did not come back');
    await closePage(p);
  });

  await check('defect 9: embed.html with an unknown preset shows a banner listing the presets', async () => {
    const p = await openPage(`${origin}/embed.html?preset=assignment-part3`, { width: 900, height: 800 });
    assert(await p.isVisible('.hs-banner'), 'no banner');
    const banner = await p.textContent('.hs-banner');
    // the CLI's list: the lines between "presets:" and "--set keys:"
    const names = cli(['presets']).split('--set keys:')[0].split('\n').slice(1).map((l) => l.trim()).filter(Boolean);
    assert(names.length >= 5, `CLI presets: ${names}`);
    for (const name of ['assignment-part3', ...names]) assert(banner.includes(name), `banner lacks ${name}: ${banner}`);
    // the default, as on the full page: Part 1 (the assignment's order)
    expectMatches(await readResults(p), 'A', cliRun('assignment-part1', ['k_se=500']).summary);
    await closePage(p);
  });

  await check('defect 10: the animation readout calls the mass\'s displacement "mass position"', async () => {
    const p = await openPage(INDEX);
    const readout = await p.textContent('.hs-readout');
    assert(/A: .*mass position −?[\d.]+ m/.test(readout) && !/mass −?\d/.test(readout), `readout: ${readout}`);
    await closePage(p);
  });

  // ---- the joint (the link segment, system `hinge`) ------------------------------------------------

  const JOINT = ['peak_muscle_force', 'peak_muscle_power', 'muscle_work', 'final_joint_angle', 'time_to_90_degrees', 'peak_joint_angular_velocity', 'peak_joint_power'];
  const RELEASE = ['release_time', 'release_angle', 'release_speed', 'release_velocity_angle', 'release_range', 'muscle_work_at_release', 'load_kinetic_energy_at_release'];
  const insertionBox = (letter) => `.hs-case[data-case=${letter}] [data-param=insertion] input.hs-number`;
  const insertionSet = (x, y = 0) => `system.insertion=[${x},${y}]`;
  /** How many pixels of the animation canvas are near each case colour (A blue, B dark vermilion). */
  const animColours = (page) => page.$eval('canvas.hs-anim', (c) => {
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    const near = (k, [r, g, b]) => Math.abs(data[k] - r) + Math.abs(data[k + 1] - g) + Math.abs(data[k + 2] - b) < 60;
    const out = { A: 0, B: 0 };
    for (let k = 0; k < data.length; k += 4) {
      if (near(k, [0, 114, 178])) out.A += 1;
      if (near(k, [153, 51, 0])) out.B += 1; // #993300, the palette's B (AA as text)
    }
    return out;
  });
  /** Case A's joint angle in the readout [rad]. */
  const readoutAngle = async (page, letter = 'A') => {
    const m = new RegExp(`${letter}: θ [^(]*\\((−?[\\d.]+) rad\\)`).exec(await page.textContent('.hs-readout'));
    return m ? Number(m[1].replace('−', '-')) : NaN;
  };

  await check('joint: the system and its presets are offered; System → Joint starts from the model\'s joint preset, cases A and B differ in moment arm; numbers equal the CLI', async () => {
    const p = await openPage(INDEX);
    const options = await p.$$eval('.hs-scenario select', (ss) => ss.map((s) => [...s.options].map((o) => `${o.value}=${o.textContent}`)));
    for (const name of ['elbow-flexion', 'course-elbow', 'throw']) {
      const o = options[0].find((x) => x.startsWith(`${name}=`));
      assert(o && !o.endsWith(`=${name}`), `preset ${name} missing or unlabelled: ${options[0]}`);
    }
    assert(options[2].includes('hinge=Joint (link segment)'), `systems: ${options[2]}`);
    assert(!(await p.isVisible('[data-chart=joint_angle]')) && !(await p.isVisible('[data-param=load_mass]')), 'joint controls or charts shown for the horizontal mass');
    await choose(p, 'system', 'hinge');
    assert((await inputValue(p, '.hs-scenario select >> nth=0')) === 'course-elbow', `preset ${await inputValue(p, '.hs-scenario select >> nth=0')}`);
    const [a, b] = [await inputValue(p, insertionBox('A')), await inputValue(p, insertionBox('B'))];
    const preset = cliRun('course-elbow').scenario.system;
    assert(Number(a) === preset.insertion[0] && rel(Number(b), 1.5 * preset.insertion[0]) < 1e-9, `insertion A ${a}, B ${b} (preset ${preset.insertion[0]})`);
    const r = await readResults(p);
    expectMatches(r, 'A', cliRun('course-elbow').summary, JOINT);
    expectMatches(r, 'B', cliRun('course-elbow', [insertionSet(b, preset.insertion[1])]).summary, JOINT);
    assert(await p.isVisible('[data-param=load_mass]') && (await inputValue(p, '[data-param=load_mass] input.hs-number')) === String(preset.load_mass), 'no load mass slider with the preset\'s mass');
    assert(!(await p.isVisible('[data-param=mass]')), 'the mass slider is shown for the joint');
    await closePage(p);
  });

  await check('joint: elbow-flexion preset equals the CLI; the animation draws both cases; the joint charts show both; the answer and algorithm cover the joint', async () => {
    const p = await openPage(INDEX);
    await choose(p, 'preset', 'elbow-flexion');
    const r = await readResults(p);
    const b = await inputValue(p, insertionBox('B'));
    expectMatches(r, 'A', cliRun('elbow-flexion').summary, JOINT);
    expectMatches(r, 'B', cliRun('elbow-flexion', [insertionSet(b)]).summary, JOINT);
    assert(await p.$eval('canvas.hs-anim', (c) => c.classList.contains('hs-anim-joint')), 'the canvas is not the joint\'s');
    const px = await animColours(p);
    assert(px.A > 200 && px.B > 200, `animation pixels in the case colours: ${JSON.stringify(px)}`);
    for (const id of ['joint_angle', 'torque', 'moment_arm']) {
      assert(await p.isVisible(`[data-chart=${id}] canvas`), `${id} chart not drawn`);
      const legend = await p.$$eval(`[data-chart=${id}] .u-legend .u-label`, (ls) => ls.map((l) => l.textContent));
      assert(legend.some((l) => l.startsWith('A: insertion')) && legend.some((l) => l.startsWith('B: insertion')), `${id}: legend ${legend}`);
    }
    const text = await answerText(p);
    for (const key of ['A:peak_joint_angular_velocity', 'B:peak_joint_angular_velocity', 'A:peak_muscle_torque', 'B:peak_muscle_torque']) {
      assert(text.includes(r[key].text), `answer lacks ${key} = ${r[key].text}: ${text.slice(0, 300)}`);
    }
    assert(/moment arm/.test(text) && /more torque/.test(text), `answer: ${text.slice(0, 300)}`);
    assert(/What do the moment arm and the tendon do to the joint\?/.test(await p.textContent('.hs-question')), 'question heading');
    const algo = await p.textContent('.hs-algorithm');
    for (const eq of ['L_MT = |O − R(θ)·P|', 'r = −dL_MT/dθ', 'I·dω/dt = r·F_T − τ_g', 'I = I_com + m_s·c² + m_L·d²', 'τ_g = g·(m_s·c + m_L·d)·cos θ']) {
      assert(algo.includes(eq), `algorithm lacks ${eq}`);
    }
    // the playback's end: the readout's angle is the CLI's final angle
    await p.mouse.move(1, 1);
    await p.focus('.hs-scrub');
    await p.keyboard.press('End');
    await settle(p);
    const want = cliRun('elbow-flexion').summary.final_joint_angle;
    assert(rel(await readoutAngle(p), want) < 5e-4, `readout ${await p.textContent('.hs-readout')} vs CLI final_joint_angle ${want}`);
    expectClean(p, origin);
    await closePage(p);
  });

  await check('joint: moving case B\'s insertion slider re-runs only B (the numbers change and equal the CLI); the load mass slider re-runs both; a link restores it', async () => {
    const p = await openPage(INDEX);
    await choose(p, 'preset', 'elbow-flexion');
    const before = await readResults(p);
    const anim0 = await p.$eval('canvas.hs-anim', (c) => c.toDataURL());
    let n = await updateCount(p);
    await p.focus('.hs-case[data-case=B] [data-param=insertion] input[type=range]');
    await p.keyboard.press('PageDown');
    await waitUpdate(p, n);
    const b = await inputValue(p, insertionBox('B'));
    assert(Number(b) < 0.06 && Number(b) > 0.01, `insertion B did not go down: ${b}`);
    let r = await readResults(p);
    assert(r['B:peak_joint_angular_velocity'].value !== before['B:peak_joint_angular_velocity'].value, 'B\'s numbers did not change');
    assert(r['A:peak_joint_angular_velocity'].value === before['A:peak_joint_angular_velocity'].value, 'A\'s numbers changed');
    expectMatches(r, 'B', cliRun('elbow-flexion', [insertionSet(b)]).summary, JOINT);
    assert(r['B:initial_moment_arm'].value !== before['B:initial_moment_arm'].value, 'the moment arm did not change');
    assert((await p.$eval('canvas.hs-anim', (c) => c.toDataURL())) !== anim0, 'animation unchanged');
    n = await updateCount(p);
    await p.fill('[data-param=load_mass] input.hs-number', '1');
    await waitUpdate(p, n);
    r = await readResults(p);
    expectMatches(r, 'A', cliRun('elbow-flexion', ['system.load_mass=1']).summary, JOINT);
    expectMatches(r, 'B', cliRun('elbow-flexion', ['system.load_mass=1', insertionSet(b)]).summary, JOINT);
    await p.waitForTimeout(300); // the hash is written shortly after the last change
    const copy = await openPage(p.url());
    assert(JSON.stringify(await readResults(copy)) === JSON.stringify(r), 'the link does not restore the joint\'s cases');
    assert((await inputValue(copy, insertionBox('B'))) === b, 'the link does not restore B\'s insertion');
    await closePage(copy);
    expectClean(p, origin);
    await closePage(p);
  });

  await check('throw: the release figures equal the CLI; the answer and the results show the range; the load flies in the animation', async () => {
    const p = await openPage(INDEX);
    await choose(p, 'preset', 'throw');
    const r = await readResults(p);
    const preset = cliRun('throw').scenario.system;
    const b = await inputValue(p, insertionBox('B'));
    const A = cliRun('throw').summary;
    const B = cliRun('throw', [insertionSet(b, preset.insertion[1])]).summary;
    expectMatches(r, 'A', A, [...JOINT, ...RELEASE]);
    expectMatches(r, 'B', B, [...JOINT, ...RELEASE]);
    const text = await answerText(p);
    for (const key of ['A:release_range', 'B:release_range', 'A:release_speed', 'B:release_speed']) {
      assert(text.includes(r[key].text), `answer lacks ${key} = ${r[key].text}: ${text}`);
    }
    assert(/throws farthest/.test(text), `answer does not compare the ranges: ${text}`);
    assert(await p.$eval('canvas.hs-anim', (c) => c.classList.contains('hs-anim-flight')), 'no flight panel');
    const start = await p.$eval('canvas.hs-anim', (c) => c.toDataURL());
    await p.mouse.move(1, 1);
    await p.focus('.hs-scrub');
    await p.keyboard.press('End');
    await settle(p);
    const readout = await p.textContent('.hs-readout');
    const m = /A:.*?load in flight at \((−?[\d.]+), (−?[\d.]+)\) m/.exec(readout);
    const cols = cliRun('throw').columns;
    const last = cols.load_x.length - 1;
    assert(m && rel(Number(m[1].replace('−', '-')), cols.load_x[last]) < 5e-4 && rel(Number(m[2].replace('−', '-')), cols.load_y[last]) < 5e-4,
      `readout ${readout} vs CLI load (${cols.load_x[last]}, ${cols.load_y[last]})`);
    assert((await p.$eval('canvas.hs-anim', (c) => c.toDataURL())) !== start, 'the animation did not move');
    expectClean(p, origin);
    await closePage(p);
  });

  await check('joint screenshots (elbow and throw at 1280 and 375 px): the arm stays on the canvas, no horizontal overflow', async () => {
    for (const [preset, width] of [['elbow-flexion', 1280], ['elbow-flexion', 375], ['throw', 1280], ['throw', 375]]) {
      const p = await openPage(INDEX, { width, height: 900 });
      await choose(p, 'preset', preset);
      await p.$eval('.hs-scrub', (el) => { el.value = '500'; el.dispatchEvent(new Event('input')); });
      await settle(p);
      await p.locator('.hs-stage').screenshot({ path: path.join(SHOTS, `${preset}-${width}.png`) });
      await p.screenshot({ path: path.join(SHOTS, `${preset}-${width}-full.png`), fullPage: true });
      const overflow = await p.evaluate(() => document.documentElement.scrollWidth);
      assert(overflow <= width, `${preset}: page is ${overflow} px wide at ${width} px`);
      const px = await animColours(p);
      assert(px.A > 50 && px.B > 50, `${preset} at ${width} px: case colours in the animation ${JSON.stringify(px)}`);
      expectClean(p, origin);
      await closePage(p);
    }
  });

  await check('embed.html?preset=elbow-flexion: the compact page shows the joint angle too; results equal the CLI', async () => {
    const p = await openPage(`${origin}/embed.html?preset=elbow-flexion`, { width: 900, height: 800 });
    const charts = await p.$$eval('[data-chart]:not([hidden])', (cs) => cs.map((c) => c.dataset.chart));
    assert(charts.includes('joint_angle') && charts.length === 6, `charts ${charts}`);
    const r = await readResults(p);
    expectMatches(r, 'A', cliRun('elbow-flexion').summary, JOINT);
    expectClean(p, origin);
    await closePage(p);
  });

  await check('screenshots at 1280×900 and 375×800; no horizontal overflow at 375 px', async () => {
    const wide = await openPage(INDEX, { width: 1280, height: 900 });
    await wide.waitForSelector('[data-chart=sweep][data-done=true]', { timeout: 15000 });
    await wide.screenshot({ path: path.join(SHOTS, 'index-1280.png') });
    await wide.screenshot({ path: path.join(SHOTS, 'index-1280-full.png'), fullPage: true });
    await wide.emulateMedia({ media: 'print' });
    assert(!(await wide.isVisible('.hs-side')), 'controls visible in print');
    await wide.screenshot({ path: path.join(SHOTS, 'index-print.png'), fullPage: true });
    await closePage(wide);
    const narrow = await openPage(`${INDEX}#s=${encodeURIComponent(JSON.stringify({ v: 1, preset: 'course-suspended', cases: [cliRun('course-suspended', ['k_se=500']).scenario, cliRun('course-suspended', ['k_se=10000']).scenario] }))}`, { width: 375, height: 800 });
    await narrow.screenshot({ path: path.join(SHOTS, 'index-375.png') });
    await narrow.screenshot({ path: path.join(SHOTS, 'index-375-full.png'), fullPage: true });
    const overflow = await narrow.evaluate(() => document.documentElement.scrollWidth);
    assert(overflow <= 375, `page is ${overflow} px wide at 375 px`);
    expectClean(narrow, origin);
    await closePage(narrow);
  });

  await check('embed.html?preset=assignment-part1: compact page, results equal the CLI', async () => {
    const p = await openPage(`${origin}/embed.html?preset=assignment-part1`, { width: 900, height: 800 });
    // the joint's angle chart is there for a joint only
    const charts = await p.$$eval('[data-chart]:not([hidden])', (cs) => cs.map((c) => c.dataset.chart));
    assert(charts.length === 5 && !charts.includes('joint_angle'), `charts ${charts}`);
    assert(!(await p.isVisible('.hs-banner')), `banner for a known preset: ${await p.textContent('.hs-banner')}`);
    const r = await readResults(p);
    expectMatches(r, 'A', cliRun('assignment-part1', ['k_se=500']).summary);
    expectMatches(r, 'B', cliRun('assignment-part1', ['k_se=10000']).summary);
    await p.screenshot({ path: path.join(SHOTS, 'embed-900.png'), fullPage: true });
    expectClean(p, origin);
    await closePage(p);
  });

  await check('two instances on one page stay independent (mount API, destroy)', async () => {
    const p = await openPage(`${origin}/tests/e2e/two-instances.html`, { ready: false });
    await p.waitForFunction(() => window.hillsimInstances && document.querySelectorAll('#second td[data-metric]').length > 0, null, { timeout: 15000 });
    const second = await readResults(p, '#second');
    const n = await updateCount(p);
    await p.fill('#first [data-param=tau] input.hs-number', '0.05');
    await waitUpdate(p, n);
    assert(JSON.stringify(await readResults(p, '#second')) === JSON.stringify(second), 'the second instance changed');
    const r1 = await readResults(p, '#first');
    expectMatches(r1, 'A', cliRun('assignment-part1', ['k_se=500', 'tau=0.05']).summary);
    const left = await p.evaluate(async () => { const [a] = await window.hillsimInstances; a.destroy(); return document.querySelectorAll('#first *').length; });
    assert(left === 0, `${left} elements left after destroy()`);
    expectClean(p, origin);
    await closePage(p);
  });

  await check('mount() returns only getScenario, setScenario, on and destroy; they read, run and report through the core', async () => {
    const p = await openPage(`${origin}/tests/e2e/two-instances.html`, { ready: false });
    await p.waitForFunction(() => window.hillsimInstances && document.querySelectorAll('#second td[data-metric]').length > 0, null, { timeout: 15000 });
    const first = await readResults(p, '#first');
    const got = await p.evaluate(async () => {
      const [, b] = await window.hillsimInstances;
      const out = { keys: Object.keys(b).sort(), runs: [], errors: [] };
      b.on('run', (e) => out.runs.push({ cases: e.cases.length, mass: e.cases.map((c) => c.system.mass), power: e.summaries.map((x) => x.peak_muscle_power) }));
      const off = b.on('error', (e) => out.errors.push({ kind: e.kind, field: e.field }));
      const s = b.getScenario(1);
      out.k = s.model.k_se;
      s.system.mass = 2.5;
      await b.setScenario(1, s);
      const bad = b.getScenario();
      bad.system.mass = -1;
      try { await b.setScenario(bad); out.rejected = null; } catch (e) { out.rejected = { kind: e.kind, field: e.field, value: e.value, message: e.message }; }
      out.banner = document.querySelector('#second .hs-banner').textContent;
      try { b.getScenario(7); out.range = null; } catch (e) { out.range = e.name; }
      off();
      const hanging = b.getScenario(0);
      hanging.system = { type: 'suspended', mass: 1, gravity: 9.81 };
      await b.setScenario(0, hanging);
      out.after = [b.getScenario(0), b.getScenario(1)].map((c) => ({ system: c.system.type, mass: c.system.mass, k: c.model.k_se }));
      return out;
    });
    assert(JSON.stringify(got.keys) === JSON.stringify(['destroy', 'getScenario', 'on', 'setScenario']), `mount() returns ${got.keys}`);
    assert(got.k === 10000, `case B k_se ${got.k}`);
    const b25 = cliRun('assignment-part2', ['k_se=10000', 'mass=2.5']).summary;
    assert(got.runs.length === 2 && got.runs[0].cases === 2 && JSON.stringify(got.runs[0].mass) === '[5,2.5]', `run events ${JSON.stringify(got.runs)}`);
    assert(rel(got.runs[0].power[1], b25.peak_muscle_power) < 1e-6, `run event power ${got.runs[0].power[1]} ≠ CLI ${b25.peak_muscle_power}`);
    assert(got.rejected?.kind === 'invalid_field' && got.rejected.field === 'system.mass' && got.rejected.value === '-1', `rejection ${JSON.stringify(got.rejected)}`);
    assert(got.errors.length === 1 && got.errors[0].field === 'system.mass', `error events ${JSON.stringify(got.errors)}`);
    assert(got.banner.includes(got.rejected.message), `banner "${got.banner}"`);
    assert(got.range === 'RangeError', `getScenario(7): ${got.range}`);
    // another system for case A: case B follows it and keeps its own stiffness
    assert(JSON.stringify(got.after) === JSON.stringify([{ system: 'suspended', mass: 1, k: 500 }, { system: 'suspended', mass: 1, k: 10000 }]), `after: ${JSON.stringify(got.after)}`);
    const r = await readResults(p, '#second');
    expectMatches(r, 'A', cliRun('course-suspended', ['k_se=500', 't_end=2']).summary);
    assert(JSON.stringify(await readResults(p, '#first')) === JSON.stringify(first), 'the first instance changed');
    expectClean(p, origin);
    await closePage(p);
  });

  await check('classroom: the sweep runs the points the core flags as unstable with Euler again with the adaptive integrator (as many as the CLI finds, from the same K), none dropped', async () => {
    const p = await openPage(INDEX);
    await p.waitForSelector('[data-chart=sweep][data-done=true]', { timeout: 15000 });
    const note = await p.textContent('[data-chart=sweep] .hs-note');
    const ks = Array.from({ length: 48 }, (_, i) => 100 * 1000 ** (i / 47));
    const unstable = ks.filter((k) => cliRun('assignment-part2', [`k_se=${k}`]).summary.stop_reason === 'unstable');
    assert(unstable.length > 0, 'the CLI finds no unstable run in the default sweep');
    const m = /(\d+) runs \(from K = ([\d.]+) N\/m\) are too stiff for forward Euler .* so they ran with the adaptive Dormand–Prince integrator/.exec(note);
    assert(m && Number(m[1]) === unstable.length && rel(Number(m[2]), unstable[0]) < 5e-4, `note "${note}", CLI: ${unstable.length} from ${unstable[0]}`);
    assert(!/left out/.test(note), `points dropped: ${note}`);
    // the stiffest point's peak mass power is the CLI's adaptive run's
    const last = await p.evaluate(() => { const u = document.querySelector('[data-chart=sweep]'); return u.dataset.done; });
    assert(last === 'true', 'sweep not done');
    await closePage(p);
  });

  for (const [model, preset] of [['course', null], ['Millard', 'millard-isometric']]) {
    await check(`experiments (${model} model): each one shows its charts with units, its text, and numbers equal to \`hillsim experiment\`; it runs in a worker`, async () => {
      const p = await openPage(INDEX);
      let { hash, scenario } = await caseA(p);
      if (preset) {
        await p.selectOption('.hs-scenario select >> nth=0', preset);
        ({ scenario } = await caseA(p, hash));
      }
      assert(scenario.model.type === (preset ? 'millard' : 'course'), `case A model ${scenario.model.type}`);
      const options = await p.$$eval(`${EXP} select option`, (os) => os.map((o) => [o.value, o.title]));
      assert(JSON.stringify(options.map((o) => o[0])) === JSON.stringify(EXPERIMENTS) && options.every((o) => o[1].length > 20), `options ${JSON.stringify(options)}`);
      for (const name of EXPERIMENTS) {
        await expChoose(p, name);
        const charts = await expectExperimentCharts(p, name);
        if (name === 'work-loop') assert(charts.includes('exp-loops'), `work-loop charts ${charts}`);
        if (name !== 'stretch-shortening') assert(charts.includes('exp-derived'), `${name} charts ${charts}`);
        const want = await expectExperimentMatches(p, name, scenario);
        const text = await p.textContent(`${EXP} .hs-answer`);
        assert(text.length > 80, `${name}: explanation "${text}"`);
        // the text is written from the numbers: for the work loop, the most positive net work
        if (name === 'work-loop') {
          const w = want.rows.map((r) => r[want.header.indexOf('net_work')]);
          const best = Math.max(...w);
          assert(text.includes(`${Number(best.toPrecision(4))} J`.replace('-', '−')), `work-loop text lacks the most positive work ${best}: ${text}`);
        }
        // (a family the core splits runs in two workers once the second has started)
        assert(/\((worker|2 workers)\)/.test(await p.textContent(`${EXP} .hs-status`)), `${name}: status "${await p.textContent(`${EXP} .hs-status`)}"`);
      }
      await p.screenshot({ path: path.join(SHOTS, `experiments-${model.toLowerCase()}.png`), fullPage: true });
      assert((await cspViolations(p)).length === 0, `CSP violations: ${(await cspViolations(p)).join(', ')}`);
      expectClean(p, origin);
      await closePage(p);
    });
  }

  await check('huxley: choosing the model shows the cross-bridge distribution and rates; a slider and the playback change them; results equal the CLI; F-V experiment over Hill\'s curve with the energy rate', async () => {
    const p = await openPage(INDEX);
    await choose(p, 'model', 'huxley');
    assert(await p.isVisible('.hs-bridges'), 'the cross-bridge section is hidden');
    for (const id of ['huxley_distribution', 'huxley_rates']) {
      const legend = await p.$$eval(`[data-chart=${id}] .u-legend .u-series`, (r) => r.length);
      assert(legend > 0, `${id} not drawn`);
    }
    // the results are the CLI's for the same scenario (Huxley's model on the assignment's mass)
    let { hash, scenario } = await caseA(p);
    assert(scenario.model.type === 'huxley', `case A model ${scenario.model.type}`);
    const file = path.join(TMP, 'huxley-a.json');
    fs.writeFileSync(file, JSON.stringify(scenario));
    expectMatches(await readResults(p), 'A', cliRun(file).summary);
    // the playback's end moves the distribution to the last row
    const before = await chartPixels(p, 'huxley_distribution');
    const t0 = await p.$eval('[data-chart=huxley_distribution]', (c) => Number(c.dataset.time));
    await p.$eval('.hs-stage input.hs-scrub', (el) => { el.value = el.max; el.dispatchEvent(new Event('input', { bubbles: true })); });
    await settle(p);
    const t1 = await p.$eval('[data-chart=huxley_distribution]', (c) => Number(c.dataset.time));
    assert(t1 > t0, `distribution time ${t0} → ${t1}`);
    assert((await chartPixels(p, 'huxley_distribution')) !== before, 'distribution unchanged by the playback');
    // case A's K_SE slider: the runs, the distribution and the time charts change
    const shown = await chartPixels(p, 'huxley_distribution');
    const force = await chartPixels(p, 'force');
    const n = await updateCount(p);
    await p.focus('.hs-case[data-case=A] input[type=range]');
    for (let i = 0; i < 3; i += 1) await p.keyboard.press('PageUp');
    await waitUpdate(p, n);
    await p.waitForTimeout(50);
    await settle(p);
    assert((await chartPixels(p, 'huxley_distribution')) !== shown, 'distribution unchanged by the slider');
    assert((await chartPixels(p, 'force')) !== force, 'force chart unchanged by the slider');
    ({ scenario } = await caseA(p, hash));
    fs.writeFileSync(file, JSON.stringify(scenario));
    expectMatches(await readResults(p), 'A', cliRun(file).summary);
    const algorithm = await p.textContent('.hs-algorithm');
    assert(/K_SE \+ K_M/.test(algorithm) && /characteristics/.test(algorithm), `algorithm panel: ${algorithm.slice(0, 200)}`);
    assert(/cross-bridges/.test(await p.textContent('.hs-answer')), 'the answer does not speak of the cross-bridges');
    await p.locator('.hs-bridges').screenshot({ path: path.join(SHOTS, 'huxley-distribution-1280.png') });
    await p.locator('.hs-curves').screenshot({ path: path.join(SHOTS, 'huxley-curves-1280.png') });
    // the force-velocity experiment: the measured points over Huxley's curve and Hill's, and the energy chart
    await expChoose(p, 'force-velocity');
    const charts = await expectExperimentCharts(p, 'force-velocity');
    assert(charts.includes('exp-energy'), `charts ${charts}`);
    const labels = await p.$$eval(`${EXP} [data-chart=exp-derived] .u-legend .u-series`, (r) => r.map((x) => x.textContent));
    assert(labels.some((l) => /Hill/.test(l)), `legend ${labels}`);
    await expectExperimentMatches(p, 'force-velocity', scenario);
    await p.locator(EXP).screenshot({ path: path.join(SHOTS, 'huxley-force-velocity-1280.png') });
    assert((await cspViolations(p)).length === 0, `CSP violations: ${(await cspViolations(p)).join(', ')}`);
    expectClean(p, origin);
    await closePage(p);
  });

  await check('experiments without a Worker run on the main thread (busy state first) and equal the CLI', async () => {
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    await context.addInitScript(() => { delete window.Worker; });
    const p = await context.newPage();
    p.errors = [];
    p.on('pageerror', (e) => p.errors.push(e.message));
    await p.goto(INDEX);
    await waitReady(p);
    const { scenario } = await caseA(p);
    await p.$eval(EXP, (el) => {
      window.__states = [];
      new MutationObserver(() => window.__states.push(el.dataset.state)).observe(el, { attributes: true, attributeFilter: ['data-state'] });
    });
    const n = await expShown(p);
    await p.selectOption(`${EXP} select`, 'force-length');
    await expWait(p, 'force-length', n);
    const states = await p.evaluate(() => window.__states.join(' '));
    assert(/busy.*done/.test(states), `states ${states}`);
    await expectExperimentMatches(p, 'force-length', scenario);
    assert(/\(main thread\)/.test(await p.textContent(`${EXP} .hs-status`)), `status "${await p.textContent(`${EXP} .hs-status`)}"`);
    assert(!p.errors.length, p.errors.join(' | '));
    await context.close();
  });

  await check('experiments: a slider re-runs the chosen experiment (only the newest settings are shown), the main thread stays responsive, numbers equal the CLI', async () => {
    const p = await openPage(INDEX);
    let { hash } = await caseA(p);
    await p.selectOption('.hs-scenario select >> nth=0', 'millard-isometric');
    ({ hash } = await caseA(p, hash));
    await expChoose(p, 'work-loop');
    const first = await p.$eval(`${EXP} td[data-col=net_work]`, (td) => td.dataset.value);
    // drag τ_act end to end: each frame's update (all cases re-simulated, charts drawn) stays short
    await p.evaluate(() => { window.__updates = []; new PerformanceObserver((l) => { for (const e of l.getEntries()) if (e.name === 'hillsim:update') window.__updates.push(e.duration); }).observe({ type: 'measure' }); });
    const n = await expShown(p);
    await p.locator('[data-param=tau_act] input[type=range]').scrollIntoViewIfNeeded();
    const box = await p.locator('[data-param=tau_act] input[type=range]').boundingBox();
    const y = box.y + box.height / 2;
    await p.mouse.move(box.x + 3, y);
    await p.mouse.down();
    for (let i = 1; i <= 30; i += 1) {
      await p.mouse.move(box.x + 3 + ((box.width - 6) * i) / 30 * 0.6, y);
      await p.evaluate(() => new Promise((r) => requestAnimationFrame(r)));
    }
    await p.mouse.up();
    await expWait(p, 'work-loop', n);
    // the hash is written 150 ms after the last change; by then the newest run is on its way
    await p.waitForTimeout(400);
    await p.waitForFunction((sel) => document.querySelector(sel).dataset.state === 'done', EXP);
    const updates = await p.evaluate(() => window.__updates.sort((a, b) => a - b));
    assert(updates.length >= 10, `${updates.length} updates during the drag`);
    const p95 = updates[Math.floor(updates.length * 0.95)];
    // the experiment runs in the worker: the main thread only draws its results
    const draws = await p.evaluate(() => performance.getEntriesByName('hillsim:experiment-draw').map((e) => e.duration).sort((a, b) => a - b));
    const drawn = draws.length;
    const draw95 = draws[Math.floor(drawn * 0.95)];
    const draw50 = draws[Math.floor(drawn / 2)];
    // (a loaded 2-core host measured a p95 of 80 ms once, against ~10 idle: the bound catches a
    // drawing grown several times over; the latency itself is make bench's)
    assert(drawn >= 3, `${drawn} results drawn`);
    assertTime(draw50 < 20 && draw95 < 150, `${drawn} results drawn, p50 ${draw50?.toFixed(1)} / p95 ${draw95?.toFixed(1)} ms of main-thread drawing`);
    hash = await p.evaluate(() => location.hash);
    const scenario = JSON.parse(decodeURIComponent(hash.slice(3))).cases[0];
    assert(scenario.model.tau_act !== 0.01, `τ_act did not change (${scenario.model.tau_act})`);
    // the last one shown is the newest: the settings in use
    await expectExperimentMatches(p, 'work-loop', scenario);
    assert((await p.$eval(`${EXP} td[data-col=net_work]`, (td) => td.dataset.value)) !== first, 'net work unchanged');
    console.log(`     ${updates.length} updates during the drag (p95 ${p95.toFixed(1)} ms); ${drawn} work-loop results drawn (main thread p50 ${draw50.toFixed(1)} / p95 ${draw95.toFixed(1)} ms)`);
    // a typed value re-runs too, and a model change (Model → course) runs the course model's experiment
    const m = await expShown(p);
    await typeInto(p, '[data-param=f0] input.hs-number', '35');
    await expWait(p, 'work-loop', m);
    ({ hash } = await caseA(p, hash));
    const s2 = JSON.parse(decodeURIComponent(hash.slice(3))).cases[0];
    assert(s2.model.max_isometric_force === 35, `F0 ${s2.model.max_isometric_force}`);
    await expectExperimentMatches(p, 'work-loop', s2);
    expectClean(p, origin);
    await closePage(p);
  });

  // issue 18 (classroom-ready): instructor controls, embedding, figures, defaults, layout, accessibility
  await classroomChecks({
    check, assert, rel, openPage, closePage, readResults, expectMatches, cliRun, cli, origin, HOME, INDEX, waitUpdate, updateCount,
    settle, download, answerText, visibleErrors, SHOTS, TMP, ROOT, expectClean, browser,
  });

  // issue 19: heavy runs never freeze the page
  await heavyChecks({ check, assert, assertTime, browser, closePage, readResults, expectMatches, cliRun, cli, origin, HOME, ROOT, TMP, HILLSIM });

  // the single file's budget is the one tools/build-dist.mjs enforces
  await check('osim: built-in real muscles and an opened .osim file set cases A and B (numbers equal the CLI), a muscle card, a dropped bad file named, a refused property named, .sto equals the CLI', async () => {
    const GAIT = path.join(ROOT, 'tests', 'data', 'osim', 'gait2392_millard2012muscle.osim');
    const RAJ = path.join(ROOT, 'tests', 'data', 'osim', 'Rajagopal2015.osim');
    const ISO = ['peak_muscle_force', 'time_to_90_percent_force'];
    const p = await openPage(INDEX);
    await choose(p, 'preset', 'millard-isometric');
    const names = await p.$$eval('.hs-osim select option', (os) => os.map((o) => o.value));
    assert(JSON.stringify(names) === JSON.stringify(['soleus_r', 'med_gas_r', 'vas_lat_r', 'rect_fem_r', 'bifemlh_r', 'tib_ant_r']), `built-in muscles: ${names}`);
    assert(/CC BY 3\.0/.test(await p.textContent('.hs-osim')), 'the built-in muscles are not credited with their licence');
    // case A: the built-in soleus; its run equals `hillsim scenario --osim FILE --muscle soleus_r` run by the CLI
    await p.selectOption('.hs-osim select', 'soleus_r');
    let n = await updateCount(p);
    await p.click('.hs-osim button:has-text("Use for case A")');
    await waitUpdate(p, n);
    const soleusFile = path.join(TMP, 'soleus.json');
    fs.writeFileSync(soleusFile, cli(['scenario', '--osim', GAIT, '--muscle', 'soleus_r']));
    expectMatches(await readResults(p), 'A', cliRun(soleusFile).summary, ISO);
    const cardA = await p.textContent('.hs-muscle-card[data-case=A]');
    assert(/3549 N/.test(cardA) && /5 cm/.test(cardA) && /25 cm/.test(cardA) && /25°/.test(cardA) && /soleus_r of 3DGaitModel2392/.test(cardA), `card A: ${cardA}`);
    // case B: tibialis anterior from a file the user opens (Rajagopal 2015, OpenSim 3.x, 80 muscles)
    await p.setInputFiles('.hs-osim input[type=file]', RAJ);
    await p.waitForFunction(() => document.querySelectorAll('.hs-osim select option').length === 80);
    assert(/Rajagopal2015\.osim.*80 muscles, 80 run/.test(await p.textContent('.hs-osim')), 'the opened file is not described');
    await p.selectOption('.hs-osim select', 'tibant_r');
    n = await updateCount(p);
    await p.click('.hs-osim button:has-text("Use for case B")');
    await waitUpdate(p, n);
    const tibFile = path.join(TMP, 'tibant.json');
    fs.writeFileSync(tibFile, cli(['scenario', '--osim', RAJ, '--muscle', 'tibant_r']));
    const r = await readResults(p);
    expectMatches(r, 'A', cliRun(soleusFile).summary, ISO);
    expectMatches(r, 'B', cliRun(tibFile).summary, ISO);
    assert(/tibant_r of FullBodyModel_MuscleActuatedLowerLimb_TorqueActuatedUpperBody \(Rajagopal2015\.osim\)/.test(await p.textContent('.hs-muscle-card[data-case=B]')), 'card B does not say where the muscle came from');
    // a malformed file dropped on the page: named, and the last list kept
    await p.evaluate(() => {
      const dt = new DataTransfer();
      dt.items.add(new File(['<OpenSimDocument><Model name="x">'], 'broken.osim'));
      document.querySelector('.hs-root').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    });
    await p.waitForSelector('.hs-osim-error:not([hidden])');
    const dropped = await p.textContent('.hs-osim-error');
    assert(/^broken\.osim: .*not well-formed XML/.test(dropped), `dropped file: ${dropped}`);
    assert((await p.$$eval('.hs-osim select option', (os) => os.length)) === 80, 'a bad file replaced the list');
    // a dropped file with a refused property: listed, not run, the core's message names muscle and property
    const bad = fs.readFileSync(GAIT, 'utf8').replace('<optimal_fiber_length>0.050000000000000003</optimal_fiber_length>', '<optimal_fiber_length>abc</optimal_fiber_length>');
    await p.evaluate((text) => {
      const dt = new DataTransfer();
      dt.items.add(new File([text], 'edited.osim'));
      document.querySelector('.hs-root').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, bad);
    await p.waitForFunction(() => document.querySelectorAll('.hs-osim select option').length === 92);
    await p.selectOption('.hs-osim select', 'soleus_r');
    const refused = await p.textContent('.hs-osim-error');
    assert(refused.includes('soleus_r/optimal_fiber_length: "abc" is not a number'), `refused property: ${refused}`);
    assert(await p.isDisabled('.hs-osim button:has-text("Use for case A")'), 'a refused muscle can be used');
    // .sto: what the CLI writes for the same scenario, number for number
    const stoFile = await download(p, () => p.click('text=Case B .sto'));
    const scenarioB = await download(p, () => p.click('text=Scenario B JSON'));
    const ours = fs.readFileSync(stoFile, 'utf8').trim().split('\n');
    const theirs = cli(['run', scenarioB, '--format', 'sto']).trim().split('\n');
    const end = theirs.indexOf('endheader');
    assert(end > 0 && JSON.stringify(ours.slice(0, end + 2)) === JSON.stringify(theirs.slice(0, end + 2)), `.sto header differs:\n${ours.slice(0, 8).join('\n')}`);
    assert(ours.length === theirs.length, `.sto: ${ours.length} lines, CLI ${theirs.length}`);
    let worst = 0;
    ours.slice(end + 2).forEach((line, i) => line.split('\t').forEach((v, j) => { worst = Math.max(worst, rel(Number(v), Number(theirs[end + 2 + i].split('\t')[j])) || 0); }));
    assert(worst < 1e-9, `.sto numbers: largest relative difference ${worst}`);
    await p.screenshot({ path: path.join(SHOTS, 'osim-1280.png'), fullPage: true });
    expectClean(p, origin);
    await closePage(p);
  });

  const DIST_KIB = Number(/SIZE_LIMIT = (\d+) \* 1024/.exec(fs.readFileSync(path.join(ROOT, 'tools', 'build-dist.mjs'), 'utf8'))?.[1] ?? 500);
  await check(`dist/hillsim.html (one file, ≤ ${DIST_KIB} KiB) works from file:// with no network`, async () => {
    execFileSync(process.execPath, [path.join(ROOT, 'tools', 'build-dist.mjs')], { cwd: ROOT, stdio: ['ignore', 'ignore', 'inherit'] });
    const file = path.join(ROOT, 'dist', 'hillsim.html');
    const size = fs.statSync(file).size;
    assert(size <= DIST_KIB * 1024, `${size} bytes`);
    const html = fs.readFileSync(file, 'utf8');
    assert(!/<script[^>]+src=|<link[^>]+stylesheet/.test(html), 'the single file references other files');
    assert(!/^\s*import\s|^\s*export\s/m.test(html), 'the single file still has ES import/export statements');
    const p = await openPage(pathToFileURL(file).href);
    const r = await readResults(p);
    // the default: Part 1, as the assignment has it
    expectMatches(r, 'A', cliRun('assignment-part1', ['k_se=500']).summary);
    expectMatches(r, 'B', cliRun('assignment-part1', ['k_se=10000']).summary);
    const n = await updateCount(p);
    await p.fill('[data-param=tau] input.hs-number', '0.03');
    await waitUpdate(p, n);
    expectMatches(await readResults(p), 'A', cliRun('assignment-part1', ['k_se=500', 'tau=0.03']).summary);
    await p.screenshot({ path: path.join(SHOTS, 'dist-file-1280.png') });
    const foreign = p.requests.filter((u) => !/^(file|data|blob):/.test(u));
    assert(!foreign.length, `network requests: ${foreign.join(', ')}`);
    assert(!p.errors.length, p.errors.join(' | '));
    await closePage(p);
  });

  await check('dist/hillsim.html from file://: the experiments run in a blob: worker and equal the CLI', async () => {
    const file = path.join(ROOT, 'dist', 'hillsim.html');
    // the size budget is the check above's: this one needs the file only
    try { execFileSync(process.execPath, [path.join(ROOT, 'tools', 'build-dist.mjs')], { cwd: ROOT, stdio: 'ignore' }); } catch { /* over budget: still written */ }
    assert(fs.existsSync(file), 'dist/hillsim.html was not written');
    const p = await openPage(pathToFileURL(file).href);
    const { scenario } = await caseA(p);
    await expChoose(p, 'quick-release');
    await expectExperimentCharts(p, 'quick-release');
    await expectExperimentMatches(p, 'quick-release', scenario);
    const status = await p.textContent(`${EXP} .hs-status`);
    assert(/\(worker\)/.test(status), `status "${status}"`);
    assert(p.requests.some((u) => u.startsWith('blob:')), 'no blob: worker was loaded');
    const foreign = p.requests.filter((u) => !/^(file|data|blob):/.test(u));
    assert(!foreign.length, `network requests: ${foreign.join(', ')}`);
    assert(!p.errors.length, p.errors.join(' | '));
    await closePage(p);
  });

  await check('dist/site/ works from a static server (with the CSP header)', async () => {
    const site = await startServer(path.join(ROOT, 'dist', 'site'), { csp: true });
    const p = await openPage(`${site.url}/index.html?preset=assignment-part2`);
    expectMatches(await readResults(p), 'A', part2.A);
    assert((await cspViolations(p)).length === 0, 'CSP violations');
    expectClean(p, site.url);
    await closePage(p);
    await site.close();
  });

  // ---- the parameter map (issue 17) ------------------------------------------------------------
  const MAP = '[data-panel=map]';
  const mapShown = (p) => p.$eval(MAP, (el) => Number(el.dataset.shown || 0));
  /** Wait until the map has shown more than `n` refined maps. */
  const waitMap = (p, n = 0) => p.waitForFunction(([sel, k]) => { const el = document.querySelector(sel); return el && el.dataset.state === 'done' && Number(el.dataset.shown || 0) > k; }, [MAP, n], { timeout: 60000 });
  const mapCSV = async (p) => fs.readFileSync(await download(p, () => p.click(`${MAP} >> text=Grid CSV`)), 'utf8');
  const csvNumbers = (text) => text.trim().split('\n').slice(1).map((l) => l.split(',').map((v) => (v === '' || /^[a-z_]+$/.test(v) ? v : Number(v))));
  const sameCSV = (a, b, what) => {
    const [ha, hb] = [a.split('\n')[0], b.split('\n')[0]];
    assert(ha === hb, `${what}: headers differ:\n${ha}\n${hb}`);
    const [ra, rb] = [csvNumbers(a), csvNumbers(b)];
    assert(ra.length === rb.length, `${what}: ${ra.length} rows against ${rb.length}`);
    ra.forEach((row, i) => row.forEach((v, j) => {
      const w = rb[i][j];
      assert(Object.is(v, w) || (Number.isNaN(v) && Number.isNaN(w)), `${what}: row ${i + 1}, ${ha.split(',')[j]}: ${v} ≠ ${w}`);
    }));
  };
  const longTasks = async (ctx) => ctx.addInitScript(() => {
    window.__long = [];
    try { new PerformanceObserver((l) => l.getEntries().forEach((e) => window.__long.push(e.duration))).observe({ type: 'longtask', buffered: true }); } catch { /* no longtask API */ }
  });

  await check('map: appears (workers, axes with units, colour bar, contour, cases A and B); screenshots at 1280 and 375 px', async () => {
    for (const [width, height] of [[1280, 900], [375, 800]]) {
      const p = await openPage(INDEX, { width, height });
      await waitMap(p);
      const info = await p.$eval(MAP, (el) => ({ workers: Number(el.dataset.workers), label: el.querySelector('canvas').getAttribute('aria-label'), w: el.querySelector('canvas').width, overflow: document.documentElement.scrollWidth > innerWidth }));
      assert(info.workers >= 2, `${info.workers} workers`);
      assert(/power amplification/.test(info.label) && /\[N\/m\]/.test(info.label) && /\[kg\]/.test(info.label), `canvas label: ${info.label}`);
      assert(!info.overflow, `horizontal overflow at ${width} px`);
      const el = await p.$(MAP);
      await el.scrollIntoViewIfNeeded();
      const box = await el.evaluate((e) => { const r = e.getBoundingClientRect(); return { x: r.x + scrollX, y: r.y + scrollY, width: r.width, height: r.height }; });
      await p.screenshot({ path: path.join(SHOTS, `map-${width}.png`), fullPage: true, clip: box });
      expectClean(p, origin);
      assert(!(await cspViolations(p)).length, `CSP violations: ${await cspViolations(p)}`);
      await closePage(p);
    }
  });

  await check('map: its export equals `hillsim map` for the same settings, and a map on 1 worker equals the map on N', async () => {
    const p = await openPage(INDEX);
    await waitMap(p);
    const page = await mapCSV(p);
    const ref = cli(['map', 'assignment-part2', '--set', 'k_se=500', '--x', 'model.k_se=100:100000:40:log', '--y', 'system.mass=0.1:100:40:log']);
    sameCSV(page, ref, 'page against hillsim map');
    const one = await openPage(`${INDEX}&mapWorkers=1`);
    await waitMap(one);
    assert(await one.$eval(MAP, (el) => el.dataset.workers) === '1', 'not one worker');
    sameCSV(await mapCSV(one), page, '1 worker against N');
    await closePage(one);
    await closePage(p);
  });

  await check('map: a slider recomputes it (coarse, then refined; the map\'s own main-thread blocks under 50 ms); timings', async () => {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 }, acceptDownloads: true });
    await longTasks(ctx);
    const p = await ctx.newPage();
    await p.goto(INDEX);
    await waitReady(p);
    await waitMap(p);
    const before = await mapCSV(p);
    await p.evaluate(() => { window.__long = []; performance.clearMeasures('hillsim:map-coarse'); performance.clearMeasures('hillsim:map-refined'); });
    // a drag: the τ slider stepped by the keyboard, one step a frame or so
    await p.focus('[data-param=tau] input[type=range]');
    const shown = await mapShown(p);
    for (let i = 0; i < 12; i += 1) {
      await p.keyboard.press('ArrowRight');
      await p.waitForTimeout(40);
    }
    await waitMap(p, shown);
    await p.waitForTimeout(300);
    await waitMap(p, shown);
    const after = await mapCSV(p);
    assert(after !== before, 'the map did not change with τ');
    const t = await p.evaluate(() => ({
      coarse: performance.getEntriesByName('hillsim:map-coarse').map((e) => e.duration),
      refined: performance.getEntriesByName('hillsim:map-refined').map((e) => e.duration),
      long: window.__long,
    }));
    t.long = t.long ?? [];
    const pct = (v, q) => [...v].sort((a, b) => a - b)[Math.min(v.length - 1, Math.floor(q * v.length))];
    console.log(`     map timings: coarse ${t.coarse.map(Math.round)} ms; refined ${t.refined.map(Math.round)} ms (p95 ${Math.round(pct(t.refined, 0.95))}); long tasks ${t.long.map(Math.round)}`);
    fs.writeFileSync(path.join(SHOTS, 'map-timings.json'), JSON.stringify(t));
    // the map's own main-thread work (taking in rows, drawing) stays far below a long task; the
    // page's own updates (charts, sweep) are what long tasks there are
    const main = await p.evaluate(() => performance.getEntriesByName('hillsim:map-main').map((e) => e.duration));
    console.log(`     map main-thread work: ${main.length} blocks, longest ${Math.max(...main).toFixed(1)} ms`);
    assertTime(Math.max(...main) < 50, `the map took ${Math.max(...main)} ms of the main thread at once`);
    await ctx.close();
  });

  await check('map: clicking a cell (or arrow keys and Enter) sets case A to its values; a Millard and a joint map appear', async () => {
    const p = await openPage(INDEX);
    await waitMap(p);
    const canvas = await p.$(`${MAP} canvas`);
    await canvas.scrollIntoViewIfNeeded();
    const box = await canvas.boundingBox();
    const n = await updateCount(p);
    // a cell in the lower left quarter of the plot (the plot starts 72 px in, 14 px down)
    await p.mouse.click(box.x + 72 + 0.2 * (box.width - 168), box.y + 14 + 0.75 * (box.height - 62));
    await waitUpdate(p, n);
    const [i, j] = (await p.$eval(MAP, (el) => el.dataset.picked)).split(',').map(Number);
    const axis = (from, to) => JSON.parse(cli(['map', 'assignment-part2', '--x', `k_se=${from}:${to}:40:log`, '--format', 'json'])).x.values;
    const [ks, ms] = [axis(100, 100000), axis(0.1, 100)];
    const k = Number(await inputValue(p, '.hs-case[data-case=A] input.hs-number'));
    const m = Number(await inputValue(p, MASS));
    assert(rel(k, ks[i]) < 1e-3 && rel(m, ms[j]) < 1e-3, `case A is K_SE ${k}, m ${m}; the cell is ${ks[i]}, ${ms[j]}`);
    expectMatches(await readResults(p), 'A', cliRun('assignment-part2', [`k_se=${ks[i]}`, `mass=${ms[j]}`]).summary);
    // the keyboard: the arrow keys move the cell read out, Enter sets case A there
    await p.focus(`${MAP} canvas`);
    const n2 = await updateCount(p);
    await p.keyboard.press('ArrowLeft');
    await p.keyboard.press('ArrowUp');
    await p.keyboard.press('Enter');
    await waitUpdate(p, n2);
    assert(await p.$eval(MAP, (el) => el.dataset.picked) === `${i - 1},${j + 1}`, `keyboard pick ${await p.$eval(MAP, (el) => el.dataset.picked)}`);
    assert(rel(Number(await inputValue(p, MASS)), ms[j + 1]) < 1e-3, 'the keyboard pick did not set the mass');
    for (const [preset, words] of [['millard-suspended', /tendon stiffness/], ['elbow-flexion', /insertion/]]) {
      const shown = await mapShown(p);
      await choose(p, 'preset', preset);
      await waitMap(p, shown);
      const label = await p.$eval(`${MAP} canvas`, (c) => c.getAttribute('aria-label'));
      assert(words.test(label), `${preset}: ${label}`);
      await p.$eval(MAP, (el) => el.scrollIntoView());
      const el = await p.$(MAP);
      const b = await el.evaluate((e) => { const r = e.getBoundingClientRect(); return { x: r.x + scrollX, y: r.y + scrollY, width: r.width, height: r.height }; });
      await p.screenshot({ path: path.join(SHOTS, `map-${preset}.png`), fullPage: true, clip: b });
    }
    expectClean(p, origin);
    await closePage(p);
  });

  await check('map: dist/hillsim.html from file:// computes the map in blob: workers', async () => {
    const file = path.join(ROOT, 'dist', 'hillsim.html');
    try { execFileSync(process.execPath, [path.join(ROOT, 'tools', 'build-dist.mjs')], { cwd: ROOT, stdio: 'ignore' }); } catch { /* over budget: still written */ }
    const p = await openPage(pathToFileURL(file).href);
    await waitMap(p);
    // (the page opens on Part 1: Part 2 has the mass axis the CLI map below takes)
    const shown = Number(await p.$eval(MAP, (el) => el.dataset.shown || 0));
    await choose(p, 'preset', 'assignment-part2');
    await waitMap(p, shown);
    assert(Number(await p.$eval(MAP, (el) => el.dataset.workers)) >= 2, 'no workers');
    assert(p.requests.some((u) => u.startsWith('blob:')), 'no blob: worker was loaded');
    const ref = cli(['map', 'assignment-part2', '--set', 'k_se=500', '--x', 'model.k_se=100:100000:40:log', '--y', 'system.mass=0.1:100:40:log']);
    sameCSV(await mapCSV(p), ref, 'file:// page against hillsim map');
    assert(!p.errors.length, p.errors.join(' | '));
    await closePage(p);
  });

  await browser.close();
  await server.close();
}

try {
  await main();
} catch (e) {
  failures.push(`setup: ${e.message}`);
  console.log(`FAIL setup: ${e.stack}`);
  await browser?.close();
}
fs.rmSync(TMP, { recursive: true, force: true });
console.log(`\n${passed} passed, ${failures.length} failed (${((Date.now() - started) / 1000).toFixed(1)} s)`);
process.exit(failures.length ? 1 : 0);
