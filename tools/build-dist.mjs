#!/usr/bin/env node
// Build the offline copies of the page:
//   dist/hillsim.html  ONE self-contained file: CSS inlined, the app modules, the wasm-bindgen
//                      glue and uPlot bundled into one inline <script type="module"> with no
//                      imports, and the wasm gzip'd + base64 (unpacked with DecompressionStream
//                      and passed to init({ module_or_path: bytes })). Works from file://.
//   dist/site/         index.html, embed.html and www/ (incl. pkg/ and vendor/) for any static host.
// Needs only node (zlib, fs). Run after `make build`.

import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';
import { transformSync } from 'esbuild';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const www = path.join(root, 'www');
const dist = path.join(root, 'dist');
// the page with the wasm inlined (gzip + base64); the ceiling is check-artifact.mjs's html budget
const SIZE_LIMIT = 620 * 1024;

function read(file) {
  if (!fs.existsSync(file)) throw new Error(`${path.relative(root, file)} is missing: run \`make build\` first`);
  return fs.readFileSync(file, 'utf8');
}

// ---- a minimal bundler for our own ES modules ------------------------------------------------
// Each module becomes `const __m3 = (() => { …code…; return { exports }; })();`, emitted after
// its dependencies. It understands the import/export forms these files use and fails loudly
// on anything else, rather than producing a broken bundle.

const modules = new Map(); // absolute path -> { id, code }
const order = [];

const UPLOT = path.join(www, 'vendor', 'uPlot.esm.js');


function addModule(file) {
  if (modules.has(file)) return modules.get(file);
  const entry = { id: `__m${modules.size}`, code: '' };
  modules.set(file, entry);
  if (file === UPLOT) {
    // the minified IIFE build defines `var uPlot`; much smaller than the ESM file
    const iife = read(path.join(root, 'node_modules', 'uplot', 'dist', 'uPlot.iife.min.js'));
    entry.code = `${iife}\nreturn { default: uPlot };`;
    order.push(file);
    return entry;
  }
  let src = read(file);
  const prelude = [];
  src = src.replace(/^import\s+([\s\S]*?)\s+from\s+['"]([^'"]+)['"];?[ \t]*$/gm, (_, spec, from) => {
    const dep = addModule(path.resolve(path.dirname(file), from));
    prelude.push(...importBindings(spec.trim(), dep.id, file));
    return '';
  });
  if (/^\s*import[\s({'"]/m.test(src.replace(/\/\/.*$/gm, ''))) throw new Error(`${file}: unsupported import form`);
  const exported = [];
  src = src.replace(/^export\s+\{([^}]*)\};?[ \t]*$/gm, (_, list) => {
    for (const item of list.split(',').map((x) => x.trim()).filter(Boolean)) {
      const [local, as] = item.split(/\s+as\s+/);
      exported.push(`${as ?? local}: ${local}`);
    }
    return '';
  });
  src = src.replace(/^export\s+(async\s+function\*?|function\*?|class|const|let|var)\s+([A-Za-z_$][\w$]*)/gm, (_, kind, name) => {
    exported.push(name);
    return `${kind} ${name}`;
  });
  if (/^export\s/m.test(src)) throw new Error(`${file}: unsupported export form`);
  entry.code = `${prelude.join('\n')}\n${src}\nreturn { ${exported.join(', ')} };`;
  order.push(file);
  return entry;
}

function importBindings(spec, id, file) {
  const out = [];
  let rest = spec;
  const ns = /\*\s+as\s+([\w$]+)/.exec(rest);
  if (ns) { out.push(`const ${ns[1]} = ${id};`); rest = rest.replace(ns[0], ''); }
  const named = /\{([^}]*)\}/.exec(rest);
  if (named) {
    const parts = named[1].split(',').map((x) => x.trim()).filter(Boolean).map((x) => x.replace(/\s+as\s+/, ': '));
    out.push(`const { ${parts.join(', ')} } = ${id};`);
    rest = rest.replace(named[0], '');
  }
  const dflt = rest.replace(/,/g, ' ').trim();
  if (dflt) {
    if (!/^[\w$]+$/.test(dflt)) throw new Error(`${file}: cannot parse import "${spec}"`);
    out.push(`const ${dflt} = ${id}.default;`);
  }
  return out;
}

// ---- single file ----------------------------------------------------------------------------

function buildSingleFile() {
  const app = addModule(path.join(www, 'hillsim-app.js'));
  const startup = addModule(path.join(www, 'startup.js'));
  // each module minified on its own (esbuild), its marker line kept: the blob: workers find the
  // wasm glue in the bundle by these markers (exp-runner.js, map-pool.js)
  const body = order.map((file) => {
    const m = modules.get(file);
    const code = transformSync(`const ${m.id} = (() => {\n${m.code}\n})();`, { minify: true, legalComments: 'none' }).code.trim();
    return `// ---- ${path.relative(root, file)}\n${code}`;
  }).join('\n');

  const wasm = fs.readFileSync(path.join(www, 'pkg', 'hillsim_bg.wasm'));
  const packed = zlib.gzipSync(wasm, { level: 9 }).toString('base64');
  const entry = `
// ---- entry: unpack the inlined wasm and mount the page
const WASM_GZIP_BASE64 = "${packed}";
async function unpackWasm() {
  const zipped = Uint8Array.from(atob(WASM_GZIP_BASE64), (c) => c.charCodeAt(0));
  const stream = new Blob([zipped]).stream().pipeThrough(new DecompressionStream('gzip'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}
const el = document.getElementById('hillsim');
unpackWasm()
  .then((bytes) => ${app.id}.mount(el, { hash: location.hash, syncUrl: true, wasm: bytes }))
  .catch((e) => ${startup.id}.showStartupError(el, e));
`;
  const script = `${body}\n${entry}`;
  if (/<\/script/i.test(script)) throw new Error('the bundle contains "</script"; it cannot be inlined');
  const css = `${read(path.join(www, 'vendor', 'uPlot.min.css'))}\n${read(path.join(www, 'style.css'))}`;
  if (/<\/style/i.test(css)) throw new Error('the CSS contains "</style"');
  const html = `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>hillsim — Hill-type muscle simulator (offline)</title>
<link rel="icon" href="data:image/svg+xml,${encodeURIComponent(read(path.join(www, 'favicon.svg')).trim())}">
<style data-hillsim-css>
${css}
</style>
</head>
<body class="hs-page">
<div id="hillsim" class="hs-root"><p class="hs-loading">Loading the simulator…</p></div>
<script type="module">
${script}
</script>
</body>
</html>
`;
  fs.mkdirSync(dist, { recursive: true });
  const out = path.join(dist, 'hillsim.html');
  fs.writeFileSync(out, html);
  const size = Buffer.byteLength(html);
  console.log(`dist/hillsim.html: ${(size / 1024).toFixed(1)} KB (wasm ${(wasm.length / 1024).toFixed(1)} KB → ${(packed.length / 1024).toFixed(1)} KB gzip+base64; ${order.length} modules)`);
  if (size > SIZE_LIMIT) throw new Error(`dist/hillsim.html is ${size} bytes, over the ${SIZE_LIMIT}-byte target`);
}

// ---- static site ----------------------------------------------------------------------------

function buildSite() {
  const site = path.join(dist, 'site');
  fs.rmSync(site, { recursive: true, force: true });
  fs.mkdirSync(site, { recursive: true });
  for (const f of ['index.html', 'embed.html']) fs.copyFileSync(path.join(root, f), path.join(site, f));
  fs.cpSync(www, path.join(site, 'www'), { recursive: true, filter: (src) => !src.endsWith('.gitignore') });
  for (const need of ['www/pkg/hillsim.js', 'www/pkg/hillsim_bg.wasm', 'www/vendor/uPlot.esm.js', 'www/vendor/uPlot.min.css']) {
    if (!fs.existsSync(path.join(site, need))) throw new Error(`dist/site/${need} is missing: run \`make build\` first`);
  }
  console.log('dist/site/: index.html, embed.html, www/');
}

try {
  buildSingleFile();
  buildSite();
} catch (e) {
  console.error(`build-dist: ${e.message}`);
  process.exit(1);
}
