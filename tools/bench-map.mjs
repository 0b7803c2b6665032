// Map benchmarks (issue 17), in one Node process, interleaved rounds, medians:
// - course Part 2 per map point: wasm map() over 40×40 (K_SE × mass, log) against the bare
//   plain-JS loop of tools/map-plain.js over the same points (figures checked first);
// - the fixed cost of one call, a two-step Part 2 run (t_end 2 ms): summarize(), simulate(),
//   and for Millard isometric (t_end 0.1 ms);
// - a 40×40 Millard suspended-mass map (stiffness × mass) at the preset tolerance and a looser
//   one, per point, with the worst relative difference of each figure to a tight (1e-10) map;
// - with --base DIR: the same calls on another build's pkg (e.g. the commit before), side by side.
//
//   node tools/bench-map.mjs [--base /path/to/pkg] [--out target/bench/map.json] [--quick]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { summaryCourse } from './map-plain.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const arg = (name) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : null; };
const quick = process.argv.includes('--quick');
const load = async (dir) => {
  const h = await import(path.join(dir, 'hillsim.js'));
  h.initSync({ module: fs.readFileSync(path.join(dir, 'hillsim_bg.wasm')) });
  return h;
};
const h = await load(path.join(root, 'www', 'pkg'));
const base = arg('--base') ? await load(arg('--base')) : null;
const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];
const logAxis = (from, to, n) => Array.from({ length: n }, (_, i) => (i === 0 ? from : i === n - 1 ? to : from * Math.pow(to / from, i / (n - 1))));

/** µs per call of each job, interleaved over `rounds` rounds of `repeats` calls. */
function time(jobs, repeats, rounds) {
  const samples = jobs.map(() => []);
  for (const [, f] of jobs) for (let i = 0; i < Math.max(1, repeats >> 2); i++) f();
  for (let r = 0; r < rounds; r++) {
    jobs.forEach(([, f], j) => {
      const t0 = performance.now();
      for (let i = 0; i < repeats; i++) f();
      samples[j].push(((performance.now() - t0) * 1000) / repeats);
    });
  }
  return Object.fromEntries(jobs.map(([label], j) => [label, median(samples[j])]));
}

const out = { date: new Date().toISOString(), node: process.version };
const part2 = h.presetScenario('assignment-part2');
const ks = logAxis(100, 10000, 40), masses = logAxis(0.5, 10, 40);
const axes = { x: { key: 'k_se', values: ks }, y: { key: 'mass', values: masses } };

// the bare loop gives the core's figures (to rounding) before it is timed
const check = h.map(part2, axes);
let worst = 0;
for (let j = 0; j < 40; j++) for (let i = 0; i < 40; i++) {
  const js = summaryCourse(part2, ks[i], masses[j]);
  for (const name of ['peak_tendon_force', 'peak_muscle_power', 'peak_mass_power', 'muscle_work', 'stop_time']) {
    const w = check.figures[name][j * 40 + i];
    worst = Math.max(worst, Math.abs(js[name] - w) / Math.max(Math.abs(w), 1e-12));
  }
}
out.plain_js_max_relative_difference = worst;
if (!(worst < 1e-9)) throw new Error(`the bare JS loop differs from the core: ${worst}`);

const plainMap = () => { let s = 0; for (let j = 0; j < 40; j++) for (let i = 0; i < 40; i++) s += summaryCourse(part2, ks[i], masses[j]).power_amplification; return s; };
const rounds = quick ? 3 : 9;
const perMap = time([
  ['wasm map 40x40', () => h.map(part2, axes)],
  ['plain JS 40x40', plainMap],
  ...(base ? [['base: 1600 summarize() calls', () => { for (let j = 0; j < 40; j++) for (let i = 0; i < 40; i++) base.summarize({ ...part2, model: { ...part2.model, k_se: ks[i] }, system: { ...part2.system, mass: masses[j] } }); }]] : []),
], 1, rounds);
out.course_map_us_per_point = Object.fromEntries(Object.entries(perMap).map(([k, v]) => [k, v / 1600]));
out.course_map_speedup_vs_plain_js = perMap['plain JS 40x40'] / perMap['wasm map 40x40'];

const twoStep = { ...part2, t_end: 0.002 };
const millardShort = { ...h.presetScenario('millard-isometric'), t_end: 0.0001 };
const jobs = [
  ['summarize course two-step', () => h.summarize(twoStep)],
  ['simulate course two-step', () => h.simulate(twoStep)],
  ['summarize millard 0.1 ms', () => h.summarize(millardShort)],
  ['simulate millard 0.1 ms', () => h.simulate(millardShort)],
  ['summarize part2', () => h.summarize(part2)],
  ['simulate part2', () => h.simulate(part2)],
];
if (base) {
  jobs.push(['base: summarize course two-step', () => base.summarize(twoStep)], ['base: simulate course two-step', () => base.simulate(twoStep)]);
  jobs.push(['base: summarize millard 0.1 ms', () => base.summarize(millardShort)], ['base: summarize part2', () => base.summarize(part2)], ['base: simulate part2', () => base.simulate(part2)]);
}
out.call_us = time(jobs, quick ? 100 : 400, rounds);

// Millard suspended: 40×40 over stiffness × mass; the tolerance where every figure is within
// 1e-4 relative of a tight (1e-11) run
const suspended = h.presetScenario('millard-suspended');
const k0 = h.tendonStiffness(suspended);
const mAxes = { x: { key: 'tendon_stiffness', values: logAxis(0.3 * k0, 3 * k0, 40) }, y: { key: 'mass', values: logAxis(0.2, 5, 40) } };
const withTol = (tol) => ({ ...suspended, integrator: { ...suspended.integrator, tolerance: tol } });
const n = quick ? 10 : 40;
const small = { x: { ...mAxes.x, values: mAxes.x.values.filter((_, i) => i % (40 / n) === 0) }, y: { ...mAxes.y, values: mAxes.y.values.filter((_, i) => i % (40 / n) === 0) } };
const tight = h.map(withTol(1e-11), small);
// relative to the tight run's value, or to 1e-9 of the figure's largest over the map where the
// value itself is round-off (the peak mass power of a mass that cannot be lifted: ~1e-12 W)
const floorOf = (name) => 1e-9 * Math.max(...tight.figures[name].filter(Number.isFinite).map(Math.abs));
out.millard = {};
for (const tol of [1e-9, 1e-8, suspended.integrator.tolerance]) {
  const t0 = performance.now();
  const m = h.map(withTol(tol), small);
  const ms = performance.now() - t0;
  let worstFigure = 0;
  for (const name of ['peak_mass_power', 'peak_muscle_power', 'power_amplification', 'muscle_work', 'peak_tendon_force']) {
    for (let k = 0; k < m.figures[name].length; k++) {
      const a = m.figures[name][k], b = tight.figures[name][k];
      if (Number.isFinite(a) && Number.isFinite(b)) worstFigure = Math.max(worstFigure, Math.abs(a - b) / Math.max(Math.abs(b), floorOf(name)));
    }
  }
  out.millard[`tolerance ${tol}`] = { points: n * n, ms, us_per_point: (ms * 1000) / (n * n), worst_relative_difference_to_tight: worstFigure };
}
// native: `hillsim map` on 1 thread and on 2, back to back, alternating; `hillsim batch`
// over the same 1600 scenarios as JSON Lines (its overhead per scenario = batch − map)
const cli = arg('--cli');
if (cli) {
  const { execFileSync } = await import('node:child_process');
  const mapArgs = ['map', 'assignment-part2', '--x', 'k_se=100:10000:80:log', '--y', 'mass=0.5:10:80:log', '--figure', 'power_amplification'];
  const lines = [];
  for (const m of masses) for (const k of ks) lines.push(JSON.stringify({ ...part2, model: { ...part2.model, k_se: k }, system: { ...part2.system, mass: m } }));
  const input = lines.join('\n') + '\n';
  const run = (threads, args, stdin) => {
    const t0 = performance.now();
    execFileSync(cli, args, { env: { ...process.env, RAYON_NUM_THREADS: String(threads) }, input: stdin, maxBuffer: 1 << 28 });
    return performance.now() - t0;
  };
  const one = [], two = [], batch1 = [], map1 = [];
  for (let r = 0; r < (quick ? 2 : 5); r++) {
    one.push(run(1, mapArgs));
    two.push(run(2, mapArgs));
    batch1.push(run(1, ['batch'], input));
    map1.push(run(1, ['map', 'assignment-part2', '--x', 'k_se=100:10000:40:log', '--y', 'mass=0.5:10:40:log']));
  }
  out.native = {
    map_6400_points_ms: { threads_1: median(one), threads_2: median(two) },
    map_speedup_2_threads: median(one) / median(two),
    batch_1600_scenarios_1_thread_ms: median(batch1),
    map_1600_points_1_thread_ms: median(map1),
    batch_overhead_us_per_scenario: ((median(batch1) - median(map1)) * 1000) / 1600,
    load_average: (await import('node:os')).loadavg(),
  };
}
console.log(JSON.stringify(out, null, 2));
if (arg('--out')) fs.writeFileSync(arg('--out'), JSON.stringify(out, null, 2));
