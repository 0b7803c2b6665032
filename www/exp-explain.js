// What an experiment's points show, written from the core's table (as answer.js writes the
// answer): each claim only where the numbers bear it out.

import { fmt } from './format.js';

const finite = (col) => [...col.keys()].filter((i) => Number.isFinite(col[i]));
const argmax = (col, rows) => rows.reduce((a, i) => (col[i] > col[a] ? i : a), rows[0]);
const argmin = (col, rows) => rows.reduce((a, i) => (col[i] < col[a] ? i : a), rows[0]);
/** The row where f is largest in size. */
const worst = (rows, f) => rows.reduce((a, i) => (Math.abs(f(i)) > Math.abs(f(a)) ? i : a), rows[0]);
/** "lo–hi unit", or one value if they are equal. */
const span = (values, unit = '') => {
  const [lo, hi] = [Math.min(...values), Math.max(...values)];
  return `${hi - lo <= 1e-9 * Math.abs(hi) ? fmt(hi) : `${fmt(lo)}–${fmt(hi)}`}${unit && ` ${unit}`}`;
};
const of = (col, rows) => rows.map((i) => col[i]);
const rowsOf = (n) => (n > 1 ? 'rows' : 'row');
/** The curve's y at x, linear between its samples. */
function curveAt(c, x) {
  let i = 1;
  while (i < c.x.length - 1 && c.x[i] < x) i += 1;
  return c.y[i - 1] + ((c.y[i] - c.y[i - 1]) * (x - c.x[i - 1])) / (c.x[i] - c.x[i - 1]);
}

const TEXT = {
  'force-velocity'(t, r) {
    const v = t.norm_fiber_velocity;
    const ok = finite(v);
    if (!ok.length) return ['The muscle lifts none of the loads.'];
    const [a, b] = [ok[0], ok[ok.length - 1]];
    const falling = ok.every((i, k) => !k || v[i] < v[ok[k - 1]]);
    const out = [`Each point is one afterloaded contraction${falling ? ': the lighter the load, the faster the fibres shorten' : ''}, from ${fmt(v[a])} l_opt/s at ${fmt(t.norm_load[a])} F0 (${fmt(t.load_force[a])} N) to ${fmt(v[b])} l_opt/s at ${fmt(t.norm_load[b])} F0.`];
    const gap = (i) => v[i] - curveAt(r.curves[0], t.norm_load[i]);
    const w = worst(ok, gap);
    const state = `at the measurement the activation was ${span(of(t.activation, ok))} and the fibre length ${span(of(t.norm_fiber_length, ok), 'l_opt')}`;
    if (Math.abs(gap(w)) <= 1e-3 * v[a]) {
      out.push(`The points lie on the curve (within ${fmt(Math.abs(gap(w)))} l_opt/s): ${state}.`);
    } else {
      const own = Math.max(...ok.map((i) => Math.abs(v[i] - t.model_norm_velocity[i])));
      out.push(`The points sit up to ${fmt(Math.abs(gap(w)))} l_opt/s (${fmt((100 * Math.abs(gap(w))) / Math.abs(v[w] - gap(w)), 2)} %, at ${fmt(t.norm_load[w])} F0) ${gap(w) < 0 ? 'below' : 'above'} the curve, the relation at full activation and optimal length: ${state}, and the model's relation at that state (model_norm_velocity) gives the measured velocities${own <= 1e-9 * v[a] ? '' : ` to within ${fmt(own)} l_opt/s`}.`);
    }
    const held = [...v.keys()].filter((i) => !ok.includes(i) && r.summaries[i]?.lift_off_time == null);
    if (held.length) out.push(`The muscle does not lift ${held.map((i) => fmt(t.norm_load[i])).join(' and ')} F0 (the ${rowsOf(held.length)} of —).`);
    return out;
  },

  'force-length'(t) {
    const fa = t.norm_active_force;
    const fp = t.norm_passive_force;
    const L = t.norm_fiber_length;
    const ok = finite(fa);
    if (!ok.length) return ['The model can start at none of the lengths.'];
    const [p, pp, a, b] = [argmax(fa, ok), argmax(fp, ok), ok[0], ok[ok.length - 1]];
    const out = [`The active force peaks at ${fmt(fa[p])} F0 at a fibre length of ${fmt(L[p])} l_opt${p !== a && p !== b ? ` and is lower on both sides (${fmt(fa[a])} F0 at ${fmt(L[a])}, ${fmt(fa[b])} F0 at ${fmt(L[b])} l_opt)` : ''}; the passive force reaches ${fmt(fp[pp])} F0 at ${fmt(L[pp])} l_opt.`];
    const d = ok.map((i) => t.target_norm_length[i] - L[i]);
    if (d.every((x) => x > 1e-6)) out.push(`The tendon stretched as the force rose, so at the peak the fibres were ${span(d, 'l_opt')} shorter than the target lengths: the points sit left of the targets.`);
    else if (d.every((x) => Math.abs(x) <= 1e-6)) out.push('The fibres stayed at the target lengths (the tendon did not stretch).');
    const near = (col, model, what) => {
      const i = worst(ok, (k) => col[k] - model[k]);
      const g = Math.abs(col[i] - model[i]);
      return `${g <= 0.05 ? `lie within ${fmt(g)} F0 of` : `differ by up to ${fmt(g)} F0 (at ${fmt(L[i])} l_opt) from`} the model's ${what} curve`;
    };
    out.push(`At the measured lengths the active points ${near(fa, t.model_active, 'active')}, and the passive ones ${near(fp, t.model_passive, 'passive')}.`);
    const i = worst(ok, (k) => fa[k] - t.model_active[k]);
    const ga = fa[i] - t.model_active[i];
    if (Math.abs(ga) > 0.02 && Math.abs(ga + fp[i] - t.model_passive[i]) < 0.1 * Math.abs(ga)) out.push(`At the target length ${fmt(t.target_norm_length[i])} l_opt the active and the passive gap are equal and opposite: the total force is the model's and only its split differs, as the passive force is measured on the relaxed muscle.`);
    const skipped = [...fa.keys()].filter((i) => !ok.includes(i));
    if (skipped.length) out.push(`At ${skipped.map((i) => fmt(t.target_norm_length[i])).join(', ')} l_opt the model cannot start (the ${rowsOf(skipped.length)} of —).`);
    return out;
  },

  'quick-release'(t) {
    const k = t.measured_stiffness;
    const ok = finite(k);
    const out = [];
    if (!ok.length) {
      out.push('With a rigid tendon the force drops with no recoil step: the series stiffness is infinite (—).');
    } else {
      const [hi, lo] = [argmax(k, ok), argmin(k, ok)];
      const gap = Math.max(...ok.map((i) => Math.abs(t.length_step[i] - t.model_length_step[i])));
      out.push(`Released from ${fmt(t.force_before[ok[0]])} N, the musculotendon recoils by ${span(of(t.length_step, ok).map((x) => x * 1000), 'mm')}. The series stiffness, force drop over step, is ${k[hi] - k[lo] <= 1e-9 * k[hi] ? `${fmt(k[hi])} N/m at every load` : `${fmt(k[lo])} N/m (a drop of ${fmt(t.force_drop[lo])} N) to ${fmt(k[hi])} N/m (a drop of ${fmt(t.force_drop[hi])} N)`}; the model's tendon curve between the same forces gives ${span(ok.map((i) => t.force_drop[i] / t.model_length_step[i]), 'N/m')}, ${gap <= 1e-9 * t.length_step[ok[0]] ? 'the same steps' : `steps within ${fmt(gap * 1000)} mm of the measured ones`}.`);
    }
    const over = [...k.keys()].filter((i) => t.force_drop[i] <= 0);
    if (over.length) out.push(`${over.map((i) => fmt(t.load_force[i])).join(' and ')} N is not below the force before the release (${fmt(t.force_before[over[0]])} N): that load stretches the muscle instead.`);
    const v = t.peak_shortening_velocity;
    const vok = finite(v).filter((i) => t.force_drop[i] > 0);
    const [a, b] = [vok[0], vok[vok.length - 1]];
    if (vok.length > 1) out.push(`After the release the musculotendon shortens at ${fmt(v[a])} m/s onto ${fmt(t.load_force[a])} N and ${fmt(v[b])} m/s onto ${fmt(t.load_force[b])} N${v[a] > v[b] ? ': the lighter the load, the faster' : ''}.`);
    return out;
  },

  'work-loop'(t) {
    const W = t.net_work;
    const ok = finite(W);
    if (!ok.length) return [];
    const [best, least] = [argmax(W, ok), argmin(W, ok)];
    const deg = (i) => `${fmt(t.stimulus_phase[i])}°`;
    const neg = ok.filter((i) => W[i] < 0);
    const out = ['The path is longest at 90° and shortest at 270° of the cycle: it shortens from 90° to 270°.'];
    if (W[best] <= 0) return [...out, 'The net work is negative at every stimulus phase: the muscle never does net work on the apparatus.'];
    out.push(`The net work per cycle is most positive, ${fmt(W[best])} J (an average power of ${fmt(t.average_power[best])} W), with the stimulus starting at ${deg(best)}.`);
    if (neg.length) out.push(`With the stimulus at ${neg.map(deg).join(', ')} the net work is negative: the apparatus stretches the active muscle, which absorbs work, most (${fmt(-W[least])} J per cycle) at ${deg(least)}.`);
    return out;
  },

  'stretch-shortening'(t, r) {
    const [W, P] = [t.shortening_work, t.peak_power];
    if (![...W, ...P].every(Number.isFinite)) return [];
    const out = [`After the active prestretch the same shortening delivers ${fmt(W[1])} J against ${fmt(W[0])} J from the isometric start (×${fmt(t.work_enhancement[1])}) and a peak power of ${fmt(P[1])} W against ${fmt(P[0])} W (×${fmt(t.power_enhancement[1])}).`];
    // the force the shortening starts from: the first sample where the apparatus receives power
    const start = r.traces.map(({ columns: c }) => c.tendon_force[c.path_power.findIndex((x) => x > 0)]);
    if (start.length === 2 && start.every(Number.isFinite)) {
      out.push(`The shortening starts from ${fmt(start[1])} N after the prestretch and from ${fmt(start[0])} N after the isometric hold: the stretch ${start[1] > start[0] ? 'raised' : 'did not raise'} the force.`);
    }
    return out;
  },
};

/** Paragraphs on what the points of experiment result `r` show. */
export function explainExperiment(r) {
  const out = TEXT[r.name]?.(r.table, r) ?? [];
  const early = new Map(); // runs the core stopped early, by reason
  r.summaries.forEach((s, i) => {
    if (s.stop_reason === 'time_limit') return;
    if (!early.has(s.stop_reason_text)) early.set(s.stop_reason_text, { s, labels: [] });
    early.get(s.stop_reason_text).labels.push(r.traces[i]?.label ?? `run ${i + 1}`);
  });
  for (const { s, labels } of early.values()) {
    out.push(`The core stopped the run${labels.length > 1 ? 's' : ''} at ${labels.join(', ')} early: “${s.stop_reason_text}” (t = ${fmt(s.stop_time)} s).${s.stop_reason === 'unstable' ? ' Such figures are not physics; a smaller Δt or the adaptive integrator (Numerics) gives valid runs.' : ''}`);
  }
  return out;
}
