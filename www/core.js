// Loads the wasm core once per page and hands out its API. All physics and every number
// on the page comes from here; the page only formats, aligns and draws.

import init, * as wasm from './pkg/hillsim.js';

let ready = null;

/**
 * Initialise the wasm module (once). `source` is optional: bytes, a Response, a URL, or a
 * WebAssembly.Module (the offline single-file build passes the inlined bytes).
 */
export function loadCore(source) {
  if (!ready) {
    ready = (source ? init({ module_or_path: source }) : init()).then(() => wasm);
    // a failed load may be retried (e.g. after a network hiccup)
    ready.catch(() => { ready = null; });
  }
  return ready;
}
