// Starting a Web Worker with its own core. When the page is served: the module worker at
// `moduleUrl`. In dist/hillsim.html, where file:// refuses module workers from blob: URLs: a
// classic blob: worker made of the bundle's own wasm glue and `serve` (a self-contained
// function, sent as text, called with the glue's init and exports, and `extras`, also
// self-contained functions). Either way the worker is then sent the wasm to load.

const GLUE = '// ---- www/pkg/hillsim.js\n';
/** serve → its blob: URL (splitting the bundle's text takes the main thread a while: once). */
const blobUrls = new Map();

/**
 * dist's blob: worker URL for `serve`: a string; '' in a bundle without the wasm glue (no
 * worker); null when the page is served (no bundle: the module worker).
 */
export function bundleWorkerUrl(serve, extras = []) {
  if (blobUrls.has(serve)) return blobUrls.get(serve);
  const bundle = [...document.scripts].find((sc) => !sc.src && sc.text.includes(GLUE));
  let url = null;
  if (bundle) {
    // the bundle's blocks are "// ---- www/<path>\nconst __mN = …"
    const glue = bundle.text.split(/\n(?=\/\/ ---- www\/)/).filter((part) => part.startsWith('// ---- www/pkg/')).join('\n');
    const id = new RegExp(`${GLUE}const (\\w+)`).exec(glue)?.[1];
    const call = id && `(${serve})(self, ${id}.default, ${id}${extras.map((f) => `, ${f}`).join('')});`;
    url = call ? URL.createObjectURL(new Blob([`${glue.replace(/import\.meta\.url/g, 'self.location.href')}\n${call}`], { type: 'text/javascript' })) : '';
  }
  blobUrls.set(serve, url);
  return url;
}

/** A worker running `serve` on its own core (see above), or null where none can be made. */
export function startWorker(moduleUrl, serve, wasm, extras = []) {
  const url = bundleWorkerUrl(serve, extras);
  if (url === '') return null;
  const worker = url ? new Worker(url) : new Worker(moduleUrl, { type: 'module' });
  worker.postMessage({ wasm: typeof wasm === 'string' || wasm instanceof URL ? new URL(wasm, location.href).href : wasm });
  return worker;
}
