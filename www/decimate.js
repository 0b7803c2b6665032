// A run longer than a chart can show is drawn from a subset of its rows: the rows are cut into
// buckets, and each bucket keeps its first and last row and the rows where any column is
// smallest or largest. Every peak, trough and end point of every column is therefore drawn (a
// chart's quantities are columns or linear maps of one), at a cost that does not grow with
// t_end. Exports (CSV, .sto) and the readouts keep every row. A heavy run's worker makes its
// drawn rows itself (it gets `drawnColumns` as text: no imports), so the page only draws them.

const drawnCache = new WeakMap();

/**
 * The columns to draw of a run's `columns`: null when the run is short enough to draw whole,
 * else each column (of the run's length) at the rows kept, about 4 of each of 2000 buckets.
 */
export function drawnColumns(columns) {
  const DRAWN_ROWS = 8000;
  const BUCKETS = 2000;
  const n = columns.time?.length ?? 0;
  if (n <= DRAWN_ROWS) return null;
  const names = Object.keys(columns).filter((k) => columns[k]?.length === n && typeof columns[k][0] === 'number');
  const keep = new Uint8Array(n);
  for (let b = 0; b < BUCKETS; b += 1) {
    const lo = Math.floor((b * n) / BUCKETS);
    const hi = Math.floor(((b + 1) * n) / BUCKETS);
    keep[lo] = 1;
    keep[hi - 1] = 1;
    for (const name of names) {
      const c = columns[name];
      let min = lo;
      let max = lo;
      for (let i = lo + 1; i < hi; i += 1) {
        const v = c[i];
        if (v < c[min]) min = i;
        else if (v > c[max]) max = i;
      }
      keep[min] = 1;
      keep[max] = 1;
    }
  }
  let count = 0;
  for (let i = 0; i < n; i += 1) count += keep[i];
  const rows = new Int32Array(count);
  for (let i = 0, j = 0; i < n; i += 1) if (keep[i]) rows[j++] = i;
  const out = {};
  for (const [name, c] of Object.entries(columns)) {
    if (c?.length !== n) { out[name] = c; continue; }
    const picked = Array.isArray(c) ? new Array(count) : new c.constructor(count);
    for (let j = 0; j < count; j += 1) picked[j] = c[rows[j]];
    out[name] = picked;
  }
  return out;
}

/** Takes a worker's drawn columns for `run` (so that forDrawing need not make them). */
export function keepDrawn(run, columns) {
  if (columns) drawnCache.set(run.columns, columns);
}

/** The run itself, or a view of it (the same run, fewer rows in `columns`) for the charts. */
export function forDrawing(run) {
  let columns = drawnCache.get(run.columns);
  if (columns === undefined) {
    columns = drawnColumns(run.columns);
    drawnCache.set(run.columns, columns);
  }
  if (!columns) return run;
  const view = Object.create(run);
  view.columns = columns;
  return view;
}
