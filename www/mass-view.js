// The animation: each case's musculotendon drawn to one common scale — the contractile
// element as a striated (sarcomere-like) block, the tendon as a spring with a fixed number
// of coils (so stretch spreads them) — and the load: a hanging mass, a mass on a track
// pulled sideways, or a second wall. Drawing allocates nothing per frame except readout text.
// CanvasView is what it shares with the joint's view (hinge-view.js): the canvas, its size, the
// scale bar.

import { fade, INK } from './charts.js';
import { fmt } from './format.js';

const STRIPES = 9; // Z-lines in the contractile element
const COILS = 10; // tendon spring coils
const LABEL_H = 14; // a horizontal lane's label line [css px]
const BOX = 30; // mass box size [css px]
const MARGIN = 26;

/** Index and fraction of time `t` in a sorted `times` column (clamped to its ends). */
export function locate(times, t) {
  const n = times.length;
  if (t <= times[0]) return [0, 0];
  if (t >= times[n - 1]) return [n - 1, 0];
  let lo = 0;
  let hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid; else hi = mid;
  }
  return [lo, (t - times[lo]) / (times[hi] - times[lo])];
}

/** Column `c` at row `i` plus fraction `f` towards the next row (from locate). */
export const lerp = (c, i, f) => (f > 0 ? c[i] + (c[i + 1] - c[i]) * f : c[i]);

/**
 * A view drawn on the animation canvas, at the canvas's CSS size and the device's pixel ratio.
 * The mass view and the joint's view (hinge-view.js) share one canvas: only the active one
 * sizes it and draws. Subclasses give draw(t) and setRuns(runs).
 */
export class CanvasView {
  constructor(canvas, readout) {
    this.canvas = canvas;
    this.readout = readout;
    this.ctx = canvas.getContext('2d');
    this.runs = [];
    this.cssWidth = 0;
    this.cssHeight = 0;
    this.lastT = 0;
    this.active = true;
    this.observer = new ResizeObserver(() => this.resize());
    this.observer.observe(canvas);
  }

  /** Draw (true) or leave the shared canvas alone (false); a view made active fits the canvas again. */
  setActive(active) {
    this.active = active;
    if (active) this.resize();
  }

  resize() {
    if (!this.active) return;
    const w = Math.floor(this.canvas.clientWidth);
    const h = Math.floor(this.canvas.clientHeight);
    if (!w || !h) return;
    const dpr = window.devicePixelRatio || 1;
    this.cssWidth = w;
    this.cssHeight = h;
    this.canvas.width = Math.round(w * dpr);
    this.canvas.height = Math.round(h * dpr);
    this.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    this.draw(this.lastT);
  }

  /** A scale bar of a round length, 40–120 px long, ending at (`right`, `y`) (the bottom right); `scale` in px per m. */
  drawScaleBar(scale, right = this.cssWidth - 12, y = this.cssHeight - 10) {
    const { ctx } = this;
    let len = 0.01;
    for (const l of [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5]) if (l * scale <= 120) len = l;
    const px = len * scale;
    const x = right - px;
    ctx.strokeStyle = INK; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(right, y); ctx.moveTo(x, y - 4); ctx.lineTo(x, y + 1); ctx.moveTo(right, y - 4); ctx.lineTo(right, y + 1); ctx.stroke();
    ctx.fillStyle = INK; ctx.font = '11px system-ui, sans-serif'; ctx.textAlign = 'right';
    ctx.fillText(len >= 1 ? `${len} m` : `${Math.round(len * 100)} cm`, x - 6, y + 3);
    ctx.textAlign = 'left';
  }

  destroy() {
    this.observer.disconnect();
  }
}

export class MassView extends CanvasView {
  /** `runs`: [{letter, color, scenario, columns, summary, stiffnessText, hasMass}] (pins excluded). */
  setRuns(runs) {
    this.runs = runs;
    // a load that gravity acts on hangs from the ceiling; any other lies on a track
    this.vertical = runs.length > 0 && 'gravity' in runs[0].scenario.system;
    let maxLength = 0;
    for (const r of runs) {
      const c = r.columns.musculotendon_length;
      for (let i = 0; i < c.length; i += 1) if (c[i] > maxLength) maxLength = c[i];
    }
    this.maxLength = maxLength || 1;
    this.draw(this.lastT);
  }

  draw(t) {
    this.lastT = t;
    const { ctx, cssWidth: W, cssHeight: H } = this;
    if (!W || !this.active) return;
    ctx.clearRect(0, 0, W, H);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, W, H);
    const n = this.runs.length;
    if (!n) return;
    const { hasMass } = this.runs[0];
    // one scale for every lane and every instant, so lengths compare honestly
    const span = (this.vertical ? H : W) - 2 * MARGIN - (hasMass ? BOX + 8 : 8) - (this.vertical ? 44 : 70);
    const scale = span / this.maxLength; // px per m
    const parts = [];
    for (let k = 0; k < n; k += 1) {
      const run = this.runs[k];
      const c = run.columns;
      const [i, f] = locate(c.time, t);
      const lm = lerp(c.muscle_length, i, f);
      const lmt = lerp(c.musculotendon_length, i, f);
      const force = lerp(c.tendon_force, i, f);
      const act = lerp(c.activation, i, f);
      const ended = t > c.time[c.time.length - 1] + 1e-12;
      if (this.vertical) this.drawVertical(k, n, run, lm, lmt, act, scale, hasMass);
      else this.drawHorizontal(k, n, run, lm, lmt, act, scale, hasMass);
      let text = `${run.letter}: F_T ${fmt(force)} N, L_M ${fmt(lm)} m`;
      // the mass's displacement from its start (up when suspended), not a mass
      if (c.mass_position) text += `, mass position ${fmt(lerp(c.mass_position, i, f))} m`;
      if (ended) text += ' (run ended)';
      parts.push(text);
    }
    this.drawScaleBar(scale);
    if (this.readout) this.readout.textContent = parts.join(' · ');
  }

  drawHorizontal(k, n, run, lm, lmt, act, scale, hasMass) {
    const { ctx, cssHeight: H } = this;
    // each lane: its label on top, the drawing below it (the canvas grows with the cases: Views)
    const laneH = (H - 20) / n;
    const top = 10 + laneH * k;
    const y = top + LABEL_H + (laneH - LABEL_H) / 2;
    const x0 = MARGIN + 40;
    const xm = x0 + lm * scale;
    const xe = x0 + lmt * scale;
    this.wall(x0, y, false);
    this.muscle(x0, y, xm, y, act, run.color);
    this.spring(xm, y, xe, y);
    if (hasMass) {
      // track under the mass
      ctx.strokeStyle = 'rgba(0,0,0,0.35)';
      ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(x0, y + BOX / 2 + 1); ctx.lineTo(this.cssWidth - 8, y + BOX / 2 + 1); ctx.stroke();
      this.massBox(xe, y - BOX / 2, run);
    } else {
      this.wall(xe, y, true);
    }
    this.laneLabel(run, x0 + 6, top + 11, this.cssWidth - x0 - 12);
  }

  drawVertical(k, n, run, lm, lmt, act, scale, hasMass) {
    const { ctx, cssWidth: W } = this;
    const laneW = W / n;
    const x = laneW * (k + 0.5);
    const y0 = MARGIN + 30; // under a label of up to two lines
    ctx.fillStyle = 'rgba(0,0,0,0.18)';
    ctx.fillRect(x - 34, y0 - 8, 68, 8); // ceiling
    const ym = y0 + lm * scale;
    const ye = y0 + lmt * scale;
    this.muscle(x, y0, x, ym, act, run.color);
    this.spring(x, ym, x, ye);
    if (hasMass) this.massBox(x - BOX / 2, ye, run, true);
    this.laneLabel(run, x - laneW / 2 + 6, 14, laneW - 10);
  }

  /** The contractile element: a block whose fill deepens with activation, with Z-lines. */
  muscle(x1, y1, x2, y2, act, color) {
    const { ctx } = this;
    const horizontal = y1 === y2;
    const len = horizontal ? x2 - x1 : y2 - y1;
    const thick = 18;
    ctx.fillStyle = fade(color, 0.12 + 0.7 * Math.max(0, Math.min(1, act)));
    ctx.strokeStyle = color;
    ctx.lineWidth = 1.5;
    if (horizontal) { ctx.fillRect(x1, y1 - thick / 2, len, thick); ctx.strokeRect(x1, y1 - thick / 2, len, thick); } else { ctx.fillRect(x1 - thick / 2, y1, thick, len); ctx.strokeRect(x1 - thick / 2, y1, thick, len); }
    ctx.strokeStyle = 'rgba(0,0,0,0.45)';
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (let s = 1; s < STRIPES; s += 1) {
      const p = (len * s) / STRIPES;
      if (horizontal) { ctx.moveTo(x1 + p, y1 - thick / 2); ctx.lineTo(x1 + p, y1 + thick / 2); } else { ctx.moveTo(x1 - thick / 2, y1 + p); ctx.lineTo(x1 + thick / 2, y1 + p); }
    }
    ctx.stroke();
  }

  /** The tendon as a zig-zag spring: short straight ends, COILS zig-zags between them. */
  spring(x1, y1, x2, y2) {
    const { ctx } = this;
    const horizontal = y1 === y2;
    const len = horizontal ? x2 - x1 : y2 - y1;
    const end = Math.min(6, len / 6);
    const amp = 6;
    ctx.strokeStyle = INK;
    ctx.lineWidth = 1.8;
    ctx.beginPath();
    // (p along the tendon, o across it) → canvas; no arrays, this runs every frame
    const line = (p, o, first) => {
      const px = horizontal ? x1 + p : x1 + o;
      const py = horizontal ? y1 + o : y1 + p;
      if (first) ctx.moveTo(px, py); else ctx.lineTo(px, py);
    };
    line(0, 0, true);
    line(end, 0);
    const body = len - 2 * end;
    for (let s = 0; s < COILS * 2; s += 1) line(end + (body * (s + 0.5)) / (COILS * 2), s % 2 ? -amp : amp);
    line(len - end, 0);
    line(len, 0);
    ctx.stroke();
  }

  wall(x, y, right) {
    const { ctx } = this;
    ctx.fillStyle = 'rgba(0,0,0,0.18)';
    ctx.fillRect(right ? x : x - 8, y - 24, 8, 48);
  }

  massBox(x, y, run, hanging) {
    const { ctx } = this;
    ctx.fillStyle = '#555555';
    ctx.fillRect(x, y, BOX, BOX);
    ctx.fillStyle = '#ffffff';
    ctx.font = '11px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(`${fmt(run.scenario.system.mass, 3)} kg`, x + BOX / 2, y + BOX / 2);
    ctx.textAlign = 'left';
    ctx.textBaseline = 'alphabetic';
    if (hanging && run.scenario.system.gravity > 0) {
      // gravity arrow
      ctx.strokeStyle = INK; ctx.fillStyle = INK; ctx.lineWidth = 1.5;
      const ax = x + BOX + 8;
      ctx.beginPath(); ctx.moveTo(ax, y + 4); ctx.lineTo(ax, y + BOX); ctx.stroke();
      ctx.beginPath(); ctx.moveTo(ax - 4, y + BOX - 6); ctx.lineTo(ax, y + BOX); ctx.lineTo(ax + 4, y + BOX - 6); ctx.fill();
    }
  }

  /** The lane's label, within `maxWidth`: on one line, or the letter and the tendon on two, smaller if need be. */
  laneLabel(run, x, y, maxWidth) {
    const { ctx } = this;
    ctx.fillStyle = run.color;
    ctx.textAlign = 'left';
    ctx.textBaseline = 'alphabetic';
    const one = `${run.letter} · ${run.stiffnessText}`;
    ctx.font = 'bold 12px system-ui, sans-serif';
    if (ctx.measureText(one).width <= maxWidth) {
      ctx.fillText(one, x, y);
      return;
    }
    const size = Math.max(8, Math.min(11, Math.floor((11 * maxWidth) / Math.max(1, ctx.measureText(run.stiffnessText).width))));
    ctx.fillText(run.letter, x, y);
    ctx.font = `bold ${size}px system-ui, sans-serif`;
    ctx.fillText(run.stiffnessText, x, y + 13);
  }
}
