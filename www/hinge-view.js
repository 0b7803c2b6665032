// The joint's animation, drawn to scale (one scale for every case and every instant): the
// fixed frame (the upper arm) from the joint to the muscle's origin, each case's segment at
// its angle θ with an arc from θ = 0, the muscle as a straight line from its origin to its
// insertion whose width follows the tendon force, the load on the segment and, once thrown,
// its flight (the core's load_x, load_y) and where it comes back to the joint's height (the
// core's release_range). Cases share the joint and are told apart by colour and letter.
// Geometry as the core's (src/systems/hinge.rs): joint at the origin, x right, y up, θ from
// the ground's +x counter-clockwise, the insertion P in the segment frame, rotated by θ.

import { fade, INK } from './charts.js';
import { fmt } from './format.js';
import { CanvasView, locate, lerp } from './mass-view.js';

const DEG = 180 / Math.PI;
const MARGIN = 18; // around the scene [css px]
const LABEL_LINE = 16; // case label rows at the top
const BOTTOM = 24; // room for the scale bar
const FRAME = 'rgba(0,0,0,0.2)';
const FONT = '11px system-ui, sans-serif';
const NARROW = 560; // below this canvas width [css px] a throw's two panels are stacked

/** The landing point is drawn in the scene when it would at most double the scene's width; else an arrow points to it. */
const LANDING_REACH = 1;

/** The segment's drawn length: to the load, the insertion or twice its centre of mass, whichever is furthest [m]. */
function segmentLength(sys) {
  return Math.max(Math.abs(sys.load_distance), Math.hypot(...sys.insertion), 2 * Math.abs(sys.segment_com), 0.02);
}

/** Where the thrown load was let go and with what velocity (from the core's summary), or null. */
function releaseOf(run) {
  const s = run.summary;
  if (s.release_time == null) return null;
  const d = run.scenario.system.load_distance;
  const speed = s.release_speed;
  const dir = s.release_velocity_angle;
  return {
    time: s.release_time,
    x: d * Math.cos(s.release_angle),
    y: d * Math.sin(s.release_angle),
    vx: speed * Math.cos(dir),
    vy: speed * Math.sin(dir),
    range: s.release_range,
    // the first row in flight
    row: locate(run.columns.time, s.release_time)[0] + 1,
  };
}

export class HingeView extends CanvasView {
  /** `runs`: [{letter, color, scenario, columns, summary, stiffnessText, architecture}] (pins excluded). */
  setRuns(runs) {
    this.runs = runs;
    this.scene = runs.map((run) => ({
      length: segmentLength(run.scenario.system),
      release: releaseOf(run),
      f0: run.architecture.max_isometric_force,
    }));
    /** a thrown load: the joint gets a panel of its own beside the flight's */
    this.hasFlight = this.scene.some((sc) => sc.release);
    this.bounds = this.sceneBounds();
    this.draw(this.lastT);
  }

  /**
   * The boxes [m] to fit: `arm`, what every case's frame, segment, insertion and load on the
   * segment visit; `all`, that and the thrown loads' flights and the landing points near them.
   */
  sceneBounds() {
    const box = () => ({ x0: 0, x1: 0, y0: 0, y1: 0 });
    const arm = box();
    const all = box();
    const add = (b, x, y) => {
      if (!Number.isFinite(x) || !Number.isFinite(y)) return;
      if (x < b.x0) b.x0 = x; if (x > b.x1) b.x1 = x;
      if (y < b.y0) b.y0 = y; if (y > b.y1) b.y1 = y;
    };
    const both = (x, y) => { add(arm, x, y); add(all, x, y); };
    this.runs.forEach((run, k) => {
      const sys = run.scenario.system;
      const c = run.columns;
      const { length, release } = this.scene[k];
      const [px, py] = sys.insertion;
      both(sys.origin[0], sys.origin[1]);
      both(length, 0); // the θ = 0 reference
      const flightFrom = release ? release.row : c.time.length;
      for (let i = 0; i < c.time.length; i += 1) {
        const cos = Math.cos(c.joint_angle[i]);
        const sin = Math.sin(c.joint_angle[i]);
        both(length * cos, length * sin);
        both(px * cos - py * sin, px * sin + py * cos);
        if (sys.load_mass > 0) add(i < flightFrom ? arm : all, c.load_x[i], c.load_y[i]);
      }
    });
    // a throw's landing, and its flight there, when it keeps the rest readable
    const width = all.x1 - all.x0;
    this.scene.forEach((sc) => {
      const r = sc.release;
      sc.landingShown = false;
      if (!r || !Number.isFinite(r.range)) return;
      if (r.range <= all.x1 + LANDING_REACH * width && r.range >= all.x0 - LANDING_REACH * width) {
        sc.landingShown = true;
        add(all, r.range, 0);
        // the apex of the flight, if it is still to come at the end of the run
        const g = this.runs[0].scenario.system.gravity;
        if (r.vy > 0 && g > 0) add(all, r.x + (r.vx * r.vy) / g, r.y + (r.vy * r.vy) / (2 * g));
      }
    });
    const padded = (b) => {
      const pad = 0.05 * Math.max(b.x1 - b.x0, b.y1 - b.y0, 0.1);
      return { x0: b.x0 - pad, x1: b.x1 + pad, y0: b.y0 - pad, y1: b.y1 + pad };
    };
    return { arm: padded(arm), all: padded(all) };
  }

  /** The case labels, wrapped to the canvas width: { items: [{ text, color, x, y }], rows }. */
  labels(t) {
    const { ctx, cssWidth: W } = this;
    ctx.font = 'bold 12px system-ui, sans-serif';
    const out = [];
    let x = 8;
    let row = 0;
    this.runs.forEach((run, k) => {
      const c = run.columns;
      const [i, f] = locate(c.time, t);
      const text = `${run.letter} · θ ${fmt(lerp(c.joint_angle, i, f) * DEG, 3)}° · P_x ${fmt(run.scenario.system.insertion[0] * 100, 3)} cm · ${run.stiffnessText}`;
      const w = ctx.measureText(text).width;
      if (x > 8 && x + w > W - 8) { x = 8; row += 1; }
      out.push({ text, color: run.color, x, y: 14 + row * LABEL_LINE });
      x += w + 16;
    });
    return { items: out, rows: row + 1 };
  }

  /**
   * Where the scene is drawn: one panel; with a throw, the joint (to its own scale) beside, or
   * on a narrow canvas above, the flight (to scale, the joint small in it).
   */
  panels(top) {
    const { cssWidth: W, cssHeight: H } = this;
    const { arm, all } = this.bounds;
    if (!this.hasFlight) return [{ x0: 0, y0: top, x1: W, y1: H, bounds: all, detail: true, flight: true }];
    if (W >= NARROW) {
      const split = Math.round(W * 0.36);
      return [
        { x0: 0, y0: top, x1: split, y1: H, bounds: arm, detail: true, flight: false, title: 'Joint' },
        { x0: split, y0: top, x1: W, y1: H, bounds: all, detail: false, flight: true, title: 'Flight (the whole scene, to scale)' },
      ];
    }
    const split = Math.round(top + (H - top) * 0.5);
    return [
      { x0: 0, y0: top, x1: W, y1: split, bounds: arm, detail: true, flight: false, title: 'Joint' },
      { x0: 0, y0: split, x1: W, y1: H, bounds: all, detail: false, flight: true, title: 'Flight (the whole scene, to scale)' },
    ];
  }

  draw(t) {
    this.lastT = t;
    const { ctx, cssWidth: W, cssHeight: H } = this;
    if (!W || !this.active) return;
    ctx.clearRect(0, 0, W, H);
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, W, H);
    if (!this.runs.length) return;
    const labels = this.labels(t);
    const top = 8 + labels.rows * LABEL_LINE;
    const panels = this.panels(top);
    panels.forEach((p, n) => {
      ctx.save();
      ctx.beginPath(); ctx.rect(p.x0, p.y0, p.x1 - p.x0, p.y1 - p.y0); ctx.clip();
      this.drawPanel(p, t);
      ctx.restore();
      if (n > 0) {
        // the divider between the panels
        ctx.strokeStyle = 'rgba(0,0,0,0.15)';
        ctx.lineWidth = 1;
        ctx.beginPath();
        if (p.x0 > 0) { ctx.moveTo(p.x0 + 0.5, p.y0); ctx.lineTo(p.x0 + 0.5, p.y1 - 4); } else { ctx.moveTo(4, p.y0 + 0.5); ctx.lineTo(W - 4, p.y0 + 0.5); }
        ctx.stroke();
      }
    });
    for (const l of labels.items) {
      ctx.font = 'bold 12px system-ui, sans-serif';
      ctx.fillStyle = l.color;
      ctx.fillText(l.text, l.x, l.y);
    }
    this.drawGravity(top);
    if (this.readout) this.readout.textContent = this.runs.map((run) => this.caseText(run, t)).join(' · ');
  }

  /** One panel: its box fitted to the panel (one scale for both axes), then the scene in it. */
  drawPanel(p, t) {
    const { ctx } = this;
    const b = p.bounds;
    const titleH = p.title ? 14 : 0;
    const w = p.x1 - p.x0 - 2 * MARGIN;
    const h = p.y1 - p.y0 - titleH - MARGIN / 2 - BOTTOM;
    const scale = Math.max(1e-9, Math.min(w / (b.x1 - b.x0), h / (b.y1 - b.y0))); // px per m
    const ox = p.x0 + MARGIN + (w - (b.x1 - b.x0) * scale) / 2 - b.x0 * scale;
    const oy = p.y0 + titleH + MARGIN / 4 + (h - (b.y1 - b.y0) * scale) / 2 + b.y1 * scale;
    this.X = (x) => ox + x * scale;
    this.Y = (y) => oy - y * scale;
    this.scale = scale;
    this.drawReference(p, oy);
    this.drawFrames(p.detail);
    this.runs.forEach((run, k) => this.drawCase(run, k, t, p));
    // the joint's pin, on top of the segments
    ctx.fillStyle = '#ffffff'; ctx.strokeStyle = INK; ctx.lineWidth = p.detail ? 2 : 1.5;
    ctx.beginPath(); ctx.arc(ox, oy, p.detail ? 5 : 3, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    this.drawScaleBar(scale, p.x1 - 12, p.y1 - 10);
    if (p.title) {
      ctx.fillStyle = 'rgba(0,0,0,0.55)';
      ctx.font = FONT;
      ctx.fillText(p.title, p.x0 + 8, p.y0 + 12);
    }
  }

  /** The joint's height (θ = 0, and where a throw's range is measured), dashed across the panel. */
  drawReference(p, oy) {
    const { ctx } = this;
    ctx.strokeStyle = 'rgba(0,0,0,0.28)';
    ctx.lineWidth = 1;
    ctx.setLineDash([5, 4]);
    ctx.beginPath(); ctx.moveTo(p.x0 + 4, oy); ctx.lineTo(p.x1 - 4, oy); ctx.stroke();
    ctx.setLineDash([]);
    if (!p.detail) return;
    ctx.fillStyle = 'rgba(0,0,0,0.55)';
    ctx.font = FONT;
    ctx.textAlign = 'right';
    ctx.fillText('θ = 0', p.x1 - 8, oy - 5);
    ctx.textAlign = 'left';
  }

  /** The fixed frame: the upper arm from the joint to each distinct muscle origin, hatched at its fixed end. */
  drawFrames(detail) {
    const { ctx } = this;
    const done = new Set();
    for (const run of this.runs) {
      const [x, y] = run.scenario.system.origin;
      const key = `${x},${y}`;
      if (done.has(key)) continue;
      done.add(key);
      const x0 = this.X(0);
      const y0 = this.Y(0);
      const x1 = this.X(x);
      const y1 = this.Y(y);
      ctx.strokeStyle = FRAME;
      ctx.lineCap = 'round';
      ctx.lineWidth = detail ? 12 : 5;
      ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
      ctx.lineCap = 'butt';
      if (!detail) continue;
      // hatching across the frame's end: it is fixed to the ground
      const len = Math.hypot(x1 - x0, y1 - y0) || 1;
      const ux = (x1 - x0) / len;
      const uy = (y1 - y0) / len;
      ctx.strokeStyle = 'rgba(0,0,0,0.45)';
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(x1 - uy * 12, y1 + ux * 12); ctx.lineTo(x1 + uy * 12, y1 - ux * 12);
      for (let j = -2; j <= 2; j += 1) {
        const hx = x1 + uy * 5 * j;
        const hy = y1 - ux * 5 * j;
        ctx.moveTo(hx, hy); ctx.lineTo(hx + ux * 6 + uy * 4, hy + uy * 6 - ux * 4);
      }
      ctx.stroke();
    }
  }

  /** One case at time `t` in panel `p` (`p.detail`: the angle arc and full-width lines). */
  drawCase(run, k, t, p) {
    const { ctx } = this;
    const sys = run.scenario.system;
    const c = run.columns;
    const sc = this.scene[k];
    const [i, f] = locate(c.time, t);
    const theta = lerp(c.joint_angle, i, f);
    const force = lerp(c.tendon_force, i, f);
    const cos = Math.cos(theta);
    const sin = Math.sin(theta);
    const jx = this.X(0);
    const jy = this.Y(0);
    const thin = p.detail ? 1 : 0.45;
    if (p.detail) {
      // the arc from θ = 0 to θ (canvas y points down: counter-clockwise is negative there)
      // a fifth of the segment (22–60 px), each case's a little further out
      const arcR = Math.max(22, Math.min(60, 0.2 * sc.length * this.scale)) + 10 * k;
      ctx.strokeStyle = run.color;
      ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.arc(jx, jy, arcR, 0, -theta, theta > 0); ctx.stroke();
      this.arrowHead(jx + arcR * cos, jy - arcR * sin, theta > 0 ? theta + Math.PI / 2 : theta - Math.PI / 2, run.color);
    }
    // the segment
    const tipX = this.X(sc.length * cos);
    const tipY = this.Y(sc.length * sin);
    ctx.lineCap = 'round';
    ctx.strokeStyle = fade(run.color, 0.35);
    ctx.lineWidth = 10 * thin;
    ctx.beginPath(); ctx.moveTo(jx, jy); ctx.lineTo(tipX, tipY); ctx.stroke();
    ctx.strokeStyle = run.color;
    ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(jx, jy); ctx.lineTo(tipX, tipY); ctx.stroke();
    // the muscle, origin to insertion, as wide as its force (F0max: 9 px more than slack)
    const [px, py] = sys.insertion;
    const ix = this.X(px * cos - py * sin);
    const iy = this.Y(px * sin + py * cos);
    ctx.strokeStyle = fade(run.color, 0.85);
    ctx.lineWidth = (1.5 + 9 * Math.min(1.5, Math.max(0, force / sc.f0))) * thin;
    ctx.beginPath(); ctx.moveTo(this.X(sys.origin[0]), this.Y(sys.origin[1])); ctx.lineTo(ix, iy); ctx.stroke();
    ctx.lineCap = 'butt';
    if (p.detail) {
      ctx.fillStyle = '#ffffff';
      ctx.strokeStyle = run.color;
      ctx.lineWidth = 1.5;
      ctx.beginPath(); ctx.arc(ix, iy, 3, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    }
    // a thrown load's flight and landing
    const rel = sc.release;
    if (rel && p.flight) this.drawFlight(run, sc, t >= rel.time ? i : -1, p);
    if (sys.load_mass > 0) this.load(this.X(lerp(c.load_x, i, f)), this.Y(lerp(c.load_y, i, f)), sys.load_mass, run, p.detail);
  }

  /** What the readout says of one case at time `t`. */
  caseText(run, t) {
    const c = run.columns;
    const [i, f] = locate(c.time, t);
    const theta = lerp(c.joint_angle, i, f);
    let text = `${run.letter}: θ ${fmt(theta * DEG)}° (${fmt(theta)} rad), ω ${fmt(lerp(c.joint_angular_velocity, i, f))} rad/s, r ${fmt(lerp(c.moment_arm, i, f) * 100)} cm, F_T ${fmt(lerp(c.tendon_force, i, f))} N, τ_M ${fmt(lerp(c.muscle_torque, i, f))} N·m`;
    const rel = this.scene[this.runs.indexOf(run)].release;
    if (rel && t >= rel.time) text += `, load in flight at (${fmt(lerp(c.load_x, i, f))}, ${fmt(lerp(c.load_y, i, f))}) m`;
    if (t > c.time[c.time.length - 1] + 1e-12) text += ' (run ended)';
    return text;
  }

  /** The flight: dotted all the way (then on to the landing, as the core's range gives it), solid as far as flown. */
  drawFlight(run, sc, flownTo, p) {
    const { ctx } = this;
    const c = run.columns;
    const rel = sc.release;
    const n = c.time.length;
    const path = (from, to) => {
      ctx.beginPath();
      ctx.moveTo(this.X(rel.x), this.Y(rel.y));
      for (let j = from; j <= to; j += 1) ctx.lineTo(this.X(c.load_x[j]), this.Y(c.load_y[j]));
      ctx.stroke();
    };
    ctx.strokeStyle = fade(run.color, 0.6);
    ctx.lineWidth = 1.5;
    ctx.setLineDash([2, 4]);
    path(rel.row, n - 1);
    // on after the run's end, back to the joint's height
    if (sc.landingShown && Number.isFinite(rel.range)) {
      const g = run.scenario.system.gravity;
      const tEnd = c.time[n - 1] - rel.time;
      const tLand = rel.vx !== 0 ? (rel.range - rel.x) / rel.vx : tEnd;
      if (g > 0 && tLand > tEnd) {
        ctx.strokeStyle = fade(run.color, 0.35);
        ctx.beginPath();
        for (let s = 0; s <= 24; s += 1) {
          const tau = tEnd + ((tLand - tEnd) * s) / 24;
          const x = this.X(rel.x + rel.vx * tau);
          const y = this.Y(rel.y + rel.vy * tau - 0.5 * g * tau * tau);
          if (s === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
        }
        ctx.stroke();
      }
    }
    ctx.setLineDash([]);
    if (flownTo >= rel.row) {
      ctx.strokeStyle = run.color;
      path(rel.row, flownTo);
    }
    this.landing(run, sc, p);
  }

  /** Where the load comes back to the joint's height: a mark with the range, or an arrow towards it. */
  landing(run, sc, p) {
    const { ctx } = this;
    const range = sc.release.range;
    if (!Number.isFinite(range)) return;
    const y = this.Y(0);
    ctx.fillStyle = run.color;
    ctx.font = FONT;
    const k = this.runs.indexOf(run);
    const label = `${run.letter}: range ${fmt(range)} m`;
    if (sc.landingShown) {
      const x = this.X(range);
      ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x - 5, y + 8); ctx.lineTo(x + 5, y + 8); ctx.fill();
      ctx.textAlign = 'right';
      ctx.fillText(label, Math.min(p.x1 - 4, x + 5), y + 20 + 12 * k);
      ctx.textAlign = 'left';
    } else {
      const right = range > 0;
      const x = right ? p.x1 - 10 : p.x0 + 10;
      ctx.textAlign = right ? 'right' : 'left';
      ctx.fillText(`${label} ${right ? '→' : '←'}`, x, y + 20 + 12 * k);
      ctx.textAlign = 'left';
    }
  }

  /** The load: a disc whose area grows with its mass, with the case letter. */
  load(x, y, mass, run, detail) {
    const { ctx } = this;
    const radius = detail ? Math.max(8, Math.min(14, 2 + 6 * Math.cbrt(mass))) : Math.max(3, Math.min(6, 6 * Math.cbrt(mass)));
    ctx.fillStyle = '#555555';
    ctx.strokeStyle = run.color;
    ctx.lineWidth = detail ? 2.5 : 1.5;
    ctx.beginPath(); ctx.arc(x, y, radius, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    if (detail) {
      ctx.fillStyle = '#ffffff';
      ctx.font = 'bold 10px system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText(run.letter, x, y + 0.5);
      ctx.textAlign = 'left';
      ctx.textBaseline = 'alphabetic';
    }
  }

  arrowHead(x, y, angle, color) {
    const { ctx } = this;
    // `angle` is the direction of travel in the scene (y up)
    const dx = Math.cos(angle);
    const dy = -Math.sin(angle);
    ctx.fillStyle = color;
    ctx.beginPath();
    ctx.moveTo(x + dx * 5, y + dy * 5);
    ctx.lineTo(x - dx * 3 - dy * 3.5, y - dy * 3 + dx * 3.5);
    ctx.lineTo(x - dx * 3 + dy * 3.5, y - dy * 3 - dx * 3.5);
    ctx.fill();
  }

  /** Gravity's direction, top right, when it acts. */
  drawGravity(top) {
    const g = this.runs[0].scenario.system.gravity;
    if (!(g > 0)) return;
    const { ctx, cssWidth: W } = this;
    const x = W - 16;
    ctx.strokeStyle = INK; ctx.fillStyle = INK; ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(x, top + 4); ctx.lineTo(x, top + 26); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(x - 4, top + 20); ctx.lineTo(x, top + 27); ctx.lineTo(x + 4, top + 20); ctx.fill();
    ctx.font = FONT;
    ctx.textAlign = 'right';
    ctx.fillText('g', x - 6, top + 18);
    ctx.textAlign = 'left';
  }
}
