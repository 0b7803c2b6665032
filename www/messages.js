// Messages about one control's value, in the control's own words and units. The core
// names scenario fields in SI ("model.pennation_angle_at_optimal = -0.0873 rad is not
// allowed: must be a finite number in [0, 1.47) rad"); a control shown in other units
// (degrees) gets the same message converted, and typed text that is not a number gets
// the range the core allows, read from the core itself.

import { fmt, fmtUnit } from './format.js';

// the core's wording for a field out of range (src/error.rs, InvalidField)
const OUT_OF_RANGE = /^(\S+) = (\S+)(?: (.+?))? is not allowed: must be (?:a finite number )?in ([[(])([^,\s]+), ([^\])\s]+)([\])])(?: (.+))?$/;

/** "Tendon stiffness K_SE (case A)": the control's name as the page shows it. */
export function fieldName(def) {
  return `${def.label} ${def.sym}${def.context ? ` (${def.context})` : ''}`;
}

/** A value in the control's units: "500 N/m", "84.26°", "0.5". */
export function uiValueText(def, ui) {
  return def.unit === '°' ? `${fmt(ui)}°` : fmtUnit(ui, def.unit);
}

function parseOutOfRange(message) {
  const m = OUT_OF_RANGE.exec(message);
  if (!m) return null;
  const [, field, value, unit, open, lo, hi, close] = m;
  return { field, value: Number(value), unit: unit ?? '', open, lo: Number(lo), hi: Number(hi), close, loText: lo, hiText: hi };
}

/** True when the core speaks of this control's field in another unit than the page shows. */
const converts = (def, parsed) => Boolean(def.coreUnit) && parsed.unit === def.coreUnit;

function rangeText(def, r) {
  if (!converts(def, r)) return `${r.open}${r.loText}, ${r.hiText}${r.close}${r.unit ? ` ${r.unit}` : ''}`;
  return `${r.open}${uiValueText(def, def.toUi(r.lo))}, ${uiValueText(def, def.toUi(r.hi))}${r.close}`;
}

/** The core's error for a value of `def`, in the control's units when they differ from the core's. */
export function messageForControl(def, message) {
  const r = parseOutOfRange(message);
  if (!r || !converts(def, r)) return message;
  return `${fieldName(def)} = ${uiValueText(def, def.toUi(r.value))} is not allowed: must be in ${rangeText(def, r)}`;
}

/**
 * The range the core allows for `def`, as text ("(0, 1e9] N/m"), found by asking the core to
 * validate `scenario` with the field set to NaN. Null when the core's answer does not name a
 * plain range for this control (e.g. a value derived from two fields).
 */
export function allowedRange(core, def, scenario) {
  if (def.derived) return null;
  def.set(scenario, NaN);
  try {
    core.validateScenario(scenario);
  } catch (e) {
    const r = parseOutOfRange(e.message);
    if (r) return rangeText(def, r);
  }
  return null;
}

/** The message for typed text that is not a finite number ("…: "abc" is not a number. Allowed: …"). */
export function badTextMessage(def, text, problem, range) {
  const allowed = range ? `Allowed: ${range}.` : `The slider covers ${uiValueText(def, def.min)} to ${uiValueText(def, def.max)}.`;
  return `${fieldName(def)}: "${text.trim()}" ${problem}. ${allowed}`;
}
