// Scenario objects as plain data: a deep copy, and reading or writing a field by the dotted
// path the core names it with ('model.k_se', 'model.excitation.t_on').

export const clone = (x) => (typeof structuredClone === 'function' ? structuredClone(x) : JSON.parse(JSON.stringify(x)));

/** The value at `path` in `obj`, or undefined. */
export function getPath(obj, path) {
  let v = obj;
  for (const key of path.split('.')) {
    if (v == null || typeof v !== 'object') return undefined;
    v = v[key];
  }
  return v;
}

/** Set the value at `path` in `obj` (the objects on the way must exist). */
export function setPath(obj, path, value) {
  const keys = path.split('.');
  const last = keys.pop();
  let o = obj;
  for (const key of keys) o = o[key];
  o[last] = value;
}
