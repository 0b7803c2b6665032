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

/** A value for a number box: plain JS number text, no thin spaces or minus signs. */
export function inputText(x) {
  if (!Number.isFinite(x)) return '';
  return String(Number(x.toPrecision(6)));
}

// what a number box accepts: an optional sign, digits with at most one decimal point, an exponent
const NUMBER_TEXT = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;

/**
 * Read what a user typed into a number box. Returns { value } (with a `note` when the text
 * was read in a way worth telling: a decimal comma), { empty: true } for blank text, or
 * { problem } saying why the text is not a finite number (to follow the quoted text).
 */
export function parseNumberText(raw) {
  let text = raw.trim().replace(/^\u2212/, '-'); // the page's own readouts use U+2212 for minus
  if (!text) return { empty: true };
  const comma = text.includes(',');
  if (comma) {
    // phone keypads in many locales only offer a comma: one comma and no point is a decimal comma
    if (/,.*,/.test(text) || text.includes('.')) return { problem: 'is not a number: use one decimal point (or one decimal comma) and no thousands separators' };
    text = text.replace(',', '.');
  }
  if (!NUMBER_TEXT.test(text)) return { problem: 'is not a number' };
  const value = Number(text);
  if (!Number.isFinite(value)) return { problem: 'is too large to be a finite number' };
  if (value === 0 && /[1-9]/.test(text.split(/e/i)[0])) return { problem: 'is too small: it rounds to 0' };
  return { value, note: comma ? `"${raw.trim()}" was read as ${value} (the comma taken as the decimal point)` : null };
}

/** Text that may still become a number with more typing ("-", "1e", "2e-", "1." or "1,"). */
export function looksUnfinished(raw) {
  return /^\s*[+\-\u2212]?\.?\s*$|e[+-]?\s*$|[.,]\s*$/i.test(raw);
}

/**
 * A number as the core's messages write it (src/schema.rs format_number): plain for
 * 1e-4 ≤ |x| < 1e6, else exponent form without a plus sign: 0.001, 1e9, 2.75e-7.
 */
export function numberText(x) {
  if (x !== 0 && Number.isFinite(x) && (Math.abs(x) >= 1e6 || Math.abs(x) < 1e-4)) return x.toExponential().replace('e+', 'e');
  return String(x);
}
