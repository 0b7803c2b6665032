// Number formatting for readouts. Values are shown to 4 significant digits, which is what
// the e2e test compares against the CLI.

const SUPERSCRIPT = { '-': '⁻', 0: '⁰', 1: '¹', 2: '²', 3: '³', 4: '⁴', 5: '⁵', 6: '⁶', 7: '⁷', 8: '⁸', 9: '⁹' };

/** 4 significant digits, plain notation for 1e-3 ≤ |x| < 1e6, a·10ⁿ otherwise. */
export function fmt(x, digits = 4) {
  if (x == null || Number.isNaN(x)) return '—';
  if (!Number.isFinite(x)) return x > 0 ? '∞' : '−∞';
  if (x === 0) return '0';
  const ax = Math.abs(x);
  if (ax >= 1e-3 && ax < 1e6) {
    // toPrecision may switch to exponent form for ≥ 1e4 with few digits; Number() undoes that
    const s = Number(x.toPrecision(digits)).toString();
    return s.replace('-', '−');
  }
  const [mant, exp] = x.toExponential(digits - 1).split('e');
  const e = String(Number(exp)).split('').map((c) => SUPERSCRIPT[c]).join('');
  return `${Number(mant)}·10${e}`.replace(/^-/, '−');
}

/** A value and its unit, e.g. "12.07 N"; units '-' or '' are dropped. */
export function fmtUnit(x, unit, digits = 4) {
  const text = fmt(x, digits);
  return unit && unit !== '-' && text !== '—' ? `${text} ${unit}` : text;
}

/** A value for an <input type=number>: plain JS number text, no thin spaces or minus signs. */
export function inputText(x) {
  if (!Number.isFinite(x)) return '';
  return String(Number(x.toPrecision(6)));
}
