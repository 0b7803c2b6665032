// Sharing and export: the page URL's hash kept in step with the state (one instance per
// page does this), Copy link, and the downloads — CSV of all cases, results JSON, each case's
// scenario JSON (what `hillsim run` reads) and each case's run as an OpenSim .sto file.

import { h, clear, uniqueId } from './dom.js';
import { encodeHash, CASE_LETTERS } from './state.js';
import { toCSV, scenarioJSON, resultsJSON, download, textBlob, zipBlob } from './export.js';
import { alignRuns } from './charts.js';
import { toSto } from './sto.js';

const HASH_DELAY_MS = 150;
const FIGURE_WIDTHS = [1600, 2400, 3200];

export class Share {
  constructor(app, syncUrl) {
    this.app = app;
    this.syncUrl = syncUrl;
    this.hashTimer = 0;
    this.lastHash = '';
    this.caseCount = 0;
    this.onHashChange = () => {
      if (location.hash !== this.lastHash) app.loadHash(location.hash); // not our own replaceState
    };
  }

  /** The share group's buttons, link box and status line, in `parent`. */
  build(parent) {
    this.status = h('p', { class: 'hs-status', attrs: { role: 'status' } });
    this.linkBox = h('input', { type: 'text', class: 'hs-linkbox', readOnly: true, attrs: { 'aria-label': 'Link to this state' } });
    this.linkBox.hidden = true;
    this.scenarioButtons = h('div', { class: 'hs-btn-row' });
    const button = (text, click) => h('button', { type: 'button', class: 'hs-btn', text, on: { click } });
    // the width of exported figures [px]: print resolution, or larger for a poster
    const widthId = uniqueId('hs-figure-width');
    this.widthSelect = h('select', { id: widthId, class: 'hs-select hs-figure-width' },
      FIGURE_WIDTHS.map((w) => h('option', { value: String(w), text: `${w} px` })));
    parent.append(
      h('div', { class: 'hs-control hs-control-inline' }, h('label', { htmlFor: widthId, class: 'hs-label', text: 'Figure width' }), this.widthSelect),
      h('div', { class: 'hs-btn-row' },
        button('Download all figures', () => this.exportFigures()),
        button('Copy link', () => this.copyLink()),
        button('CSV (all cases)', () => this.exportCSV()),
        button('Results JSON', () => this.exportResults())),
      this.scenarioButtons, this.linkBox, this.status);
  }

  /** One "Scenario X JSON" button per case. */
  setCaseCount(n) {
    if (n === this.caseCount) return;
    this.caseCount = n;
    clear(this.scenarioButtons);
    for (let i = 0; i < n; i += 1) {
      this.scenarioButtons.append(
        h('button', { type: 'button', class: 'hs-btn', text: `Scenario ${CASE_LETTERS[i]} JSON`, on: { click: () => this.exportScenario(i) } }),
        h('button', { type: 'button', class: 'hs-btn', text: `Case ${CASE_LETTERS[i]} .sto`, attrs: { title: 'The run as an OpenSim Storage file, which OpenSim\'s plotter and TimeSeriesTable read' }, on: { click: () => this.exportSto(i) } }));
    }
  }

  listen() {
    if (this.syncUrl) window.addEventListener('hashchange', this.onHashChange);
  }

  scheduleHash() {
    if (!this.syncUrl) return;
    clearTimeout(this.hashTimer);
    this.hashTimer = setTimeout(() => {
      const hash = encodeHash(this.app.state);
      if (hash === location.hash) return;
      this.lastHash = hash;
      history.replaceState(null, '', `${location.pathname}${location.search}${hash}`);
    }, HASH_DELAY_MS);
  }

  shareUrl() {
    const base = location.protocol === 'file:' ? location.href.split('#')[0] : `${location.origin}${location.pathname}${location.search}`;
    return base + encodeHash(this.app.state);
  }

  async copyLink() {
    const url = this.shareUrl();
    try {
      await navigator.clipboard.writeText(url);
      this.status.textContent = 'Link copied to the clipboard.';
      this.linkBox.hidden = true;
    } catch {
      // no clipboard (e.g. file://): show the link to copy by hand
      this.linkBox.value = url;
      this.linkBox.hidden = false;
      this.linkBox.select();
      this.status.textContent = 'Copy the selected link.';
    }
  }

  save(text, type, filename, note = '') {
    download(textBlob(text, type), filename);
    this.status.textContent = `Saved ${filename}${note}.`;
  }

  exportCSV() {
    this.save(toCSV(this.app.runs, alignRuns), 'text/csv', 'hillsim-cases.csv');
  }

  /** The chosen width of exported figures [px]. */
  figureWidth() {
    return Number(this.widthSelect?.value) || FIGURE_WIDTHS[0];
  }

  /** Every chart on screen as a print-resolution PNG, with the cases' CSV, in one ZIP. */
  async exportFigures() {
    const charts = this.app.views.figureCharts().filter((c) => c.u && c.card.isConnected && !c.card.hidden
      && !c.card.classList.contains('hs-card-empty') && !c.card.closest('[hidden], .hs-empty-panel'));
    this.status.textContent = `Drawing ${charts.length} figures…`;
    const files = [];
    for (const c of charts) {
      const blob = await c.toPNG({ width: this.figureWidth() });
      files.push({ name: `hillsim-${c.spec.id}.png`, bytes: new Uint8Array(await blob.arrayBuffer()) });
    }
    files.push({ name: 'hillsim-cases.csv', bytes: new TextEncoder().encode(toCSV(this.app.runs, alignRuns)) });
    download(zipBlob(files), 'hillsim-figures.zip');
    this.status.textContent = `Saved hillsim-figures.zip (${charts.length} figures at print resolution and the cases' CSV).`;
  }

  exportResults() {
    this.save(resultsJSON(this.app.runs, this.app.core.version()), 'application/json', 'hillsim-results.json');
  }

  exportScenario(i) {
    const file = `hillsim-case-${CASE_LETTERS[i]}.json`;
    // what ran: a case too stiff for its fixed step ran with the adaptive integrator
    this.save(scenarioJSON(this.app.runs[i].scenario), 'application/json', file, ` (run it with: hillsim run ${file})`);
  }

  /** The case's run as OpenSim writes results (.sto), as `hillsim run --format sto` writes it. */
  exportSto(i) {
    const file = `hillsim-case-${CASE_LETTERS[i]}.sto`;
    this.stoNames ??= this.app.core.stoNames();
    this.save(toSto(this.app.runs[i], this.stoNames, this.app.state.cases[i].name), 'text/plain', file, " (OpenSim's plotter and TimeSeriesTable read it)");
  }

  destroy() {
    clearTimeout(this.hashTimer);
    window.removeEventListener('hashchange', this.onHashChange);
  }
}
