// The algorithm panel: the step-by-step method the assignment asks for, with the current
// parameter values filled in, so students can check their own code against the page.

import { h, clear } from './dom.js';
import { fmt } from './format.js';

const eq = (text) => h('code', { class: 'hs-eq', text });

// each integrator's method in words, with its step or tolerance
const METHOD = {
  euler: (i) => `forward Euler, Δt = ${fmt(i.dt)} s`,
  rk4: (i) => `Runge–Kutta 4, Δt = ${fmt(i.dt)} s`,
  dopri45: (i) => `adaptive Dormand–Prince 5(4), tolerance ${fmt(i.tolerance)}`,
};

/** The load's step: none (both ends fixed), a mass, or a mass that gravity pulls on. */
function loadStep(sys) {
  if (sys.mass == null) return h('li', {}, 'Load: both ends are fixed, so the musculotendon length stays ', eq('L_MT = Lo + L_ts'), '.');
  const gravity = sys.gravity != null;
  return h('li', {}, 'Mass: the tendon pulls the mass (positive = shortening the musculotendon)',
    gravity ? ' against gravity ' : ' ', eq(gravity
      ? `a = F_T / m − g   (m = ${fmt(sys.mass)} kg, g = ${fmt(sys.gravity)} m/s²)`
      : `a = F_T / m   (m = ${fmt(sys.mass)} kg)`),
    ' and ', eq('v_m(t+Δt) = v_m + a·Δt,  L_MT(t+Δt) = L_MT − v_m·Δt'), '.');
}

/** The steps of case A's model (the course method, or Millard's), filled in with its values. */
export function renderAlgorithm(container, s, stiffness) {
  clear(container);
  const steps = STEPS[s.model.type];
  if (steps) steps(container, s, stiffness, { massStep: loadStep(s.system), dtText: METHOD[s.integrator.method]?.(s.integrator) ?? s.integrator.method });
}

const STEPS = {
  course(container, s, stiffness, { massStep, dtText }) {
    const m = s.model;
    container.append(h('ol', { class: 'hs-steps' },
      h('li', {}, 'Start at rest: ', eq(`L(0) = Lo = ${fmt(m.optimal_length)} m`), ', the tendon at its slack length (no force), ', eq('t = 0'), '.'),
      h('li', {}, 'Activation: ', eq(`α(t) = 1 − exp(−t/τ)   (τ = ${fmt(m.tau)} s)`), '.'),
      h('li', {}, 'Tendon force from its stretch: ', eq('ΔL_T = (L_MT − L_MT(0)) − (L − Lo)'), ', ',
        eq(`F_T = K_SE · max(ΔL_T, 0)   (K_SE = ${fmt(stiffness)} N/m)`), '.'),
      h('li', {}, 'Muscle force = tendon force (massless muscle, no pennation): ', eq('F_M = F_T'), '.'),
      h('li', {}, 'Isometric force available at this length and activation: ',
        eq(`F_iso = α · F0max · fL(L/Lo)   (F0max = ${fmt(m.max_isometric_force)} N)`),
        ', with fL linear through (0.5, 0), (0.7, 0.8), (0.8, 1), (1, 1), (1.5, 0).'),
      h('li', {}, 'Hill\'s equation gives the shortening velocity: ',
        eq(`v = Lo · b · (F_iso − F_M) / (F_M + a·F0max)   (a = ${fmt(m.hill_a)}, b = ${fmt(m.hill_b)} Lo/s)`),
        '; a force above F_iso makes v negative (lengthening).'),
      massStep,
      h('li', {}, 'Integrate the muscle length: ', eq('L(t+Δt) = L − v·Δt'), ', ', eq('t ← t + Δt'), ` (${dtText}).`),
      h('li', {}, 'Record ', eq('P_M = F_M · v'), ', ', eq('P_mass = F_T · v_m'), ', ', eq('W = Σ P_M·Δt'),
        `; repeat from step 2 until t = ${fmt(s.t_end)} s`,
        s.stop_norm_muscle_length != null ? ` or L ≤ ${fmt(s.stop_norm_muscle_length)} Lo` : '', '.'),
    ));
    if (m.force_state) container.append(h('p', { class: 'hs-note', text: 'force_state is on: the tendon force is integrated instead, dF_T/dt = K_SE·(dL_MT/dt + v).' }));
  },
  millard(container, s, stiffness, { massStep, dtText }) {
    const m = s.model;
    container.append(h('ol', { class: 'hs-steps' },
      h('li', {}, 'Start in static equilibrium at ', eq(`a(0) = ${fmt(m.initial_activation)}`), ' (the fiber length is solved so that tendon force balances fiber force).'),
      h('li', {}, 'Activation dynamics (OpenSim): ', eq('da/dt = (u − a)/τ(u, a)'), ' with ',
        eq(`τ = τ_act·(0.5 + 1.5a) = ${fmt(m.tau_act)} s·(…)`), ' when rising, ', eq(`τ_deact/(0.5 + 1.5a), τ_deact = ${fmt(m.tau_deact)} s`), ' when falling.'),
      h('li', {}, 'Tendon force from the tendon curve: ', eq('F_T = F0max · fT(L_T/L_ts)'), ', ',
        eq(`ε0 = ${fmt(m.tendon_strain_at_one_norm_force)} at F0max`), ` (≈ ${fmt(stiffness)} N/m there).`),
      h('li', {}, 'Fiber force balance along the tendon: ', eq('F_T = F0max·(a·fL·fV(v) + fPE + β·ṽ)·cos φ'),
        ` (β = ${fmt(m.fiber_damping)}), solved for the fiber velocity by Newton's method.`),
      massStep,
      h('li', {}, 'Integrate activation and fiber length, ', eq('L(t+Δt) = L − v·Δt'), ` (${dtText}), until t = ${fmt(s.t_end)} s.`),
    ));
  },
};
