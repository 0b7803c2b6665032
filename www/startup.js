// What the page shows when the simulator cannot start (e.g. WebAssembly unavailable).
import { h, clear } from './dom.js';

export function showStartupError(el, error) {
  clear(el);
  el.append(h('div', { class: 'hs-banner', attrs: { role: 'alert' } },
    h('strong', { text: 'The simulator could not start. ' }),
    String(error && error.message ? error.message : error)));
  console.error(error);
}
