// Tiny DOM builder. Everything is created with createElement/textContent so that no
// user-controlled string (URL hash, file names, error text) is ever parsed as HTML.

/**
 * h('div', {class: 'hs-x', attrs: {role: 'group'}, on: {click: fn}}, 'text', childNode, [more])
 * props.text sets textContent; props.style is an object applied through the CSSOM (CSP-safe).
 */
export function h(tag, props = {}, ...children) {
  const el = document.createElement(tag);
  for (const [key, value] of Object.entries(props)) {
    if (value == null || value === false) continue;
    if (key === 'class') el.className = value;
    else if (key === 'text') el.textContent = value;
    else if (key === 'on') for (const [type, fn] of Object.entries(value)) el.addEventListener(type, fn);
    else if (key === 'attrs') for (const [name, v] of Object.entries(value)) { if (v != null && v !== false) el.setAttribute(name, v === true ? '' : String(v)); }
    else if (key === 'style') Object.assign(el.style, value);
    else if (key === 'dataset') Object.assign(el.dataset, value);
    else el[key] = value; // DOM properties: type, value, checked, min, max, step, id, htmlFor, ...
  }
  append(el, children);
  return el;
}

export function append(el, children) {
  for (const child of children.flat(Infinity)) {
    if (child == null || child === false) continue;
    el.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return el;
}

/** Remove all children (cheaper and safer than innerHTML = ''). */
export function clear(el) {
  while (el.firstChild) el.removeChild(el.firstChild);
  return el;
}

let uid = 0;
/** A page-unique id, so two mounted instances never share element ids. */
export function uniqueId(prefix) {
  uid += 1;
  return `${prefix}-${uid}`;
}

/** A titled section of the page (data-panel=`panel`: what an instructor hides it by); returns its body. */
export function section(parent, title, className = '', panel = null) {
  const body = h('div', { class: 'hs-section-body' });
  parent.append(h('section', { class: `hs-section ${className}`, dataset: panel ? { panel } : null },
    h('h2', { class: 'hs-h2', text: title }), body));
  return body;
}

/** A titled group that folds (<details>), open unless `open` is false, in a section data-panel=`panel`; returns its body. */
export function foldGroup(parent, title, className, open = true, panel = null) {
  const body = h('div', { class: 'hs-section-body' });
  const details = h('details', { class: 'hs-fold', open },
    h('summary', { class: 'hs-summary' }, h('h2', { class: 'hs-h2', text: title })), body);
  parent.append(h('section', { class: `hs-section ${className}`, dataset: panel ? { panel } : null, attrs: { 'aria-label': title } }, details));
  return body;
}
