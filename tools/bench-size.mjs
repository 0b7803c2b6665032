// Size of the release artifact and what is big in it (issue 5, part 5).
//
//   node tools/bench-size.mjs [--out target/bench/size.json]
//
// - www/pkg/hillsim_bg.wasm raw and gzipped (zlib level 9), dist/hillsim.html;
// - a breakdown by crate and the 25 largest functions, with twiggy (`cargo install twiggy`),
//   of the same build with function names kept (see below);
// - the wasm's section sizes.

import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const outIndex = args.indexOf('--out');
const outPath = path.resolve(root, outIndex >= 0 ? args[outIndex + 1] : 'target/bench/size.json');
const KIB = 1024;
const result = { notes: [] };

const wasmPath = path.join(root, 'www/pkg/hillsim_bg.wasm');
if (fs.existsSync(wasmPath)) {
  const wasm = fs.readFileSync(wasmPath);
  result.wasm = { bytes: wasm.length, gzip_bytes: zlib.gzipSync(wasm, { level: 9 }).length, brotli_bytes: zlib.brotliCompressSync(wasm).length };
  result.wasm.sections = sections(wasm);
  console.log(`www/pkg/hillsim_bg.wasm: ${(wasm.length / KIB).toFixed(1)} KiB, gzip ${(result.wasm.gzip_bytes / KIB).toFixed(1)} KiB, brotli ${(result.wasm.brotli_bytes / KIB).toFixed(1)} KiB`);
  for (const [name, bytes] of Object.entries(result.wasm.sections)) console.log(`   section ${name}: ${(bytes / KIB).toFixed(1)} KiB`);
} else {
  result.notes.push('www/pkg/hillsim_bg.wasm missing (make build)');
}
const js = path.join(root, 'www/pkg/hillsim.js');
if (fs.existsSync(js)) result.glue_js_bytes = fs.statSync(js).size;
const html = path.join(root, 'dist/hillsim.html');
if (fs.existsSync(html)) {
  result.dist_html_bytes = fs.statSync(html).size;
  console.log(`dist/hillsim.html: ${(result.dist_html_bytes / KIB).toFixed(1)} KiB`);
} else {
  result.notes.push('dist/hillsim.html not built (make dist)');
}

// the sections of a wasm binary: {name: bytes}
function sections(buf) {
  const names = ['custom', 'type', 'import', 'function', 'table', 'memory', 'global', 'export', 'start', 'element', 'code', 'data', 'datacount', 'tag'];
  const out = {};
  let p = 8;
  const leb = () => { let r = 0, s = 0, b; do { b = buf[p++]; r |= (b & 0x7f) << s; s += 7; } while (b & 0x80); return r >>> 0; };
  while (p < buf.length) {
    const id = buf[p++];
    const size = leb();
    let name = names[id] ?? `id${id}`;
    if (id === 0) {
      const q = p; const len = leb(); name = `custom:${buf.subarray(p, p + len).toString()}`; p = q;
    }
    out[name] = (out[name] ?? 0) + size;
    p += size;
  }
  return out;
}

// ---- breakdown by crate ------------------------------------------------------------------------
// The shipped wasm has no function names. Re-run the last two steps of the release build on the
// wasm rustc left in target/ (wasm-bindgen --keep-debug, then wasm-opt with Cargo.toml's flags
// plus -g to keep names): the same code as the artifact, with names, for twiggy.
// the cdylib (`make build`); release/hillsim.wasm may be the CLI binary, which a wasm test build also puts there
const raw = path.join(root, 'target/wasm32-unknown-unknown/release/deps/hillsim.wasm');
const have = (cmd) => { try { execFileSync(cmd, ['--version'], { stdio: 'ignore' }); return true; } catch { return false; } };
const twiggy = [process.env.TWIGGY, path.join(process.env.HOME || '', '.cargo/bin/twiggy'), 'twiggy'].find((t) => t && have(t));
const wasmOpt = [path.join(root, 'node_modules/.bin/wasm-opt'), 'wasm-opt'].find(have);
const bindgen = [path.join(process.env.HOME || '', '.cargo/bin/wasm-bindgen'), 'wasm-bindgen'].find(have);
const cargoToml = fs.readFileSync(path.join(root, 'Cargo.toml'), 'utf8');
const optSection = cargoToml.split(/^\[/m).find((sec) => sec.startsWith('package.metadata.wasm-pack.profile.release]')) ?? '';
const optFlags = JSON.parse((optSection.match(/^wasm-opt\s*=\s*(\[.*\])/m) ?? [null, '["-O3"]'])[1].replace(/'/g, '"'));
result.wasm_opt_flags = optFlags;
if (!twiggy || !wasmOpt || !bindgen) {
  result.notes.push(`no breakdown by crate: needs twiggy (cargo install twiggy), wasm-bindgen and wasm-opt (found: ${[twiggy && 'twiggy', bindgen && 'wasm-bindgen', wasmOpt && 'wasm-opt'].filter(Boolean).join(', ') || 'none'})`);
} else if (!fs.existsSync(raw)) {
  result.notes.push(`${path.relative(root, raw)} missing: no breakdown by crate`);
} else {
  const tmp = fs.mkdtempSync(path.join(root, 'target', 'size-'));
  try {
    execFileSync(bindgen, [raw, '--target', 'web', '--keep-debug', '--out-dir', tmp], { stdio: 'ignore' });
    const named = path.join(tmp, 'named.wasm');
    const features = ['--enable-bulk-memory', '--enable-nontrapping-float-to-int', '--enable-sign-ext', '--enable-mutable-globals', '--enable-reference-types', '--enable-multivalue'];
    execFileSync(wasmOpt, [...optFlags, '-g', ...features, path.join(tmp, 'hillsim_bg.wasm'), '-o', named], { stdio: 'ignore' });
    const rows = JSON.parse(execFileSync(twiggy, ['top', '-n', '1000000', '--format', 'json', named], { encoding: 'utf8', maxBuffer: 1 << 28 }));
    const crateOf = (name) => {
      if (/section|subsection$/.test(name)) return '(custom sections: names)';
      if (name.startsWith('data segment') || name.startsWith('data[')) return '(data: strings, tables)';
      if (/^(elem|table|import|export|type|global|memory)\b/.test(name)) return '(wasm structure)';
      if (/^(__wbindgen|__wbg|__externref)/.test(name)) return 'wasm_bindgen (glue)';
      const m = name.match(/^<?&?(?:mut )?(?:dyn )?\(?([A-Za-z_][A-Za-z0-9_]*)(?:\[[0-9a-f]+\])?::/);
      if (m) return m[1];
      // exported wrappers are named after the export (simulate, sweep, ...): our binding layer
      if (/^[a-zA-Z]+( externref shim| multivalue shim| command export)*$/.test(name)) return 'hillsim (exports, with what was inlined into them)';
      return '(other: libm, memcpy, ...)';
    };
    const byCrate = {};
    let total = 0;
    for (const r of rows) {
      const c = crateOf(r.name);
      byCrate[c] = (byCrate[c] ?? 0) + r.shallow_size;
      if (!c.startsWith('(custom')) total += r.shallow_size;
    }
    result.breakdown = { source: 'target/…/hillsim.wasm → wasm-bindgen --keep-debug → wasm-opt ' + optFlags.join(' ') + ' -g', total_without_names: total };
    result.by_crate = Object.entries(byCrate).filter(([c]) => !c.startsWith('(custom')).sort((a, b) => b[1] - a[1]).map(([crate, bytes]) => ({ crate, bytes }));
    result.largest_functions = rows.filter((r) => !/section|subsection/.test(r.name)).slice(0, 25).map((r) => ({ name: r.name.replace(/::h[0-9a-f]{16}$/, ''), bytes: r.shallow_size }));
    console.log(`by crate (${result.breakdown.source}; ${(total / KIB).toFixed(1)} KiB without the names):`);
    for (const { crate, bytes } of result.by_crate.slice(0, 14)) console.log(`   ${(bytes / KIB).toFixed(1).padStart(7)} KiB  ${crate}`);
    console.log('largest functions:');
    for (const { name, bytes } of result.largest_functions.slice(0, 12)) console.log(`   ${(bytes / KIB).toFixed(1).padStart(7)} KiB  ${name.slice(0, 110)}`);
  } finally {
    fs.rmSync(tmp, { recursive: true, force: true });
  }
}

fs.mkdirSync(path.dirname(outPath), { recursive: true });
fs.writeFileSync(outPath, JSON.stringify(result, null, 1));
console.log(`wrote ${path.relative(root, outPath)}`);
