// The wasm twin of the native timing mode of benches/core.rs (HILLSIM_NATIVE_TIMING): reads
// the same spec and prints one JSON object per job, timed in this Node process.
//
//   node tools/bench-wasm-repeat.mjs spec.json [--pkg www/pkg]
//
// spec: {"jobs": [{"label", "scenario", "repeats", "rounds", "kind"}]}; kind "repeat" times
// `benchRepeat(scenario, repeats)` (the core inside wasm, per run), "simulate" times
// `simulate(scenario)` calls (with the boundary), "sweep" times `sweep(scenario, key, values)`.

import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const pkgIndex = args.indexOf('--pkg');
const specPath = args.find((a, i) => !a.startsWith('--') && i !== pkgIndex + 1);
const pkgDir = path.resolve(root, pkgIndex >= 0 ? args[pkgIndex + 1] : 'www/pkg');
if (!specPath) {
  console.error('usage: node tools/bench-wasm-repeat.mjs spec.json [--pkg DIR]');
  process.exit(2);
}
const wasm = await import(pathToFileURL(path.join(pkgDir, 'hillsim.js')).href);
await wasm.default({ module_or_path: fs.readFileSync(path.join(pkgDir, 'hillsim_bg.wasm')) });

const median = (v) => {
  const s = [...v].sort((a, b) => a - b);
  const n = s.length;
  return n % 2 ? s[(n - 1) / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
};

const spec = JSON.parse(fs.readFileSync(specPath, 'utf8'));
for (const job of spec.jobs) {
  const kind = job.kind ?? 'repeat';
  const repeats = Math.max(1, job.repeats ?? 100);
  const rounds = Math.max(1, job.rounds ?? 5);
  const values = Float64Array.from(job.values ?? []);
  let checksum = 0;
  const round = () => {
    const t0 = performance.now();
    let sum = 0;
    if (kind === 'repeat') sum = wasm.benchRepeat(job.scenario, repeats);
    else if (kind === 'sweep') for (let i = 0; i < repeats; i++) sum += wasm.sweep(job.scenario, job.key ?? 'k_se', values).peak_tendon_force.reduce((a, b) => a + b, 0);
    else for (let i = 0; i < repeats; i++) sum += wasm.simulate(job.scenario).summary.final_tendon_force;
    checksum = sum;
    return (performance.now() - t0) / 1e3 / repeats;
  };
  // warm-up (JIT of the glue, wasm tier-up), at most ~0.2 s
  const warm = performance.now();
  while (performance.now() - warm < 200) {
    round();
    if (repeats > 20) break;
  }
  const all = [];
  for (let r = 0; r < rounds; r++) all.push(round());
  console.log(JSON.stringify({ label: job.label, kind, repeats, rounds, median_s: median(all), min_s: Math.min(...all), all_s: all, checksum }));
}
