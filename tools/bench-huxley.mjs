// Huxley's cross-bridge model in wasm (issue 20's budget: a Part 2 run with 200 bins ≤ 5 ms):
// `benchRepeat` (the core inside wasm), `simulate` (with the columns across the boundary) and
// `huxleyDistribution` (the run and every row's bins) of the huxley-part2 preset, at RK4 1 ms and
// 0.5 ms, beside the course model's Part 2. Median of 7 rounds.
//
//   node tools/bench-huxley.mjs [--pkg www/pkg] [--out target/bench/huxley.json]

import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const opt = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const pkg = path.resolve(root, opt('--pkg', 'www/pkg'));
const out = opt('--out', null);
const wasm = await import(pathToFileURL(path.join(pkg, 'hillsim.js')).href);
await wasm.default({ module_or_path: fs.readFileSync(path.join(pkg, 'hillsim_bg.wasm')) });

/** Median and min ms per call over 7 rounds of `reps` calls (after two warm-up calls). */
function time(fn, reps) {
  fn();
  fn();
  const per = [];
  for (let r = 0; r < 7; r++) {
    const t0 = performance.now();
    for (let i = 0; i < reps; i++) fn();
    per.push((performance.now() - t0) / reps);
  }
  per.sort((a, b) => a - b);
  return { median_ms: per[3], min_ms: per[0] };
}

const results = [];
for (const [preset, dt] of [['huxley-part2', 0.001], ['huxley-part2', 0.0005], ['assignment-part2', 0.001]]) {
  const s = wasm.presetScenario(preset);
  s.integrator = { method: s.integrator.method, dt };
  const rows = wasm.simulate(s).rows;
  const calls = { benchRepeat: () => wasm.benchRepeat(s, 1), simulate: () => wasm.simulate(s) };
  if (preset.startsWith('huxley')) calls.huxleyDistribution = () => wasm.huxleyDistribution(s);
  for (const [call, fn] of Object.entries(calls)) {
    const t = time(fn, preset.startsWith('huxley') ? 20 : 200);
    results.push({ preset, dt, rows, call, ...t });
    console.log(`${preset} dt = ${dt} s (${rows} rows) ${call}: median ${t.median_ms.toFixed(2)} ms, min ${t.min_ms.toFixed(2)} ms`);
  }
}
if (out) {
  fs.mkdirSync(path.dirname(path.resolve(root, out)), { recursive: true });
  fs.writeFileSync(path.resolve(root, out), JSON.stringify(results, null, 1));
}
