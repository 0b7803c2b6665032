// Public entry point: mount the hillsim page into any element.
//
//   import { mount } from './www/hillsim-app.js';
//   const app = await mount(document.querySelector('#sim'), { preset: 'assignment-part2' });
//   app.destroy();
//
// Options: preset (a preset name), hash ('#s=…' state to restore), compact (fewer panels,
// for iframes), syncUrl (keep the page URL's hash in step with the state; one instance
// per page should do this), wasm (the wasm bytes or URL; default: ./pkg/hillsim_bg.wasm).

import { loadCore } from './core.js';
import { App } from './app.js';

export async function mount(el, options = {}) {
  if (!(el instanceof Element)) throw new TypeError('mount: el must be a DOM element');
  ensureStyles();
  const core = await loadCore(options.wasm);
  const app = new App(el, core, options);
  return {
    destroy: () => app.destroy(),
    /** The cases (complete scenarios) on screen. */
    get cases() { return app.state.cases.map((s) => JSON.parse(JSON.stringify(s))); },
    app,
  };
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
