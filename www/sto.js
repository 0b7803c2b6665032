// A run as an OpenSim Storage file (.sto, version 1), the same file `hillsim run --format sto`
// writes (src/sto.rs): a header with the row and column counts, `inDegrees=no` and each column's
// unit, then tab-separated rows. Columns OpenSim's Muscle has an output for take that output's
// name and sign (the core's stoNames(): fiber_length, fiber_velocity lengthening positive, …).
// Numbers are JS's shortest round-trip form: OpenSim reads back the doubles the core produced.

/** `run`: the page's run of a case (result names, units, rows; columns); `names`: core.stoNames(). */
export function toSto(run, names, title) {
  const byName = new Map(names.trim().split('\n').map((line) => {
    const [ours, theirs] = line.split(' ');
    return [ours, theirs.startsWith('-') ? { name: theirs.slice(1), factor: -1 } : { name: theirs, factor: 1 }];
  }));
  const { names: columns, units, rows } = run.result;
  const out = columns.map((n) => byName.get(n) ?? { name: n, factor: 1 });
  // the first line names the run; OpenSim would read one with '=' as a header entry
  const first = [...(title ?? '')].filter((c) => c >= ' ' && c !== '\x7f').join('').trim();
  const lines = [first && !first.includes('=') && first !== 'endheader' ? first : 'hillsim',
    'version=1', `nRows=${rows}`, `nColumns=${columns.length}`, 'inDegrees=no',
    ...columns.map((n, j) => `units.${out[j].name}=${units[n]}`), 'endheader', out.map((c) => c.name).join('\t')];
  const data = columns.map((n) => run.columns[n]);
  for (let i = 0; i < rows; i += 1) lines.push(data.map((col, j) => String(out[j].factor * col[i])).join('\t'));
  return lines.join('\n') + '\n';
}
