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

const DEG = 180 / Math.PI;
const pair = (p) => `(${fmt(p[0])}, ${fmt(p[1])})`;

/**
 * The joint's steps: the muscle's path and moment arm from the geometry, the segment's
 * equation of motion with its inertia and gravity torque filled in, and a throw's release.
 */
function jointSteps(sys) {
  const inertia = sys.segment_inertia + sys.segment_mass * sys.segment_com ** 2 + sys.load_mass * sys.load_distance ** 2;
  const gravityMoment = sys.gravity * (sys.segment_mass * sys.segment_com + sys.load_mass * sys.load_distance);
  const steps = [
    h('li', {}, 'Joint geometry: the muscle runs straight from its origin ', eq(`O = ${pair(sys.origin)} m`), ' (fixed) to its insertion ',
      eq(`P = ${pair(sys.insertion)} m`), ' on the segment, turned by the joint angle θ: ',
      eq('L_MT = |O − R(θ)·P|'), ' and the moment arm ', eq('r = −dL_MT/dθ = (O − R·P)·(R·P)⊥ / L_MT'),
      ', so the musculotendon shortens at ', eq('−dL_MT/dt = r·ω'), '.'),
    h('li', {}, 'Segment: ', eq('I·dω/dt = r·F_T − τ_g'), ' with ',
      eq(`I = I_com + m_s·c² + m_L·d² = ${fmt(sys.segment_inertia)} + ${fmt(sys.segment_mass)}·${fmt(sys.segment_com)}² + ${fmt(sys.load_mass)}·${fmt(sys.load_distance)}² = ${fmt(inertia)} kg·m²`),
      ' and ', eq(`τ_g = g·(m_s·c + m_L·d)·cos θ = ${fmt(gravityMoment)} N·m · cos θ`),
      ', starting from ', eq(`θ(0) = ${fmt(sys.initial_angle * DEG)}°, ω(0) = ${fmt(sys.initial_angular_velocity)} rad/s`), '.'),
  ];
  if (sys.release_angle != null) {
    steps.push(h('li', {}, 'Release: when θ first reaches ', eq(`θ_r = ${fmt(sys.release_angle * DEG)}°`),
      ' the load leaves with its point\'s velocity (ω·d, across the segment) and flies freely, ',
      eq('x = x_r + v_x·τ, y = y_r + v_y·τ − g·τ²/2'), '; the segment goes on without it (I loses m_L·d², τ_g loses g·m_L·d·cos θ).'));
  }
  steps.push(h('li', {}, 'Integrate ', eq('dθ/dt = ω'), ' and ', eq('dω/dt'), ' together with the muscle\'s states (the step below); the run stops if θ leaves ',
    eq(`[${fmt(sys.angle_limits[0] * DEG)}°, ${fmt(sys.angle_limits[1] * DEG)}°]`), ' (the joint\'s limits).'));
  return steps;
}

/** The load's step: none (both ends fixed), a mass, a mass that gravity pulls on, or a segment on a joint. */
function loadStep(sys) {
  if (sys.type === 'hinge') return jointSteps(sys);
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
  const joint = s.system.type === 'hinge';
  if (steps) {
    steps(container, s, stiffness, {
      massStep: loadStep(s.system),
      dtText: METHOD[s.integrator.method]?.(s.integrator) ?? s.integrator.method,
      loadPower: joint ? eq('P_joint = r·F_T·ω') : eq('P_mass = F_T · v_m'),
      start: joint ? 'the joint at rest at θ(0)' : '',
    });
  }
}

const STEPS = {
  course(container, s, stiffness, { massStep, dtText, loadPower, start }) {
    const m = s.model;
    container.append(h('ol', { class: 'hs-steps' },
      h('li', {}, `Start at rest${start ? ` (${start})` : ''}: `, eq(`L(0) = Lo = ${fmt(m.optimal_length)} m`), ', the tendon at ', eq('L_MT(0) − Lo'), ' (no force when that is its slack length), ', eq('t = 0'), '.'),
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
      h('li', {}, 'Record ', eq('P_M = F_M · v'), ', ', loadPower, ', ', eq('W = Σ P_M·Δt'),
        `; repeat from step 2 until t = ${fmt(s.t_end)} s`,
        s.stop_norm_muscle_length != null ? ` or L ≤ ${fmt(s.stop_norm_muscle_length)} Lo` : '', '.'),
    ));
    if (m.force_state) container.append(h('p', { class: 'hs-note', text: 'force_state is on: the tendon force is integrated instead, dF_T/dt = K_SE·(dL_MT/dt + v).' }));
  },
  huxley(container, s, stiffness, { massStep, dtText, loadPower, start }) {
    const m = s.model;
    container.append(h('ol', { class: 'hs-steps' },
      h('li', {}, `Start at rest${start ? ` (${start})` : ''}: no bridges attached at `, eq(`α(0) = ${fmt(m.initial_activation)}`),
        ' (else the isometric distribution), the fiber where the tendon carries their force: ', eq('L_M(0) = L_MT − L_ts − F_M/K_SE'), '.'),
      h('li', {}, 'Activation: ', m.ignore_activation_dynamics ? eq('α = u(t)') : eq(`dα/dt = (u − α)/τ(u, α)   (τ_act = ${fmt(m.tau_act)} s, τ_deact = ${fmt(m.tau_deact)} s)`), '.'),
      h('li', {}, `Cross-bridges: ${m.bins} bins of the fraction attached n(x), x the bridge's displacement, riding with the filament (the method of characteristics): bin i sits at `,
        eq('x_i = x_min + ((i + ½)Δx − δ) mod L'), ', ', eq('δ = (Lo − L_M)·s/Lo'), ` (s = ${fmt(m.half_sarcomere_length)} m).`),
      h('li', {}, 'Each bin attaches and detaches: ', eq('dn_i/dt = (1 − n_i)·f(x_i) − n_i·g(x_i)'), ', ',
        eq(`f = α·f1·x/h on [0, h], g = g1·x/h (x ≥ 0), g2 (x < 0)   (f1 = ${fmt(m.f1)}, g1 = ${fmt(m.g1)}, g2 = ${fmt(m.g2)} /s, h = ${fmt(m.h)} m)`), '.'),
      h('li', {}, 'Muscle force from the distribution (not from the velocity): ', eq('F_M = C·Σ x_i·n_i·Δx'), ', ',
        eq(`C = F0max/(f1/(f1+g1)·h²/2)   (F0max = ${fmt(m.max_isometric_force)} N)`), '.'),
      h('li', {}, 'Tendon force from its stretch: ', eq(`F_T = K_SE · max(L_MT − L_M − L_ts, 0)   (K_SE = ${fmt(stiffness)} N/m)`), '.'),
      h('li', {}, 'Sliding velocity from the force balance: the bins move with −u, so ', eq('dF_M/dt = R − K_M·v'),
        ' with ', eq('R = C·Σ x_i·ṅ_i·Δx'), ' (the kinetics) and ', eq('K_M = C·Σ n_i·Δx·s/Lo'), ' (the bridges\' stiffness); ',
        eq('dF_T/dt = K_SE·(dL_MT/dt + v)'), '. Keeping F_M = F_T: ', eq('v = (R − K_SE·dL_MT/dt + β·(F_M − F_T)) / (K_SE + K_M)'),
        ', β = 500/s returning the balance after a jump of the path.'),
      massStep,
      h('li', {}, 'Integrate α, the fiber length (', eq('dL_M/dt = −v'), ') and the bins together', ` (${dtText}).`),
      h('li', {}, 'Record ', eq('P_M = F_M · v'), ', ', loadPower, ' and the ATP energy rate ', eq('E = (Lo/s)·C·(h²/2)·Σ f_i·(1 − n_i)·Δx'),
        ` (an energy of k·h²/2 per cycle); repeat until t = ${fmt(s.t_end)} s`,
        s.stop_norm_muscle_length != null ? ` or L ≤ ${fmt(s.stop_norm_muscle_length)} Lo` : '', '.'),
    ));
  },
  millard(container, s, stiffness, { massStep, dtText, start }) {
    const m = s.model;
    container.append(h('ol', { class: 'hs-steps' },
      h('li', {}, 'Start in static equilibrium at ', eq(`a(0) = ${fmt(m.initial_activation)}`), `${start ? `, ${start}` : ''} (the fiber length is solved so that tendon force balances fiber force).`),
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
