// Form controls: a slider (<input type=range> + <label> + numeric entry + unit + inline
// error), a select and a checkbox. Controls only report values; the app decides what to do.

import { h, uniqueId } from './dom.js';
import { fmt, inputText } from './format.js';

const STEPS = 1000; // log sliders: integer positions 0..STEPS

/**
 * A slider for one parameter definition (see params.js). `onValue(si)` is called with the
 * new value in SI units on every movement or typed number. Returns an object to update it.
 */
export function createSlider(def, onValue) {
  const id = uniqueId(`hs-${def.id}`);
  const uiMin = def.min;
  const uiMax = def.max;
  const range = h('input', { type: 'range', id, class: 'hs-range' });
  if (def.log) {
    range.min = '0'; range.max = String(STEPS); range.step = '1';
  } else {
    range.min = String(uiMin); range.max = String(uiMax); range.step = String((uiMax - uiMin) / STEPS);
  }
  const unitText = def.unit || '';
  const number = h('input', {
    type: 'number', class: 'hs-number', step: 'any', inputMode: 'decimal',
    attrs: { 'aria-label': `${def.label} ${def.sym}${def.context ? ` (${def.context})` : ''}${unitText ? ` in ${unitText}` : ''}`, 'aria-describedby': `${id}-err` },
  });
  const error = h('div', { class: 'hs-error', id: `${id}-err`, attrs: { role: 'alert' } });
  error.hidden = true;
  const extra = h('div', { class: 'hs-extra' });
  extra.hidden = true;
  const label = h('label', { htmlFor: id, class: 'hs-label' }, def.label, ' ', h('span', { class: 'hs-sym' }, def.sym),
    def.context ? h('span', { class: 'hs-sr', text: ` (${def.context})` }) : null);
  const el = h('div', { class: 'hs-control', dataset: { param: def.id } },
    label,
    h('div', { class: 'hs-control-row' }, range, number, h('span', { class: 'hs-unit' }, unitText || '–')),
    extra, error);

  const toPos = (ui) => (def.log
    ? Math.round((Math.log(ui / uiMin) / Math.log(uiMax / uiMin)) * STEPS)
    : ui);
  // 4 significant digits: values read well and can be retyped on the CLI with --set
  const fromPos = (pos) => Number((def.log ? uiMin * (uiMax / uiMin) ** (pos / STEPS) : pos).toPrecision(4));

  let lastValid = NaN; // UI units

  function show(ui, { skipNumber = false } = {}) {
    const clamped = Math.min(uiMax, Math.max(uiMin, ui));
    range.value = String(def.log ? Math.max(0, Math.min(STEPS, toPos(clamped))) : clamped);
    range.setAttribute('aria-valuetext', `${fmt(ui)}${unitText ? ' ' + unitText : ''}`);
    if (!skipNumber) number.value = inputText(ui);
  }

  range.addEventListener('input', () => {
    const ui = fromPos(Number(range.value));
    show(ui);
    onValue(def.fromUi(ui));
  });
  number.addEventListener('input', () => {
    const ui = number.valueAsNumber;
    if (!Number.isFinite(ui)) return; // half-typed ("-", "1e"): wait for more
    show(ui, { skipNumber: true });
    onValue(def.fromUi(ui));
  });
  number.addEventListener('change', () => {
    // leaving the box with nothing usable in it restores the last valid value
    if (!Number.isFinite(number.valueAsNumber) && Number.isFinite(lastValid)) show(lastValid);
  });

  return {
    el,
    def,
    /** Show a valid value (SI) and clear any error. */
    set(si, { keepNumber = false } = {}) {
      lastValid = def.toUi(si);
      show(lastValid, { skipNumber: keepNumber && document.activeElement === number });
      this.setError(null);
    },
    setError(message) {
      error.textContent = message || '';
      error.hidden = !message;
      el.classList.toggle('hs-invalid', Boolean(message));
      number.setAttribute('aria-invalid', message ? 'true' : 'false');
    },
    setExtra(text) {
      extra.textContent = text || '';
      extra.hidden = !text;
    },
    setVisible(visible) { el.hidden = !visible; },
    setDisabled(disabled) { range.disabled = disabled; number.disabled = disabled; },
    range,
    number,
  };
}

/** A labelled <select>; `options` are [{value, label}]. */
export function createSelect(labelText, options, onChange, { className = '' } = {}) {
  const id = uniqueId('hs-select');
  const select = h('select', { id, class: 'hs-select' }, options.map((o) => h('option', { value: o.value, text: o.label })));
  select.addEventListener('change', () => onChange(select.value));
  const error = h('div', { class: 'hs-error', attrs: { role: 'alert' } });
  error.hidden = true;
  const el = h('div', { class: `hs-control hs-control-select ${className}` }, h('label', { htmlFor: id, class: 'hs-label', text: labelText }), select, error);
  return {
    el,
    select,
    set(value) { select.value = value; },
    setError(message) { error.textContent = message || ''; error.hidden = !message; },
    setVisible(visible) { el.hidden = !visible; },
  };
}

/** A labelled checkbox. */
export function createCheckbox(labelText, onChange) {
  const id = uniqueId('hs-check');
  const input = h('input', { type: 'checkbox', id, class: 'hs-checkbox' });
  input.addEventListener('change', () => onChange(input.checked));
  const el = h('div', { class: 'hs-control hs-control-check' }, input, h('label', { htmlFor: id, class: 'hs-label', text: labelText }));
  return { el, input, set(checked) { input.checked = checked; }, setVisible(v) { el.hidden = !v; } };
}
