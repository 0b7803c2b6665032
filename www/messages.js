// Messages about one control's value, in the control's own words and units. The core's
// errors are typed: `.field` (dotted path), `.value` (as the message shows it), `.unit`,
// `.allowed`, and its schema gives every field's numeric range. A control shown in other
// units than the core's (degrees for radians) gets its message composed from those parts,
// converted; typed text that is not a number gets the range the schema gives for its field.
// Nothing here reads the text of a core message.

import { fmt, fmtUnit, numberText } from './format.js';
import { inRange } from './schema.js';

/** "Tendon stiffness K_SE (case A)": the control's name as the page shows it. */
export function fieldName(def) {
  return `${def.label} ${def.sym}${def.context ? ` (${def.context})` : ''}`;
}

/** A value in the control's units: "500 N/m", "84.26°", "0.5". */
export function uiValueText(def, ui) {
  return def.unit === '°' ? `${fmt(ui)}°` : fmtUnit(ui, def.unit);
}

/** A schema field's range as text, in the control's units: "(0, 1e9] N/m", "[0°, 84.26°)". */
function rangeText(def, field) {
  const r = field.range;
  const [open, close] = [r.min_inclusive ? '[' : '(', r.max_inclusive ? ']' : ')'];
  if (def.converts) return `${open}${uiValueText(def, def.toUi(r.min))}, ${uiValueText(def, def.toUi(r.max))}${close}`;
  return `${open}${numberText(r.min)}, ${numberText(r.max)}${close}${field.unit ? ` ${field.unit}` : ''}`;
}

/**
 * What to show next to control `def` for the core's `error`; `field` is the schema's entry for
 * the control's field in the scenario that failed. A value of a converted control outside its
 * range is told in the control's units; every other error is the core's message.
 */
export function messageForControl(def, error, field) {
  if (!field || error.field !== field.path) return error.message;
  // the core names the field by its path ("system.mass = -5 kg …"): the page by its label
  const named = typeof error.message === 'string' && error.message.startsWith(`${error.field} `)
    ? `${fieldName(def)}${error.message.slice(error.field.length)}` : error.message;
  if (!def.converts || !field.range) return named;
  const value = Number(error.value);
  if (inRange(field.range, value)) return named; // refused for another reason than its range
  return `${fieldName(def)} = ${uiValueText(def, def.toUi(value))} is not allowed: must be in ${rangeText(def, field)}`;
}

/**
 * The range the core allows for `def` as text, from its schema `field`. Null when the schema
 * gives no range for it, or the control's value is derived from two fields (its range is not the field's).
 */
export function allowedRange(def, field) {
  return !def.derived && field?.range ? rangeText(def, field) : null;
}

/** The message for typed text that is not a finite number ("…: "abc" is not a number. Allowed: …"). */
export function badTextMessage(def, text, problem, range) {
  const allowed = range ? `Allowed: ${range}.` : `The slider covers ${uiValueText(def, def.min)} to ${uiValueText(def, def.max)}.`;
  return `${fieldName(def)}: "${text.trim()}" ${problem}. ${allowed}`;
}
