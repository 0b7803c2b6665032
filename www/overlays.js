// What the page draws on top of uPlot's charts, in their draw hooks: each case's stiffness
// as a labelled vertical line on the sweep chart, and each case's operating point (with its
// path so far) on the force–length and force–velocity charts.

import { fade } from './charts.js';
import { locate } from './mass-view.js';

/** Draw on a chart's canvas (its plot area `u.bbox`, in device pixels) with the canvas state restored after. */
function onCanvas(u, draw) {
  u.ctx.save();
  try {
    draw(u.ctx, u.bbox, window.devicePixelRatio || 1);
  } finally {
    u.ctx.restore();
  }
}

/** A dashed vertical line in each run's colour at its tendon stiffness, labelled with its letter. */
export const drawStiffnessMarkers = (u, runs) => onCanvas(u, (ctx, { left, top, width, height }, ratio) => {
  ctx.font = `${11 * ratio}px system-ui, sans-serif`;
  for (const run of runs) {
    if (!Number.isFinite(run.stiffness)) continue;
    const x = u.valToPos(run.stiffness, 'x', true);
    if (x < left || x > left + width) continue;
    ctx.strokeStyle = run.color;
    ctx.fillStyle = run.color;
    ctx.lineWidth = 1.5 * ratio;
    ctx.setLineDash([4 * ratio, 3 * ratio]);
    ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + height); ctx.stroke();
    ctx.fillText(run.letter, x + 3 * ratio, top + 12 * ratio);
  }
});

/** Each run's path through (xName, yNameOf(run)) up to time `t`, and a dot at its point at `t`. */
export const drawOperatingPoints = (u, runs, t, xName, yNameOf) => onCanvas(u, (ctx, { left, top, width, height }, ratio) => {
  ctx.beginPath();
  ctx.rect(left, top, width, height);
  ctx.clip();
  for (const run of runs) {
    const xs = run.columns[xName];
    const ys = run.columns[yNameOf(run)];
    if (!xs || !ys) continue;
    const [i] = locate(run.columns.time, t);
    ctx.strokeStyle = fade(run.color, 0.5);
    ctx.lineWidth = 1.5 * ratio;
    ctx.beginPath();
    for (let j = 0; j <= i; j += 1) {
      const px = u.valToPos(xs[j], 'x', true);
      const py = u.valToPos(ys[j], 'y', true);
      if (j === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
    }
    ctx.stroke();
    ctx.fillStyle = run.color;
    ctx.strokeStyle = '#ffffff';
    ctx.lineWidth = 2 * ratio;
    ctx.beginPath();
    ctx.arc(u.valToPos(xs[i], 'x', true), u.valToPos(ys[i], 'y', true), 5 * ratio, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
  }
});
