// Downloads made in the browser (Blob + <a download>): CSV of all cases, each case's
// scenario JSON (exactly what `hillsim run` accepts), results JSON and chart PNGs.

import { h } from './dom.js';

// CSV layout (documented choice): "wide", one header line and one row per time, so Excel,
// Matlab's readtable and pandas' read_csv read it without edits. Columns: `time` [s], then per
// case X its parameters (`X_model`, `X_k_se` [N/m], `X_tendon_strain` (Millard), `X_tau` [s],
// `X_mass` [kg], `X_integrator`, `X_dt` [s]), the same on every row, and its quantities
// (`X_` + the column names `hillsim run --format csv` writes: SI unless they start with
// norm_). Cases that stop earlier, or run on another time grid, leave empty cells. Numbers are
// JS's shortest round-trip form, so they parse back to the same doubles the core produced.

/** The case parameters written beside each case's columns: [suffix, value of the run]. */
const CASE_PARAMETERS = [
  ['model', (r) => r.scenario.model.type],
  ['k_se', (r) => (Number.isFinite(r.stiffness) ? r.stiffness : '')],
  ['tendon_strain', (r) => r.scenario.model.tendon_strain_at_one_norm_force ?? ''],
  ['tau', (r) => r.scenario.model.tau ?? r.scenario.model.tau_act ?? ''],
  ['mass', (r) => r.scenario.system.mass ?? r.scenario.system.load_mass ?? ''],
  ['integrator', (r) => r.scenario.integrator.method],
  ['dt', (r) => r.scenario.integrator.dt ?? ''],
];

/** A CSV cell: numbers as they are, text quoted when it needs to be. */
function cell(v) {
  if (v == null || v === '') return '';
  if (typeof v === 'number') return Number.isFinite(v) ? String(v) : '';
  const t = String(v);
  return /[",\n]/.test(t) ? `"${t.replace(/"/g, '""')}"` : t;
}

export function toCSV(runs, align) {
  const { x, column } = align(runs);
  const header = ['time'];
  const cols = [];
  runs.forEach((r, ri) => {
    const id = r.ghost ? `${r.letter}_pinned` : r.letter;
    for (const [name, get] of CASE_PARAMETERS) {
      header.push(`${id}_${name}`);
      cols.push({ constant: get(r) });
    }
    for (const n of r.result.names) {
      if (n === 'time') continue;
      header.push(`${id}_${n}`);
      cols.push({ values: column(ri, r.columns[n]) });
    }
  });
  const lines = [header.join(',')];
  for (let i = 0; i < x.length; i += 1) {
    const cells = [String(x[i])];
    for (const c of cols) cells.push(c.values ? cell(c.values[i]) : cell(c.constant));
    lines.push(cells.join(','));
  }
  return lines.join('\r\n') + '\r\n';
}

// ---- a ZIP of several files (stored, not compressed: PNGs are compressed already) -------------

const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n += 1) {
    let c = n;
    for (let k = 0; k < 8; k += 1) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();

function crc32(bytes) {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i += 1) c = CRC_TABLE[(c ^ bytes[i]) & 255] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

/** A ZIP archive (a Blob) of `files` [{ name, bytes: Uint8Array }], every one stored. */
export function zipBlob(files) {
  const enc = new TextEncoder();
  const parts = [];
  const central = [];
  let offset = 0;
  const now = new Date();
  const time = (now.getHours() << 11) | (now.getMinutes() << 5) | (now.getSeconds() >> 1);
  const date = ((now.getFullYear() - 1980) << 9) | ((now.getMonth() + 1) << 5) | now.getDate();
  for (const f of files) {
    const name = enc.encode(f.name);
    const crc = crc32(f.bytes);
    const head = new DataView(new ArrayBuffer(30));
    [[0, 0x04034b50, 4], [4, 20, 2], [6, 0x0800, 2], [8, 0, 2], [10, time, 2], [12, date, 2], [14, crc, 4],
      [18, f.bytes.length, 4], [22, f.bytes.length, 4], [26, name.length, 2], [28, 0, 2]]
      .forEach(([at, v, n]) => (n === 4 ? head.setUint32(at, v, true) : head.setUint16(at, v, true)));
    const dir = new DataView(new ArrayBuffer(46));
    [[0, 0x02014b50, 4], [4, 20, 2], [6, 20, 2], [8, 0x0800, 2], [10, 0, 2], [12, time, 2], [14, date, 2], [16, crc, 4],
      [20, f.bytes.length, 4], [24, f.bytes.length, 4], [28, name.length, 2], [30, 0, 2], [32, 0, 2], [34, 0, 2],
      [36, 0, 2], [38, 0, 4], [42, offset, 4]]
      .forEach(([at, v, n]) => (n === 4 ? dir.setUint32(at, v, true) : dir.setUint16(at, v, true)));
    parts.push(head, name, f.bytes);
    central.push(dir, name);
    offset += 30 + name.length + f.bytes.length;
  }
  const size = central.reduce((n, p) => n + p.byteLength, 0);
  const end = new DataView(new ArrayBuffer(22));
  [[0, 0x06054b50, 4], [4, 0, 2], [6, 0, 2], [8, files.length, 2], [10, files.length, 2], [12, size, 4], [16, offset, 4], [20, 0, 2]]
    .forEach(([at, v, n]) => (n === 4 ? end.setUint32(at, v, true) : end.setUint16(at, v, true)));
  return new Blob([...parts, ...central, end], { type: 'application/zip' });
}

/** The scenario exactly as the core completed it: `hillsim run FILE` reads it unchanged. */
export function scenarioJSON(scenario) {
  return JSON.stringify(scenario, null, 2) + '\n';
}

/** All cases with scenario, summary, units and columns (like `hillsim run --format json`, per case). */
export function resultsJSON(runs, version) {
  return JSON.stringify({
    hillsim: version,
    cases: runs.map((r) => ({
      case: r.letter,
      scenario: r.scenario,
      summary: r.summary,
      units: r.result.units,
      columns: Object.fromEntries(r.result.names.map((n) => [n, Array.from(r.columns[n])])),
    })),
  }) + '\n';
}

export function download(blob, filename) {
  const url = URL.createObjectURL(blob);
  const a = h('a', { href: url, download: filename });
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

export const textBlob = (text, type) => new Blob([text], { type });
