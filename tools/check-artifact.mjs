// The release artifact's size budget and a smoke run (`make test-artifact`; no timings).
//
//   node tools/check-artifact.mjs
//
// 1. Size. Two levels: the TARGET (wasm 150 KiB raw / 60 KiB gzipped, node's zlib level 9;
//    dist/hillsim.html 500 KiB) is reported as MET or MISSED; the regression CEILING (what the wasm
//    was when the target was found out of reach, plus a margin) fails the build when exceeded, so
//    the size can only move toward the target. 1 KiB = 1024 bytes, as tools/build-dist.mjs.
// 2. The artifact loads in Node and runs the `assignment-part1` preset with a physically right
//    result: final norm_muscle_length 0.8 ± 1e-4 (the isometric course muscle settles where its
//    force-length curve meets the tendon), to t_end, with all columns the same length.
// Prints one PASS/FAIL line per check and exits 1 if any fails. HILLSIM_SIZE_BUDGET=warn keeps
// the size FAIL lines but does not fail on them (an explicit, visible opt-out; the default is strict).

import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const KIB = 1024;
const TARGET = { wasmRaw: 150 * KIB, wasmGzip: 60 * KIB };
// measured 303 KiB / 131 KiB on 2026-12-12 (BENCHMARKS.md, "Size"), then 351 / 146 KiB after the
// hardening checks and the power-basis curve evaluation (2.5× faster curves) landed, and 318 / 127
// KiB on 2026-12-17 (the schema reader's sorts and core's float parser gone), 328 / 131 KiB later
// that day (+10 KiB: summary peaks over every fixed step, more validations). Raised on 2026-12-18
// for the second wave, 560 KiB raw measured at 21bcd48 (BENCHMARKS.md, "2026-12-18: size"): schemaInfo and
// the typed boundary, the link segment, the path and isotonic systems with the five experiments,
// the .osim reader and the full Millard property set, the experiment export, less 36 KiB of cuts. Lower these as the
// size falls, never raise them without saying why here. The html ceiling lowered to 620 KiB on
// 2026-12-18 when tools/build-dist.mjs began to minify the modules (565 KiB measured).
const BUDGET = { wasmRaw: 580 * KIB, wasmGzip: 245 * KIB, html: 620 * KIB };
const wasmPath = path.join(root, 'www', 'pkg', 'hillsim_bg.wasm');
const gluePath = path.join(root, 'www', 'pkg', 'hillsim.js');
const htmlPath = path.join(root, 'dist', 'hillsim.html');

let failures = 0;
const sizeWarnOnly = process.env.HILLSIM_SIZE_BUDGET === 'warn';
const kib = (n) => `${(n / KIB).toFixed(1)} KiB`;
function check(ok, what, detail, { size = false } = {}) {
  const waived = !ok && size && sizeWarnOnly;
  console.log(`${ok ? 'PASS' : 'FAIL'} ${what}: ${detail}${waived ? ' (not fatal: HILLSIM_SIZE_BUDGET=warn)' : ''}`);
  if (!ok && !waived) failures += 1;
}

if (!fs.existsSync(wasmPath) || !fs.existsSync(gluePath)) {
  check(false, 'artifact', `${path.relative(root, wasmPath)} or hillsim.js is missing: run \`make build\``);
  process.exit(1);
}

// ---- size budget --------------------------------------------------------------------------------
const wasm = fs.readFileSync(wasmPath);
const gz = zlib.gzipSync(wasm, { level: 9 }).length;
check(wasm.length <= BUDGET.wasmRaw, 'wasm size', `${kib(wasm.length)} (${wasm.length} bytes), regression ceiling ${kib(BUDGET.wasmRaw)}`, { size: true });
check(gz <= BUDGET.wasmGzip, 'wasm gzipped', `${kib(gz)} (${gz} bytes), regression ceiling ${kib(BUDGET.wasmGzip)}`, { size: true });
for (const [what, size, target] of [['wasm size', wasm.length, TARGET.wasmRaw], ['wasm gzipped', gz, TARGET.wasmGzip]]) {
  console.log(`${size <= target ? 'MET   ' : 'MISSED'} issue-5 target for ${what}: ${kib(size)} against ${kib(target)}${size > target ? ' (see BENCHMARKS.md, "Size")' : ''}`);
}
if (fs.existsSync(htmlPath)) {
  const html = fs.statSync(htmlPath).size;
  check(html <= BUDGET.html, 'dist/hillsim.html size', `${kib(html)}, budget ${kib(BUDGET.html)}`, { size: true });
} else {
  console.log('SKIP dist/hillsim.html size: not built (`make dist`)');
}

// ---- the artifact loads and runs ------------------------------------------------------------------
try {
  const api = await import(pathToFileURL(gluePath).href);
  await api.default({ module_or_path: wasm });
  const run = api.simulate(api.presetScenario('assignment-part1'));
  const lengths = run.columns.norm_muscle_length;
  const last = lengths[lengths.length - 1];
  const sameLength = run.names.every((n) => run.columns[n].length === run.rows);
  check(run.summary.stop_reason === 'time_limit' && Math.abs(run.columns.time[run.rows - 1] - 1.0) < 1e-12,
    'assignment-part1 runs to t_end', `stop_reason ${run.summary.stop_reason}, last time ${run.columns.time[run.rows - 1]} s, ${run.rows} rows`);
  check(sameLength && run.data.length === run.rows * run.names.length, 'columns', `${run.names.length} columns × ${run.rows} rows in one buffer`);
  check(Math.abs(last - 0.8) <= 1e-4, 'assignment-part1 final norm_muscle_length', `${last} (expected 0.8 ± 1e-4)`);
} catch (e) {
  check(false, 'artifact loads and runs in Node', e && e.stack ? e.stack.split('\n').slice(0, 3).join(' | ') : String(e));
}

if (failures) {
  console.log(`check-artifact: ${failures} check(s) failed`);
  process.exit(1);
}
console.log('check-artifact: all checks passed');
