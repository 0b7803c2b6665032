// wasm against plain JavaScript and native, in one Node process (issue 5, parts 2 and 6).
//
//   node tools/bench-wasm.mjs [--pkg www/pkg] [--native target/release/deps/core-HASH]
//                             [--out target/bench/wasm.json] [--quick]
//
// 1. Checks that tools/course-plain.js gives the same columns as wasm `simulate()` (max
//    relative difference ≤ 1e-12 in every column) before anything is timed; exits 1 if not.
// 2. Times, interleaved round by round so that the other load on the machine hits every
//    contender alike: wasm `simulate(object)` (the scenario's way in, the run, the column copy
//    and the result object), `simulate(JSON text)`, `summarize()` (no columns), `benchRepeat()`
//    (the core alone, per run), and the plain-JS model (tidy and naive variants).
// 3. The same core loop natively: the criterion bench binary in its timing mode
//    (HILLSIM_NATIVE_TIMING, see benches/core.rs), started between the wasm rounds with the
//    very same scenario JSON, so wasm/native is a ratio within one session.
// 4. Scaling with simulated time (t_end 0.5, 1, 2, 4 s) and with sweep points (10, 100, 1000).
// Figures are medians over rounds (min also kept); every round is in the JSON output.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '..');
const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const quick = args.includes('--quick');
const pkgDir = path.resolve(root, opt('--pkg', 'www/pkg'));
const nativeBin = opt('--native', process.env.HILLSIM_BENCH_BIN || '');
const outPath = path.resolve(root, opt('--out', 'target/bench/wasm.json'));
const ROUNDS = quick ? 3 : 7;
const ROUND_MS = quick ? 25 : 60;

const wasm = await import(pathToFileURL(path.join(pkgDir, 'hillsim.js')).href);
await wasm.default({ module_or_path: fs.readFileSync(path.join(pkgDir, 'hillsim_bg.wasm')) });
const { simulate, summarize, sweep, benchRepeat, presetScenario } = wasm;
const { simulateCourse, simulateCourseNaive } = await import(pathToFileURL(path.join(here, 'course-plain.js')).href);

const results = { node: process.version, v8: process.versions.v8, rounds: ROUNDS, round_ms: ROUND_MS, pkg: path.relative(root, pkgDir) };
const log = (...a) => console.log(...a);
const fmt = (s) => (s >= 1e-3 ? `${(s * 1e3).toFixed(2)} ms` : `${(s * 1e6).toFixed(1)} µs`);

function median(values) {
  const v = [...values].sort((a, b) => a - b);
  const n = v.length;
  return n % 2 ? v[(n - 1) / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

function withOverrides(scenario, overrides) {
  const s = structuredClone(scenario);
  for (const [key, value] of Object.entries(overrides)) {
    const parts = key.split('.');
    let node = s;
    for (const p of parts.slice(0, -1)) node = node[p];
    node[parts.at(-1)] = value;
  }
  return s;
}

// ---- 1. plain JS gives the same numbers ---------------------------------------------------
function compareRuns(a, b) {
  if (a.rows !== b.rows) return { ok: false, why: `rows ${a.rows} vs ${b.rows}` };
  // every column the plain JS writes, as wasm writes it (wasm writes more: the course model's
  // excitation since the redesign, which the plain loop leaves out, so it does less work)
  const missing = b.names.filter((name) => !a.names.includes(name));
  if (missing.length) return { ok: false, why: `columns the wasm run lacks: ${missing}` };
  let maxAbs = 0, maxRel = 0, where = '';
  for (const name of b.names) {
    const x = a.columns[name], y = b.columns[name];
    for (let i = 0; i < a.rows; i++) {
      const d = Math.abs(x[i] - y[i]);
      const r = d / Math.max(1, Math.abs(x[i]));
      if (!(d <= maxAbs)) maxAbs = d;
      if (!(r <= maxRel)) { maxRel = r; where = `${name}[${i}]`; }
    }
  }
  return { ok: maxRel <= 1e-12, max_abs: maxAbs, max_rel: maxRel, where };
}

const courseCases = {
  'assignment-part1': presetScenario('assignment-part1'),
  'assignment-part2': presetScenario('assignment-part2'),
};
const verifyCases = [
  ['assignment-part1', {}],
  ['assignment-part2', {}],
  ['assignment-part1', { 'model.k_se': 5000, 'model.tau': 0.05 }],
  ['assignment-part2', { 'model.k_se': 2000, 'system.mass': 1 }],
  ['assignment-part2', { 'model.k_se': 150, 't_end': 0.5 }],
];
results.verify = [];
let verified = true;
for (const [name, overrides] of verifyCases) {
  const s = withOverrides(courseCases[name], overrides);
  const w = simulate(s);
  for (const [variant, fn] of [['plain', simulateCourse], ['naive', simulateCourseNaive]]) {
    const c = compareRuns(w, fn(s));
    results.verify.push({ case: name, overrides, variant, rows: w.rows, ...c });
    log(`verify ${name} ${JSON.stringify(overrides)} ${variant}: rows ${w.rows}, max |Δ| ${c.max_abs?.toExponential(2)}, max rel ${c.max_rel?.toExponential(2)} ${c.ok ? 'ok' : 'MISMATCH ' + (c.why ?? c.where)}`);
    verified &&= c.ok;
  }
}
if (!verified) {
  console.error('bench-wasm: tools/course-plain.js does not reproduce the wasm columns to 1e-12; not timing');
  fs.mkdirSync(path.dirname(outPath), { recursive: true });
  fs.writeFileSync(outPath, JSON.stringify(results, null, 1));
  process.exit(1);
}

// ---- timing machinery ------------------------------------------------------------------------
// A contender is () => seconds per call for one round of `n` calls (it times itself).
function calibrate(fn) {
  // run until ~ROUND_MS to find calls per round (and warm the JIT)
  let n = 1;
  for (;;) {
    const t0 = performance.now();
    for (let i = 0; i < n; i++) fn();
    const ms = performance.now() - t0;
    if (ms >= ROUND_MS / 4 || n >= 1 << 20) return Math.max(1, Math.ceil((n * ROUND_MS) / Math.max(ms, 1e-3)));
    n *= 2;
  }
}

function loopContender(fn) {
  const n = calibrate(fn);
  return { n, run: () => { const t0 = performance.now(); for (let i = 0; i < n; i++) fn(); return (performance.now() - t0) / 1e3 / n; } };
}

function repeatContender(scenario) {
  // benchRepeat times n runs inside wasm; per run
  const per = (n) => { const t0 = performance.now(); benchRepeat(scenario, n); return (performance.now() - t0) / 1e3 / n; };
  let n = 1;
  for (;;) {
    const s = per(n) * n;
    if (s * 1e3 >= ROUND_MS / 4 || n >= 1 << 20) break;
    n *= 2;
  }
  n = Math.max(1, Math.ceil((n * ROUND_MS) / Math.max(per(n) * n * 1e3, 1e-3)));
  return { n, run: () => per(n) };
}

function nativeContender(label, scenario, kind = 'repeat', extra = {}) {
  if (!nativeBin || !fs.existsSync(nativeBin)) return null;
  // calibrate with one short native round
  const spec = (repeats, rounds) => ({ jobs: [{ label, kind, scenario, repeats, rounds, ...extra }] });
  const runSpec = (s) => {
    const file = path.join(os.tmpdir(), `hillsim-native-${process.pid}.json`);
    fs.writeFileSync(file, JSON.stringify(s));
    const out = execFileSync(nativeBin, [], { env: { ...process.env, HILLSIM_NATIVE_TIMING: file }, encoding: 'utf8' });
    return JSON.parse(out.trim().split('\n').at(-1));
  };
  const probe = runSpec(spec(kind === 'sweep' ? 1 : 20, 1));
  const repeats = Math.max(1, Math.ceil(ROUND_MS / 1e3 / probe.min_s));
  let checksum = probe.checksum;
  return {
    n: repeats,
    run: () => { const r = runSpec(spec(repeats, 1)); checksum = r.checksum; return r.min_s; },
    checksum: () => checksum,
  };
}

// run contenders round-robin; returns {name: {median_s, min_s, all_s, n}}
function race(contenders, rounds = ROUNDS) {
  const entries = Object.entries(contenders).filter(([, c]) => c);
  const all = Object.fromEntries(entries.map(([k]) => [k, []]));
  for (let r = 0; r < rounds; r++) {
    for (const [name, c] of entries) all[name].push(c.run());
  }
  return Object.fromEntries(entries.map(([name, c]) => [name, { median_s: median(all[name]), min_s: Math.min(...all[name]), all_s: all[name], n: c.n }]));
}

// ---- 2. course model: wasm against plain JS, and the boundary ------------------------------
results.course = {};
for (const [name, s] of Object.entries(courseCases)) {
  const text = JSON.stringify(s);
  const { rows, names } = simulate(s);
  const steps = summarize(s).integrator_stats.accepted_steps;
  let kept = null;
  const t = race({
    // what both sides pay before computing anything: a zeroed Float64Array of the result's size
    result_buffer: loopContender(() => { kept = new Float64Array(rows * names.length); }),
    wasm_simulate: loopContender(() => simulate(s)),
    wasm_simulate_json: loopContender(() => simulate(text)),
    wasm_summarize: loopContender(() => summarize(s)),
    wasm_bench_repeat: repeatContender(s),
    plain_js: loopContender(() => simulateCourse(s)),
    plain_js_naive: loopContender(() => simulateCourseNaive(s)),
    native_repeat: nativeContender(name, s),
    native_simulate_json: nativeContender(name, s, 'simulate_json'),
  });
  const sim = t.wasm_simulate.median_s, core = t.wasm_bench_repeat.median_s;
  const entry = {
    rows, steps, timings: t,
    plain_over_wasm: t.plain_js.median_s / sim,
    naive_over_wasm: t.plain_js_naive.median_s / sim,
    boundary_s: sim - core,
    boundary_share: (sim - core) / sim,
    wasm_over_native_core: t.native_repeat ? core / t.native_repeat.median_s : null,
    per_step_wasm_core_s: core / steps,
    // the whole call may take at most this long for the 3× target
    budget_for_3x_s: t.plain_js.median_s / 3,
    result_buffer_s: t.result_buffer.median_s,
  };
  if (kept && kept.length !== rows * names.length) throw new Error('bench-wasm: result buffer has the wrong size');
  results.course[name] = entry;
  log(`${name} (${steps} steps, ${rows} rows): simulate ${fmt(sim)}, JSON ${fmt(t.wasm_simulate_json.median_s)}, summarize ${fmt(t.wasm_summarize.median_s)}, benchRepeat ${fmt(core)}/run, plain JS ${fmt(t.plain_js.median_s)} (naive ${fmt(t.plain_js_naive.median_s)}), native ${t.native_repeat ? fmt(t.native_repeat.median_s) : 'n/a'}`);
  log(`   3× needs simulate ≤ ${fmt(entry.budget_for_3x_s)}; a zeroed result buffer alone takes ${fmt(entry.result_buffer_s)}, the native core alone ${t.native_repeat ? fmt(t.native_repeat.median_s) : 'n/a'}`);
  log(`   plain/wasm ${entry.plain_over_wasm.toFixed(2)}× (naive/wasm ${entry.naive_over_wasm.toFixed(2)}×), boundary ${fmt(entry.boundary_s)} = ${(100 * entry.boundary_share).toFixed(0)} % of simulate, wasm core/native ${entry.wasm_over_native_core?.toFixed(2) ?? 'n/a'}×`);
}

// ---- 3. Millard: wasm core against native, and the boundary ---------------------------------
const millardCases = {
  'millard-isometric': presetScenario('millard-isometric'),
  'millard-suspended': presetScenario('millard-suspended'),
  'millard-isometric-undamped': withOverrides(presetScenario('millard-isometric'), { 'model.fiber_damping': 0 }),
  'millard-suspended-rigid': withOverrides(presetScenario('millard-suspended'), { 'model.rigid_tendon': true }),
};
results.millard = {};
for (const [name, s] of Object.entries(millardCases)) {
  const summary = summarize(s);
  const t = race({
    wasm_simulate: loopContender(() => simulate(s)),
    wasm_bench_repeat: repeatContender(s),
    native_repeat: nativeContender(name, s),
  });
  const sim = t.wasm_simulate.median_s, core = t.wasm_bench_repeat.median_s;
  const nat = t.native_repeat?.median_s;
  const checksumWasm = benchRepeat(s, 1);
  results.millard[name] = {
    rows: summary.rows, steps: summary.integrator_stats.accepted_steps, rhs: summary.integrator_stats.rhs_evaluations, timings: t,
    boundary_s: sim - core, boundary_share: (sim - core) / sim, wasm_over_native_core: nat ? core / nat : null,
    final_tendon_force_wasm: checksumWasm,
  };
  log(`${name} (${summary.integrator_stats.accepted_steps} steps, ${summary.rows} rows): simulate ${fmt(sim)}, benchRepeat ${fmt(core)}/run, native ${nat ? fmt(nat) : 'n/a'}; boundary ${(100 * (sim - core) / sim).toFixed(0)} %, wasm/native ${nat ? (core / nat).toFixed(2) : 'n/a'}×`);
}

// ---- 4. scaling ---------------------------------------------------------------------------------
results.scaling_time = [];
for (const [name, base] of [['assignment-part1', courseCases['assignment-part1']], ['millard-suspended', millardCases['millard-suspended']]]) {
  // all sizes in one race, so drift in the machine's load hits every size alike
  const sizes = [0.5, 1, 2, 4].map((tEnd) => ({ tEnd, s: withOverrides(base, { t_end: tEnd }) }));
  const contenders = {};
  for (const { tEnd, s } of sizes) {
    contenders[`wasm_simulate@${tEnd}`] = loopContender(() => simulate(s));
    contenders[`wasm_bench_repeat@${tEnd}`] = repeatContender(s);
    contenders[`native_repeat@${tEnd}`] = nativeContender(`${name}@${tEnd}`, s);
  }
  // twice the rounds: the exponents compare each size's fastest round, and with the host's load swinging
  // 2x over seconds, 7 rounds left one size without a quiet one (an exponent of 1.24 once, 0.92-1.00 rerun)
  const all = race(contenders, 2 * ROUNDS);
  for (const { tEnd, s } of sizes) {
    const summary = summarize(s);
    const t = Object.fromEntries(['wasm_simulate', 'wasm_bench_repeat', 'native_repeat'].filter((k) => all[`${k}@${tEnd}`]).map((k) => [k, all[`${k}@${tEnd}`]]));
    results.scaling_time.push({ case: name, t_end: tEnd, rows: summary.rows, steps: summary.integrator_stats.accepted_steps, timings: t });
    log(`scaling ${name} t_end ${tEnd} s: ${summary.rows} rows, ${summary.integrator_stats.accepted_steps} steps; simulate ${fmt(t.wasm_simulate.median_s)}, core ${fmt(t.wasm_bench_repeat.median_s)}, native ${t.native_repeat ? fmt(t.native_repeat.median_s) : 'n/a'}`);
  }
}

function logSpace(from, to, n) {
  return Float64Array.from({ length: n }, (_, i) => from * (to / from) ** (n === 1 ? 0 : i / (n - 1)));
}
results.sweep_range = { key: 'k_se', from: 100, to: 100000, spacing: 'log' }; // the page's range (www/sweep.js)
results.scaling_sweep = [];
{
  const s = courseCases['assignment-part2'];
  const sizes = [10, 100, 1000].map((points) => ({ points, values: logSpace(100, 100000, points) }));
  const contenders = {};
  for (const { points, values } of sizes) {
    contenders[`wasm_sweep@${points}`] = loopContender(() => sweep(s, 'k_se', values));
    contenders[`native_sweep@${points}`] = nativeContender(`sweep${points}`, s, 'sweep', { key: 'k_se', values: Array.from(values) });
  }
  const all = race(contenders);
  for (const { points } of sizes) {
    const t = Object.fromEntries(['wasm_sweep', 'native_sweep'].filter((k) => all[`${k}@${points}`]).map((k) => [k, all[`${k}@${points}`]]));
    results.scaling_sweep.push({ case: 'assignment-part2', points, timings: t });
    log(`sweep ${points} × k_se on assignment-part2: wasm ${fmt(t.wasm_sweep.median_s)} (${fmt(t.wasm_sweep.median_s / points)}/point), native ${t.native_sweep ? fmt(t.native_sweep.median_s) : 'n/a'}`);
  }
}

fs.mkdirSync(path.dirname(outPath), { recursive: true });
fs.writeFileSync(outPath, JSON.stringify(results, null, 1));
log(`wrote ${path.relative(root, outPath)}`);
