// What an experiment's points show, written from its numbers (the table the core returns),
// as answer.js writes the answer: each claim only where the numbers support it.

import { fmt } from './format.js';

const finite = (col) => [...col.keys()].filter((i) => Number.isFinite(col[i]));
const argmax = (col, rows) => rows.reduce((a, i) => (col[i] > col[a] ? i : a), rows[0]);
const argmin = (col, rows) => rows.reduce((a, i) => (col[i] < col[a] ? i : a), rows[0]);
/** "a–b unit" of some values (one value if they are all equal). */
const span = (values, unit) => {
  const lo = Math.min(...values);
  const hi = Math.max(...values);
  return `${hi - lo <= 1e-9 * Math.abs(hi) ? fmt(hi) : `${fmt(lo)}–${fmt(hi)}`}${unit ? ` ${unit}` : ''}`;
};
const range = (col, rows, unit) => span(rows.map((i) => col[i]), unit);
const pct = (x) => `${fmt(100 * x, 2)} %`;
const largest = (rows, f) => rows.reduce((a, i) => (Math.abs(f(i)) > Math.abs(f(a)) ? i : a), rows[0]);
/** The curve's y at x, linear between its samples (x ascending). */
function curveAt(c, x) {
  let i = 1;
  while (i < c.x.length - 1 && c.x[i] < x) i += 1;
  return c.y[i - 1] + ((c.y[i] - c.y[i - 1]) * (x - c.x[i - 1])) / (c.x[i] - c.x[i - 1]);
}

const TEXT = {
  'force-velocity'(t, r) {
    const v = t.norm_fiber_velocity;
    const ok = finite(v);
    if (!ok.length) return ['None of the loads was lifted, so there is no velocity to show.'];
    const [a, b] = [ok[0], ok[ok.length - 1]];
    const falling = ok.every((i, k) => !k || v[i] < v[ok[k - 1]]);
    const out = [`Each point is one afterloaded contraction: ${falling ? 'the lighter the load, the faster the fibres shorten' : 'the velocity against the load'}, from ${fmt(v[a])} l_opt/s at ${fmt(t.norm_load[a])} F0 (${fmt(t.load_force[a])} N) to ${fmt(v[b])} l_opt/s at ${fmt(t.norm_load[b])} F0.`];
    const gap = (i) => v[i] - curveAt(r.curves[0], t.norm_load[i]);
    const w = largest(ok, gap);
    const own = Math.max(...ok.map((i) => Math.abs(v[i] - t.model_norm_velocity[i])));
    const ownText = `the model's own relation at that activation, length and force (model_norm_velocity) gives the measured velocities${own <= 1e-9 * Math.abs(v[a]) ? '' : ` to within ${fmt(own)} l_opt/s`}`;
    if (Math.abs(gap(w)) <= 1e-3 * Math.abs(v[a])) {
      out.push(`The points lie on the curve (within ${fmt(Math.abs(gap(w)))} l_opt/s): at the measurement the activation was ${range(t.activation, ok, '')} and the fibre length ${range(t.norm_fiber_length, ok, 'l_opt')}.`);
    } else {
      out.push(`The points sit up to ${fmt(Math.abs(gap(w)))} l_opt/s (${pct(Math.abs(gap(w)) / Math.abs(v[w] - gap(w)))}, at ${fmt(t.norm_load[w])} F0) ${gap(w) < 0 ? 'below' : 'above'} the curve, which is the relation at full activation and optimal length: at the measurement the activation was only ${range(t.activation, ok, '')} and the fibre length ${range(t.norm_fiber_length, ok, 'l_opt')}, and ${ownText}.`);
    }
    const held = [...v.keys()].filter((i) => !Number.isFinite(v[i]) && r.summaries[i]?.lift_off_time == null);
    if (held.length) out.push(`The muscle does not lift ${held.map((i) => fmt(t.norm_load[i])).join(' and ')} F0 (no lift-off: the ${held.length > 1 ? 'rows' : 'row'} of —).`);
    return out;
  },

  'force-length'(t) {
    const fa = t.norm_active_force;
    const ok = finite(fa);
    if (!ok.length) return ['The model could start at none of the lengths.'];
    const p = argmax(fa, ok);
    const pp = argmax(t.norm_passive_force, ok);
    const L = t.norm_fiber_length;
    const out = [`The active force peaks at ${fmt(fa[p])} F0 at a fibre length of ${fmt(L[p])} l_opt${p !== ok[0] && p !== ok[ok.length - 1] ? `, and is lower on both sides (${fmt(fa[ok[0]])} F0 at ${fmt(L[ok[0]])}, ${fmt(fa[ok[ok.length - 1]])} F0 at ${fmt(L[ok[ok.length - 1]])} l_opt)` : ''}; the passive force reaches ${fmt(t.norm_passive_force[pp])} F0 at ${fmt(L[pp])} l_opt.`];
    const d = (i) => t.target_norm_length[i] - L[i];
    if (ok.every((i) => d(i) > 1e-6)) {
      out.push(`The tendon stretched as the force rose, so at the peak the fibres were ${span(ok.map(d), 'l_opt')} shorter than the target lengths: the points sit left of the targets.`);
    } else if (ok.every((i) => Math.abs(d(i)) <= 1e-6)) {
      out.push('The fibres stayed at the target lengths (the tendon did not stretch).');
    }
    const ga = largest(ok, (i) => fa[i] - t.model_active[i]);
    const gp = largest(ok, (i) => t.norm_passive_force[i] - t.model_passive[i]);
    const near = (gap, i, what) => `${Math.abs(gap) <= 0.05 ? `lie within ${fmt(Math.abs(gap))} F0 of` : `differ by up to ${fmt(Math.abs(gap))} F0 (at ${fmt(L[i])} l_opt) from`} the model's ${what} curve`;
    out.push(`At the measured lengths the active points ${near(fa[ga] - t.model_active[ga], ga, 'active')}, and the passive ones ${near(t.norm_passive_force[gp] - t.model_passive[gp], gp, 'passive')}.`);
    const skipped = [...fa.keys()].filter((i) => !ok.includes(i)).map((i) => fmt(t.target_norm_length[i]));
    if (skipped.length) out.push(`At ${skipped.join(', ')} l_opt the model cannot start (${skipped.length > 1 ? 'the rows' : 'the row'} of —).`);
    return out;
  },

  'quick-release'(t) {
    const k = t.measured_stiffness;
    const ok = finite(k);
    const out = [];
    if (!ok.length) {
      out.push('With a rigid tendon the force drops with no recoil step: the series stiffness is infinite (shown as —).');
    } else {
      const hi = argmax(k, ok);
      const lo = argmin(k, ok);
      const stepGap = largest(ok, (i) => t.length_step[i] - t.model_length_step[i]);
      out.push(`Released from ${fmt(t.force_before[ok[0]])} N, the musculotendon recoils by ${range(t.length_step.map((x) => x * 1000), ok, 'mm')}. The series stiffness measured as force drop over step is ${k[hi] - k[lo] <= 1e-9 * k[hi] ? `${fmt(k[hi])} N/m at every load` : `${fmt(k[lo])} N/m (a drop of ${fmt(t.force_drop[lo])} N) to ${fmt(k[hi])} N/m (a drop of ${fmt(t.force_drop[hi])} N)`}; the model's tendon curve between the same forces gives ${span(ok.map((i) => t.force_drop[i] / t.model_length_step[i]), 'N/m')}, ${Math.abs(t.length_step[stepGap] - t.model_length_step[stepGap]) <= 1e-9 * Math.abs(t.length_step[ok[0]]) ? 'the same steps' : `steps within ${fmt(Math.abs(t.length_step[stepGap] - t.model_length_step[stepGap]) * 1000)} mm of the measured ones`}.`);
    }
    const v = t.peak_shortening_velocity;
    const vok = finite(v);
    const [a, b] = [vok[0], vok[vok.length - 1]];
    if (vok.length > 1) out.push(`After the release the musculotendon shortens at ${fmt(v[a])} m/s onto ${fmt(t.load_force[a])} N and ${fmt(v[b])} m/s onto ${fmt(t.load_force[b])} N${v[a] > v[b] ? ': the lighter the load, the faster' : ''}.`);
    return out;
  },

  'work-loop'(t) {
    const W = t.net_work;
    const ok = finite(W);
    if (!ok.length) return [];
    const best = argmax(W, ok);
    const neg = ok.filter((i) => W[i] < 0);
    const deg = (i) => `${fmt(t.stimulus_phase[i])}°`;
    const out = ['The path is longest at 90° and shortest at 270° of the cycle: it shortens from 90° to 270°.'];
    out.push(W[best] > 0
      ? `The net work per cycle is most positive, ${fmt(W[best])} J (an average power of ${fmt(t.average_power[best])} W), with the stimulus starting at ${deg(best)}.`
      : 'The net work is negative at every stimulus phase: the muscle never does net work on the apparatus.');
    if (neg.length && W[best] > 0) {
      const worst = argmin(W, ok);
      out.push(`With the stimulus at ${neg.map(deg).join(', ')} the net work is negative: the apparatus stretches the active muscle and the muscle absorbs work, most (${fmt(-W[worst])} J per cycle) at ${deg(worst)}.`);
    }
    return out;
  },

  'stretch-shortening'(t, r) {
    const [a, b] = [0, 1];
    const W = t.shortening_work;
    const P = t.peak_power;
    if (![W[a], W[b], P[a], P[b]].every(Number.isFinite)) return [];
    const more = (x) => (x > 1 ? 'more' : 'less');
    const out = [`After the active prestretch the same shortening delivers ${fmt(W[b])} J against ${fmt(W[a])} J from the isometric start (×${fmt(t.work_enhancement[b])}: ${more(t.work_enhancement[b])} work) and a peak power of ${fmt(P[b])} W against ${fmt(P[a])} W (×${fmt(t.power_enhancement[b])}).`];
    // the force the shortening starts with: the first sample where the apparatus receives power
    const start = r.traces.map((tr) => {
      const c = tr.columns;
      const i = c.path_power?.findIndex((x) => x > 0) ?? -1;
      return i > 0 ? c.tendon_force[i] : NaN;
    });
    if (start.length === 2 && start.every(Number.isFinite)) {
      out.push(`The shortening starts at ${fmt(start[b])} N after the prestretch and at ${fmt(start[a])} N from the isometric start: the stretch ${start[b] > start[a] ? 'raised' : 'did not raise'} the force the shortening starts from.`);
    }
    return out;
  },
};

/** Paragraphs on what the points of experiment result `r` show. */
export function explainExperiment(r) {
  const t = r.table;
  const out = TEXT[r.name]?.(t, r) ?? [];
  // runs the core stopped early, by reason
  const early = new Map();
  r.summaries.forEach((s, i) => {
    if (s.stop_reason === 'time_limit') return;
    const key = s.stop_reason_text;
    if (!early.has(key)) early.set(key, { s, labels: [] });
    early.get(key).labels.push(r.traces.length === r.summaries.length ? r.traces[i].label : `run ${i + 1}`);
  });
  for (const { s, labels } of early.values()) {
    out.push(`The core stopped the run${labels.length > 1 ? 's' : ''} at ${labels.join(', ')} early: “${s.stop_reason_text}” (t = ${fmt(s.stop_time)} s).${s.stop_reason === 'unstable' ? ' Their figures are not physics; a smaller Δt or the adaptive integrator (Numerics) gives valid runs.' : ''}`);
  }
  return out;
}
