// Form controls: a slider (<input type=range> + <label> + numeric entry + unit + inline
// error and hint), a select and a checkbox. Controls only report values; the app decides what to do.

import { h, uniqueId } from './dom.js';
import { inputText, parseNumberText, looksUnfinished } from './format.js';
import { fieldName, uiValueText } from './messages.js';
import { LOCKED_NOTE } from './classroom.js';

const STEPS = 1000; // linear sliders: positions 0..STEPS
// log sliders: one step (an arrow key) changes the value by about 1.5 %
const LOG_STEP = Math.log(1.015);
const TYPING_PAUSE_MS = 400; // typed text is run after this pause, so "1e400" is not run as 1, 1e4, …

/**
 * A slider for one parameter definition (see params.js). The slider is live: `onValue(si)`
 * is called with the new value in SI units on every movement. Typed text is committed on
 * Enter, on leaving the box, or after a pause in typing; text that is not a finite number
 * goes to `onBadText(problem, text)` instead and stays in the box, and Escape (or clearing
 * the box) restores the value in use and calls `onRevert()`. Returns an object to update it.
 */
export function createSlider(def, onValue, { onBadText = () => {}, onRevert = () => {} } = {}) {
  const id = uniqueId(`hs-${def.id}`);
  const uiMin = def.min;
  const uiMax = def.max;
  const range = h('input', { type: 'range', id, class: 'hs-range' });
  const steps = def.log ? Math.max(1, Math.round(Math.log(uiMax / uiMin) / LOG_STEP)) : STEPS;
  if (def.log) {
    range.min = '0'; range.max = String(steps); range.step = '1';
  } else {
    range.min = String(uiMin); range.max = String(uiMax); range.step = String((uiMax - uiMin) / STEPS);
  }
  const unitText = def.unit || '';
  // type=text: a number box would hide what was typed ("abc" reads as "", "1,5" as 15)
  const number = h('input', {
    type: 'text', class: 'hs-number', inputMode: 'decimal', autocomplete: 'off', spellcheck: false,
    attrs: { 'aria-label': `${fieldName(def)}${unitText ? ` in ${unitText}` : ''}`, 'aria-describedby': `${id}-err` },
  });
  const errorText = h('span', { class: 'hs-error-text' });
  const inUseText = h('span', { class: 'hs-in-use' });
  const error = h('div', { class: 'hs-error', id: `${id}-err`, attrs: { role: 'alert' } }, errorText, inUseText);
  error.hidden = true;
  const hint = h('div', { class: 'hs-hint', attrs: { role: 'status' } });
  hint.hidden = true;
  const extra = h('div', { class: 'hs-extra' });
  extra.hidden = true;
  const label = h('label', { htmlFor: id, class: 'hs-label' }, def.label, ' ', h('span', { class: 'hs-sym' }, def.sym),
    def.context ? h('span', { class: 'hs-sr', text: ` (${def.context})` }) : null);
  const lockNote = h('div', { class: 'hs-lock-note', text: LOCKED_NOTE });
  lockNote.hidden = true;
  let locked = false;
  const el = h('div', { class: 'hs-control', dataset: { param: def.id } },
    label,
    h('div', { class: 'hs-control-row' }, range, number, h('span', { class: 'hs-unit' }, unitText || '–')),
    extra, lockNote, hint, error);

  const toPos = (ui) => (def.log
    ? Math.round((Math.log(ui / uiMin) / Math.log(uiMax / uiMin)) * steps)
    : ui);
  // 4 significant digits: values read well and can be retyped on the CLI with --set
  const fromPos = (pos) => Number((def.log ? uiMin * (uiMax / uiMin) ** (pos / steps) : pos).toPrecision(4));
  const withUnit = (ui) => uiValueText(def, ui);

  let lastValid = NaN; // the value in use, UI units
  let committedText = ''; // the box's text when last shown or committed: unchanged text is not re-run
  let pauseTimer = 0;

  function show(ui, { skipNumber = false } = {}) {
    const clamped = Math.min(uiMax, Math.max(uiMin, ui));
    range.value = String(def.log ? Math.max(0, Math.min(steps, toPos(clamped))) : clamped);
    range.setAttribute('aria-valuetext', withUnit(ui));
    if (!skipNumber) {
      number.value = inputText(ui);
      committedText = number.value;
    }
  }

  function setHint(text) {
    hint.textContent = text || '';
    hint.hidden = !text;
  }

  function commit() {
    clearTimeout(pauseTimer);
    // a typing pause that ends after the control was rebuilt away (a new case list, a link)
    // must not write into whatever case now has its index
    if (!number.isConnected) return;
    const text = number.value;
    if (text === committedText) return;
    committedText = text;
    const parsed = parseNumberText(text);
    if (parsed.empty) {
      revert();
      setHint(`The box was left empty: back to ${withUnit(lastValid)}, the value in use.`);
    } else if (parsed.problem) {
      onBadText(parsed.problem, text);
    } else {
      // a decimal comma is shown as the number now in use, and said so
      show(parsed.value, { skipNumber: !parsed.note });
      setHint(parsed.note ? `${parsed.note}.` : null);
      onValue(def.fromUi(parsed.value));
    }
  }

  function revert() {
    clearTimeout(pauseTimer);
    if (Number.isFinite(lastValid)) show(lastValid);
    api.setError(null);
    onRevert();
  }

  range.addEventListener('input', () => {
    clearTimeout(pauseTimer);
    setHint(null);
    const ui = fromPos(Number(range.value));
    show(ui);
    onValue(def.fromUi(ui));
  });
  number.addEventListener('input', () => {
    clearTimeout(pauseTimer);
    setHint(null);
    // half-typed text ("-", "1e") waits for more typing, Enter or leaving the box
    if (!looksUnfinished(number.value)) pauseTimer = setTimeout(commit, TYPING_PAUSE_MS);
  });
  number.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') commit();
    else if (e.key === 'Escape') revert();
  });
  number.addEventListener('blur', commit);

  const api = {
    el,
    def,
    /** Show the value in use (SI); the box keeps its text while the user is typing in it. */
    set(si, { keepNumber = false } = {}) {
      lastValid = def.toUi(si);
      show(lastValid, { skipNumber: keepNumber && document.activeElement === number });
      this.setError(null);
    },
    /** Show (or clear, with null) a message about the box's text; it says which value is still in use. */
    setError(message) {
      errorText.textContent = message && !/[.!?]$/.test(message) ? `${message}.` : message || '';
      inUseText.textContent = message && Number.isFinite(lastValid) ? ` Still using ${withUnit(lastValid)}; Esc or clearing the box restores it.` : '';
      error.hidden = !message;
      if (message) setHint(null);
      el.classList.toggle('hs-invalid', Boolean(message));
      number.setAttribute('aria-invalid', message ? 'true' : 'false');
    },
    /** A short note under the control (e.g. why its value changed); cleared by the next edit. */
    setHint,
    setExtra(text) {
      extra.textContent = text || '';
      extra.hidden = !text;
    },
    setVisible(visible) { el.hidden = !visible; },
    setDisabled(disabled) { range.disabled = disabled || locked; number.disabled = disabled || locked; },
    /** Shown but not editable (an instructor's lock). */
    setLocked(on) {
      locked = on;
      this.setDisabled(on);
      el.classList.toggle('hs-locked', on);
      lockNote.hidden = !on;
    },
    range,
    number,
  };
  return api;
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
    setLocked(on) { select.disabled = on; el.classList.toggle('hs-locked', on); select.title = on ? LOCKED_NOTE : ''; },
  };
}

/** A labelled checkbox. */
export function createCheckbox(labelText, onChange) {
  const id = uniqueId('hs-check');
  const input = h('input', { type: 'checkbox', id, class: 'hs-checkbox' });
  input.addEventListener('change', () => onChange(input.checked));
  const el = h('div', { class: 'hs-control hs-control-check' }, input, h('label', { htmlFor: id, class: 'hs-label', text: labelText }));
  return {
    el, input, set(checked) { input.checked = checked; }, setVisible(v) { el.hidden = !v; },
    setLocked(on) { input.disabled = on; el.classList.toggle('hs-locked', on); input.title = on ? LOCKED_NOTE : ''; },
  };
}
