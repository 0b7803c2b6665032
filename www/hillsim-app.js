// Public entry point: mount the hillsim page into any element.
//
//   import { mount } from './www/hillsim-app.js';
//   const sim = await mount(document.querySelector('#sim'), { preset: 'assignment-part2' });
//   sim.on('run', ({ summaries }) => console.log(summaries[0].peak_muscle_power));
//   const s = sim.getScenario();           // case A, a complete scenario
//   s.system.mass = 2;
//   await sim.setScenario(0, s);           // rejects with the core's error if it refuses it
//   sim.destroy();

import { loadCore } from './core.js';
import { App } from './app.js';
import { PANELS } from './classroom.js';

/** The panels `hide` takes, by name, with what each holds. */
export { PANELS };

/**
 * Mount the page into `el`.
 *
 * Options: preset (a preset name), hash ('#s=…' state to restore), compact (fewer panels, for
 * iframes), syncUrl (keep the page URL's hash in step with the state; one instance per page
 * should do this), wasm (the wasm bytes or URL; default: ./pkg/hillsim_bg.wasm), and the
 * instructor's controls (classroom.js; the same as embed.html's query string):
 * hide (panel names, an array or a comma list: see PANELS), lock (`hillsim run --set` keys
 * such as 'tau', 'k_se', 'mass', or 'preset', 'model', 'system', 'cases': shown, not
 * editable) and answer ('collapsed', the default: a button shows the explanation; 'shown';
 * 'hidden'). A lock binds the page's controls only: setScenario() still sets any field.
 *
 * Resolves to the instance's whole surface:
 *
 * - `getScenario(caseIndex = 0)` → a copy of that case's complete scenario (what `hillsim run`
 *   reads); case A is 0. Throws a RangeError for a case that does not exist.
 * - `setScenario(caseIndex, scenario)` or `setScenario(scenario)` (case A) → Promise. Replaces
 *   the case (or adds one, at the next free index, up to 4) and runs the cases; resolves when
 *   the page shows the new runs, rejects with the core's Error (`.kind`, `.field`, `.value`,
 *   `.unit`, `.allowed`, `.caseIndex`) when the core refuses it, and the page keeps the last
 *   valid runs. All cases share model and system: a scenario with others makes every other
 *   case a copy of it with its own tendon stiffness.
 * - `on(event, handler)` → a function that removes the handler. Events:
 *   'run' ({ cases, summaries }: copies of the cases' scenarios and the core's summaries, after
 *   every change that ran, whether a user's, a link's or setScenario's);
 *   'error' (the core's Error for a change it refused, with `.caseIndex` when a case's run failed).
 * - `destroy()` removes the page from `el` and stops its timers and listeners.
 */
export async function mount(el, options = {}) {
  if (!(el instanceof Element)) throw new TypeError('mount: el must be a DOM element');
  ensureStyles();
  const core = await loadCore(options.wasm);
  const app = new App(el, core, options);
  return Object.freeze({
    getScenario: (caseIndex = 0) => app.getScenario(caseIndex),
    setScenario: (caseIndex, scenario) => (typeof caseIndex === 'number' ? app.setScenario(caseIndex, scenario) : app.setScenario(0, caseIndex)),
    on: (event, handler) => app.on(event, handler),
    destroy: () => app.destroy(),
  });
}

/** Add the page's style sheets once, unless the host page already links them. */
function ensureStyles() {
  if (typeof document === 'undefined' || document.querySelector('[data-hillsim-css]')) return;
  let base;
  try {
    base = import.meta.url;
  } catch {
    return;
  }
  for (const href of ['./vendor/uPlot.min.css', './style.css']) {
    const link = document.createElement('link');
    link.rel = 'stylesheet';
    link.href = new URL(href, base).href;
    link.dataset.hillsimCss = '';
    document.head.append(link);
  }
}
