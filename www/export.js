// Downloads made in the browser (Blob + <a download>): CSV of all cases, each case's
// scenario JSON (exactly what `hillsim run` accepts), results JSON and chart PNGs.

import { h } from './dom.js';

// CSV layout (documented choice): the first line is the header, `case` followed by the
// column names exactly as `hillsim run --format csv` writes them; the second line starts
// with `#` and gives each column's unit (SI unless the name starts with norm_); then one
// row per sample with the case letter first. Numbers are JS's shortest round-trip form,
// so they parse back to the same doubles the core produced.
export function toCSV(runs) {
  const names = [];
  for (const r of runs) for (const n of r.result.names) if (!names.includes(n)) names.push(n);
  const units = {};
  for (const r of runs) Object.assign(units, r.result.units);
  const lines = [['case', ...names].join(','), ['# unit', ...names.map((n) => units[n])].join(',')];
  for (const r of runs) {
    const cols = names.map((n) => r.columns[n]);
    for (let i = 0; i < r.result.rows; i += 1) {
      const cells = [r.letter];
      for (const c of cols) cells.push(c ? String(c[i]) : '');
      lines.push(cells.join(','));
    }
  }
  return lines.join('\n') + '\n';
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
